"""The local planner: pose, speed and yaw-rate references that respect traffic.

At the kinematic rate (every ``update``) it turns what the ego sees into an envelope over
the next ``horizon`` metres of its path: the lane speed limits, a lateral-acceleration
limit on curvature, the traffic light ahead (stop at the stop line on red, and on amber
when it can stop comfortably) and the end of the route, and the leader (Krauss's safe
speed, in the leader's moving frame: ``follow_target``). A virtual reference car then
follows that target with acceleration and jerk limits (``speed_profile.advance``) at the
inner rate, reading it as it was at the last update; its pose on the path, with the
steady-state sideslip, is the reference.
Positions are arc lengths of the ego's CoG path.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sumo_lpv.jit import bind
from sumo_lpv.planning.reference import ReferencePoint, reference_point
from sumo_lpv.planning.reference_path import ReferencePath
from sumo_lpv.planning.slip import NO_SLIP, SteadySlip
from sumo_lpv.planning.speed_profile import (
    SpeedLimits,
    advance,
    envelope_at,
    limit_backward,
    preview_time,
    read_envelope,
    speed_limit,
    time_to_reach,
)

RESYNC_DISTANCE = 5.0  # m: a reference this far from the car starts again from the car
# Approaching a place where it waits for others (a junction's conflict, a lane change's
# gap), the car keeps at least WAIT_APPROACH_TIME s to the area beyond it at its speed, the
# area taken to begin WAIT_AREA_GAP m past the waiting place (``junction.SPOT_MARGIN``).
# Braking to it on the envelope alone (80 % of max_decel), the ego came within 1.4 s of
# the conflict area at 2.2 m/s while the oncoming car was in it: SUMO's SSM device counts
# that as a time to collision under 1.5 s (barcelona_grid, density 80, seeds 4 and 8).
WAIT_APPROACH_TIME = 2.0  # s
WAIT_AREA_GAP = 0.5  # m


class Traffic(NamedTuple):
    """What constrains the ego at one kinematic step (distances from the ego's CoG)."""

    leader_gap: float = float("inf")  # m, ego front bumper to leader rear bumper
    leader_speed: float = 0.0  # m/s
    light_distance: float = float("inf")  # m, ego front bumper to the next stop line
    light_state: str = ""  # SUMO link state of that light: r, y, G, g, ...
    light_id: str = ""
    side_gap: float = float("inf")  # m, to the leader on the lane the path changes to
    side_speed: float = 0.0  # m/s
    yield_distance: float = float("inf")  # m, front bumper to a conflict it must yield at
    # m past that stop the car may still come to rest: a junction's waiting place counts a
    # car up to junction.STOP_TOLERANCE past it as able to stop there (``junction.can_stop``),
    # so must the planner; a lane change's wait does not (0)
    yield_tolerance: float = 0.0
    # that stop is a lane change's wait, where the car stands only if the gap does not come:
    # it neither glides to it (``speed_profile.advance``) nor keeps WAIT_APPROACH_TIME to
    # it, but brakes for it on the envelope. Glided to from 130 m off, the car slowed from
    # 13.9 to 4.7 m/s into an edge whose target lane was free, and changed at once
    # (netgenerate's grid, two lanes, route seed 5, D5 -> C5 -> B5)
    yield_wait_only: bool = False
    light_amber_left: float = float("inf")  # s until that light's amber ends (inf: unknown)


class PlannerLimits(NamedTuple):
    """The planner's settings (SI units)."""

    speed: SpeedLimits
    emergency_decel: float
    min_gap: float
    time_headway: float
    stop_line_margin: float
    horizon: float
    end_margin: float = 1.0  # m before the end of the path


@njit(cache=True, inline="always")
def speed_behind(room, leader_speed, decel, headway):
    """The highest speed [m/s] ``room`` m short of where the car would stand behind its
    leader from which, driving on for ``headway`` s and then braking with ``decel``
    [m/s^2], it stops behind the leader braking with ``decel`` from ``leader_speed``:
    v T + v^2 / 2d <= room + v_l^2 / 2d, Krauss's safe speed (SUMO's own car-following
    model). Following at the leader's speed, the gap is min_gap + T v."""
    reach = leader_speed * leader_speed + 2.0 * decel * room
    if reach <= 0.0:
        return 0.0
    lag = decel * headway
    return np.sqrt(lag * lag + reach) - lag


@njit(cache=True)
def follow_target(room, leader_speed, v, decel, headway, preview):
    """(v_env [m/s], a_env [m/s^2], speed allowed now [m/s]) of following a leader ``room``
    m ahead of where the car would stand behind it, for a car at ``v``: ``speed_behind``,
    read where the car will be relative to the leader ``v preview`` s on, and its rate as
    the room changes at v_l - v. Read in the leader's moving frame, not as a fixed braking
    curve of the envelope: there the constraint of a leader setting off read as braking
    (a_env < 0, about -d v / (v + d T)), and with the time headway on the leader's speed a
    car stood until the gap had grown by T v_l: queues left a green light at 2.8 s per car
    against SUMO's drivers' 1.7 s, each car setting off 1.7 s after the one ahead against
    their 0.3-0.6 s, and kept 2.2 s gaps where they planned 1.2 s (one lane, a 30 s green,
    1800 vehicles/h). Where not even a stop keeps the room (v_env 0: the car is already
    nearer than it could stop behind the leader), there is no rate: read as one,
    (v_l - v) / T sped the car up towards a leader it could not stop behind, and so a slow
    changer beside a faster follower on the lane it changed to, which it then moved over
    into (penetration study, share 1.0, density 120, seed 4: bg121 from 0 to 1.1 m/s on
    R4w2 while bg263 set off beside it, 300.1 s; bg104 into bg440 on C6n3, 282.6 s; such
    followers are now a stop, ``plan_target``)."""
    ahead = room - max(v - leader_speed, 0.0) * preview
    v_env = speed_behind(ahead, leader_speed, decel, headway)
    a_env = decel * (leader_speed - v) / (v_env + decel * headway) if v_env > 0.0 else 0.0
    return v_env, a_env, speed_behind(room, leader_speed, decel, headway)


@njit(cache=True)
def envelope_target(s_grid, cap, s, v, horizon, stop_at, decel, preview, wait_area=np.inf):
    """Plan the envelope over ``horizon`` m from the reference car at (s [m], v [m/s]).

    ``cap`` is the speed cap per point of ``s_grid``; the envelope stops at ``stop_at``
    (v^2 <= 2 decel (stop_at - s), exact between grid points), keeps WAIT_APPROACH_TIME s
    from ``wait_area`` [m] (v <= (wait_area - s) / WAIT_APPROACH_TIME) and can slow down
    with ``decel`` for all of that (``limit_backward``). Returns (v_env, a_env) as the car
    reads it ``v preview`` m ahead (``read_envelope``), and the envelope speed at ``s``.
    """
    lo = max(np.searchsorted(s_grid, s) - 1, 0)
    hi = min(np.searchsorted(s_grid, s + horizon) + 1, len(s_grid))
    grid = s_grid[lo:hi]
    bound = np.empty(hi - lo)
    for i in range(hi - lo):
        x = grid[i]
        bound[i] = min(cap[lo + i] * cap[lo + i], 2.0 * decel * max(stop_at - x, 0.0))
        if wait_area < np.inf:
            bound[i] = min(bound[i], (max(wait_area - x, 0.0) / WAIT_APPROACH_TIME) ** 2)
    v2 = np.maximum(limit_backward(grid, bound, decel), 0.0)
    v_env, a_env = read_envelope(grid, v2, s, s + v * preview)
    return v_env, a_env, envelope_at(grid, v2, s)[0]


class PlanState(NamedTuple):
    """What ``plan_target`` reads and updates: the reference car (s [m], v [m/s], a [m/s^2]),
    its ``target`` (see ``reference_car_step``), the path grid [m] with its speed cap [m/s],
    the limits and the end of the path [m]."""

    car: np.ndarray
    target: np.ndarray
    s_grid: np.ndarray
    cap: np.ndarray
    limits: PlannerLimits
    end: float


class Conditions(NamedTuple):
    """``Traffic`` as the compiled planner reads it (numbers only), for the ego at ``s_ego``
    [m] with speed ``v_ego`` [m/s]; ``decided``: the reference already stops for this light;
    ``amber_left`` [s]: until its amber ends (inf: not amber, or not known)."""

    s_ego: float
    v_ego: float
    leader_gap: float
    leader_speed: float
    side_gap: float
    side_speed: float
    light_distance: float
    light_red: bool
    light_amber: bool
    amber_left: float
    decided: bool
    yield_distance: float
    yield_tolerance: float
    yield_wait_only: bool


@njit(cache=True)
def plan_target(plan, c):
    """Set the reference car's ``plan.target`` for the next kinematic period (see the module
    docstring) under ``Conditions`` ``c``; ``plan.car`` restarts from the ego when it is more
    than ``RESYNC_DISTANCE`` away. Returns whether it stops for the light."""
    car, lim = plan.car, plan.limits
    if abs(car[0] - c.s_ego) > RESYNC_DISTANCE:
        car[0], car[1], car[2] = c.s_ego, c.v_ego, 0.0
    s, v = car[0], car[1]
    stop_at = plan.end
    planned_decel, preview = 0.8 * lim.speed.max_decel, preview_time(lim.speed)
    # traffic light: stop on red; on amber when a comfortable stop is possible, judged to
    # where the car stands (stop_line_margin before the line) or, once it is nearer than
    # that, to the line itself, standing then as soon as braking allows: judged to the
    # margin, a car creeping towards a wait beyond the line, within the margin, crept on
    # over it through the amber (penetration study, share 1.0, density 120, seed 2: bg474,
    # 0.41 m/s 0.8 m out at 310.1 s, over it on red at 313.1 s). Where only a harder stop
    # is possible, the car goes on unless, driving its path's cap, it would reach the line
    # only after the amber's end (``time_to_reach``): a car going on at 12.7 m/s from
    # 27.9 m out slowed for the turn after the line to 5.7 m/s and crossed it on red (the
    # same study, seed 2: bg148)
    stops_for_light = False
    if c.light_distance < np.inf:
        line = c.s_ego + c.light_distance - lim.stop_line_margin
        within = s >= line
        rest = max((line + lim.stop_line_margin if within else line) - s, 1e-3)
        comfortable = v * v <= 2.0 * lim.speed.max_decel * rest
        possible = v * v <= 2.0 * lim.emergency_decel * rest
        late = (c.light_amber and possible and not comfortable and c.amber_left < np.inf
                and time_to_reach(plan.s_grid, plan.cap, s, v, c.s_ego + c.light_distance,
                                  lim.speed.max_accel, planned_decel)
                > c.amber_left)
        if ((c.light_red and (possible or c.decided))
                or (c.light_amber and (comfortable or c.decided or late))):
            stops_for_light = True
            stand = line
            if within and possible:
                stand = s + v * v / (2.0 * (lim.speed.max_decel if comfortable
                                            else lim.emergency_decel))
            stop_at = min(stop_at, stand)
    # a junction conflict where a priority foe comes: wait before it if braking can (up to
    # yield_tolerance past it), approaching it slowly enough (WAIT_APPROACH_TIME); a lane
    # change's wait: a stop not glided to (``glide_at``: the stops it glides to)
    wait_area = np.inf
    glide_at = stop_at
    if c.yield_distance < np.inf:
        line = c.s_ego + c.yield_distance - lim.stop_line_margin
        if v * v <= 2.0 * lim.emergency_decel * max(line - s + c.yield_tolerance, 1e-3):
            stop_at = min(stop_at, line)
            if not c.yield_wait_only:
                glide_at = min(glide_at, line)
                wait_area = line + WAIT_AREA_GAP
    # a standing leader is a stop
    for gap, speed in ((c.leader_gap, c.leader_speed), (c.side_gap, c.side_speed)):
        if gap < np.inf and speed < 0.1:
            stop_at = min(stop_at, c.s_ego + gap - lim.min_gap)
            glide_at = min(glide_at, c.s_ego + gap - lim.min_gap)
    # so is a car on the lane changed to that has not passed yet (side_gap below zero: a
    # follower there, ``ApiBackend._target_lane_constraint``): the car stops where braking
    # with max_decel stops it (within its lane while it can: ``EgoDriver._stops_in_lane``)
    # and lets it pass, for the move over follows the path. Followed in its moving frame
    # instead, one coming on at 15 m/s left room for 5 m/s, and the changer sped up from
    # 2.7 m/s and moved over into it (penetration study, share 1.0, density 120, seed 2:
    # bg76 into bg612 on R4w0, 389.5 s)
    side_gap = c.side_gap
    if side_gap < 0.0:
        stop_now = s + v * v / (2.0 * lim.speed.max_decel)
        stop_at, glide_at, side_gap = min(stop_at, stop_now), min(glide_at, stop_now), np.inf
    v_env, a_env, v_here = envelope_target(plan.s_grid, plan.cap, s, v, lim.horizon, stop_at,
                                           planned_decel, preview, wait_area)
    # leaders (ahead, and on the lane changed to, so the change merges behind them): the
    # target that asks for less acceleration, the envelope's or following one's. The one on
    # the lane changed to is followed T v_l farther back: followed as the leader ahead, a
    # car waiting to change behind one crept up to it as it crept to its own wait, and two
    # cars swapping lanes then each stood for the other (swap_lanes, 20 s lost)
    gain = lim.speed.speed_gain
    for gap, speed, held in ((c.leader_gap, c.leader_speed, 0.0),
                             (side_gap, c.side_speed, lim.time_headway * c.side_speed)):
        if gap < np.inf:
            v_f, a_f, v_now = follow_target(c.s_ego + gap - lim.min_gap - held - s, speed, v,
                                            planned_decel, lim.time_headway, preview)
            if a_f + gain * (v_f - v) < a_env + gain * (v_env - v):
                v_env, a_env = v_f, a_f
            v_here = min(v_here, v_now)
    # emergency: the reference is already faster than the envelope allows here
    decel = lim.emergency_decel if v > v_here + 0.5 else lim.speed.max_decel
    target = plan.target
    target[0], target[1], target[2], target[3], target[4] = v_env, a_env, stop_at, decel, glide_at
    return stops_for_light


@njit(cache=True, inline="always")
def reference_car_step(car, target, s_grid, table, slip, limits, dt):
    """The reference of the car ``car`` (s [m], v [m/s], a [m/s^2]) now, then advance it
    by ``dt`` towards ``target`` (v_env, a_env, stop position [m], braking limit [m/s^2],
    the position of the stop it glides to [m], at or beyond the stop)."""
    now = reference_point(s_grid, table, car[0], car[1], car[2], slip)
    car[0], car[1], car[2] = advance(car[0], car[1], car[2], target[0], target[1],
                                     target[2] - car[0], limits, dt, target[3],
                                     target[4] - car[0])
    return now


_NO_CONDITIONS = Conditions(0.0, 0.0, np.inf, 0.0, np.inf, 0.0, np.inf, False, False, np.inf,
                            False, np.inf, 0.0, False)


class LocalPlanner:
    """Owns the virtual reference car ``car`` = (s, v, a) along ``path``, and the
    ``target`` it follows until the next update (see ``reference_car_step``)."""

    def __init__(self, path: ReferencePath, limits: PlannerLimits, slip: SteadySlip | None,
                 dt: float, s0: float = 0.0) -> None:
        self.limits = limits
        self.slip = slip or NO_SLIP
        self.dt = dt
        self.car = np.array([s0, 0.0, 0.0])
        self.target = np.array([0.0, 0.0, np.inf, limits.speed.max_decel, np.inf])
        self._stop_for_light = ""  # light we decided to stop for
        self.follow(path)

    def follow(self, path: ReferencePath) -> None:
        """Plan along ``path`` from now on (the same arc lengths where the reference car
        is); the reference car, its target and the compiled planner are kept."""
        self.path = path
        self.cap = np.minimum(path.speed_limits, speed_limit(path.path, self.limits.speed))
        plan = PlanState(self.car, self.target, path.path.s, self.cap, self.limits, self.end)
        self._plan = bind(plan_target, plan, per_call=(_NO_CONDITIONS,))

    @property
    def end(self) -> float:
        return self.path.length - self.limits.end_margin

    def update(self, s_ego: float, v_ego: float, traffic: Traffic) -> None:
        """Replan the envelope for the next kinematic period (``plan_target``)."""
        state = traffic.light_state
        stops = self._plan(Conditions(
            float(s_ego), float(v_ego), traffic.leader_gap, traffic.leader_speed,
            traffic.side_gap, traffic.side_speed, traffic.light_distance, state in ("r", "R"),
            state in ("y", "Y"), traffic.light_amber_left,
            traffic.light_id == self._stop_for_light,
            traffic.yield_distance, traffic.yield_tolerance, traffic.yield_wait_only))
        self._stop_for_light = traffic.light_id if stops else ""

    def step(self) -> ReferencePoint:
        """The reference now; then advance the reference car by one inner period."""
        return reference_car_step(self.car, self.target, self.path.path.s,
                                  self.path.path.table, self.slip, self.limits.speed, self.dt)

