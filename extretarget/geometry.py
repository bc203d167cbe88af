"""Rigid transforms, pose interpolation and bounding boxes.

Transforms are `pinocchio.SE3` (monogram notation: ``X_WO`` is the pose of frame O in W);
single rotations and quaternion conversions go through Pinocchio (Eigen): SciPy's `Rotation`
costs ~0.1-0.2 ms per call since its array-API layer (SciPy >= 1.15), far too slow for the
planner and the control ticks; SciPy stays for slerp. Quaternions are xyzw everywhere.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation, Slerp

# Sign pattern of the 8 corners of a box centred at its frame origin.
_CORNER_SIGNS = np.array(
    [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float
)


def quat_matrix(quat_xyzw) -> np.ndarray:
    """Rotation matrix of an xyzw quaternion (normalised first, as SciPy does)."""
    return pin.Quaternion(np.asarray(quat_xyzw, dtype=float)).normalized().matrix()


def matrix_quat(R: np.ndarray) -> np.ndarray:
    """xyzw quaternion of a rotation matrix, with SciPy's sign choice (the component Shepperd's
    method solves for, picked by the largest of R00, R11, R22 and the trace, is positive), so
    files written before and after the switch from SciPy agree."""
    q = pin.Quaternion(R).coeffs()
    d = (R[0, 0], R[1, 1], R[2, 2], R[0, 0] + R[1, 1] + R[2, 2])
    return -q if q[d.index(max(d))] < 0 else q


def se3(xyz, quat_xyzw) -> pin.SE3:
    """Pose from a position and an xyzw quaternion."""
    return pin.SE3(quat_matrix(quat_xyzw), np.asarray(xyz, dtype=float))


def xyz_quat(X: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
    """(position, xyzw quaternion) of a pose."""
    return X.translation.copy(), matrix_quat(X.rotation)


def yaw_rotation(yaw: float) -> np.ndarray:
    return pin.utils.rotate("z", yaw)


def box_corners(extents) -> np.ndarray:
    """The 8 corners (8, 3) of a box of the given x, y, z extents, in the box frame."""
    return _CORNER_SIGNS * (0.5 * np.asarray(extents, dtype=float))


def transform_points(X_AB: pin.SE3, p_B: np.ndarray) -> np.ndarray:
    """Points (n, 3) given in B, expressed in A."""
    return p_B @ X_AB.rotation.T + X_AB.translation


def resting_tilt_deg(R_WO: np.ndarray) -> float:
    """How far a box with rotation R_WO is tipped off the face it rests on: its most vertical axis
    from vertical, deg."""
    return math.degrees(math.acos(min(1.0, float(np.max(np.abs(R_WO[2, :]))))))


def rest_height(R_WO: np.ndarray, corners_O: np.ndarray) -> float:
    """Height of the object origin above the ground when its lowest bounding-box corner touches it."""
    return float(np.max(-(corners_O @ R_WO.T)[:, 2]))


def perturb(X: pin.SE3, rng: np.random.Generator, sigma_p: float, sigma_r: float) -> pin.SE3:
    """X with a pose estimator's Gaussian error: sigma_p m per axis, sigma_r rad per axis of a
    rotation vector applied in W (the perception model of both simulated trackers)."""
    if sigma_p <= 0 and sigma_r <= 0:
        return X
    return pin.SE3(pin.exp3(rng.normal(0.0, sigma_r, 3)) @ X.rotation,
                   X.translation + rng.normal(0.0, sigma_p, 3))


def rotation_angle(R_a: np.ndarray, R_b: np.ndarray) -> float:
    """Angle (rad) of the rotation between two orientations."""
    return float(np.linalg.norm(pin.log3(R_a.T @ R_b)))


def interpolate_poses(t: np.ndarray, xyz: np.ndarray, quat_xyzw: np.ndarray, t_query) -> tuple:
    """Poses of a track at query times: linear in position, slerp in rotation."""
    t_query = np.atleast_1d(np.asarray(t_query, dtype=float))
    tq = np.clip(t_query, t[0], t[-1])
    p = np.stack([np.interp(tq, t, xyz[:, k]) for k in range(3)], axis=1)
    if len(t) == 1:
        q = np.repeat(np.asarray(quat_xyzw)[:1], len(tq), axis=0)
    else:
        q = Slerp(t, Rotation.from_quat(quat_xyzw))(tq).as_quat()
    return p, q
