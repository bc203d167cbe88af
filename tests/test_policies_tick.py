"""The primitives' policies tick by tick, on synthetic observations (issue 27 item 7): no physics and
no backend. `FakeWorld` builds each tick's `Observation` from values and applies the `Command` the
policy returns kinematically: the TCP is where the last Cartesian target put it (a joint target: by
the arm's forward kinematics), the gripper at its commanded width unless a held object stops it, and
the object wherever the test's script puts it. Each test walks a policy through its phases and checks
the commands it sends (kind, target, stiffness, gripper) and how its status changes."""

from __future__ import annotations

import math
from dataclasses import replace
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


def _run_to(world: FakeWorld, policy, task, state: str):
    """Run `policy` in `world`: its status must be running on every tick but the last, and `state`
    on the last. Returns that final status."""
    status = world.run(policy, task)
    assert set(world.statuses[:-1]) == {"running"} and world.statuses[-1] == state, world.statuses[-3:]
    return status


BOX = {"name": "tickbox", "box": [0.05, 0.15, 0.06], "mass": 0.3}     # graspable across x


# ----------------------------------------------------------------------------------------- grasp
def _grasp_world(holds: bool, stops_on_object: bool = True, box=BOX, x: float = 0.5, wall=None,
                 z_floor: float = -1.0):
    """`box` (5 cm across x) resting at x (beside `wall`, if given); the TCP is held at or above
    `z_floor` (a fixture the hand rests on)."""
    from extretarget.primitives.grasp import GraspPolicy

    top = box["box"][2]
    X_WO = _pose([x, 0.0, 0.5 * top])
    world = FakeWorld(pin.SE3(DOWN, np.array([x, 0.0, 0.30])), X_WO, width=0.08)
    held = {}

    def script(w: FakeWorld):
        w.X_WE.translation[2] = max(w.X_WE.translation[2], z_floor)
        near = (np.linalg.norm(w.X_WE.translation[:2] - X_WO.translation[:2]) < 0.01
                and w.X_WE.translation[2] < top - 0.01)
        # fingers around the object stop on its 5 cm; elsewhere they close on air
        w.grip_stop = 0.05 if (near and stops_on_object) else None
        if holds and w.width >= 0.049 and w.grip_stop is not None and "X_EO" not in held:
            held["X_EO"] = w.X_WE.actInv(w.X_WO)
        if "X_EO" in held:
            w.X_WO = w.X_WE * held["X_EO"]          # carried with the hand

    world.script = script
    scene = _scene(box, {"xyz": [x, 0.0, 0.5 * top], "rpy_deg": [0, 0, 0]}, wall=wall)
    task = Task(goal=_goal([x, 0.0, 0.5 * top + 0.05]), scene=scene, robot_q=np.r_[HOME, 0.062], time_limit=15.0)
    return world, GraspPolicy(), task


def test_grasp_pose_keeps_the_hand_body_off_the_wall_beside_the_object():
    """A 12 cm box 4 cm from a 10 cm wall: the finger rule's grasp height leaves the hand body's
    hull over the wall top short of the clearance asked; given the hand body's hulls the grasp
    goes higher, to the least height clear by it, and refuses where none below the top is."""
    from extretarget.primitives.grasp import grasp_pose
    from extretarget.primitives.hand_clearance import HandClearance

    box = {"name": "tallbox", "box": [0.05, 0.15, 0.12], "mass": 0.3}
    scene = _scene(box, {"xyz": [0.685, 0.0, 0.06], "rpy_deg": [0, 0, 0]}, wall=WALL)
    X, R = scene.initial_pose.X, np.eye(3)
    plain = grasp_pose(X, scene.object, scene.wall, R)
    clear = HandClearance(scene, width=plain.open_width, links=("hand",))
    for clearance in (0.03, 0.04):
        assert clear.distance(plain.X_WE) < clearance
        g = grasp_pose(X, scene.object, scene.wall, R, clear=clear, clearance=clearance)
        z = g.X_WE.translation[2]
        assert z > plain.X_WE.translation[2] and clear.distance(g.X_WE) >= clearance
        assert clear.distance(pin.SE3(g.X_WE.rotation, g.X_WE.translation - [0, 0, 0.002])) < clearance
    with pytest.raises(ValueError, match="does not stand clear above the wall and obstacles for the hand body"):
        grasp_pose(X, scene.object, scene.wall, R, clear=clear, clearance=0.06)


def test_grasp_opens_hovers_descends_closes_and_lifts_then_succeeds():
    world, policy, task = _grasp_world(holds=True)
    status = _run_to(world, policy, task, "succeeded")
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


@pytest.mark.parametrize("stops_on_object, reason", [
    (False, "grasp: fingers closed to 0.0 cm on a 5.0 cm object (missed it)"),       # closed on air
    (True, "grasp: object rose 0.0 cm with the hand (needs 8); it slipped"),          # stayed down
])
def test_grasp_that_does_not_hold_the_object_fails_with_why(stops_on_object, reason):
    world, policy, task = _grasp_world(holds=False, stops_on_object=stops_on_object)
    assert _run_to(world, policy, task, "failed").reason == reason


@pytest.mark.parametrize("wall_nearer", [0.0, 0.02])
def test_grasp_beside_a_wall_stops_its_descent_where_an_open_finger_rests_on_the_true_wall(wall_nearer):
    """A 12 cm box 3.8 cm from a 10 cm wall: the open hand comes down beside it and grasps. A
    true wall 2 cm nearer than the scene's holds the wall-side finger up on its top (this world
    stops the TCP there): the descent stops as soon as the hand lags its line, the fingers never
    close, the hand lifts off, and the grasp fails naming its contact requirement."""
    from extretarget.hardware import BLOCKED_LAG, FIXTURE_SPEED
    from extretarget.primitives.grasp import grasp_pose
    from extretarget.primitives.hand_clearance import HandClearance

    box = {"name": "tallbox", "box": [0.05, 0.15, 0.12], "mass": 0.3}
    x = WALL["x"] - 0.063                   # the box face 3.8 cm off the wall
    pose = {"xyz": [x, 0.0, 0.06], "rpy_deg": [0, 0, 0]}
    true = HandClearance(_scene(box, pose, {**WALL, "x": WALL["x"] - wall_nearer}), width=0.062)
    R = grasp_pose(_scene(box, pose).initial_pose.X, _scene(box, pose).object, None, DOWN).X_WE.rotation
    z_stop = max((z for z in np.arange(0.25, 0.0, -0.001) if true.distance(pin.SE3(R, np.array([x, 0.0, z]))) < 0.0),
                 default=-1.0)
    world, policy, task = _grasp_world(holds=True, box=box, x=x, wall=WALL, z_floor=z_stop)
    if not wall_nearer:
        assert z_stop < 0.085               # below the grasp height (TCP 8.5 cm)
        _run_to(world, policy, task, "succeeded")
        return
    assert z_stop > 0.085
    status = _run_to(world, policy, task, "failed")
    assert status.reason == ("grasp: an open finger came down on a fixture above the grasp height "
                             "(contact requirement 'grasp')")
    z = np.array([c.X_WE.translation[2] for _, c in world.cartesian()])
    assert z.min() > z_stop - BLOCKED_LAG - FIXTURE_SPEED * DT - 1e-9      # no press into the wall
    assert all(w > 0.0 for _, w, _ in world.grippers())                      # never closed
    assert world.X_WE.translation[2] > z_stop + 0.03                         # lifted off


