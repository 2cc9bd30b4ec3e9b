"""Reading SUMO networks (sumolib): route checks, lane choice and the route's centre-line,
for the ego's vehicle class.

Routes, lanes and connections are those the ego's SUMO vehicle class (``passenger`` unless
the scenario says otherwise) may use: a bus lane, a footway or a tram track is never on
its route or its lane plan. Routes found here avoid turnarounds (connection direction
``t``) wherever another way exists.

The centre-line runs through the lanes and the internal junction lanes of the route. Lanes
are chosen backwards so that consecutive connections share a lane; where the route needs
another lane, the line moves across smoothly (a lane change over up to ``LANE_CHANGE_LENGTH``
metres of the edge), never with a lateral jump. Where a traffic light controls the
connection into the next edge, the points from the stop line on carry that signal
(traffic-light ID and link index), so the ego finds its stop lines and its signal states on
its own path. Each point also carries how far the road of the ego's own direction reaches
to its left and right (``road_room``), the width the planner may round a sharp corner in;
where a path so rounded runs between lanes, ``lanes_beside`` names the lanes its front
bumper runs over (whose cars SUMO does not give as its leader).
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache, partial
from pathlib import Path
from typing import NamedTuple

import numpy as np

from sumo_lpv.errors import NetworkError, RouteError

LANE_CHANGE_LENGTH = 40.0  # m
SHARED_LANE_COST = 0.6  # lane changes, per edge on a lane shared with oncoming traffic
# lane changes, per lane moved across on an edge shorter than CHANGE_ROOM, or beyond the
# first on one edge: a tie-breaker (below ``lane_change.SAME_PLAN``) that puts the plan's
# changes one lane per edge onto edges long enough to wait on for a gap
POOR_CHANGE_COST = 0.05
# lane changes: of a move into a lane shared with oncoming traffic on an edge shorter than
# CHANGE_ROOM, a fixed move that nothing checks against the cars coming on along that lane
# (a fleet car that made it on Berlin's 16 m 178028203#2 for its left turn was hit head-on
# there, fleet share 0.5, seed 3): the plan enters such a lane from an edge long enough to
# change on it where the gaps allow (``backend.ONCOMING_TIME``), or through a junction
# already on it, wherever the route allows
SHARED_MOVE_COST = 10.0
# m: shorter edges keep the centre-line's fixed move. The same edges as ``lane_change``'s
# rule for a change made on gaps (HOLD_MIN of edge before the fixed move starts at a tenth
# of an edge under 50 m, ``_change_span``): a test holds the two together
CHANGE_ROOM = 40.0
# m of the edge before the start of a planned change's fixed move: the car waiting for its
# gap (``lane_change.LanePlan``, its CoG HOLD_MARGIN before that start) has the 3 m ego's
# rear off the junction (a longer car waits further on, ``lane_change.WAIT_REAR_CLEARANCE``);
# on shorter stretches the fixed move is kept (on the edges under
# CHANGE_ROOM, as the lane plan's cost assumes: a test holds the two together)
HOLD_MIN = 4.0
# m: a change to the right waits this much earlier than one to the left on the same edge,
# so that two cars swapping lanes do not wait alongside, each in the other's gap: a car's
# length (5 m) and a gap beyond the one a standing follower needs (SUMO's 2.5 m minimum
# gap, 2.5 m to spare). Waiting at the same place, two fleet cars stood side by side on
# R4e3 for 300 s (penetration study, share 1.0, density 40, seed 4); staggered, the
# left-changer changes ahead of the other, which changes behind it. The right-changer's
# wait comes earlier (``lane_change.LanePlan``), as far as HOLD_MIN allows; on edges under
# 68 m, where that is not far enough, the left-changer's fixed move begins later
# (``_change_span``): with only the right-changer's wait moved, on the 52 m Dne6 the two
# stood 1.7 m apart, the queue behind them back through d7, until the run ended stuck
# (penetration study, share 1.0, density 120, seeds 4 and 5). The price, not yet measured:
# on edges under about 102 m the right-changer's wait moves into the first
# ``lane_change.START_MARGIN`` m, which lets such a change begin there. Kept out of them
# instead, the wait lay just past START_MARGIN, too near to change at speed: the default
# barcelona_grid run braked to 1 m/s on R1w0 for it, missed a green and did not finish in
# its 1500 s (and where the wait lay at START_MARGIN exactly, the car stood a little short
# of it, held back by START_MARGIN, for good)
SWAP_STAGGER = 10.0
STANDING_GAP = 2.5  # m between standing cars (SUMO's default minGap)
DEFAULT_VCLASS = "passenger"  # SUMO's vehicle class of the ego unless the scenario says
ROOM_REACH = 4.0  # m: the road's width beside the centre-line is looked for this far
# m: the lanes' ground is closed (widened, then narrowed) by this much, which fills the
# seams and wedges where lanes meet at a slight angle and keeps every curve wider than it
ROOM_CLOSING = 0.25


@cache
def read_net(path: Path):
    """The whole network with internal lanes (cached per path); NetworkError when unreadable.
    A run of one ego reads only its route's neighbourhood (``net_file``)."""
    net = parse_net(path, path)
    if not net.getEdges(withInternal=False):
        raise NetworkError(f"{path}: key 'network': the network has no edges")
    return net


