"""The critical points' conduction patterns laid out for scoring many boards at once
(``validation.conduction`` finds them, ``validation.linear_mc`` scores with them)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from resolver_circuits.spice.mna import MARGIN_TOL_V
from resolver_circuits.validation.conduction import CriticalPoint
from resolver_circuits.validation.montecarlo import FloatArray

Band = tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]


@dataclass(frozen=True)
class CrossingTable:
    """The critical points' patterns laid out for many boards at once (transposed: boards
    last, so each reduction runs along contiguous rows).

    Attributes:
        slopes_t: every pattern's error slopes (Q x T, P); errors_t: its errors (Q x T,).
        margin_slopes_t: every pattern's critical margins' slopes, concatenated (M, P);
            margins_v: the margins (M,).
        margin_bands: the patterns with d critical margins, for each d: (patterns (Qd,),
            their margins' rows (Qd, d)).
        point_bands: the critical points with k patterns, for each k: (their positions
            (Ck,), their patterns (Ck, k)).
        columns: the flat (point x tendon) error columns of the critical points (C x T,);
        tendons: T.
        Slopes are float32 (the scoring is a matrix product; 7 digits of a slope are far
        below the 0.02% FS the confirmation resolves).
    """

    slopes_t: npt.NDArray[np.float32]
    errors_t: FloatArray
    margin_slopes_t: npt.NDArray[np.float32]
    margins_v: FloatArray
    margin_bands: tuple[Band, ...]
    point_bands: tuple[Band, ...]
    columns: npt.NDArray[np.intp]
    tendons: int

    @classmethod
    def of(cls, critical: tuple[CriticalPoint, ...], tendons: int) -> CrossingTable:
        patterns = [p for c in critical for p in c.patterns]
        sizes = [len(p.margins_v) for p in patterns]
        starts = np.cumsum([0, *sizes[:-1]]).astype(np.intp)
        firsts = np.cumsum([0, *[len(c.patterns) for c in critical[:-1]]]).astype(np.intp)
        return cls(
            np.concatenate([p.slopes.T for p in patterns]).astype(np.float32),
            np.concatenate([p.errors_pct_fs for p in patterns]),
            np.concatenate([p.margin_slopes.T for p in patterns]).astype(np.float32),
            np.concatenate([p.margins_v for p in patterns]),
            _bands(starts, np.array(sizes)),
            _bands(firsts, np.array([len(c.patterns) for c in critical])),
            np.array([c.point * tendons + t for c in critical for t in range(tendons)]),
            tendons,
        )

    def apply(self, values: FloatArray, flat: npt.NDArray[np.float32]) -> None:
        """Replace, in boards' flat errors (B, N x T), each critical point's errors by those
        of the pattern its values take: the one whose least margin is largest (a board with
        no consistent pattern found gets the largest error of the point's patterns)."""
        count = len(values)
        cast = values.T.astype(np.float32)
        margins = self.margin_slopes_t @ cast
        margins += self.margins_v[:, None]
        patterns, points = len(self.errors_t) // self.tendons, len(self.columns) // self.tendons
        least = np.empty((patterns, count), dtype=np.float32)
        for which, rows in self.margin_bands:
            least[which] = margins[rows].min(axis=1)
        errors = (self.slopes_t @ cast).reshape(patterns, self.tendons, count)
        errors += self.errors_t.reshape(patterns, self.tendons)[:, :, None]
        picked = np.empty((points, self.tendons, count), dtype=np.float32)
        for where, groups in self.point_bands:
            candidates = least[groups]  # (Ck, k, B)
            slot = np.argmax(candidates, axis=1)
            lost = np.take_along_axis(candidates, slot[:, None, :], axis=1)[:, 0] < -MARGIN_TOL_V
            if lost.any():
                sizes = np.abs(errors[groups]).max(axis=2)  # (Ck, k, B)
                slot = np.where(lost, np.argmax(sizes, axis=1), slot)
            chosen = np.take_along_axis(groups, slot, axis=1)  # (Ck, B)
            picked[where] = np.take_along_axis(errors, chosen[:, None, :], axis=0)
        flat[:, self.columns] = picked.reshape(-1, count).T


def _bands(starts: npt.NDArray[np.intp], sizes: npt.NDArray[np.intp]) -> tuple[Band, ...]:
    """Consecutive runs ``starts[i] .. starts[i] + sizes[i] - 1`` grouped by their size:
    (the runs' positions, their members (runs, size)) for each size."""
    bands = []
    for size in np.unique(sizes):
        where = np.flatnonzero(sizes == size)
        bands.append((where, starts[where][:, None] + np.arange(size)[None, :]))
    return tuple(bands)
