"""The stand-in robot cell: `extretarget robot-sim SCENE`.

franky-sim's MuJoCo server (libfranka's network protocol, an FR3 at the world origin = base frame W)
with the scene's ground, wall, obstacles and object in its world, an object pose stream on the
FORMATS.md ZeroMQ protocol (the "camera"), and on stop the true outcome in TRUTH.json. The robot
backend connects to it as to a real Franka: through the robot.yaml the cell writes once its server
accepts connections.

Physics (MuJoCo, an engine independent of the PyBullet one the primitives were tuned in):
- friction: MuJoCo combines two geoms' coefficients by element-wise MAX, PyBullet MULTIPLIES them.
  The object is the one body every pair of interest involves, so it carries a negligible 0.01 and
  each partner carries the PyBullet product: ground / wall / obstacle = its friction x the object's,
  hand and fingers = 1.0 (the Panda URDF's finger friction) x the object's. Pairs without the object
  (a finger on the wall) then get the larger of the two products, not PyBullet's product: they only
  matter when the hand slides on a fixture.
- MuJoCo's soft contacts (default solref 0.02 1, condim 3) with elliptic friction cones and
  impratio 10 (`IMPRATIO`: the default pyramidal cone lets a pressed contact creep, PyBullet's
  friction does not), franky-sim's 1 ms step; the two fingers do not collide with each other (a
  closed gripper otherwise makes 16 contacts a step). Boxes only (every catalogue object is one).
- joint friction: libfranka's torque commands are "without gravity and friction": the robot adds
  the gravity torque (arm and the hand set in Desk; franky-sim does too, from its URDF model with
  a 0.73 kg hand) and its joint torque controllers (link-side torque sensors) cancel the joints'
  friction. franky-sim simulates that friction (MJCF frictionloss 1.1 Nm on joints 1-4, 0.25-0.76
  on 5-7) and leaves it uncompensated: every impedance law then fell short by it (a 1500 N/m
  Cartesian target 4.1-4.4 mm short: 8 trials of the cf071c1 Table I run missed a contact
  waypoint, tolerance 4 mm, by that; a push ~6 N weaker). The cell removes the arm
  joints' friction (`compensate_joint_friction`), as the robot would; MuJoCo's joint damping
  (0.21 Nms/rad) and the rotor armature stay.
- external wrench: franky-sim reports O_F_ext_hat_K as zero; here it is the sum of MuJoCo's contact
  forces on the hand and fingers from anything not the robot (the environment's wrench on the robot,
  force and torque about the stiffness frame K, in W; K_F_ext_hat_K the same in K). Hardware reports
  an estimate from joint torques; its sign convention is to be checked on the robot.

Pose stream: the true pose X_WO (from the post-step qpos) captured at `perception_hz` on the wall
clock, with Gaussian noise (`geometry.perturb`, seeded) and published `latency` s of wall time
later, stamped with its capture time. Wall time, because that is what the subscriber's age check
measures; franky-sim runs below real time here, so a frame is older in sim time than on hardware.
"""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from . import geometry
from .backends.pose_stream import PoseSample
from .formats import Scene, dump_yaml, to_yaml_dict

CELL_MODEL = "fr3"                # franky-sim serves an FR3 (libfranka 0.21, robot server version 10)
OBJECT_FRICTION = 0.01           # the object's own MuJoCo coefficient (MAX rule: the partner decides)
FINGER_FRICTION = 1.0            # PyBullet's finger coefficient (backends.sim.Physics.finger_friction)
HAND_BODIES = ("hand", "left_finger", "right_finger")
PREFIX = "robot0_"
#: MuJoCo's friction is soft: a contact inside its friction cone still creeps. With the default
#: pyramidal cone a pressed finger (28 N normal, 8 N tangential, mu 0.5) slid 2 cm/s over the box
#: it dragged, where PyBullet's hard Coulomb friction sticks (every pull of Table I lost the top
#: face); the noslip post-solver (10 iterations) did not stop it. Elliptic cones with a frictional
#: impedance 10x the normal one (MuJoCo's documented remedy against slip) do: the box follows.
IMPRATIO = 10.0
STALL_MARGIN = 1.5                # s added to robot.yaml's pose max_age / max_gap (see RobotCell.config)
#: franky-sim reapplies the last torque command for as long as the client sends none. On a loaded
#: machine the client (franky's 1 kHz loop in the backend's process) misses 30-170 ms at a time
#: (measured, max_stale_torque_ticks); the frozen impedance torque then drives the arm open loop,
#: and the catching-up controller (its torque rate-limited) does not recover it: in a joint move
#: the FR3 flailed (joint 2 at +1.3 rad for -0.7 commanded, the hand at 0.9 m, z 0.7 m) and the
#: hand hit the box (Table I's refused targets are such measured TCPs, the flung boxes its hits).
#: A real robot takes at most 20 missed commands in a row (libfranka's
#: communication_constraints_violation reflex stops it); here the arm is braked (joint damping,
#: gravity compensated) after as many until commands come again, and each such gap is counted in
#: TRUTH.json (`command_gaps`: a reflex on hardware).
COMMAND_GAP = 20                  # ticks of 1 ms
GAP_DAMPING = np.array([100.0, 100.0, 100.0, 100.0, 30.0, 30.0, 10.0])   # Nms/rad