def parse_net(path: Path, named: Path):
    """sumolib's network of the file ``path`` with internal lanes; NetworkError naming the
    user's file ``named`` when it cannot be read."""
    import xml.sax

    import sumolib

    try:
        return sumolib.net.readNet(str(path), withInternal=True)
    except (OSError, xml.sax.SAXException, ValueError, KeyError, IndexError) as exc:
        raise NetworkError(f"{named}: key 'network': cannot read the SUMO network "
                           f"({type(exc).__name__}: {str(exc).splitlines()[0][:120]})") from None


@dataclass(frozen=True)
class Centerline:
    """Points (x, y) [m] along the route and, per point, the lane it lies on."""

    points: np.ndarray  # (N, 2)
    speed_limits: np.ndarray  # (N,) m/s
    edges: tuple[str, ...]  # (N,) edge or internal edge ID
    lanes: tuple[int, ...]  # (N,) lane index
    signals: tuple[int, ...]  # (N,) index into ``lights`` from a stop line on, -1 elsewhere
    lights: tuple[tuple[str, int], ...]  # (traffic-light ID, link index) per signal passed
    # (N, 2) m, when called: how far the road of the ego's direction reaches to the left and
    # to the right of each point (``road_room``: within the lanes the line runs on, or with
    # ``beside`` true also over the other lanes of its direction); None: not known (no room
    # beside the line). A function because only a corner that smoothing would cut too far
    # needs it, and most routes have none: the shapely work was a third of a fleet
    # vehicle's joining (barcelona_grid, fleet of 30)
    room: Callable[[bool], np.ndarray] | None = None
    # (N,) per point: it lies in a junction (on a connection's internal lanes); None: not known
    in_junction: np.ndarray | None = None


def allowed_lanes(edge, vclass: str) -> list[int]:
    """Indices of the lanes of ``edge`` that vehicles of class ``vclass`` may use."""
    return [lane.getIndex() for lane in edge.getLanes() if lane.allows(vclass)]


def shared_lane(edge) -> int:
    """Index of the lane of ``edge`` shared with oncoming traffic (the leftmost lane of a
    bidirectional edge: SUMO's bidi edges overlap there), or -1."""
    return edge.getLaneNumber() - 1 if edge.getBidi() is not None else -1


def _connections(net, a: str, b: str, vclass: str):
    """The connections from edge ``a`` to edge ``b`` that ``vclass`` may use (lanes too)."""
    return net.getEdge(a).getAllowedOutgoing(vclass).get(net.getEdge(b), [])


def _edge_exists(net, edge: str) -> None:
    if not net.hasEdge(edge):
        raise RouteError(f"edge '{edge}' is not in the network")


def check_route(net, edges: list[str], vclass: str = DEFAULT_VCLASS) -> None:
    """RouteError unless every edge exists and allows ``vclass`` and each leads to the next
    by a connection ``vclass`` may use."""
    if not edges:
        raise RouteError("the route is empty")
    for edge in edges:
        _edge_exists(net, edge)
        if not net.getEdge(edge).allows(vclass):
            raise RouteError(f"edge '{edge}' has no lane that vehicle class '{vclass}' may "
                             f"use ({_permissions(net.getEdge(edge))})")
    for a, b in itertools.pairwise(edges):
        if net.getEdge(b) not in net.getEdge(a).getOutgoing():
            raise RouteError(f"edge '{a}' does not lead to '{b}' (route not connected)")
        if not _connections(net, a, b, vclass):
            raise RouteError(f"edge '{a}' leads to '{b}' by no connection that vehicle class "
                             f"'{vclass}' may use")


def _permissions(edge) -> str:
    allowed = sorted({c for lane in edge.getLanes() for c in lane.getPermissions()})
    return "allows " + (", ".join(allowed) if allowed else "nothing")


