"""The franka backend against a real libfranka-protocol server (franky-sim's MuJoCo FR3, started in a
subprocess) and a local pose publisher: watchdog, fence, speed limit, dry run, abort.

Skipped (with the reason) when franky / franky-sim / pyzmq are not installed; the README's test
command installs them (`pip install -e ".[test,ray,franka]"`). franky-sim runs below real time on
a loaded machine; the backend paces by the robot's clock, the watchdog by the wall clock.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

for _mod in ("franky", "franky_sim", "zmq", "mujoco"):
    pytest.importorskip(_mod, reason=f"{_mod} not installed (pip install -e '.[franka]')")

from extretarget.backends.franka import FrankaBackend  # noqa: E402
from extretarget.backends.pose_stream import PosePublisher, PoseSample  # noqa: E402
from extretarget.backends.safety import SafetyStop  # noqa: E402
from extretarget.formats import load_scene  # noqa: E402
from extretarget.formats.robot_config import RobotConfig  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DEMO, SCENE = ROOT / "demos/grasping_pivot.yaml", ROOT / "scenes/grasping_pivot_test.yaml"
#: franky-sim's own start configuration (not the scene's home: the trial moves the arm there).
SIM_START_Q = [0.6, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785]

_SERVER = """
import json, os, sys
os.nice(10)   # the CPU hog of the cell yields to the pose publisher and the control loop
from franky_sim import SimulationServer
from extretarget.robot_sim import cell_simulator, compensate_joint_friction
# robot-sim's FR3 without a scene: joint friction compensated as on a robot (robot_sim docstring)
with cell_simulator()() as sim:
    robot = sim.add_robot(initial_q=json.loads(sys.argv[1]), initial_hand_width=0.08)
    with SimulationServer(sim) as server:
        compensate_joint_friction(robot)
        server.run_async()
        print(server.robot_servers[0].hostname, flush=True)
        sys.stdin.read()          # until the test closes the pipe
"""


@pytest.fixture
def sim_server():
    """A fresh franky-sim server (its own loopback address: the first free 127.x.y.z): (host, process)."""
    proc = subprocess.Popen([sys.executable, "-c", _SERVER, json.dumps(SIM_START_Q)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)
    host = proc.stdout.readline().strip()
    if not host:
        proc.kill()
        pytest.fail("franky-sim server did not start")
    yield host, proc
    if proc.poll() is None:
        proc.stdin.close()
        try:
            proc.wait(5)
        except subprocess.TimeoutExpired:
            proc.kill()


@pytest.fixture
def sim_host(sim_server):
    return sim_server[0]


_PUBLISHER = """
import sys, time, json
import numpy as np, pinocchio as pin
from extretarget.backends.pose_stream import PosePublisher, PoseSample
address, name, xyz, quat, hz = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), json.loads(sys.argv[4]), float(sys.argv[5])
X = pin.XYZQUATToSE3(np.r_[xyz, quat])
import threading
stop, unseen = threading.Event(), threading.Event()

def commands():
    for line in sys.stdin:
        (unseen if line.strip() == "unseen" else stop).set()
        if stop.is_set():
            return

threading.Thread(target=commands, daemon=True).start()
with PosePublisher(address) as pub:
    t = None
    while not stop.is_set():
        t = time.time()
        pub.publish(PoseSample(t, name, None if unseen.is_set() else X))
        time.sleep(1.0 / hz)
    print(repr(t), flush=True)
