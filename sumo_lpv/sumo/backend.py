"""The small SUMO interface the run uses, over libsumo (default) or traci (sumo-gui).

Everything crossing it is in sumo-lpv's frame: CoG positions in m, yaw in rad
counter-clockwise from east, speeds in m/s. The conversion to SUMO's front-bumper
positions and navigation degrees happens here, in ``ApiBackend``.
"""

from __future__ import annotations

import contextlib
import importlib
import itertools
import os
import sys
import tempfile
from collections.abc import Iterator
from types import ModuleType
from typing import IO, Any, NamedTuple, Protocol

from sumo_lpv.errors import SimulationError, one_line
from sumo_lpv.sumo import binaries
from sumo_lpv.sumo.conventions import (
    cog_to_front_bumper,
    front_bumper_to_cog,
    sumo_angle_to_yaw,
    yaw_to_sumo_angle,
)

SPEED_MODE_EXTERNAL = 32  # SUMO checks nothing; the controller owns the speed
SPEED_MODE_SUMO = 31  # SUMO's default speed mode: every check on
LANE_CHANGE_MODE_OFF = 0
# SUMO's lane-change mode for a vehicle handed back (``hand_back``): strategic changes only
# (bits 0-1: 1), none to cooperate, for speed or to keep right (SUMO's default, 1621, has
# them all; bits 8-9 apply to changes asked for by TraCI only, and none is; 10-11 to the
# sublane model only)
LANE_CHANGE_MODE_HANDED_BACK = 0b01
# moveToXY's keepRoute bits: 1 map onto the route's edges only, 2 keep the exact x, y
# (lateral position too), 4 ignore the lane permissions when mapping. sumo-lpv uses 2 | 4
# with the path's edge (and then lane) as the hint, measured on the Berlin scenario (5 random
# passenger routes, seeds 2-6, 0.1 s rows): keepRoute 3 left the ego on no lane in 9 rows,
# 7 in 99 rows (multi-lane junctions: SUMO finds no route lane there and leaves the car off
# the road, unseen by the traffic); 6 in none, the front bumper at most 1.83 m from the
# reported lane's centre. Without bit 4 a car placed on a lane its class may not use (a
# bus lane it swerves across, a tram track it turns from) is on no lane at all. The price
# of leaving bit 1 off: where SUMO maps the car onto a lane that does not lead along its
# route (a foe's internal lane beside the ego's own at the kink where a junction's lane
# meets the next edge, the straight link while the ego turns off one that starts alike),
# it replaces the route by that lane's two edges, and keeps it so: measured on the default
# barcelona_grid run, from 315.6 s on the ego's route in SUMO was two edges long, foes and
# leaders beyond the next junction no longer knew where it went. The route is therefore
# put back at the next placement (``ApiBackend._keep_route``).
KEEP_ROUTE_MODE = 6
# ... except inside junctions on a link SUMO's own lookup of the route knows (per pair of
# its edges the internal lanes of the first link between them, by lane index), and on the
# route's edges where the front bumper is beyond an end of the lane the path has the car
# on (in a junction, about to leave or enter it): there mode 7 maps
# onto the nearest lane of the route by plain distance. With mode 6 SUMO only takes a lane
# the point lies beside, not one it lies beyond: on the outside of the kink where a
# junction's lane meets the next edge no lane of the route qualified and the car was on a
# foe's internal lane or none (spider2 seed 2, 22.3 s; the 135 deg test corner); where
# links of one lane start alike or merge it was on the link the ego does not take (for
# 0.3-1.6 s, its route replaced). Not everywhere: inside multi-lane junctions the ego may
# take a link SUMO's route lookup does not know (the Berlin scenario: 99 rows on no lane
# with mode 7 throughout; 2-3 rows in seeds 6 and 7 with mode 7 at the end of such a
# link's first part, before its second), and mode 7 searches the whole route (on barcelona_grid's
# 49-edge default route 60 us a call against 20 us for mode 6, this machine, loaded).
KEEP_ROUTE_BY_ROUTE = 7
# moveToXY's lane hint: none (-1) while SUMO has the car on its route, so SUMO maps it onto
# the lane of the hinted edge nearest to it, the one it is on. With the path's planned lane
# as the hint, SUMO kept the car on the planned lane while the path still ran beside it
# (after a corner, during a lane change): 41 rows more than half a lane from the reported
# lane's centre on the default barcelona_grid run, none without; inside junctions it put
# the front bumper 2.17 m from the reported lane's centre at the 135 deg corner onto the
# Diagonal (1.69 m without). Once SUMO has the car on a lane off its route, that lane and
# its replaced route win every later mapping (SUMO scores the route and the edge it is
# on), on spider2 seed 2 for 1.6 s; then the path's lane is the hint, which SUMO prefers
# within half a lane
ANY_LANE = -1
# moveToXY's matchThreshold [m]: SUMO scores every lane within it (SUMO's default 100 m:
# about 235 us per call on barcelona_grid, 2-core VM; 10 m: about 60 us). The lanes it
# leaves out could not have won: SUMO weighs the distance by 0.5 / step (5 at 0.1 s) per
# lane width (3.2 m, while any candidate is that far) against at most 1.55 for angle,
# origID, route and edge together, so a lane 1 m farther than the nearest never wins, and
# the car is within ``max_path_offset_m`` of its route's lanes
MATCH_RADIUS = 10.0
NEIGHBOUR_LEADERS_LEFT = 2  # getNeighbors mode bits: leaders (2) on the left (0)
NEIGHBOUR_LEADERS_RIGHT = 3  # ... on the right (1)
NEIGHBOUR_FOLLOWERS = {1: 0, -1: 1}  # followers (0) on the left (0) / right (1)
NEXT_EDGES = 2  # edges of a lane's vehicles' routes read ahead (junction foes' ways)
MAX_INTERNAL_LANES = 3  # of one link, read at most (a guard: SUMO splits one in two)
FOLLOWER_WINDOW = 1.5  # s: a target-lane follower closer than this blocks a lane change
# SUMO's blinker bits (getSignals, setSignals): VEH_SIGNAL_BLINKER_RIGHT 1, _LEFT 2, by the
# side a change goes to (+1 left)
BLINKER = {1: 2, -1: 1}
SUMO_SIGNALS = -1  # setSignals: SUMO sets the vehicle's signals again
# m: a vehicle two lanes over is alongside while the fronts are less than both lengths and
# this far apart. Two fleet cars, one on each side, moved into the middle lane in the same
# step, side by side (penetration study, share 0.3, density 40, seed 2, R4e6 at 368 s): a
# change is not begun into a lane such a car shows it changes into
CONTEST_MARGIN = 5.0
# m: a vehicle ahead on a lane beside whose body reaches this far or more over the line into
# the vehicle's lane is a leader too (``ApiBackend.surroundings``): SUMO has a car on one
# lane only, and its getLeader knows only the cars on the lanes the vehicle is on; fleet cars
# drove into cars that stood or crept across the line mid lane change, unseen (penetration
# study, share 1.0, density 120, seed 2: bg346 into bg83 on C3s4 at 281.5 s, bg83 0.6 m over)
INTRUSION = 0.1
# A car standing or crawling ahead on a lane beside (slower than COOPERATE_SPEED, m/s) that
# shows by its blinker it is changing into the vehicle's lane is a leader too, while the
# vehicle can stop behind it braking no harder than COOPERATE_DECEL (m/s^2): it is let in,
# as SUMO's cooperative drivers let in a blocked car (lcCooperative). Driven by gaps alone,
# fleet cars never let one in: a fleet car waiting on Dne6 for a gap to the right stood
# there beside a stream of fleet cars, the queue behind it back into d7, until the run
# ended stuck (penetration study, share 1.0, density 120, seed 4, from 377 s)
COOPERATE_SPEED = 2.0
COOPERATE_DECEL = 1.5
# m: a car ahead on a lane beside that shows it is changing into the vehicle's lane and
# whose body is within this of the line has begun its change: a leader too, however fast
# and near. Seen only at INTRUSION, fleet cars accelerating out of a queue drove into cars
# changing slowly in front of them (penetration study, share 1.0, density 120, seed 2,
# seven times: bg344 at 8.1 m/s into bg7 at 2.8 m/s on C6n1 at 279.9 s)
CHANGE_UNDER_WAY = 0.4
# s: a car coming towards the vehicle on the lane beside, where that lane is shared with
# oncoming traffic (SUMO's bidi lanes: Berlin's tram tracks, two-way left-turn lanes), is
# that lane's leader, standing where it will be this long from now, for a change into it
# (``ApiBackend._oncoming_gap``, where getNeighbors does not give it, and
# ``_leader_ahead``, where it does, at its own speed). A fleet car changing into
# lane 2 of Berlin's 178028203#2 (shared with -178028203#2) for its left turn was hit
# head-on by a car coming on along it (fleet share 0.5, seed 3). On the vehicle's own
# lane it is SUMO's getLeader's, front to front (``_oncoming``): SUMO's drivers coming on
# along a shared lane give way (they change lanes); taken as standing leaders there, the
# ego stood facing them on Berlin's 178028204#9.13 for 150 s while they waited for it
# (seed 3: 491.6 s against 191.5 s)
ONCOMING_TIME = 4.0