def _search(net, origin, goal, vclass: str, turnarounds: bool) -> list[str]:
    """Shortest path (by edge length, Dijkstra) from edge ``origin`` to ``goal`` over
    connections ``vclass`` may use; without turnarounds (direction 't') unless asked."""
    best = {origin: origin.getLength()}
    previous: dict = {}
    heap = [(origin.getLength(), origin.getID(), origin)]
    while heap:
        cost, _, edge = heapq.heappop(heap)
        if edge is goal:
            path = [edge]
            while path[-1] is not origin:
                path.append(previous[path[-1]])
            return [e.getID() for e in reversed(path)]
        if cost > best[edge]:
            continue
        for nxt, conns in edge.getAllowedOutgoing(vclass).items():
            if not turnarounds and all(c.getDirection() == "t" for c in conns):
                continue
            total = cost + nxt.getLength()
            if total < best.get(nxt, math.inf):
                best[nxt], previous[nxt] = total, edge
                heapq.heappush(heap, (total, nxt.getID(), nxt))
    return []


def shortest_route(net, origin: str, destination: str,
                   vclass: str = DEFAULT_VCLASS) -> list[str]:
    """The shortest route for ``vclass``, avoiding turnarounds where another way exists."""
    for edge in (origin, destination):
        _edge_exists(net, edge)
        check_route(net, [edge], vclass)
    a, b = net.getEdge(origin), net.getEdge(destination)
    route = _search(net, a, b, vclass, False) or _search(net, a, b, vclass, True)
    if not route:
        raise RouteError(f"no route from '{origin}' to '{destination}' for vehicle class "
                         f"'{vclass}'")
    return route


def random_route(net, rng: np.random.Generator, min_length: float,
                 vclass: str = DEFAULT_VCLASS,
                 drivable: Callable[[list[str]], bool] | None = None,
                 attempts: int = 200) -> list[str]:
    """A route of at least ``min_length`` m between random edges ``vclass`` may use,
    without turnarounds, and ``drivable`` when given; chosen by ``rng``."""
    edges = sorted((e for e in net.getEdges(withInternal=False) if e.allows(vclass)),
                   key=lambda e: e.getID())
    if len(edges) < 2:
        raise RouteError(f"the network has fewer than two edges for vehicle class '{vclass}'")
    for _ in range(attempts):
        a, b = rng.choice(len(edges), size=2, replace=False)
        route = _search(net, edges[a], edges[b], vclass, False)
        if (route and sum(net.getEdge(e).getLength() for e in route) >= min_length
                and (drivable is None or drivable(route))):
            return route
    raise RouteError(f"found no drivable route of at least {min_length:.0f} m for vehicle "
                     f"class '{vclass}' in {attempts} tries")


@dataclass(frozen=True)
class _LaneCosts:
    """The lane plan's dynamic programme over a route (see ``choose_lanes``)."""

    usable: list[list[int]]  # per edge, the lanes the vehicle class may use
    links: list[list[tuple[int, int]]]  # per edge but the last, (lane, next edge's lane)
    enter: list[list[float]]  # changes still needed entering edge k on lane j
    leave: list[list[float]]  # changes still needed leaving edge k by lane i
    shared: list[int]  # per edge, the lane shared with oncoming traffic (-1: none)
    last: int  # the lane the last edge is left by
    short: list[bool]  # per edge, shorter than CHANGE_ROOM

    def cost(self, k: int, i: int) -> float:
        """Of driving edge ``k`` on lane ``i``, in lane changes (a shared lane costs)."""
        return SHARED_LANE_COST if i == self.shared[k] else 0.0

    def move(self, k: int, j: int, i: int) -> float:
        """Of moving from lane ``j`` to lane ``i`` on edge ``k``, in lane changes (a poor
        place costs POOR_CHANGE_COST more per lane, a fixed move into the shared lane
        SHARED_MOVE_COST: see there)."""
        n = abs(j - i)
        blind = SHARED_MOVE_COST if self.short[k] and n and i == self.shared[k] else 0.0
        return n + POOR_CHANGE_COST * (n if self.short[k] else max(n - 1, 0)) + blind


def _lane_costs(net, edges: list[str], vclass: str) -> _LaneCosts:
    """The backwards DP of ``choose_lanes``."""
    n = len(edges)
    lanes = [net.getEdge(e).getLaneNumber() for e in edges]
    usable = [allowed_lanes(net.getEdge(e), vclass) for e in edges]
    inf = float("inf")
    leave = [[inf] * lanes[k] for k in range(n)]
    last = usable[-1][min(1, len(usable[-1]) - 1)]
    leave[-1] = [abs(i - last) * 1e-3 if i in usable[-1] else inf for i in range(lanes[-1])]
    enter = [[inf] * lanes[k] for k in range(n)]
    links = [_lane_links(net, edges[k], edges[k + 1], usable[k], usable[k + 1], vclass)
             for k in range(n - 1)]
    dp = _LaneCosts(usable, links, enter, leave,
                    [shared_lane(net.getEdge(e)) for e in edges], last,
                    [net.getEdge(e).getLength() < CHANGE_ROOM for e in edges])

    def fill_enter(k: int) -> None:
        for j in usable[k]:
            enter[k][j] = dp.cost(k, j) + min(dp.move(k, j, i) + dp.cost(k, i) + leave[k][i]
                                              for i in usable[k])

    fill_enter(n - 1)
    for k in range(n - 2, -1, -1):
        for i, j in links[k]:
            leave[k][i] = min(leave[k][i], enter[k + 1][j])
        fill_enter(k)
    return dp


