"""Camera intrinsics from views of a ChArUco board (`extretarget calibrate-camera`): OpenCV's
CharucoDetector finds the chessboard corners between the markers, `cv2.calibrateCamera` fits K and
the plumb_bob distortion. The camera's pose X_WC is not calibrated here: it comes from a pose file
(e.g. measured, or a tag at a known place in W), identity otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np


@dataclass(frozen=True)
class Board:
    squares: tuple[int, int] = (7, 5)    # chessboard squares along x, y
    square: float = 0.04                 # m, edge of a chessboard square
    marker: float = 0.03                 # m, edge of a marker
    dictionary: str = "DICT_4X4_50"      # an OpenCV ArUco dictionary name

    def opencv(self):
        import cv2
        if not hasattr(cv2.aruco, self.dictionary):
            raise ValueError(f"unknown ArUco dictionary {self.dictionary!r} (e.g. DICT_4X4_50, DICT_5X5_100)")
        if not 0 < self.marker < self.square:
            raise ValueError(f"the marker ({self.marker} m) must be smaller than the square ({self.square} m)")
        d = cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, self.dictionary))
        return cv2.aruco.CharucoBoard(self.squares, self.square, self.marker, d)


@dataclass
class Calibration:
    K: np.ndarray
    dist: np.ndarray                     # k1 k2 p1 p2 k3
    rms_px: float                        # reprojection error of the fit
    views: int                           # images with enough corners
    size: tuple[int, int]


MIN_CORNERS = 6


def calibrate(images: Iterable[np.ndarray], board: Board = Board(), min_views: int = 4,
              fit_k3: bool = False) -> Calibration:
    """Fit the intrinsics to every image showing at least MIN_CORNERS board corners. k3 stays 0
    unless `fit_k3` (OpenCV's advice for ordinary lenses: a free k3 overfits a few views)."""
    import cv2
    b = board.opencv()
    detector = cv2.aruco.CharucoDetector(b)
    obj, img, size = [], [], None
    for im in images:
        gray = im if im.ndim == 2 else cv2.cvtColor(im, cv2.COLOR_BGR2GRAY)
        if size is not None and gray.shape[::-1] != size:
            raise ValueError(f"images of different sizes: {size} and {gray.shape[::-1]}")
        size = gray.shape[::-1]
        corners, ids, _, _ = detector.detectBoard(gray)
        if ids is None or len(ids) < MIN_CORNERS:
            continue
        o, i = b.matchImagePoints(corners, ids)
        obj.append(o.astype(np.float32))
        img.append(i.astype(np.float32))
    if len(obj) < min_views:
        raise ValueError(f"the board was found in {len(obj)} image(s), at least {min_views} are needed "
                         f"(each with {MIN_CORNERS}+ corners)")
    flags = 0 if fit_k3 else cv2.CALIB_FIX_K3
    rms, K, dist, _, _ = cv2.calibrateCamera(obj, img, size, None, None, flags=flags)
    return Calibration(K, dist.ravel()[:5], float(rms), len(obj), (int(size[0]), int(size[1])))
