"""Training env of the learned push: a floating end effector pushes a box to a goal on the ground.

The world is the sim backend's (`backends.world.build_world`: ground, wall and object from a
`formats.Scene`), with an end effector where the sim backend puts the Panda, on two velocity-controlled
sliding joints at a fixed height: the end effector the policy later drives on the Panda through
Cartesian control (`primitives/push_learned.py`). Two effectors (`EFFECTORS`): "fingertip", a 1.1 cm
cylinder (the closed fingers' thin side), and "hand", the Panda's own hand and closed fingers (the
URDF's collision meshes) pointing down, yawed so the fingers' thin side faces the object from the
start, as the Panda approaches; the hand body (6.3 x 20.4 cm, from 3.9 cm above the TCP) meets the
wall and tall objects before the fingers do, which the fingertip never sees, and like the arm the
hand cannot move out beyond `REACH` from the robot's base. Physics as the push probe found (shared/reference/
push-notes.md): 120 Hz, 12 substeps per 10 Hz control step done inside one `stepSimulation` call,
one motor command per control step.

Tasks: goals 5-30 cm (training on the hand: 5-40 cm) from the start with a yaw change up to +-45 deg; 40% flush (0-1 cm) against
the wall with a face parallel to it. Domain randomisation: a standard catalogue object with every
extent scaled by 0.8-1.2, mass 0.12-0.6 kg, friction 0.35-0.65, tracker noise and 0-1 control step
of latency. Optionally (`obstacles`) 60% of the tasks have a box obstacle (the Table I scenes' sizes
and two others) beside the start-goal line. The observation (`Observer`) holds no object identity:
poses in the goal frame, the object's size, the wall, the last action; with the hand also its yaw
in the goal frame (doubled: the hand is symmetric under a half turn); for a policy that sees the
arm's reach, how far the goal and the fingertip are inside it and its outward direction at the
goal; with obstacles the one nearest the object (centre, yaw, size, distance to the fingertip).
Optionally (`wall_x`) the wall of the goals off it stands at another x each task (Table I's walls
stand at 0.775-0.80 m): a goal 9-20 cm off the wall near the arm's reach, where an overshoot toward
the wall cannot be pushed back.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
import pybullet as pb

from .. import geometry
from ..backends.sim import Physics
from ..backends.world import OBSTACLE_RGBA, build_world, make_box
# The push's reward and episode length live below the training (the arm's gymnasium env judges a
# push the same way); the tolerances are re-exported for this module's importers.
from ..envs.reward import EPISODE_STEPS, POS_TOL, ROT_TOL, Judge  # noqa: F401
from ..formats import ObjectSpec, Pose, Scene, Wall
from ..formats.models import Obstacle
from ..formats.catalogue import catalogue_entry, objects_of_class
from ..primitives.push_observation import (ACT_DIM, CONTROL_DT, CONTROL_HZ, FINGER_RADIUS, MAX_SPEED, OBS_DIM,
                                           OBS_NAMES, REACH, Observer, obs_dim, obs_layout, obs_names, planar, rot2,
                                           surface_distance, tip_height, within_reach, wrap)
from ..robot import FINGER_Z_H, PANDA_DIR, TCP_Z_H

PHYSICS = Physics(dt=1.0 / 120.0, solver_iterations=50, control_hz=CONTROL_HZ)
FINGER_FORCE = 30.0                  # N, the sliding joints' motor limit (Cartesian impedance pushes ~this)
OPEN_X_MAX = 0.52                    # m, the farthest goal not at the wall (its x) by default
STANDARD = tuple(objects_of_class("standard"))
EFFECTORS = ("fingertip", "hand", "panda")     # panda: the simulated arm (`panda_env.py`: the gymnasium env)

#: Obstacle sizes of the training tasks (m): the three of the paper's Table I scenes and two others.
OBSTACLE_SIZES = ((0.258, 0.308, 0.077), (0.185, 0.235, 0.140), (0.210, 0.255, 0.163), (0.12, 0.16, 0.10),
                  (0.08, 0.30, 0.12))
P_OBSTACLE = 0.6                     # fraction of the training tasks with an obstacle beside the path



def training_scene() -> Scene:
    """The world of the training tasks: the paper's wall 75 cm in front of the robot."""
    return Scene(name="push-training", wall=Wall(x=0.75), object="cracker",
                 initial_pose=Pose(xyz=[0.45, 0.0, 0.03], rpy_deg=[0, 0, 0]))