def choose_lanes(net, edges: list[str], vclass: str = DEFAULT_VCLASS,
                 first_lane: int | None = None) -> list[tuple[int, int]]:
    """Per edge, (entry lane, lane to leave by), minimising the lane changes (backwards DP)
    over the lanes and connections ``vclass`` may use; a lane shared with oncoming traffic
    costs SHARED_LANE_COST per edge, so the plan keeps off it until a turn needs it; a
    change on an edge shorter than CHANGE_ROOM, or across more than one lane on one edge,
    costs POOR_CHANGE_COST more per lane, so among plans with as many changes the plan
    changes one lane per edge on edges long enough to wait on for a gap (the ego makes such
    changes where the gaps allow, ``lane_change``; on the 16 m chamfer edges of a city
    grid it could not). Ties are broken by staying: a change comes on the last such edge
    before it is needed, not blocks ahead, in the turning traffic's lane.
    ``first_lane``: the lane the first edge is entered by (default: the best one).

    The last edge is left by its rightmost-but-one allowed lane when it has several (a lane
    that the background traffic turning right does not need), else by its allowed lane.
    """
    dp = _lane_costs(net, edges, vclass)
    usable, enter, leave, links = dp.usable, dp.enter, dp.leave, dp.links
    chosen = []
    entry = first_lane if first_lane is not None else min(
        usable[0], key=lambda j: (enter[0][j], abs(j - dp.last)))
    for k in range(len(edges)):
        exit_lane = min(usable[k], key=lambda i: (dp.move(k, entry, i) + dp.cost(k, i)
                                                  + leave[k][i], abs(entry - i)))
        chosen.append((entry, exit_lane))
        if k + 1 < len(edges):
            options = [j for i, j in links[k] if i == exit_lane]
            entry = min(options, key=lambda j: (enter[k + 1][j], abs(j - exit_lane)))
    return chosen


def through_lanes(net, edges: list[str], vclass: str = DEFAULT_VCLASS) -> dict[int, float]:
    """The lanes of ``edges[0]`` that lead along the route with no lane change on that
    edge (a connection to the next edge that the plan from that lane takes; every allowed
    lane on the last edge), each with the lane changes the rest of the route then needs."""
    dp = _lane_costs(net, edges, vclass)

    def plan(i: int, e: int) -> float:  # changes from lane i of edges[0], left by lane e
        return dp.move(0, i, e) + dp.cost(0, e) + dp.leave[0][e]

    return {i: plan(i, i) for i in dp.usable[0]
            if plan(i, i) < float("inf") and plan(i, i) <= min(plan(i, e) for e in dp.usable[0])}


def continuations(net, a: str, b: str,
                  vclass: str = DEFAULT_VCLASS) -> dict[int, tuple[str, str, float]]:
    """Per lane index of edge ``a`` with a connection to edge ``b``: that lane's ID, the
    ID of the lane of ``b`` it leads to (the nearest by index if several) and that lane's
    length [m]."""
    found: dict[int, tuple[str, str, float]] = {}
    for c in sorted(_connections(net, a, b, vclass),
                    key=lambda c: abs(c.getFromLane().getIndex() - c.getToLane().getIndex())):
        lane = c.getToLane()
        found.setdefault(c.getFromLane().getIndex(),
                         (c.getFromLane().getID(), lane.getID(), float(lane.getLength())))
    return found


def _lane_links(net, a: str, b: str, lanes_a: list[int], lanes_b: list[int],
                vclass: str) -> list[tuple[int, int]]:
    """(lane of ``a``, lane of ``b``) pairs the ego may drive from ``a`` into ``b``: the
    connections, except at a turnaround, which is driven from the outermost (rightmost)
    allowed lane into the outermost one, using the whole width of the road."""
    if is_turnaround(net, a, b, vclass):
        return [(lanes_a[0], lanes_b[0])]
    return [(c.getFromLane().getIndex(), c.getToLane().getIndex())
            for c in _connections(net, a, b, vclass)]


