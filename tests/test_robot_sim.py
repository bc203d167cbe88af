"""The stand-in robot cell (`extretarget robot-sim`): franky-sim's MuJoCo server holding the scene.

Needs the [franka] extra (franky-sim, franky, pyzmq); skipped without it. About 40 s on 2 loaded cores."""

import socket
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("franky_sim")
pytest.importorskip("franky")
pytest.importorskip("zmq")

from extretarget.backends.pose_stream import ZmqPoseSource  # noqa: E402
from extretarget.formats import load_scene  # noqa: E402
from extretarget.formats.robot_config import load_robot_config  # noqa: E402
from extretarget.robot_sim import CellOptions, RobotCell, RobotSimProcess  # noqa: E402

PIVOT_SCENE = "grasping_pivot_test.yaml"


def _receive(src, cell, ticks):
    """Tick the in-process cell; the samples captured in these ticks that the subscriber got, each
    with the true pose at its capture and the wall time it arrived."""
    got, truth = [], {}
    for _ in range(ticks):
        before = cell.feed.last
        cell.tick()
        if cell.feed.last is not before:                  # a frame was captured in this tick
            truth[cell.feed.last.t] = cell.object_pose()
        s = src.latest()
        if s is not None and s.t in truth and (not got or s.t != got[-1][0].t):
            got.append((s, truth[s.t], time.time()))
    return got


def test_scene_frictions_follow_pybullets_products(root):
    """MuJoCo takes the MAX of two geoms' frictions: each partner of the object carries PyBullet's product."""
    scene = load_scene(root / "scenes" / "storage_test.yaml")
    with RobotCell(scene) as cell:
        m = cell.sim.model
        import mujoco
        mu = {n: m.geom_friction[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n), 0]
              for n in ("ground", "wall", "obstacle0", "object")}
        pad = m.geom_friction[cell.robot.wrench.is_hand & (m.geom_contype > 0), 0]
    o = scene.object.friction
    assert mu["object"] == pytest.approx(0.01)
    assert mu["ground"] == pytest.approx(scene.ground.friction * o)
    assert mu["wall"] == pytest.approx(scene.wall.friction * o)
    assert mu["obstacle0"] == pytest.approx(scene.obstacles[0].friction * o)
    assert pad.size > 0 and np.allclose(pad, 1.0 * o)


def test_the_cell_compensates_gravity_and_friction_as_a_franka_does(root):
    """libfranka's torques are "without gravity and friction": at rest the torque applied for a zero
    command is MuJoCo's own gravity torque, and no joint friction is left (a Franka's torque
    controllers cancel it): 0.3 Nm turns joint 1, which MuJoCo's 1.1 Nm frictionloss would hold.
    Stepped by hand, no client, not real time."""
    import mujoco

    scene = load_scene(root / "scenes" / PIVOT_SCENE)
    with RobotCell(scene) as cell:
        robot, m, d = cell.robot, cell.sim.model, cell.sim.data
        dofs, qadr = robot._dof_addrs, robot._qpos_addrs
        robot.torque_control(np.zeros(7))
        frictionloss = m.dof_frictionloss[dofs].copy()
        bias = np.zeros(m.nv)
        mujoco.mj_rne(m, d, 0, bias)
        applied = d.qfrc_applied[dofs].copy()
        q0 = d.qpos[qadr].copy()
        for _ in range(200):
            robot.torque_control(np.r_[0.3, np.zeros(6)])
            cell.sim.step()
        turned = d.qpos[qadr[0]] - q0[0]
    assert np.all(frictionloss == 0.0)
    assert np.allclose(applied, bias[dofs], atol=0.15)   # the URDF's hand (0.73 kg) vs the MJCF's 0.76
    assert turned > 0.002                                # 0.3 Nm / ~1.3 kg m^2 for 0.2 s: ~5 mrad


