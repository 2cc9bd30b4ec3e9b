"""Never stuck without a word: a run whose ego makes no progress along its path for
``timeout`` s ends with status ``stuck`` and the reason it was waiting.

The default timeout (300 s, ``planner.stuck_after``) is above any signal cycle, so a car
waiting at a red light is never called stuck; a leader that stands for good, a foe that
never lets it go or a turn it cannot make are.
"""

from __future__ import annotations

from dataclasses import dataclass

PROGRESS = 1.0  # m along the path that counts as progress
CLOSE = 15.0  # m: a standing leader or a red stop line this close is what the ego waits for

LEADER, RED_LIGHT, FOE, NONE = "leader standing", "red light", "waiting for a foe", "none"
LANE_GAP = "waiting for a gap to change lane"


def waiting_for(leader_gap: float, leader_speed: float, light_distance: float,
                light_state: str, yield_distance: float,
                change_wait: float = float("inf")) -> str:
    """Why a standing ego waits (distances in m from its front bumper, speeds in m/s;
    ``yield_distance``: to its nearest stop, a junction's or the place where it waits for
    a planned lane change's gap, ``change_wait``: to the latter)."""
    if leader_gap < CLOSE and leader_speed < 0.1:
        return LEADER
    if light_distance < CLOSE and light_state in ("r", "R", "y", "Y"):
        return RED_LIGHT
    if yield_distance < CLOSE:
        return LANE_GAP if change_wait <= yield_distance else FOE
    return NONE


@dataclass
class ProgressWatch:
    """Watches the ego's arc length; ``stuck`` once it has not advanced ``PROGRESS`` m for
    ``timeout`` s."""

    timeout: float  # s
    mark_s: float = float("-inf")  # m, where it last made progress
    mark_time: float = 0.0  # s, when
    stuck: bool = False

    def update(self, time: float, s: float) -> bool:
        """Record the ego at arc length ``s`` [m] at ``time`` [s]; True once stuck."""
        if s >= self.mark_s + PROGRESS:
            self.mark_s, self.mark_time = s, time
        elif time - self.mark_time >= self.timeout:
            self.stuck = True
        return self.stuck
