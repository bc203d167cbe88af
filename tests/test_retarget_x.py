"""σ^x requirements (ground, wall, clearance), remap_x on yawed walls, retarget_x and the plan."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

from conftest import DEMOS, PAIRS, SCENES
from extretarget import geometry
from extretarget.contacts.clearance import Clearance
from extretarget.contacts.ground import Ground
from extretarget.contacts.wall import Wall
from extretarget.formats import Scene, load_demo, load_scene
from extretarget.retarget.object_ik import ObjectIK
from extretarget.retarget.plan import Infeasible, build_plan
from extretarget.retarget.remap import remap_x


def scene(wall_x=0.75, yaw_deg=0.0, obstacles=(), obj="cracker"):
    return Scene.model_validate({
        "name": "t", "wall": {"x": wall_x, "yaw_deg": yaw_deg}, "obstacles": list(obstacles), "object": obj,
        "initial_pose": {"xyz": [0.45, 0.0, 0.03], "rpy_deg": [0, 0, 90]}})


def flat(x, y, yaw_deg, z=0.03):
    return pin.SE3(Rotation.from_euler("z", yaw_deg, degrees=True).as_matrix(), np.array([x, y, z]))


# ------------------------------------------------------------------------------------ ground
def test_ground_satisfied_and_violated():
    s = scene()
    g = Ground(s.object.corners_O)
    assert max(g.report(flat(0.4, 0.1, 33)).values()) < 1e-9
    assert g.report(flat(0.4, 0.1, 33, z=0.035))["ground_mm"] == pytest.approx(5.0)
    tilted = pin.SE3(Rotation.from_euler("xz", [3, 20], degrees=True).as_matrix(), np.array([0.4, 0, 0.03]))
    assert g.report(tilted)["ground_deg"] == pytest.approx(3.0, abs=1e-6)
    # standing on a side face is resting too
    standing = pin.SE3(Rotation.from_euler("y", 90, degrees=True).as_matrix(), np.array([0.4, 0, 0.079]))
    assert max(g.report(standing).values()) < 1e-9


# ------------------------------------------------------------------------------------ wall
@pytest.mark.parametrize("yaw_deg", [0.0, -8.5, 20.0])
def test_wall_satisfied_when_flush_and_violated_otherwise(yaw_deg):
    s = scene(wall_x=0.77, yaw_deg=yaw_deg)
    corners = s.object.corners_O
    n, t = s.wall.normal_W, s.wall.tangent_W
    # object yawed with the wall, long side along the normal, wall-side face on the face plane
    R = Rotation.from_euler("z", 90 + yaw_deg, degrees=True).as_matrix()
    p = s.wall.p_WF + 0.105 * n + 0.05 * t + np.array([0, 0, 0.03])
    X = pin.SE3(R, p)
    w = Wall(s.wall, corners, X)
    rep = w.report(X)
    assert rep["wall_mm"] < 1e-9 and rep["wall_deg"] < 1e-6 and rep["wall_penetration_mm"] < 1e-9
    assert np.all(w.ineq(X) >= -1e-12) and np.allclose(w.eq(X), 0)
    away = pin.SE3(R, p + 0.01 * n)
    assert w.report(away)["wall_mm"] == pytest.approx(10.0)
    into = pin.SE3(R, p - 0.004 * n)
    assert w.report(into)["wall_penetration_mm"] == pytest.approx(4.0)
    turned = pin.SE3(pin.utils.rotate("z", math.radians(5)) @ R, p)
    assert w.report(turned)["wall_deg"] == pytest.approx(5.0, abs=0.01)
    beyond = pin.SE3(R, p + 0.6 * t)
    assert w.report(beyond)["wall_overhang_mm"] > 100


def test_clearance_against_obstacle_and_wall():
    s = scene(obstacles=[{"size": [0.2, 0.2, 0.1], "xy": [0.4, 0.3]}])
    c = Clearance(s, s.object)
    assert c.report(flat(0.4, 0.0, 90))["penetration_mm"] == 0.0
    # long side 0.21 along y when yaw 0 ... cracker extents x 0.158, y 0.21: at yaw 0 the y half is 0.105
    assert c.report(flat(0.4, 0.3 - 0.1 - 0.105 + 0.01, 0))["penetration_mm"] == pytest.approx(10.0, abs=1e-6)
    assert c.report(flat(0.75 - 0.105 + 0.02, -0.2, 90))["penetration_mm"] == pytest.approx(20.0, abs=1e-6)


# ------------------------------------------------------------------------------------ remap_x
def test_remap_same_scene_reproduces_demo():
    d = load_demo(DEMOS / "grasping.yaml")
    # the recorded demo starts where its scene puts the object, up to the recorder's settling
    same = d.scene_model.model_copy(update={"initial_pose": d.switch_poses()[0]})
    xs = remap_x(d, same)
    for X, P in zip(xs, d.switch_poses()):
        assert np.allclose(X.translation, P.xyz, atol=1e-12)
        assert geometry.rotation_angle(X.rotation, P.X.rotation) < 1e-9


@pytest.mark.parametrize("yaw_deg", [-20.0, -8.5, 10.0, 20.0])
def test_remap_turns_the_motion_with_a_yawed_wall(yaw_deg):
    """A push that was straight toward the demo wall is straight toward the test wall."""
    d = load_demo(DEMOS / "grasping.yaml")
    demo_scene = d.scene_model
    test = demo_scene.model_copy(update={"wall": demo_scene.wall.model_copy(update={"yaw_deg": yaw_deg})})
    xs = remap_x(d, test)
    demo_poses = [p.X for p in d.switch_poses()]
    for i in range(len(xs) - 1):
        dp_demo = demo_poses[i + 1].translation - demo_poses[i].translation
        dp_test = xs[i + 1].translation - xs[i].translation
        # same displacement expressed in each scene's wall frame
        Rd, Rt = geometry.yaw_rotation(0.0), geometry.yaw_rotation(math.radians(yaw_deg))
        assert np.allclose(Rt.T @ dp_test, Rd.T @ dp_demo, atol=1e-12)
        dR_demo = demo_poses[i + 1].rotation @ demo_poses[i].rotation.T
        dR_test = xs[i + 1].rotation @ xs[i].rotation.T
        assert np.allclose(Rt.T @ dR_test @ Rt, dR_demo, atol=1e-12)


# ------------------------------------------------------------------------------------ retarget_x
@pytest.mark.parametrize("yaw_deg", [-20.0, -8.5, 0.0, 15.0])
def test_retarget_x_on_wall_is_the_closest_flush_pose(yaw_deg):
    s = scene(wall_x=0.78, yaw_deg=yaw_deg)
    ik = ObjectIK(s)
    guess = flat(0.62, 0.05, 90 + yaw_deg + 12, z=0.05)          # off the wall, turned, floating
    r = ik.solve(["ground", "wall"], guess)
    assert r.success, r.residuals
    assert max(v for k, v in r.residuals.items() if k.endswith("_mm")) < 1.0
    assert max(v for k, v in r.residuals.items() if k.endswith("_deg")) < 1.0
    # optimality: sliding along the wall (the only freedom left) does not get closer to the guess
    t = s.wall.tangent_W
    d0 = np.linalg.norm(r.X_WO.translation[:2] - guess.translation[:2])
    for dt in (-0.01, 0.01):
        assert np.linalg.norm(r.X_WO.translation[:2] + dt * t[:2] - guess.translation[:2]) >= d0 - 1e-9


def test_retarget_x_avoids_obstacle_at_the_wall():
    obstacle = {"size": [0.15, 0.1, 0.12], "xy": [0.70, 0.12]}
    s = scene(wall_x=0.78, obstacles=[obstacle])
    ik = ObjectIK(s)
    r = ik.solve(["ground", "wall"], flat(0.62, 0.05, 90))
    assert r.success, r.residuals
    assert r.residuals["penetration_mm"] <= 1.0 and r.residuals["wall_mm"] <= 1.0
    assert r.X_WO.translation[1] < 0.12 - 0.05 - 0.079 + 1e-3       # slid along the wall, clear of it


def test_retarget_x_reports_unmeetable_wall():
    s = scene().model_copy(update={"wall": None})
    r = ObjectIK(s).solve(["ground", "wall"], flat(0.6, 0.0, 90))
    assert not r.success and r.failed == "wall"


# ------------------------------------------------------------------------------------ plans
@pytest.mark.parametrize("demo_name,scene_name", PAIRS)
def test_every_shipped_pair_retargets_within_tolerance(demo_name, scene_name):
    d = load_demo(DEMOS / f"{demo_name}.yaml")
    s = load_scene(SCENES / f"{scene_name}.yaml")
    plan = build_plan(d, s)
    assert [st.primitive for st in plan.steps] == d.primitives
    for st in plan.steps:
        for k, v in st.residuals.items():
            assert v <= (1.0 if k.endswith("_mm") else 1.0), (st.primitive, k, v)
        if st.contacts.robot_object != "none":
            assert st.robot_q is not None and len(st.robot_q) == 8
    # each step starts where the previous one is asked to end
    for a, b in zip(plan.steps[:-1], plan.steps[1:]):
        assert a.goal.xyz == b.start.xyz


def test_ablation_goals_are_the_remapped_guesses():
    d = load_demo(DEMOS / "grasping.yaml")
    s = load_scene(SCENES / "grasping_test.yaml")
    plan = build_plan(d, s, retarget_x=False)
    xs = remap_x(d, s)
    assert np.allclose(plan.steps[0].goal.xyz, xs[1].translation)
    # the remapped push goal is not flush with the yawed test wall (here it overlaps it), so the
    # pivot's contact requirement does not hold: the paper's Fig. 7a
    assert abs(s.wall_clearance(plan.steps[0].goal.X)) > 0.005


def test_infeasible_step_names_primitive_and_requirement():
    d = load_demo(DEMOS / "grasping.yaml")
    s = load_scene(SCENES / "grasping_test.yaml").model_copy(update={"wall": None})
    with pytest.raises(Infeasible) as err:
        build_plan(d, s)
    assert err.value.primitive == "pivot" and err.value.requirement == "wall"
    assert "pivot" in str(err.value) and "'wall'" in str(err.value)


def test_retarget_cli_writes_plan_and_exits_3_when_infeasible(tmp_path):
    from typer.testing import CliRunner

    from extretarget.cli import app
    from extretarget.formats import load_plan
    runner = CliRunner()
    out = tmp_path / "plan.yaml"
    res = runner.invoke(app, ["retarget", str(DEMOS / "grasping.yaml"), str(SCENES / "grasping_test.yaml"), "-o", str(out)])
    assert res.exit_code == 0, res.output
    assert [s.primitive for s in load_plan(out).steps] == ["push", "pivot", "grasp"]
    far = tmp_path / "far.yaml"
    # the wall far out of the Panda's reach: the pivot's antipodal contact cannot be reached
    far.write_text((SCENES / "grasping_test.yaml").read_text().replace("x: 0.775", "x: 1.6"))
    out2 = tmp_path / "plan2.yaml"
    res = runner.invoke(app, ["retarget", str(DEMOS / "grasping.yaml"), str(far), "-o", str(out2)])
    assert res.exit_code == 3, res.output
    assert "Traceback" not in res.output and "pivot" in res.output and not out2.exists()


def test_shipped_plans_pass_the_independent_check():
    """Every shipped pair's plan, checked by code that shares nothing with the solvers: box-corner
    geometry for the goals, the URDF joint limits and PyBullet's collision detection."""
    from extretarget.evaluate.retarget import PyBulletChecker, check_plan
    checker = PyBulletChecker()
    for demo_name, scene_name in PAIRS:
        s = load_scene(SCENES / f"{scene_name}.yaml")
        checker.set_scene(s)
        plan = build_plan(load_demo(DEMOS / f"{demo_name}.yaml"), s)
        assert check_plan(plan, s, checker) == [], demo_name


