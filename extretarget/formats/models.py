"""pydantic models of the user-facing files (the contract in shared/design/FORMATS.md).

SI units; angles in rad unless the key ends in ``_deg``; quaternions xyzw. World frame W is the
robot base frame (x forward, z up, ground at z = 0).
"""

from __future__ import annotations


import math
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import pinocchio as pin
from pydantic import (BaseModel, ConfigDict, Field, PrivateAttr, ValidationInfo, field_validator,
                      model_validator)
from scipy.spatial.transform import Rotation
import yaml

from .. import geometry

QUAT_NORM_TOL = 1e-3
REST_TOL = 2e-3  # m: how far an initial pose may float above or sink into the ground
Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]
Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]


class FieldError(ValueError):
    """A model-level check that concerns one field: the loader reports that field and its line."""

    def __init__(self, loc: tuple, message: str):
        self.loc = loc
        super().__init__(message)


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


def _finite(values, what: str):
    arr = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite numbers")
    return arr


def normalise_quat(q) -> list[float]:
    q = _finite(q, "quat_xyzw")
    n = float(np.linalg.norm(q))
    if abs(n - 1.0) > QUAT_NORM_TOL:
        raise ValueError(f"quaternion norm is {n:.4f}, not 1 (tolerance {QUAT_NORM_TOL})")
    # leave unit quaternions bit-identical so files round-trip exactly
    return (q if abs(n - 1.0) < 1e-12 else q / n).tolist()


class Pose(Strict):
    """`{xyz, quat_xyzw}` or `{xyz, rpy_deg}` (extrinsic x-y-z); stored as xyz + quat_xyzw."""

    xyz: Vec3
    quat_xyzw: Annotated[list[float], Field(min_length=4, max_length=4)] | None = None
    rpy_deg: Vec3 | None = Field(default=None, exclude=True)

    @model_validator(mode="after")
    def _orientation(self):
        _finite(self.xyz, "xyz")
        if (self.quat_xyzw is None) == (self.rpy_deg is None):
            raise ValueError("give exactly one of quat_xyzw or rpy_deg")
        if self.rpy_deg is not None:
            rpy = _finite(self.rpy_deg, "rpy_deg")
            self.quat_xyzw = Rotation.from_euler("xyz", rpy, degrees=True).as_quat().tolist()
            self.rpy_deg = None
        else:
            self.quat_xyzw = normalise_quat(self.quat_xyzw)
        return self

    @property
    def X(self) -> pin.SE3:
        return geometry.se3(self.xyz, self.quat_xyzw)

    @classmethod
    def from_se3(cls, X: pin.SE3) -> "Pose":
        p, q = geometry.xyz_quat(X)
        return cls(xyz=p.tolist(), quat_xyzw=q.tolist())


# ----------------------------------------------------------------------------------- objects
class ObjectSpec(Strict):
    """A box, or a mesh whose bounding box is used for the contact requirements."""

    name: str
    box: Annotated[list[Positive], Field(min_length=3, max_length=3)] | None = None
    mesh: str | None = None
    scale: Positive = 1.0
    mass: Positive
    friction: NonNegative = 0.5
    object_class: Literal["standard", "short", "impossible"] | None = Field(default=None, alias="class")

    @field_validator("mesh")
    @classmethod
    def _mesh_path(cls, v, info: ValidationInfo):
        if v is None:
            return v
        base = (info.context or {}).get("base_dir")
        path = Path(v) if Path(v).is_absolute() or base is None else Path(base) / v
        if not path.is_file():
            raise ValueError(f"mesh file not found: {path}")
        return str(path.resolve())

    # (min, max) corner of the bounding box in the object frame; a tuple so models compare by value
    _bounds: tuple = PrivateAttr(default=())

    @model_validator(mode="after")
    def _shape(self):
        if (self.box is None) == (self.mesh is None):
            raise ValueError("give exactly one of box or mesh")
        if self.box is not None:
            half = 0.5 * np.asarray(self.box)
            bounds = np.stack([-half, half])
        else:
            import trimesh
            try:
                mesh = trimesh.load(self.mesh, force="mesh")
            except Exception as e:  # trimesh raises many kinds
                raise ValueError(f"cannot read mesh {self.mesh}: {e}") from None
            if mesh.is_empty:
                raise ValueError(f"mesh {self.mesh} has no geometry")
            bounds = np.asarray(mesh.bounds) * self.scale
        self._bounds = tuple(map(tuple, bounds.tolist()))
        return self

    @property
    def extents(self) -> np.ndarray:
        """Bounding-box extents (x, y, z) in the object frame, m."""
        return np.subtract(self._bounds[1], self._bounds[0])

    @property
    def center_O(self) -> np.ndarray:
        """Bounding-box centre in the object frame (zero for a box)."""
        return 0.5 * np.add(self._bounds[0], self._bounds[1])

    @property
    def corners_O(self) -> np.ndarray:
        """The 8 bounding-box corners in the object frame."""
        return geometry.box_corners(self.extents) + self.center_O