@dataclass(frozen=True)
class CellOptions:
    pose_noise: tuple[float, float] = (0.0, 0.0)   # m, deg (std per axis)
    latency: float = 0.0                           # s of wall time from capture to publication
    perception_hz: float = 30.0                    # as the sim backend's tracker
    seed: int = 0
    pose_address: str = "tcp://127.0.0.1:*"        # * = a free port (written into robot.yaml)
    hostname: str | None = None                    # default: the first free 127.x.y.z


def _friction(mu: float) -> str:
    return f"{mu:g} 0.005 0.0001"                  # sliding, torsional and rolling (MuJoCo defaults)


def _quat_wxyz(R: np.ndarray) -> str:
    x, y, z, w = pin.Quaternion(R).coeffs()
    return f"{w:.9g} {x:.9g} {y:.9g} {z:.9g}"


def _box(parent: ET.Element, name: str, size, X: pin.SE3, mu: float, rgba: str) -> ET.Element:
    half = 0.5 * np.asarray(size, dtype=float)
    p = X.translation
    return ET.SubElement(parent, "geom", name=name, type="box", size=" ".join(f"{h:.9g}" for h in half),
                         pos=f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}", quat=_quat_wxyz(X.rotation),
                         friction=_friction(mu), rgba=rgba)


def compensate_joint_friction(robot) -> None:
    """What a Franka's joint torque controllers do to its joint friction (module docstring): none
    left on the 7 arm joints of a `cell_simulator()` robot while it is torque controlled (idle,
    franky-sim holds the joints with a PD, as a robot holds them, and the MJCF friction stays:
    without it the PD's steady error from franky-sim's 0.73 kg hand model against the MJCF's
    0.76 kg showed as a 1.4e-4 rad sag of an idle arm). Call once the model is built."""
    robot.friction = robot.model.dof_frictionloss[robot._dof_addrs].copy()


def add_scene(sim, scene: Scene) -> None:
    """Put `scene` into the MJCF world of a franky-sim MujocoSimulator (before it starts). The object
    is body `object` with free joint `object_joint`, its body frame the object frame O."""
    obj = scene.object
    if obj.box is None:
        raise ValueError(f"robot-sim models box objects only; {obj.name!r} is a mesh")
    mu_o = obj.friction
    ground = sim.worldbody.find("geom[@name='ground']")
    ground.set("friction", _friction(scene.ground.friction * mu_o))
    if scene.wall is not None:
        _box(sim.worldbody, "wall", scene.wall.size, scene.wall.X_WB, scene.wall.friction * mu_o,
             "0.75 0.75 0.8 1")
    for i, ob in enumerate(scene.obstacles):
        _box(sim.worldbody, f"obstacle{i}", ob.size, ob.X_WB, ob.friction * mu_o, "0.6 0.5 0.4 1")
    X = scene.initial_pose.X
    p = X.translation
    body = ET.SubElement(sim.worldbody, "body", name="object", pos=f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g}",
                         quat=_quat_wxyz(X.rotation))
    ET.SubElement(body, "freejoint", name="object_joint")
    geom = _box(body, "object", obj.box, pin.SE3(np.eye(3), np.asarray(obj.center_O)), OBJECT_FRICTION,
                "0.85 0.3 0.2 1")
    geom.set("mass", f"{obj.mass:.9g}")
    contact = sim.scene.find("contact")
    ET.SubElement(contact, "exclude", body1=PREFIX + "left_finger", body2=PREFIX + "right_finger")


