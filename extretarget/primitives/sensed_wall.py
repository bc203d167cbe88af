"""Where the wall really is, found by the object resting against it.

G_i against the wall is computed where the scene file puts the wall; a wall that stands up to 1 cm
and 2 deg elsewhere (the realistic model error) leaves such a G_i partly inside the true wall or
short of it, and the primitive that ends there cannot reach it. An object at rest against the wall
shows where the wall is: its clearance from the believed wall plane. `SensedWall` gathers those
clearances along the wall and moves G_i out or in to the wall found, by at most G_i's tolerance:
the contact requirement 'wall' with the wall where the object touched it.
"""

from __future__ import annotations

import numpy as np

#: s of tracker frames averaged per window, and the motion toward the wall (m) less than which from
#: one window's mean to the next the object is taken to be against it (5 mm tracker noise per
#: frame, ~1.3 mm averaged over 0.5 s).
WALL_STALL_S = 0.5
WALL_STALL = 0.002


class WindowMeans:
    """Means of tracked values (position, clearance) over consecutive windows of a given length:
    how far they moved between the last two; `last` is the latest window's mean."""

    def __init__(self, t0: float):
        self.t0, self.sum, self.n, self.last = t0, 0.0, 0, None

    def add(self, t: float, v, length: float = WALL_STALL_S):
        """Add a sample; at the end of a window, the change of its mean from the previous
        window's (None before two windows have ended)."""
        self.sum = self.sum + np.asarray(v, dtype=float)
        self.n += 1
        if t - self.t0 < length:
            return None
        mean, last = self.sum / self.n, self.last
        self.t0, self.sum, self.n, self.last = t, 0.0, 0, mean
        return None if last is None else mean - last


class SensedWall:
    """The object's clearance c from the believed wall plane at places s along it while it rested
    against the true wall: a line c(s) fitted by least squares once the places span `SPAN` (a wall
    turned 2 deg from belief leans 3.5 mm over 10 cm), their mean before."""

    SPAN = 0.05     # m

    def __init__(self, wall):
        self.p_WF, self.t_W, self.n_W = wall.p_WF[:2], wall.tangent_W[:2], wall.normal_W
        self.s: list[float] = []
        self.c: list[float] = []

    def add(self, p_W, clearance: float) -> None:
        self.s.append(float((np.asarray(p_W)[:2] - self.p_WF) @ self.t_W))
        self.c.append(float(clearance))

    def clearance_at(self, p_W) -> float | None:
        """The clearance from the believed wall plane at which the wall was found beside p_W
        (None before the object has rested against it)."""
        if not self.s:
            return None
        s, c = np.asarray(self.s), np.asarray(self.c)
        if np.ptp(s) < self.SPAN:
            return float(c.mean())
        slope, at0 = np.polyfit(s, c, 1)
        return float(at0 + slope * (np.asarray(p_W)[:2] - self.p_WF) @ self.t_W)

    def goal_at(self, goal, scene):
        """G_i moved along the wall normal to where the object found the wall, by at most its
        tolerance (G_i itself before the object has rested against the wall)."""
        found = self.clearance_at(goal.X.translation)
        if found is None:
            return goal
        shift = float(np.clip(found - scene.wall_clearance(goal.X), -goal.pos_tol, goal.pos_tol))
        return goal.model_copy(update={"xyz": (goal.X.translation + shift * self.n_W).tolist()})