def gap_behind_follower(gap: float, own_length: float, follower_length: float) -> float:
    """The "leader gap" [m, negative] that puts a vehicle behind its follower on the lane
    beside: from its front bumper back to the rear bumper of that follower, whose front
    bumper is ``gap`` m behind its rear (negative: alongside), the lengths in m. It was
    ``gap - own_length - follower_length``: negative only within about 6 m, so a faster
    follower 15 m back counted as a leader 10 m ahead, and the ego went on into the lane
    in front of it (barcelona_grid, density 80, seed 5, Dne13: hit by bg283 at 15 m/s)."""
    return -(gap + own_length + follower_length)


class Surroundings(NamedTuple):
    """What the ego's planner needs from SUMO at one step."""

    edge: str
    lane_index: int
    lateral_offset: float  # m, SUMO vehicle position (front bumper) from the lane centre
    leader_id: str  # "" when there is none within the look-ahead
    leader_gap: float  # m, ego front bumper to leader rear bumper
    leader_speed: float  # m/s
    side_gap: float = float("inf")  # m, to the leader on the lane the ego changes to
    side_speed: float = 0.0  # m/s


class LaneVehicle(NamedTuple):
    """A vehicle on a lane, as a junction foe (``sumo.junctions``)."""

    vehicle_id: str
    to_lane_end: float  # m, front bumper to the lane's end
    speed: float  # m/s
    accel: float  # m/s^2
    length: float  # m
    width: float  # m
    next_edges: tuple[str, ...]  # the next NEXT_EDGES edges of its route


class NeighbourLane(NamedTuple):
    """A lane beside the ego's, on the same edge, and who drives there nearest to it."""

    side: int  # +1: to the left, -1: to the right
    lane_index: int
    leader_gap: float  # m, ego front bumper to the leader's rear bumper (inf: none)
    leader_speed: float  # m/s
    follower_gap: float  # m, the follower's front bumper to the ego's rear (inf: none)
    follower_speed: float  # m/s
    # m/s the follower can reach on this lane (``ApiBackend._top_speed``; inf: no follower,
    # or not known)
    follower_top: float = float("inf")
    # a vehicle on the lane beyond it, alongside, shows a change into it (its blinker)
    contested: bool = False


class SumoBackend(Protocol):
    """What a run and an ego use of a running SUMO (sumo-lpv's frame and units)."""

    errors: tuple[type[Exception], ...]  # what the calls below raise when SUMO refuses

    def start(self, args: list[str]) -> None:
        """Start SUMO with these command-line options; SimulationError if it refuses."""

    def close(self) -> None: ...

    def step(self) -> None:
        """One SUMO step."""

    def refresh(self) -> None:
        """What is read of SUMO from now on is read anew: after its step (``step`` does it;
        a loop that steps SUMO on its own calls this after every step) or a change made
        to it between steps (a vehicle removed)."""

    def index_lanes(self) -> None:
        """Tell empty lanes by every vehicle's lane, read once per step (for a fleet)."""

    def time(self) -> float:
        """Simulated time, s."""

    def step_length(self) -> float:
        """SUMO's step, s."""

    def network_file(self) -> str:
        """The network SUMO loaded."""

    def route(self, vehicle_id: str) -> list[str]:
        """The vehicle's route (edge IDs)."""

    def add_vehicle_type(self, type_id: str, length: float, width: float,
                         min_gap: float, vclass: str = "passenger") -> None:
        """A vehicle type of this size (m) and SUMO vehicle class."""

    def add_vehicle(self, vehicle_id: str, edges: list[str], depart: float,
                    type_id: str) -> None:
        """Insert a vehicle on ``edges`` at ``depart`` s, standing."""

    def has_vehicle(self, vehicle_id: str) -> bool:
        """In the network now (inserted, and neither arrived nor removed)."""

    def take_control(self, vehicle_id: str) -> None:
        """SUMO stops driving the vehicle: speed and lane are set from outside."""

    def hand_back(self, vehicle_id: str) -> None:
        """SUMO's driver drives a vehicle taken control of again, to its arrival in its
        lane; the backend no longer holds its route, blinker or top speed as ours."""

    def routes_restored(self, vehicle_id: str) -> int:
        """Times SUMO had replaced the route of a vehicle taken control of, and it was put
        back (each follows a step SUMO had the car on a lane off its route)."""

    def place(self, vehicle_id: str, x: float, y: float, yaw: float, speed: float,
              edge: str, lane_index: int) -> None:
        """Put the vehicle's CoG at (x, y) [m] with ``yaw`` [rad] and ``speed`` [m/s]
        (``edge``, ``lane_index``: where the path has it, the hints SUMO may use)."""

    def pose(self, vehicle_id: str) -> tuple[float, float, float, float]:
        """(x [m], y [m], yaw [rad], speed [m/s]) of the vehicle's CoG."""

    def surroundings(self, vehicle_id: str, look_ahead: float, change_side: int = 0,
                     followers: bool = True) -> Surroundings:
        """What the vehicle's planner needs within ``look_ahead`` m (``change_side``: the
        side of a lane change coming or under way; ``followers``: whether a follower on
        that side's lane may make it drop back)."""

    def lane_vehicles(self, lane_id: str) -> list[LaneVehicle]:
        """The vehicles on a lane now."""

    def may_hold_vehicles(self, lanes: frozenset[str]) -> bool:
        """False when none of the lanes holds a vehicle now, known without asking about
        each (``index_lanes``); True otherwise."""

    def neighbour_lanes(self, vehicle_id: str, reach: int = 1) -> list[NeighbourLane]:
        """The lanes up to ``reach`` over left and right of the vehicle's lane on its edge
        (none in junctions)."""

    def indicate(self, vehicle_id: str, side: int, waiting: bool = False) -> None:
        """Show a lane change under way to the left (+1) or the right (-1) by the
        vehicle's blinker, or one it ``waiting`` for a gap to make, or none (0: SUMO's own
        signals again); called at every step."""

    def link_state(self, tls_id: str, link_index: int) -> str:
        """The current signal of one link of a traffic light (r, y, g, G, ...)."""

    def time_to_switch(self, tls_id: str) -> float:
        """s until a traffic light's current phase ends."""

    def collisions(self) -> list[tuple[str, str, str, str]]:
        """(collider, victim, kind, lane) of this step's collisions."""

    def teleported(self) -> list[str]:
        """Vehicles that started a teleport in this step."""

    def vehicle_count(self) -> int:
        """Vehicles in the network now."""


