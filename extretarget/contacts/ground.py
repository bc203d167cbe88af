"""σ^x `ground`: the object rests on one of its bounding-box faces on the ground (z = 0).

A freestanding state on a flat ground: the face whose normal points most nearly down lies in the
ground plane. Residual: the heights of that face's 4 corners (all 0 when satisfied).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .. import geometry


class Ground:
    name = "ground"

    def __init__(self, corners_O: np.ndarray):
        self.corners_O = corners_O

    def face_corners(self, X_WO: pin.SE3) -> np.ndarray:
        """World positions (4, 3) of the 4 lowest corners: the face the object rests on."""
        c = geometry.transform_points(X_WO, self.corners_O)
        return c[np.argsort(c[:, 2])[:4]]

    def eq(self, X_WO: pin.SE3) -> np.ndarray:
        return self.face_corners(X_WO)[:, 2]

    def ineq(self, X_WO: pin.SE3) -> np.ndarray:
        return geometry.transform_points(X_WO, self.corners_O)[:, 2]

    def report(self, X_WO: pin.SE3) -> dict[str, float]:
        z = self.face_corners(X_WO)[:, 2]
        # tilt of the resting face: angle between world z and the object axis closest to it
        tilt = float(np.degrees(np.arccos(np.clip(np.max(np.abs(X_WO.rotation[2, :])), -1.0, 1.0))))
        return {"ground_mm": float(np.max(np.abs(z))) * 1e3, "ground_deg": tilt}
