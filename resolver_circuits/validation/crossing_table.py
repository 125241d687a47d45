"""The critical points' conduction patterns laid out for scoring many boards at once
(``validation.conduction`` finds them, ``validation.linear_mc`` scores with them)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from resolver_circuits.spice.mna import MARGIN_TOL_V
from resolver_circuits.validation.conduction import CriticalPoint
from resolver_circuits.validation.montecarlo import FloatArray


@dataclass(frozen=True)
class CrossingTable:
    """The critical points' patterns laid out for many boards at once (transposed: boards
    last, so each reduction runs along contiguous rows).

    Attributes:
        slopes_t: every pattern's error slopes (Q x T, P); errors_t: its errors (Q x T,).
        margin_slopes_t: every pattern's critical margins' slopes, concatenated (M, P);
            margins_v: the margins (M,); margin_rows: each pattern's rows of them (Q, Dmax),
            padded by repeating its first.
        Slopes are float32 (the scoring is a matrix product; 7 digits of a slope are far
        below the 0.02% FS the confirmation resolves).
        groups: each critical point's patterns (C, K), padded with -1.
        columns: the flat (point x tendon) error columns of the critical points (C x T,).
    """

    slopes_t: FloatArray
    errors_t: FloatArray
    margin_slopes_t: FloatArray
    margins_v: FloatArray
    margin_rows: npt.NDArray[np.intp]
    groups: npt.NDArray[np.intp]
    columns: npt.NDArray[np.intp]

    @classmethod
    def of(cls, critical: tuple[CriticalPoint, ...], tendons: int) -> CrossingTable:
        patterns = [p for c in critical for p in c.patterns]
        sizes = [len(p.margins_v) for p in patterns]
        width = max((len(c.patterns) for c in critical), default=0)
        groups = np.full((len(critical), width), -1, dtype=np.intp)
        first = 0
        for row, c in enumerate(critical):
            groups[row, : len(c.patterns)] = np.arange(first, first + len(c.patterns))
            first += len(c.patterns)
        starts = np.cumsum([0, *sizes[:-1]]).astype(np.intp)
        rows = np.array(
            [
                [a + min(k, n - 1) for k in range(max(sizes))]
                for a, n in zip(starts, sizes, strict=True)
            ]
        )
        return cls(
            np.concatenate([p.slopes.T for p in patterns]).astype(np.float32),
            np.concatenate([p.errors_pct_fs for p in patterns]),
            np.concatenate([p.margin_slopes.T for p in patterns]).astype(np.float32),
            np.concatenate([p.margins_v for p in patterns]),
            rows.astype(np.intp),
            groups,
            np.array([c.point * tendons + t for c in critical for t in range(tendons)]),
        )

    def apply(self, values: FloatArray, flat: npt.NDArray[np.float32]) -> None:
        """Replace, in boards' flat errors (B, N x T), each critical point's errors by those
        of the pattern its values take: the one whose least margin is largest (a board with
        no consistent pattern found gets the largest error of the point's patterns)."""
        count, points = len(values), len(self.groups)
        cast = values.T.astype(self.slopes_t.dtype)
        margins = self.margin_slopes_t @ cast
        margins += self.margins_v[:, None]
        least = margins[self.margin_rows].min(axis=1)  # (Q, B)
        valid = self.groups >= 0
        padded = np.where(valid[:, :, None], least[np.maximum(self.groups, 0)], -np.inf)
        slot = np.argmax(padded, axis=1)  # (C, B)
        errors = (self.slopes_t @ cast).reshape(len(least), -1, count)
        errors += self.errors_t.reshape(len(least), -1)[:, :, None]
        lost = np.take_along_axis(padded, slot[:, None, :], axis=1)[:, 0] < -MARGIN_TOL_V
        if lost.any():
            sizes = np.abs(errors).max(axis=1)
            worst = np.where(valid[:, :, None], sizes[np.maximum(self.groups, 0)], -np.inf)
            slot = np.where(lost, np.argmax(worst, axis=1), slot)
        chosen = np.take_along_axis(self.groups, slot, axis=1)  # (C, B)
        picked = np.take_along_axis(errors, chosen[:, None, :], axis=0)  # (C, T, B)
        flat[:, self.columns] = picked.reshape(points * errors.shape[1], count).T