"""


class Publisher:
    """The object's pose at `hz` from its own process (as a tracker would run), until `stop()`,
    which returns the capture time of the last pose sent (wall clock, as a tracker stamps it)."""

    def __init__(self, address: str, name: str, X: pin.SE3, hz: float = 100.0):
        xyzquat = pin.SE3ToXYZQUAT(X)
        self.proc = subprocess.Popen([sys.executable, "-c", _PUBLISHER, address, name,
                                      json.dumps(xyzquat[:3].tolist()), json.dumps(xyzquat[3:].tolist()), str(hz)],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.last_t = None

    def stop(self) -> float:
        if self.last_t is None:
            self.proc.stdin.write("stop\n")
            self.proc.stdin.flush()
            self.last_t = float(self.proc.stdout.readline())
        return self.last_t

    def unseen(self):
        """From now on the tracker reports the object as not seen (`seen: false`)."""
        self.proc.stdin.write("unseen\n")
        self.proc.stdin.flush()

    def close(self):
        if self.proc.poll() is None:
            self.stop()
        self.proc.wait(10)


_PORTS = iter(range(55811, 55899))


@pytest.fixture
def cell(sim_host):
    """(config, scene, publisher): a robot.yaml for the server and a pose stream of the scene object.
    max_age and max_gap 2 s: with ~5 jobs on 2 cores (load 9) the publisher process is at times not
    scheduled for 0.1-0.4 s (measured gaps: 115, 167, 424 ms), which would stop tests not about the
    watchdog."""
    scene = load_scene(SCENE)
    address = f"tcp://127.0.0.1:{next(_PORTS)}"
    pub = Publisher(address, scene.object.name, scene.initial_pose.X)
    cfg = RobotConfig(fci_host=sim_host, realtime="ignore",
                      pose_source={"address": address, "max_age": 2.0, "max_gap": 2.0})
    yield cfg, scene, pub
    pub.close()


@pytest.fixture
def spy(monkeypatch):
    """Every target that reaches franky's trackers, and every tracker made."""
    import franky

    sent = {"cartesian": [], "joint": [], "trackers": 0}
    for cls, kind in ((franky.CartesianImpedanceTracker, "cartesian"), (franky.JointImpedanceTracker, "joint")):
        orig_set, orig_init = cls.set_target, cls.__init__

        def set_target(self, target, *a, _orig=orig_set, _kind=kind, **kw):
            sent[_kind].append(np.array(target.translation if _kind == "cartesian" else target, dtype=float))
            return _orig(self, target, *a, **kw)

        def init(self, *a, _orig=orig_init, **kw):
            sent["trackers"] += 1
            return _orig(self, *a, **kw)

        monkeypatch.setattr(cls, "set_target", set_target)
        monkeypatch.setattr(cls, "__init__", init)
    return sent


def _move(backend, X0: pin.SE3, v: float, seconds: float, on_tick=None):
    """The TCP setpoint along y at v m/s for `seconds` of robot time."""
    t0 = backend.time()
    while backend.time() - t0 < seconds:
        t = backend.time() - t0
        backend.command_cartesian(pin.SE3(X0.rotation, X0.translation + [0.0, v * t, 0.0]))
        backend.step()
        if on_tick is not None:
            on_tick(t)


def _with_pose_limits(cfg: RobotConfig, limit: float) -> RobotConfig:
    """Both pose-age limits (by capture stamp and by arrival) at `limit` s."""
    return cfg.model_copy(update={"pose_source": cfg.pose_source.model_copy(
        update={"max_age": limit, "max_gap": limit})})


def test_watchdog_stops_the_moving_robot_soon_after_the_last_pose(cell):
    cfg, scene, pub = cell
    with FrankaBackend(cfg, scene) as b:
        X0 = b.robot_state().X_WE
        _move(b, X0, 0.1, 0.8)                       # up to speed
        v_before = float(np.linalg.norm(b.robot_state().v_WE[:3]))
        # The limits under test from here on (a loaded machine starves the publisher at times, so a
        # tight limit from the start would stop the robot before the stream does): 2 frame periods
        # of this 100 Hz stream since the last arrival (one frame may be missed); its capture
        # stamp may be 80 ms old.
        b.max_age, b.max_gap = 0.08, 0.02
        t_last = pub.stop()
        with pytest.raises(SafetyStop, match="pose stream") as e:
            _move(b, b.robot_state().X_WE, 0.1, 2.0)
        rec = b.stop_record
        p_stop = np.asarray(b.robot.state.O_T_EE.translation)
        time.sleep(0.3)
        drift = float(np.linalg.norm(np.asarray(b.robot.state.O_T_EE.translation) - p_stop))
        in_control = b.robot.is_in_control
        last_seen = b._last_seen.t
    times = {k: v for k, v in rec.items() if k.endswith("_s")}
    print(f"\nwatchdog: TCP at {v_before:.3f} m/s; {times}; drift 0.3 s after rest {drift * 1000:.2f} mm")
    assert v_before > 0.05                           # it was moving when the stream stopped
    assert last_seen == t_last                       # timed from the very last pose published
    assert "since its arrival (limit pose_source.max_gap = 20 ms)" in e.value.reason
    # max_gap 0.02 + the ~1 ms polling; the last pose arrives (is drained) only once pub.stop()
    # has returned, ~10 ms after its capture (the publisher's period), as nothing polls meanwhile
    assert rec["last_arrival_to_hold_s"] <= 0.025 and rec["last_pose_to_hold_s"] <= 0.035
    # At rest (the TCP below 5 mm/s for 30 ms) within 100 ms of the last pose's capture: its stamp
    # to the stop on the wall clock, the stop to rest on the robot's clock (the arm's physics;
    # franky-sim runs it at 0.2-0.3x real time here, so the wall-clock figure, also recorded and
    # printed, is 2-4x longer than on a robot).
    assert rec["last_pose_to_rest_s"] is not None
    assert rec["last_pose_to_rest_robot_clock_s"] <= 0.1
    assert not in_control and drift < 0.002