def test_pose_stream_is_mujocos_state_with_the_noise_and_latency_asked(root):
    scene = load_scene(root / "scenes" / PIVOT_SCENE)
    with RobotCell(scene, CellOptions(latency=0.0)) as cell:
        with ZmqPoseSource(cell.publisher.endpoint, scene.object.name) as src:
            _receive(src, cell, 150)                        # the subscriber joins
            dof = cell.sim.model.jnt_dofadr[cell.object_joint]
            cell.sim.data.qvel[dof: dof + 6] = [-0.4, 0.0, 0.0, 0.0, 0.0, 0.0]   # slide it
            got = _receive(src, cell, 300)
    assert len(got) >= 5
    assert got[-1][1].translation[0] - got[0][1].translation[0] < -0.01   # poses of a moving state
    for s, X, _ in got:
        assert np.allclose(s.X.translation, X.translation, atol=1e-9)
        assert np.allclose(s.X.rotation, X.rotation, atol=1e-9)

    opts = CellOptions(pose_noise=(0.005, 2.0), latency=0.05, seed=3)
    with RobotCell(scene, opts) as cell:
        with ZmqPoseSource(cell.publisher.endpoint, scene.object.name) as src:
            got = _receive(src, cell, 2500)[3:]
    err = np.array([s.X.translation - X.translation for s, X, _ in got])
    age = np.array([t_rx - s.t for s, _, t_rx in got])
    assert len(got) > 30
    assert 0.003 < err.std() < 0.008                       # 5 mm per axis
    assert age.min() >= 0.05                               # published no earlier than the latency


def test_robot_sim_connectable_wrench_on_wall_and_truth_on_sigint(root, tmp_path):
    """One cell as a subprocess: franky connects as soon as robot.yaml exists; the hand pressed on
    the wall reads the wall's push back in O_F_ext_hat_K; SIGINT writes TRUTH.json."""
    import franky

    with RobotSimProcess(root / "scenes" / PIVOT_SCENE, tmp_path / "cell") as cell:
        cfg = load_robot_config(cell.config_path)
        assert cfg.model == "fr3" and cfg.realtime == "ignore"
        robot = franky.Robot(cfg.fci_host, realtime_config=franky.RealtimeConfig.Ignore)
        # A second cell cannot take the same robot address: it fails and writes no robot.yaml.
        clash = tmp_path / "clash"
        r = subprocess.run([sys.executable, "-m", "extretarget", "robot-sim", str(root / "scenes" / PIVOT_SCENE),
                            "--hostname", cfg.fci_host, "--robot-config", str(clash / "robot.yaml"),
                            "--truth", str(clash / "truth.json")], capture_output=True, text=True, timeout=120)
        assert r.returncode == 1 and "could not start" in r.stderr and not (clash / "robot.yaml").exists()

        T = np.asarray(robot.state.O_T_EE.matrix)
        quat = franky.Affine(T).quaternion
        free = np.asarray(robot.state.O_F_ext_hat_K)
        path = [T[:3, 3], np.array([0.68, -0.25, 0.2]), np.array([0.68, -0.25, 0.05]), np.array([0.79, -0.25, 0.05])]
        F = []
        with franky.CartesianImpedanceTracker(robot, translational_stiffness=800.0, rotational_stiffness=60.0,
                                              period=1 / 60) as tracker:
            for a, b in zip(path[:-1], path[1:]):
                n = int(np.linalg.norm(b - a) / 0.15 * 60) + 1
                for k in range(1, n + 1):
                    tracker.tick()
                    tracker.set_target(franky.Affine(a + (b - a) * k / n, quat))
            for _ in range(60):
                tracker.tick()
                F.append(np.asarray(robot.state.O_F_ext_hat_K))
        with ZmqPoseSource(cfg.pose_source.address, cfg.pose_source.object) as src:
            t_end = time.time() + 5
            while src.latest() is None and time.time() < t_end:
                time.sleep(0.02)
            last = src.latest()
        truth = cell.stop()
    assert np.allclose(free, 0.0, atol=0.5)                # nothing touches the hand at home
    F = np.array(F[30:])                                   # pressed, settled
    assert F[:, 0].mean() < -5.0                           # the wall (normal -x) pushes the hand back
    assert np.abs(F[:, 0]).mean() > 2 * np.abs(F[:, 1]).mean()
    # TRUTH.json: the untouched object judged on its true pose, the stream saw the same pose.
    assert truth is not None and set(truth) >= {"success", "final_pose", "reason"}
    assert truth["success"] is False and "lifted" in truth["reason"]
    scene = load_scene(root / "scenes" / PIVOT_SCENE)
    assert np.allclose(truth["final_pose"]["xyz"], scene.initial_pose.X.translation, atol=2e-3)
    assert np.allclose(truth["final_pose"]["xyz"], last.X.translation, atol=1e-4)