def test_grasp_of_an_object_too_wide_to_grasp_fails_before_moving():
    from extretarget.primitives.grasp import GraspPolicy

    wide = {"name": "wide", "box": [0.16, 0.21, 0.06], "mass": 0.4}
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.30])), _pose([0.5, 0.0, 0.03]), width=0.08)
    scene = _scene(wide, {"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    status = _run_to(world, GraspPolicy(), Task(goal=_goal([0.5, 0.0, 0.08]), scene=scene), "failed")
    assert "does not fit the 8 cm opening" in status.reason
    assert world.cartesian() == [] and world.grippers() == []      # it observed only


# ----------------------------------------------------------------------------------------- pivot
CRACKER_AT_WALL = {"xyz": [0.645, 0.0, 0.03], "rpy_deg": [0, 0, 90]}      # long side along the normal
WALL = {"x": 0.75, "yaw_deg": 0}
WALL_T = np.array([0.0, 1.0, 0.0])          # that wall's tangent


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


def _pivot_world(tilts, record=None, along: float = 0.0, grips=lambda depth: True, carries: float = 0.0,
                 time_limit: float = 5.0):
    """`tilts(theta, pressing) -> theta`: the object's tilt after each tick, given whether the
    fingers press into the face opposite the wall (within 5 cm of its centre, inside its plane);
    `grips(depth)`: whether fingers commanded `depth` m into the face hold their place on it (they
    stay 8 mm inside the face where they touched it, as friction holds them, instead of reaching
    the target: a lift target ahead of the hand) and so turn it; else they go where sent (they
    slide) and the object stays.
    `carries`: the fraction of the hand's motion along the wall the pressed object follows.
    `record(theta, X_WE, P)`: the tilt seen, the TCP sent and the face centre, every tick. G_i is
    where the trammel leaves the box standing (`stood_pose`), moved `along` m along the wall."""
    from extretarget.primitives.pivot import PivotGeometry, PivotPolicy

    scene = _scene("cracker", CRACKER_AT_WALL, WALL)
    X0 = scene.initial_pose.X
    geo = PivotGeometry.of(X0, scene.object.extents, scene.object.center_O, scene.wall.normal_W)
    P = geo.face_point(X0)
    world = FakeWorld(pin.SE3(DOWN, P + [-0.03, 0.0, 0.0]), X0)
    state = {"theta": 0.0, "along": 0.0, "hand": float(P @ WALL_T)}

    def script(w: FakeWorld):
        P, d_W = geo.face_point(w.X_WO), w.X_WO.rotation @ geo.axis_O
        off = w.X_WE.translation - P
        if record is not None:
            record(state["theta"], w.X_WE.translation.copy(), P)
        off_n = off - float(off @ WALL_T) * WALL_T
        pressing = np.linalg.norm(off_n) < 0.05 and abs(off @ WALL_T) < 0.07 and off @ d_W < 0.0
        gripping = pressing and grips(-float(off @ d_W))
        state["theta"] = tilts(state["theta"], gripping)
        p_t = float(w.X_WE.translation @ WALL_T)
        if pressing:
            state["along"] += carries * (p_t - state["hand"])
        state["hand"] = p_t
        w.X_WO = _tilted(scene, X0, geo, state["theta"])
        w.X_WO.translation[:] += state["along"] * WALL_T
        if gripping:
            P, d_W = geo.face_point(w.X_WO), w.X_WO.rotation @ geo.axis_O
            held = P - 0.008 * d_W
            w.X_WE.translation[:] = held + (p_t - float(held @ WALL_T)) * WALL_T

    world.script = script
    X_G = geo.stood_pose(X0, scene.wall)
    p_G = X_G.translation + along * WALL_T
    goal = GoalBall(xyz=p_G.tolist(), quat_xyzw=pin.Quaternion(X_G.rotation).coeffs().tolist())
    task = Task(goal=goal, scene=scene, robot_q=np.r_[HOME, 0.0], time_limit=time_limit)
    return world, PivotPolicy(), task, geo


def _turns_while_pressed(theta, pressing):
    """The object turns up 1 deg a tick while the fingers press on its face."""
    return min(theta + math.radians(1.0), math.radians(90.0)) if pressing else theta


def test_pivot_follows_the_trammel_arc_up_to_upright_then_withdraws_and_succeeds():
    world, policy, task, geo = _pivot_world(_turns_while_pressed)
    status = _run_to(world, policy, task, "succeeded")
    assert status.detail["tilt_deg"] == pytest.approx(90.0, abs=0.5)
    assert world.grippers()[0][1:] == (0.0, GRIP_FORCE)             # fingers closed, squeezing
    n = np.array([-1.0, 0.0, 0.0])                                  # wall normal toward the robot
    carts = world.cartesian()
    for _, c in carts:
        # fingers' thin side toward the wall, hand pointing down; the pivot's stiffness
        assert np.allclose(c.X_WE.rotation, base.hand_down(-n))
        assert np.allclose(c.stiffness, CARTESIAN_STIFFNESS)
    # carried up the arc (test_pivot_targets_lead_the_face_along_the_arc checks each target), then
    # the retreat from where the pivot stopped: 6 cm up and 6 cm back from the wall, its last target
    heights = [c.X_WE.translation[2] for _, c in carts]
    last = carts[-1][1].X_WE.translation
    assert any(np.allclose(last - c.X_WE.translation, 0.06 * n + [0.0, 0.0, 0.06]) for _, c in carts)
    assert max(heights) > geo.face_point(task.scene.initial_pose.X)[2] + 0.1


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


def test_pivot_steers_along_the_wall_toward_g_i_from_where_the_hand_is():
    from extretarget.primitives.pivot import PivotPolicy

    seen = []
    world, policy, task, geo = _pivot_world(_turns_while_pressed, record=lambda *a: seen.append(a),
                                            along=0.05, carries=0.5)
    status = _run_to(world, policy, task, "succeeded")
    assert status.detail["pos_err"] < 0.005
    t, p = WALL_T, PivotPolicy()
    c_G = task.goal.X.act(np.asarray(task.scene.object.center_O, dtype=float))
    lifting = [(X, P) for th, X, P in seen if 0.0 < th < math.radians(80)]
    # each target leads the one before (where this world leaves the hand along the wall) by the
    # object's remaining error toward G_i along the wall, at most the steering limit
    steps = [float((b - a) @ t) for (a, _), (b, _) in zip(lifting, lifting[1:])]
    wanted = [min(max(float((c_G - P) @ t) * p.steer_gain, -p.max_steer), p.max_steer) for _, P in lifting[1:]]
    assert len(steps) > 60 and steps == pytest.approx(wanted, abs=1e-9)
    assert wanted[0] == pytest.approx(p.max_steer) and abs(wanted[-1]) < 0.002   # capped, then closing
def test_pivot_that_stands_the_object_up_outside_g_i_fails_so():
    # G_i 5 cm along the wall from where the box stands up (this world turns it up wherever the
    # fingers are and never carries it along)
    world, policy, task, _ = _pivot_world(lambda th, pressing: min(th + math.radians(1.0), math.radians(90.0)),
                                          along=0.05)
    status = _run_to(world, policy, task, "failed")
    assert status.reason == "pivot ended 5.0 cm, 0 deg from G_i"
    assert status.detail["tilt_deg"] == pytest.approx(90.0, abs=0.5)


def test_pivot_that_does_not_turn_the_object_fails_at_its_time_limit():
    world, policy, task, _ = _pivot_world(lambda theta, pressing: 0.0)
    status = _run_to(world, policy, task, "failed")
    # it stalls, backs off and presses again, deeper each time, until its time is up
    assert status.reason == "pivot stalled at 0 deg after 2 presses (time limit 5 s)"
    assert world.log[-1][0] == pytest.approx(5.0, abs=0.5)


def test_pivot_whose_object_falls_back_presses_again_deeper_and_stands_it_up():
    from extretarget.primitives.pivot import PivotPolicy

    fell = {"n": 0}

    def tilts(theta, pressing):
        # the first time up to 50 deg, then it drops back flat; the second time all the way
        if fell["n"] == 0 and theta >= math.radians(50.0):
            fell["n"] += 1
            return 0.0
        return min(theta + math.radians(2.0), math.radians(90.0)) if pressing else theta

    seen = []
    world, policy, task, geo = _pivot_world(tilts, record=lambda *a: seen.append(a))
    _run_to(world, policy, task, "succeeded")
    p = PivotPolicy()
    n = np.asarray(task.scene.wall.normal_W, dtype=float)

    def depth(th, X, P):
        """How far the target lies into the face, less the arc's lead (as in the arc test)."""
        du, dz = geo.arc(min(th + p.lead / geo.length, math.pi / 2)) - geo.arc(th)
        d_W = math.cos(th) * n + math.sin(th) * np.array([0.0, 0.0, 1.0])
        return float((P + du * n + [0.0, 0.0, dz] - X) @ d_W)

    fall = next(k for k in range(1, len(seen)) if seen[k][0] < seen[k - 1][0])
    turning = [k for k in range(1, len(seen)) if seen[k - 1][0] < seen[k][0] < math.radians(80)]
    backed = next(k for k in range(fall, len(seen)) if (seen[k][1] - seen[k][2]) @ n > 0.005)
    first = [depth(*seen[k]) for k in turning if k < fall]
    second = [depth(*seen[k]) for k in turning if k > backed]
    assert len(first) > 10 and len(second) > 10
    # the first press `push` into the face, the second `push_step` deeper
    assert first == pytest.approx([p.push] * len(first), abs=1e-6)
    assert second == pytest.approx([p.push + p.push_step] * len(second), abs=1e-6)


def test_pivot_whose_fingers_slide_up_the_face_presses_again_deeper():
    from extretarget.primitives.pivot import PivotPolicy

    p = PivotPolicy()
    # fingers sent `push` into the face (less the arc's lead, 2 mm here) slide to their target and
    # the object stays; `push_step` deeper, friction holds them and they turn it
    world, policy, task, geo = _pivot_world(_turns_while_pressed, time_limit=20.0,
                                            grips=lambda depth: depth > p.push + 0.5 * p.push_step)
    status = _run_to(world, policy, task, "succeeded")
    n = np.asarray(task.scene.wall.normal_W, dtype=float)
    face = geo.face_point(task.scene.initial_pose.X)
    # one stall on the first press, then the back-off out of the face
    out = [(t, float((c.X_WE.translation - face) @ n)) for t, c in world.cartesian()]
    t_press = next(t for t, o in out if o < 0.0)
    t_back = next(t for t, o in out if t > t_press and o > 0.0)         # off the face again
    assert t_back - t_press > p.stall_s
    assert status.detail["tilt_deg"] >= p.stop_deg - 1e-6


def test_pivot_whose_object_always_falls_back_stalls_after_several_presses():
    def tilts(theta, pressing):
        return 0.0 if theta >= math.radians(50.0) else theta + math.radians(2.0)

    world, policy, task, _ = _pivot_world(tilts)
    status = _run_to(world, policy, task, "failed")
    assert status.reason.startswith("pivot stalled at") and status.detail["presses"] >= 2


def test_pivot_without_a_wall_fails_at_once():
    from extretarget.primitives.pivot import PivotPolicy

    scene = _scene("cracker", CRACKER_AT_WALL)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.1])), scene.initial_pose.X)
    status = world.run(PivotPolicy(), Task(goal=_goal([0.6, 0, 0.1]), scene=scene))
    assert status.reason == "pivot needs a wall (contact requirement 'wall')" and len(world.log) == 1


