"""The interface primitives drive: observe, command, advance time.

Controllers (`extretarget.primitives.*`) talk only to a `Backend`, never to a simulator, so the same
closed-loop code drives a real Franka: `sim.SimBackend` (PyBullet) and `franka.FrankaBackend`
(franky + a ZeroMQ pose stream) implement it. All poses are `pin.SE3` in the world frame W (robot base).
A simulator may also offer `object_pose()`, the true X_WO; `execute.judged_pose` judges outcomes on
it where it exists and on the averaged observed pose where it does not (a robot).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol, Sequence

import numpy as np
import pinocchio as pin

from ..hardware import GRIP_FORCE


class RobotState(NamedTuple):
    """Proprioception at one tick (a named tuple: built every control tick, ~4x cheaper than a
    frozen dataclass). Read-only: a backend may hand out views of its own state arrays."""
    q: np.ndarray          # (7,) arm joints, rad
    dq: np.ndarray         # (7,) arm joint velocities, rad/s
    width: float           # gripper opening (sum of both fingers), m
    X_WE: pin.SE3          # TCP pose (between the fingertips, `panda_grasptarget`)
    v_WE: np.ndarray       # (6,) TCP twist, linear then angular, world-aligned


class Backend(Protocol):
    """A robot + object world advanced one control period at a time."""

    control_dt: float      # s per `step()`
    # The TCP fence (robot.yaml `safety.workspace`: `min`, `max` in W, m) the backend refuses
    # targets outside, None if it has none; the executor hands it to the policies (`Task.workspace`).
    workspace: object | None

    def time(self) -> float:
        """Time since the last reset, s."""

    def observe_object(self) -> pin.SE3:
        """The perceived object pose X_WO (a tracker's estimate: may be noisy and late)."""

    def robot_state(self) -> RobotState:
        """Proprioception (exact on a real robot too)."""

    def command_joint(self, q_target: Sequence[float], stiffness: Sequence[float] | None = None) -> None:
        """Joint impedance setpoint (7 arm joints); held until the next command."""

    def command_cartesian(self, X_WE_target: pin.SE3, stiffness: Sequence[float] | None = None,
                          q_null: Sequence[float] | None = None) -> None:
        """Cartesian impedance setpoint of the TCP (stiffness: 3 translational N/m, 3 rotational
        Nm/rad); `q_null` is the posture the redundant joint motion is pulled toward."""

    def command_gripper(self, width: float, force: float = GRIP_FORCE) -> None:
        """Drive the gripper opening toward `width` (m), squeezing with at most `force` (N)."""

    def step(self) -> None:
        """Advance one control period (apply the current commands)."""

    def contact_force(self, what: str) -> float:
        """Magnitude of the normal force (N) between the fingers and `what` ("object" or "env").
        On a real robot an estimate from the joint torque sensors; used to detect touch."""