class HandWrench:
    """The environment's contact wrench on the hand and fingers, from MuJoCo's contact forces."""

    def __init__(self, model, data):
        import mujoco

        self._mj, self.m, self.d = mujoco, model, data
        hand = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PREFIX + b) for b in HAND_BODIES]
        root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, PREFIX + "base")
        self.is_hand = np.isin(model.geom_bodyid, hand)
        self.is_robot = model.body_rootid[model.geom_bodyid] == model.body_rootid[root]
        self._f = np.zeros(6)

    def __call__(self, p_WK: np.ndarray) -> np.ndarray:
        """(6,) force then torque about p_WK, in W, that the world applies to the hand."""
        d = self.d
        if d.ncon == 0:
            return np.zeros(6)
        g = d.contact.geom[: d.ncon]
        h1, h2 = self.is_hand[g[:, 0]], self.is_hand[g[:, 1]]
        r1, r2 = self.is_robot[g[:, 0]], self.is_robot[g[:, 1]]
        idx = np.flatnonzero((h1 & ~r2) | (h2 & ~r1))
        if idx.size == 0:
            return np.zeros(6)
        f_C = np.empty((idx.size, 3))
        for k, i in enumerate(idx):               # the few hand contacts of this step
            self._mj.mj_contactForce(self.m, d, int(i), self._f)
            f_C[k] = self._f[:3]
        # contact frame rows: normal (geom1 -> geom2), tangents; the force acts on geom2.
        frames = d.contact.frame[idx].reshape(-1, 3, 3)
        f_W = np.einsum("kji,kj->ki", frames, f_C) * np.where(h1[idx], -1.0, 1.0)[:, None]
        r = d.contact.pos[idx] - p_WK
        return np.concatenate([f_W.sum(0), np.cross(r, f_W).sum(0)])


class LaunchMonitor:
    """The object's peak speed over the run, and what touched it at that step: a box that MuJoCo
    flings (a deep interpenetration resolved in one step) shows as a peak far above pushing speed,
    with the contacts that did it (TRUTH.json `peak_object_speed`)."""

    RECORD_ABOVE = 0.3                            # m/s; pushes run at <= 0.08, a pivot's edge ~0.15

    def __init__(self, model, data, joint: int, robot=None):
        import mujoco

        self.robot = robot                        # for its count of stale torque ticks
        self._mj, self.m, self.d = mujoco, model, data
        self._v = int(model.jnt_dofadr[joint])
        self._q = int(model.jnt_qposadr[joint])
        self._geom = int(np.flatnonzero(model.geom_bodyid == model.jnt_bodyid[joint])[0])
        self.peak = {"speed": 0.0}

    def __call__(self, sim_time: float) -> None:
        v = self.d.qvel[self._v:self._v + 3]
        speed = math.sqrt(float(v @ v))
        if speed <= max(self.peak["speed"], self.RECORD_ABOVE):
            if speed > self.peak["speed"]:
                self.peak["speed"] = speed
            return
        d, mj = self.d, self._mj
        g = d.contact.geom[: d.ncon]
        touching = []
        for i in np.flatnonzero((g[:, 0] == self._geom) | (g[:, 1] == self._geom)):
            other = int(g[i, 1] if g[i, 0] == self._geom else g[i, 0])
            name = mj.mj_id2name(self.m, mj.mjtObj.mjOBJ_BODY, int(self.m.geom_bodyid[other]))
            touching.append({"body": name, "geom": mj.mj_id2name(self.m, mj.mjtObj.mjOBJ_GEOM, other),
                             "depth": round(-float(d.contact.dist[i]), 5)})
        self.peak = {"speed": speed, "sim_time": sim_time, "velocity": v.tolist(),
                     "xyz": d.qpos[self._q:self._q + 3].tolist(), "contacts": touching,
                     "stale_torque_ticks": getattr(self.robot, "stale", None)}


