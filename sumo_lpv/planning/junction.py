"""Right of way at junctions by conflict areas: gap acceptance with a commit point.

A junction on the ego's path is a list of conflict areas, each a stretch [enter, exit] of
the ego's path (arc length, m) that a foe lane crosses or merges into, with the foes that
approach it. The ego's occupancy of an area is the time from its front bumper reaching
``enter`` to its rear bumper leaving ``exit`` if it drove on now (accelerating with
``GoProfile``); a foe's is from its earliest arrival (accelerating with ``FOE_ACCEL`` up to
``FOE_SPEED_FACTOR`` times its lane's limit) to its exit at no more than its present speed.
An area is free when, for every foe that counts, the two windows are ``GAP_MARGIN`` s apart.

Foes that count: those with priority over the ego, and those that must yield to it but
are not visibly going to stop. A foe that a red or amber light stops does so whether it
sees the ego or not, at its stop line: it is trusted when braking and needing no more than
``FOE_MAX_DECEL`` to stop there (or needing no more than ``FOE_PLAIN_DECEL``); past the
line its light no longer stops it (``sumo.junctions``). Trusted to stop for its amber by
the 44 m to the area, a car 2.8 m before its line at 6 m/s crossed it and drove on across
the Diagonal's 56 m link into a fleet car that had set off from its internal stop as its
own light turned green (penetration study, share 0.1, density 120, seed 2, d9, 269.6 s).
A foe that yields by the road's priority
only does so if it notices the ego, which SUMO's drivers do not always do for a moveToXY
ego (``sumo.junctions``): it is trusted only while it needs no more than
``FOE_PLAIN_DECEL`` to stop before the area, braking or not (its braking may be for its
own leader), and could still stop there with ``FOE_MAX_DECEL`` if it drove on at its speed
until the ego reaches the area and noticed it only then. Without the second test, the ego
set off from its stop line as its light turned green ahead of a turner whose own light
turned to a permissive green 40 m before the area at 7.3 m/s, needing 0.66 m/s^2: that one
drove on, and they met at the crossing 1.9 s apart, TTC 0.88 s (barcelona_grid, density
120, seed 8, g0, SUMO's drivers not seeing a moveToXY ego when their light turns green:
eclipse-sumo/sumo issues 6140 and 6152).

Into a merge (the foe's link leads onto the lane the ego's leads to), the ego goes behind a
foe only once that foe has entered the area. SUMO orders two cars on links that merge by
their distances to the merge, whatever their priority (its ``getLeader`` gives the one
nearer as the other's leader), and a yielding car that set off at its stop line as a
car with priority came on at 10 m/s, 1.4 s from the area, to follow it 1.5 s behind,
became that car's leader the moment it was on its link: the car with priority braked
hard inside the junction, then, once SUMO had it ahead again, drove on beside the one that
had set off, which SUMO's ``getLeader`` never gave it as a leader, and they met where the
links merge (Berlin with a fleet of share 0.5, seeds 3, 5 and 7: fleet cars turning left
from 187123053#6 into the straight from -45875465.50 at 1906421964).

Waiting places: the junction's entry (the stop line) and SUMO's internal stops on the ego's
link (where a left turn waits for the oncoming traffic; INTERNAL_STOP_MARGIN before the
stop, where SUMO still has the car before its internal junction), each moved back to stand
clear of the areas of the links that have priority over the ego; inside the areas of links
that must yield to it the car may stand, as SUMO's own left-turners do. The area of a
priority link beyond an internal stop begins at that stop (``from_internal_stops``): SUMO
has a car past its internal junction in the way of the links that junction guards, whatever
the geometry, and so do its drivers and its SSM device. Left where the lanes cross (10-19 m
on barcelona_grid's left turns), the ego set off while an oncoming car was still coming;
SSM logged a crossing with both cars in the conflict area (a "collision", TTC 0), or a PET
of 0.05-0.6 s, at the internal junction (density 80, seeds 2-10), where SUMO's own
left-turners leave with a PET of 1.2-1.9 s. The ego may pass a waiting place only when
every area up to the next waiting place is free, and every area begun before it that it has
not left (a yielding link's, which it may stand in: a foe standing there is still in its
way); once it cannot stop before a waiting place (``emergency_decel``) it is committed to
the areas behind it. Only areas begun from the place on were asked at an internal stop
before: a fleet car waiting at d11's (barcelona_grid, left from Dne9), its front 0.2 m into
the area of the opposite left turn, which yields to it, set off as its light turned green
into a car of that turn standing in the area at the tail of a queue (penetration study,
share 1.0, density 120, seed 1, 311.9 s); 21 left turns of barcelona_grid waited 0.2-5.2 m
inside such an area (R4e4 -> Dne8 at d9: 5.2 m) with their places SPOT_MARGIN before the
stop.
Keep-clear: the ego does not pass the junction's entry while the leader beyond it leaves
less than its length and minimum gap behind the junction's exit, nor while a queue
standing on the lane beyond would, once the cars ahead of the ego on the way (inside the
junction, and behind the queue's last car on that lane) have joined it, each with the
ego's minimum gap (as SUMO's drivers count the space behind a junction,
``MSVehicle::checkRewindLinkLanes``). With the leader alone, four fleet cars entered d7's
42 m link behind a car that stopped 4 m onto Dne6 to wait for a lane change, the last two
(372.9 s, 377.7 s) while it crept there at under 1 m/s behind their moving leaders, and
stood inside the junction until the run ended stuck (penetration study, share 1.0,
density 120, seed 4). The first two entered while it still drove inside at 3-7 m/s, as
SUMO's drivers would have.

Everything is in SI units; no SUMO here (see ``sumo.junctions`` for the network side).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

GAP_MARGIN = 1.5  # s between the ego's and a foe's occupancy of an area
FOE_ACCEL = 2.6  # m/s^2, a foe's acceleration for its earliest arrival (SUMO's car default)
FOE_SPEED_FACTOR = 1.2  # a foe may drive this much over its lane's limit
FOE_MIN_SPEED = 1.0  # m/s: a foe's exit is never counted faster than this
FOE_PLAIN_DECEL = 1.0  # m/s^2: a yielding foe not braking yet stops if it needs no more
FOE_MAX_DECEL = 4.0  # m/s^2: a braking yielding foe stops if it needs no more than this
FOE_BRAKING = -0.5  # m/s^2: a foe with less acceleration than this is braking
SPOT_MARGIN = 0.5  # m between a waiting car and the conflict areas around it
STOP_TOLERANCE = 0.3  # m a standing car may be past its waiting place (tracking)
COMMIT_TOLERANCE = 2.0 * STOP_TOLERANCE  # m past it a car still counts as waiting there
# m between the waiting place before an internal stop and that stop: a car standing up to
# COMMIT_TOLERANCE past its place keeps its front bumper SPOT_MARGIN before it. SUMO, which
# places the car by its front bumper, then still has it on the link's first part: on the
# part after the internal junction, SUMO's drivers on the links it crosses stop for it as
# for a car already crossing, while it waits for them (penetration study, density 40,
# share 0.3, seed 1: bg119 stood 0.1 m before d9's internal stop from 280.5 s, on :d9_19
# for SUMO, a SUMO car with priority stopped 2.6 m before their conflict, and neither
# moved again; d9 gridlocked, 225 trips finished against 345-353 on the other seeds)
INTERNAL_STOP_MARGIN = SPOT_MARGIN + COMMIT_TOLERANCE
KEEP_CLEAR_SPEED = 2.0  # m/s: a leader slower than this beyond the junction is queued


class GoProfile(NamedTuple):
    """How the ego would cross if it went now: ``accel`` [m/s^2] for its earliest entry,
    ``slow_accel`` [m/s^2] for its latest exit, up to ``cap`` [m/s]."""

    accel: float
    slow_accel: float
    cap: float


class Foe(NamedTuple):
    """A vehicle approaching one conflict area, along its own way."""

    to_enter: float  # m, front bumper to the area's start (<= 0: inside or past it)
    to_exit: float  # m, front bumper to where its rear leaves the area
    speed: float  # m/s
    accel: float  # m/s^2, now
    lane_speed: float  # m/s, its lane's limit
    must_yield: bool  # the ego has priority over it (road priority or its light)
    for_signal: bool = False  # ... and it is its light (red, amber) that stops it
    to_stop: float | None = None  # m, front bumper to its stop line (None: the area's start)


class Area(NamedTuple):
    """A stretch [enter, exit] (m, ego path arc length) that a foe lane crosses, or merges
    into (``merge``: the foe's link leads onto the lane the ego's leads to)."""

    enter: float
    exit: float
    foes: tuple[Foe, ...] = ()
    merge: bool = False


class Approach(NamedTuple):
    """One junction as the ego approaches it: the path's entry and exit of the junction
    (m), its conflict areas, the leader's rear (m, inf: none) and speed [m/s] for
    keep-clear, the internal stops (m), per area whether its link has priority, and the
    queue on the lane beyond for keep-clear: where the rear of the last car standing there
    is (m behind the exit, inf: none stands) and the lengths [m] of the cars that will join
    it ahead of the ego (on the way through the junction, and behind it on that lane)."""

    entry: float
    exit: float
    areas: tuple[Area, ...]
    leader_rear: float = math.inf
    leader_speed: float = 0.0
    stops: tuple[float, ...] = ()
    priority: tuple[bool, ...] = ()  # per area; missing: True
    queue_rear: float = math.inf
    joining: tuple[float, ...] = ()


class Ego(NamedTuple):
    """The ego: front bumper at ``front`` (m, path arc length), ``speed`` [m/s], its
    ``length`` [m] and minimum gap [m], its braking limit [m/s^2]."""

    front: float
    speed: float
    length: float
    min_gap: float
    emergency_decel: float


GO, YIELD, WAIT_INSIDE, KEEP_CLEAR = "went", "yielded", "waited_in_junction", "kept_clear"
JUNCTION_DECISIONS = (GO, YIELD, WAIT_INSIDE, KEEP_CLEAR)


class Decision(NamedTuple):
    """Where to stop (m, path arc length of the front bumper; inf: go) and why."""

    stop_at: float = math.inf
    kind: str = GO


def time_to(distance: float, speed: float, accel: float, cap: float) -> float:
    """s to cover ``distance`` m from ``speed`` accelerating with ``accel`` up to ``cap``."""
    if distance <= 0.0:
        return 0.0
    speed = min(speed, cap)
    if accel <= 0.0:
        return distance / max(speed, 1e-6)
    ramp = (cap * cap - speed * speed) / (2.0 * accel)
    if distance <= ramp:
        return (math.sqrt(speed * speed + 2.0 * accel * distance) - speed) / accel
    return (cap - speed) / accel + (distance - ramp) / cap


def ego_window(ego: Ego, area: Area, go: GoProfile) -> tuple[float, float]:
    """(entry, exit) s of the ego's whole body in ``area`` if it goes now."""
    t_in = time_to(area.enter - ego.front, ego.speed, go.accel, go.cap)
    t_out = time_to(area.exit + ego.length - ego.front, ego.speed, go.slow_accel, go.cap)
    return t_in, t_out