class _OwnRoute(NamedTuple):
    """A controlled vehicle's route: its edges, and the index it was last put back from
    (where to look for the car's edge on a route that passes an edge twice)."""

    edges: tuple[str, ...]
    start: int
    links: frozenset[str]  # its internal edges SUMO's route lookup knows (KEEP_ROUTE_MODE)
    restored: int = 0  # times it was put back


class ApiBackend:
    """libsumo or traci: both expose the same TraCI functions."""

    def __init__(self, module: str | ModuleType = "libsumo", gui: bool = False,
                 cog_to_front: float = 0.0) -> None:
        """``module`` is "libsumo", "traci", or an already imported (and started) one."""
        if isinstance(module, str):
            if module not in ("libsumo", "traci"):
                raise ValueError("module must be 'libsumo' or 'traci'")
            if gui and module != "traci":
                raise ValueError("sumo-gui needs the traci backend")
            module = importlib.import_module(module)
        self.api: Any = module  # libsumo or traci: the same functions, untyped
        self.errors: tuple[type[Exception], ...] = (module.TraCIException,
                                                    module.FatalTraCIError)
        self.gui = gui
        self.offset = cog_to_front
        self._routes: dict[str, _OwnRoute] = {}  # of the vehicles taken control of
        self._min_gaps: dict[str, float] = {}  # of the vehicles asked about
        self._indicated: dict[str, int] = {}  # the side each vehicle's blinker shows
        self._waiting: set[str] = set()  # ... for a change not begun yet (``indicate``)
        self._changers_on: frozenset[str] | None = None  # ``_changer_lanes``, this step's
        self._lane_lengths: dict[str, float] = {}  # m
        self._lane_widths: dict[str, float] = {}  # m
        self._lane_speeds: dict[str, float] = {}  # m/s, limits
        self._tops: dict[str, tuple[float, float]] = {}  # per vehicle: its type's top
        # speed [m/s] and its speed factor (``_top_speed``)
        self._lane_counts: dict[str, int] = {}  # per edge
        # per internal lane: the normal lane it leads to and the metres of internal lanes
        # after it on the way there (None: it leads nowhere)
        self._after_junction: dict[str, tuple[str, float] | None] = {}
        # per normal lane: the lanes leading into it and the metres from their ends to it
        # (None: unread; ``_lanes_into``)
        self._into: dict[str, list[tuple[str, float]]] | None = None
        self._twins: dict[str, str] = {}  # per lane: its bidirectional twin ('': none)
        self._shared: bool | None = None  # whether the network has such lanes, read once
        # read once per SUMO step (``refresh`` forgets them): every planner of a fleet
        # watches the same lanes and lights, and SUMO changes them only in its step
        # (moveToXY and setSpeed act in the next one)
        self._on_lanes: dict[str, list[LaneVehicle]] = {}
        self._signals: dict[str, str] = {}  # the state of each traffic light asked about
        self._switches: dict[str, float] = {}  # s to the next phase of each light asked about
        self._index_lanes = False  # see ``index_lanes``
        self._occupied: set[str] | None = None  # lanes holding a vehicle (None: unread)
        self._shapes: dict[str, tuple[tuple[float, float], ...]] = {}  # of hinted lanes

    def start(self, args: list[str]) -> None:
        """Start SUMO; SimulationError with SUMO's own words when it refuses."""
        binary = binaries.binary("sumo-gui" if self.gui else "sumo")
        with tempfile.TemporaryFile(mode="w+") as said:
            try:
                with _stderr_into(said):
                    self.api.start([str(binary), *args])
            except self.errors as exc:
                said.seek(0)
                raise SimulationError(f"SUMO refused to start: "
                                      f"{_sumo_message(said.read(), exc)}") from None
            said.seek(0)
            sys.stderr.write(said.read())  # what SUMO said while starting well, unchanged

    def close(self) -> None:
        self.api.close()

    def step(self) -> None:
        self.api.simulationStep()
        self.refresh()

    def refresh(self) -> None:
        self._on_lanes.clear()
        self._signals.clear()
        self._switches.clear()
        self._occupied = None
        self._changers_on = None

    def index_lanes(self) -> None:
        """From now on ``lane_vehicles`` asks SUMO only about lanes that hold a vehicle:
        once per step every vehicle's lane is read. Worth it where many planners watch
        many lanes, most of them empty (a fleet: about 20 lanes per vehicle and step,
        barcelona_grid), not for one ego (fewer lanes than vehicles)."""
        self._index_lanes = True

    def time(self) -> float:
        return float(self.api.simulation.getTime())

    def step_length(self) -> float:
        return float(self.api.simulation.getDeltaT())

    def network_file(self) -> str:
        return str(self.api.simulation.getOption("net-file"))

    def route(self, vehicle_id: str) -> list[str]:
        return list(self.api.vehicle.getRoute(vehicle_id))

    def add_vehicle_type(self, type_id: str, length: float, width: float,
                         min_gap: float, vclass: str = "passenger") -> None:
        vt = self.api.vehicletype
        vt.copy("DEFAULT_VEHTYPE", type_id)
        vt.setVehicleClass(type_id, vclass)
        vt.setLength(type_id, length)
        vt.setWidth(type_id, width)
        vt.setMinGap(type_id, min_gap)

    def add_vehicle(self, vehicle_id: str, edges: list[str], depart: float,
                    type_id: str) -> None:
        route_id = f"{vehicle_id}_route"
        self.api.route.add(route_id, edges)
        self.api.vehicle.add(vehicle_id, route_id, typeID=type_id, depart=str(depart),
                             departLane="best", departPos="base", departSpeed="0")

    def has_vehicle(self, vehicle_id: str) -> bool:
        """In the network now (inserted, and neither arrived nor removed)."""
        try:
            return self.api.vehicle.getRoadID(vehicle_id) != ""  # "" while pending
        except self.api.TraCIException:
            return False

    def take_control(self, vehicle_id: str) -> None:
        v = self.api.vehicle
        v.setSpeedMode(vehicle_id, SPEED_MODE_EXTERNAL)
        v.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_OFF)
        edges = tuple(v.getRoute(vehicle_id))
        self._routes[vehicle_id] = _OwnRoute(edges, 0, self._route_links(edges))

    def hand_back(self, vehicle_id: str) -> None:
        """Its own speed mode and speed, and LANE_CHANGE_MODE_HANDED_BACK: with SUMO's own
        mode, bg321 kept right as soon as it was handed back and changed back for speed
        2.5 s later, unseen by a fleet car moving into that lane, which hit it (penetration
        study, share 1.0, density 120, seed 5, C4n2 at 484.2-487.1 s). Kept as ours, its
        top speed on a lane stayed the lane's limit where SUMO's driver drives to its
        speed factor times it (``_top_speed``)."""
        v = self.api.vehicle
        v.setSpeedMode(vehicle_id, SPEED_MODE_SUMO)
        v.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_HANDED_BACK)
        v.setSpeed(vehicle_id, -1.0)
        self._routes.pop(vehicle_id, None)
        self._indicated.pop(vehicle_id, None)
        self._waiting.discard(vehicle_id)

    def place(self, vehicle_id: str, x: float, y: float, yaw: float, speed: float,
              edge: str, lane_index: int) -> None:
        on_route = self._keep_route(vehicle_id)
        fx, fy = cog_to_front_bumper(x, y, yaw, self.offset)
        own = self._routes.get(vehicle_id)
        if edge.startswith(":"):
            by_route = own is not None and edge in own.links
        else:
            by_route = self._beyond_an_end(f"{edge}_{lane_index}", fx, fy)
        mode = KEEP_ROUTE_BY_ROUTE if on_route and by_route else KEEP_ROUTE_MODE
        self.api.vehicle.moveToXY(vehicle_id, edge, ANY_LANE if on_route else lane_index,
                                  fx, fy, yaw_to_sumo_angle(yaw), mode, MATCH_RADIUS)
        self.api.vehicle.setSpeed(vehicle_id, speed)

    def _keep_route(self, vehicle_id: str) -> bool:
        """Put back the vehicle's route (as it was when control was taken) from its current
        edge on, where a placement made SUMO replace it (see KEEP_ROUTE_MODE; SUMO's new
        route is its lane's two edges); False while that cannot be done: SUMO has the car on
        an edge off the route or on an internal lane leading elsewhere (see ANY_LANE). By
        the edges, not the route's ID: SUMO reuses the IDs of the routes it replaced."""
        own = self._routes.get(vehicle_id)
        if own is None:
            return True
        v = self.api.vehicle
        route, here = v.getRoute(vehicle_id), v.getRouteIndex(vehicle_id)
        ahead = len(route) - here  # SUMO keeps the edges passed before the ones it is given
        if ahead <= len(own.edges) and tuple(route[here:]) == own.edges[len(own.edges) - ahead:]:
            return True
        now = route[here]
        if now not in own.edges[own.start:]:
            return False
        start = own.edges.index(now, own.start)
        try:
            v.setRoute(vehicle_id, list(own.edges[start:]))
        except self.errors:
            return False
        self._on_lanes.clear()  # its next edges, as other planners see them, changed
        self._routes[vehicle_id] = own._replace(start=start, restored=own.restored + 1)
        return True

    def _route_links(self, edges: tuple[str, ...]) -> frozenset[str]:
        """The internal edges SUMO finds between consecutive ``edges`` when it maps a car
        onto its route (MSEdge::getInternalFollowingEdge: the link of the lowest lane index
        that leads to the next edge, and on through an internal junction); none of a
        junction the route crosses twice: there the nearest lane of the route may be the
        other crossing's link (barcelona_grid, density 120, seed 9, g1_1: SUMO had the ego
        on the C1s2 -> C1s1 link it had taken 100 s before while it crossed it westbound,
        the route's position set back, and counted a collision with the car beside it)."""
        lane = self.api.lane
        ends = [self.api.edge.getToJunction(edge) for edge in edges[:-1]]
        twice = {junction for junction in ends if ends.count(junction) > 1}
        found: set[str] = set()
        for (edge, follower), junction in zip(itertools.pairwise(edges), ends, strict=True):
            if junction in twice:
                continue
            here = edge
            while here:
                via = next((link[4] for i in range(self.api.edge.getLaneNumber(here))
                            for link in lane.getLinks(f"{here}_{i}")
                            if lane.getEdgeID(link[0]) == follower), "")
                here = lane.getEdgeID(via) if via else ""
                if here:
                    found.add(here)
        return frozenset(found)

    def _beyond_an_end(self, lane_id: str, x: float, y: float) -> bool:
        """Whether the point (x, y) [m] lies beyond the end or before the start of the lane
        (past the normal through its last or first point)."""
        shape = self._shapes.get(lane_id)
        if shape is None:
            try:
                shape = self._shapes[lane_id] = tuple(self.api.lane.getShape(lane_id))
            except self.errors:  # not a lane of this network: no hint to check against
                shape = self._shapes[lane_id] = ()
        if len(shape) < 2:
            return False
        (ax, ay), (bx, by) = shape[-2], shape[-1]
        (cx, cy), (dx, dy) = shape[0], shape[1]
        return ((x - bx) * (bx - ax) + (y - by) * (by - ay) > 0.0
                or (x - cx) * (dx - cx) + (y - cy) * (dy - cy) < 0.0)

    def routes_restored(self, vehicle_id: str) -> int:
        own = self._routes.get(vehicle_id)
        return own.restored if own is not None else 0

    def pose(self, vehicle_id: str) -> tuple[float, float, float, float]:
        v = self.api.vehicle
        fx, fy = v.getPosition(vehicle_id)
        yaw = sumo_angle_to_yaw(v.getAngle(vehicle_id))
        x, y = front_bumper_to_cog(fx, fy, yaw, self.offset)
        return x, y, yaw, float(v.getSpeed(vehicle_id))

    def surroundings(self, vehicle_id: str, look_ahead: float, change_side: int = 0,
                     followers: bool = True) -> Surroundings:
        """Leader (SUMO's, or a nearer car ahead on a lane beside with its body over the
        line into the vehicle's lane or waiting to change into it: ``_leader_beside``)
        and, when ``change_side`` is +1 (left) or -1 (right), the nearest leader on that
        neighbouring lane (its gap is negative when alongside; with ``followers``, a
        follower there may be it: ``_target_lane_constraint``)."""
        v = self.api.vehicle
        leader = v.getLeader(vehicle_id, look_ahead)
        leader_id, gap, leader_speed = "", float("inf"), 0.0
        if leader and leader[0]:
            leader_id = leader[0]
            gap = float(leader[1]) + self._min_gap(vehicle_id)
            leader_speed = float(v.getSpeed(leader_id))
            if self._oncoming(vehicle_id, leader_id):  # front to front; its speed kept:
                gap -= float(v.getLength(leader_id))  # standing, see ONCOMING_TIME
        lane_id = v.getLaneID(vehicle_id)
        edge, _, lane = lane_id.rpartition("_")  # lane IDs are edge_index
        index = int(lane) if lane else -1
        if index >= 0:
            intruding = (self._intruding_beyond(vehicle_id, lane_id, min(gap, look_ahead))
                         if edge.startswith(":") else
                         self._leader_beside(vehicle_id, edge, index, min(gap, look_ahead)))
            if intruding is not None:
                leader_id, gap, leader_speed = intruding
        lateral_offset = float(v.getLateralLanePosition(vehicle_id))
        side_gap, side_speed = float("inf"), 0.0
        if change_side:
            side_gap, side_speed = self._target_lane_constraint(vehicle_id, change_side,
                                                                followers)
        return Surroundings(
            edge=edge, lane_index=index,
            lateral_offset=lateral_offset,
            leader_id=leader_id, leader_gap=gap, leader_speed=leader_speed,
            side_gap=side_gap, side_speed=side_speed,
        )

    def _leader_beside(self, vehicle_id: str, edge: str, index: int,
                       within: float) -> tuple[str, float, float] | None:
        """The nearest leader (getNeighbors) on the lanes beside lane ``index`` of ``edge``
        closer than ``within`` m whose body reaches INTRUSION m or more over the line into
        that lane, that has begun to change into it (CHANGE_UNDER_WAY) or that waits to
        (COOPERATE_SPEED): (ID, gap [m] from the front bumper to its rear, speed [m/s]), or
        None."""
        v = self.api.vehicle
        count = self._lane_count(edge)
        found = None
        stopping = None  # m the vehicle needs to stop braking with COOPERATE_DECEL
        for side, mode in ((1, NEIGHBOUR_LEADERS_LEFT), (-1, NEIGHBOUR_LEADERS_RIGHT)):
            if not 0 <= index + side < count:
                continue
            for other, dist in v.getNeighbors(vehicle_id, mode):
                gap = float(dist) + self._min_gap(vehicle_id)
                if not 0.0 < gap < within:
                    continue
                speed = float(v.getSpeed(other))
                over = self._over_the_line(other, -side, float(v.getWidth(other)),
                                           v.getLaneID(other))
                if over >= INTRUSION or (over >= -CHANGE_UNDER_WAY
                                         and self._shows_change(other, -side)):
                    found, within = (other, gap, speed), gap
                elif speed < COOPERATE_SPEED and self._shows_change(other, -side):
                    if stopping is None:
                        stopping = float(v.getSpeed(vehicle_id)) ** 2 / (2 * COOPERATE_DECEL)
                    if gap - self._min_gap(vehicle_id) >= stopping:
                        found, within = (other, gap, speed), gap
            changer = self._changing_in(vehicle_id, edge, index, side, within)
            if changer is not None:
                found, within = changer, changer[1]
        return found

    def _changer_lanes(self) -> frozenset[str]:
        """The lanes the cars driven so whose change is under way (``indicate``, not
        waiting for a gap) are on now, read once per step; a car gone since (arrived or
        removed while it indicated) is forgotten."""
        if self._changers_on is None:
            lanes, gone = set(), []
            for vehicle_id, side in self._indicated.items():
                if side and vehicle_id not in self._waiting:
                    try:
                        lanes.add(str(self.api.vehicle.getLaneID(vehicle_id)))
                    except self.errors:
                        gone.append(vehicle_id)
            for vehicle_id in gone:
                del self._indicated[vehicle_id]
            self._changers_on = frozenset(lanes)
        return self._changers_on

    def _changing_in(self, vehicle_id: str, edge: str, index: int, side: int,
                     within: float) -> tuple[str, float, float] | None:
        """The nearest car driven so (``indicate``) ahead on the lane beside lane ``index``
        of ``edge`` on ``side``, closer than ``within`` m, whose change into that lane is
        under way with its body within CHANGE_UNDER_WAY of the line: (ID, gap [m] front
        bumper to its rear, speed [m/s]), or None. getNeighbors gives the nearest car ahead
        there only: behind a car on that lane between, a fleet car crawling into the lane
        from a queue was no leader of a car SUMO had inserted behind it at 15.8 m/s, which
        hit it (penetration study, share 1.0, density 120, seed 5: bg766 into bg347 on R4w3,
        489.6 s). SUMO's own drivers change lanes at once, never partly over the line."""
        beside = f"{edge}_{index + side}"
        if beside not in self._changer_lanes():
            return None
        me = None
        found = None
        for car in self.lane_vehicles(beside):
            if (self._indicated.get(car.vehicle_id, 0) != -side
                    or car.vehicle_id in self._waiting):
                continue
            if me is None:
                me = self._as_listed(vehicle_id, f"{edge}_{index}")
                if me is None:
                    return None
            gap = me.to_lane_end - car.to_lane_end - car.length
            if 0.0 < gap < within and self._over_the_line(
                    car.vehicle_id, -side, car.width, beside) >= -CHANGE_UNDER_WAY:
                found, within = (car.vehicle_id, gap, car.speed), gap
        return found

    def _intruding_beyond(self, vehicle_id: str, lane_id: str,
                          within: float) -> tuple[str, float, float] | None:
        """From internal lane ``lane_id``: as ``_leader_beside`` for bodies over the line,
        on the lanes beside the lane it leads to out of the junction (getNeighbors finds
        none from inside a junction). A fleet car stood at the start of Dne12 with its
        body 0.36 m over the line into lane 1, and the ego, coming out of the junction onto
        lane 1, saw it only there, 1.8 m ahead, and stopped hard (penetration study, share
        1.0, density 120, seed 1, 427.0 s)."""
        if lane_id not in self._after_junction:
            self._after_junction[lane_id] = self._lane_after(lane_id)
        ahead = self._after_junction[lane_id]
        if ahead is None:
            return None
        out, between = ahead
        v = self.api.vehicle
        to_out = (float(self.api.lane.getLength(lane_id)) - float(v.getLanePosition(vehicle_id))
                  + between)  # m from the front bumper to the start of that lane
        edge, _, index = out.rpartition("_")
        count = self._lane_count(edge)
        found = None
        for side in (1, -1):
            beside = int(index) + side
            if not 0 <= beside < count:
                continue
            beside_id = f"{edge}_{beside}"
            length = float(self.api.lane.getLength(beside_id))
            for car in self.lane_vehicles(beside_id):
                gap = to_out + length - car.to_lane_end - car.length
                if not 0.0 < gap < within:
                    continue
                if self._over_the_line(car.vehicle_id, -side, car.width,
                                       beside_id) >= INTRUSION:
                    found, within = (car.vehicle_id, gap, car.speed), gap
        return found

    def _lane_after(self, lane_id: str) -> tuple[str, float] | None:
        """The normal lane internal lane ``lane_id`` leads to, and the metres of the
        internal lanes between (``_internal_lanes``; None: it leads nowhere)."""
        links = self.api.lane.getLinks(lane_id)
        if not links:
            return None
        return links[0][0], sum(self._lane_length(via) for via in
                                self._internal_lanes(links[0][4]))

    def _internal_lanes(self, via: str) -> list[str]:
        """The internal lanes of a link from ``via`` on, in turn ('': none). An internal
        junction (where a left turn waits for the oncoming traffic) splits a link in two,
        and getLinks of the first gives the second as its via, the normal lane as its
        lane: followed by the lane instead, the second part was left out (netgenerate's
        rand network of three lanes: bg81 coming onto -283_2 through 282's split link
        was no follower of bg48's two-lane move, and hit it)."""
        chain: list[str] = []
        while via.startswith(":") and len(chain) < MAX_INTERNAL_LANES:
            chain.append(via)
            onward = self.api.lane.getLinks(via)
            via = onward[0][4] if onward else ""
        return chain

    def _over_the_line(self, vehicle_id: str, side: int, width: float, lane_id: str) -> float:
        """How far [m] the body of vehicle ``vehicle_id`` (``width`` m wide, on ``lane_id``)
        reaches over its lane's line on ``side`` (+1 left, -1 right; negative: short of it)."""
        return (side * float(self.api.vehicle.getLateralLanePosition(vehicle_id))
                + 0.5 * width - 0.5 * self._lane_width(lane_id))

    def _lane_count(self, edge: str) -> int:
        """The edge's number of lanes, read once."""
        count = self._lane_counts.get(edge)
        if count is None:
            count = self._lane_counts[edge] = int(self.api.edge.getLaneNumber(edge))
        return count

    def _lane_length(self, lane_id: str) -> float:
        """The lane's length [m], read once."""
        length = self._lane_lengths.get(lane_id)
        if length is None:
            length = self._lane_lengths[lane_id] = float(self.api.lane.getLength(lane_id))
        return length

    def _lane_width(self, lane_id: str) -> float:
        """The lane's width [m], read once."""
        width = self._lane_widths.get(lane_id)
        if width is None:
            width = self._lane_widths[lane_id] = float(self.api.lane.getWidth(lane_id))
        return width

    def _target_lane_constraint(self, vehicle_id: str, side: int,
                                followers: bool) -> tuple[float, float]:
        """(gap, speed) of the vehicle to stay behind on the lane changed to.

        Leaders there count with their gap; a follower there that is not slower counts as
        a leader with a negative gap, so that the ego drops behind it before it changes
        lane: one alongside always, one behind with ``followers`` only (the ego asks for
        those only while it can still stop with its body in its lane:
        ``ego.EgoDriver._stops_in_lane``; not braked for, one alongside on the far lane of
        a two-lane move was driven into: penetration study, share 1.0, density 120, seed 2,
        C2n3 at 226.4 s, on the code before) and only while its front is within its minimum
        gap plus FOLLOWER_WINDOW s at its speed behind the ego's rear, as
        ``lane_change.gaps_allow`` (stricter) lets the change begin. With that window at
        1 m/s at least, a car standing 2.7 m behind counted, though the change had begun in
        front of it: two fleet cars swapping lanes on R4e0 each stood for the other's lane,
        the third behind one of them for it, until the run ended stuck (penetration study,
        share 1.0, density 120, seed 2, from 108 s).
        """
        v = self.api.vehicle
        own_speed = float(v.getSpeed(vehicle_id))
        own_length = v.getLength(vehicle_id)
        candidates = []
        mode = NEIGHBOUR_LEADERS_LEFT if side > 0 else NEIGHBOUR_LEADERS_RIGHT
        for other, dist in v.getNeighbors(vehicle_id, mode):
            candidates.append(self._leader_ahead(vehicle_id, other, float(dist)))
        for other, dist in v.getNeighbors(vehicle_id, NEIGHBOUR_FOLLOWERS[side]):
            speed = float(v.getSpeed(other))
            gap = float(dist) + float(v.getMinGap(other))  # m, its front to the rear
            if ((gap <= 0.0 or (followers and dist < speed * FOLLOWER_WINDOW))
                    and speed >= own_speed - 1.0):
                candidates.append((gap_behind_follower(gap, own_length,
                                                       float(v.getLength(other))), speed))
        return min(candidates) if candidates else (float("inf"), 0.0)

    def neighbour_lanes(self, vehicle_id: str, reach: int = 1) -> list[NeighbourLane]:
        """The lanes up to ``reach`` over left and right of the vehicle's lane on its edge
        (none in junctions), with the nearest leader and follower on each: on the lanes
        beside by getNeighbors (its distance is the gap less the minimum gap of the one
        behind), farther over by the distance to the lane's end (``_nearest_on``)."""
        v = self.api.vehicle
        lane_id = v.getLaneID(vehicle_id)
        edge, _, lane = lane_id.rpartition("_")
        if not lane or edge.startswith(":"):
            return []
        index, count = int(lane), int(self.api.edge.getLaneNumber(edge))
        lanes = []
        for side in (1, -1):
            for over in range(1, reach + 1):
                beside = index + over * side
                if not 0 <= beside < count:
                    break
                nearest = (self._nearest_beside(vehicle_id, side, f"{edge}_{beside}")
                           if over == 1 else
                           self._nearest_on(vehicle_id, lane_id, f"{edge}_{beside}"))
                if nearest is None:
                    break
                oncoming = self._oncoming_gap(vehicle_id, lane_id, f"{edge}_{beside}")
                if oncoming < nearest[0]:
                    nearest = (oncoming, 0.0, *nearest[2:])
                lanes.append(NeighbourLane(
                    side, beside, *nearest,
                    0 <= beside + side < count and self._contested(
                        vehicle_id, lane_id, f"{edge}_{beside + side}", -side)))
        return lanes

    def _nearest_beside(self, vehicle_id: str, side: int,
                        beside_id: str) -> tuple[float, float, float, float, float]:
        """(leader gap [m], its speed [m/s], follower gap [m], its speed, its top speed
        there, ``_top_speed``) on the lane beside on ``side``, ``beside_id`` (getNeighbors;
        gaps inf: none)."""
        v = self.api.vehicle
        ahead = NEIGHBOUR_LEADERS_LEFT if side > 0 else NEIGHBOUR_LEADERS_RIGHT
        leader = min(v.getNeighbors(vehicle_id, ahead), key=lambda n: n[1], default=None)
        follower = min(v.getNeighbors(vehicle_id, NEIGHBOUR_FOLLOWERS[side]),
                       key=lambda n: n[1], default=None)
        gap, speed = float("inf"), 0.0
        if leader:
            gap, speed = self._leader_ahead(vehicle_id, leader[0], float(leader[1]))
        if not follower:
            return gap, speed, float("inf"), 0.0, float("inf")
        return (gap, speed, float(follower[1]) + float(v.getMinGap(follower[0])),
                float(v.getSpeed(follower[0])), self._top_speed(follower[0], beside_id))

    def _nearest_on(self, vehicle_id: str, lane_id: str,
                    other_id: str) -> tuple[float, float, float, float, float] | None:
        """As ``_nearest_beside`` on lane ``other_id`` of the edge of the vehicle's
        ``lane_id``, by the distances of the fronts to the lanes' end (the lanes of an edge
        run side by side): a car alongside is a leader or follower with a negative gap.
        Followers also on the lanes leading into ``other_id``, on the edge before and in the
        junction (``_lanes_into``), as getNeighbors looks back across edges on the lane
        beside: near an edge's start, a car coming on from the edge before would be no
        follower. None when SUMO does not list the vehicle on ``lane_id`` (not known, not
        free)."""
        me = self._as_listed(vehicle_id, lane_id)
        if me is None:
            return None
        leader = (float("inf"), 0.0)
        follower = (float("inf"), 0.0, "")
        for car in self.lane_vehicles(other_id):
            if car.to_lane_end < me.to_lane_end:  # its front ahead of the vehicle's
                leader = min(leader, (me.to_lane_end - car.to_lane_end - car.length, car.speed))
            else:
                follower = min(follower, (car.to_lane_end - me.to_lane_end - me.length,
                                          car.speed, car.vehicle_id))
        rear = self._lane_length(other_id) - me.to_lane_end - me.length
        for before, after in self._lanes_into(other_id):  # m from that lane's start
            for car in self.lane_vehicles(before):
                follower = min(follower, (car.to_lane_end + after + rear, car.speed,
                                          car.vehicle_id))
        top = self._top_speed(follower[2], other_id) if follower[2] else float("inf")
        return (*leader, *follower[:2], top)

    def _top_speed(self, vehicle_id: str, lane_id: str) -> float:
        """The speed [m/s] the vehicle can reach on normal lane ``lane_id``: its type's
        top speed, the lane's limit times its speed factor (read once per vehicle); the
        lane's limit for one taken control of (``take_control``: its planner drives to the
        limits, not by SUMO's speed factor)."""
        if vehicle_id in self._routes:
            return self._lane_speed(lane_id)
        known = self._tops.get(vehicle_id)
        if known is None:
            v = self.api.vehicle
            known = self._tops[vehicle_id] = (float(v.getMaxSpeed(vehicle_id)),
                                              float(v.getSpeedFactor(vehicle_id)))
        return min(known[0], known[1] * self._lane_speed(lane_id))

    def _lane_speed(self, lane_id: str) -> float:
        """The lane's speed limit [m/s], read once."""
        speed = self._lane_speeds.get(lane_id)
        if speed is None:
            speed = self._lane_speeds[lane_id] = float(self.api.lane.getMaxSpeed(lane_id))
        return speed

    def _bidi(self, lane_id: str) -> str:
        """The lane's bidirectional twin (the same lane driven the other way; '': none),
        read once."""
        twin = self._twins.get(lane_id)
        if twin is None:
            twin = self._twins[lane_id] = (str(self.api.lane.getBidiLane(lane_id))
                                           if not lane_id.startswith(":") else "")
        return twin

    def _leader_ahead(self, vehicle_id: str, leader_id: str,
                      dist: float) -> tuple[float, float]:
        """(gap [m], speed [m/s]) of a leader getNeighbors gives ``dist`` m ahead on a lane
        beside: one coming on along a shared lane (``_oncoming``) stands where its front
        will be in ONCOMING_TIME s, as a car on the twin of the lane beside
        (``_oncoming_gap``)."""
        v = self.api.vehicle
        gap, speed = dist + self._min_gap(vehicle_id), float(v.getSpeed(leader_id))
        if self._oncoming(vehicle_id, leader_id):
            return gap - float(v.getLength(leader_id)) - ONCOMING_TIME * speed, 0.0
        return gap, speed

    def _oncoming(self, vehicle_id: str, leader_id: str) -> bool:
        """Whether SUMO's leader of the vehicle comes towards it along a shared lane (its
        lane has a bidirectional twin and it heads the other way). SUMO's ``getLeader``
        gives such a car with its own speed, as if it drove away, and a gap to where its
        rear would be, its length too long: the ego stood at 2.5 m by that gap with its
        front at the other's (Berlin seed 3, car 22 on -178028204#9_2, "frontal")."""
        if self._shared is None:
            self._shared = any(self._bidi(lane) for lane in self.api.lane.getIDList())
        v = self.api.vehicle
        if not self._shared or not self._bidi(str(v.getLaneID(leader_id))):
            return False
        turn = abs(float(v.getAngle(leader_id)) - float(v.getAngle(vehicle_id))) % 360.0
        return 90.0 < turn < 270.0

    def _oncoming_gap(self, vehicle_id: str, lane_id: str, target_id: str) -> float:
        """Gap [m] from the front bumper of the vehicle (on ``lane_id``) to the nearest car
        coming towards it along the twin of lane ``target_id`` of its edge, standing
        where it will be in ONCOMING_TIME s (inf: none, or no twin).
        The twin runs the other way from the lane's end: a car on it is its distance to
        the twin's end from the lane's start. Not the cars on the lanes leading into the
        twin: those come through the junction at the lane's end, which the vehicle may
        leave by a turn (a fleet car waiting there to turn left off Berlin's shared
        -178028203#1 stood for one waiting to come on along it, which yielded to it)."""
        twin = self._bidi(target_id)
        me = self._as_listed(vehicle_id, lane_id) if twin else None
        if me is None:
            return float("inf")
        front = self._lane_length(target_id) - me.to_lane_end  # m from the lane's start
        return min((car.to_lane_end - front - ONCOMING_TIME * car.speed
                    for car in self.lane_vehicles(twin)
                    if car.to_lane_end - front > -me.length and car.vehicle_id != vehicle_id),
                   default=float("inf"))

    def _as_listed(self, vehicle_id: str, lane_id: str) -> LaneVehicle | None:
        """The vehicle as ``lane_vehicles`` lists it on ``lane_id`` (None: not there)."""
        return next((c for c in self.lane_vehicles(lane_id) if c.vehicle_id == vehicle_id),
                    None)

    def _lanes_into(self, lane_id: str) -> list[tuple[str, float]]:
        """The lanes that lead into normal lane ``lane_id``, each with the metres from its
        end to that lane's start: the normal lanes with a link into it (the lengths of the
        link's internal lanes, ``_internal_lanes``) and those internal lanes (the lengths of
        the ones after each), from every lane's getLinks, read once. A car in the junction
        was no follower of the lane two over: bg1202 began a two-lane move on C7s3 at about
        786.5 s as bg728 came out of the junction 15 m behind at 5.5-6 m/s onto the far
        lane, and was hit there (penetration study, share 1.0, density 120, seed 2, 790.3
        s)."""
        if self._into is None:
            self._into = {}
            lanes = self.api.lane
            for lane in lanes.getIDList():
                if lane.startswith(":"):
                    continue
                for link in lanes.getLinks(lane):
                    into = self._into.setdefault(link[0], [])
                    chain = self._internal_lanes(link[4])
                    rest = sum(self._lane_length(via) for via in chain)
                    into.append((lane, rest))
                    for via in chain:  # the link's internal lanes, in turn
                        rest = max(rest - self._lane_length(via), 0.0)
                        into.append((via, rest))
        return self._into.get(lane_id, [])

    def _contested(self, vehicle_id: str, lane_id: str, beyond_id: str, towards: int) -> bool:
        """Whether a vehicle on the lane ``beyond_id`` alongside the vehicle (on
        ``lane_id``; see CONTEST_MARGIN) shows a change to the side ``towards`` by its
        blinker (SUMO's drivers' when they want to change, ours while a change is under
        way, not while one waits for its gap: ``indicate``; two waiting alongside, each
        would hold the other back)."""
        beyond = self.lane_vehicles(beyond_id)
        if not beyond:
            return False
        me = self._as_listed(vehicle_id, lane_id)
        if me is None:
            return False
        return any(abs(other.to_lane_end - me.to_lane_end) < me.length + other.length
                   + CONTEST_MARGIN and other.vehicle_id not in self._waiting
                   and self._shows_change(other.vehicle_id, towards) for other in beyond)

    def _shows_change(self, vehicle_id: str, towards: int) -> bool:
        """The vehicle's blinker shows a change to the side ``towards`` (+1: left): that
        blinker alone; both are SUMO's hazard lights of a stopped car, as at a ``<stop>``
        (a car let in so stood behind one for good)."""
        signals = int(self.api.vehicle.getSignals(vehicle_id))
        return bool(signals & BLINKER[towards]) and not signals & BLINKER[-towards]

    def indicate(self, vehicle_id: str, side: int, waiting: bool = False) -> None:
        """Set anew at every step while a change is under way or waited for: SUMO's step
        after the next switches a blinker set by setSignals off again."""
        if waiting:
            self._waiting.add(vehicle_id)
        else:
            self._waiting.discard(vehicle_id)
        if not side and not self._indicated.get(vehicle_id, 0):
            return
        self._indicated[vehicle_id] = side
        self.api.vehicle.setSignals(vehicle_id, BLINKER[side] if side else SUMO_SIGNALS)

    def _min_gap(self, vehicle_id: str) -> float:
        """The vehicle's minimum gap [m], as its type had it when first asked."""
        gap = self._min_gaps.get(vehicle_id)
        if gap is None:
            gap = self._min_gaps[vehicle_id] = float(self.api.vehicle.getMinGap(vehicle_id))
        return gap

    def lane_vehicles(self, lane_id: str) -> list[LaneVehicle]:
        """The vehicles on a lane now, with their lane position as the distance to its end
        (SUMO's positions are the front bumper's); read once per step (shared: not to be
        changed)."""
        found = self._on_lanes.get(lane_id)
        if found is None:
            empty = self._index_lanes and lane_id not in self._occupied_lanes()
            found = self._on_lanes[lane_id] = [] if empty else self._read_lane(lane_id)
        return found

    def may_hold_vehicles(self, lanes: frozenset[str]) -> bool:
        return not (self._index_lanes and lanes.isdisjoint(self._occupied_lanes()))

    def _occupied_lanes(self) -> set[str]:
        """The lanes holding a vehicle now (a vehicle is on the lane of its front bumper,
        as a lane's vehicles are)."""
        if self._occupied is None:
            v = self.api.vehicle
            self._occupied = {v.getLaneID(other) for other in v.getIDList()}
        return self._occupied

    def _read_lane(self, lane_id: str) -> list[LaneVehicle]:
        v = self.api.vehicle
        length = self._lane_length(lane_id)
        found = []
        for other in self.api.lane.getLastStepVehicleIDs(lane_id):
            route, k = v.getRoute(other), v.getRouteIndex(other)
            found.append(LaneVehicle(other, length - float(v.getLanePosition(other)),
                                     float(v.getSpeed(other)), float(v.getAcceleration(other)),
                                     float(v.getLength(other)), float(v.getWidth(other)),
                                     tuple(route[k + 1:k + 1 + NEXT_EDGES])))
        return found

    def link_state(self, tls_id: str, link_index: int) -> str:
        """The current signal of one link of a traffic light (r, y, g, G, ...), read once
        per step."""
        state = self._signals.get(tls_id)
        if state is None:
            state = self._signals[tls_id] = \
                self.api.trafficlight.getRedYellowGreenState(tls_id)
        return state[link_index]

    def time_to_switch(self, tls_id: str) -> float:
        """s until a traffic light's current phase ends, read once per step."""
        left = self._switches.get(tls_id)
        if left is None:
            left = self._switches[tls_id] = (self.api.trafficlight.getNextSwitch(tls_id)
                                             - self.api.simulation.getTime())
        return left

    def collisions(self) -> list[tuple[str, str, str, str]]:
        """(collider, victim, kind, lane) of this step's collisions."""
        return [(c.collider, c.victim, c.type, c.lane)
                for c in self.api.simulation.getCollisions()]

    def teleported(self) -> list[str]:
        return list(self.api.simulation.getStartingTeleportIDList())

    def vehicle_count(self) -> int:
        return int(self.api.vehicle.getIDCount())


@contextlib.contextmanager
def _stderr_into(file: IO[str]) -> Iterator[None]:
    """File descriptor 2, where SUMO prints its errors, into ``file`` for a while (libsumo
    runs in this process; a traci SUMO keeps the file as its stderr)."""
    sys.stderr.flush()
    saved = os.dup(2)
    os.dup2(file.fileno(), 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def _sumo_message(said: str, exc: BaseException) -> str:
    """One line of what SUMO printed (its errors) and what it raised."""
    lines = [line.strip().removeprefix("Error: ") for line in said.splitlines()
             if line.strip() and not line.startswith(("Warning", "Quitting"))]
    printed, raised = " ".join(lines), one_line(exc)
    if not printed:
        return raised
    return printed if raised in printed else f"{printed} ({raised})"