def cell_simulator():
    """franky-sim's MujocoSimulator class whose robots are braked after COMMAND_GAP missed commands
    (as a Franka's reflex stops it) and report the hand's contact wrench once `robot.wrench` is set
    (franky_sim is imported only here). Remove the joint friction with `compensate_joint_friction`
    once the model is built."""
    from franky_sim.mujoco_simulator import FrankaMujocoRobot, MujocoSimulator

    class WrenchRobot(FrankaMujocoRobot):
        wrench: HandWrench | None = None
        stale = 0          # ticks in a row without a new torque command from the client
        max_stale = 0
        gaps = 0           # command gaps longer than COMMAND_GAP (a reflex on the robot)
        friction = None    # the MJCF's joint friction, removed under torque control (set by
        _idle = False      # compensate_joint_friction)

        def joint_position_control(self, target_q, has_new_command: bool = True):
            # franky-sim's idle hold (and position mode): a PD through torque_control
            self._idle = True
            try:
                super().joint_position_control(target_q, has_new_command)
            finally:
                self._idle = False

        def torque_control(self, torques, has_new_command: bool = True):
            # franky-sim reapplies the last torque while no new command comes; past COMMAND_GAP
            # ticks the arm is braked instead (COMMAND_GAP says why).
            if self.friction is not None:
                self._model.dof_frictionloss[self._dof_addrs] = self.friction if self._idle else 0.0
            self.stale = 0 if has_new_command else self.stale + 1
            self.max_stale = max(self.max_stale, self.stale)
            if self.stale > COMMAND_GAP:
                self.gaps += self.stale == COMMAND_GAP + 1
                torques = -GAP_DAMPING * np.asarray(self._get_state().dq)
            super().torque_control(torques, has_new_command)

        @property
        def state(self):
            s = super().state
            if self.wrench is None:
                return s
            X_WK = (np.asarray(s.O_T_EE).reshape(4, 4, order="F")
                    @ np.asarray(s.EE_T_K).reshape(4, 4, order="F"))
            F_W = self.wrench(X_WK[:3, 3])
            R = X_WK[:3, :3].T
            F_K = np.concatenate([R @ F_W[:3], R @ F_W[3:]])
            return s.replace(O_F_ext_hat_K=tuple(F_W.tolist()), K_F_ext_hat_K=tuple(F_K.tolist()))

    class CellSimulator(MujocoSimulator):
        def add_robot(self, **kw):
            super().add_robot(**kw)                # the robot's MJCF
            kw.pop("position", None)
            self._robots[-1] = WrenchRobot(**kw)   # the same robot, reporting the wrench
            return self._robots[-1]

    return CellSimulator


class PoseFeed:
    """Tracker frames of the true pose: captured at `hz` of wall time, noisy, published late."""

    def __init__(self, publisher, object_name: str, options: CellOptions):
        self.pub, self.object = publisher, object_name
        self.dt, self.latency = 1.0 / options.perception_hz, options.latency
        self.noise = (options.pose_noise[0], math.radians(options.pose_noise[1]))
        self.rng = np.random.default_rng(options.seed)
        self._next = 0.0
        self._queue: deque = deque()
        self.last: PoseSample | None = None        # the newest frame captured
        self.published = 0

    def __call__(self, now: float, X_WO: pin.SE3) -> None:
        if now >= self._next:
            # on schedule: the next period (no drift); after a stall: a period from now
            self._next = self._next + self.dt if now - self._next < self.dt else now + self.dt
            self.last = PoseSample(now, self.object, geometry.perturb(X_WO, self.rng, *self.noise))
            self._queue.append(self.last)
        while self._queue and self._queue[0].t + self.latency <= now:
            self.pub.publish(self._queue.popleft())
            self.published += 1


