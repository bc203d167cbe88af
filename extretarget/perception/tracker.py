"""The tag tracker: image -> pose X_WO of every tagged object, or "not seen".

Per frame and object:
1. detection: OpenCV ArUco (DICT_APRILTAG_36h11) with sub-pixel corners;
2. per-tag pose by IPPE (`cv2.solvePnPGeneric(..., SOLVEPNP_IPPE_SQUARE)`), both of its solutions,
   each mapped to an object pose candidate X_CO = X_CT X_OT^-1;
3. consensus: the candidate that the most tags agree with (then the one nearest the previous pose,
   then the smallest reprojection error) picks each tag's solution; tags that agree with none are
   outliers;
4. fusion: one Levenberg-Marquardt refinement of X_CO over the corners of every inlier tag
   (`cv2.solvePnPRefineLM`), a tag whose corners then reproject worse than `max_reproj_px` is dropped
   and the rest refined again;
5. temporal filter (`PoseFilter`): an alpha-beta filter on SE(3) (no lag at constant velocity) that
   gates implausible jumps. A gated or missing measurement is "not seen": the tracker never outputs a
   pose it did not measure in that frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .config import Camera, TagSet, TagSpec


@dataclass(frozen=True)
class TrackerParams:
    refine: str = "apriltag"            # corner refinement: none | subpix | contour | apriltag (the most
                                        # accurate on rendered tags: 1.1 mm median against 2.4 mm for subpix)
    min_side_px: float = 10.0           # smaller detected tags are ignored (their pose is too poor)
    agree_m: float = 0.02               # per-tag object poses this close agree ...
    agree_deg: float = 10.0             # ... (position and rotation)
    max_reproj_px: float = 2.0          # rms corner reprojection error of an inlier tag after fusion
    # Filter gains (alpha = 1, beta = 0: no smoothing). On rendered videos the error is bias and
    # corner noise of single frames, smoothing neither helps nor hurts at these gains (1.15 against
    # 1.14 mm median); it damps a real camera's jitter. Lower gains lag the motion (alpha 0.3: 2.2 mm).
    alpha: float = 0.7
    beta: float = 0.2
    max_speed: float = 2.0              # m/s: a faster jump from the prediction is gated ...
    max_ang_speed_deg: float = 720.0    # ... or deg/s
    min_jump: float = 0.03              # m / ...
    min_ang_jump_deg: float = 15.0      # ... deg: jumps below these are never gated (noise)
    reset_after: int = 3                # consecutive gated frames re-start the filter at the measurement
    gap_s: float = 0.25                 # unseen this long: the filter re-starts at the next measurement


@dataclass
class Detection:
    id: int
    corners: np.ndarray                 # (4, 2) px, OpenCV's detection order


@dataclass
class ObjectPose:
    """One object in one frame. X_WO is None when it was not seen (no usable tag, or gated)."""

    t: float
    object: str
    X_WO: pin.SE3 | None
    tags: list[int] = field(default_factory=list)      # inlier tag ids fused
    rejected: list[int] = field(default_factory=list)  # visible tags rejected as outliers
    reproj_px: float = math.nan                         # rms over the fused corners
    gated: bool = False

    @property
    def seen(self) -> bool:
        return self.X_WO is not None


def _se3(rvec, tvec) -> pin.SE3:
    return pin.SE3(pin.exp3(np.asarray(rvec, float).ravel()), np.asarray(tvec, float).ravel())


def _distance(A: pin.SE3, B: pin.SE3) -> tuple[float, float]:
    """(m, rad) between two poses."""
    d = A.actInv(B)
    return float(np.linalg.norm(d.translation)), float(np.linalg.norm(pin.log3(d.rotation)))


class TagDetector:
    """36h11 detection with OpenCV's ArUco module."""

    def __init__(self, params: TrackerParams = TrackerParams()):
        import cv2
        self.cv2 = cv2
        p = cv2.aruco.DetectorParameters()
        p.cornerRefinementMethod = {"none": cv2.aruco.CORNER_REFINE_NONE, "subpix": cv2.aruco.CORNER_REFINE_SUBPIX,
                                    "contour": cv2.aruco.CORNER_REFINE_CONTOUR,
                                    "apriltag": cv2.aruco.CORNER_REFINE_APRILTAG}[params.refine]
        self.detector = cv2.aruco.ArucoDetector(cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11), p)
        self.min_side_px = params.min_side_px

    def detect(self, image: np.ndarray) -> list[Detection]:
        """Tags in an image (grey, or BGR as OpenCV reads it)."""
        gray = image if image.ndim == 2 else self.cv2.cvtColor(image, self.cv2.COLOR_BGR2GRAY)
        corners, ids, _ = self.detector.detectMarkers(gray)
        if ids is None:
            return []
        out = []
        for c, i in zip(corners, ids.ravel()):
            c = c.reshape(4, 2).astype(float)
            if np.linalg.norm(np.roll(c, -1, axis=0) - c, axis=1).min() >= self.min_side_px:
                out.append(Detection(int(i), c))
        return out


