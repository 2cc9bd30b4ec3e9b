"""Reading SUMO networks (sumolib): route checks, lane choice and the route's centre-line.

The centre-line runs through the lanes and the internal junction lanes of the route. Lanes
are chosen backwards so that consecutive connections share a lane; where the route needs
another lane, the line moves across smoothly (a lane change over up to ``LANE_CHANGE_LENGTH``
metres of the edge), never with a lateral jump. Where a traffic light controls the
connection into the next edge, the points from the stop line on carry that signal
(traffic-light ID and link index), so the ego finds its stop lines and its signal states on
its own path.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from sumo_lpv.errors import NetworkError, RouteError

LANE_CHANGE_LENGTH = 40.0  # m


@cache
def read_net(path: Path):
    """The network with internal lanes (cached per path); NetworkError when unreadable."""
    import xml.sax

    import sumolib

    try:
        net = sumolib.net.readNet(str(path), withInternal=True)
    except (OSError, xml.sax.SAXException, ValueError, KeyError, IndexError) as exc:
        raise NetworkError(f"{path}: key 'network': cannot read the SUMO network "
                           f"({type(exc).__name__}: {str(exc).splitlines()[0][:120]})") from None
    if not net.getEdges(withInternal=False):
        raise NetworkError(f"{path}: key 'network': the network has no edges")
    return net


@dataclass(frozen=True)
class Centerline:
    """Points (x, y) [m] along the route and, per point, the lane it lies on."""

    points: np.ndarray  # (N, 2)
    speed_limits: np.ndarray  # (N,) m/s
    edges: tuple[str, ...]  # (N,) edge or internal edge ID
    lanes: tuple[int, ...]  # (N,) lane index
    signals: tuple[int, ...]  # (N,) index into ``lights`` from a stop line on, -1 elsewhere
    lights: tuple[tuple[str, int], ...]  # (traffic-light ID, link index) per signal passed


def check_route(net, edges: list[str]) -> None:
    """RouteError unless every edge exists and each leads to the next."""
    if not edges:
        raise RouteError("the route is empty")
    for edge in edges:
        if not net.hasEdge(edge):
            raise RouteError(f"edge '{edge}' is not in the network")
    for a, b in itertools.pairwise(edges):
        if net.getEdge(b) not in net.getEdge(a).getOutgoing():
            raise RouteError(f"edge '{a}' does not lead to '{b}' (route not connected)")


def shortest_route(net, origin: str, destination: str) -> list[str]:
    for edge in (origin, destination):
        if not net.hasEdge(edge):
            raise RouteError(f"edge '{edge}' is not in the network")
    path, _ = net.getShortestPath(net.getEdge(origin), net.getEdge(destination))
    if not path:
        raise RouteError(f"no route from '{origin}' to '{destination}'")
    return [e.getID() for e in path]


def random_route(net, rng: np.random.Generator, min_length: float,
                 attempts: int = 200) -> list[str]:
    """A route of at least ``min_length`` m between random edges, chosen by ``rng``."""
    edges = sorted((e for e in net.getEdges(withInternal=False) if e.allows("passenger")),
                   key=lambda e: e.getID())
    for _ in range(attempts):
        a, b = rng.choice(len(edges), size=2, replace=False)
        path, _ = net.getShortestPath(edges[a], edges[b])
        if path and sum(e.getLength() for e in path) >= min_length:
            return [e.getID() for e in path]
    raise RouteError(f"found no route of at least {min_length:.0f} m in {attempts} tries")


def _connections(net, a: str, b: str):
    return net.getEdge(a).getOutgoing().get(net.getEdge(b), [])


def choose_lanes(net, edges: list[str]) -> list[tuple[int, int]]:
    """Per edge, (entry lane, lane to leave by), minimising the lane changes (backwards DP).

    The last edge is left by its rightmost-but-one lane when it has several (a lane that
    the background traffic turning right does not need), else by lane 0.
    """
    n = len(edges)
    lanes = [net.getEdge(e).getLaneNumber() for e in edges]
    inf = float("inf")
    # leave[k][i]: lane changes still needed when leaving edge k by lane i
    leave = [[inf] * lanes[k] for k in range(n)]
    last = min(1, lanes[-1] - 1)
    leave[-1] = [abs(i - last) * 1e-3 for i in range(lanes[-1])]
    # enter[k][j]: changes needed when entering edge k on lane j (change on k, then leave)
    enter = [[inf] * lanes[k] for k in range(n)]

    def fill_enter(k):
        for j in range(lanes[k]):
            enter[k][j] = min(abs(j - i) + leave[k][i] for i in range(lanes[k]))

    fill_enter(n - 1)
    for k in range(n - 2, -1, -1):
        for c in _connections(net, edges[k], edges[k + 1]):
            i, j = c.getFromLane().getIndex(), c.getToLane().getIndex()
            leave[k][i] = min(leave[k][i], enter[k + 1][j])
        fill_enter(k)
    chosen = []
    entry = min(range(lanes[0]), key=lambda j: (enter[0][j], abs(j - last)))
    for k in range(n):
        exit_lane = min(range(lanes[k]), key=lambda i: (abs(entry - i) + leave[k][i],
                                                        abs(entry - i)))
        chosen.append((entry, exit_lane))
        if k + 1 < n:
            options = [c.getToLane().getIndex() for c in _connections(net, edges[k], edges[k + 1])
                       if c.getFromLane().getIndex() == exit_lane]
            entry = min(options, key=lambda j: (enter[k + 1][j], abs(j - exit_lane)))
    return chosen


def _resample(shape: Sequence[tuple[float, float]] | np.ndarray,
              spacing: float) -> np.ndarray:
    pts = np.asarray(shape, dtype=float)
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate(([0.0], np.cumsum(seg)))
    n = max(2, math.ceil(s[-1] / spacing) + 1)
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])])


def _lane_change(from_shape, to_shape, spacing: float) -> np.ndarray:
    """Points along an edge moving from one lane to a parallel one (cosine blend)."""
    a = _resample(from_shape, spacing)
    b = _resample(to_shape, spacing)
    n = min(len(a), len(b))
    a, b = _resample(a, spacing * (len(a) - 1) / max(n - 1, 1))[:n], b[:n]
    a = a[:n]
    length = spacing * (n - 1)
    change = min(LANE_CHANGE_LENGTH, 0.8 * length)
    start = 0.5 * (length - change)
    s = np.linspace(0.0, length, n)
    w = np.clip((s - start) / max(change, 1e-9), 0.0, 1.0)
    w = 0.5 - 0.5 * np.cos(np.pi * w)
    return (1 - w)[:, None] * a + w[:, None] * b


def route_centerline(net, edges: list[str], spacing: float = 0.5) -> Centerline:
    """The centre-line of ``edges`` through lanes and internal lanes (see module doc)."""
    check_route(net, edges)
    lanes = choose_lanes(net, edges)
    points: list[np.ndarray] = []
    speeds: list[np.ndarray] = []
    edge_ids: list[str] = []
    lane_ids: list[int] = []
    signals: list[int] = []
    lights: list[tuple[str, int]] = []

    def add(pts: np.ndarray, lane, signal: int = -1) -> None:
        if points and np.hypot(*(pts[0] - points[-1][-1])) < 1e-6:
            pts = pts[1:]
        if len(pts):
            points.append(pts)
            speeds.append(np.full(len(pts), lane.getSpeed()))
            edge_ids.extend([lane.getEdge().getID()] * len(pts))
            lane_ids.extend([lane.getIndex()] * len(pts))
            signals.extend([signal] * len(pts))

    signal = -1  # the signal of the connection just taken, for the lanes behind its stop line

    for k, edge_id in enumerate(edges):
        edge = net.getEdge(edge_id)
        entry, exit_lane = lanes[k]
        lane_in, lane_out = edge.getLane(entry), edge.getLane(exit_lane)
        if entry == exit_lane:
            add(_resample(lane_in.getShape(), spacing), lane_in, signal)
        else:
            add(_lane_change(lane_in.getShape(), lane_out.getShape(), spacing), lane_out, signal)
        if k + 1 == len(edges):
            break
        entry_next = lanes[k + 1][0]
        conn = next(c for c in _connections(net, edge_id, edges[k + 1])
                    if c.getFromLane().getIndex() == exit_lane
                    and c.getToLane().getIndex() == entry_next)
        signal = -1
        if conn.getTLSID():
            lights.append((conn.getTLSID(), conn.getTLLinkIndex()))
            signal = len(lights) - 1
        via = conn.getViaLaneID()
        while via:
            lane = net.getLane(via)
            add(_resample(lane.getShape(), spacing), lane, signal)
            nxt = [o for o in lane.getOutgoing() if o.getToLane().getEdge().getFunction()
                   == "internal" or o.getToLane().getID() == conn.getToLane().getID()]
            via = ""
            for o in nxt:
                to = o.getToLane()
                if to.getEdge().getFunction() == "internal":
                    via = to.getID()
                elif o.getViaLaneID():
                    via = o.getViaLaneID()
        if conn.getViaLaneID():
            signal = -1  # the junction's own lanes carried it
    return Centerline(np.vstack(points), np.concatenate(speeds), tuple(edge_ids),
                      tuple(lane_ids), tuple(signals), tuple(lights))