def test_an_object_reported_not_seen_stops_the_robot_too(cell):
    cfg, scene, pub = cell
    cfg = _with_pose_limits(cfg, 0.5)
    with FrankaBackend(cfg, scene) as b:
        X0 = b.robot_state().X_WE
        _move(b, X0, 0.05, 0.3)
        pub.unseen()
        with pytest.raises(SafetyStop, match="pose stream: not seen of 'cracker' for 5"):
            _move(b, b.robot_state().X_WE, 0.05, 2.0)
        assert not b.robot.is_in_control


def test_a_grasp_on_something_sets_the_payload_and_tracking_resumes(cell, monkeypatch):
    cfg, scene, pub = cell
    with FrankaBackend(cfg, scene) as b:
        X0 = b.robot_state().X_WE
        b.command_gripper(0.0, 40.0)                 # closes on nothing: no payload
        _move(b, X0, 0.05, 1.0)
        b._grip_future.wait(5.0)
        b.step()
        assert b.robot.state.m_load == 0.0
        monkeypatch.setattr(type(b.gripper), "width", property(lambda self: 0.05))   # "holding" 5 cm
        b._read_state()
        b._grip_cmd = None
        b.command_gripper(0.0, 40.0)
        b._grip_future.wait(5.0)
        X1 = b.robot_state().X_WE
        _move(b, X1, 0.05, 1.0)                      # the load is set on the way, then tracking resumes
        moved = b.robot_state().X_WE.translation[1] - X1.translation[1]
        m_load = b.robot.state.m_load
    assert np.isclose(m_load, scene.object.mass, atol=1e-3)
    assert moved > 0.03


def test_fence_refuses_a_target_5_cm_outside_before_it_reaches_franky(cell, spy):
    cfg, scene, pub = cell
    x_max = cfg.safety.workspace.max[0]
    with FrankaBackend(cfg, scene) as b:
        X = b.robot_state().X_WE
        b.command_cartesian(X)
        b.step()                                     # a valid target: sent
        assert len(spy["cartesian"]) == 1
        outside = pin.SE3(X.rotation, np.array([x_max + 0.05, X.translation[1], X.translation[2]]))
        with pytest.raises(SafetyStop, match="5.0 cm outside the workspace"):
            b.command_cartesian(outside)
        with pytest.raises(SafetyStop):              # stopped: nothing more is taken
            b.step()
        p = np.asarray(b.robot.state.O_T_EE.translation)
        rec = b.stop_record
    # the record says where the arm and the object were: a refused target is traceable to either
    assert np.allclose(rec["tcp_W"], X.translation, atol=0.01) and len(rec["q"]) == 7
    assert np.allclose(rec["object_W"], scene.initial_pose.X.translation, atol=0.01)
    sent = np.array(spy["cartesian"])
    assert len(sent) == 1 and np.all(sent[:, 0] <= x_max)
    assert p[0] < x_max


def test_joint_targets_inside_the_margins_only(cell, spy):
    cfg, scene, pub = cell
    with FrankaBackend(cfg, scene) as b:
        q = b.robot_state().q
        bad = q.copy()
        bad[0] = b.limits.q_upper[0] - 0.5 * cfg.safety.joint_margin
        with pytest.raises(SafetyStop, match="joint limits: joint target joint 1"):
            b.command_joint(bad)
    assert spy["joint"] == [] and spy["trackers"] == 0
    assert np.allclose(b.limits.q_upper[:2], [2.9007, 1.8361])   # the FR3's, from the robot's own URDF


def test_the_tcp_setpoint_speed_is_limited(cell, spy):
    cfg, scene, pub = cell
    with FrankaBackend(cfg, scene) as b:
        X = b.robot_state().X_WE
        b.command_cartesian(pin.SE3(X.rotation, X.translation + [0.0, 0.10, 0.0]))   # 10 cm at once
        for _ in range(10):
            b.step()
        limited = b.speed_limited_ticks
    steps = np.linalg.norm(np.diff(np.array(spy["cartesian"]), axis=0), axis=1)
    assert limited == 10
    assert np.allclose(steps, cfg.safety.max_tcp_speed / 60.0, rtol=1e-6)


