"""The primitives' policies tick by tick, on synthetic observations (issue 27 item 7): no physics and
no backend. `FakeWorld` builds each tick's `Observation` from values and applies the `Command` the
policy returns kinematically: the TCP is where the last Cartesian target put it (a joint target: by
the arm's forward kinematics), the gripper at its commanded width unless a held object stops it, and
the object wherever the test's script puts it. Each test walks a policy through its phases and checks
the commands it sends (kind, target, stiffness, gripper) and how its status changes."""

from __future__ import annotations

import math
from importlib.metadata import entry_points

import numpy as np
import pinocchio as pin
import pytest

from extretarget.backends.base import RobotState
from extretarget.formats import GoalBall, Scene
from extretarget.hardware import CARTESIAN_STIFFNESS, GRIP_FORCE
from extretarget.primitives import base
from extretarget.primitives.base import Task
from extretarget.primitives.policy import (CartesianTarget, JointTarget, MotionPolicy, ObjectObservation,
                                           Observation)
from extretarget.robot import arm_kinematics

DT = 1.0 / 60.0
HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])   # TCP pointing down


class FakeWorld:
    """Kinematic stand-in for a backend (see the module docstring). `script(world)` runs after
    each applied command: it moves the object, sets `forces` and `grip_stop` (the width at which
    closing fingers meet the object, None: closing on air)."""

    def __init__(self, X_WE: pin.SE3, X_WO: pin.SE3, *, width: float = 0.0, script=None):
        self.t, self.q, self.width = 0.0, HOME.copy(), width
        self.X_WE, self.X_WO = X_WE.copy(), X_WO.copy()
        self.forces = {"object": 0.0, "env": 0.0}
        self.grip_stop: float | None = None
        self.script = script
        self.fk = arm_kinematics("panda").tcp_pose
        self.log: list[tuple[float, object]] = []      # (t, Command) of every tick
        self.statuses: list[str] = []

    def observation(self) -> Observation:
        robot = RobotState(self.q.copy(), np.zeros(7), self.width, self.X_WE.copy(), np.zeros(6))
        return Observation(self.t, DT, robot=robot, object=ObjectObservation(self.X_WO.copy()),
                           forces=dict(self.forces))

    def apply(self, cmd) -> None:
        if isinstance(cmd.arm, CartesianTarget):
            self.X_WE = cmd.arm.X_WE.copy()
        elif isinstance(cmd.arm, JointTarget):
            self.q = np.asarray(cmd.arm.q, dtype=float)[:7].copy()
            self.X_WE = self.fk(self.q)
        if cmd.gripper is not None:
            w = cmd.gripper.width
            self.width = max(w, self.grip_stop) if self.grip_stop is not None else w
        self.t += DT

    def run(self, policy, task, max_s: float = 60.0):
        """Run `policy` on `task` until it ends (as `execute.Executor.run`); its final status."""
        obs = self.observation()
        policy.reset(task, obs)
        while True:
            cmd = policy.act(obs)
            self.log.append((self.t, cmd))
            self.statuses.append(policy.status.state)
            if not policy.status.running:
                return policy.status
            assert self.t < max_s, "the policy never ended"
            self.apply(cmd)
            if self.script is not None:
                self.script(self)
            obs = self.observation()

    def cartesian(self, since: float = 0.0) -> list[tuple[float, CartesianTarget]]:
        return [(t, c.arm) for t, c in self.log if t >= since and isinstance(c.arm, CartesianTarget)]

    def grippers(self) -> list[tuple[float, float, float]]:
        return [(t, c.gripper.width, c.gripper.force) for t, c in self.log if c.gripper is not None]


def _scene(obj, pose, wall=None) -> Scene:
    spec = {"name": "tick", "object": obj, "initial_pose": pose}
    if wall is not None:
        spec["wall"] = wall
    return Scene.model_validate(spec)