# ----------------------------------------------------------------------------------- tasks
@dataclass(frozen=True)
class PushTask:
    obj: ObjectSpec
    X_start: pin.SE3
    X_goal: pin.SE3
    at_wall: bool                    # the goal is flush against the wall
    p_tip: np.ndarray                # fingertip start (world xy; the floating fingertip only)
    pose_noise: tuple[float, float] = (0.0, 0.0)   # tracker noise std (m, rad)
    latency_steps: int = 0           # control steps the observed pose lags
    obstacles: tuple[Obstacle, ...] = ()
    wall: Wall | None = None         # where the wall stands in this task (None: the scene's)


def _rest(obj: ObjectSpec, xy, yaw: float) -> pin.SE3:
    R = geometry.yaw_rotation(yaw)
    return pin.SE3(R, np.array([xy[0], xy[1], geometry.rest_height(R, obj.corners_O)]))


def sample_object(rng: np.random.Generator, name: str | None = None, randomise: bool = True) -> ObjectSpec:
    base = catalogue_entry(name if name is not None else str(rng.choice(STANDARD)))
    if not randomise:
        return base
    return ObjectSpec(name=f"{base.name}-dr", box=(base.extents * rng.uniform(0.8, 1.2, 3)).tolist(),
                      mass=float(rng.uniform(0.12, 0.6)), friction=float(rng.uniform(0.35, 0.65)))