#: A push's lift and joint-space traverse from a robot-sim Table I trial (retrieval/cereal at
#: 75d79a9, whose arm then left the workspace): the arm where the lift began, and the traverse's
#: target.
LIFT_Q = [-0.143, 0.163, -0.11, -2.902, 0.015, 3.051, 0.52]
TRAVERSE_Q = [-0.004, -0.022, -0.179, -2.622, -0.007, 2.6, 0.609]


def test_a_joint_move_begun_with_the_arm_moving_settles(cell):
    """The push's lift (up at 0.3 m/s, ended 2 cm short, the arm still moving) straight into a
    joint move: the shoulder is left ~0.1 rad off, and the joint stiffness must let it settle
    under the 1000 Nm/s torque-rate limit (at 600 Nm/rad it swung to 1.2 rad here)."""
    from extretarget.execute import Executor
    from extretarget.primitives.base import move_joints, servo

    cfg, scene, pub = cell
    with FrankaBackend(cfg, scene) as b:
        ex = Executor(b)
        assert ex.drive(move_joints(ex.io, LIFT_Q, speed=0.5, max_time=3.0))
        X = b.robot_state().X_WE
        ex.drive(servo(ex.io, pin.SE3(X.rotation, X.translation + [0.0, 0.0, 0.064]), tol=0.02, speed=0.3,
                       max_time=0.3, q_null=b.robot_state().q))
        z = []
        ex.drive(move_joints(ex.io, TRAVERSE_Q, speed=0.8, max_time=1.0))
        for _ in range(60):
            b.command_joint(TRAVERSE_Q)
            b.step()
            z.append(b.robot_state().X_WE.translation[2])
        err = np.abs(b.robot_state().q - TRAVERSE_Q)
    assert err.max() < 0.02, f"joint error {np.round(err, 3)} rad 1 s after the move"
    assert np.ptp(z) < 0.01, f"the TCP still moving by {np.ptp(z) * 1000:.0f} mm over the hold"


def test_dry_run_prints_the_motions_and_moves_nothing(cell, spy, capsys):
    from extretarget.robot_trial import run_robot_trial

    cfg, scene, pub = cell
    res = run_robot_trial(DEMO, SCENE, cfg, dry_run_only=True)
    out = capsys.readouterr().out
    dry = res.dry_run
    print(out)
    assert spy["trackers"] == 0 and spy["joint"] == [] and spy["cartesian"] == []
    assert dry["max_joint_change_rad"] < 1e-4
    assert dry["refused"] is None and not res.success and res.failure_reason == "dry run: nothing executed"
    kinds = [m["kind"] for m in dry["motions"]]
    assert kinds[:4] == ["gripper", "joint", "joint", "cartesian"]   # open, home, pre-contact, in
    assert np.allclose(dry["motions"][1]["start"], SIM_START_Q, atol=1e-3)
    assert np.allclose(dry["motions"][1]["end"], scene.robot.home_q, atol=1e-3)
    assert "move_robot_to" in out and "pivot" in out and "nothing sent" in out


@pytest.mark.parametrize("fault, reason", [
    (RuntimeError("injected fault"), "aborted: RuntimeError: injected fault"),
    (KeyboardInterrupt(), "aborted by the operator (Ctrl-C); robot stopped")])
def test_an_exception_mid_motion_stops_the_robot_and_the_trial_records_the_abort(cell, monkeypatch, fault, reason):
    from extretarget.robot_trial import run_robot_trial

    cfg, scene, pub = cell
    made = []
    orig_init, orig_step = FrankaBackend.__init__, FrankaBackend.step

    def init(self, *a, **kw):
        made.append(self)
        orig_init(self, *a, **kw)

    def step(self):
        orig_step(self)
        if self.steps == 40:                      # moving toward home
            raise fault

    monkeypatch.setattr(FrankaBackend, "__init__", init)
    monkeypatch.setattr(FrankaBackend, "step", step)
    res = run_robot_trial(DEMO, SCENE, cfg)
    b = made[0]
    speed = float(np.linalg.norm(b.robot.current_cartesian_state.velocity.end_effector_twist.linear))
    moved = float(np.max(np.abs(np.asarray(b.robot.state.q) - b.q_connect)))
    in_control = b.robot.is_in_control
    made.clear()
    del b                                            # disconnect (the server serves one client)
    doc = json.loads(res.model_dump_json())
    assert doc["aborted"] and not doc["success"]
    assert doc["failure_reason"] == reason
    assert doc["failed_primitive"] == "pivot" and doc["judged_on"] == "observed"
    assert moved > 0.01                              # it was moving ...
    assert not in_control and speed < 0.005          # ... and is stopped