def path_offsets(net, edges: list[str], x: np.ndarray, y: np.ndarray,
                 vclass: str = DEFAULT_VCLASS) -> np.ndarray:
    """Distance [m] of each point (x, y) from the nearest centre-line of the road the route
    gives it: the lanes of its edges that ``vclass`` may use and every internal lane of the
    junctions it passes (the junction area a driver may use)."""
    import shapely

    lines = [lane.getShape() for e in edges for lane in net.getEdge(e).getLanes()
             if lane.allows(vclass)]
    for edge in _junction_edges(net, edges):
        lines += [lane.getShape() for lane in edge.getLanes() if lane.allows(vclass)]
    road = shapely.MultiLineString([line for line in lines if len(line) > 1])
    return shapely.distance(road, shapely.points(np.asarray(x), np.asarray(y)))


def _junction_edges(net, edges: list[str]) -> list:
    """The internal edges of the junctions the route ``edges`` passes (all of them, not only
    the ones of its own connections)."""
    nodes = {net.getEdge(e).getToNode().getID() for e in edges[:-1]}
    return [edge for edge in net.getEdges(withInternal=True)
            if edge.getFunction() == "internal" and edge.getID()[1:].rsplit("_", 1)[0] in nodes]


def route_area(net, edges: list[str]) -> frozenset[str]:
    """IDs of the edges SUMO may report the ego on while it keeps to its route ``edges``:
    those edges and the internal edges of their connections (SUMO's own test of a lane on
    the route: it comes from one route edge and leads to the next). On any other edge, a
    foe's internal lane in a junction of the route included, moveToXY without keepRoute
    bit 1 replaces the ego's route (``ApiBackend._keep_route`` puts it back)."""
    internal = {lane.getEdge().getID() for a, b in itertools.pairwise(edges)
                for conn in net.getEdge(a).getConnections(net.getEdge(b))
                for lane in via_lanes(net, conn)}
    return frozenset(edges) | internal


def _resample(shape: Sequence[tuple[float, float]] | np.ndarray,
              spacing: float) -> np.ndarray:
    pts = np.asarray(shape, dtype=float)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate(([0.0], np.cumsum(seg)))
    n = max(2, math.ceil(s[-1] / spacing) + 1)
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])])


def _change_span(length: float, leftward: bool = False) -> tuple[float, float]:
    """(start from the edge's start, length) [m] of the centre-line's lane change on an edge
    whose lanes are ``length`` m long: up to LANE_CHANGE_LENGTH, centred on the edge; a
    change one lane to the left (``leftward``) on an edge of at least CHANGE_ROOM begins
    no earlier than HOLD_MIN + SWAP_STAGGER, and ends where the centred one would."""
    change = min(LANE_CHANGE_LENGTH, 0.8 * length)
    start = 0.5 * (length - change)
    if leftward and length >= CHANGE_ROOM and start < HOLD_MIN + SWAP_STAGGER:
        change -= HOLD_MIN + SWAP_STAGGER - start
        start = HOLD_MIN + SWAP_STAGGER
    return start, change


def planned_change_start(net, edge: str, lanes: tuple[int, int]) -> float:
    """Where [m from the start of ``edge``] the centre-line's change between its ``lanes``
    (entry, exit) begins (``_lane_change``)."""
    shapes = [np.asarray(net.getEdge(edge).getLane(i).getShape(), dtype=float) for i in lanes]
    return _change_span(min(float(np.hypot(*np.diff(s, axis=0).T).sum()) for s in shapes),
                        lanes[1] == lanes[0] + 1)[0]


def _lane_change(from_shape, to_shape, spacing: float, leftward: bool = False) -> np.ndarray:
    """Points along an edge moving from one lane to a parallel one (cosine blend;
    ``leftward``: one lane to the left, ``_change_span``)."""
    a = _resample(from_shape, spacing)
    b = _resample(to_shape, spacing)
    n = min(len(a), len(b))
    a, b = _resample(a, spacing * (len(a) - 1) / max(n - 1, 1))[:n], b[:n]
    a = a[:n]
    length = spacing * (n - 1)
    start, change = _change_span(length, leftward)
    s = np.linspace(0.0, length, n)
    w = np.clip((s - start) / max(change, 1e-9), 0.0, 1.0)
    w = 0.5 - 0.5 * np.cos(np.pi * w)
    return (1 - w)[:, None] * a + w[:, None] * b


def is_turnaround(net, a: str, b: str, vclass: str = DEFAULT_VCLASS) -> bool:
    """Edge ``a`` leads to ``b`` only by turning around (connection direction 't')."""
    conns = _connections(net, a, b, vclass)
    return bool(conns) and all(c.getDirection() == "t" for c in conns)


def _trim(pts: np.ndarray, start: float, end: float, spacing: float) -> np.ndarray:
    """``pts`` (spaced ``spacing`` m) without their first ``start`` and last ``end`` metres
    (at least two points are kept)."""
    n = len(pts)
    i = min(round(start / spacing), n - 2)
    j = max(n - round(end / spacing), i + 2)
    return pts[i:j]