def test_robot_sim_scene_without_goal_needs_the_plan(root, tmp_path):
    r = subprocess.run([sys.executable, "-m", "extretarget", "robot-sim", str(root / "scenes" / "avoidance_test.yaml"),
                        "--robot-config", str(tmp_path / "r.yaml"), "--truth", str(tmp_path / "t.json")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "--plan" in r.stderr and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and not (tmp_path / "r.yaml").exists()


def test_pivot_grasp_by_the_wall_through_execute_backend_franka_against_robot_sim(root, tmp_path):
    """A whole trial (paper Table I, pivot-grasp) as a user runs it: robot-sim in one process,
    `extretarget execute --backend franka --robot robot.yaml` in another; the PyBullet-tuned pivot
    and grasp on franky -> franky-sim's MuJoCo, judged by the cell on the true pose."""
    import json

    demo, scene = root / "demos" / "grasping_pivot.yaml", root / "scenes" / PIVOT_SCENE
    with RobotSimProcess(scene, tmp_path / "cell") as cell:
        r = subprocess.run([sys.executable, "-m", "extretarget", "execute", str(demo), str(scene),
                            "--backend", "franka", "--robot", str(cell.config_path),
                            "-o", str(tmp_path / "trial.json")], capture_output=True, text=True, timeout=900)
    trial, truth = json.loads((tmp_path / "trial.json").read_text()), cell.truth
    assert [s["primitive"] for s in trial["steps"]] == ["pivot", "grasp"], trial["failure_reason"]
    assert r.returncode == 0 and trial["success"], trial["failure_reason"]
    assert truth["success"], truth["reason"]                 # lifted >= 5 cm on MuJoCo's true pose
    assert truth["final_pose"]["xyz"][2] > 0.1


def test_truth_records_the_objects_peak_speed_and_what_touched_it(root):
    """A flung object shows in TRUTH.json: its peak speed, when and where, and its contacts then."""
    scene = load_scene(root / "scenes" / PIVOT_SCENE)
    with RobotCell(scene) as cell:
        for _ in range(50):
            cell.tick()
        assert cell.launch.peak["speed"] < 0.05                # at rest on the ground
        dof = cell.sim.model.jnt_dofadr[cell.object_joint]
        cell.sim.data.qvel[dof: dof + 6] = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]   # thrown at the wall
        for _ in range(400):
            cell.tick()
        peak = cell.launch.peak
    assert peak["speed"] > 1.0
    assert 0.05 <= peak["sim_time"] <= 0.06
    assert any(c["body"] == "world" for c in peak["contacts"])   # on the ground as it was thrown


def test_a_torque_command_missing_for_longer_than_libfranka_allows_brakes_the_arm(root):
    """franky-sim reapplies the last torque while the client sends none; past COMMAND_GAP ticks (a
    reflex on the robot) the cell brakes the arm instead, and counts the gap."""
    from extretarget.robot_sim import COMMAND_GAP, GAP_DAMPING

    scene = load_scene(root / "scenes" / PIVOT_SCENE)
    with RobotCell(scene) as cell:
        cell.tick()
        robot, d = cell.robot, cell.sim.data
        arm = robot._dof_addrs
        stale = np.array([2.0, -1.0, 1.0, 1.5, 0.5, 0.3, 0.2])   # Nm, the last command received
        robot.torque_control(stale, has_new_command=True)
        applied = []
        for _ in range(COMMAND_GAP + 5):
            robot.torque_control(stale, has_new_command=False)     # nothing new from the client
            applied.append((d.qfrc_applied[arm].copy(), np.asarray(robot._get_state().dq)))
        gaps = robot.gaps
        robot.torque_control(stale, has_new_command=True)          # commands again
        resumed = d.qfrc_applied[arm].copy()
    # qfrc_applied = the torque + gravity compensation (the arm does not move between these calls)
    reapplied = applied[COMMAND_GAP - 1][0]
    braked, dq = applied[COMMAND_GAP + 1]
    assert np.allclose(reapplied, applied[0][0])                     # up to the limit: the stale torque
    assert not np.allclose(braked - reapplied, 0.0)
    assert np.allclose(braked - (reapplied - stale), -GAP_DAMPING * dq, atol=1e-6)   # then damping only
    assert gaps == 1 and np.allclose(resumed, applied[0][0], atol=1e-6)
