"""One seeded integration run per primitive (randomised σ start, judged on the true pose) and the
controllers' failure paths."""

import numpy as np
import pinocchio as pin
import pytest

from extretarget.backends.sim import SimBackend
from extretarget.formats import GoalBall, Scene
from extretarget.primitives import REGISTRY
from extretarget.primitives.base import Task
from extretarget.primitives.evaluate import run_one, table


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


def test_primitives_declare_controllers():
    for p in REGISTRY.values():
        assert callable(p.controller)


def _flat_scene(wall=None) -> Scene:
    return Scene.model_validate(dict(name="t", wall=wall, object="cracker",
                                     initial_pose={"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]}))


def _goal(xyz) -> GoalBall:
    return GoalBall(xyz=list(xyz), quat_xyzw=[0, 0, 0, 1])


def test_grasp_fails_on_an_ungraspable_pose_without_touching_it():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = REGISTRY["grasp"].controller()(b, Task(goal=_goal([0.5, 0, 0.08]), scene=sc))
        assert not out.success and "does not fit" in out.reason
        assert np.linalg.norm(b.object_pose().translation - sc.initial_pose.X.translation) < 1e-3


def test_grasp_verifies_and_reports_a_miss():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        # The tracker says the (standing) object is 30 cm away from where it really lies.
        fake = pin.SE3(pin.utils.rotate("y", np.pi / 2), np.array([0.45, 0.3, 0.079]))
        b.observe_object = lambda: fake
        out = REGISTRY["grasp"].controller()(b, Task(goal=_goal([0.45, 0.3, 0.18]), scene=sc))
        assert not out.success and "missed" in out.reason


def test_pivot_needs_a_wall():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = REGISTRY["pivot"].controller()(b, Task(goal=_goal([0.5, 0, 0.1]), scene=sc))
        assert not out.success and "wall" in out.reason


def test_push_to_an_unreachable_goal_times_out():
    sc = _flat_scene()
    with SimBackend(sc) as b:
        out = REGISTRY["push"].controller()(b, Task(goal=_goal([0.5, 2.0, 0.03]), scene=sc, time_limit=3.0))
        assert not out.success and "did not reach" in out.reason


def test_table_counts():
    from extretarget.primitives.evaluate import TrialRecord
    recs = [TrialRecord("pivot", "oat", k, k != 1, None, 0, 0, 0, 0) for k in range(3)]
    assert "2/3" in table(recs)
