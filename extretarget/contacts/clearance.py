"""Object-environment non-penetration: every freestanding state is clear of the wall and obstacles.

Implicit in every σ^x (a freestanding object cannot overlap the environment); the paper leaves it to
its push retargeting, we check it for every goal. Signed distances from coal: box-box for obstacles,
box-half-space for the wall; penetration depths are horizontal.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from ..formats import ObjectSpec, Scene

#: Allowed overlap (m): contact with the wall is exact only up to the solver's tolerance.
PENETRATION_TOL = 1e-4
_PRISM_HALF_HEIGHT = 10.0


class Clearance:
    name = "clearance"

    def __init__(self, scene: Scene, obj: ObjectSpec, include_wall: bool = True):
        self.shape = coal.Box(*obj.extents)
        self.offset = obj.center_O
        self.bodies = []
        if scene.wall is not None and include_wall:
            # The wall bounds the workspace: a half-space, so an overlapping object is always
            # resolved toward the robot, never through to the far side.
            n = scene.wall.normal_W
            self.bodies.append(("wall", coal.Halfspace(n, float(n @ scene.wall.p_WF)), pin.SE3.Identity()))
        for o in scene.obstacles:
            # Object and obstacles both stand on the ground, so they overlap exactly when their
            # footprints do; an obstacle as a tall prism makes every escape direction horizontal
            # (a short obstacle would otherwise be escaped "upward", which no resting pose can do).
            prism = coal.Box(o.size[0], o.size[1], 2 * _PRISM_HALF_HEIGHT)
            X = o.X_WB.copy()
            X.translation[2] = 0.0
            self.bodies.append((o.name, prism, X))
        self._tf = [coal.Transform3s(X.rotation, X.translation) for _, _, X in self.bodies]
        self._req = coal.DistanceRequest()
        self._req.enable_signed_distance = True

    def distances(self, X_WO: pin.SE3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Signed distances to each body, unit normals (body -> object) and the object's witness points."""
        tf = coal.Transform3s(X_WO.rotation, X_WO.rotation @ self.offset + X_WO.translation)
        d = np.empty(len(self.bodies))
        normals = np.zeros((len(self.bodies), 3))
        points = np.zeros((len(self.bodies), 3))
        for i, ((_, shape, _), tf_b) in enumerate(zip(self.bodies, self._tf)):
            res = coal.DistanceResult()
            d[i] = coal.distance(shape, tf_b, self.shape, tf, self._req, res)
            normals[i] = res.normal
            points[i] = res.getNearestPoint2()
        return d, normals, points

    def eq(self, X_WO: pin.SE3) -> np.ndarray:
        return np.zeros(0)

    def ineq(self, X_WO: pin.SE3) -> np.ndarray:
        return self.distances(X_WO)[0] + PENETRATION_TOL

    def report(self, X_WO: pin.SE3) -> dict[str, float]:
        if not self.bodies:
            return {}
        d = self.distances(X_WO)[0]
        return {"penetration_mm": float(max(0.0, -np.min(d))) * 1e3}