def foe_window(foe: Foe) -> tuple[float, float]:
    """(earliest entry, latest exit) s of a foe; exit inf when it stands in the area."""
    fast = max(foe.speed, FOE_SPEED_FACTOR * foe.lane_speed)
    t_in = time_to(foe.to_enter, foe.speed, FOE_ACCEL, fast)
    if foe.to_exit <= 0.0:
        return t_in, 0.0
    if foe.speed < FOE_MIN_SPEED:
        return t_in, math.inf
    return t_in, foe.to_exit / foe.speed


def will_stop(foe: Foe, ego_arrival: float) -> bool:
    """A foe that must yield will visibly stop before the area that the ego reaches in
    ``ego_arrival`` s (see the module doc)."""
    if not foe.must_yield or foe.to_enter <= 0.0:
        return False
    if foe.for_signal:
        stop = foe.to_enter if foe.to_stop is None else foe.to_stop
        if stop <= 0.0:
            return False
        needed = foe.speed * foe.speed / (2.0 * stop)
        return needed <= (FOE_MAX_DECEL if foe.accel < FOE_BRAKING else FOE_PLAIN_DECEL)
    needed = foe.speed * foe.speed / (2.0 * foe.to_enter)
    left = foe.to_enter - foe.speed * ego_arrival  # m, if it notices the ego that late
    return (needed <= FOE_PLAIN_DECEL and left > 0.0
            and foe.speed * foe.speed <= 2.0 * FOE_MAX_DECEL * left)