# ----------------------------------------------------------------------------------- scene
HOME_Q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]   # inside both models' joint limits
#: Franka arms retarget_q can plan for (extretarget/robot.py loads their descriptions).
ROBOT_MODELS = ("panda", "fr3")
RobotModelName = Literal["panda", "fr3"]


class Robot(Strict):
    model: RobotModelName = "panda"
    home_q: Annotated[list[float], Field(min_length=7, max_length=7)] = Field(
        default_factory=lambda: list(HOME_Q))


class Ground(Strict):
    friction: NonNegative = 0.5


class Wall(Strict):
    x: float
    y: float = 0.0
    yaw_deg: Annotated[float, Field(ge=-90, le=90)] = 0.0
    length: Positive = 1.015
    height: Positive = 0.10
    thickness: Positive = 0.03
    friction: NonNegative = 0.5

    @property
    def yaw(self) -> float:
        return math.radians(self.yaw_deg)

    @property
    def normal_W(self) -> np.ndarray:
        """Horizontal unit normal of the robot-facing face, pointing from the wall toward the robot."""
        return geometry.yaw_rotation(self.yaw) @ np.array([-1.0, 0.0, 0.0])

    @property
    def tangent_W(self) -> np.ndarray:
        """Unit direction along the wall's bottom edge (world +y at yaw 0)."""
        return geometry.yaw_rotation(self.yaw) @ np.array([0.0, 1.0, 0.0])

    @property
    def p_WF(self) -> np.ndarray:
        """Centre of the bottom edge of the robot-facing face (on the ground)."""
        return np.array([self.x, self.y, 0.0])

    @property
    def X_WB(self) -> pin.SE3:
        """Pose of the wall box centre."""
        R = geometry.yaw_rotation(self.yaw)
        return pin.SE3(R, self.p_WF + R @ np.array([0.5 * self.thickness, 0.0, 0.5 * self.height]))

    @property
    def size(self) -> np.ndarray:
        return np.array([self.thickness, self.length, self.height])


class Obstacle(Strict):
    name: str = "obstacle"
    size: Annotated[list[Positive], Field(min_length=3, max_length=3)]
    xy: Vec2
    yaw_deg: float = 0.0
    friction: NonNegative = 0.5

    @property
    def X_WB(self) -> pin.SE3:
        return pin.SE3(geometry.yaw_rotation(math.radians(self.yaw_deg)),
                       np.array([self.xy[0], self.xy[1], 0.5 * self.size[2]]))


class LiftedGoal(Strict):
    kind: Literal["lifted"]
    height: Positive = 0.05
    hold_s: NonNegative = 1.0


class PoseGoal(Strict):
    kind: Literal["pose"]
    xyz: Vec3
    yaw_deg: float | None = None
    pos_tol: Positive = 0.03
    rot_tol_deg: Positive = 15.0


