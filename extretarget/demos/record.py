"""A scripted demonstrator: the paper's human demos (Sec. IV-D) in PyBullet, without a robot.

`plan_task` turns a task name and a demo scene into object motions ("strokes"), one per primitive,
from the scene's geometry (wall pose, obstacles, goal) and a few `TaskParams`:
- push to the wall: turn the object square to the wall and slide it flush against it;
- pivot: stand it up against the wall, the trammel motion of a real pivot (the top wall-side edge
  slides down the wall face while the bottom wall-side edge slides back along the ground);
- pull into the slot: slide it along the wall until it is level with the obstacle nearest the wall;
- pull away: slide it back from the wall to make room for the fingers (short objects);
- pull out: drag it out from between the two fixtures boxing it in, toward the robot, until clear;
- push around an obstacle: two straight pushes (forward, then sideways, or the reverse) to the goal;
- push around an obstacle to the wall: forward until clear of the obstacle's wall side, then across
  behind it, flush against the wall level with the obstacle;
- grasp: lift it straight up.
Between primitives the object rests, freestanding, for `pause_s` (>= 1 s); the true contact switch is
the middle of that rest.

`record_sim` plays the strokes in PyBullet: a collision-free "hand" body is driven along the script by
a fixed constraint to the world (moved with changeConstraint) and holds the object with a second fixed
constraint during each stroke; between strokes it lets go, so the physics shows whether each switch
state is truly freestanding (the object must not move during the rest). The object pose is recorded
at 30 Hz, optionally with seeded tracker noise and dropped samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation, Slerp

from .. import geometry
from ..backends.world import build_world
from ..formats.models import Demo, Scene
from .segment import _Fixtures

TASKS: dict[str, tuple[str, ...]] = {
    "avoidance": ("push", "push"),
    "storage": ("push", "pivot", "pull"),
    "grasping_pivot": ("pivot", "grasp"),
    "grasping": ("push", "pivot", "grasp"),
    "retrieval": ("pull", "push", "pivot", "grasp"),
    "grasping_short": ("push", "pivot", "pull", "grasp"),
    # Compositions beyond Table I (issue 28).
    "push_pivot": ("push", "pivot"),
    "push_push_pivot_grasp": ("push", "push", "pivot", "grasp"),
}


class DemonstratorError(ValueError):
    """The scene does not allow the scripted task (printed as one line, exit 2)."""


@dataclass(frozen=True)
class TaskParams:
    speed: float = 0.08            # m/s, mean object speed of planar strokes and lifts
    turn_rate_deg: float = 40.0    # deg/s, mean rate of pivots and turns
    min_stroke_s: float = 1.5
    pause_s: float = 1.2           # freestanding rest between primitives (>= 1 s)
    lead_s: float = 1.0            # rest before the first and after the last primitive
    wall_gap: float = 0.0005       # m left between the object and the wall face
    clearance: float = 0.03        # m margin past obstacles when pulling out or going around
    pull_away: float = 0.08        # m pulled back from the wall before a grasp (finger room)
    lift: float = 0.10             # m
    wall_shift: float = 0.0        # m along the wall added to the push to the wall


@dataclass
class Stroke:
    """One primitive's object motion X_WO(s), s in [0, 1] (a min-jerk time law is applied)."""

    primitive: str
    X0: pin.SE3
    X1: pin.SE3
    duration: float
    pivot: tuple[np.ndarray, np.ndarray, float] | None = None   # (B0, axis, h) of a trammel pivot

    def poses(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        if self.pivot is None:
            p = (1 - s)[:, None] * self.X0.translation + s[:, None] * self.X1.translation
            rots = Rotation.from_matrix(np.stack([self.X0.rotation, self.X1.rotation]))
            return p, Slerp([0.0, 1.0], rots)(s).as_quat()
        B0, axis, h = self.pivot
        phi = 0.5 * math.pi * s
        R = Rotation.from_rotvec(np.outer(phi, axis))
        u_w = np.cross(axis, [0.0, 0.0, 1.0])                 # into the wall
        B = B0 - (h * np.sin(phi))[:, None] * u_w
        p = B + R.apply(self.X0.translation - B0)
        return p, (R * Rotation.from_matrix(self.X0.rotation)).as_quat()


def min_jerk(tau: np.ndarray) -> np.ndarray:
    tau = np.clip(tau, 0.0, 1.0)
    return np.clip(tau ** 3 * (10 - 15 * tau + 6 * tau ** 2), 0.0, 1.0)


# ------------------------------------------------------------------------------------- task geometry
def _duration(dist: float, angle: float, p: TaskParams) -> float:
    return max(p.min_stroke_s, dist / p.speed, math.degrees(angle) / p.turn_rate_deg)


def _linear(prim: str, X0: pin.SE3, X1: pin.SE3, p: TaskParams) -> Stroke:
    dist = float(np.linalg.norm(X1.translation - X0.translation))
    return Stroke(prim, X0, X1, _duration(dist, geometry.rotation_angle(X0.rotation, X1.rotation), p))


def _need_wall(scene: Scene, what: str):
    if scene.wall is None:
        raise DemonstratorError(f"{what}: the scene has no wall")
    return scene.wall


def _squared_to_wall(X: pin.SE3, wall) -> np.ndarray:
    """X's rotation turned about the vertical by the least angle that squares a horizontal box axis
    to the wall."""
    n = wall.normal_W
    axes = X.rotation[:, :2].T * [1.0, 1.0, 0.0]         # object x, y axes projected on world xy
    yaw_err = [math.atan2(np.cross(a, n)[2], a @ n) for a in axes]
    yaw = min((((e + math.pi / 4) % (math.pi / 2)) - math.pi / 4 for e in yaw_err), key=abs)
    return geometry.yaw_rotation(yaw) @ X.rotation


def _push_to_wall(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    wall = _need_wall(scene, "push to the wall")
    n = wall.normal_W
    X1 = pin.SE3(_squared_to_wall(X, wall), X.translation.copy())
    gap = scene.wall_clearance(X1)
    X1.translation -= (gap - p.wall_gap) * n
    X1.translation += p.wall_shift * wall.tangent_W
    return _linear("push", X, X1, p)


def _pivot(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    wall = _need_wall(scene, "pivot")
    gap = scene.wall_clearance(X)
    if abs(gap - p.wall_gap) > 0.005:
        raise DemonstratorError(f"pivot: the object must be flush against the wall (it is {gap * 1e3:.1f} mm "
                                f"away); push it to the wall first")
    corners = geometry.transform_points(X, scene.object.corners_O)
    h = float(np.ptp(corners[:, 2]))
    u_w = -wall.normal_W
    axis = np.cross([0.0, 0.0, 1.0], u_w)
    plane = wall.p_WF + p.wall_gap * wall.normal_W
    c = X.translation
    B0 = np.array([*(c + ((plane - c) @ u_w) * u_w)[:2], 0.0])
    stroke = Stroke("pivot", X, X, _duration(0.0, math.pi / 2, p), (B0, axis, h))
    p1, q1 = stroke.poses(np.array([1.0]))
    stroke.X1 = geometry.se3(p1[0], q1[0])
    return stroke


def _grasp(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    X1 = pin.SE3(X.rotation, X.translation + np.array([0.0, 0.0, p.lift]))
    return _linear("grasp", X, X1, p)


def _pull_away(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    wall = _need_wall(scene, "pull away from the wall")
    return _linear("pull", X, pin.SE3(X.rotation, X.translation + p.pull_away * wall.normal_W), p)


def _obstacle_corners(ob) -> np.ndarray:
    return geometry.transform_points(ob.X_WB, geometry.box_corners(ob.size))


def _pull_into_slot(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    wall = _need_wall(scene, "pull into the slot")
    if not scene.obstacles:
        raise DemonstratorError("storage: the scene has no obstacle to form a slot with the wall")
    n = wall.normal_W
    width = lambda ob: float(np.min((wall.p_WF - _obstacle_corners(ob)) @ -n))
    ob = min(scene.obstacles, key=width)
    thick = float(np.ptp(geometry.transform_points(X, scene.object.corners_O) @ n))
    if width(ob) < thick + 2 * p.wall_gap + 0.005:
        raise DemonstratorError(f"storage: the slot between the wall and {ob.name} is {width(ob) * 100:.1f} cm "
                                f"wide; the object needs {thick * 100:.1f} cm")
    t = wall.tangent_W
    shift = float((ob.X_WB.translation - X.translation) @ t)
    return _linear("pull", X, pin.SE3(X.rotation, X.translation + shift * t), p)


def _pull_out(X: pin.SE3, scene: Scene, p: TaskParams) -> Stroke:
    fx = _Fixtures(scene)
    box = fx.enclosed(X, 0.06)
    if box is None:
        raise DemonstratorError("retrieval: the object does not start between two fixtures (obstacles or "
                                "the wall within 6 cm on opposite sides)")
    u = next(u for name, d, u in fx.distances(X) if name == box[0])
    d = np.array([-u[1], u[0], 0.0])
    c = X.translation
    if d[:2] @ -c[:2] < 0:                          # out toward the robot base
        d = -d
    bodies = {ob.name: _obstacle_corners(ob) for ob in scene.obstacles}
    if scene.wall is not None:
        bodies["wall"] = geometry.transform_points(scene.wall.X_WB, geometry.box_corners(scene.wall.size))
    reach = max(float(np.max((bodies[name] - c) @ d)) for name in box)
    back = float(np.max((geometry.transform_points(X, scene.object.corners_O) - c) @ -d))
    return _linear("pull", X, pin.SE3(X.rotation, c + (reach + back + p.clearance) * d), p)


def _goal_pose(X: pin.SE3, scene: Scene) -> pin.SE3:
    g = scene.goal
    if g is None or g.kind not in ("pose", "region"):
        raise DemonstratorError("avoidance: the scene needs a goal (kind pose or region) behind the obstacle")
    xyz = np.asarray(g.xyz if g.kind == "pose" else 0.5 * (np.asarray(g.min) + np.asarray(g.max)), float)
    R = X.rotation
    if g.kind == "pose" and g.yaw_deg is not None:
        yaw_now = math.atan2(R[1, 0], R[0, 0])
        R = geometry.yaw_rotation(math.radians(g.yaw_deg) - yaw_now) @ R
    xyz[2] = X.translation[2]
    return pin.SE3(R, xyz)


def _collides(stroke: Stroke, fx: _Fixtures, margin: float) -> bool:
    p, q = stroke.poses(np.linspace(0.0, 1.0, 25))
    return any(d < margin for a, b in zip(p, q) for _, d, _ in fx.distances(geometry.se3(a, b)))


def _push_around(X: pin.SE3, scene: Scene, p: TaskParams) -> list[Stroke]:
    goal = _goal_pose(X, scene)
    fwd = -scene.wall.normal_W if scene.wall is not None else np.array([1.0, 0.0, 0.0])
    lat = np.array([-fwd[1], fwd[0], 0.0])
    delta = goal.translation - X.translation
    fx = _Fixtures(scene)
    for first in (fwd, lat):                       # "push forward, then push again to avoid it" first
        W = pin.SE3(X.rotation, X.translation + (delta @ first) * first)
        legs = [_linear("push", X, W, p), _linear("push", W, goal, p)]
        if not any(_collides(s, fx, 0.005) for s in legs):
            return legs
    raise DemonstratorError("avoidance: no two straight pushes reach the goal without touching an obstacle")


def _push_around_to_wall(X: pin.SE3, scene: Scene, p: TaskParams) -> list[Stroke]:
    wall = _need_wall(scene, "push around to the wall")
    if not scene.obstacles:
        raise DemonstratorError("push around to the wall: the scene has no obstacle to go around")
    n, t = wall.normal_W, wall.tangent_W
    ob = min(scene.obstacles, key=lambda o: float((o.X_WB.translation - wall.p_WF) @ n))   # nearest the wall
    R = _squared_to_wall(X, wall)
    c = X.translation
    corners_O = scene.object.corners_O
    depth = lambda Y: geometry.transform_points(Y, corners_O) @ n     # along the normal, toward the robot
    # Leg 1 squares the object and carries it forward until its robot-side face is `clearance` past
    # the obstacle's wall-side face; leg 2 slides it across behind the obstacle onto the wall.
    ob_back = float(np.min((_obstacle_corners(ob) - wall.p_WF) @ n))
    Y = pin.SE3(R, c.copy())
    Y.translation += (ob_back - p.clearance - float(np.max(depth(Y) - wall.p_WF @ n))) * n
    if scene.wall_clearance(Y) < 0.01:
        raise DemonstratorError(f"push around to the wall: the object does not fit between {ob.name} and "
                                f"the wall with {p.clearance * 100:.0f} cm clearance")
    G = pin.SE3(R, Y.translation + float((ob.X_WB.translation - Y.translation) @ t) * t)
    G.translation -= (scene.wall_clearance(G) - p.wall_gap) * n
    legs = [_linear("push", X, Y, p), _linear("push", Y, G, p)]
    obstacles = _Fixtures(scene.model_copy(update={"wall": None}))   # the last leg ends on the wall
    if any(_collides(s, obstacles, 0.005) for s in legs):
        raise DemonstratorError("push around to the wall: a push passes within 5 mm of an obstacle")
    return legs


_STEPS = {
    "avoidance": [_push_around],
    "storage": [_push_to_wall, _pivot, _pull_into_slot],
    "grasping_pivot": [_pivot, _grasp],
    "grasping": [_push_to_wall, _pivot, _grasp],
    "retrieval": [_pull_out, _push_to_wall, _pivot, _grasp],
    "grasping_short": [_push_to_wall, _pivot, _pull_away, _grasp],
    "push_pivot": [_push_to_wall, _pivot],
    "push_push_pivot_grasp": [_push_around_to_wall, _pivot, _grasp],
}


def plan_task(scene: Scene, task: str, params: TaskParams = TaskParams()) -> list[Stroke]:
    """The object motions of a task in a demo scene, one stroke per primitive."""
    if task not in TASKS:
        raise DemonstratorError(f"unknown task {task!r} (known: {', '.join(TASKS)})")
    X, strokes = scene.initial_pose.X, []
    for step in _STEPS[task]:
        out = step(X, scene, params)
        for s in (out if isinstance(out, list) else [out]):
            strokes.append(s)
            X = s.X1
    assert tuple(s.primitive for s in strokes) == TASKS[task]
    return strokes


# ------------------------------------------------------------------------------------- timeline
@dataclass
class Script:
    """Strokes on a time line: stroke k runs over [starts[k], starts[k] + duration]."""

    strokes: list[Stroke]
    starts: list[float]
    end: float
    switch_times: list[float] = field(default_factory=list)   # middles of the rests (ground truth)

    def poses(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Scripted object poses at times t, and the index of the stroke holding it (-1: at rest)."""
        t = np.asarray(t, dtype=float)
        xyz, quat = np.empty((len(t), 3)), np.empty((len(t), 4))
        held = np.full(len(t), -1)
        p0, q0 = geometry.xyz_quat(self.strokes[0].X0)
        xyz[:], quat[:] = p0, q0
        for k, (s, t0) in enumerate(zip(self.strokes, self.starts)):
            after = t >= t0
            tau = (t[after] - t0) / s.duration
            p, q = s.poses(min_jerk(tau))
            xyz[after], quat[after] = p, q
            # The hand lets go at the end of a stroke, except a grasp: it holds the object up.
            last_grasp = s.primitive == "grasp" and k == len(self.strokes) - 1
            held[after & ((t <= t0 + s.duration) | last_grasp)] = k
        return xyz, quat, held


def schedule(strokes: list[Stroke], params: TaskParams = TaskParams()) -> Script:
    t, starts, switches = params.lead_s, [], []
    for k, s in enumerate(strokes):
        if k:
            switches.append(t + 0.5 * params.pause_s)
            t += params.pause_s
        starts.append(t)
        t += s.duration
    return Script(strokes, starts, t + params.lead_s, switches)


def scripted_track(scene: Scene, task: str, rate_hz: float = 30.0, params: TaskParams = TaskParams()):
    """(t, xyz, quat, true switch times) of the script itself, without physics."""
    script = schedule(plan_task(scene, task, params), params)
    t = np.arange(0.0, script.end + 1e-9, 1.0 / rate_hz)
    xyz, quat, _ = script.poses(t)
    return t, xyz, quat, script.switch_times


# ------------------------------------------------------------------------------------- tracker model
def corrupt(t, xyz, quat, noise: tuple[float, float] = (0.0, 0.0), drop: float = 0.0, seed: int = 0):
    """Tracker noise (Gaussian: `noise[0]` m per axis, `noise[1]` deg per rotation-vector axis) and a
    fraction `drop` of samples lost (never the first or last), from one seeded generator."""
    rng = np.random.default_rng(seed)
    xyz = xyz + rng.normal(0.0, noise[0], xyz.shape)
    dR = Rotation.from_rotvec(rng.normal(0.0, math.radians(noise[1]), xyz.shape))
    quat = (dR * Rotation.from_quat(quat)).as_quat()
    keep = np.ones(len(t), bool)
    if drop > 0:
        keep[1:-1] = rng.random(len(t) - 2) >= drop
    return t[keep], xyz[keep], quat[keep]


# ------------------------------------------------------------------------------------- PyBullet
@dataclass
class Recording:
    t: np.ndarray
    xyz: np.ndarray
    quat: np.ndarray
    primitives: list[str]
    switch_times: list[float]
    max_track_err: float           # m, recorded vs scripted pose while held
    rest_drift: list[float]        # m, how far the object moved during each rest (freestanding check)


def record_sim(scene: Scene, task: str, params: TaskParams = TaskParams(), **kw) -> Recording:
    """Play the task's script in PyBullet and record the object pose (see `play`)."""
    return play(scene, schedule(plan_task(scene, task, params), params), task, **kw)


def play(scene: Scene, script: Script, what: str, rate_hz: float = 30.0, dt: float = 1.0 / 240.0,
         max_drift: float = 0.003) -> Recording:
    """Play a script in PyBullet and record the object pose at `rate_hz`. Raises DemonstratorError
    if the object moves more than `max_drift` during a rest (the switch state is not freestanding)."""
    n = int(math.ceil(script.end / dt)) + 1
    ts = np.arange(n) * dt
    xyz_s, quat_s, held = script.poses(ts)
    every = max(1, round(1.0 / (rate_hz * dt)))
    # Freestanding check: the object's pose at each release and just before the next take-hold.
    ends = [t0 + s.duration for s, t0 in zip(script.strokes, script.starts)]
    marks = {int(np.searchsorted(ts, e, side="right")): k for k, e in enumerate(ends[:-1])}
    marks.update({int(np.searchsorted(ts, t0)) - 1: k - 1 for k, t0 in enumerate(script.starts) if k})
    import pybullet as pb

    c = pb.connect(pb.DIRECT)
    w = build_world(c, scene, dt=dt)
    X_OB = pin.SE3(np.eye(3), w.p_OI)
    try:
        # The hand needs a shape for its inertia (a shapeless body does not turn), but touches nothing.
        ball = pb.createCollisionShape(pb.GEOM_SPHERE, radius=0.03, physicsClientId=c)
        hand = pb.createMultiBody(0.2, ball, -1, xyz_s[0].tolist(), quat_s[0].tolist(), physicsClientId=c)
        pb.setCollisionFilterGroupMask(hand, -1, 0, 0, physicsClientId=c)
        drive = pb.createConstraint(hand, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                    xyz_s[0].tolist(), childFrameOrientation=quat_s[0].tolist(),
                                    physicsClientId=c)
        grip, rec, err, at_mark = None, [], 0.0, {}
        for i in range(n):
            if held[i] >= 0 and grip is None:        # take hold where the object actually is
                X_HB = geometry.se3(xyz_s[i], quat_s[i]).inverse() * w.object_pose() * X_OB
                pO, qO = geometry.xyz_quat(X_HB)
                grip = pb.createConstraint(hand, -1, w.object, -1, pb.JOINT_FIXED, [0, 0, 0], pO.tolist(),
                                           [0, 0, 0], parentFrameOrientation=qO.tolist(), physicsClientId=c)
                pb.changeConstraint(grip, maxForce=500.0, physicsClientId=c)
            elif held[i] < 0 and grip is not None:
                pb.removeConstraint(grip, physicsClientId=c)
                grip = None
            pb.changeConstraint(drive, xyz_s[i].tolist(), quat_s[i].tolist(), maxForce=2000.0,
                                physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            X = w.object_pose()
            if i in marks:
                at_mark.setdefault(marks[i], []).append(X.translation.copy())
            if i % every == 0:
                rec.append((ts[i], *X.translation, *geometry.xyz_quat(X)[1]))
            if held[i] >= 0:
                err = max(err, float(np.linalg.norm(X.translation - xyz_s[i])))
    finally:
        pb.disconnect(physicsClientId=c)
    drift = [float(np.linalg.norm(a[1] - a[0])) for _, a in sorted(at_mark.items())]
    for k, d in enumerate(drift):
        if d > max_drift:
            raise DemonstratorError(f"{what}: after {script.strokes[k].primitive} the object is not "
                                    f"freestanding (it moved {d * 1e3:.1f} mm during the rest)")
    arr = np.array(rec)
    return Recording(arr[:, 0], arr[:, 1:4], arr[:, 4:8], [s.primitive for s in script.strokes],
                     script.switch_times, err, drift)


def demo_from_recording(rec: Recording, scene_rel: str, name: str, notes: str) -> Demo:
    data = {"name": name, "scene": scene_rel, "primitives": rec.primitives,
            "switch_times": [round(x, 4) for x in rec.switch_times],
            "trajectory": {"t": np.round(rec.t - rec.t[0], 6).tolist(), "xyz": np.round(rec.xyz, 6).tolist(),
                           "quat_xyzw": np.round(rec.quat, 7).tolist()},
            "source": {"kind": "sim", "notes": notes}}
    return Demo.model_validate(data)