def test_the_trial_json_says_why_when_the_pose_stream_stops(cell, monkeypatch):
    from extretarget.robot_trial import run_robot_trial

    cfg, scene, pub = cell
    cfg = _with_pose_limits(cfg, 0.5)
    orig_step = FrankaBackend.step

    def step(self):
        orig_step(self)
        if self.steps == 30:                      # mid-motion: the tracker goes quiet
            threading.Thread(target=pub.stop, daemon=True).start()

    monkeypatch.setattr(FrankaBackend, "step", step)
    res = run_robot_trial(DEMO, SCENE, cfg)
    assert res.aborted and res.failure_reason.startswith("pose stream: no new pose of")
    assert res.safety_stop["reason"] == res.failure_reason
    # Not sooner than the limit (the latency itself is measured above, unloaded by planning).
    assert res.safety_stop["last_pose_to_hold_s"] >= cfg.pose_source.max_age


def test_a_libfranka_error_mid_motion_is_a_failed_trial_with_its_reason(cell, sim_server):
    """franky-sim raises no reflexes; a robot that goes away mid-motion (the server killed) is a
    libfranka error all the same: the tracker loses control and the stop says what libfranka said."""
    cfg, scene, pub = cell
    b = FrankaBackend(cfg, scene)
    X0 = b.robot_state().X_WE
    _move(b, X0, 0.05, 0.3)
    sim_server[1].kill()
    with pytest.raises(SafetyStop, match=r"robot error \(libfranka\): .*not recovered") as e:
        _move(b, b.robot_state().X_WE, 0.05, 5.0)
    print(f"\n{e.value.reason}")
    assert b.stop_record["reason"] == e.value.reason
    b.close()                                        # with the link gone: logged, not raised


def test_confirm_asks_before_the_first_primitive_and_ctrl_c_there_moves_nothing(cell, spy):
    from extretarget.robot_trial import run_robot_trial

    cfg, scene, pub = cell
    asked = []

    def confirm(i, step):
        asked.append((i, step.primitive, spy["trackers"]))
        raise KeyboardInterrupt                      # the operator answers Ctrl-C

    res = run_robot_trial(DEMO, SCENE, cfg, confirm=confirm)
    assert asked == [(0, "pivot", 0)]                # asked first, before any motion
    assert res.aborted and res.failed_primitive == "pivot" and "Ctrl-C" in res.failure_reason
    assert spy["trackers"] == 0 and spy["joint"] == [] and spy["cartesian"] == []


def test_connect_sets_the_collision_thresholds_dynamics_factor_and_tcp(cell, monkeypatch):
    """franky-sim accepts set_collision_behavior and ignores it (no reflexes), so a spy shows the call."""
    import franky

    calls = []
    orig = franky.Robot.set_collision_behavior
    monkeypatch.setattr(franky.Robot, "set_collision_behavior",
                        lambda self, *a: (calls.append([list(x) for x in a]), orig(self, *a))[1])
    cfg, scene, pub = cell
    cfg = cfg.model_copy(update={"relative_dynamics_factor": 0.1})
    with FrankaBackend(cfg, scene) as b:
        rdf = b.robot.relative_dynamics_factor
        X = b.robot_state().X_WE
        ne = np.asarray(b.robot.state.NE_T_EE.translation)
    assert calls == [[list(cfg.collision.torque_thresholds), list(cfg.collision.force_thresholds)]]
    assert np.isclose(rdf.velocity, 0.1) and np.isclose(rdf.acceleration, 0.1) and np.isclose(rdf.jerk, 0.1)
    # The EE is the project's TCP: the robot's O_T_EE equals the planner's forward kinematics at q.
    from extretarget.robot import ArmKinematics

    assert np.allclose(ne, [0.0, 0.0, 0.105 - 0.1034], atol=1e-6)
    fk = ArmKinematics("fr3").tcp_pose(np.asarray(b.robot.state.q))    # the FR3's own description
    assert np.allclose(X.translation, fk.translation, atol=2e-3)