class RobotCell:
    """The cell in this process: `with RobotCell(scene) as cell: cell.tick()` (1 ms of sim time each).

    `cell.config` is the robot.yaml model that reaches it, `cell.object_pose()` the true X_WO."""

    def __init__(self, scene: Scene, options: CellOptions = CellOptions()):
        self.scene, self.options = scene, options
        self._stack: list = []

    def __enter__(self) -> "RobotCell":
        import mujoco
        from franky_sim import SimulationServer

        from .backends.pose_stream import PosePublisher

        try:
            sim = cell_simulator()()
            self._stack.append(sim)
            sim.__enter__()
            robot = sim.add_robot(initial_q=tuple(self.scene.robot.home_q))
            add_scene(sim, self.scene)
            kw = {} if self.options.hostname is None else {"hostname_candidates": [self.options.hostname]}
            self.server = SimulationServer(sim, **kw)
            self._stack.append(self.server)
            self.server.init()                         # binds the FCI socket, builds and starts MuJoCo
            self.sim, self.robot = sim, robot
            m, d = sim.model, sim.data
            m.opt.cone, m.opt.impratio = mujoco.mjtCone.mjCONE_ELLIPTIC, IMPRATIO
            compensate_joint_friction(robot)
            robot.wrench = HandWrench(m, d)
            hand = np.flatnonzero(robot.wrench.is_hand & (m.geom_contype > 0))
            m.geom_friction[hand, 0] = FINGER_FRICTION * self.scene.object.friction
            self.object_joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "object_joint")
            self._qadr = int(m.jnt_qposadr[self.object_joint])
            self.publisher = PosePublisher(self.options.pose_address)
            self._stack.append(self.publisher)
            self.feed = PoseFeed(self.publisher, self.scene.object.name, self.options)
            sim.register_post_step_callback(lambda _sim: self.feed(time.time(), self.object_pose()))
            self.launch = LaunchMonitor(m, d, self.object_joint, robot)
            sim.register_post_step_callback(lambda _sim: self.launch(self.sim_time()))
        except BaseException:
            self.__exit__(None, None, None)
            raise
        self.ticks = 0
        self.t_start = time.time()
        return self

    def __exit__(self, *exc) -> None:
        while self._stack:
            item = self._stack.pop()              # the publisher, the server, the simulator
            item.close() if hasattr(item, "close") else item.cleanup()

    @property
    def hostname(self) -> str:
        return self.server.robot_servers[0].hostname

    def tick(self) -> None:
        """One 1 ms step: the robot's commands, physics, its state out (paced to real time at best)."""
        self.server.run_once(realtime=True)
        self.ticks += 1

    def sim_time(self) -> float:
        return self.ticks * 0.001

    def object_pose(self) -> pin.SE3:
        """The true X_WO after the last step (qpos: x y z, then qw qx qy qz)."""
        q = self.sim.data.qpos[self._qadr:self._qadr + 7]
        return pin.XYZQUATToSE3(np.r_[q[:3], q[4:7], q[3]])

    @property
    def config(self):
        """The robot.yaml that reaches this cell (a simulator: no real-time kernel, an FR3)."""
        from .formats.robot_config import PoseSourceConfig, RobotConfig

        # A frame is a period past its arrival, and a period plus the latency past its capture, when
        # the next one arrives; on top, the cell's process stalls (robot and stream together) on a
        # loaded 2-core machine (measured: frame gaps median 33 ms, max 89 ms idle at load 9.6;
        # 0.3-0.9 s during Table I trials at load 13, robot and stream frozen together), which is
        # not a tracker fault. A lab sets its own tracker's limits (robot_config).
        period = 1.0 / self.options.perception_hz
        return RobotConfig(model=CELL_MODEL, fci_host=self.hostname, realtime="ignore",
                           pose_source=PoseSourceConfig(address=self.publisher.endpoint,
                                                        object=self.scene.object.name,
                                                        max_age=self.options.latency + period + STALL_MARGIN,
                                                        max_gap=period + STALL_MARGIN))

    def truth(self, goal) -> dict:
        """TRUTH.json: `goal` (from `execute.task_goal`) judged on the true pose now."""
        from .execute import judge_goal

        X = self.object_pose()
        ok, reason = judge_goal(goal, self.scene, X)
        xyz, quat = geometry.xyz_quat(X)
        wall = time.time() - self.t_start
        return {"success": bool(ok), "final_pose": {"xyz": xyz.tolist(), "quat_xyzw": quat.tolist()},
                "reason": reason, "sim_time": self.sim_time(), "wall_time": wall,
                "real_time_factor": self.sim_time() / max(wall, 1e-9), "poses_published": self.feed.published,
                "peak_object_speed": self.launch.peak, "max_stale_torque_ticks": self.robot.max_stale,
                "command_gaps": self.robot.gaps}