def sample_task(rng: np.random.Generator, scene: Scene, obj: ObjectSpec, *, at_wall: bool | None = None,
                noise: bool = True, max_dist: float = 0.30, open_x_max: float = OPEN_X_MAX,
                obstacle_rng: np.random.Generator | None = None,
                wall_x: tuple[float, float] | None = None) -> PushTask:
    """A start and goal for `obj` in `scene` within the Panda's reach (x 0.28-0.72 m, |y| < 0.35 m),
    the start 5 cm to `max_dist` from the goal, a goal not at the wall at x 0.35 m to `open_x_max`
    (and 8 cm or more from the wall); with `obstacle_rng`, P_OBSTACLE of the tasks get an
    obstacle beside the path (drawn from it, so the tasks are otherwise those drawn without); with
    `wall_x` (m), a goal not at the wall has the scene's wall moved to an x drawn in that range and,
    in half of those tasks, a start along the wall (within 0.3 rad of its direction, as Table I's
    pushes past an obstacle and out of a corner run): a drift toward the wall there, near the reach,
    cannot be pushed back."""
    wall = scene.wall
    if at_wall is None:
        at_wall = wall is not None and rng.random() < 0.4
    if at_wall and wall is None:
        raise ValueError("a goal against the wall needs a scene with a wall")
    moved, along = None, False
    if wall_x is not None and wall is not None and not at_wall:
        moved = wall = wall.model_copy(update={"x": float(rng.uniform(*wall_x))})
        scene = scene.model_copy(update={"wall": wall})
        along = rng.random() < 0.5
    for _ in range(1000):
        if at_wall:
            yaw_g = wall.yaw + math.pi + 0.5 * math.pi * int(rng.integers(4))
            X_g = _rest(obj, wall.p_WF[:2] + rng.uniform(-0.25, 0.25) * wall.tangent_W[:2], yaw_g)
            X_g.translation += (rng.uniform(0.0, 0.01) - scene.wall_clearance(X_g, obj)) * wall.normal_W
            away = math.atan2(wall.normal_W[1], wall.normal_W[0]) + rng.uniform(-1.2, 1.2)
        else:
            X_g = _rest(obj, (rng.uniform(0.35, open_x_max), rng.uniform(-0.22, 0.22)), rng.uniform(-math.pi, math.pi))
            away = math.atan2(wall.tangent_W[1], wall.tangent_W[0]) + math.pi * int(rng.integers(2)) + \
                rng.uniform(-0.3, 0.3) if along else rng.uniform(-math.pi, math.pi)
        p_g, yaw_g = planar(X_g)
        p_s = p_g + rng.uniform(0.05, max_dist) * np.array([math.cos(away), math.sin(away)])
        X_s = _rest(obj, p_s, yaw_g + rng.uniform(-math.pi / 4, math.pi / 4))
        clear_s = scene.wall_clearance(X_s, obj)
        clear_g = scene.wall_clearance(X_g, obj)
        if clear_s is not None and (clear_s < 0.01 or (not at_wall and clear_g < 0.08)):
            continue
        corners = np.vstack([geometry.transform_points(X, obj.corners_O) for X in (X_s, X_g)])
        if corners[:, 0].min() < 0.2 or np.abs(corners[:, 1]).max() > 0.45 or \
                max(p_s[0], p_g[0]) > 0.72 or min(p_s[0], p_g[0]) < 0.28:
            continue
        p_tip = _tip_start(rng, X_s, obj, wall)
        if p_tip is None:
            continue
        # Tracker noise up to 1.5 mm / 0.6 deg: with 3 mm / 1.1 deg (velocity noise ~4 cm/s after
        # differencing) a first run learned far slower than the noise-free probe (20% at 20 min).
        pose_noise = (float(rng.uniform(0, 0.0015)), float(rng.uniform(0, 0.01))) if noise else (0.0, 0.0)
        latency = int(rng.random() < 0.2) if noise else 0
        obstacles = ()
        if obstacle_rng is not None and obstacle_rng.random() < P_OBSTACLE:
            ob = _sample_obstacle(obstacle_rng, scene, obj, X_s, X_g, p_tip)
            obstacles = () if ob is None else (ob,)
        return PushTask(obj, X_s, X_g, bool(at_wall), p_tip, pose_noise, latency, obstacles, moved)
    raise ValueError("no push task fits the scene")


def _box_distance(size_a, X_a: pin.SE3, size_b, X_b: pin.SE3) -> float:
    """Distance between two boxes (centred frames), negative when they overlap (coal)."""
    res = coal.DistanceResult()
    return float(coal.distance(coal.Box(*size_a), coal.Transform3s(X_a.rotation, X_a.translation),
                               coal.Box(*size_b), coal.Transform3s(X_b.rotation, X_b.translation),
                               coal.DistanceRequest(), res))