def _goal(xyz, yaw_deg: float = 0.0, rpy=None, pos_tol: float = 0.02) -> GoalBall:
    from scipy.spatial.transform import Rotation

    r = rpy if rpy is not None else (0.0, 0.0, yaw_deg)
    q = Rotation.from_euler("xyz", r, degrees=True).as_quat()
    return GoalBall(xyz=list(xyz), quat_xyzw=q.tolist(), pos_tol=pos_tol, rot_tol_deg=15.0)


def _pose(xyz, yaw_deg: float = 0.0) -> pin.SE3:
    return pin.SE3(pin.utils.rotate("z", math.radians(yaw_deg)), np.asarray(xyz, dtype=float))


def _ran_then(world: FakeWorld, state: str) -> None:
    """The status was running on every tick but the last, and `state` on the last."""
    assert set(world.statuses[:-1]) == {"running"} and world.statuses[-1] == state, world.statuses[-3:]


BOX = {"name": "tickbox", "box": [0.05, 0.15, 0.06], "mass": 0.3}     # graspable across x


# ----------------------------------------------------------------------------------------- grasp
def _grasp_world(holds: bool, stops_on_object: bool = True):
    from extretarget.primitives.grasp import GraspPolicy

    X_WO = _pose([0.5, 0.0, 0.03])
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.30])), X_WO, width=0.08)
    held = {}

    def script(w: FakeWorld):
        near = np.linalg.norm(w.X_WE.translation[:2] - X_WO.translation[:2]) < 0.01 and w.X_WE.translation[2] < 0.05
        # fingers around the object stop on its 5 cm; elsewhere they close on air
        w.grip_stop = 0.05 if (near and stops_on_object) else None
        if holds and w.width >= 0.049 and w.grip_stop is not None and "X_EO" not in held:
            held["X_EO"] = w.X_WE.actInv(w.X_WO)
        if "X_EO" in held:
            w.X_WO = w.X_WE * held["X_EO"]          # carried with the hand

    world.script = script
    scene = _scene(BOX, {"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    task = Task(goal=_goal([0.5, 0.0, 0.08]), scene=scene, robot_q=np.r_[HOME, 0.062], time_limit=15.0)
    return world, GraspPolicy(), task


def test_grasp_opens_hovers_descends_closes_and_lifts_then_succeeds():
    world, policy, task = _grasp_world(holds=True)
    status = world.run(policy, task)
    _ran_then(world, "succeeded")
    assert status.detail["rise_m"] == pytest.approx(0.10, abs=1e-6)
    widths = [w for _, w, _ in world.grippers()]
    # open to the 5 cm extent + 1.2 cm, then close with the grip force
    assert widths[0] == pytest.approx(0.062) and widths[-1] == 0.0
    assert world.grippers()[-1][2] == GRIP_FORCE
    carts = world.cartesian()
    z = [c.X_WE.translation[2] for _, c in carts]
    # hover 8 cm above the grasp (fingertips 3.5 cm below the 6 cm top: TCP at 2.5 cm), down, up 10 cm
    assert max(z[: len(z) // 2]) == pytest.approx(0.30, abs=1e-6)
    assert any(abs(v - 0.105) < 1e-6 for v in z) and min(z) == pytest.approx(0.025, abs=1e-6)
    assert z[-1] == pytest.approx(0.125, abs=1e-6)
    for _, c in carts:      # hand pointing down (the servo turns it about z on the way)
        assert np.allclose(c.X_WE.rotation[:, 2], [0, 0, -1], atol=1e-9)
        assert np.allclose(c.stiffness, CARTESIAN_STIFFNESS) and np.allclose(c.q_null, HOME)
    # at the grasp: closing (the hand's y axis) across the object's short (x) extent
    at_grasp = [c for _, c in carts if abs(c.X_WE.translation[2] - 0.025) < 1e-6]
    assert at_grasp and all(abs(c.X_WE.rotation[:, 1] @ [1.0, 0.0, 0.0]) == pytest.approx(1.0) for c in at_grasp)
    # the close comes only once the hand is at the bottom
    t_close = next(t for t, w, _ in world.grippers() if w == 0.0)
    at = [c for t, c in carts if t <= t_close][-1]
    assert at.X_WE.translation[2] == pytest.approx(0.025, abs=1e-6)


def test_grasp_that_closes_on_air_fails_as_a_miss():
    world, policy, task = _grasp_world(holds=False, stops_on_object=False)
    status = world.run(policy, task)
    _ran_then(world, "failed")
    assert status.reason == "grasp: fingers closed to 0.0 cm on a 5.0 cm object (missed it)"


def test_grasp_whose_object_stays_down_fails_as_slipped():
    world, policy, task = _grasp_world(holds=False)
    status = world.run(policy, task)
    _ran_then(world, "failed")
    assert status.reason.startswith("grasp: object rose 0.0 cm with the hand") and "slipped" in status.reason


def test_grasp_of_an_object_too_wide_to_grasp_fails_before_moving():
    from extretarget.primitives.grasp import GraspPolicy

    wide = {"name": "wide", "box": [0.16, 0.21, 0.06], "mass": 0.4}
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.30])), _pose([0.5, 0.0, 0.03]), width=0.08)
    scene = _scene(wide, {"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    status = world.run(GraspPolicy(), Task(goal=_goal([0.5, 0.0, 0.08]), scene=scene))
    _ran_then(world, "failed")
    assert "does not fit the 8 cm opening" in status.reason
    assert world.cartesian() == [] and world.grippers() == []      # it observed only


# ----------------------------------------------------------------------------------------- pivot
CRACKER_AT_WALL = {"xyz": [0.645, 0.0, 0.03], "rpy_deg": [0, 0, 90]}      # long side along the normal
WALL = {"x": 0.75, "yaw_deg": 0}


def _tilted(scene: Scene, X0: pin.SE3, geo, theta: float) -> pin.SE3:
    """The object tilted up by theta about the wall's tangent, touching the ground and the wall."""
    from extretarget import geometry

    wall = scene.wall
    for sign in (1.0, -1.0):
        R = pin.exp3(sign * theta * np.asarray(wall.tangent_W, dtype=float)) @ X0.rotation
        X = pin.SE3(R, X0.translation.copy())
        if theta == 0.0 or geo.tilt(X) > 0.0:
            break
    c = geometry.transform_points(X, scene.object.corners_O)
    n = np.asarray(wall.normal_W, dtype=float)
    gap = float(np.min((c - wall.p_WF) @ n))
    X.translation[:] = X.translation - gap * n - np.array([0.0, 0.0, float(c[:, 2].min())])
    return X


def _pivot_world(tilts, record=None):
    """`tilts(theta, pressing) -> theta`: the object's tilt after each tick, given whether the
    fingers press into the face opposite the wall (within 5 cm of its centre, inside its plane);
    `record(theta, X_WE, P)`: the tilt seen, the TCP sent and the face centre, every tick."""
    from extretarget.primitives.pivot import PivotGeometry, PivotPolicy

    scene = _scene("cracker", CRACKER_AT_WALL, WALL)
    X0 = scene.initial_pose.X
    geo = PivotGeometry.of(X0, scene.object.extents, scene.object.center_O, scene.wall.normal_W)
    P = geo.face_point(X0)
    world = FakeWorld(pin.SE3(DOWN, P + [-0.03, 0.0, 0.0]), X0)
    state = {"theta": 0.0}

    def script(w: FakeWorld):
        P, d_W = geo.face_point(w.X_WO), w.X_WO.rotation @ geo.axis_O
        off = w.X_WE.translation - P
        if record is not None:
            record(state["theta"], w.X_WE.translation.copy(), P)
        state["theta"] = tilts(state["theta"], np.linalg.norm(off) < 0.05 and off @ d_W < 0.0)
        w.X_WO = _tilted(scene, X0, geo, state["theta"])

    world.script = script
    task = Task(goal=_goal([0.7, 0.0, 0.08]), scene=scene, robot_q=np.r_[HOME, 0.0], time_limit=5.0)
    return world, PivotPolicy(), task, geo


def _turns_while_pressed(theta, pressing):
    """The object turns up 1 deg a tick while the fingers press on its face."""
    return min(theta + math.radians(1.0), math.radians(90.0)) if pressing else theta


def test_pivot_follows_the_trammel_arc_up_to_upright_then_withdraws_and_succeeds():
    world, policy, task, geo = _pivot_world(_turns_while_pressed)
    status = world.run(policy, task)
    _ran_then(world, "succeeded")
    assert status.detail["tilt_deg"] == pytest.approx(90.0, abs=0.5)
    assert world.grippers()[0][1:] == (0.0, GRIP_FORCE)             # fingers closed, squeezing
    n = np.array([-1.0, 0.0, 0.0])                                  # wall normal toward the robot
    carts = world.cartesian()
    for _, c in carts:
        # fingers' thin side toward the wall, hand pointing down; the pivot's stiffness
        assert np.allclose(c.X_WE.rotation, base.hand_down(-n))
        assert np.allclose(c.stiffness, CARTESIAN_STIFFNESS)
    # while pivoting every target lies ahead of the face along the arc: higher than the face centre
    # (lifting it) and pressed into it (toward the wall)
    heights = [c.X_WE.translation[2] for _, c in carts]
    # the last command is the retreat: up 6 cm and back 6 cm from where the pivot stopped
    i_stop = max(k for k, (_, c) in enumerate(carts) if abs(c.X_WE.translation[0] - carts[-1][1].X_WE.translation[0]) > 0.05)
    stop, last = carts[i_stop][1].X_WE.translation, carts[-1][1].X_WE.translation
    assert last[2] > stop[2] + 0.03 and last[0] < stop[0] - 0.03
    assert max(heights) > geo.face_point(task.scene.initial_pose.X)[2] + 0.1     # carried up the arc


def test_pivot_targets_lead_the_face_along_the_arc():
    from extretarget.primitives.pivot import PivotPolicy

    seen = []
    world, policy, task, geo = _pivot_world(_turns_while_pressed, record=lambda *a: seen.append(a))
    world.run(policy, task)
    p = PivotPolicy()
    lead = [(th, X, P) for th, X, P in seen if 0.0 < th < math.radians(80)]
    assert len(lead) > 60
    for th, X_cmd, P in lead:
        du, dz = geo.arc(min(th + p.lead / geo.length, math.pi / 2)) - geo.arc(th)
        # ahead along the arc: up by dz, along the normal by du; into the face by `push`
        n = np.asarray(task.scene.wall.normal_W, dtype=float)
        assert X_cmd[2] - P[2] == pytest.approx(dz - p.push * math.sin(th), abs=1e-6)
        assert (X_cmd - P) @ n == pytest.approx(du - p.push * math.cos(th), abs=1e-6)


def test_pivot_that_does_not_turn_the_object_fails_at_its_time_limit():
    world, policy, task, _ = _pivot_world(lambda theta, pressing: 0.0)
    status = world.run(policy, task)
    _ran_then(world, "failed")
    assert status.reason == "pivot stalled at 0 deg (time limit 5 s)"
    assert world.log[-1][0] == pytest.approx(5.0, abs=0.5)


def test_pivot_whose_object_falls_back_fails_so():
    def tilts(theta, pressing):
        # up to 50 deg, then it drops back flat
        return 0.0 if theta >= math.radians(50.0) else theta + math.radians(2.0)

    world, policy, task, _ = _pivot_world(tilts)
    status = world.run(policy, task)
    _ran_then(world, "failed")
    assert status.reason == "object fell back after reaching 50 deg"


def test_pivot_without_a_wall_fails_at_once():
    from extretarget.primitives.pivot import PivotPolicy

    scene = _scene("cracker", CRACKER_AT_WALL)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.1])), scene.initial_pose.X)
    status = world.run(PivotPolicy(), Task(goal=_goal([0.6, 0, 0.1]), scene=scene))
    assert status.reason == "pivot needs a wall (contact requirement 'wall')" and len(world.log) == 1