# ------------------------------------------------------------------------------------------ pull
CRACKER_FLAT = {"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}        # 15.8 x 21 x 6 cm, lying flat


def _pull_world(drags: bool, presses: bool = True):
    """The top contact: closed fingers 5 mm over the top face, 5 cm from its centre on the side away
    from G_i (room to slide 8 cm over it toward G_i). Fingers below the top face
    press on it with 1500 N/m; pressed, the object is dragged along with them if `drags`."""
    from extretarget.primitives.pull import PullPolicy

    scene = _scene("cracker", CRACKER_FLAT)
    top = 0.06
    world = FakeWorld(pin.SE3(DOWN, np.array([0.55, 0.0, top + 0.005])), scene.initial_pose.X)
    last = {"xy": world.X_WE.translation[:2].copy()}

    def script(w: FakeWorld):
        tcp = w.X_WE.translation
        over = np.all(np.abs(w.X_WO.actInv(tcp)[:2]) < [0.079, 0.105])
        w.forces["object"] = 1500.0 * max(0.0, top - tcp[2]) if (over and presses) else 0.0
        if drags and w.forces["object"] > 0.5:
            w.X_WO.translation[:2] += tcp[:2] - last["xy"]
        last["xy"] = tcp[:2].copy()

    world.script = script
    task = Task(goal=_goal([0.44, 0.0, 0.03]), scene=scene, robot_q=np.r_[HOME, 0.0], time_limit=20.0)
    return world, PullPolicy(), task


def test_pull_presses_down_drags_the_object_to_the_goal_and_lets_go():
    world, policy, task = _pull_world(drags=True)
    status = _run_to(world, policy, task, "succeeded")
    assert status.detail["pos_err"] < 0.02
    assert world.grippers()[0][1] == 0.0                        # fingers closed on the top face
    carts = world.cartesian()
    K = np.array([1500.0] * 3 + [80.0] * 3)
    assert all(np.allclose(c.stiffness, K) for _, c in carts[:-20])
    # the press: down at 3 cm/s until the fingers feel 2 N (1.3 mm into the top face)
    i_touch = next(k for k, (t, _) in enumerate(world.log) if world.log[k][1].arm is not None
                   and world.log[k][1].arm.X_WE.translation[2] < 0.06 - 2.0 / 1500.0)
    z_contact = world.log[i_touch][1].arm.X_WE.translation[2]
    drag = [c for _, c in carts if abs(c.X_WE.translation[2] - (z_contact - 0.015)) < 1e-9]
    assert len(drag) > 60                                         # dragged pressing 1.5 cm in
    xy = np.array([c.X_WE.translation[:2] for c in drag])
    steps = np.diff(xy, axis=0)
    assert np.all(np.linalg.norm(steps, axis=1) <= 0.05 * DT + 1e-9)   # at 5 cm/s at most
    assert np.all(steps[:, 0] <= 1e-9) and xy[-1, 0] < xy[0, 0] - 0.04   # toward G_i (-x)
    # let go: back up to the contact height, then retreat 6 cm up
    assert carts[-1][1].X_WE.translation[2] == pytest.approx(z_contact + 0.06, abs=0.002)


def test_pull_sends_no_drag_target_within_its_clearance_of_a_fixture():
    """Dragged toward a post (+x), the hand stops where its next target would come within
    `clearance` of it, and says so."""
    from extretarget.primitives.hand_clearance import HandClearance
    from extretarget.primitives.pull import PullPolicy

    world, _, task = _pull_world(drags=True)
    scene = task.scene.model_copy(update={"obstacles": Scene.model_validate(
        {"name": "post", "object": "cracker", "initial_pose": CRACKER_FLAT,
         "obstacles": [{"name": "post", "xy": [0.60, 0.0], "size": [0.02, 0.1, 0.2]}]}).obstacles})
    task = replace(task, scene=scene, goal=_goal([0.66, 0.0, 0.03]))
    policy = PullPolicy(clearance=0.008)
    status = _run_to(world, policy, task, "failed")
    assert status.reason.startswith("pull: the hand came close to a fixture")
    clear = HandClearance(scene)
    drag = [c.X_WE for _, c in world.cartesian() if c.X_WE.translation[2] < 0.06]
    assert drag and min(clear.distance(X) for X in drag) >= 0.008
    xs = [X.translation[0] for X in drag]
    assert max(xs) - min(xs) > 0.08                                   # it did drag toward the post


def test_pull_presses_again_when_the_object_ends_outside_g_i_once_let_go():
    """The first time the hand is lifted off (after dragging the object into G_i), the object
    slides 3 cm back out (a standing box rocking off the wall): the pull comes down over its top
    again, drags it back in and succeeds."""
    world, policy, task = _pull_world(drags=True)
    drag = world.script
    state = {"pressed": False, "slid": False}

    def script(w: FakeWorld):
        drag(w)
        state["pressed"] |= w.forces["object"] > 0.5
        if state["pressed"] and not state["slid"] and w.X_WE.translation[2] > 0.06 + 0.04:
            w.X_WO.translation[0] += 0.03
            state["slid"] = True

    world.script = script
    status = _run_to(world, policy, task, "succeeded")
    assert state["slid"] and status.detail["pos_err"] < 0.02
    z = np.array([c.X_WE.translation[2] for _, c in world.cartesian()])
    presses = np.flatnonzero((z[1:] < 0.06) & (z[:-1] >= 0.06))       # came down onto the top face
    assert len(presses) == 2


def test_pull_presses_on_the_trailing_side_of_the_top_face():
    """From the top face's centre, the fingers first move over to 1.5 cm inside its trailing edge
    (away from G_i) and press there: the longest lever against tipping over the leading edge."""
    world, policy, task = _pull_world(drags=True)
    world.X_WE = pin.SE3(DOWN, np.array([0.5, 0.0, 0.06 + 0.005]))    # over the centre
    status = _run_to(world, policy, task, "succeeded")
    assert status.detail["pos_err"] < 0.02
    first_press = next(c.X_WE.translation for _, c in world.cartesian() if c.X_WE.translation[2] < 0.06)
    assert first_press[0] == pytest.approx(0.5 + 0.079 - 0.015, abs=1e-6)   # G_i lies toward -x


def test_pull_moves_g_i_out_to_the_wall_the_object_rests_against():
    """G_i touches the believed wall (x = 0.64); the true wall stands 1.5 cm nearer and stops the
    object there. Resting against it, the object shows where the wall is: the pull moves G_i out
    to it and succeeds there (without: it slid the box along the wall until the time ran out)."""
    world, policy, task = _pull_world(drags=True)
    scene = _scene("cracker", CRACKER_FLAT, wall={"x": 0.64})
    x_goal = 0.64 - 0.079                       # the face toward the wall on the believed wall
    task = replace(task, scene=scene, goal=_goal([x_goal, 0.04, 0.03]))
    drag = world.script

    def script(w: FakeWorld):
        drag(w)
        w.X_WO.translation[0] = min(w.X_WO.translation[0], x_goal - 0.015)   # the true wall

    world.script = script
    status = _run_to(world, policy, task, "succeeded")
    assert world.X_WO.translation[0] == pytest.approx(x_goal - 0.015)
    assert abs(world.X_WO.translation[1] - 0.04) < 0.01 and status.detail["pos_err"] < 0.01


@pytest.mark.parametrize("share", [0.6, 0.4])
def test_pull_presses_anew_over_the_trailing_side_when_the_object_follows_slower_than_the_hand(share):
    """Under the deepest press the fingers still slide over the top face, but the object goes on
    toward G_i at 60% or 40% of the hand's speed (standing boxes under more ground friction and
    slipperier fingers than modelled went at 40%): not stuck. The fingers are lifted back over the
    trailing side and press again, and the pull succeeds. (Here the fingers stay on the top face,
    1 mm in, pressing with the stiffness times their target's depth below it.)"""
    world, policy, task = _pull_world(drags=True)
    last = {"xy": world.X_WE.translation[:2].copy()}

    def script(w: FakeWorld):
        tcp = w.X_WE.translation
        over = np.all(np.abs(w.X_WO.actInv(tcp)[:2]) < [0.079, 0.105])
        w.forces["object"] = 1500.0 * max(0.0, 0.06 - tcp[2]) if over else 0.0
        if over:
            tcp[2] = max(tcp[2], 0.06 - 0.001)
        if w.forces["object"] > 0.5:
            w.X_WO.translation[:2] += share * (tcp[:2] - last["xy"])
        last["xy"] = tcp[:2].copy()

    world.script = script
    task = replace(task, goal=_goal([0.36, 0.0, 0.03]))     # 14 cm to go: the hand slides off before
    status = world.run(policy, task)
    assert status.state == "succeeded", status.reason
    assert status.detail["pos_err"] < 0.02
    z = np.array([c.X_WE.translation[2] for _, c in world.cartesian()])
    assert np.any(z < 0.06 - 0.001 - 0.04 + 1e-6)       # it had pressed at the deepest press
    assert len(np.flatnonzero((z[1:] < 0.06) & (z[:-1] >= 0.06))) >= 2   # and came down anew


def test_pull_presses_where_the_hand_keeps_clear_of_a_wall_behind_the_trailing_side():
    """Pulled away from a wall 1.6 cm behind its trailing side, the fingers press not at 1.5 cm
    inside that side (the hand at the deepest press would come within 4 mm of the wall) but where
    the hand keeps `press_room` from it."""
    from extretarget.primitives.hand_clearance import HandClearance

    world, policy, task = _pull_world(drags=True)
    scene = _scene("cracker", CRACKER_FLAT, wall={"x": 0.5 + 0.079 + 0.016})
    task = replace(task, scene=scene)
    world.X_WE = pin.SE3(DOWN, np.array([0.5, 0.0, 0.06 + 0.005]))    # over the centre
    status = _run_to(world, policy, task, "succeeded")
    assert status.detail["pos_err"] < 0.02
    first_press = next(c.X_WE for _, c in world.cartesian() if c.X_WE.translation[2] < 0.06)
    assert first_press.translation[0] < 0.5 + 0.079 - 0.015 - 0.002      # nearer the centre
    deepest = pin.SE3(first_press.rotation, np.append(first_press.translation[:2], 0.06 - 0.04))
    assert HandClearance(scene).distance(deepest) >= policy.press_room


def test_pull_presses_behind_the_centre_where_the_object_shows_the_wall_farther_than_believed():
    """An object reaching 7 mm into the believed wall stands against a wall behind it: the fingers
    press where the hand keeps `press_room` from the wall at the object's trailing face, nearer
    that face than the believed wall lets them (a standing box pressed about its centre tipped
    over its leading edge, again and again)."""
    from extretarget.primitives.hand_clearance import HandClearance

    def first_press(wall_x):
        world, policy, task = _pull_world(drags=True)
        scene = _scene("cracker", CRACKER_FLAT, wall={"x": face})
        # the scene file cannot put the wall inside the object; a believed one can be
        task = replace(task, scene=scene.model_copy(update={"wall": scene.wall.model_copy(update={"x": wall_x})}))
        world.X_WE = pin.SE3(DOWN, np.array([0.5, 0.0, 0.06 + 0.005]))    # over the centre
        assert _run_to(world, policy, task, "succeeded").detail["pos_err"] < 0.02
        return next(c.X_WE for _, c in world.cartesian() if c.X_WE.translation[2] < 0.06), policy, task.scene

    face = 0.5 + 0.079                      # the trailing face
    believed_inside, policy, scene = first_press(face - 0.007)
    at_face, _, _ = first_press(face)
    assert believed_inside.translation[:2] == pytest.approx(at_face.translation[:2], abs=1e-9)
    deepest = pin.SE3(believed_inside.rotation, np.append(believed_inside.translation[:2], 0.06 - 0.04))
    assert HandClearance(scene).distance(deepest) < policy.press_room      # the believed wall refuses it


def test_pull_turns_slowly_beside_a_wall_and_not_on_where_the_hand_is_held():
    """G_i 10 deg turned from the object (which this world never turns), the wall 1.6 cm behind
    the trailing side, the hand along it (any turn swings its end toward the wall): within
    FIXTURE_MARGIN of the wall the hand turns at FIXTURE_TURN, and where a wall nearer than
    modelled holds its yaw (this world stops it 0.5 deg on), the commanded yaw never leads the hand
    by more than BLOCKED_TURN and a tick's turn."""
    from extretarget.hardware import BLOCKED_TURN, FIXTURE_MARGIN, FIXTURE_TURN
    from extretarget.primitives.hand_clearance import HandClearance

    world, policy, task = _pull_world(drags=True)
    scene = _scene("cracker", CRACKER_FLAT, wall={"x": 0.5 + 0.079 + 0.016})
    task = replace(task, scene=scene, goal=_goal([0.44, 0.0, 0.03], yaw_deg=10.0))
    clear = HandClearance(scene)
    drag = world.script
    held = {"yaw": None}
    seen = []                               # (t, the hand's yaw, near the wall) after each tick

    def yaw(R):
        return math.atan2(R[1, 0], R[0, 0])

    def script(w: FakeWorld):
        near = clear.distance(w.X_WE) < FIXTURE_MARGIN
        if near and w.X_WE.translation[2] < 0.06:       # pressing: the true wall holds the hand's yaw
            if held["yaw"] is None:
                held["yaw"] = yaw(w.X_WE.rotation) + math.radians(0.5)
            over = yaw(w.X_WE.rotation) - held["yaw"]
            if over > 0.0:
                w.X_WE.rotation = pin.utils.rotate("z", -over) @ w.X_WE.rotation
        seen.append((w.t, yaw(w.X_WE.rotation), near))
        drag(w)

    world.script = script
    world.run(policy, task)
    carts = world.cartesian()
    after = {round(t, 9): (y, near) for t, y, near in seen}
    near_cmds, at_hand = 0, 0
    for (t0, c0), (t1, c1) in zip(carts, carts[1:]):
        y_hand, held_here = after.get(round(t1, 9), (None, False))     # the hand as c1 was chosen
        # near as the policy sees it: the last commanded hand at the new target place
        near = clear.distance(pin.SE3(c0.X_WE.rotation, c1.X_WE.translation)) < FIXTURE_MARGIN
        if not (near and held_here) or c1.X_WE.translation[2] >= 0.06 or c0.X_WE.translation[2] >= 0.06:
            continue
        near_cmds += 1
        lead = yaw(c1.X_WE.rotation) - y_hand
        at_hand += abs(lead) < 1e-9
        # slowly, or back at the hand's own yaw once held
        assert abs(yaw(c1.X_WE.rotation @ c0.X_WE.rotation.T)) <= FIXTURE_TURN * DT + 1e-9 or abs(lead) < 1e-9
        assert lead <= BLOCKED_TURN + FIXTURE_TURN * DT + 1e-9
    assert near_cmds > 30 and held["yaw"] is not None and at_hand > 10


def test_pull_without_a_touch_fails_for_the_top_contact():
    world, policy, task = _pull_world(drags=True, presses=False)
    status = _run_to(world, policy, task, "failed")
    assert status.reason == "pull: no contact with the top face (contact requirement 'top')"


def test_pull_presses_deeper_each_slip_and_fails_when_the_object_stays_put():
    world, policy, task = _pull_world(drags=False)
    status = _run_to(world, policy, task, "failed")
    assert status.reason.startswith("pull: the object stays put under the deepest press")
    z = sorted({round(float(c.X_WE.translation[2]), 6) for _, c in world.cartesian()})
    z_contact = max(v for v in z if v < 0.06 - 2.0 / 1500.0)
    # 1.5 cm, then a centimetre deeper after every 2 cm the hand slid over the top, to 4 cm
    depths = sorted(round(z_contact - v, 6) for v in z if v < z_contact - 0.005)
    assert depths == [0.015, 0.025, 0.035, 0.04], depths


@pytest.mark.parametrize("goal_x, state", [(0.484, "succeeded"), (0.475, "failed")])
def test_pull_out_of_time_inside_g_i_short_of_its_aim_is_judged_as_any_end(goal_x, state):
    """An object that does not follow, 1.6 cm from G_i (inside the ball, outside the pull's aim of
    half its tolerance): when the time runs out the pull confirms it inside G_i, lets go and
    succeeds. 2.5 cm away it fails for the time limit."""
    world, policy, task = _pull_world(drags=False)
    task = replace(task, goal=_goal([goal_x, 0.0, 0.03]), time_limit=0.5)
    status = _run_to(world, policy, task, state)
    if state == "failed":
        assert status.reason == "pull did not reach G_i in 0 s (2.5 cm, 0 deg left)"
    else:
        assert status.detail["pos_err"] == pytest.approx(0.016)


# ---------------------------------------------------------------------------------- push, designed
def _pusher(reach: float = 0.011):
    """A kinematic pusher along +x: fingers at push height behind the object's -x face (within its
    width) move it so the face stays `reach` ahead of the TCP; the first time it does is kept in
    the world's `pushed_at`."""
    def script(w: FakeWorld):
        tcp = w.X_WE.translation
        face_x = w.X_WO.translation[0] - 0.079
        if tcp[2] < 0.06 and abs(tcp[1] - w.X_WO.translation[1]) < 0.105 and tcp[0] + reach > face_x \
                and tcp[0] < w.X_WO.translation[0]:
            w.X_WO.translation[0] = tcp[0] + reach + 0.079
            w.pushed_at = getattr(w, "pushed_at", w.t)
    return script


def _push_task(time_limit: float = 30.0):
    scene = _scene("cracker", {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    return scene, Task(goal=_goal([0.55, 0.0, 0.03]), scene=scene, time_limit=time_limit)


def test_designed_push_comes_down_behind_the_face_and_pushes_it_into_the_goal():
    from extretarget.primitives.push import PushPolicy

    scene, task = _push_task()
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    status = _run_to(world, PushPolicy(), task, "succeeded")
    assert status.detail["pos_err"] < 0.7 * 0.02
    assert world.grippers()[0][1] == 0.0
    carts = world.cartesian()
    at_push = [(t, c) for t, c in carts if abs(c.X_WE.translation[2] - 0.03) < 1e-9]
    assert len(at_push) > 30
    t_first = at_push[0][0]
    # it came down from above the object (its top + 4 cm at least), behind the -x face
    before = [c.X_WE.translation for t, c in carts if t < t_first]
    assert max(p[2] for p in before) >= 0.06 + 0.04 - 1e-9
    assert all(p[0] < 0.45 - 0.079 for p in before if p[2] < 0.06)
    # pushing: the thin side of the fingers toward the face (hand x along the face normal),
    # pointing down, at the push stiffness, the commanded point moving at most 8 cm/s
    K = np.array([1500.0] * 3 + [60.0] * 3)
    for _, c in at_push:
        R = c.X_WE.rotation
        assert np.allclose(R[:, 2], [0, 0, -1]) and abs(R[0, 0]) == pytest.approx(1.0)
        assert np.allclose(c.stiffness, K)
    pushing = np.array([c.X_WE.translation[0] for t, c in at_push if t >= world.pushed_at])
    assert np.all(np.abs(np.diff(pushing)) <= 0.08 * DT + 1e-9) and pushing.max() > pushing[0] + 0.07
    # done: off the face 2 cm horizontally, then 6 cm up
    last = carts[-1][1].X_WE.translation
    assert last[2] == pytest.approx(0.09, abs=0.002)


@pytest.mark.parametrize("guard_s", [0.1, 1e9])
def test_designed_push_sends_no_target_within_push_clearance_of_a_fixture(guard_s):
    """A 3 cm sill across the push's path beyond the object (the kinematic object passes over it,
    the fingers could not): the push stops short, every target it commanded clear of the sill by
    `push_clearance`, checked on every command and not only at the look-ahead every `guard_s`
    (1e9: that look happens once, at the start)."""
    from extretarget.primitives.hand_clearance import HandClearance
    from extretarget.primitives.push import PushPolicy

    scene = Scene.model_validate({"name": "tick", "object": "cracker",
                                  "initial_pose": {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]},
                                  "obstacles": [{"name": "sill", "xy": [0.52, 0.0], "size": [0.02, 0.4, 0.03]}]})
    task = Task(goal=_goal([0.60, 0.0, 0.03]), scene=scene, time_limit=10.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    policy = PushPolicy(guard_s=guard_s)
    status = _run_to(world, policy, task, "failed")
    assert status.reason.startswith("push did not reach G_i")
    clear = HandClearance(scene)
    assert min(clear.distance(c.X_WE) for _, c in world.cartesian()) >= policy.push_clearance


@pytest.mark.parametrize("y_goal, centred", [(0.005, True), (0.035, False)])
def test_designed_push_steers_for_a_miss_at_g_i_not_for_a_heading_within_its_slack(y_goal, centred):
    """G_i 20 cm ahead and 5 mm aside (heading 1.4 deg; the miss there, 5 mm, within half the
    push's stopping margin, 7 mm): the fingers come down at the face centre. 3.5 cm aside (10 deg):
    they come down off centre, to turn the object toward G_i."""
    from extretarget.primitives.push import PushPolicy

    scene = _scene("cracker", {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    task = Task(goal=_goal([0.65, y_goal, 0.03]), scene=scene, time_limit=3.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    world.run(PushPolicy(), task)
    first = next(c.X_WE.translation for _, c in world.cartesian() if abs(c.X_WE.translation[2] - 0.03) < 1e-9)
    assert (abs(first[1]) < 1e-6) == centred, first


def test_designed_push_that_cannot_move_the_object_fails_at_its_time_limit():
    from extretarget.primitives.push import PushPolicy

    scene, task = _push_task(time_limit=3.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X)
    status = _run_to(world, PushPolicy(), task, "failed")
    assert status.reason == "push did not reach G_i in 3 s (10.0 cm, 0 deg left)"


@pytest.mark.parametrize("x0, state", [(0.535, "succeeded"), (0.525, "failed")])
def test_designed_push_out_of_time_inside_g_i_short_of_its_aim_is_judged_as_any_end(x0, state):
    """An object that does not move 1.5 cm from G_i (inside the ball, outside the push's aim of
    0.7 of its tolerance): out of time, the push confirms it inside G_i and succeeds; 2.5 cm away
    it fails for the time limit."""
    from extretarget.primitives.push import PushPolicy

    scene = _scene("cracker", {"xyz": [x0, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    task = Task(goal=_goal([0.55, 0.0, 0.03]), scene=scene, time_limit=3.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([x0, 0.0, 0.25])), scene.initial_pose.X)
    status = _run_to(world, PushPolicy(), task, state)
    if state == "failed":
        assert status.reason == "push did not reach G_i in 3 s (2.5 cm, 0 deg left)"
    else:
        assert status.detail["pos_err"] == pytest.approx(0.015)


def test_designed_push_backs_off_the_face_it_pushed_not_the_face_it_chose_next():
    """The fingers come down beside the -x face as the object slides on by itself to 1.55 cm past
    G_i (inside the ball, outside the push's aim): the +x face, which would push it back, is 1 cm
    from a wall, no room for the hand, and the push ends there. It backs off the face it came down
    beside (-x), not the one it chose next (+x): backing off that one, the fingers' back pushed the
    object on past G_i."""
    from extretarget.primitives.push import PushPolicy

    scene = _scene("cracker", {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]}, wall={"x": 0.655, "yaw_deg": 0})
    task = Task(goal=_goal([0.55, 0.0, 0.03]), scene=scene, time_limit=20.0)

    def script(w: FakeWorld):
        tcp = w.X_WE.translation
        if tcp[2] < 0.05 and not hasattr(w, "slid_at"):
            w.X_WO.translation[0], w.slid_at = 0.5655, w.t
        face_x = w.X_WO.translation[0] - 0.079
        if tcp[2] < 0.06 and tcp[0] > face_x - 0.005:       # the hand touches the -x face
            w.touched = True

    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=script)
    status = _run_to(world, PushPolicy(), task, "succeeded")
    assert status.detail["pos_err"] == pytest.approx(0.0155)
    low = [c.X_WE.translation for t, c in world.cartesian(since=world.slid_at) if c.X_WE.translation[2] < 0.05]
    # down beside the -x face, then off it along -x, never onto it
    assert not getattr(world, "touched", False)
    assert low[-1][0] < max(p[0] for p in low) - 0.015


# ----------------------------------------------------------------------------------- push, learned
def _constant_network(action):
    """A PushNetwork of the shipped policy's input layout whose output is `action` whatever it sees."""
    from extretarget.primitives.push_learned import DEFAULT_POLICY
    from extretarget.primitives.push_policy import PushNetwork

    dim = PushNetwork.load(DEFAULT_POLICY).obs_dim
    return PushNetwork({"W0": np.zeros((dim, 4)), "b0": np.zeros(4), "W1": np.zeros((4, 2)),
                        "b1": np.asarray(action, dtype=float)}, np.zeros(dim), np.ones(dim))


def test_learned_push_starts_behind_the_object_then_moves_the_tcp_at_the_networks_velocity():
    from extretarget.primitives.push_learned import LearnedPushPolicy
    from extretarget.primitives.push_observation import MAX_SPEED

    scene, task = _push_task()
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    status = _run_to(world, LearnedPushPolicy(_constant_network([1.0, 0.0])), task, "succeeded")
    assert world.grippers()[0][1] == 0.0
    carts = world.cartesian()
    at_push = [c for _, c in carts if abs(c.X_WE.translation[2] - 0.03) < 1e-9]
    # the start: 4 cm out from the -x face, at the push height, the fingers' thin side toward it
    start = at_push[0].X_WE.translation
    assert start[0] == pytest.approx(0.45 - 0.079 - 0.04, abs=1e-6) and abs(start[1]) < 1e-6
    assert abs(at_push[0].X_WE.rotation[0, 0]) == pytest.approx(1.0)
    # then the target advances MAX_SPEED * action (+x, the goal frame is the world's) every tick
    xs = np.array([c.X_WE.translation[0] for c in at_push[1:]])
    steps = np.diff(xs)
    assert np.sum(np.isclose(steps, MAX_SPEED * DT, atol=1e-9)) > 0.8 * len(steps)
    assert status.detail["pos_err"] < 0.02


def test_learned_push_sends_no_target_closer_than_its_clearance_to_a_fixture():
    """The network drives the hand on toward a 3 cm sill beyond the object (the kinematic object
    passes over it): the targets stop short, clear of the sill by the clearance."""
    from extretarget.primitives.hand_clearance import HandClearance
    from extretarget.primitives.push_learned import LearnedPushPolicy

    scene = Scene.model_validate({"name": "tick", "object": "cracker",
                                  "initial_pose": {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]},
                                  "obstacles": [{"name": "sill", "xy": [0.52, 0.0], "size": [0.02, 0.4, 0.03]}]})
    task = Task(goal=_goal([0.66, 0.0, 0.03]), scene=scene, time_limit=4.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    status = _run_to(world, LearnedPushPolicy(_constant_network([1.0, 0.0])), task, "failed")
    assert status.reason.startswith("learned push did not reach G_i")
    clear = HandClearance(scene)
    at_push = [c.X_WE for _, c in world.cartesian() if abs(c.X_WE.translation[2] - 0.03) < 0.005]
    assert at_push and min(clear.distance(X) for X in at_push) >= 0.008
    assert max(X.translation[0] for X in at_push) > 0.45 - 0.079          # it did push the object


def test_learned_push_keeps_no_lead_that_takes_the_hand_within_its_clearance_of_a_fixture():
    """The TCP lags its targets (this world moves it a tenth of the way each tick). The network
    drives the hand up to a sill, then along it, then diagonally toward it: a new command keeps the
    old target's lead along the new velocity, and that lead would put the target nearer the sill
    than the clearance; it is not sent."""
    from extretarget.primitives.hand_clearance import HandClearance
    from extretarget.primitives.push_learned import LearnedPushPolicy
    from extretarget.primitives.push_policy import PushNetwork

    class Scripted(PushNetwork):
        def __init__(self):
            base = _constant_network([0.0, 0.0])
            super().__init__({"W0": base.W[0], "b0": base.b[0], "W1": base.W[1], "b1": base.b[1]},
                             base.mean, np.zeros_like(base.mean))
            self.calls = 0

        def __call__(self, obs):
            self.calls += 1
            return np.array([1.0, 0.0] if self.calls <= 20 else [0.0, 1.0] if self.calls <= 25 else [0.7, 0.7])

    scene = Scene.model_validate({"name": "tick", "object": "cracker",
                                  "initial_pose": {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 0]},
                                  "obstacles": [{"name": "sill", "xy": [0.52, 0.0], "size": [0.02, 0.4, 0.03]}]})
    task = Task(goal=_goal([0.66, 0.0, 0.03]), scene=scene, time_limit=4.0)
    push, last = _pusher(), {"p": np.array([0.45, 0.0, 0.25])}

    def script(w: FakeWorld):
        if w.X_WE.translation[2] < 0.06:
            w.X_WE.translation[:] = last["p"] + (w.X_WE.translation - last["p"]) / 10.0
        last["p"] = w.X_WE.translation.copy()
        push(w)

    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=script)
    network = Scripted()
    world.run(LearnedPushPolicy(network), task)
    assert network.calls > 30
    clear = HandClearance(scene)
    at_push = [c.X_WE for _, c in world.cartesian() if abs(c.X_WE.translation[2] - 0.03) < 0.005]
    assert at_push and min(clear.distance(X) for X in at_push) >= 0.008


def test_learned_push_whose_network_pushes_away_fails_at_its_time_limit():
    from extretarget.primitives.push_learned import LearnedPushPolicy

    scene, task = _push_task(time_limit=2.0)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
    status = _run_to(world, LearnedPushPolicy(_constant_network([-1.0, 0.0])), task, "failed")
    assert status.reason == "learned push did not reach G_i in 2 s (10.0 cm, 0 deg left, 0 restarts)"
    xs = [c.X_WE.translation[0] for _, c in world.cartesian() if abs(c.X_WE.translation[2] - 0.03) < 1e-9]
    assert xs[-1] < xs[0] - 0.05                                  # it went where the network said


# --------------------------------------------------------------------------------- move_robot_to
Q_START = HOME + np.array([-0.30, 0.10, 0.0, 0.20, 0.0, 0.10, 0.0])       # where the last primitive left the arm
Q_PRE = HOME + np.array([0.10, 0.25, 0.0, 0.30, 0.0, -0.05, 0.0])
Q_GOAL = HOME + np.array([0.10, 0.32, 0.0, 0.32, 0.0, -0.02, 0.0])


def _relocation(width: float, touch_at: float | None):
    """move_robot_to(q_goal) as a policy; the fingers feel the object once the TCP is within
    `touch_at` m of the contact pose (None: never)."""
    fk = arm_kinematics("panda").tcp_pose
    X_goal = fk(Q_GOAL)
    scene = _scene("cracker", CRACKER_FLAT)
    world = FakeWorld(fk(Q_START), scene.initial_pose.X, width=0.08)
    world.q = Q_START.copy()

    def script(w: FakeWorld):
        near = touch_at is not None and np.linalg.norm(w.X_WE.translation - X_goal.translation) < touch_at
        w.forces["object"] = 5.0 if near else 0.0

    world.script = script
    policy = MotionPolicy(lambda io: base.move_robot_to(io, np.r_[Q_GOAL, width], q_pre=Q_PRE, home_q=HOME,
                                                        scene=scene))
    return world, policy, fk(Q_PRE), X_goal


def test_move_robot_to_goes_home_then_to_the_waypoint_in_joint_space_then_in_along_the_approach():
    world, policy, X_pre, X_goal = _relocation(width=0.0, touch_at=None)
    _run_to(world, policy, None, "succeeded")
    assert policy.value is None                                   # every waypoint reached
    assert world.grippers()[0][1] == 0.0
    joints = [c.arm.q for _, c in world.log if isinstance(c.arm, JointTarget)]
    # straight joint-space lines: to home, then from home to the pre-contact waypoint, ending on each
    k_home = next(k for k, q in enumerate(joints) if np.allclose(q, HOME))
    assert k_home > 0 and np.allclose(joints[-1], Q_PRE)
    for q0, q1, qs in ((Q_START, HOME, joints[:k_home + 1]), (HOME, Q_PRE, joints[k_home:])):
        for q in qs:
            s = float((q - q0) @ (q1 - q0) / ((q1 - q0) @ (q1 - q0)))
            assert np.allclose(q, q0 + s * (q1 - q0), atol=1e-9) and -1e-9 <= s <= 1 + 1e-9
    # then Cartesian, on the straight line in to the contact, posture held at q_goal, slowly
    t_joint_end = max(t for t, c in world.log if isinstance(c.arm, JointTarget))
    line = [c for t, c in world.cartesian(t_joint_end)]
    assert line and np.allclose(line[-1].X_WE.translation, X_goal.translation)
    d = X_goal.translation - X_pre.translation
    for c in line:
        off = c.X_WE.translation - X_pre.translation
        assert np.linalg.norm(off - (off @ d) / (d @ d) * d) < 1e-4     # (a screw motion: 2 um off)
        assert np.allclose(c.q_null, Q_GOAL)
    p = np.array([c.X_WE.translation for c in line])
    assert np.max(np.linalg.norm(np.diff(p, axis=0), axis=1)) <= 1.5 * 0.08 * DT + 1e-9


def test_move_robot_to_with_a_closed_hand_stops_on_the_object_where_it_touches():
    world, policy, X_pre, X_goal = _relocation(width=0.0, touch_at=0.01)
    world.run(policy, None)
    assert policy.value is None                                   # a contact is a contact made
    last = world.cartesian()[-1][1].X_WE.translation
    # stopped where it touched: the first tick within 1 cm (at most one 2 mm step of the line inside)
    assert 0.01 - 1.5 * 0.08 * DT - 1e-6 < np.linalg.norm(last - X_goal.translation) < 0.01


def test_move_robot_to_with_an_open_hand_backs_off_reopens_and_reports_the_finger_on_the_object():
    world, policy, X_pre, X_goal = _relocation(width=0.06, touch_at=0.01)
    _run_to(world, policy, None, "succeeded")                  # the motion ends; what it missed is its value
    assert policy.value.startswith("contact not reached (") and "a finger on the object" in policy.value
    assert [w for _, w, _ in world.grippers()] == [0.06, pytest.approx(0.08)]
    # it came back out to the waypoint between the two tries
    t_reopen = world.grippers()[1][0]
    back = [c for t, c in world.cartesian() if t <= t_reopen][-1]
    assert np.allclose(back.X_WE.translation, X_pre.translation)


# ------------------------------------------------------------------------- place (the plugin)
place_installed = any(ep.name == "place" for ep in entry_points(group="extretarget.primitives"))
needs_place = pytest.mark.skipif(not place_installed, reason="the place plugin is not installed "
                                 "(pip install -e examples/place_primitive)")
STANDING = [0.5, 0.5, 0.5, 0.5]         # cracker on its 15.8 x 6 cm side, 21 cm tall (rest z 0.105)


def _place_world(width: float = 0.055, held: bool = True, slips_by: float = 0.0):
    """The cracker held as the grasp leaves it by the wall (10 cm above resting, TCP 7 cm below
    its top); the fingers carry it until they open wider than it, then it stands where it is (how
    high its lowest corner was then: the world's `released_above`). It cannot go through the
    ground: a hand lowered further slides down its sides. `slips_by`: m it slides along the pads,
    once, when the hand is 10 cm from where it started."""
    from extretarget import geometry

    scene = _scene("cracker", {"xyz": [0.62, -0.1, 0.105], "quat_xyzw": STANDING}, {"x": 0.775})
    R = pin.Quaternion(np.array(STANDING)[[3, 0, 1, 2]]).matrix()
    rest = geometry.rest_height(R, scene.object.corners_O)
    X_WO = pin.SE3(R, np.array([0.70, -0.10, rest + (0.10 if held else 0.0)]))
    X_WE = pin.SE3(DOWN, X_WO.translation + [0.0, 0.0, 0.07])
    world = FakeWorld(X_WE, X_WO, width=width)
    world.grip_stop = width if held else None
    state = {"X_EO": X_WE.actInv(X_WO), "start": X_WE.translation.copy(), "slip": slips_by}

    def script(w: FakeWorld):
        if w.width > width + 0.005:
            if w.grip_stop is not None:                 # let go: it stays where it stands
                w.released_above = float(np.min(geometry.transform_points(w.X_WO, scene.object.corners_O)[:, 2]))
            w.grip_stop = None
            w.X_WO.translation[2] = rest
            return
        if not held:
            return
        if state["slip"] and np.linalg.norm(w.X_WE.translation[:2] - state["start"][:2]) > 0.10:
            state["X_EO"] = pin.SE3(state["X_EO"].rotation, state["X_EO"].translation + [state["slip"], 0.0, 0.0])
            state["slip"] = 0.0
        X = w.X_WE * state["X_EO"]
        X.translation[2] = max(X.translation[2], rest)  # stands on the ground
        w.X_WO = X

    world.script = script
    goal = GoalBall(xyz=[0.55, 0.10, rest], quat_xyzw=STANDING, pos_tol=0.02, rot_tol_deg=15.0)
    task = Task(goal=goal, scene=scene, robot_q=np.r_[HOME, width], time_limit=30.0)
    return world, task, rest


@needs_place
def test_place_carries_over_the_wall_height_sets_down_on_the_ground_opens_and_lifts():
    from extretarget_place import PlacePolicy

    world, task, rest = _place_world()
    status = _run_to(world, PlacePolicy(), task, "succeeded")
    assert status.detail["landed"] == "touched" and status.detail["pos_err_m"] < 0.005
    # carried with the object's lowest corner 3 cm over the wall's top (10 cm): TCP 7 cm above the
    # object's centre, its bottom 10.5 cm below that
    carts = world.cartesian()
    z_carry = 0.10 + 0.03 + 0.07 + rest
    assert max(c.X_WE.translation[2] for _, c in carts) == pytest.approx(z_carry, abs=1e-6)
    moving = [c.X_WE.translation for _, c in carts
              if np.linalg.norm(c.X_WE.translation[:2] - [0.70, -0.10]) > 0.01 and
              np.linalg.norm(c.X_WE.translation[:2] - [0.55, 0.10]) > 0.01]
    assert moving and all(p[2] == pytest.approx(z_carry, abs=1e-6) for p in moving)
    # the gripper opens (wider than held by 2 cm) only once the object stands on the ground
    t_open, w_open, _ = world.grippers()[-1]
    assert w_open == pytest.approx(0.075) and 0.0 <= world.released_above < 0.003
    # then the hand goes straight up 8 cm, the hand pointing down throughout
    up = [c.X_WE.translation for t, c in carts if t > t_open]
    assert up[-1][2] - up[0][2] == pytest.approx(0.08, abs=0.003)
    assert np.allclose(up[-1][:2], up[0][:2], atol=1e-6)
    assert all(np.allclose(c.X_WE.rotation[:, 2], [0, 0, -1]) for _, c in carts)


@needs_place
@pytest.mark.parametrize("case, reason", [
    ("empty", "place: the hand holds nothing (fingers closed to 0.0 cm)"),
    ("on_ground", "place: the object is not held (it is 0.0 cm above resting; contact requirement 'grasp')"),
    ("slips", "place: the object moved 5.0 cm in the hand during the carry (lost it)"),
])
def test_place_fails_with_its_reason(case, reason):
    from extretarget_place import PlacePolicy

    world, task, _ = _place_world(width=0.0 if case == "empty" else 0.055, held=case != "on_ground",
                                  slips_by=0.05 if case == "slips" else 0.0)
    status = _run_to(world, PlacePolicy(), task, "failed")
    assert status.reason == reason
    if case != "slips":
        assert world.cartesian() == []              # it only looked
    assert world.grippers() == []                   # and never let go


# ------------------------------------------------------------------------------- shared motions
#: a grasp configuration of RobotIK's with the TCP 3.8 cm above the ground (panda)
Q_LOW = np.array([0.273, 0.447, -0.231, -2.365, 0.289, 2.788, -0.994])


@pytest.mark.parametrize("kinematics", [True, False])
def test_move_joints_given_the_kinematics_comes_down_near_the_ground_at_the_descent_speed(kinematics):
    from extretarget.hardware import DESCENT_SPEED, NEAR_GROUND

    fk = arm_kinematics("panda").tcp_pose
    world = FakeWorld(fk(HOME), _pose([0.8, 0.0, 0.03]))
    _run_to(world, MotionPolicy(lambda io: base.move_joints(io, Q_LOW, tcp_pose=fk if kinematics else None)),
            None, "succeeded")
    z = np.array([fk(c.arm.q).translation[2] for _, c in world.log if isinstance(c.arm, JointTarget)])
    assert z[-1] < 0.04
    low = z[1:] < NEAR_GROUND
    rate = float(np.max(-np.diff(z)[low])) / DT          # fastest commanded descent down there, m/s
    assert (rate <= 1.02 * DESCENT_SPEED) == kinematics, rate


@pytest.mark.parametrize("z_to, slowed", [(0.03, True), (0.10, False)])
def test_servo_comes_down_to_near_the_ground_at_the_descent_speed(z_to, slowed):
    from extretarget.hardware import DESCENT_SPEED

    start = pin.SE3(DOWN, np.array([0.5, 0.0, 0.20]))
    world = FakeWorld(start, _pose([0.8, 0.0, 0.03]))
    target = pin.SE3(DOWN, np.array([0.55, 0.0, z_to]))
    _run_to(world, MotionPolicy(lambda io: base.servo(io, target, speed=0.3)), None, "succeeded")
    z = np.array([c.X_WE.translation[2] for _, c in world.cartesian()])
    rate = float(np.max(-np.diff(z))) / DT              # fastest commanded descent, m/s
    line = float(np.linalg.norm(target.translation - start.translation))
    # the smooth-step line peaks at 1.5 times its mean speed
    mean = (DESCENT_SPEED * line / (0.20 - z_to)) if slowed else 0.3
    assert rate == pytest.approx(1.5 * mean * (0.20 - z_to) / line, rel=0.02)
    assert (rate <= 1.5 * DESCENT_SPEED + 1e-9) == slowed


@pytest.mark.parametrize("wall_nearer", [0.0, 0.02])
def test_descend_beside_a_wall_slows_past_its_top_and_stops_where_the_hand_is_blocked(wall_nearer):
    """Down beside a wall to 15 mm from it: fast while more than FIXTURE_MARGIN from it, at
    FIXTURE_SPEED past its top; a true wall 2 cm nearer than the scene's holds the hand up on its
    top (this world stops the TCP there), and the descent stops as soon as the hand lags its line."""
    from extretarget.hardware import BLOCKED_LAG, FIXTURE_MARGIN, FIXTURE_SPEED
    from extretarget.primitives.hand_clearance import HandClearance

    scene = _scene("cracker", CRACKER_FLAT, WALL)
    clear = HandClearance(scene)
    p = np.array([0.70, 0.0, 0.03])
    p[0] += clear.distance(pin.SE3(DOWN, p)) - 0.015         # beside the wall, 15 mm from it
    X_to = pin.SE3(DOWN, p)
    start = pin.SE3(DOWN, p + [0.0, 0.0, 0.22])
    # where this world's true wall (shifted toward the hand) first touches the hand on the way down
    true = HandClearance(_scene("cracker", CRACKER_FLAT, {**WALL, "x": WALL["x"] - wall_nearer}))
    z_stop = max((z for z in np.arange(0.25, 0.0, -0.001)
                  if true.distance(pin.SE3(DOWN, np.append(p[:2], z))) < 0.0), default=-1.0)

    def script(w: FakeWorld):
        w.X_WE.translation[2] = max(w.X_WE.translation[2], z_stop)

    world = FakeWorld(start, _pose([0.5, 0.0, 0.03]), script=script)
    got = {}

    def descent(io):
        got["down"] = yield from base.descend(io, X_to, clear)

    _run_to(world, MotionPolicy(descent), None, "succeeded")
    z = np.array([c.X_WE.translation[2] for _, c in world.cartesian()])
    near = np.array([clear.distance(c.X_WE) < FIXTURE_MARGIN for _, c in world.cartesian()])
    rate = -np.diff(z) / DT
    assert near.any() and np.max(rate[near[1:]]) <= FIXTURE_SPEED * 1.001
    assert np.max(rate[~near[1:]]) > 2 * FIXTURE_SPEED         # fast where the wall is far
    if wall_nearer:
        assert z_stop > p[2] and got["down"] is False
        assert world.X_WE.translation[2] == pytest.approx(z_stop)
        assert z.min() > z_stop - BLOCKED_LAG - FIXTURE_SPEED * DT - 1e-9   # the line stopped at once
    else:
        assert z_stop < 0.0 and got["down"] is True and z[-1] == pytest.approx(p[2])


def _frames_world(offsets):
    """The object observed at a new pose every tick: G_i's centre plus each offset (m, along x)."""
    it = iter(offsets)
    world = FakeWorld(pin.SE3(DOWN, np.array([0.5, 0.0, 0.2])), _pose([0.5 + next(it), 0.0, 0.03]))

    def script(w: FakeWorld):
        w.X_WO = _pose([0.5 + next(it, 0.0), 0.0, 0.03])

    world.script = script
    return world


@pytest.mark.parametrize("spread, inside", [(0.0, True), (0.008, False)])
def test_settled_in_asks_the_mean_to_be_inside_g_i_by_its_standard_error(spread, inside):
    # mean 1.6 cm off a 2 cm ball (inside 0.85 of it); frames +-spread about it (8 mm: a standard
    # error of 2 mm over the 16 frames, the mean within 2 of them of the ball's edge)
    offsets = [0.016 + spread * (1 if k % 2 else -1) for k in range(60)]
    world = _frames_world(offsets)
    policy = MotionPolicy(lambda io: base.settled_in(io, _goal([0.5, 0.0, 0.03]), 0.25))
    _run_to(world, policy, None, "succeeded")
    assert policy.value is inside


def test_push_re_contacts_only_within_the_arms_reach():
    from extretarget.formats.robot_config import Workspace
    from extretarget.hardware import ARM_REACH, in_reach
    from extretarget.primitives import push

    assert push.in_reach is in_reach            # the learned push's check too (test_hardware)
    assert in_reach([ARM_REACH - 0.005, 0.0, 0.03])
    assert not in_reach([0.6, 0.55, 0.03])                                      # 0.81 m out
    fence = Workspace(min=[0.15, -0.6, 0.0], max=[0.9, 0.6, 0.6])
    assert in_reach([0.15, 0.3, 0.1], fence) and in_reach([0.2, 0.3], fence)
    assert not in_reach([0.148, 0.263, 0.141], fence) and not in_reach([0.4, 0.0, 0.7], fence)


def test_designed_push_keeps_its_re_contacts_inside_the_robots_workspace_fence():
    """robot-sim: a pre-contact standoff 4 cm out from the face nearest the base lay 0.2 cm outside
    robot.yaml's fence (min x 0.15), which refused it and stopped the robot. Given the fence
    (`Task.workspace`), the push comes down closer to the face instead."""
    from extretarget.formats.robot_config import Workspace
    from extretarget.primitives.push import PushPolicy

    scene, task = _push_task()
    # the -x face at x 0.371: a 4 cm standoff puts the TCP near x 0.32, 3 cm near 0.33
    fence = Workspace(min=[0.325, -0.6, 0.0], max=[0.9, 0.6, 0.6])

    def lowest_x(workspace):
        world = FakeWorld(pin.SE3(DOWN, np.array([0.45, 0.0, 0.25])), scene.initial_pose.X, script=_pusher())
        status = _run_to(world, PushPolicy(), replace(task, workspace=workspace), "succeeded")
        assert status.detail["pos_err"] < 0.02
        return min(float(c.X_WE.translation[0]) for _, c in world.cartesian())

    assert lowest_x(None) < 0.325                 # unfenced it would have been refused
    assert lowest_x(fence) >= 0.325


def test_the_designed_push_does_not_grow_its_tunables_or_literal_thresholds():
    """Issue 28: the designed push's tunable fields and its branches on literal thresholds (an
    if/while/conditional test comparing with a number) may not grow (24 and 5 when counted)."""
    import ast
    import dataclasses
    import inspect

    from extretarget.primitives import push

    assert len(dataclasses.fields(push.PushPolicy)) <= 24
    tests = [n.test for n in ast.walk(ast.parse(inspect.getsource(push)))
             if isinstance(n, (ast.If, ast.While, ast.IfExp))]
    literal = [c for t in tests for c in ast.walk(t) if isinstance(c, ast.Compare) and any(
        isinstance(x, ast.Constant) and type(x.value) in (int, float) for x in [c.left, *c.comparators])]
    assert len(literal) <= 5, [ast.unparse(c) for c in literal]