def _half_turn(tail: np.ndarray, target: np.ndarray, spacing: float) -> np.ndarray:
    """A half circle from the last point of ``tail`` (its last two points give the heading)
    to ``target``, turning towards the side ``target`` lies on; its diameter is the gap."""
    start = tail[-1]
    heading = tail[-1] - tail[-2]
    centre = 0.5 * (start + target)
    radius = 0.5 * math.dist(start, target)
    side = 1.0 if heading[0] * (target - start)[1] - heading[1] * (target - start)[0] > 0 \
        else -1.0
    a0 = math.atan2(*(start - centre)[::-1])
    n = max(3, math.ceil(math.pi * radius / spacing) + 1)
    angles = a0 + side * np.linspace(0.0, math.pi, n)
    return centre + radius * np.column_stack((np.cos(angles), np.sin(angles)))


def route_centerline(net, edges: list[str], vclass: str = DEFAULT_VCLASS,
                     spacing: float = 0.5, first_lane: int | None = None) -> Centerline:
    """The centre-line of ``edges`` through the lanes and internal lanes ``vclass`` may use
    (see module doc), from ``first_lane`` of the first edge when given."""
    check_route(net, edges, vclass)
    lanes = choose_lanes(net, edges, vclass, first_lane)
    points: list[np.ndarray] = []
    speeds: list[np.ndarray] = []
    edge_ids: list[str] = []
    lane_ids: list[int] = []
    signals: list[int] = []
    lights: list[tuple[str, int]] = []
    stretches: list[int] = []  # per point: 2 k on edge k, 2 k + 1 in the junction after it
    taken: list = []  # the connection from edge k into edge k + 1

    def add(pts: np.ndarray, lane, signal: int = -1) -> None:
        if points and np.hypot(*(pts[0] - points[-1][-1])) < 1e-6:
            pts = pts[1:]
        if len(pts):
            stretches.extend([2 * k + (lane.getEdge().getFunction() == "internal")] * len(pts))
            points.append(pts)
            speeds.append(np.full(len(pts), lane.getSpeed()))
            edge_ids.extend([lane.getEdge().getID()] * len(pts))
            lane_ids.extend([lane.getIndex()] * len(pts))
            signals.extend([signal] * len(pts))

    signal = -1  # the signal of the connection just taken, for the lanes behind its stop line
    trim = 0.0  # m to leave out at the start of the next edge (after a turnaround)

    for k, edge_id in enumerate(edges):
        edge = net.getEdge(edge_id)
        entry, exit_lane = lanes[k]
        lane_in, lane_out = edge.getLane(entry), edge.getLane(exit_lane)
        if entry == exit_lane:
            pts = _resample(lane_in.getShape(), spacing)
        else:
            pts = _lane_change(lane_in.getShape(), lane_out.getShape(), spacing,
                               exit_lane == entry + 1)
        turn = k + 1 < len(edges) and is_turnaround(net, edge_id, edges[k + 1], vclass)
        radius = 0.0
        if turn:
            start_next = net.getEdge(edges[k + 1]).getLane(lanes[k + 1][0]).getShape()[0]
            radius = 0.5 * math.dist(pts[-1], start_next)
        add(_trim(pts, trim, radius, spacing), lane_out, signal)
        trim = radius
        if k + 1 == len(edges):
            break
        conns = _connections(net, edge_id, edges[k + 1], vclass)
        conn = conns[0] if turn else next(
            c for c in conns if c.getFromLane().getIndex() == exit_lane
            and c.getToLane().getIndex() == lanes[k + 1][0])
        taken.append(conn)
        signal = -1
        if conn.getTLSID():
            lights.append((conn.getTLSID(), conn.getTLLinkIndex()))
            signal = len(lights) - 1
        if turn:
            lane_next = net.getEdge(edges[k + 1]).getLane(lanes[k + 1][0])
            first = _trim(_resample(lane_next.getShape(), spacing), radius, 0.0, spacing)[0]
            via = net.getLane(conn.getViaLaneID()) if conn.getViaLaneID() else lane_out
            add(_half_turn(points[-1][-2:], first, spacing), via, signal)
            signal = -1
            continue
        for lane in via_lanes(net, conn):
            add(_resample(lane.getShape(), spacing), lane, signal)
        if conn.getViaLaneID():
            signal = -1  # the junction's own lanes carried it
    line, stretch = np.vstack(points), np.asarray(stretches)
    return Centerline(line, np.concatenate(speeds), tuple(edge_ids), tuple(lane_ids),
                      tuple(signals), tuple(lights),
                      cache(partial(road_room, net, edges, vclass, lanes, taken, line,
                                    stretch)), stretch % 2 == 1)


