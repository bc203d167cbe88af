"""One seeded integration run per primitive (randomised σ start, judged on the true pose) and the
controllers' failure paths."""

import numpy as np
import pinocchio as pin
import pytest

from extretarget.backends.sim import SimBackend
from extretarget.formats import GoalBall, Scene
from extretarget.primitives import REGISTRY
from extretarget.primitives.base import Task
from extretarget.evaluate.primitives import run_one, table
from extretarget.execute import Executor


@pytest.mark.parametrize("primitive,obj,seed", [("pivot", "cracker", 0), ("grasp", "cocoa", 0),
                                                ("push", "oat", 0), ("pull", "wafer", 0)])
def test_primitive_reaches_its_goal(primitive, obj, seed):
    r = run_one(primitive, obj, seed)
    assert r.success, r.reason
    if primitive in ("push", "pull"):
        assert r.pos_err < 0.02 and r.rot_err_deg < 15.0
    elif primitive == "pivot":           # stood up where the trammel motion predicts
        assert r.pos_err < 0.02 and r.rot_err_deg < 15.0
    else:                                # lifted ~10 cm straight up
        assert 0.08 < r.pos_err < 0.12 and r.rot_err_deg < 10.0


def test_primitives_declare_policies():
    for p in REGISTRY.values():
        assert callable(p.policy)


