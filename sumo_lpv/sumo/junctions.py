"""The junctions of the ego's path as conflict areas, from the network, and the foes that
approach them, from SUMO (for ``planning.junction``, which decides).

Why the network's data and not ``vehicle.getJunctionFoes``: SUMO's foe list is built from
the approach information each SUMO-driven vehicle registers before a junction; a vehicle
placed with moveToXY does not register it the same way (eclipse-sumo/sumo issues 6140 and
6152: foes ignore a moveToXY ego when a light turns green), the list only covers foes SUMO
itself already knows of, and libsumo segfaults inside getJunctionFoes on one netgenerate
spider route (benchmarks/bench_parity.py). The network file says all the ego needs, once:
which links of a junction are foes and which one yields (the junction's ``<request>``
foes/response bits, read by sumolib), and where their internal lanes cross or merge with
the ego's own path (their shapes). At run time only lane occupancy, positions, speeds,
routes and signal states are read, which every vehicle has, remote-controlled or not.

A conflict area is the stretch of the ego's path whose points come within half the ego's
width plus half the foe lane's width of the foe link's internal lanes; the foe's side of it
is the stretch of its internal lanes nearest to those points. Foes are watched on the foe
link's internal lanes, its incoming lane and the lanes feeding that one, each counted only
when its route takes it over that link.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import shapely

from sumo_lpv.planning.junction import Approach, Area, Foe
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.sumo.backend import SumoBackend
from sumo_lpv.sumo.network import via_lanes

STOP_STATES = "rRyYu"  # a foe showing these stops (if it can: planning.junction)
LINK_STEP = 0.25  # m, between the points of a link of the incoming lane that are looked up
SIDE_CLEARANCE = 0.3  # m: a car on such a link nearer to the ego's corridor is ahead of it


class Watch(NamedTuple):
    """A lane where foes of one area come from: ``offset`` m from the lane's end to the
    foe's side of the area, and the edges its route must take next (none: any)."""

    lane: str
    offset: float
    then: tuple[str, ...]


class Conflict(NamedTuple):
    """One foe link's area on the ego's path (m, path arc length) and where its foes are."""

    enter: float
    exit: float
    foe_length: float  # m, of the area along the foe's way
    watches: tuple[Watch, ...]
    lane_speed: float  # m/s, of the foe's incoming lane
    signal: tuple[str, int] | None  # the foe link's (signal, link index)
    foe_yields: bool  # by the junction's response bits, signals aside


class SharedStart(NamedTuple):
    """A link that leaves the ego's incoming lane (the ego's own, or a turn it does not
    take): its internal lanes, where each ends along the link (m), and per point every
    LINK_STEP m along the link the path's arc length nearest to it (m) and its distance
    from the path (m)."""

    lanes: tuple[str, ...]
    ends: tuple[float, ...]
    path_s: np.ndarray
    off_path: np.ndarray


class Crossing(NamedTuple):
    """A junction on the path: ``key`` (junction ID and path arc), the path's entry and
    exit (m), the ego link's signal, the conflict areas and SUMO's internal stops on the
    ego's link (m: where its internal lane is split, e.g. a left turn's waiting place)."""

    key: str
    entry: float
    exit: float
    signal: tuple[str, int] | None
    conflicts: tuple[Conflict, ...]
    stops: tuple[float, ...] = ()
    shared_start: tuple[SharedStart, ...] = ()


def crossings(net, path: ReferencePath, ego_width: float) -> list[Crossing]:
    """The junctions of ``path`` with their conflict areas (sumolib network ``net``)."""
    s = path.path.s
    labels = [path.label(float(v)) for v in s]
    inside = np.array([edge.startswith(":") for edge, _ in labels])
    found = []
    k = 0
    while k < len(s):
        if not inside[k]:
            k += 1
            continue
        j = k
        while j < len(s) and inside[j]:
            j += 1
        if k > 0 and j < len(s):
            crossing = _crossing(net, path, labels, k, j, ego_width)
            if crossing is not None:
                found.append(crossing)
        k = j
    return found


