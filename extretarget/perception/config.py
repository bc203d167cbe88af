"""camera.yaml and tags.yaml (shared/design/FORMATS.md, sections Camera and Tags).

Camera frame C is OpenCV's (x right, y down, z along the optical axis); tag frame T is OpenCV ArUco's
marker frame (origin at the centre of the black square, z out of the face, corners at (-s/2, s/2),
(s/2, s/2), (s/2, -s/2), (-s/2, -s/2) in detection order).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import pinocchio as pin
from pydantic import Field, model_validator

from ..formats.loader import load
from ..formats.models import FieldError, Pose, Positive, Strict, _finite

TAG36H11_IDS = 587          # number of codes in the 36h11 family
# OpenCV's distortion vectors per ROS distortion_model: allowed coefficient counts
DISTORTION_SIZES = {"plumb_bob": (4, 5), "rational_polynomial": (8,)}


class Matrix(Strict):
    """A ROS camera_info matrix: `{rows, cols, data}` (row-major)."""

    rows: Annotated[int, Field(gt=0)]
    cols: Annotated[int, Field(gt=0)]
    data: list[float]

    @model_validator(mode="after")
    def _size(self):
        if len(self.data) != self.rows * self.cols:
            raise FieldError(("data",), f"has {len(self.data)} numbers, rows x cols = {self.rows * self.cols}")
        _finite(self.data, "data")
        return self

    @property
    def array(self) -> np.ndarray:
        return np.asarray(self.data, dtype=float).reshape(self.rows, self.cols)


class Camera(Strict):
    image_width: Annotated[int, Field(gt=0)]
    image_height: Annotated[int, Field(gt=0)]
    camera_name: str | None = None
    camera_matrix: Matrix
    distortion_model: Literal["plumb_bob", "rational_polynomial"] = "plumb_bob"
    distortion_coefficients: Matrix | None = None
    # What ROS calibrators also write; a monocular camera's tracking does not use them.
    rectification_matrix: Matrix | None = None
    projection_matrix: Matrix | None = None
    X_WC: Pose

    @model_validator(mode="after")
    def _intrinsics(self):
        K = self.camera_matrix
        if (K.rows, K.cols) != (3, 3):
            raise FieldError(("camera_matrix",), f"must be 3x3, got {K.rows}x{K.cols}")
        k = K.array
        if k[0, 0] <= 0 or k[1, 1] <= 0:
            raise FieldError(("camera_matrix", "data"), "focal lengths fx (data[0]) and fy (data[4]) must be positive")
        if k[1, 0] != 0 or np.any(k[2] != [0.0, 0.0, 1.0]):
            raise FieldError(("camera_matrix", "data"), "must be [fx, s, cx, 0, fy, cy, 0, 0, 1]")
        D = self.distortion_coefficients
        if D is not None:
            sizes = DISTORTION_SIZES[self.distortion_model]
            if D.rows != 1 or D.cols not in sizes:
                raise FieldError(("distortion_coefficients",), f"{self.distortion_model} needs 1 x "
                                 + " or ".join(map(str, sizes)) + f" coefficients, got {D.rows}x{D.cols}")
        return self

    @property
    def K(self) -> np.ndarray:
        return self.camera_matrix.array

    @property
    def dist(self) -> np.ndarray:
        return (np.zeros(5) if self.distortion_coefficients is None
                else self.distortion_coefficients.array.ravel())

    @property
    def size(self) -> tuple[int, int]:
        return self.image_width, self.image_height


class TagSpec(Strict):
    id: Annotated[int, Field(ge=0, lt=TAG36H11_IDS)]
    size: Positive                      # edge of the black square, m
    object: str
    X_OT: Pose

    @property
    def corners_T(self) -> np.ndarray:
        """The 4 corners (4, 3) in T, in OpenCV's detection order."""
        h = 0.5 * self.size
        return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])

    @property
    def corners_O(self) -> np.ndarray:
        X = self.X_OT.X
        return self.corners_T @ X.rotation.T + X.translation


class TagSet(Strict):
    family: Literal["tag36h11"] = "tag36h11"
    tags: Annotated[list[TagSpec], Field(min_length=1)]

    @model_validator(mode="after")
    def _unique(self):
        seen: dict[int, int] = {}
        for i, tag in enumerate(self.tags):
            if tag.id in seen:
                raise FieldError(("tags", i, "id"), f"duplicate tag id {tag.id} (also tags[{seen[tag.id]}])")
            seen[tag.id] = i
        return self

    @property
    def objects(self) -> list[str]:
        return list(dict.fromkeys(t.object for t in self.tags))

    def of(self, obj: str) -> list[TagSpec]:
        return [t for t in self.tags if t.object == obj]


def load_camera(path: str | Path) -> Camera:
    return load(Camera, path)


def load_tags(path: str | Path) -> TagSet:
    return load(TagSet, path)


def camera_yaml(K: np.ndarray, size: tuple[int, int], X_WC: pin.SE3, name: str | None = None) -> dict:
    """A camera.yaml mapping (no distortion) for an ideal camera, e.g. a renderer's."""
    out = {"image_width": int(size[0]), "image_height": int(size[1])}
    if name:
        out["camera_name"] = name
    out.update({"camera_matrix": {"rows": 3, "cols": 3, "data": np.asarray(K, float).ravel().tolist()},
                "distortion_model": "plumb_bob",
                "distortion_coefficients": {"rows": 1, "cols": 5, "data": [0.0] * 5},
                "X_WC": Pose.from_se3(X_WC).model_dump()})
    return out