def _flat_scene(wall=None) -> Scene:
    return Scene.model_validate(dict(name="t", wall=wall, object="cracker",
                                     initial_pose={"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}))


def _goal(xyz) -> GoalBall:
    return GoalBall(xyz=list(xyz), quat_xyzw=[0, 0, 0, 1])


def test_grasp_fails_on_an_ungraspable_pose_without_touching_it():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = Executor(b).run(REGISTRY["grasp"].policy(), Task(goal=_goal([0.5, 0, 0.08]), scene=sc))
        assert not out.succeeded and "does not fit" in out.reason
        assert np.linalg.norm(b.object_pose().translation - sc.initial_pose.X.translation) < 1e-3


def test_grasp_verifies_and_reports_a_miss():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        # The tracker says the (standing) object is 30 cm away from where it really lies.
        fake = pin.SE3(pin.utils.rotate("y", np.pi / 2), np.array([0.45, 0.3, 0.079]))
        b.observe_object = lambda: fake
        out = Executor(b).run(REGISTRY["grasp"].policy(), Task(goal=_goal([0.45, 0.3, 0.18]), scene=sc))
        assert not out.succeeded and "missed" in out.reason


def test_pivot_needs_a_wall():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = Executor(b).run(REGISTRY["pivot"].policy(), Task(goal=_goal([0.5, 0, 0.1]), scene=sc))
        assert not out.succeeded and "wall" in out.reason


def test_push_to_an_unreachable_goal_times_out():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = Executor(b).run(REGISTRY["push"].policy(), Task(goal=_goal([0.5, 2.0, 0.03]), scene=sc, time_limit=3.0))
        assert not out.succeeded and "did not reach" in out.reason


def test_table_counts():
    from extretarget.evaluate.primitives import TrialRecord
    recs = [TrialRecord("pivot", "oat", k, success=k != 1, reason=None, pos_err=0, rot_err_deg=0, sim_time=0,
                        wall_time=0) for k in range(3)]
    assert "2/3" in table(recs)


class _Tracker:
    """A backend stand-in: a still object seen at 30 Hz with 5 mm / 2 deg Gaussian noise."""

    def __init__(self, X: pin.SE3, seed: int = 0):
        self.X, self.t, self.rng = X, 0.0, np.random.default_rng(seed)
        self._seen = (-1.0, X)

    def time(self):
        return self.t

    def observe_object(self):
        if self.t - self._seen[0] >= 1 / 30 - 1e-9:
            noisy = pin.SE3(pin.exp3(self.rng.normal(0, np.radians(2.0), 3)) @ self.X.rotation,
                            self.X.translation + self.rng.normal(0, 0.005, 3))
            self._seen = (self.t, noisy)
        return self._seen[1]


def test_pose_filter_averages_tracker_noise_and_follows_a_move():
    from extretarget.primitives.base import PoseFilter

    X = pin.SE3(np.eye(3), np.array([0.5, 0.0, 0.03]))
    tracker, f = _Tracker(X), PoseFilter(0.08)
    raw, filtered = [], []
    for _ in range(600):
        tracker.t += 1 / 60
        raw.append(tracker.observe_object().translation[0])
        filtered.append(f(tracker).translation[0])
    assert np.std(filtered[60:]) < 0.6 * np.std(raw[60:])
    tracker.X = pin.SE3(np.eye(3), np.array([0.55, 0.0, 0.03]))     # the object moved 5 cm
    for _ in range(30):                                              # 0.5 s = 6 tau later
        tracker.t += 1 / 60
        x = f(tracker).translation[0]
    assert abs(x - 0.55) < 0.01


def test_push_keeps_the_hand_body_off_an_obstacle_beside_the_face():
    from extretarget.primitives.push import PushPolicy
    from extretarget.primitives.hand_clearance import HandClearance

    # Pushing the -x face of a box near its end, 6.5 cm from a 16 cm high obstacle: with the
    # thin side of the fingers toward the face the hand (+-10 cm along the closing axis) would come
    # down on the obstacle (coal: it overlaps it), so the hand is turned 90 deg.
    sc = Scene.model_validate(dict(name="t", object="cracker", obstacles=[
        {"name": "ob", "size": [0.2, 0.2, 0.16], "xy": [0.5, -0.25]}],
        initial_pose={"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}))
    X = sc.initial_pose.X
    faces = PushPolicy._faces(X, np.asarray(sc.object.extents), sc.object.center_O)
    f = min(faces, key=lambda f: f["n"] @ np.array([1.0, 0.0]))           # the -x face
    p_c = f["c"] + 0.8 * f["b"] * np.sign(f["t"][1]) * -f["t"]          # its end near the obstacle
    z = 0.03
    push = PushPolicy()
    push._clear = HandClearance(sc)
    thin, turned = push._hands(f)
    assert push._clear.distance(push._touch(f, p_c, z, thin)) < 0.0     # would overlap the obstacle
    assert push._free_hand(f, p_c, z) == 1
    assert push._clear.distance(push._touch(f, p_c, z, turned)) >= push.clearance
    assert abs(turned[:2, 0] @ f["n"]) < 1e-6                            # closing axis along n
    # Without the obstacle: the thin side toward the face.
    push._clear = HandClearance(_flat_scene())
    assert push._free_hand(f, p_c, z) == 0


def test_push_never_comes_down_on_an_obstacle_behind_the_face():
    # The face to push (-x, toward a goal 8 cm along +x) has an obstacle as tall as avoidance's
    # 2.5 cm behind it: too little room for the closed fingers beside the face either way round.
    # The push must give that face up rather than come down on the obstacle (the 2-D footprint
    # check it replaced did, fingers at 62 N) and get there from other faces. No robot link may
    # press on the obstacle (the trial-failing collision criterion, recorded here, not raised).
    from extretarget.backends.contact_monitor import COLLISION_FORCE

    sc = Scene.model_validate(dict(name="t", object="cracker", obstacles=[
        {"name": "ob", "size": [0.2, 0.4, 0.077], "xy": [0.421 - 0.025 - 0.1, 0.0]}],
        initial_pose={"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}))
    goal = GoalBall(xyz=[0.58, 0.0, 0.03], quat_xyzw=[0, 0, 0, 1], pos_tol=0.02, rot_tol_deg=15.0)
    with SimBackend(sc, collision_force=None) as b:
        out = Executor(b).run(REGISTRY["push"].policy(), Task(goal=goal, scene=sc, time_limit=25.0))
        on_obstacle = [c for c in b.contacts.summary()["robot_env"] if c["b"] == "ob"]
    assert all(c["peak_force"] < COLLISION_FORCE for c in on_obstacle), on_obstacle
    assert out.succeeded, out.reason


def test_push_to_the_wall_past_an_obstacle_corner():
    # Retrieval's second push: from the gap's mouth to the wall, obstacle 3 a few cm beside the
    # path; the object turned 6 deg from the goal. Sliding fingers and coasting lost it in the corner.
    sc = Scene.model_validate(dict(name="t", object="cocoa", wall={"x": 0.80, "yaw_deg": 0},
        obstacles=[{"name": "obstacle3", "size": [0.21, 0.255, 0.163], "xy": [0.635, -0.373]}],
        initial_pose={"xyz": [0.43, -0.062, 0.0325], "rpy_deg": [0, 0, 6]}))
    goal_x = 0.80 - 0.5 * sc.object.extents[0]
    goal = _goal([goal_x, -0.07, float(sc.initial_pose.X.translation[2])])
    with SimBackend(sc) as b:
        out = Executor(b).run(REGISTRY["push"].policy(), Task(goal=goal, scene=sc, time_limit=40.0))
        assert out.succeeded, out.reason
        X = b.object_pose()
        assert np.linalg.norm(X.translation[:2] - goal.X.translation[:2]) < 0.02


def test_push_drags_an_object_off_the_wall_by_its_top():
    # The object lies 2 cm from the wall, G_i 6 cm away from it: the face to push is the one
    # toward the wall, and no hand fits in a 2 cm gap. The push times out (8 cm left, max_drags=0
    # as before the recovery) unless it drags the object from its top face; no robot link may
    # touch the wall either way.
    from extretarget.primitives.push import PushPolicy

    half = 0.5 * 0.158                                   # the cracker lying flat, along x
    sc = Scene.model_validate(dict(name="t", object="cracker", wall={"x": 0.70, "yaw_deg": 0},
        initial_pose={"xyz": [0.70 - 0.02 - half, 0.0, 0.03], "rpy_deg": [0, 0, 0]}))
    assert abs(sc.object.extents[0] - 2 * half) < 1e-9
    goal = _goal([0.70 - 0.02 - half - 0.06, 0.0, 0.03])
    with SimBackend(sc, collision_force=None) as b:
        out = Executor(b).run(PushPolicy(), Task(goal=goal, scene=sc, time_limit=30.0))
        assert b.contacts.summary()["robot_env"] == []
        assert out.succeeded, out.reason
        assert goal.contains(b.object_pose())


def test_surely_within_asks_the_mean_to_be_inside_by_two_standard_errors():
    """How the learned push decides it is done: on the frames of a short hold. A noise-free tracker
    (one frame repeated) gives `goal.contains`; 5 mm noise around a mean 1.9 cm off does not pass
    (the mean's standard error is 1.8 mm), around 1.0 cm off it does."""
    from extretarget.primitives.base import mean_pose, surely_within

    goal = GoalBall(xyz=[0.5, 0.0, 0.03], rpy_deg=[0, 0, 0], pos_tol=0.02, rot_tol_deg=14.0)

    def at(x, y=0.0, yaw_deg=0.0):
        return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, np.radians(yaw_deg)), np.array([x, y, 0.03]))

    assert surely_within(goal, [at(0.519)] * 8) and not surely_within(goal, [at(0.521)] * 8)
    assert surely_within(goal, [at(0.5, yaw_deg=13.9)] * 8) and not surely_within(goal, [at(0.5, yaw_deg=14.1)] * 8)
    rng = np.random.default_rng(0)
    noise = rng.normal(0.0, 0.005, size=(8, 2))
    noise -= noise.mean(axis=0)                               # the mean exactly where wanted
    frames = [at(0.519 + dx, dy) for dx, dy in noise]
    assert goal.contains(mean_pose(frames)) and not surely_within(goal, frames)
    assert surely_within(goal, [at(0.510 + dx, dy) for dx, dy in noise])
