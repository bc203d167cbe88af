"""PyBullet simulation backend: the world of a `formats.Scene`, built once, reset per trial.

Physics settings (chosen from the pivot/grasp feasibility probe, shared/reference/pybullet-feasibility.md):
- time step 1/240 s, 50 solver iterations, restitution 0 (1/60 s lost ~15% of pivots; 1/120 and
  1/480 behaved the same as 1/240);
- finger contact stiffness / damping 3e4 / 1e3 (pybullet_data's Panda URDF values; softer finger
  or object contacts lost pivots), rigid contacts everywhere else;
- arm in torque control: PyBullet's default velocity motors are switched off and the torque laws of
  `backends.control` run as a digital controller at `torque_hz` = 60 Hz (the authors' rate): one
  stepSimulation call per update, split by PyBullet into 4 internal 1/240 s steps that all apply
  the same torques (so no Python runs per physics step); the damping is scaled to stay stable
  under that explicit update (`control.damping_scale`), and M, J, Λ are refreshed every
  `prepare_every` ticks; the fingers are force-limited position motors.

Friction. PyBullet combines the lateral friction of two touching bodies by MULTIPLYING their
coefficients (MuJoCo takes the maximum, Drake a harmonic mean, so values do not carry over). Each
scene friction value is used as that body's coefficient, so the effective pair friction is the
product:  ground-object = ground.friction * object.friction, wall-object = wall.friction *
object.friction, obstacle-object likewise, finger-object = 1.0 * object.friction (the Panda URDF's
finger friction is 1.0). With the defaults (all 0.5) that is 0.25 against the ground, wall and
obstacles and 0.5 between the fingers and the object.

Perception model: `observe_object()` returns the true pose as a tracker would report it: sampled
at `perception_hz`, `latency` s old, with Gaussian noise (position std `pose_noise[0]` m per axis,
rotation std `pose_noise[1]` deg per axis as a rotation vector), a frame dropped (the last one kept)
with probability `drop`, all from a seeded generator.

Model error (`backends.perturb.Perturbation`): the world is built from the perturbed true scene
(object box, wall pose) with scaled frictions and mass, while `scene` stays what the robot believes.
Robot-environment contact is measured once per control tick (`backends.contact_monitor`): a link
pressing on the ground, wall or an obstacle above `collision_force` (execute: 20 N) raises
`contact_monitor.RobotCollision`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from time import perf_counter  # the per-tick split: a system call (process_time) costs ~3 us a tick here

import numpy as np
import pinocchio as pin
import pybullet as pb

from .. import geometry
from ..hardware import GRIP_FORCE, MAX_WIDTH
from ..formats import Scene
from .base import RobotState
from .contact_monitor import ContactMonitor
from .perturb import Perturbation, scale_world
from .world import build_world
from .control import ARM_DOF, TORQUE_LIMIT, ArmDynamics, CartesianImpedance, JointImpedance, panda_urdf

_TAU_LO = -TORQUE_LIMIT
FINGER_JOINTS = (9, 10)
ARM_JOINTS = tuple(range(ARM_DOF))
ALL_JOINTS = ARM_JOINTS + FINGER_JOINTS
FINGER_LINKS = (9, 10)


@dataclass(frozen=True)
class Physics:
    dt: float = 1.0 / 240.0
    solver_iterations: int = 50
    control_hz: float = 60.0           # primitive ticks (setpoint updates)
    torque_hz: float = 60.0            # torque-law updates, held between (a digital controller)
    prepare_every: int = 6             # control ticks between refreshes of M, J, Λ (slowly varying)
    finger_stiffness: float = 3e4
    finger_damping: float = 1e3
    finger_friction: float = 1.0

    @property
    def substeps(self) -> int:
        return max(1, round(1.0 / (self.control_hz * self.dt)))

    @property
    def torque_hold(self) -> int:
        """Physics steps per torque update (a divisor of the physics steps per control tick)."""
        hold = max(1, min(self.substeps, round(1.0 / (self.torque_hz * self.dt))))
        while self.substeps % hold:
            hold -= 1
        return hold


#: Idle DIRECT clients of closed backends, reused by the next backend (connecting costs ~15 ms).
_IDLE: list[int] = []
_MAX_IDLE = 2


class ObjectKnockedOff(RuntimeError):
    """The object left the workspace (fell off the world or was flung away)."""


class SimBackend:
    """A `Backend` on PyBullet. One instance owns one physics client (DIRECT unless `gui`)."""

    def __init__(self, scene: Scene, *, gui: bool = False, seed: int = 0,
                 pose_noise: tuple[float, float] = (0.0, 0.0), latency: float | None = None,
                 perception_hz: float = 30.0, physics: Physics = Physics(),
                 perturb: Perturbation | None = None, collision_force: float | None = None,
                 visuals: bool = True) -> None:
        """pose_noise, latency: the tracker's (default: the perturbation's, else none).
        collision_force: raise `RobotCollision` when a robot link presses on the environment
        harder than this (N; `execute` uses contact_monitor.COLLISION_FORCE); None only records.
        visuals: load the Panda's visual meshes (for rendering: gui, video); without them the
        physics is the same (inertias come from the file) and the URDF loads ~6x faster."""
        if scene.robot.model != "panda":
            raise ValueError(f"the sim backend simulates the Panda only; scene {scene.name!r} has robot "
                             f"model {scene.robot.model!r} (run it on --backend franka, or set robot.model: panda)")
        self.collision_force = collision_force
        self.scene = scene                  # what the robot believes
        self.perturb = perturb or Perturbation()
        self.true_scene = self.perturb.true_scene(scene)   # what the world is
        self.physics = physics
        self.visuals = visuals or gui
        self.control_dt = physics.substeps * physics.dt
        self.workspace = None                             # PyBullet's arm has no TCP fence
        self._dt = physics.dt                             # for `time()`, asked several times a tick
        self._hold = physics.torque_hold                  # physics steps per torque update
        self._updates = physics.substeps // self._hold    # torque updates per control tick
        if self.perturb.noise is not None:
            pose_noise = self.perturb.noise
        self.pose_noise = (float(pose_noise[0]), math.radians(float(pose_noise[1])))
        self.latency = float(self.perturb.latency if latency is None else latency)
        self.drop = self.perturb.drop
        self.perception_dt = 1.0 / perception_hz
        self._gui, self._closed = gui, False
        self.client = _IDLE.pop() if _IDLE and not gui else pb.connect(pb.GUI if gui else pb.DIRECT)
        self.observers: list = []           # called after every control step (video recording)
        self.dyn = ArmDynamics(dt=physics.dt * physics.torque_hold)
        self._build()
        self.reset(seed=seed)

    # ------------------------------------------------------------------------------ world
    def _build(self) -> None:
        c = self.client
        # One stepSimulation call per torque update, split internally into `torque_hold` physics
        # steps of dt that all apply the same torques (a held digital command, no Python per step).
        self.world = build_world(c, self.true_scene, dt=self.physics.dt, substeps=self.physics.torque_hold,
                                 solver_iterations=self.physics.solver_iterations)
        # Inertias from the file, so the simulated arm is the Pinocchio model the laws compensate
        # (PyBullet otherwise recomputes them from the collision meshes).
        flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        if not self.visuals:
            flags |= pb.URDF_IGNORE_VISUAL_SHAPES
        self.robot = pb.loadURDF(panda_urdf(), useFixedBase=True, flags=flags, physicsClientId=c)
        # Torque control needs PyBullet's default velocity motors off (they act as brakes).
        pb.setJointMotorControlArray(self.robot, ARM_JOINTS, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * ARM_DOF, physicsClientId=c)
        for j in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            pb.changeDynamics(self.robot, j, linearDamping=0.0, angularDamping=0.0,
                              jointDamping=0.0, physicsClientId=c)
        for link in FINGER_LINKS:
            pb.changeDynamics(self.robot, link, lateralFriction=self.physics.finger_friction,
                              contactStiffness=self.physics.finger_stiffness,
                              contactDamping=self.physics.finger_damping, physicsClientId=c)
        scale_world(c, self.world, self.robot, FINGER_LINKS, self.perturb, self.true_scene,
                    self.physics.finger_friction)
        env = {self.ground: "ground"}
        fixtures = list(self.fixtures)
        if self.true_scene.wall is not None:
            env[fixtures.pop(0)] = "wall"
        env.update({b: ob.name for b, ob in zip(fixtures, self.true_scene.obstacles)})
        self.contacts = ContactMonitor(c, self.robot, self.object, env, set(fixtures), self.control_dt,
                                       limit=self.collision_force, force_scale=self.world.force_scale)

    # Body ids, as the world holds them (the object's changes when the world replaces it).
    @property
    def ground(self) -> int:
        return self.world.ground

    @property
    def fixtures(self) -> list[int]:
        return self.world.fixtures

    @property
    def object(self) -> int:
        return self.world.object

    # ------------------------------------------------------------------------------ reset
    def reset(self, X_WO: pin.SE3 | None = None, q=None, width: float = MAX_WIDTH,
              seed: int | None = None) -> None:
        """Put the object and robot back without rebuilding the world."""
        c = self.client
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        X_WO = self.true_scene.initial_pose.X if X_WO is None else X_WO
        self.set_object_pose(X_WO)
        q = np.asarray(self.scene.robot.home_q if q is None else q, dtype=float)
        for j, qj in zip(ARM_JOINTS, q):
            pb.resetJointState(self.robot, j, float(qj), 0.0, physicsClientId=c)
        for j in FINGER_JOINTS:
            pb.resetJointState(self.robot, j, 0.5 * width, 0.0, physicsClientId=c)
        self.steps = 0
        # profiling (tests/bench_execute.py): wall time, which on an idle machine is the CPU time
        self.physics_seconds = 0.0           # inside stepSimulation
        self.control_seconds = 0.0           # in the low-level control laws and state I/O
        self._inertia_at = -1
        self._law = JointImpedance(q.copy())
        self._prepared, self._ticks = False, 0
        self.command_gripper(width)
        self._read_state()
        self._tracks: deque = deque()
        self._last_obs: tuple[float, pin.SE3] | None = None
        self.contacts.object = self.object       # the world may have replaced the object body
        self.contacts.reset()
        self._record_object()

    def set_object_pose(self, X_WO: pin.SE3) -> None:
        self.world.set_object_pose(X_WO)

    def rearrange(self, scene: Scene) -> None:
        """Make the world `scene`, a scene of the same fixtures (sizes, frictions) placed elsewhere,
        with any object: the wall and obstacles moved, the object replaced (then `reset`). A world
        without model error only (the perturbed world is scaled when it is built)."""
        if not self.perturb.nominal:
            raise ValueError("a perturbed sim world is rebuilt for another scene, not rearranged")
        self.world.move_fixtures(scene)
        self.world.replace_object(scene.object)
        self.scene = self.true_scene = scene

    def close(self) -> None:
        """Done with the world. A DIRECT client is kept for the next backend of this process (a
        suite worker runs trial after trial): `_build` resets it, so every world starts fresh."""
        if self._closed or not pb.isConnected(self.client):
            return
        self._closed = True
        if self._gui or len(_IDLE) >= _MAX_IDLE:
            pb.disconnect(self.client)
        else:
            _IDLE.append(self.client)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ------------------------------------------------------------------------------ observation
    def time(self) -> float:
        return self.steps * self._dt

    def object_pose(self) -> pin.SE3:
        """Ground-truth X_WO (for judging success; controllers use `observe_object`)."""
        return self.world.object_pose()

    def object_velocity(self) -> tuple[np.ndarray, np.ndarray]:
        v, w = pb.getBaseVelocity(self.object, physicsClientId=self.client)
        return np.asarray(v), np.asarray(w)

    def _record_object(self) -> tuple[float, ...]:
        """Tracker frames: keep the true poses of the last `latency` seconds, raw (made SE3 only
        when the tracker reports one: at perception_hz, not every tick). Returns this tick's."""
        t, tracks = self.time(), self._tracks
        raw = self.world.object_xyzquat()
        tracks.append((t, raw))
        while len(tracks) > 1 and tracks[1][0] <= t - self.latency:
            tracks.popleft()
        return raw

    def observe_object(self) -> pin.SE3:
        t = self.time()
        if self._last_obs is not None and t - self._last_obs[0] < self.perception_dt - 1e-9:
            return self._last_obs[1]
        if self.drop and self._last_obs is not None and self.rng.random() < self.drop:
            self._last_obs = (t, self._last_obs[1])    # a dropped frame: the tracker repeats its last
            return self._last_obs[1]
        X = geometry.perturb(self.world.pose_of(self._tracks[0][1]), self.rng, *self.pose_noise)
        self._last_obs = (t, X)
        return X

    def object_status(self) -> tuple[bool, float]:
        """(seen, age) of the last tracker frame `observe_object` gave: always seen here (a dropped
        frame repeats the last); its age is the time since it was made plus the tracker latency."""
        if self._last_obs is None:
            return True, math.nan
        return True, self.time() - self._last_obs[0] + self.latency

    def _inertia(self) -> None:
        """M and J once per control tick (they change slowly), however often they are asked for."""
        if self._inertia_at != self.steps:
            self.dyn.update_inertia(self._q9)
            self._inertia_at = self.steps

    def _read_state(self) -> None:
        # one pass over the joint states (position, velocity, reaction, torque) into two arrays
        q, dq, _, _ = zip(*pb.getJointStates(self.robot, ALL_JOINTS, physicsClientId=self.client))
        self._q9 = np.fromiter(q, float, len(ALL_JOINTS))
        self._dq9 = np.fromiter(dq, float, len(ALL_JOINTS))
        self.dyn.update(self._q9, self._dq9)
        self._state = None

    def robot_state(self) -> RobotState:
        """The state of the last read, built once per read however often it is asked for (from the
        kinematics of that read: no M or J needed here)."""
        if self._state is None:
            # q, dq: views of this read's arrays (each read makes new ones, none is written to)
            q9, dyn = self._q9, self.dyn
            self._state = RobotState(q9[:ARM_DOF], self._dq9[:ARM_DOF], float(q9[7] + q9[8]),
                                     dyn.tcp_pose().copy(), dyn.tcp_velocity().copy())
        return self._state

    def contact_force(self, what: str) -> float:
        others = [self.object] if what == "object" else [self.ground, *self.fixtures]
        total = 0.0
        for body in others:
            for link in FINGER_LINKS:
                for cp in pb.getContactPoints(self.robot, body, link, -1, physicsClientId=self.client):
                    total += cp[9]
        return total * self.world.force_scale

    def robot_touches(self, body: int, links=None) -> bool:
        """Any robot link (or one of `links`) in contact with `body`."""
        pts = pb.getContactPoints(self.robot, body, physicsClientId=self.client)
        return any(links is None or cp[3] in links for cp in pts)

    # ------------------------------------------------------------------------------ commands
    def command_joint(self, q_target, stiffness=None) -> None:
        law = self._law
        if not isinstance(law, JointImpedance):
            law = self._law = JointImpedance(np.asarray(q_target, dtype=float))
            self._prepared = False
        law.q_target = np.asarray(q_target, dtype=float)
        if stiffness is not None:
            law.stiffness = np.asarray(stiffness, dtype=float)
            law.restiffen()
            self._prepared = False

    def command_cartesian(self, X_WE_target: pin.SE3, stiffness=None, q_null=None) -> None:
        law = self._law
        if not isinstance(law, CartesianImpedance):
            law = self._law = CartesianImpedance(X_WE_target)
            self._prepared = False
        law.X_target = X_WE_target
        if stiffness is not None and stiffness is not law.stiffness:
            stiffness = np.asarray(stiffness, dtype=float)
            changed = not np.array_equal(stiffness, law.stiffness)
            law.stiffness = stiffness       # kept even when equal: the next call's check is `is`
            if changed:
                law.restiffen()
                self._prepared = False
        if (q_null is None) != (law.q_null is None):
            self._prepared = False              # the damping includes the posture term's
        law.q_null = None if q_null is None else np.asarray(q_null, dtype=float)

    def command_gripper(self, width: float, force: float = GRIP_FORCE) -> None:
        half = 0.5 * float(np.clip(width, 0.0, MAX_WIDTH))
        pb.setJointMotorControlArray(self.robot, FINGER_JOINTS, pb.POSITION_CONTROL,
                                     targetPositions=[half, half], forces=[force, force],
                                     positionGains=[0.05, 0.05], physicsClientId=self.client)

    def step(self) -> None:
        c = self.client
        law = self._law
        t0 = perf_counter()
        self._ticks += 1
        if not self._prepared or self._ticks % self.physics.prepare_every == 0:
            self._inertia()
            law.prepare(self.dyn)
            self._prepared = True
        physics = 0.0
        for k in range(self._updates):
            if k:
                self._read_state()
            tau = law.torque(self.dyn, self._q9[:ARM_DOF], self._dq9[:ARM_DOF])
            np.minimum(np.maximum(tau, _TAU_LO, out=tau), TORQUE_LIMIT, out=tau)   # np.clip's wrapper: ~5 us
            pb.setJointMotorControlArray(self.robot, ARM_JOINTS, pb.TORQUE_CONTROL,
                                         forces=tau.tolist(), physicsClientId=c)
            t = perf_counter()
            pb.stepSimulation(physicsClientId=c)
            physics += perf_counter() - t
            self.steps += self._hold
        self._read_state()
        self.physics_seconds += physics
        self.control_seconds += perf_counter() - t0 - physics
        p = self._record_object()
        self.contacts.tick(self.time())
        for observer in self.observers:
            observer(self)
        # the body's COM position: these bounds are metres wide, the COM a few cm from O's origin
        if p[2] < -0.05 or math.hypot(p[0], p[1]) > 1.6:
            raise ObjectKnockedOff(f"object left the workspace: its centre of mass at {np.round(p[:3], 3).tolist()}")