class ObjectEstimator:
    """X_CO of one object from the detections of its tags (steps 2-4 of the module docstring)."""

    def __init__(self, camera: Camera, tags: list[TagSpec], params: TrackerParams):
        import cv2
        self.cv2, self.K, self.dist, self.p = cv2, camera.K, camera.dist, params
        self.tags = {t.id: t for t in tags}
        self.X_TO = {t.id: t.X_OT.X.inverse() for t in tags}

    def _candidates(self, d: Detection) -> list[tuple[pin.SE3, float]]:
        tag = self.tags[d.id]
        n, rvecs, tvecs, errs = self.cv2.solvePnPGeneric(tag.corners_T, d.corners, self.K, self.dist,
                                                         flags=self.cv2.SOLVEPNP_IPPE_SQUARE)
        return [(_se3(r, t) * self.X_TO[d.id], float(e)) for r, t, e in zip(rvecs, tvecs, np.ravel(errs))]

    def _agrees(self, A: pin.SE3, B: pin.SE3) -> bool:
        dp, dr = _distance(A, B)
        return dp <= self.p.agree_m and dr <= math.radians(self.p.agree_deg)

    def _consensus(self, cands: dict[int, list], prior: pin.SE3 | None) -> tuple[pin.SE3, list[int]]:
        best, best_key = None, None
        for X, err in (c for cs in cands.values() for c in cs):
            support = [i for i, cs in cands.items() if any(self._agrees(X, Y) for Y, _ in cs)]
            near = _distance(X, prior)[1] if prior is not None else 0.0   # IPPE's two solutions differ in rotation
            key = (-len(support), near, err)
            if best_key is None or key < best_key:
                best, best_key = (X, support), key
        return best

    def _refine(self, X_CO: pin.SE3, ids: list[int], dets: dict[int, Detection]):
        obj = np.concatenate([self.tags[i].corners_O for i in ids])
        img = np.concatenate([dets[i].corners for i in ids])
        rvec, tvec = pin.log3(X_CO.rotation).reshape(3, 1), X_CO.translation.reshape(3, 1).copy()
        rvec, tvec = self.cv2.solvePnPRefineLM(obj, img, self.K, self.dist, rvec, tvec)
        proj, _ = self.cv2.projectPoints(obj, rvec, tvec, self.K, self.dist)
        res = np.linalg.norm(proj.reshape(-1, 2) - img, axis=1).reshape(len(ids), 4)
        return _se3(rvec, tvec), np.sqrt((res ** 2).mean(axis=1))

    def estimate(self, detections: list[Detection], prior_CO: pin.SE3 | None):
        """(X_CO or None, inlier ids, rejected ids, rms reprojection px)."""
        dets = {d.id: d for d in detections if d.id in self.tags}
        if not dets:
            return None, [], [], math.nan
        cands = {i: self._candidates(d) for i, d in dets.items()}
        X0, inliers = self._consensus(cands, prior_CO)
        X_CO, rms = self._refine(X0, inliers, dets)
        if np.any(rms > self.p.max_reproj_px):      # drop the badly fitting tags, refine once more
            inliers = [i for i, r in zip(inliers, rms) if r <= self.p.max_reproj_px]
            if not inliers:
                return None, [], sorted(dets), math.nan
            X_CO, rms = self._refine(X0, inliers, dets)
            if np.any(rms > self.p.max_reproj_px):
                return None, [], sorted(dets), math.nan
        rejected = sorted(set(dets) - set(inliers))
        return X_CO, sorted(inliers), rejected, float(np.sqrt(np.mean(rms ** 2)))


