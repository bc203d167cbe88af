"""`execute --backend franka`: robot.yaml errors are one line (file:line: field: message), exit 2,
before anything connects; the safety limits' arithmetic (no robot needed)."""

import numpy as np
import pinocchio as pin
import pytest
from typer.testing import CliRunner

from extretarget.backends.safety import SafetyLimits, SafetyStop
from extretarget.robot import ArmKinematics
from extretarget.cli import app
from extretarget.formats.robot_config import Safety

DEMO, SCENE = "demos/grasping_pivot.yaml", "scenes/grasping_pivot_test.yaml"

BAD = {
    "no_host.yaml": ("model: fr3\nrealtime: ignore\n", ":1: fci_host: Field required"),
    "model.yaml": ("model: ur5\nfci_host: 127.0.0.1\n", ":1: model: Input should be 'fr3' or 'panda'"),
    "address.yaml": ("fci_host: 127.0.0.1\npose_source:\n  address: 127.0.0.1:5557\n",
                     ":3: pose_source: address must be a ZeroMQ endpoint"),
    "fence.yaml": ("fci_host: 127.0.0.1\nsafety:\n  workspace: {min: [0.9, -0.6, 0.0], max: [0.15, 0.6, 0.6]}\n",
                   ":3: safety.workspace: workspace.min must be below workspace.max"),
    "thresholds.yaml": ("fci_host: 127.0.0.1\ncollision:\n  torque_thresholds: [20, 20, 18]\n",
                        ":3: collision.torque_thresholds: List should have at least 7 items"),
    "unknown.yaml": ("fci_host: 127.0.0.1\nrelative_dynamics_factor: 0.1\nmax_speed: 2\n", ":3: max_speed: unknown key"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_malformed_robot_yaml_is_one_line_and_exit_2(tmp_path, name):
    text, expected = BAD[name]
    path = tmp_path / name
    path.write_text(text)
    out = tmp_path / "trial.json"
    res = CliRunner().invoke(app, ["execute", DEMO, SCENE, "--backend", "franka", "--robot", str(path), "-o", str(out)])
    lines = res.output.strip().splitlines()
    assert res.exit_code == 2, res.output
    assert len(lines) == 1 and lines[0].startswith(f"error: {path}{expected.split(':')[0]}"), res.output
    assert expected in lines[0].replace(str(path), "") and "Traceback" not in res.output
    assert not out.exists()


def test_robot_options_need_the_franka_backend_and_a_robot_yaml():
    res = CliRunner().invoke(app, ["execute", DEMO, SCENE, "--dry-run"])
    assert res.exit_code == 2 and "need --backend franka" in res.output
    res = CliRunner().invoke(app, ["execute", DEMO, SCENE, "--backend", "franka"])
    assert res.exit_code == 2 and "needs --robot robot.yaml" in res.output


def test_limits_fence_margins_and_speed():
    lim = SafetyLimits(Safety(), np.full(7, -2.0), np.full(7, 2.0), ArmKinematics("panda"))
    lim.check_tcp([0.5, 0.0, 0.2])
    with pytest.raises(SafetyStop, match="5.0 cm outside"):
        lim.check_tcp([0.95, 0.0, 0.2])                    # workspace max x 0.9
    lim.check_joints(np.full(7, 1.94))
    with pytest.raises(SafetyStop, match="joint 3 = 1.960"):
        lim.check_joints([0, 0, 1.96, 0, 0, 0, 0])         # margin 0.05
    X0 = pin.SE3(np.eye(3), np.zeros(3))
    X, slowed = lim.limit_pose(X0, pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.0])), 1 / 60)
    assert slowed and np.isclose(X.translation[0], 0.25 / 60)
    X, slowed = lim.limit_pose(X0, pin.SE3(np.eye(3), np.array([0.001, 0.0, 0.0])), 1 / 60)
    assert not slowed and X.translation[0] == 0.001


@pytest.mark.parametrize("model", ["panda", "fr3"])
def test_joint_targets_are_fenced_with_the_robots_own_kinematics(model):
    if model == "fr3":
        pytest.importorskip("franky_sim", reason="the FR3 description ships with franky-sim ('.[franka]')")
    from extretarget.robot import robot_model

    kin = ArmKinematics(model)
    assert kin.robot is robot_model(model)
    lim = SafetyLimits(Safety(), kin.robot.lower[:7], kin.robot.upper[:7], kin)
    home = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    lim.check_joint_target(home)                                  # TCP at x 0.31 m: inside
    stretched = home.copy()
    stretched[1], stretched[3] = 1.7, -0.5                         # reaching down below the ground
    p = kin.tcp_pose(stretched).translation
    assert p[0] > 0.9 or p[2] < 0.0
    with pytest.raises(SafetyStop, match="fence: TCP of the joint target"):
        lim.check_joint_target(stretched)
    # the TCP twist is the model's Jacobian times dq: a finite difference of its FK
    dq = np.linspace(0.1, -0.1, 7)
    dt = 1e-6
    v = (kin.tcp_pose(home + dt * dq).translation - kin.tcp_pose(home).translation) / dt
    assert np.allclose(kin.tcp_twist(home, dq)[:3], v, atol=1e-5)
    assert lim.limit_joint_step(home, home + 0.01 * dq, 1 / 60) == 1.0
    assert lim.limit_joint_step(home, stretched, 1 / 60) < 0.1


def test_a_robot_that_cannot_be_reached_still_writes_the_trial_json_with_the_reason(tmp_path):
    """libfranka's NetworkException (nothing listens at fci_host) is an aborted trial, not a crash."""
    pytest.importorskip("franky")
    pytest.importorskip("zmq")
    import json

    robot = tmp_path / "robot.yaml"
    robot.write_text("fci_host: 127.0.0.77\nrealtime: ignore\n"
                     "pose_source: {address: 'tcp://127.0.0.1:5999', max_age: 0.5}\n")
    out = tmp_path / "trial.json"
    res = CliRunner().invoke(app, ["execute", DEMO, SCENE, "--backend", "franka", "--robot", str(robot), "-o", str(out)])
    assert res.exit_code == 1, res.output
    trial = json.loads(out.read_text())
    assert trial["aborted"] and not trial["success"]
    assert trial["failure_reason"].startswith("aborted: NetworkException: libfranka: Connection to FCI refused")


def test_a_plan_made_for_another_arm_is_refused_before_anything_connects(tmp_path):
    """A saved Panda plan on an FR3: its configurations are the Panda's IK (one line, exit 2)."""
    pytest.importorskip("franky")
    pytest.importorskip("zmq")
    plan = tmp_path / "plan.yaml"
    res = CliRunner().invoke(app, ["retarget", DEMO, SCENE, "-o", str(plan)])
    assert res.exit_code == 0 and "robot_model: panda" in plan.read_text(), res.output
    robot = tmp_path / "robot.yaml"
    robot.write_text("model: fr3\nfci_host: 127.0.0.77\nrealtime: ignore\n")
    out = tmp_path / "trial.json"
    res = CliRunner().invoke(app, ["execute", DEMO, SCENE, "--backend", "franka", "--robot", str(robot),
                                   "--plan", str(plan), "-o", str(out)])
    lines = res.output.strip().splitlines()
    line = next(i + 1 for i, t in enumerate(plan.read_text().splitlines()) if t.startswith("robot_model:"))
    assert res.exit_code == 2 and len(lines) == 1, res.output
    assert lines[0] == (f"error: {plan}:{line}: robot_model: the plan was made for the panda, the robot is the "
                        "fr3 (robot.yaml model): plan for it"), res.output
    assert not out.exists()