def area_free(ego: Ego, area: Area, go: GoProfile) -> bool:
    """No counting foe occupies ``area`` within GAP_MARGIN of the ego's passage; into a
    merge, a foe the ego would follow has entered the area (see the module doc)."""
    if not area.foes:
        return True
    t_in, t_out = ego_window(ego, area, go)
    for foe in area.foes:
        if will_stop(foe, t_in):
            continue
        f_in, f_out = foe_window(foe)
        if t_out + GAP_MARGIN <= f_in:
            continue
        if f_out + GAP_MARGIN <= t_in and not (area.merge and foe.to_enter > 0.0):
            continue
        return False
    return True


def waiting_spots(approach: Approach) -> list[float]:
    """Front-bumper positions (m) where the car can wait: the junction's entry, then
    INTERNAL_STOP_MARGIN before each internal stop, moved back before the first area of a
    link with priority beyond it (dropped when that leaves it at the entry)."""
    spots = [approach.entry]
    priority = approach.priority or (True,) * len(approach.areas)
    for stop in approach.stops:
        spot = stop - INTERNAL_STOP_MARGIN
        ranked = sorted(zip(approach.areas, priority, strict=True), reverse=True)
        for area, first in ranked:  # from the farthest back
            if first and area.exit > spot > area.enter - SPOT_MARGIN:
                spot = area.enter - SPOT_MARGIN
        if spot > spots[-1] + SPOT_MARGIN:
            spots.append(spot)
    return spots