def _crossing(net, path: ReferencePath, labels, k: int, j: int,
              ego_width: float) -> Crossing | None:
    """The junction whose internal lanes the path points k..j-1 follow."""
    node = net.getEdge(labels[k - 1][0]).getToNode()
    via = "{}_{}".format(*labels[k])
    conns = node.getConnections()
    ego = next((c for c in conns if c.getViaLaneID() == via), None)
    if ego is None or not node.hasFoes():
        return None
    ego_index = node.getLinkIndex(ego)
    xy = np.column_stack((path.path.x[k:j], path.path.y[k:j]))
    points = shapely.points(xy)
    s = path.path.s[k:j]
    conflicts = []
    for foe in conns:
        index = node.getLinkIndex(foe)
        if index < 0 or not foe.getViaLaneID() or not node.areFoes(ego_index, index):
            continue
        conflict = _conflict(net, node, ego, foe, points, s, ego_width)
        if conflict is not None:
            conflicts.append(conflict)
    entry, exit_ = float(path.path.s[k - 1]), float(path.path.s[j])
    splits = [float(s[i]) for i in range(1, j - k) if labels[k + i] != labels[k + i - 1]]
    through = shapely.LineString(np.column_stack((path.path.x[k - 1:j + 1],
                                                  path.path.y[k - 1:j + 1])))
    shared = tuple(_shared_start(net, c, through, entry) for c in conns
                   if c.getFromLane() == ego.getFromLane() and c.getViaLaneID())
    return Crossing(f"{node.getID()}@{entry:.0f}", entry, exit_, _signal(ego),
                    tuple(conflicts), tuple(splits), shared)


def _conflict(net, node, ego, foe, points, s: np.ndarray, ego_width: float) -> Conflict | None:
    lanes = via_lanes(net, foe)
    line = shapely.LineString(np.vstack([lane.getShape() for lane in lanes]))
    width = lanes[0].getWidth()
    near = shapely.distance(points, line) < 0.5 * (ego_width + width)
    if not near.any():
        return None
    along = shapely.line_locate_point(line, points[near])
    foe_enter, foe_exit = float(along.min()), float(along.max())
    watches = []
    start = 0.0
    for lane in lanes:
        start += shapely.LineString(lane.getShape()).length
        watches.append(Watch(lane.getID(), foe_enter - start, ()))
    incoming = foe.getFromLane()
    to = foe.getTo().getID()
    watches.append(Watch(incoming.getID(), foe_enter, (to,)))
    watches += _upstream(net, incoming, foe_enter, (incoming.getEdge().getID(), to))
    return Conflict(float(s[near].min()), float(s[near].max()), foe_exit - foe_enter,
                    tuple(watches), incoming.getSpeed(), _signal(foe),
                    node.forbids(ego, foe))


def _upstream(net, lane, offset: float, then: tuple[str, ...]) -> list[Watch]:
    """Where cars come from onto the foe's incoming ``lane`` (``offset`` m from its end to
    the area; ``then``: the edges they take next, ``lane``'s own first): the internal lanes
    of the junction before it, where a car crossing that junction would otherwise be
    unseen, and the lanes into that junction, each at its distance to the area. On
    barcelona_grid, whose grid junctions lie 16 m before the Diagonal's, a left-turner on
    the Diagonal's junction started from its internal stop while the oncoming car was
    inside the grid junction, 32 m from the area, and was hit (a fleet of share 1.0,
    density 40, 371 s). One junction back only: a route's neighbourhood
    (``net_file.RoutingGraph.neighbourhood``) holds those junctions whole, not the ones
    beyond."""
    found: list[Watch] = []
    at_start = offset + lane.getLength()
    for conn in lane.getIncomingConnections():
        up = conn.getFromLane()
        if up.getID().startswith(":"):
            continue
        vias = via_lanes(net, conn)
        reach = at_start
        for via in reversed(vias):
            found.append(Watch(via.getID(), reach, then))
            reach += via.getLength()
        if not vias:
            reach += math.dist(up.getShape()[-1], lane.getShape()[0])
        found.append(Watch(up.getID(), reach, then))
    return found


def _shared_start(net, conn, through, entry: float) -> SharedStart:
    """A link from the ego's incoming lane (``through``: the path's line across the
    junction, starting at arc length ``entry`` [m]).

    SUMO's ``getLeader`` follows the lanes SUMO has the ego on: a car that turns off onto
    another link drops out of it as soon as its front is on that link, while its rear may
    still stand in the ego's way; and where two links start alike, SUMO may have the ego on
    the other one, whose continuation does not hold the car ahead on the ego's own
    (barcelona_grid, density 120, seeds 4-6: the ego started behind a car waiting on a
    permissive left turn's second internal lane and hit it, the car going straight or
    turning too)."""
    lanes = via_lanes(net, conn)
    line = shapely.LineString(np.vstack([lane.getShape() for lane in lanes]))
    points = shapely.line_interpolate_point(
        line, np.arange(0.0, line.length + LINK_STEP, LINK_STEP))
    ends = np.cumsum([lane.getLength() for lane in lanes])
    return SharedStart(tuple(lane.getID() for lane in lanes), tuple(ends.tolist()),
                       entry + shapely.line_locate_point(through, points),
                       shapely.distance(points, through))