class PoseFilter:
    """alpha-beta filter on SE(3) in W: position and rotation (world-frame rotation vector) with their
    rates. A measurement far from the prediction (faster than max_speed / max_ang_speed) is gated;
    `reset_after` gated frames in a row, or a gap of `gap_s`, re-start it at the measurement."""

    def __init__(self, params: TrackerParams):
        self.p = params
        self.X: pin.SE3 | None = None
        self.t = -math.inf
        self.v = np.zeros(3)
        self.w = np.zeros(3)
        self.gated = 0

    def _reset(self, X: pin.SE3, t: float) -> pin.SE3:
        self.X, self.t, self.v, self.w, self.gated = X, t, np.zeros(3), np.zeros(3), 0
        return X

    @property
    def last(self) -> pin.SE3 | None:
        return self.X

    def update(self, X_meas: pin.SE3, t: float) -> pin.SE3 | None:
        """The filtered pose, or None if the measurement is gated."""
        p = self.p
        dt = t - self.t
        if self.X is None or dt > p.gap_s or dt <= 0:
            return self._reset(X_meas, t)
        p_pred = self.X.translation + self.v * dt
        R_pred = pin.exp3(self.w * dt) @ self.X.rotation
        dp = X_meas.translation - p_pred
        dr = pin.log3(X_meas.rotation @ R_pred.T)
        if (np.linalg.norm(dp) > max(p.max_speed * dt, p.min_jump)
                or np.linalg.norm(dr) > max(math.radians(p.max_ang_speed_deg) * dt, math.radians(p.min_ang_jump_deg))):
            self.gated += 1
            return self._reset(X_meas, t) if self.gated >= p.reset_after else None
        self.gated = 0
        self.X = pin.SE3(pin.exp3(p.alpha * dr) @ R_pred, p_pred + p.alpha * dp)
        self.v = self.v + (p.beta / dt) * dp
        self.w = self.w + (p.beta / dt) * dr
        self.t = t
        return self.X


class TagTracker:
    """Every tagged object of `tags` (or only `objects`) in each frame of one camera."""

    def __init__(self, camera: Camera, tags: TagSet, objects: list[str] | None = None,
                 params: TrackerParams = TrackerParams()):
        self.camera, self.params = camera, params
        self.X_WC = camera.X_WC.X
        self.X_CW = self.X_WC.inverse()
        self.detector = TagDetector(params)
        self.objects = objects or tags.objects
        self.estimators = {o: ObjectEstimator(camera, tags.of(o), params) for o in self.objects}
        self.filters = {o: PoseFilter(params) for o in self.objects}

    def update(self, image: np.ndarray, t: float) -> list[ObjectPose]:
        """One ObjectPose per object for the frame captured at time t (s)."""
        detections = self.detector.detect(image)
        out = []
        for o in self.objects:
            f = self.filters[o]
            prior = self.X_CW * f.last if f.last is not None and t - f.t <= self.params.gap_s else None
            X_CO, inliers, rejected, rms = self.estimators[o].estimate(detections, prior)
            if X_CO is None:
                out.append(ObjectPose(t, o, None, rejected=rejected))
                continue
            X_WO = f.update(self.X_WC * X_CO, t)
            out.append(ObjectPose(t, o, X_WO, inliers if X_WO is not None else [], rejected, rms,
                                  gated=X_WO is None))
        return out
