"""σ^x `wall`: a lower edge of the object's bounding box lies on the wall's bottom edge line.

Paper Sec. IV-B: of the 4 bounding-box vertices closest to the wall, the 2 lowest lie on the wall
(its bottom edge line, where wall face meets ground), and the object touches the wall without
penetrating it. The two vertices are chosen once, at the pose the solver starts from, so the
requirement is a smooth function of the pose during a solve.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import geometry
from ..formats import Wall as WallSpec


class Wall:
    name = "wall"

    def __init__(self, wall: WallSpec, corners_O: np.ndarray, X_start: pin.SE3):
        self.wall = wall
        self.corners_O = corners_O
        self.n, self.t, self.p = wall.normal_W, wall.tangent_W, wall.p_WF
        c = geometry.transform_points(X_start, corners_O)
        nearest = np.argsort((c - self.p) @ self.n)[:4]
        self.edge = nearest[np.argsort(c[nearest, 2])[:2]]   # indices of the two contact vertices

    def signed_distances(self, X_WO: pin.SE3) -> np.ndarray:
        """Distance of every corner from the wall face plane (positive on the robot side)."""
        return (geometry.transform_points(X_WO, self.corners_O) - self.p) @ self.n

    def eq(self, X_WO: pin.SE3) -> np.ndarray:
        """Normal offset and height of the two contact vertices: all 0 on the bottom edge line."""
        c = geometry.transform_points(X_WO, self.corners_O[self.edge])
        return np.concatenate([(c - self.p) @ self.n, c[:, 2]])

    def ineq(self, X_WO: pin.SE3) -> np.ndarray:
        """No corner behind the wall face, contact vertices within the wall's length."""
        c = geometry.transform_points(X_WO, self.corners_O[self.edge])
        along = (c - self.p) @ self.t
        half = 0.5 * self.wall.length
        return np.concatenate([self.signed_distances(X_WO), half - along, half + along])

    def report(self, X_WO: pin.SE3) -> dict[str, float]:
        c = geometry.transform_points(X_WO, self.corners_O[self.edge])
        off_line = np.hypot((c - self.p) @ self.n, c[:, 2])
        edge = c[1] - c[0]
        misalign = np.degrees(np.arcsin(min(1.0, abs(edge @ self.n) / np.linalg.norm(edge))))
        along = np.abs((c - self.p) @ self.t)
        return {
            "wall_mm": float(np.max(off_line)) * 1e3,
            "wall_deg": float(misalign),
            "wall_penetration_mm": float(max(0.0, -np.min(self.signed_distances(X_WO)))) * 1e3,
            "wall_overhang_mm": float(max(0.0, np.max(along) - 0.5 * self.wall.length)) * 1e3,
        }
