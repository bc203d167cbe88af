"""π_σ(obs) -> command: what a primitive's policy sees each tick, what it sends back, and its status.

A policy never steps a backend and never owns time: the executor (`execute.Executor`) observes the
backend, hands the `Observation` to `Policy.act`, applies the `Command` it returns and advances the
backend one control period, until the policy's `status` is no longer running. The same policy so
runs in simulation, on robot-sim, on the robot, in the gymnasium env, or on a list of synthetic
observations in a test.

Most primitives here are written as coroutines (`CoroutinePolicy`): a generator that reads the
current tick through a `PolicyIO` and ends each tick with a bare `yield`; `act` resumes it for
exactly one tick. Motions they share (`base.servo`, `base.hold`, ...) are coroutines too, composed
with `yield from`, so a phase of a primitive reads as the sequence it is, while its state between
ticks lives in the generator rather than in a hand-written state machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Generator, Mapping, NamedTuple, Protocol

import numpy as np
import pinocchio as pin

from ..backends.base import RobotState
from ..hardware import GRIP_FORCE


# ------------------------------------------------------------------------------------ commands
# Setpoints are named tuples: built every tick, ~3x cheaper than frozen dataclasses.
class CartesianTarget(NamedTuple):
    """Cartesian impedance setpoint of the TCP, X_WE in W; stiffness: 3 translational N/m then 3
    rotational Nm/rad (None: the backend's current); q_null: the posture the redundant joint motion
    is pulled toward (7 arm joints, rad; None: none)."""
    X_WE: pin.SE3
    stiffness: np.ndarray | None = None
    q_null: np.ndarray | None = None


class JointTarget(NamedTuple):
    """Joint impedance setpoint of the 7 arm joints, rad (stiffness Nm/rad; None: the backend's)."""
    q: np.ndarray
    stiffness: np.ndarray | None = None


class GripperTarget(NamedTuple):
    """Drive the opening toward `width` (m, sum of both fingers), squeezing with at most `force` N."""
    width: float
    force: float = GRIP_FORCE


@dataclass(slots=True)
class Command:
    """One tick's command. `arm` None holds the arm's last setpoint; `gripper` None keeps the
    gripper's. `Command()` is a hold."""
    arm: CartesianTarget | JointTarget | None = None
    gripper: GripperTarget | None = None

    @property
    def kind(self) -> str:
        """"cartesian" | "joint" | "hold" (of the arm; the trace's cmd_kind)."""
        return "hold" if self.arm is None else "cartesian" if isinstance(self.arm, CartesianTarget) else "joint"


# -------------------------------------------------------------------------------- observations
@dataclass(frozen=True, slots=True)
class ObjectObservation:
    """The object pose X_WO as the tracker reports it: `age` s since its frame was captured (NaN if
    the source does not say); `seen` False when the tracker looked and did not find it (X_WO then
    its last estimate)."""
    X_WO: pin.SE3
    seen: bool = True
    age: float = math.nan


class Observation:
    """What a policy sees at one tick: time t (s since the trial started), the control period,
    proprioception (`robot`: q, dq, gripper width, TCP pose X_WE and twist), the observed object
    (`object`) and the contact-force readings the backend offers (`contact_force("object")`: the
    fingers on the object, `"env"`: the fingers on the ground, wall and obstacles; N).

    Built from values (tests, replay) or, by the executor, over a backend (`source`): then each
    reading is taken from the backend the first time it is asked for in the tick, and kept. A tick
    so costs only the readings the policy uses, and a tracker that makes a frame when asked (the sim
    backend's latency and noise model) is asked when the policy looks, as a polled camera would be.
    """

    __slots__ = ("t", "control_dt", "_source", "_robot", "_object", "_forces")

    def __init__(self, t: float, control_dt: float, *, robot: RobotState | None = None,
                 object: ObjectObservation | None = None, forces: Mapping[str, float] | None = None,
                 source: Any = None):
        self.t, self.control_dt, self._source = t, control_dt, source
        self._robot, self._object = robot, object
        self._forces = dict(forces) if forces is not None else None

    @classmethod
    def of_backend(cls, backend) -> "Observation":
        # built every tick: the slots set directly (the keyword __init__ costs a few us a tick)
        obs = cls.__new__(cls)
        obs.t, obs.control_dt, obs._source = backend.time(), backend.control_dt, backend
        obs._robot = obs._object = obs._forces = None
        return obs

    @property
    def robot(self) -> RobotState:
        if self._robot is None:
            self._robot = self._source.robot_state()
        return self._robot

    @property
    def object(self) -> ObjectObservation:
        if self._object is None:
            src = self._source
            X = src.observe_object()
            status = getattr(src, "object_status", None)
            seen, age = status() if status is not None else (True, math.nan)
            self._object = ObjectObservation(X, seen, age)
        return self._object

    @property
    def object_if_read(self) -> ObjectObservation | None:
        """The object observation if it was read this tick (None if nobody asked): what a recorder
        takes without asking the tracker itself."""
        return self._object

    def contact_force(self, what: str) -> float:
        forces = self._forces
        f = None if forces is None else forces.get(what)
        if f is None:
            if self._source is None:
                raise KeyError(f"this observation has no '{what}' contact force reading")
            if forces is None:
                forces = self._forces = {}
            f = forces[what] = self._source.contact_force(what)
        return f


# ----------------------------------------------------------------------------------- policies
@dataclass(frozen=True)
class Status:
    """running, or how the policy ended: succeeded, or failed with a reason (and details)."""
    state: str = "running"                  # "running" | "succeeded" | "failed"
    reason: str | None = None
    detail: dict = field(default_factory=dict)

    @property
    def running(self) -> bool:
        return self.state == "running"

    @property
    def succeeded(self) -> bool:
        return self.state == "succeeded"


RUNNING = Status()


@dataclass
class Outcome:
    """What a policy coroutine returns when it ends."""
    success: bool
    reason: str | None = None
    detail: dict = field(default_factory=dict)

    def status(self) -> Status:
        return Status("succeeded" if self.success else "failed", self.reason, self.detail)


class PrimitiveFailed(RuntimeError):
    """A primitive could not reach its goal; the message says why (ends its policy as failed)."""


class Policy(Protocol):
    """π_σ: goal-conditioned, one tick at a time."""

    def reset(self, task, obs: Observation) -> None:
        """Start on `task` (`base.Task`: G_i, the scene, the contact configuration) at `obs`."""

    def act(self, obs: Observation) -> Command:
        """This tick's command; afterwards `status` says whether the policy goes on."""

    @property
    def status(self) -> Status: ...


class PolicyIO:
    """A policy coroutine's view of the current tick: the readings of `obs` under the names a
    backend gives them, and the `command` being built (the last arm and gripper setpoints given in
    the tick are the ones sent)."""

    __slots__ = ("obs", "command")

    def __init__(self, obs: Observation | None = None):
        self.obs, self.command = obs, Command()

    @property
    def control_dt(self) -> float:
        return self.obs.control_dt

    def time(self) -> float:
        return self.obs.t

    def robot_state(self) -> RobotState:
        return self.obs.robot

    def observe_object(self) -> pin.SE3:
        return self.obs.object.X_WO

    def contact_force(self, what: str) -> float:
        return self.obs.contact_force(what)

    def command_cartesian(self, X_WE_target: pin.SE3, stiffness=None, q_null=None) -> None:
        self.command.arm = CartesianTarget(X_WE_target, stiffness, q_null)

    def command_joint(self, q_target, stiffness=None) -> None:
        self.command.arm = JointTarget(q_target, stiffness)

    def command_gripper(self, width: float, force: float = GRIP_FORCE) -> None:
        self.command.gripper = GripperTarget(width, force)


#: A policy coroutine: yields (nothing) at the end of each tick, returns its Outcome.
Coroutine = Generator[None, None, Any]


class CoroutinePolicy:
    """A `Policy` whose behaviour is the coroutine `run(io, task)` (see the module docstring).
    Subclasses define `run`; `act` resumes it for one tick. A `PrimitiveFailed` raised inside ends
    the policy as failed with its message."""

    status: Status = RUNNING

    def run(self, io: PolicyIO, task) -> Coroutine:
        raise NotImplementedError

    def reset(self, task, obs: Observation) -> None:
        self._io = PolicyIO(obs)
        self._gen = self.run(self._io, task)
        self.status = RUNNING

    def act(self, obs: Observation) -> Command:
        io = self._io
        io.obs = obs
        cmd = io.command = Command()    # a new one: a caller may keep the commands it was given
        try:
            next(self._gen)
        except StopIteration as end:
            self.status = end.value.status() if end.value is not None else Status("succeeded")
        except PrimitiveFailed as e:
            self.status = Status("failed", str(e))
        return cmd


class MotionPolicy(CoroutinePolicy):
    """A policy made of one motion coroutine `make(io)` (e.g. `base.move_robot_to`'s), succeeding
    when it ends; its return value is kept in `value`."""

    def __init__(self, make: Callable[[PolicyIO], Coroutine], name: str = "motion"):
        self.make, self.name, self.value = make, name, None

    def run(self, io: PolicyIO, task) -> Coroutine:
        self.value = yield from self.make(io)
        return Outcome(True)