class RegionGoal(Strict):
    kind: Literal["region"]
    min: Vec3
    max: Vec3

    @model_validator(mode="after")
    def _ordered(self):
        if any(a >= b for a, b in zip(self.min, self.max)):
            raise ValueError("region min must be below max on every axis")
        return self


TaskGoal = Annotated[Union[LiftedGoal, PoseGoal, RegionGoal], Field(discriminator="kind")]


class Scene(Strict):
    name: str
    description: str | None = None
    robot: Robot = Field(default_factory=Robot)
    ground: Ground = Field(default_factory=Ground)
    wall: Wall | None = None
    obstacles: list[Obstacle] = Field(default_factory=list)
    object: ObjectSpec
    initial_pose: Pose
    goal: TaskGoal | None = None

    @field_validator("object", mode="before")
    @classmethod
    def _catalogue(cls, v):
        if isinstance(v, str):
            return catalogue_entry(v)
        return v

    @model_validator(mode="after")
    def _object_rests(self):
        X = self.initial_pose.X
        lowest = float(np.min(geometry.transform_points(X, self.object.corners_O)[:, 2]))
        if abs(lowest) > REST_TOL:
            raise FieldError(("initial_pose",), f"the object's lowest corner is at z = {lowest:.4f} m; it must "
                             f"rest on the ground (z = {geometry.rest_height(X.rotation, self.object.corners_O):.4f} "
                             f"for this orientation)")
        clearance = self.wall_clearance(X)
        if clearance is not None and clearance < -REST_TOL:
            raise FieldError(("initial_pose",), f"the object penetrates the wall by {-clearance * 1e3:.1f} mm")
        return self

    def wall_clearance(self, X_WO: pin.SE3, obj: ObjectSpec | None = None) -> float | None:
        """Signed distance from the wall face plane to the object's nearest bounding-box corner."""
        if self.wall is None:
            return None
        corners = geometry.transform_points(X_WO, (obj or self.object).corners_O)
        return float(np.min((corners - self.wall.p_WF) @ self.wall.normal_W))

    def with_robot_model(self, name: str) -> "Scene":
        """The same scene for robot model `name` (a robot backend plans for the robot that runs it);
        home_q is kept (the default suits both models)."""
        if name not in ROBOT_MODELS:
            raise ValueError(f"unknown robot model {name!r} (known: {', '.join(ROBOT_MODELS)})")
        return self.model_copy(update={"robot": self.robot.model_copy(update={"model": name})})

    def with_moved_start(self, dxy, dyaw: float) -> "Scene":
        """The same scene with the object's initial pose moved by dxy (m) and turned by dyaw (rad)
        about world z, still resting; a start flush against the wall (within 1 cm) stays flush."""
        X = self.initial_pose.X
        X_new = pin.SE3(geometry.yaw_rotation(dyaw) @ X.rotation,
                        X.translation + np.array([dxy[0], dxy[1], 0.0]))
        return self._placed(X_new, self.object)

    def with_wall(self, wall: Wall) -> "Scene":
        """The same scene with the wall at another pose; a start against the wall (within 1 cm)
        stays against it, at the same clearance (moved along the new wall's normal)."""
        X = self.initial_pose.X.copy()
        before = self.wall_clearance(X)
        moved = self.model_copy(update={"wall": wall})
        if before is not None and before < 0.01:
            X.translation -= (moved.wall_clearance(X) - before) * wall.normal_W
        return moved.model_copy(update={"initial_pose": Pose.from_se3(X)})

    def boxes(self) -> list[tuple[str, pin.SE3, list[float]]]:
        """The fixed boxes of the environment (name, X_WB, size m): the wall, then the obstacles."""
        wall = [] if self.wall is None else [("wall", self.wall.X_WB, list(self.wall.size))]
        return wall + [(f"obstacle{i}", ob.X_WB, list(ob.size)) for i, ob in enumerate(self.obstacles)]

    def robot_world(self, **kw):
        """The robot model's collision world of this scene (`robot.RobotWorld`: arrays in)."""
        from ..robot import RobotWorld
        return RobotWorld(self.robot.model, self.boxes(), self.object.extents, self.object.center_O, **kw)

    def with_object(self, obj: ObjectSpec | str) -> "Scene":
        """The same scene with another object at the same place: resting on the ground, and flush
        against the wall if the scene's object was (within 1 cm), so a task starting at the wall
        still starts there with a bigger or smaller object."""
        obj = catalogue_entry(obj) if isinstance(obj, str) else obj
        return self._placed(self.initial_pose.X, obj)

    def _placed(self, X: pin.SE3, obj: ObjectSpec) -> "Scene":
        """`obj` started at X, resting on the ground, and at the wall clearance the scene's start had
        if that was under 1 cm."""
        X = X.copy()
        X.translation[2] = geometry.rest_height(X.rotation, obj.corners_O)
        before = self.wall_clearance(self.initial_pose.X)
        if before is not None and before < 0.01:
            X.translation -= (self.wall_clearance(X, obj) - before) * self.wall.normal_W
        return self.model_copy(update={"object": obj, "initial_pose": Pose.from_se3(X)})


