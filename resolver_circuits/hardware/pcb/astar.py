"""The A* of the maze router (pure): one net's search on its fixed maps (``Maps``, built by
``router`` and ``negotiate``), in a window of the grid around each connection.

States are flat integers ``layer * cells + index``. Cells a track may use are never within
two cells of the grid's border (the border cells are blocked), so neighbour offsets need no
bounds checks; a window's rim cells play that part inside a window (``Window``).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from resolver_circuits.hardware.pcb.route_grid import LAYERS, VIA_REACH, Bools, Grid

VIA_COST = 8
GREED = 1.5
"""Weight of the A* heuristic (> 1: faster, paths a little longer than the shortest)."""
INF = float("inf")

State = tuple[int, int]
"""(layer, cell index)."""


def _box(targets: frozenset[State], nx: int) -> tuple[int, int, int, int]:
    xs, ys = [i % nx for _, i in targets], [i // nx for _, i in targets]
    return min(xs), max(xs), min(ys), max(ys)


@dataclass(frozen=True, slots=True)
class Maps:
    """What a search reads: where the net may step (``usable``), where it may drop a via,
    and what entering each (layer, cell) costs (infinite where it may not)."""

    usable: Bools
    via: Bools
    cost: npt.NDArray[np.float64]
    via_cost: npt.NDArray[np.float64] | None = None
    """What a via costs by cell (``VIA_COST`` everywhere when None)."""


class _Search:
    """The A* of one net on fixed maps (valid for the net's next connections as long as
    only its own copper was added: ``forget_vias`` keeps its via cells up to date)."""

    def __init__(self, grid: Grid, net: int, wide: bool, maps: Maps) -> None:
        self.grid, self.net, self.wide = grid, net, wide
        self.cells = grid.cells
        self.cost = maps.cost.reshape(LAYERS, grid.ny, grid.nx)
        vc = maps.via_cost
        self.via_cost = np.full(self.cells, float(VIA_COST)) if vc is None else vc
        self.usable = maps.usable
        self.passable = maps.cost < INF
        self.via_mask = maps.via.copy()
        self.labels: np.ndarray | None = None
        self.whole: Tables | None = None
        """The whole grid's tables, made once (for the searches that need the whole grid)."""

    def tables(self, bounds: tuple[int, int, int, int], rim: bool) -> Tables:
        """The search's tables in a window (``Window``), or the whole grid's."""
        if rim:
            return _window_tables(self, bounds)
        if self.whole is None:
            self.whole = Tables(
                self.cost.ravel().tolist(),
                bytearray(self.via_mask.tobytes()),
                self.via_cost.tolist(),
            )
        return self.whole

    def _components(self) -> np.ndarray:
        """Connected components of the passable states, by flat state (front, then back): a
        middle sheet of the via cells joins the two layers where a via may go."""
        if self.labels is None:
            ny, nx = self.grid.ny, self.grid.nx
            stack = np.stack([self.passable[0], self.via_mask, self.passable[1]])
            labels, _ = ndimage.label(stack.reshape(3, ny, nx))
            self.labels = labels.reshape(3, -1)[[0, 2]].ravel()
        return self.labels

    def reachable(self, sources: set[State], targets: frozenset[State] | None) -> bool:
        """Whether any path joins the sources to the targets (to a via when None)."""
        labels = self._components()
        cells = self.cells
        mine = {int(labels[layer * cells + i]) for layer, i in sources} - {0}
        if targets is None:
            back = labels[cells:][self.via_mask]
            return bool(mine & set(np.unique(back).tolist()))
        return bool(mine & {int(labels[layer * cells + i]) for layer, i in targets})

    def find(self, sources: set[State], targets: frozenset[State] | None) -> list[State] | None:
        """The cheapest path from any source to any target (to the bottom layer through a
        via when ``targets`` is None), or None (at once when none can exist).

        The search runs in a window around the sources and targets (``Window``), grown
        while it would step out of it, and on the whole grid last: the same states in the
        same order as on the whole grid, so the same path."""
        nx, ny = self.grid.nx, self.grid.ny
        ends = list(sources) + list(targets or ())
        xs, ys = [i % nx for _, i in ends], [i // nx for _, i in ends]
        box = _box(targets, nx) if targets is not None else None
        margin = WINDOW_MARGIN
        while True:
            x0, x1 = max(min(xs) - margin, 0), min(max(xs) + margin, nx - 1)
            y0, y1 = max(min(ys) - margin, 0), min(max(ys) + margin, ny - 1)
            whole = (x1 - x0 + 1) * (y1 - y0 + 1) > WHOLE_SHARE * nx * ny
            if whole:
                x0, y0, x1, y1 = 0, 0, nx - 1, ny - 1
                if not self.reachable(sources, targets):
                    return None
            window = Window(self, (x0, y0, x1, y1), box, not whole)
            found = window.search(sources, targets)
            if found is not ESCAPED:
                return found
            margin *= WINDOW_GROWTH

    def forget_vias(self, vias: list[int]) -> None:
        """New vias of the net: their surroundings are no longer via cells for this search."""
        n, r = self.grid.nx, VIA_REACH
        for a in vias:
            for dy, dx in itertools.product(range(-r, r + 1), repeat=2):
                self.via_mask[a + dy * n + dx] = False
                if self.whole is not None:
                    self.whole.via[a + dy * n + dx] = 0
            self.labels = None


WINDOW_MARGIN = 12
"""Cells around a search's sources and targets it first runs in."""
WINDOW_GROWTH = 4
WHOLE_SHARE = 0.5
"""A window larger than this share of the grid is the whole grid (its tables made once)."""
OUT = -1.0
"""The cost of a window's rim cells that are passable: stepping there leaves the window."""
ESCAPED: list[State] = []


@dataclass(frozen=True, slots=True)
class Tables:
    """What a search's loop reads, as flat lists: each state's cost, each cell's via flag
    and via cost."""

    cost: list[float]
    via: bytearray
    via_cost: list[float]


def _window_tables(search: _Search, bounds: tuple[int, int, int, int]) -> Tables:
    """The tables of a window, its rim's passable cells at ``OUT``."""
    x0, y0, x1, y1 = bounds
    cost = search.cost[:, y0 : y1 + 1, x0 : x1 + 1].copy()
    for edge in (cost[:, 0, :], cost[:, -1, :], cost[:, :, 0], cost[:, :, -1]):
        edge[edge < INF] = OUT
    grid = search.grid.ny, search.grid.nx
    flat = np.s_[y0 : y1 + 1, x0 : x1 + 1]
    via = bytearray(search.via_mask.reshape(grid)[flat].tobytes())
    return Tables(cost.ravel().tolist(), via, search.via_cost.reshape(grid)[flat].ravel().tolist())


class Window:
    """One search in a window of the grid (or the whole grid), in local flat states ``layer
    * cells + (iy - y0) * width + (ix - x0)`` (ordered as the grid's, so that the heap
    breaks ties the same way). Passable cells of a window's rim cost ``OUT``."""

    def __init__(
        self,
        search: _Search,
        bounds: tuple[int, int, int, int],
        box: tuple[int, int, int, int] | None,
        rim: bool,
    ) -> None:
        x0, y0, x1, y1 = bounds
        self.x0, self.y0, self.nx = x0, y0, search.grid.nx
        self.width = x1 - x0 + 1
        self.cells = self.width * (y1 - y0 + 1)
        self.tables = search.tables(bounds, rim)
        self.h = self._heuristic(bounds, box)

    def _heuristic(
        self, bounds: tuple[int, int, int, int], box: tuple[int, int, int, int] | None
    ) -> list[float]:
        """``GREED`` times the steps from each state to the targets' box (0 with none)."""
        if box is None:
            return [0.0] * (LAYERS * self.cells)
        x0, y0, x1, y1 = bounds
        bx0, bx1, by0, by1 = box
        xs, ys = np.arange(x0, x1 + 1), np.arange(y0, y1 + 1)
        dx = np.maximum(bx0 - xs, 0) + np.maximum(xs - bx1, 0)
        dy = np.maximum(by0 - ys, 0) + np.maximum(ys - by1, 0)
        h: list[float] = (GREED * (dy[:, None] + dx[None, :])).ravel().tolist()
        return h * LAYERS

    def local(self, state: State) -> int:
        layer, i = state
        iy, ix = divmod(i, self.nx)
        return layer * self.cells + (iy - self.y0) * self.width + ix - self.x0

    def state(self, s: int) -> State:
        layer, i = divmod(s, self.cells)
        iy, ix = divmod(i, self.width)
        return layer, (iy + self.y0) * self.nx + ix + self.x0

    def search(self, sources: set[State], targets: frozenset[State] | None) -> list[State] | None:
        """A* in the window: the path, None, or ``ESCAPED`` when it would leave the window."""
        cells, nx, h = self.cells, self.width, self.h
        cost, via, via_cost = self.tables.cost, self.tables.via, self.tables.via_cost
        goal = None if targets is None else {self.local(t) for t in targets}
        best = [INF] * (LAYERS * cells)
        came: dict[int, int] = {}
        heap: list[tuple[float, float, int]] = []
        for source in sorted(sources):
            s = self.local(source)
            best[s], came[s] = 0.0, -1
            heapq.heappush(heap, (h[s], 0.0, s))
        while heap:
            _, g, s = heapq.heappop(heap)
            if g != best[s]:
                continue
            if (s >= cells) if goal is None else (s in goal):
                return self._trace(came, s)
            i = s if s < cells else s - cells
            for t in (s - 1, s + 1, s - nx, s + nx):
                if (c := cost[t]) == INF:
                    continue
                if (ng := g + c) < best[t]:
                    if c == OUT:
                        return ESCAPED
                    best[t], came[t] = ng, s
                    heapq.heappush(heap, (ng + h[t], ng, t))
            if via[i]:
                t = i + cells if s < cells else i
                if (c := cost[t]) != INF and (ng := g + c + via_cost[i]) < best[t]:
                    if c == OUT:
                        return ESCAPED
                    best[t], came[t] = ng, s
                    heapq.heappush(heap, (ng + h[t], ng, t))
        return None

    def _trace(self, came: dict[int, int], end: int) -> list[State]:
        path = [end]
        while (prev := came[path[-1]]) >= 0:
            path.append(prev)
        return [self.state(s) for s in reversed(path)]