def via_lanes(net, conn) -> list:
    """The internal lanes a connection runs through, in order, split at internal stops (none
    without a via lane)."""
    lanes = []
    via = conn.getViaLaneID()
    while via:
        lane = net.getLane(via)
        lanes.append(lane)
        nxt = [o for o in lane.getOutgoing() if o.getToLane().getEdge().getFunction()
               == "internal" or o.getToLane().getID() == conn.getToLane().getID()]
        via = ""
        for o in nxt:
            to = o.getToLane()
            if to.getEdge().getFunction() == "internal":
                via = to.getID()
            elif o.getViaLaneID():
                via = o.getViaLaneID()
    return lanes


def _lane_area(lanes):
    """The ground the lanes cover: each lane's shape widened to its width (shapely),
    closed by ROOM_CLOSING."""
    import shapely

    ground = shapely.union_all([
        shapely.LineString(lane.getShape()).buffer(0.5 * lane.getWidth(), cap_style="flat")
        for lane in lanes if len(lane.getShape()) > 1])
    return ground.buffer(ROOM_CLOSING).buffer(-ROOM_CLOSING)


def road_room(net, edges: list[str], vclass: str, lanes: list[tuple[int, int]],
              taken: list, points: np.ndarray, stretches: np.ndarray,
              beside: bool) -> np.ndarray:
    """(N, 2) m: how far the road the ego may use in its own direction reaches to the left
    and to the right of each point (along the line's normal, at most ROOM_REACH m; 0 for a
    point off that road). On edge k (``stretches`` 2 k) that road is the lanes of edge k the
    line runs on (``lanes`` k: its lane in and out) and the internal lanes of the route's
    connections (``taken``) into and out of it; in the junction after edge k (2 k + 1) those
    internal lanes, the lanes of edges k and k + 1 the line runs on and the junction's own
    area (its shape: a driver swings wide into it at a tight corner, and SUMO maps a car
    there onto one of its internal lanes, all on the route's area). Not in it: the other
    lanes of the same direction, where a car swung out before or after a corner is a car
    on that lane for SUMO only once its front bumper is there, unseen by the drivers behind
    it there until then (penetration study, session 26: fleet cars swung out by up to 2 m
    were hit by cars on the lane beside, or inserted there); with ``beside`` they are in it
    (every lane of those edges ``vclass`` may use, and the internal lanes of every
    connection between them), for the corners that cannot be rounded without them. Never
    in it: the lanes of the opposite direction, where SUMO maps a car that swings out onto
    the oncoming edge (off its route), and every other edge."""
    import shapely

    if beside:
        used = [[lane for lane in net.getEdge(e).getLanes() if lane.allows(vclass)]
                for e in edges]
        turns = [[lane for c in _connections(net, edges[k], edges[k + 1], vclass)
                  for lane in via_lanes(net, c)] for k in range(len(edges) - 1)] + [[]]
    else:
        used = [[net.getEdge(e).getLane(i) for i in range(min(lanes[k]), max(lanes[k]) + 1)]
                for k, e in enumerate(edges)]
        turns = [via_lanes(net, conn) for conn in taken] + [[]]
    tangent = np.gradient(points, axis=0)
    normal = np.column_stack((-tangent[:, 1], tangent[:, 0]))
    normal /= np.maximum(np.hypot(normal[:, 0], normal[:, 1]), 1e-12)[:, None]
    room = np.zeros((len(points), 2))
    for stretch in np.unique(stretches):
        k, junction = divmod(int(stretch), 2)
        near = (used[k] + turns[k] + used[k + 1] if junction
                else used[k] + turns[k] + (turns[k - 1] if k else []))
        area = _lane_area(near)
        if junction:
            shape = net.getEdge(edges[k]).getToNode().getShape()
            if len(shape) > 2:
                area = area.union(shapely.Polygon(shape).buffer(0))
        at = np.flatnonzero(stretches == stretch)
        inside = shapely.covers(area, shapely.points(points[at]))
        for side, sign in enumerate((1.0, -1.0)):
            room[at, side] = np.where(inside, _reach(area, points[at],
                                                     sign * normal[at]), 0.0)
    return room


