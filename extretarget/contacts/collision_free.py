"""Robot collision-freedom against the environment, the object and itself (coal, convex hulls).

Every pair of the scene's `robot.RobotWorld` must keep a signed distance >= 0, except the pairs a
contact requirement sets itself (the finger-object pairs of `top` and `antipodal`, which must touch).
The solver asks for a small margin beyond 0 so that solutions stay clear after rounding; the report
measures penetration against 0.
"""

from __future__ import annotations

import numpy as np

#: Clearance (m) the solver keeps between the robot and everything else.
MARGIN = 1e-3


class CollisionFree:
    name = "collision_free"

    def __init__(self, world, exclude: tuple[int, ...] = (), margin: float = MARGIN):
        self.pairs = np.array([k for k in range(world.n_pairs) if k not in exclude], dtype=int)
        self.margin = margin

    def eq(self, world) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(0), np.zeros((0, 8))

    def ineq(self, world) -> tuple[np.ndarray, np.ndarray]:
        d, J = world.clipped_distances(self.pairs)
        return d - self.margin, J

    def worst_pair(self, world) -> tuple[str, float]:
        """Name and signed distance (m) of the closest pair."""
        i = int(np.argmin(world.distances[self.pairs]))
        return world.pair_names[self.pairs[i]], float(world.distances[self.pairs[i]])

    def report(self, world) -> dict[str, float]:
        return {"collision_free_mm": float(max(0.0, -world.distances[self.pairs].min())) * 1e3}
