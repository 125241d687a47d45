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
        of the pattern its values take: the one whose least margin is largest (the first
        such, on a tie; a board with no consistent pattern found gets the pattern of the
        largest error at the point, the first such)."""
        count = len(values)
        cast = values.T.astype(np.float32)
        margins = self.margin_slopes_t @ cast
        margins += self.margins_v[:, None]
        patterns, points = len(self.errors_t) // self.tendons, len(self.columns) // self.tendons
        least = np.empty((patterns, count), dtype=np.float32)
        for which, rows in self.margin_bands:
            least[which] = _reduced(margins, rows, np.minimum)
        errors = (self.slopes_t @ cast).reshape(patterns, self.tendons, count)
        errors += self.errors_t.reshape(patterns, self.tendons)[:, :, None]
        picked = np.empty((points, self.tendons, count), dtype=np.float32)
        for where, groups in self.point_bands:
            picked[where] = _picked(least, errors, groups)
        flat[:, self.columns] = picked.reshape(-1, count).T


def _reduced(
    rows_b: npt.NDArray[np.float32], members: npt.NDArray[np.intp], combine: np.ufunc
) -> npt.NDArray[np.float32]:
    """``combine`` (a ufunc such as ``np.minimum``) over each run's member rows, (runs, B):
    one whole-row operation per member position (a reduction along a short middle axis is
    strided, and several times slower)."""
    out = rows_b[members[:, 0]]
    for j in range(1, members.shape[1]):
        combine(out, rows_b[members[:, j]], out=out)
    return out


def _picked(
    least: npt.NDArray[np.float32], errors: npt.NDArray[np.float32], groups: npt.NDArray[np.intp]
) -> npt.NDArray[np.float32]:
    """The errors (Ck, T, B) of the pattern each board takes at each of Ck critical points
    with k patterns each (``groups``, (Ck, k)): the first of largest least margin; where
    that is below ``-MARGIN_TOL_V`` (no consistent pattern), the first of largest |error|."""
    best = least[groups[:, 0]]
    out = errors[groups[:, 0]]
    for j in range(1, groups.shape[1]):
        candidate = least[groups[:, j]]
        better = candidate > best
        np.copyto(best, candidate, where=better)
        np.copyto(out, errors[groups[:, j]], where=better[:, None, :])
    lost = best < -MARGIN_TOL_V
    if lost.any():
        size = np.abs(errors[groups[:, 0]]).max(axis=1)
        largest = errors[groups[:, 0]]
        for j in range(1, groups.shape[1]):
            other = np.abs(errors[groups[:, j]]).max(axis=1)
            bigger = other > size
            np.copyto(size, other, where=bigger)
            np.copyto(largest, errors[groups[:, j]], where=bigger[:, None, :])
        np.copyto(out, largest, where=lost[:, None, :])
    return out


def _bands(starts: npt.NDArray[np.intp], sizes: npt.NDArray[np.intp]) -> tuple[Band, ...]:
    """Consecutive runs ``starts[i] .. starts[i] + sizes[i] - 1`` grouped by their size:
    (the runs' positions, their members (runs, size)) for each size."""
    bands = []
    for size in np.unique(sizes):
        where = np.flatnonzero(sizes == size)
        bands.append((where, starts[where][:, None] + np.arange(size)[None, :]))
    return tuple(bands)