def _reach(area, points: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Distance [m] from each point (inside ``area``) along its unit direction to the
    edge of ``area``, at most ROOM_REACH."""
    import shapely

    rays = shapely.linestrings(np.stack((points, points + ROOM_REACH * directions), axis=1))
    crossings = shapely.intersection(rays, area.boundary)
    reach = shapely.distance(shapely.points(points), crossings)
    return np.where(np.isnan(reach), ROOM_REACH, np.minimum(reach, ROOM_REACH))


BESIDE_MOUTH = 5.0  # m of a lane from its start (``lanes_beside``)


class LaneBeside(NamedTuple):
    """A lane of a route edge that the car's front bumper runs over where the path runs
    between that edge's lanes (``lanes_beside``): from ``s_from`` to ``s_to`` (arc lengths of
    the front bumper on the path, m), the lane's start beside the path at arc length
    ``s_origin`` (a position on the lane is about that far along the path)."""

    lane_id: str
    length: float  # m, of the lane
    s_from: float
    s_to: float
    s_origin: float


def standing_overhang(net, path, front: float, length: float, width: float,
                      gap: float = STANDING_GAP) -> float:
    """Largest overhang [m] over its lane of a body ``length`` m long and ``width`` m wide,
    its CoG ``front`` m behind the front bumper on ``path`` and heading along it, where the
    car may stand before a junction: the front bumper at the end of the last lane the path
    runs on before each junction, or as far back as one car more and a standing gap of
    ``gap`` m, the CoG on that lane's edge (where SUMO's cars stand for a light, a foe or a
    queue, each on one lane). 0 within the lane."""
    import shapely

    worst, p = 0.0, path.path
    labels = path.labels_at(p.s)
    corners = [(front, 1), (front, -1), (front - length, 1), (front - length, -1)]
    for j in range(1, len(labels)):
        if not (labels[j][0].startswith(":") and not labels[j - 1][0].startswith(":")):
            continue
        edge_id, index = labels[j - 1]
        lane = net.getEdge(edge_id).getLane(index)
        line = shapely.LineString(lane.getShape())
        near = (p.s >= p.s[j] - front - length - gap) & (p.s <= p.s[j] - front)
        for k in np.flatnonzero(near).tolist():
            if labels[k][0] != edge_id:  # on an edge too short to stand on
                continue
            c, s = math.cos(p.heading[k]), math.sin(p.heading[k])
            for along, side in corners:
                lat = 0.5 * width * side
                corner = shapely.Point(p.x[k] + along * c - lat * s, p.y[k] + along * s + lat * c)
                worst = max(worst, line.distance(corner) - 0.5 * lane.getWidth())
    return worst


def lanes_beside(net, path, front: float, width: float) -> list[LaneBeside]:
    """The lanes beside of ``path`` (a ReferencePath; the front bumper ``front`` m ahead of
    the CoG, the car ``width`` m wide; see LaneBeside). On an edge the path runs on where
    the corridor (the lane's width and the car's) of a lane other than the path's own holds
    the front bumper, on that edge or in the junction before it: every lane whose corridor
    holds it from its first BESIDE_MOUTH m on (the bumper comes onto it out of the junction,
    not by a lane change on the edge, whose target lane is the lane plan's to watch). SUMO
    reports a car on such a lane only once the bumper is on it, and its leader is then not
    a car there: the ego, rounding a 135 deg corner over the mouth of the lane beside its
    own, ran into a fleet car standing at its start (penetration study, share 0.3, density
    120, seed 1, :d11_3 onto Dne10_1)."""
    from sumo_lpv.planning.path import nearest_on_polyline

    p = path.path
    s = p.s + front
    labels = path.labels_at(s)
    edges = np.array([e for e, _ in labels])
    indices = np.array([i for _, i in labels])
    bumpers_x, bumpers_y = p.x + front * np.cos(p.heading), p.y + front * np.sin(p.heading)
    internal = np.char.startswith(edges, ":")
    found = []
    for edge_id in dict.fromkeys(e for e in edges if not e.startswith(":")):
        on = np.flatnonzero(edges == edge_id)
        first = int(on[0])
        while first > 0 and internal[first - 1]:  # the junction before it
            first -= 1
        span = np.arange(first, int(on[-1]) + 1)
        runs = []  # per lane: (lane, its length, where the bumper is along it, in its corridor)
        beside = False
        for lane in net.getEdge(edge_id).getLanes():
            shape = np.asarray(lane.getShape(), dtype=float)
            length = float(np.hypot(*np.diff(shape, axis=0).T).sum())  # m, as drawn
            at, off = nearest_on_polyline(bumpers_x[span], bumpers_y[span],
                                          shape[:, 0].copy(), shape[:, 1].copy())
            near = (off < 0.5 * (lane.getWidth() + width)) & (at > 0.0) & (at < length)
            own = (edges[span] == edge_id) & (indices[span] == lane.getIndex())
            beside |= bool((near & ~own).any())
            runs.append((lane, length, at, np.flatnonzero(near)))
        if not beside:
            continue  # the bumper keeps to the path's own lane: SUMO's leader is the one
        # it runs between lanes here: every lane it runs over, its own too (where the path
        # changes lanes, its label is the lane it changes to from the edge's start on)
        for lane, length, at, over in runs:
            if len(over) and at[over[0]] <= BESIDE_MOUTH:
                found.append(LaneBeside(lane.getID(), length,
                                        float(s[span[over[0]]]), float(s[span[over[-1]]]),
                                        float(s[span[over[0]]] - at[over[0]])))
    return found