def write_json(data: dict, path: Path) -> None:
    """Atomically: a reader never sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1))
    tmp.replace(path)


def serve(scene: Scene, robot_config: Path, truth: Path, options: CellOptions = CellOptions(),
          plan=None, on_ready=None) -> dict:
    """Run the cell until SIGINT / SIGTERM: robot.yaml once the server accepts connections (its
    socket listens and the loop has ticked), TRUTH.json on the way out. Returns the truth."""
    from .execute import task_goal

    goal = task_goal(scene, plan)                     # fails before anything starts
    stop = []
    handlers = {s: signal.signal(s, lambda *_: stop.append(True)) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with RobotCell(scene, options) as cell:
            cell.tick()
            dump_yaml(to_yaml_dict(cell.config), robot_config)
            if on_ready is not None:
                on_ready(cell)
            while not stop:
                cell.tick()
            result = cell.truth(goal)
        write_json(result, truth)
    finally:
        for s, h in handlers.items():
            signal.signal(s, h)
    return result


class RobotSimProcess:
    """`extretarget robot-sim` as a subprocess (the robot backend must not share a process with
    franky-sim). `with RobotSimProcess(scene, workdir) as cell:` returns once robot.yaml is written;
    `cell.config_path` reaches it; leaving the block (or `stop()`) sends SIGINT and reads TRUTH.json."""

    def __init__(self, scene: Path, workdir: Path, *, pose_noise=(0.0, 0.0), latency: float = 0.0,
                 seed: int = 0, object: str | None = None, plan: Path | None = None,
                 startup_timeout: float = 120.0):
        self.workdir = Path(workdir)
        self.config_path = self.workdir / "robot.yaml"
        self.truth_path = self.workdir / "truth.json"
        self.log_path = self.workdir / "robot-sim.log"
        self.args = [sys.executable, "-m", "extretarget", "robot-sim", str(scene),
                     "--pose-noise", f"{pose_noise[0]},{pose_noise[1]}", "--latency", str(latency),
                     "--seed", str(seed), "--robot-config", str(self.config_path),
                     "--truth", str(self.truth_path)]
        self.args += ["--plan", str(plan)] if plan is not None else []
        self.args += ["--object", object] if object is not None else []
        self.startup_timeout = startup_timeout
        self.truth: dict | None = None

    def __enter__(self) -> "RobotSimProcess":
        self.workdir.mkdir(parents=True, exist_ok=True)
        for p in (self.config_path, self.truth_path):
            p.unlink(missing_ok=True)
        self._log = open(self.log_path, "w")
        self.proc = subprocess.Popen(self.args, stdout=self._log, stderr=subprocess.STDOUT)
        t_end = time.monotonic() + self.startup_timeout
        while not self.config_path.exists():
            if self.proc.poll() is not None or time.monotonic() > t_end:
                self.stop()
                raise RuntimeError(f"robot-sim did not start ({self.log_path}):\n{self.log_path.read_text()}")
            time.sleep(0.05)
        return self

    def stop(self, timeout: float = 60.0) -> dict | None:
        """SIGINT, wait, and TRUTH.json (None if the cell wrote none)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log.close()
        if self.truth is None and self.truth_path.exists():
            self.truth = json.loads(self.truth_path.read_text())
        return self.truth

    def __exit__(self, *exc) -> None:
        self.stop()


def require_franky_sim() -> None:
    """ValueError unless franky-sim (the cell's simulator) is installed."""
    try:
        import franky_sim  # noqa: F401
    except ImportError:
        raise ValueError('robot-sim needs franky-sim: pip install -e ".[franka]"') from None


def cell_trial(demo: Path, scene: Path | Scene, workdir: Path, *, object: str | None = None, seed: int = 0,
               retarget_x: bool = True, push: str = "designed", push_policy: Path | None = None,
               pose_noise=(0.0, 0.0), latency: float = 0.0):
    """One trial of `execute --backend franka` (robot_trial.run_robot_trial) against a fresh cell (a
    subprocess), judged by the cell on MuJoCo's true pose. Returns (TrialResult, TRUTH dict, None
    when the plan is infeasible: no cell is started). `scene`: a scene file, or a Scene model (a
    drawn one), which is written to WORKDIR/scene.yaml for the cell and the trial to load. The plan
    is built once and given to both (the cell needs it for a scene without a task goal)."""
    from .formats import TrialResult, load_demo, load_scene
    from .retarget.plan import Infeasible, build_plan
    from .robot_trial import run_robot_trial, scene_for_robot

    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    if isinstance(scene, Scene):
        scene_m, scene = scene, workdir / "scene.yaml"
        dump_yaml(to_yaml_dict(scene_m), scene)
    else:
        scene_m = load_scene(scene)
    if object is not None:
        scene_m = scene_m.with_object(object)
    scene_m = scene_for_robot(scene_m, CELL_MODEL)          # the plan is made for the cell's arm
    demo_m = load_demo(demo)
    try:
        plan = build_plan(demo_m, scene_m, retarget_x=retarget_x, seed=seed)
    except Infeasible as e:                                  # as run_robot_trial records it
        return TrialResult(scene=str(scene), demo=str(demo), object=scene_m.object.name, task=demo_m.name,
                           backend="franka", retarget_x=retarget_x, seed=seed, push=push, success=False,
                           judged_on="observed", failure_reason=f"infeasible plan: {e}",
                           failed_primitive=e.primitive), None
    plan_path = workdir / "plan.yaml"
    dump_yaml(to_yaml_dict(plan), plan_path)
    with RobotSimProcess(scene, workdir, pose_noise=pose_noise, latency=latency, seed=seed,
                         object=object, plan=plan_path) as cell:
        result = run_robot_trial(demo, scene, cell.config_path, object=object, seed=seed, plan=plan_path,
                                 retarget_x=retarget_x, push=push, push_policy=push_policy,
                                 say=lambda _: None)
    return result, cell.truth