# ----------------------------------------------------------------------------------- demo
class Trajectory(Strict):
    t: Annotated[list[float], Field(min_length=1)]
    xyz: list[Vec3]
    quat_xyzw: list[Annotated[list[float], Field(min_length=4, max_length=4)]]

    @model_validator(mode="after")
    def _consistent(self):
        t = _finite(self.t, "t")
        if len(self.xyz) != len(t) or len(self.quat_xyzw) != len(t):
            raise ValueError(f"t, xyz and quat_xyzw must have the same length "
                             f"({len(t)}, {len(self.xyz)}, {len(self.quat_xyzw)})")
        if abs(t[0]) > 1e-9:
            raise ValueError("t must start at 0")
        if np.any(np.diff(t) <= 0):
            i = int(np.argmax(np.diff(t) <= 0))
            raise ValueError(f"t must be strictly increasing (t[{i + 1}] = {t[i + 1]} after {t[i]})")
        _finite(self.xyz, "xyz")
        self.quat_xyzw = [normalise_quat(q) for q in self.quat_xyzw]
        return self

    @property
    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return np.asarray(self.t), np.asarray(self.xyz), np.asarray(self.quat_xyzw)

    def pose_at(self, t: float) -> Pose:
        p, q = geometry.interpolate_poses(*self.arrays, t)
        return Pose(xyz=p[0].tolist(), quat_xyzw=q[0].tolist())


class Source(Strict):
    kind: Literal["sim", "tracker", "handwritten"]
    notes: str | None = None


#: The built-in primitive labels of demos and plans (FORMATS.md), the keys of
#: `primitives.BUILT_IN` in order: the formats sit below the primitives, so they hold the labels and
#: tests/test_layers.py checks the two agree.
PRIMITIVE_LABELS = ("push", "pull", "pivot", "grasp")
#: The Python entry-point group in which plugin distributions declare their primitives (an entry
#: point named after the primitive, pointing at its `primitives.base.Primitive`).
PLUGIN_GROUP = "extretarget.primitives"


class UnknownPrimitive(KeyError):
    """A primitive label that is neither built in nor provided by an installed plugin."""

    def __str__(self) -> str:
        return self.args[0]


@lru_cache(maxsize=None)
def plugin_labels() -> tuple[str, ...]:
    """The primitive names installed plugins declare (entry-point names: nothing is imported; read
    once per process)."""
    from importlib.metadata import entry_points

    return tuple(ep.name for ep in entry_points(group=PLUGIN_GROUP) if ep.name not in PRIMITIVE_LABELS)


def unknown_primitive_message(name: str) -> str:
    plugins = plugin_labels()
    return (f"unknown primitive {name!r} (built in: {', '.join(PRIMITIVE_LABELS)}; from plugins: "
            f"{', '.join(plugins) or 'none installed'}; a plugin package declares its primitives in "
            f"the Python entry-point group '{PLUGIN_GROUP}')")