def can_stop(ego: Ego, at: float) -> bool:
    """The ego can stop its front bumper at ``at`` (m) with its braking limit, or up to
    COMMIT_TOLERANCE m past it: twice the planner's STOP_TOLERANCE (the stop it is asked
    for there, ``local_planner.plan_target`` with ``Traffic.yield_tolerance``). Without a
    tolerance in the braking distance, a car creeping onto its waiting place at 0.15 m/s, a
    few centimetres past it, counted as committed and set off into a busy area
    (barcelona_grid, density 120, seeds 6 and 10, Stanley: hit at d12's left turn); with
    the planner's own, a car the planner had brought to rest at its tolerance, 0.31 m past
    the place with its tracking error, did so too: the ego, told to wait again at its
    internal stop at Berlin's cluster 101333380 as a car coming on was no longer sure to
    yield, and a fleet car that hit it there (fleet share 0.5, seed 7, with the merge rule of
    the module doc)."""
    room = at - ego.front
    return (room > -COMMIT_TOLERANCE
            and ego.speed * ego.speed <= 2.0 * ego.emergency_decel * (room + COMMIT_TOLERANCE))


def from_internal_stops(approach: Approach) -> Approach:
    """``approach`` with each area of a priority link that lies beyond an internal stop
    begun at the nearest such stop (see the module doc)."""
    if not approach.stops:
        return approach
    priority = approach.priority or (True,) * len(approach.areas)
    areas = []
    for area, first in zip(approach.areas, priority, strict=True):
        before = [stop for stop in approach.stops if stop <= area.enter]
        areas.append(area._replace(enter=before[-1]) if first and before else area)
    return approach._replace(areas=tuple(areas))


def decide(ego: Ego, approach: Approach, go: GoProfile) -> Decision:
    """Where the ego must wait for this junction, if anywhere (see the module doc)."""
    if can_stop(ego, approach.entry) and _queued_beyond(ego, approach):
        return Decision(approach.entry, KEEP_CLEAR)
    if not any(area.foes for area in approach.areas):
        return Decision()
    approach = from_internal_stops(approach)
    spots = waiting_spots(approach)
    for k, spot in enumerate(spots):
        end = spots[k + 1] if k + 1 < len(spots) else math.inf
        stretch = [a for a in approach.areas if a.enter < end and a.exit > spot
                   and a.exit + ego.length > ego.front]
        if not can_stop(ego, spot):
            continue  # committed: it crosses what lies before the next spot
        if not all(area_free(ego, a, go) for a in stretch):
            return Decision(spot, YIELD if k == 0 else WAIT_INSIDE)
    return Decision()


def _queued_beyond(ego: Ego, approach: Approach) -> bool:
    """The leader stands (nearly) less than the ego's room beyond the junction's exit, or
    the queue on the lane beyond leaves less than that once the cars ahead of the ego on
    the way have joined it (see the module doc)."""
    need = ego.length + ego.min_gap
    left = approach.queue_rear - sum(length + ego.min_gap for length in approach.joining)
    return left < need or (approach.leader_speed < KEEP_CLEAR_SPEED
                           and approach.leader_rear > approach.entry
                           and approach.leader_rear - approach.exit < need)


@dataclass
class DecisionCounts:
    """Junction decisions of a run, each junction counted once per kind that happened
    there while it bound the ego (``went``: crossed without a stop asked)."""

    counts: dict[str, int] = field(
        default_factory=lambda: dict.fromkeys(JUNCTION_DECISIONS, 0))
    _seen: dict[str, set[str]] = field(default_factory=dict)

    def asked(self, junction: str, kind: str) -> None:
        """A stop of ``kind`` was asked before ``junction`` and bound the ego."""
        kinds = self._seen.setdefault(junction, set())
        if kind not in kinds:
            kinds.add(kind)
            self.counts[kind] += 1

    def passed(self, junction: str) -> None:
        """The ego left ``junction``: ``went`` if nothing stopped it there."""
        if not self._seen.pop(junction, None):
            self.counts[GO] += 1