def truth_success(truth: dict | None) -> bool:
    """A robot-sim trial's verdict: the cell's, on MuJoCo's true pose (no TRUTH.json: a failure)."""
    return bool(truth and truth["success"])


def judged_on_truth(result, truth: dict | None):
    """`result` (a robot trial's TrialResult, judged on the observed pose) judged on the cell's
    TRUTH.json instead: `success` is the truth's, the trial's own verdict stays as
    `observed_success`. A failure keeps the trial's reason (the primitive that ended it) where the
    trial failed, else gives the truth's, on the task goal."""
    ok = truth_success(truth)
    update = {"success": ok, "judged_on": "true", "truth": truth, "observed_success": result.success}
    if result.success and not ok:
        update |= {"failure_reason": truth["reason"] if truth else "robot-sim wrote no TRUTH.json",
                   "failed_primitive": "task_goal"}
    return result.model_copy(update=update)


def suite_trial(demo: Path, scene: Path, *, workdir: Path, object: str | None = None, seed: int = 0,
                retarget_x: bool = True, pose_noise=(0.0, 0.0), push: str = "designed",
                start_jitter=(0.0, 0.0), push_policy: Path | None = None, variant: dict | None = None,
                perturb=None):
    """The trial function of `report run --backend robot-sim` (the runner's trial-function
    signature): the trial `execute.run_trial` would run (the same drawn scene, seed and tracker
    noise) on a fresh cell through `--backend franka`, judged on MuJoCo's true pose. Its record
    is the sim backend's (scene and demo files, variant, scene_drawn) plus the truth. Anything
    that crashes the trial is a failed trial saying why (the traceback in WORKDIR/error.txt):
    robot-sim trials are expensive, a rerun does not retry them."""
    import traceback

    from .execute import trial_scene
    from .formats import TrialResult

    if perturb:
        raise ValueError("robot-sim runs the world of the scene file: it cannot apply a cell's perturb")
    t0 = time.perf_counter()
    scene_m = trial_scene(scene, object=object, seed=seed, start_jitter=start_jitter, variant=variant)
    try:
        result, truth = cell_trial(demo, scene_m, workdir, seed=seed, retarget_x=retarget_x, push=push,
                                   push_policy=push_policy, pose_noise=pose_noise)
    except Exception as e:
        (Path(workdir) / "error.txt").write_text(traceback.format_exc())
        result, truth = TrialResult(scene=str(scene), demo=str(demo), object=scene_m.object.name,
                                    backend="franka", retarget_x=retarget_x, seed=seed, push=push,
                                    success=False, aborted=True, judged_on="observed",
                                    failure_reason=f"crashed: {type(e).__name__}: {e}".splitlines()[0]), None
    result = result.model_copy(update={
        "scene": str(scene), "demo": str(demo), "backend": "robot-sim", "pose_noise": list(pose_noise),
        "start_jitter": list(start_jitter), "variant": variant or None,
        "scene_drawn": scene_m.model_dump(mode="json", by_alias=True) if variant else None,
        "wall_time": time.perf_counter() - t0})
    return judged_on_truth(result, truth)


__all__ = ["CellOptions", "RobotCell", "cell_simulator", "compensate_joint_friction", "RobotSimProcess", "cell_trial", "suite_trial", "judged_on_truth", "truth_success", "serve", "add_scene", "HandWrench", "LaunchMonitor"]