def _known_primitive(name: str) -> str:
    if name not in PRIMITIVE_LABELS and name not in plugin_labels():
        raise ValueError(unknown_primitive_message(name))
    return name


class Demo(Strict):
    name: str
    scene: str
    # Empty only in a raw track loaded with context {"unsegmented": True} (`segment` proposes labels).
    primitives: list[str] = Field(default_factory=list)
    switch_times: list[float] = Field(default_factory=list)
    trajectory: Trajectory
    source: Source | None = None
    _scene_model: Scene | None = PrivateAttr(default=None)
    _scene_path: Path | None = PrivateAttr(default=None)

    @field_validator("primitives")
    @classmethod
    def _known(cls, v):
        for name in v:
            _known_primitive(name)
        return v

    @model_validator(mode="after")
    def _switches(self, info: ValidationInfo):
        # `segment` reads raw tracks: no labels yet, or labels without switch times.
        if (info.context or {}).get("unsegmented") and not (self.primitives and self.switch_times):
            return self
        if not self.primitives:
            raise ValueError("primitives: give at least one primitive label "
                             "(or run `extretarget segment` to propose them)")
        n = len(self.primitives) - 1
        if len(self.switch_times) != n:
            raise FieldError(("switch_times",), f"switch_times needs {n} entries (one per contact switch between "
                             f"{len(self.primitives)} primitives), got {len(self.switch_times)}")
        s = _finite(self.switch_times, "switch_times") if n else np.zeros(0)
        if n and np.any(np.diff(s) <= 0):
            raise FieldError(("switch_times",), "switch_times must be strictly increasing")
        t_end = self.trajectory.t[-1]
        if n and (s[0] <= 0 or s[-1] >= t_end):
            raise FieldError(("switch_times",), f"switch_times must lie strictly inside the trajectory (0, {t_end})")
        return self

    @property
    def scene_model(self) -> Scene:
        if self._scene_model is None:
            raise RuntimeError("demo was not loaded from a file; call formats.load_demo")
        return self._scene_model

    def switch_poses(self) -> list[Pose]:
        """x̄ at t = 0, at every switch time and at the end (N + 1 poses for N primitives)."""
        times = [0.0, *self.switch_times, self.trajectory.t[-1]]
        p, q = geometry.interpolate_poses(*self.trajectory.arrays, times)
        return [Pose(xyz=a.tolist(), quat_xyzw=b.tolist()) for a, b in zip(p, q)]


# ----------------------------------------------------------------------------------- plan
class GoalBall(Pose):
    """G_i: an ε-ball about a pose."""

    pos_tol: Positive = 0.02
    rot_tol_deg: Positive = 15.0

    def contains(self, X: pin.SE3) -> bool:
        return (np.linalg.norm(X.translation - np.asarray(self.xyz)) <= self.pos_tol and
                math.degrees(geometry.rotation_angle(X.rotation, self.X.rotation)) <= self.rot_tol_deg)


class Contacts(Strict):
    object_env: list[str] = Field(default_factory=list)
    robot_object: str = "none"

    @field_validator("robot_object", mode="before")
    @classmethod
    def _none(cls, v):
        return "none" if v is None else v


class PlanStep(Strict):
    primitive: str
    start: Pose
    goal: GoalBall
    contacts: Contacts = Field(default_factory=Contacts)
    robot_q: Annotated[list[float], Field(min_length=8, max_length=8)] | None = None
    residuals: dict[str, float] = Field(default_factory=dict)
    solve_ms: NonNegative = 0.0

    @field_validator("primitive")
    @classmethod
    def _known(cls, v):
        return _known_primitive(v)


class Diagnostics(Strict):
    total_solve_ms: NonNegative = 0.0
    restarts: Annotated[int, Field(ge=0)] = 0