def _sample_obstacle(rng, scene: Scene, obj: ObjectSpec, X_s: pin.SE3, X_g: pin.SE3, p_tip) -> Obstacle | None:
    """A box obstacle beside the start-goal line (as in the avoidance and retrieval scenes): at
    least 3 cm from the object at start and goal (room for the fingers), within 6 cm of it somewhere
    on the straight line between (else it is no obstacle), clear of the fingertip's start and of the
    wall; None if 100 draws found no place."""
    p_s, p_g = X_s.translation[:2], X_g.translation[:2]
    seg = p_g - p_s
    perp = np.array([-seg[1], seg[0]]) / max(float(np.linalg.norm(seg)), 1e-9)
    r_obj = 0.5 * float(np.linalg.norm(obj.extents[:2]))
    c_O = np.asarray(obj.center_O, dtype=float)
    dyaw = wrap(planar(X_g)[1] - planar(X_s)[1])
    # The object along the straight line start -> goal (position and yaw interpolated).
    line = [pin.SE3(geometry.yaw_rotation(u * dyaw) @ X_s.rotation, X_s.act(c_O) + u * (X_g.act(c_O) - X_s.act(c_O)))
            for u in np.linspace(0.0, 1.0, 6)]
    for _ in range(100):
        size = OBSTACLE_SIZES[int(rng.integers(len(OBSTACLE_SIZES)))]
        side = float(rng.choice((-1.0, 1.0)))
        xy = p_s + rng.uniform(0.0, 1.0) * seg + \
            side * rng.uniform(0.5 * min(size[:2]), r_obj + 0.5 * max(size[:2]) + 0.03) * perp
        ob = Obstacle(size=list(size), xy=xy.tolist(), yaw_deg=float(rng.uniform(-180.0, 180.0)))
        X_B = ob.X_WB
        gaps = [_box_distance(obj.extents, X, size, X_B) for X in line]
        if min(gaps[0], gaps[-1]) < 0.03 or min(gaps) > 0.06:
            continue
        p_tip_B = X_B.rotation[:2, :2].T @ (np.asarray(p_tip) - X_B.translation[:2])
        if surface_distance(p_tip_B, 0.5 * np.asarray(size[:2])) < FINGER_RADIUS + 0.01:
            continue
        wall = scene.wall
        if wall is not None:
            corners = X_B.translation + (np.array([[sx, sy, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
                                         * (0.5 * np.asarray(size))) @ X_B.rotation.T
            if float(np.min((corners - wall.p_WF) @ wall.normal_W)) < 0.0:
                continue
        return ob
    return None


def _tip_start(rng, X_s: pin.SE3, obj: ObjectSpec, wall: Wall | None):
    p, yaw = planar(X_s)
    half = 0.5 * obj.extents[:2]
    for _ in range(20):
        d = rot2(rng.uniform(-math.pi, math.pi))[:, 0]
        # Along the ray from the centre: out of the outline, then 2-10 cm beyond it.
        t = float(np.min(half / np.maximum(np.abs(d), 1e-9)))
        p_O = (t + FINGER_RADIUS + rng.uniform(0.02, 0.10)) * d
        p_W = p + rot2(yaw) @ p_O
        if wall is None or (p_W - wall.p_WF[:2]) @ wall.normal_W[:2] > FINGER_RADIUS + 0.01:
            return p_W
    return None


def heldout_tasks(n: int = 200, seed: int = 10_000, scene: Scene | None = None,
                  obstacles: bool = False, open_x_max: float = OPEN_X_MAX,
                  wall_x: tuple[float, float] | None = None) -> list[PushTask]:
    """The fixed held-out fingertip tasks: randomised objects, no tracker noise (as the probe); with
    `obstacles`, the same tasks with an obstacle beside the path in P_OBSTACLE of them; `wall_x`
    as `sample_task`."""
    rng = np.random.default_rng(seed)
    obstacle_rng = np.random.default_rng(seed + 1) if obstacles else None
    scene = training_scene() if scene is None else scene
    return [sample_task(rng, scene, sample_object(rng), noise=False, obstacle_rng=obstacle_rng, open_x_max=open_x_max,
                        wall_x=wall_x)
            for _ in range(n)]


# ----------------------------------------------------------------------------------- env
def _fingertip_shapes(c: int) -> tuple[int, int]:
    col = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=FINGER_RADIUS, height=0.03, physicsClientId=c)
    vis = pb.createVisualShape(pb.GEOM_CYLINDER, radius=FINGER_RADIUS, length=0.03,
                               rgbaColor=(0.2, 0.2, 0.2, 1), physicsClientId=c)
    return col, vis


def _hand_shapes(c: int) -> tuple[int, int]:
    """The Panda hand and its closed fingers (panda.urdf's collision meshes) in a frame at the TCP
    with z up and x along the hand's x: the hand points down (half a turn about x), its origin
    10.5 cm above the TCP, the fingers' joint frames 5.84 cm below the hand, the right finger
    turned half a turn about its z (as in the URDF)."""
    down = (1.0, 0.0, 0.0, 0.0)
    right = pb.getQuaternionFromEuler((math.pi, 0.0, math.pi))
    meshes = [str(PANDA_DIR / "meshes" / "collision" / f) for f in ("hand.obj", "finger.obj", "finger.obj")]
    kw = dict(shapeTypes=[pb.GEOM_MESH] * 3, fileNames=meshes, meshScales=[[1, 1, 1]] * 3,
              physicsClientId=c)
    frames = dict(framePositions=[[0, 0, TCP_Z_H], [0, 0, TCP_Z_H - FINGER_Z_H], [0, 0, TCP_Z_H - FINGER_Z_H]],
                  frameOrientations=[down, down, right])
    col = pb.createCollisionShapeArray(collisionFramePositions=frames["framePositions"],
                                       collisionFrameOrientations=frames["frameOrientations"], **kw)
    vis = pb.createVisualShapeArray(visualFramePositions=frames["framePositions"],
                                    visualFrameOrientations=frames["frameOrientations"],
                                    rgbaColors=[[0.85, 0.85, 0.85, 1]] * 3, **kw)
    return col, vis


class PushEnv:
    """Pushing in the sim backend's world with the end effector `effector` (one of `EFFECTORS`).
    `reset(task)` / `step(action)` (gym-like). Training tasks start up to `max_dist` from the goal;
    with `obstacles`, P_OBSTACLE of them have a box obstacle beside the path, which the policy sees
    unless `observe_obstacles` is False (a policy trained without them, on the same tasks); with
    `sees_reach` the policy sees the arm's reach (REACH_OBS_NAMES), which then holds the fingertip
    too; with `wall_x` the goals off the wall have it elsewhere (`sample_task`)."""

    def __init__(self, seed: int = 0, scene: Scene | None = None, effector: str = "fingertip",
                 max_dist: float = 0.30, obstacles: bool = False, observe_obstacles: bool | None = None,
                 open_x_max: float = OPEN_X_MAX, reach: bool = False, settle: bool = False,
                 sees_reach: bool = False, wall_x: tuple[float, float] | None = None):
        if effector not in ("fingertip", "hand"):
            raise ValueError(f"PushEnv floats a fingertip or a hand, not {effector!r} (see make_env)")
        self.scene = training_scene() if scene is None else scene
        self.effector, self.max_dist, self.obstacles = effector, max_dist, obstacles
        self.open_x_max, self.sees_reach, self.wall_x = open_x_max, sees_reach, wall_x
        # The hand is the arm's: always within reach; so is a fingertip told where the reach is.
        self.reach = reach or sees_reach or effector == "hand"
        self.settle = settle
        self.observe_obstacles = obstacles if observe_obstacles is None else observe_obstacles
        self.rng = np.random.default_rng(seed)
        self.client = c = pb.connect(pb.DIRECT)
        # One stepSimulation call per control step (no per-substep Python).
        self.world = build_world(c, self.scene, dt=PHYSICS.dt, substeps=PHYSICS.substeps,
                                 solver_iterations=PHYSICS.solver_iterations)
        col, vis = _hand_shapes(c) if effector == "hand" else _fingertip_shapes(c)
        # Base (yawed like the hand) -> slide along base x -> slide along base y -> the effector.
        self.tip = pb.createMultiBody(
            0.0, -1, -1, [0, 0, 0.02], linkMasses=[0.05, 0.1], linkCollisionShapeIndices=[-1, col],
            linkVisualShapeIndices=[-1, vis], linkPositions=[[0, 0, 0]] * 2,
            linkOrientations=[[0, 0, 0, 1]] * 2, linkInertialFramePositions=[[0, 0, 0]] * 2,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2, linkParentIndices=[0, 1],
            linkJointTypes=[pb.JOINT_PRISMATIC] * 2, linkJointAxis=[[1, 0, 0], [0, 1, 0]], physicsClientId=c)
        pb.changeDynamics(self.tip, 1, lateralFriction=PHYSICS.finger_friction, restitution=0.0,
                          physicsClientId=c)
        if effector == "hand":
            pb.changeDynamics(self.tip, 1, contactStiffness=PHYSICS.finger_stiffness,
                              contactDamping=PHYSICS.finger_damping, physicsClientId=c)
        for j in (0, 1):
            pb.changeDynamics(self.tip, j, jointDamping=0.0, linearDamping=0.0, physicsClientId=c)
        self._R_B = np.eye(2)       # base yaw: slide coordinates -> world xy
        self.hand_yaw: float | None = None
        self.task: PushTask | None = None
        # One body per obstacle size, built once and parked out of the workspace when unused.
        self._parked = {tuple(size): pin.SE3(np.eye(3), np.array([10.0 + i, 10.0, 0.5 * size[2]]))
                        for i, size in enumerate(OBSTACLE_SIZES)}
        self._obstacle_bodies = {size: make_box(c, size, X, 0.0, 0.5, OBSTACLE_RGBA)
                                 for size, X in self._parked.items()} if obstacles else {}
        self._active: list[int] = []
        self._wall = self.scene.wall       # where the wall body stands now

    def close(self) -> None:
        if pb.isConnected(self.client):
            pb.disconnect(self.client)

    def sample(self) -> PushTask:
        return sample_task(self.rng, self.scene, sample_object(self.rng), max_dist=self.max_dist,
                           open_x_max=self.open_x_max, obstacle_rng=self.rng if self.obstacles else None,
                           wall_x=self.wall_x)

    def _place_wall(self, wall: Wall | None) -> None:
        """The wall body where `wall` stands (the scene's wall, moved: the same size)."""
        if wall == self._wall:
            return
        if self.scene.wall is None or wall is None:
            raise ValueError("a task's wall can move the scene's wall, not add or remove one")
        p, q = geometry.xyz_quat(wall.X_WB)
        pb.resetBasePositionAndOrientation(self.world.fixtures[0], p.tolist(), q.tolist(), physicsClientId=self.client)
        self._wall = wall

    def _place_obstacles(self, obstacles) -> None:
        c = self.client
        for size, body in self._obstacle_bodies.items():
            p, q = geometry.xyz_quat(self._parked[size])
            pb.resetBasePositionAndOrientation(body, p.tolist(), q.tolist(), physicsClientId=c)
        self._active = []
        for ob in obstacles:
            body = self._obstacle_bodies.get(tuple(ob.size))
            if body is None:
                raise ValueError(f"the push env has no obstacle of size {ob.size} (sizes: {OBSTACLE_SIZES})")
            p, q = geometry.xyz_quat(ob.X_WB)
            pb.resetBasePositionAndOrientation(body, p.tolist(), q.tolist(), physicsClientId=c)
            self._active.append(body)

    def tip_xy(self) -> np.ndarray:
        s = pb.getJointStates(self.tip, (0, 1), physicsClientId=self.client)
        return self._R_B @ np.array([s[0][0], s[1][0]])

    def _place_tip(self, p_W: np.ndarray) -> None:
        q = self._R_B.T @ p_W
        for j in (0, 1):
            pb.resetJointState(self.tip, j, float(q[j]), 0.0, physicsClientId=self.client)

    def _place(self, task: PushTask) -> np.ndarray:
        """Put the effector at the task's start; returns its xy. The hand points its x axis at the
        object's centre; where its body (wider than the start clearance was drawn for) touches the
        object or the wall, it backs off along that line, else tries the line turned a quarter or
        half a turn about the object (deterministic: no random draws), else starts as drawn."""
        z = tip_height(task.obj)
        if self.effector == "fingertip":
            self._orient(None, z)
            self._place_tip(task.p_tip)
            return np.array(task.p_tip, dtype=float)
        p_obj = task.X_start.translation[:2]
        for turn in (0.0, 0.5 * math.pi, -0.5 * math.pi, math.pi):
            d = rot2(turn) @ (task.p_tip - p_obj)
            self._orient(math.atan2(-d[1], -d[0]), z)
            for k in range(13):
                p = p_obj + d * (1.0 + 0.01 * k / float(np.linalg.norm(d)))
                self._place_tip(p)
                if not self._touching():
                    return p
        d = task.p_tip - p_obj
        self._orient(math.atan2(-d[1], -d[0]), z)
        self._place_tip(task.p_tip)
        return np.array(task.p_tip, dtype=float)

    def _orient(self, yaw: float | None, z: float) -> None:
        """The effector's base at height z, turned by the hand's yaw (None: the fingertip, unturned)."""
        self.hand_yaw = yaw
        yaw = 0.0 if yaw is None else yaw
        self._R_B = rot2(yaw)
        pb.resetBasePositionAndOrientation(self.tip, [0, 0, z], [0, 0, math.sin(0.5 * yaw), math.cos(0.5 * yaw)],
                                           physicsClientId=self.client)

    def _touching(self) -> bool:
        c = self.client
        return any(pb.getClosestPoints(self.tip, body, 0.004, physicsClientId=c)
                   for body in (self.world.object, *self.world.fixtures, *self._active))

    def reset(self, task: PushTask | None = None) -> np.ndarray:
        task = self.sample() if task is None else task
        self.task = task
        self.world.replace_object(task.obj)
        self.world.set_object_pose(task.X_start)
        if task.obstacles and not self.obstacles:
            raise ValueError("a task with obstacles needs PushEnv(obstacles=True)")
        if self.obstacles:
            self._place_obstacles(task.obstacles)
        self._place_wall(task.wall or self.scene.wall)
        p_tip = self._place(task)
        self.observer = Observer(task.X_goal, task.obj, self._wall, hand_yaw=self.hand_yaw,
                                 obstacles=task.obstacles if self.observe_obstacles else None,
                                 reach=REACH if self.sees_reach else None)
        self._R_g = self.observer.R_g
        self._seen = deque([task.X_start] * (task.latency_steps + 1), maxlen=task.latency_steps + 1)
        self.t = 0
        self.action = np.zeros(2)
        self.judge = Judge(self.observer, task.X_start, p_tip, self.settle)
        return self.observer(self._observe(), p_tip, self.action)

    def _observe(self) -> pin.SE3:
        X = self._seen[0]
        sp, sr = self.task.pose_noise
        if sp > 0 or sr > 0:
            X = pin.SE3(pin.exp3(np.array([0.0, 0.0, self.rng.normal(0.0, sr)])) @ X.rotation,
                        X.translation + np.append(self.rng.normal(0.0, sp, 2), 0.0))
        return X

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict]:
        """One 10 Hz control step: (observation, reward, terminated, truncated, info)."""
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        v_W = self._R_g @ (MAX_SPEED * a)
        if self.reach:
            v_W = within_reach(v_W, self.tip_xy())
        v_B = self._R_B.T @ v_W
        c = self.client
        pb.setJointMotorControlArray(self.tip, (0, 1), pb.VELOCITY_CONTROL, targetVelocities=v_B.tolist(),
                                     forces=[FINGER_FORCE] * 2, physicsClientId=c)
        pb.stepSimulation(physicsClientId=c)
        self.t += 1
        X = self.world.object_pose()
        p_tip = self.tip_xy()
        self._seen.append(X)
        self.action = a
        obs = self.observer(self._observe(), p_tip, a)
        reward, success, failed, info = self.judge(X, p_tip, self.t)
        truncated = not (success or failed) and self.t >= EPISODE_STEPS
        return obs, float(reward), success or failed, truncated, info


__all__ = ["PushEnv", "Judge", "PushTask", "Observer", "sample_task", "sample_object", "heldout_tasks",
           "training_scene", "obs_dim", "obs_names", "obs_layout", "EFFECTORS", "OBS_DIM", "ACT_DIM", "OBS_NAMES",
           "MAX_SPEED", "CONTROL_DT"]
