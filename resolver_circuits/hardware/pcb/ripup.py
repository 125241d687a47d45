"""Rip-up and reroute with a congestion history (pure): the strict router, for the nets
negotiated congestion (``negotiate``) left and for the ties of the ground plane.

A connection that finds no path looks for the nets whose tracks stand in its way (a search
that may cross them at a price), takes them up, routes itself, and queues them again. The
cells where it had to cross them get dearer for every later search (the history costs of
PathFinder's negotiated congestion), so the nets that fought for a channel spread out over
the rounds instead of trading places. Each net is taken up at most ``MAX_RIPS`` times.
"""

from __future__ import annotations

from collections import Counter, deque

from resolver_circuits.hardware.pcb.astar import State, _Search
from resolver_circuits.hardware.pcb.plane import islands_left, next_island
from resolver_circuits.hardware.pcb.route_grid import FREE, Grid
from resolver_circuits.hardware.pcb.router import NetJob, Route, route_net, strict_maps

MAX_RIPS = 12
ROUNDS = 3
HISTORY_STEP = 3.0
"""What one fight adds to a cell's cost (a step costs 1)."""


def blockers(grid: Grid, job: NetJob) -> tuple[set[int], list[State]]:
    """The nets whose tracks the job's cheapest crossing paths run through, and the cells
    where they cross."""
    search = _Search(grid, job.net, False, strict_maps(grid, job.net, False, soft=True))
    tree = set(job.pads[0])
    found: set[int] = set()
    crossed: list[State] = []
    for pad in job.pads[1:]:
        if tree & pad:
            continue
        path = search.find(tree, pad)
        if path is None:
            continue
        for layer, index in path:
            owner = int(grid.owner[layer, index])
            if owner not in (FREE, job.net):
                found.add(owner)
                crossed.append((layer, index))
        tree |= set(path) | pad
    return {n for n in found if n >= 0}, crossed


def route_all(
    grid: Grid, jobs: list[NetJob], routed: dict[int, Route] | None = None
) -> tuple[list[Route], list[NetJob]]:
    """Every job routed (but those ``routed`` already, on the grid), ripping up blockers
    where a signal job fails; the routes (by net, then the plane's) and the jobs left
    incomplete. The signal jobs still failing at the end of a round start the next one
    (``ROUNDS``), their rip counts reset, the history kept. Then the plane's islands are
    tied to it (``tie`` jobs)."""
    by_net = {j.net: j for j in jobs if not (j.plane or j.tie)}
    routes = dict(routed or {})
    extra: list[Route] = []
    failed: dict[int, NetJob] = {}
    queue = deque(j for j in jobs if not j.tie and j.net not in routes)
    for _ in range(ROUNDS):
        _round(grid, queue, routes, extra, failed, by_net)
        again = [failed[n] for n in sorted(failed) if n in by_net]
        if not again:
            break
        queue = deque(again)
    for job in (j for j in jobs if j.tie):
        extra += _tie(grid, job, routes, failed, by_net)
    ordered = [routes[n] for n in sorted(routes)] + extra
    return ordered, [failed[n] for n in sorted(failed)]


def _tie(
    grid: Grid,
    job: NetJob,
    routes: dict[int, Route],
    failed: dict[int, NetJob],
    by_net: dict[int, NetJob],
) -> list[Route]:
    """Tracks from each island of the plane to its largest piece, the signals in the way
    taken up and routed again; the islands left make the plane a failed job."""
    out: list[Route] = []
    tried: set[int] = set()
    while (island := next_island(grid, job, tried)) is not None:
        route, missed = route_net(grid, island)
        if missed:
            found, _ = blockers(grid, island)
            victims = sorted(v for v in found if v in routes and v in by_net)
            for v in victims:
                grid.unroute(v)
                del routes[v]
            route, missed = route_net(grid, island)
            _round(grid, deque(by_net[v] for v in victims), routes, out, failed, by_net)
        out.append(route)
    if islands_left(grid, job):
        failed[-1 - job.net] = job
    return out


def _round(
    grid: Grid,
    queue: deque[NetJob],
    routes: dict[int, Route],
    extra: list[Route],
    failed: dict[int, NetJob],
    by_net: dict[int, NetJob],
) -> None:
    """Route the queue until it is empty (victims of a rip-up join its end)."""
    rips: Counter[int] = Counter()
    while queue:
        job = queue.popleft()
        if job.net in routes and not job.plane:
            grid.unroute(job.net)
        route, missed = route_net(grid, job)
        if job.plane:
            extra.append(route)
            if missed:
                failed[-1 - job.net] = job
            continue
        if missed:
            route, missed, victims = _rip(grid, job, route, routes, rips, by_net)
            queue.extend(by_net[v] for v in victims)
        routes[job.net] = route
        if missed:
            failed[job.net] = job
        else:
            failed.pop(job.net, None)


def _rip(
    grid: Grid,
    job: NetJob,
    route: Route,
    routes: dict[int, Route],
    rips: Counter[int],
    by_net: dict[int, NetJob],
) -> tuple[Route, int, list[int]]:
    """The job routed again after its blockers are taken up (and its crossings made dearer);
    returns its route, the pads it still misses and the nets taken up (to queue again)."""
    found, crossed = blockers(grid, job)
    for layer, index in crossed:
        grid.history[layer, index] += HISTORY_STEP
    victims = sorted(v for v in found if rips[v] < MAX_RIPS and v in routes and v in by_net)
    if not victims:
        return route, 1, []
    grid.unroute(job.net)
    for v in victims:
        grid.unroute(v)
        del routes[v]
        rips[v] += 1
    route, missed = route_net(grid, job)
    return route, missed, victims