def _signal(conn) -> tuple[str, int] | None:
    return (conn.getTLSID(), conn.getTLLinkIndex()) if conn.getTLSID() else None


def foe_must_yield(conflict: Conflict, ego_state: str, foe_state: str) -> bool:
    """The foe must let the ego go first: its light stops it (``stopped_by_light``), the
    ego's major green (``G``) beats its minor one, else the junction's response bits say
    so."""
    if stopped_by_light(foe_state):
        return True
    if ego_state == "G" and foe_state in ("g", "s"):
        return True
    if ego_state in ("g", "s") and foe_state == "G":
        return False
    return conflict.foe_yields


def stopped_by_light(state: str) -> bool:
    return bool(state) and state in STOP_STATES


class JunctionObserver:
    """Turns what SUMO reports into ``planning.junction.Approach`` records."""

    def __init__(self, backend: SumoBackend, vehicle_id: str) -> None:
        self.backend = backend
        self.vehicle_id = vehicle_id

    def approach(self, crossing: Crossing, leader_rear: float,
                 leader_speed: float) -> Approach:
        """The crossing's areas with their foes now (leader rear, m path arc length)."""
        ego_state = self._state(crossing.signal)
        areas = tuple(Area(c.enter, c.exit, self._foes(c, ego_state))
                      for c in crossing.conflicts)
        return Approach(crossing.entry, crossing.exit, areas, leader_rear, leader_speed,
                        crossing.stops, tuple(not c.foe_yields for c in crossing.conflicts))

    def _foes(self, conflict: Conflict, ego_state: str) -> tuple[Foe, ...]:
        """The cars on the conflict's watched lanes that have not left its area (the ego's
        link showing ``ego_state``); the foe link's signal is read only when there is one
        (most areas have none)."""
        near = [(watch, car) for watch in conflict.watches
                for car in self.backend.lane_vehicles(watch.lane)
                if car.vehicle_id != self.vehicle_id
                and car.next_edges[:len(watch.then)] == watch.then
                and car.to_lane_end + watch.offset + conflict.foe_length + car.length > 0.0]
        if not near:
            return ()
        foe_state = self._state(conflict.signal)
        yields = foe_must_yield(conflict, ego_state, foe_state)
        signal = stopped_by_light(foe_state)
        foes = []
        for watch, car in near:
            to_enter = car.to_lane_end + watch.offset
            foes.append(Foe(to_enter, to_enter + conflict.foe_length + car.length, car.speed,
                            car.accel, conflict.lane_speed, yields, signal))
        return tuple(foes)

    def leader_in_junction(self, crossing: Crossing, front: float,
                           ego_width: float) -> tuple[str, float, float] | None:
        """The nearest car on a link of the ego's incoming lane (``SharedStart``) whose rear
        is in the ego's corridor ahead of its front bumper (at path arc length ``front``
        [m]): (ID, its rear's path arc length [m], speed [m/s]). One whose rear is beside or
        behind the front bumper is not ahead (it is on a lane beside the ego's)."""
        nearest = None
        for link in crossing.shared_start:
            for lane, end in zip(link.lanes, link.ends, strict=True):
                for car in self.backend.lane_vehicles(lane):
                    if car.vehicle_id == self.vehicle_id:  # SUMO maps the ego there
                        continue
                    rear = end - car.to_lane_end - car.length  # m along the link
                    i = min(max(int(rear / LINK_STEP), 0), len(link.path_s) - 1)
                    if link.off_path[i] >= 0.5 * (ego_width + car.width) + SIDE_CLEARANCE:
                        continue
                    s = float(link.path_s[i]) + min(rear, 0.0)
                    if s > front and (nearest is None or s < nearest[1]):
                        nearest = (car.vehicle_id, s, car.speed)
        return nearest

    def _state(self, signal: tuple[str, int] | None) -> str:
        return self.backend.link_state(*signal) if signal else ""