class Plan(Strict):
    demo: str
    scene: str
    retarget_x: bool = True
    robot_model: RobotModelName = "panda"    # the arm its robot_q are for (plans before it: panda)
    steps: Annotated[list[PlanStep], Field(min_length=1)]
    diagnostics: Diagnostics = Field(default_factory=Diagnostics)


# ----------------------------------------------------------------------------------- trials
class StepResult(Strict):
    primitive: str
    success: bool
    failure_reason: str | None = None
    steps: int = 0                       # control steps the primitive ran
    sim_time: float = 0.0                # s of simulated time
    final_pos_err: float | None = None   # m, object position to G_i
    final_rot_err_deg: float | None = None


class ContactStat(Strict):
    """Contact of `a` (a robot link, or the object) with environment body `b` during a trial."""
    a: str
    b: str
    peak_force: float = 0.0              # N, largest summed normal force in one control tick
    time: float = 0.0                    # s in contact


class TrialResult(Strict):
    scene: str
    demo: str
    object: str
    task: str | None = None
    backend: str = "sim"
    retarget_x: bool = True
    seed: int = 0
    pose_noise: Vec2 = Field(default_factory=lambda: [0.0, 0.0])  # [m, deg]
    start_jitter: Vec2 = Field(default_factory=lambda: [0.0, 0.0])  # [m, deg] seeded start placement
    push: str | None = None              # push controller: learned | designed
    success: bool
    failure_reason: str | None = None
    failed_primitive: str | None = None
    steps: list[StepResult] = Field(default_factory=list)
    wall_time: float = 0.0
    sim_time: float = 0.0
    key: str | None = None               # hash of the full trial configuration (report runner)
    # Robot backends (issue 16): what success and the step errors were judged on ("true" pose in
    # simulation, "observed" on a robot), whether the trial was aborted (Ctrl-C, an exception, a
    # safety stop) and the stop's record (reason, times from the last pose), a dry run's motions.
    judged_on: Literal["true", "observed"] = "true"
    aborted: bool = False
    safety_stop: dict[str, Any] | None = None
    dry_run: dict[str, Any] | None = None
    # Model error of the simulated world (backends.perturb.Perturbation.as_dict); None: none.
    perturb: dict | None = None
    # A drawn scene-family member: the offsets drawn (families.SceneFamily) and the scene run.
    variant: dict | None = None
    scene_drawn: dict | None = None
    split: str | None = None             # the suite's seed range of the trial: tuning | held_out
    # robot-sim (`report run --backend robot-sim`): the cell's TRUTH.json, the outcome on MuJoCo's
    # true pose that `success` states, and the trial's own verdict on the pose it observed.
    truth: dict[str, Any] | None = None
    observed_success: bool | None = None
    # Robot links touching ground, wall or obstacles (peak force, time), the one over the
    # collision force that ended the trial, and the object striking obstacles.
    robot_env_contacts: list[ContactStat] = Field(default_factory=list)
    collision: ContactStat | None = None
    object_obstacle_contacts: list[ContactStat] = Field(default_factory=list)


# ----------------------------------------------------------------------------------- catalogue
# The built-in object catalogue (the paper's 13 objects), shipped inside the package; here beside
# ObjectSpec because scenes resolve catalogue names while they validate (`formats.catalogue` is
# its public name).
@lru_cache(maxsize=1)
def catalogue() -> dict[str, ObjectSpec]:
    text = resources.files("extretarget").joinpath("data/objects.yaml").read_text()
    return {name: ObjectSpec(name=name, **entry) for name, entry in yaml.safe_load(text).items()}


def catalogue_entry(name: str) -> ObjectSpec:
    objects = catalogue()
    if name not in objects:
        raise ValueError(f"unknown catalogue object {name!r} (known: {', '.join(objects)})")
    return objects[name].model_copy()


def objects_of_class(object_class: str) -> list[str]:
    return [n for n, o in catalogue().items() if o.object_class == object_class]