def test_independent_check_catches_penetration():
    from extretarget.evaluate.retarget import PyBulletChecker, check_plan
    s = load_scene(SCENES / "grasping_test.yaml")
    plan = build_plan(load_demo(DEMOS / "grasping.yaml"), s)
    checker = PyBulletChecker()
    checker.set_scene(s)
    step = plan.steps[1]
    q = list(step.robot_q)
    q[1] += 0.6                                   # shoulder forward: the hand dives into the ground
    bad = plan.model_copy(update={"steps": [plan.steps[0], step.model_copy(update={"robot_q": q}), plan.steps[2]]})
    assert any("penetration" in b for b in check_plan(bad, s, checker))


def test_moved_start_rests_and_keeps_a_wall_flush_start_flush():
    s = load_scene(SCENES / "grasping_pivot_test.yaml")
    assert abs(s.wall_clearance(s.initial_pose.X)) < 1e-9
    m = s.with_moved_start([0.03, -0.02], math.radians(7))
    X = m.initial_pose.X
    assert abs(m.wall_clearance(X)) < 1e-9                       # still flush
    assert geometry.rotation_angle(X.rotation, s.initial_pose.X.rotation) == pytest.approx(math.radians(7))
    assert np.min(geometry.transform_points(X, m.object.corners_O)[:, 2]) == pytest.approx(0.0, abs=1e-12)
    free = load_scene(SCENES / "grasping_test.yaml").with_moved_start([0.03, -0.02], 0.0)
    assert free.initial_pose.xyz[:2] == pytest.approx([0.48, -0.12])
