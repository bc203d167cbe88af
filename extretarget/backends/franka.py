"""A `Backend` on a real Franka (FR3; a Panda with a franky wheel built for its libfranka) via franky,
and on anything that speaks libfranka's protocol (franky-sim, `extretarget robot-sim`).

Control. franky runs the impedance laws at 1 kHz in C++ (`CartesianImpedanceTracker`,
`JointImpedanceTracker`); Python only moves their targets once per `control_dt` (60 Hz, the rate
the primitives were written for). A command picks the tracker (joint or Cartesian); a new tracker
preempts the running one in franky without a stop, and a Cartesian tracker is re-made when the
null-space posture changes (franky fixes a PostureTask's target at construction).

Time. `time()` and the pacing of `step()` follow the robot's own clock (`robot.state.time`): on the
robot that is real time; a libfranka simulator such as franky-sim runs below real time (0.6-0.9x on
a loaded machine), and pacing by the wall clock would run the primitives fast in the robot's time.

Safety (robot.yaml `safety`, `collision`, `relative_dynamics_factor`; see `backends.safety`):
collision thresholds and the dynamics factor are set on connect (franky applies the factor to its
motion generators, not to the impedance trackers this backend streams to: here the TCP setpoint
speed limit is what caps the speed); every target passes the fence, the joint-limit margins and the
TCP speed limit before it reaches franky; refused targets stop the robot.
The pose stream is watched every tick, and between ticks while `step()` waits (every ~1 ms): no
pose of the object younger than `pose_source.max_age` by its capture stamp, or `max_gap` since its
arrival (robot_config says why two), stops the robot. A robot error (a libfranka reflex, a lost
connection) stops the trial with libfranka's reason. Errors are never recovered silently: call
`recover()` (`recover_from_errors`) explicitly.

Stopping: franky's TorqueStopMotion preempts the tracker: a damping-only joint torque law
(gravity compensated by the robot, Coriolis by franky) whose torque may change by at most
MAX_DELTA_TAU per 1 ms tick, the Franka's own torque-rate limit (1000 Nm/s; a faster change is a
reflex on the robot). That limit, not the damping, bounds how fast the arm stops: a joint with
momentum p needs at least 2 sqrt(p / 1000 Nm/s) (the FR3's shoulder at a TCP speed of 0.1 m/s:
30-40 ms). Too much damping makes the rate-limited torque overshoot and ring (STOP_DAMPING says how
it was chosen). `SafetyStop` then ends the trial; the stop record has the times from the last pose
(by its stamp and by its arrival) to the stop and to rest (the TCP below REST_SPEED for REST_HOLD).

Contact. A Franka has one external wrench estimate (`O_F_ext_hat_K`, at the TCP, base frame) where
the simulator separates the fingers' contacts with the object from those with the environment.
`contact_force(what)` returns the magnitude of its force part (less the bias measured at rest on
connect) for both "object" and "env". The primitives cope because each asks in a situation where
only one contact can be what is touched: pull descends onto the object's top face from above (the
first thing the fingers meet is the object; the ground is an object height below) and, while
dragging, watches only for the force vanishing (fingers off the object). No primitive asks for
"env" while touching the object. Which sign libfranka reports is unsettled: only the magnitude is used.

Truth. A robot has no true object pose: outcomes are judged on the observed pose (averaged), and the
trial JSON says so (`judged_on: observed`).
"""

from __future__ import annotations

import logging
import time as _time
from typing import Sequence

import numpy as np
import pinocchio as pin

from ..formats import Scene
from ..formats.robot_config import RobotConfig
from ..hardware import CARTESIAN_STIFFNESS, GRIP_FORCE, POSTURE_STIFFNESS
from .base import RobotState
from .pose_stream import PoseSample, ZmqPoseSource
from ..robot import ArmKinematics
from .safety import SafetyLimits, SafetyStop

log = logging.getLogger(__name__)

#: Joint stiffness of joint-space moves, Nm/rad: half libfranka's joint impedance example gains
#: (600, 600, 600, 600, 250, 150, 50), which that example runs behind a motion generator that keeps
#: the joint errors small. Ours start from an arm still moving (a push's lift straight into a
#: joint-space traverse): the switch leaves the shoulder ~0.1 rad off its target, and a joint
#: oscillating by A at w = sqrt(K / M) needs a torque rate of about K w A, which must stay under the
#: Franka's 1000 Nm/s (MAX_DELTA_TAU). At 600 Nm/rad (FR3 shoulder folded: M = 1.1 kg m^2) the
#: rate limit is reached at A = 0.07 rad; the rate-limited torque then lags and the oscillation
#: grows: on robot-sim joint 2 swung from 0.1 to 1.2 rad in 1.5 s with its target fixed, and in
#: robot-sim Table I trials the arm then left the workspace. At 300 the limit is at A = 0.2 rad:
#: the same move settled to 5 mrad, the TCP dipping 6-19 mm below the line at the switch (29 mm
#: and diverging at 600).
JOINT_STIFFNESS = np.array([300.0, 300.0, 300.0, 300.0, 125.0, 75.0, 25.0])
GRIPPER_SPEED = 0.05               # m/s
#: A grasp that ends wider than this holds something: its weight becomes the payload.
HOLDS_OBJECT_WIDTH = 0.005
#: Joint damping of the stop, Nms/rad. Under the torque-rate limit a joint rings when its damping
#: torque must fall faster than the limit allows as it stops (D / M * tau > 1 Nm/ms), and the
#: coupled shoulder (joint 2) and elbow (joint 4) ring when the lighter elbow stops first: the
#: shoulder's deceleration then swings it backward (measured on franky-sim: joint 4 reversing to
#: -0.10 rad/s, the TCP speeding up again mid-stop). Chosen offline on franky-sim's FR3 MJCF
#: (MuJoCo at 1 ms, the velocity 1 ms or 2 ms old, every third command missed, the rate limit, no
#: joint friction: a Franka compensates it) from the state measured at a watchdog stop (TCP at
#: 0.1 m/s): at rest (< 5 mm/s for 20 ms) 51-63 ms after the stop (86 ms from 0.25 m/s); the
#: former 300/80/30 never settled there (the shoulder and elbow ringing for > 1 s), 150/../15 58.
STOP_DAMPING = np.array([150.0, 300.0, 150.0, 75.0, 15.0, 15.0, 8.0])
MAX_DELTA_TAU = 1.0                # Nm per 1 ms tick: the Franka's torque-rate limit, 1000 Nm/s
#: The stop motion hands over to the robot's own hold once every joint is slower than this (rad/s;
#: franky's 0.02 left the TCP at up to 8 mm/s then, the last state franky reports), or after
#: STOP_MAX_DURATION s (franky's 2 s kept a stop that never got below 0.002 running, and the next
#: tracker waited behind it).
STOP_EPSILON = 0.005
STOP_MAX_DURATION = 0.5
REST_SPEED = 0.005                 # m/s of the TCP: at rest ...
REST_HOLD = 0.03                   # ... for this long (s): a ringing arm passes through zero speed


def _se3(affine) -> pin.SE3:
    return pin.SE3(np.asarray(affine.matrix, dtype=float))


def _affine(X: pin.SE3):
    import franky

    return franky.Affine(np.asarray(X.homogeneous, dtype=float))


class FrankaBackend:
    """A `Backend` on franky. Connects on construction (robot, gripper, pose stream), applies the
    robot.yaml limits, and waits for the first object pose. Use as a context manager: leaving it
    stops the robot, whatever happened."""

    control_dt = 1.0 / 60.0

    def __init__(self, config: RobotConfig, scene: Scene, *, first_pose_timeout: float = 5.0) -> None:
        import franky

        self._franky = franky
        self.config = config
        self.scene = scene
        self.max_age = config.pose_source.max_age
        self.max_gap = config.pose_source.max_gap
        self.speed_limited_ticks = 0
        self.stop_record: dict | None = None            # why and how fast the robot was stopped
        self._tracker = None
        self._kind: str | None = None                   # "joint" | "cartesian"
        self._cmd = None                                # the commanded target (not yet limited)
        self._stiffness = None
        self._posture = None
        self._sent = None                               # the last target sent to franky
        self._grip_cmd: tuple | None = None
        self._grip_future = None
        self._grip_pending_load = False
        self._load = 0.0
        self._last_seen: PoseSample | None = None
        self._newest_seen = True          # whether the newest message saw the object
        self._stopped = False
        self.steps = 0

        realtime = franky.RealtimeConfig.Enforce if config.realtime == "enforce" else franky.RealtimeConfig.Ignore
        self.robot = franky.Robot(config.fci_host, relative_dynamics_factor=config.relative_dynamics_factor,
                                  realtime_config=realtime)
        self.robot.set_collision_behavior(list(config.collision.torque_thresholds),
                                          list(config.collision.force_thresholds))
        # TCP = the project's TCP frame: NE_T_EE = F_T_NE^-1 F_T_TCP (F_T_NE is the hand set in Desk).
        self.kinematics = ArmKinematics(config.model)
        self.F_T_TCP = self.kinematics.robot.X_FT
        F_T_NE = _se3(self.robot.state.F_T_NE)
        self.NE_T_EE = F_T_NE.actInv(self.F_T_TCP)
        self.robot.set_ee(self.NE_T_EE.homogeneous.flatten(order="F").tolist())
        self._set_load(0.0)
        self.limits = SafetyLimits(config.safety, *self._joint_limits(), self.kinematics)
        self.gripper = franky.Gripper(config.gripper)
        name = config.pose_source.object or scene.object.name
        X_WC = config.X_WC.X if config.X_WC is not None else None
        self.poses = ZmqPoseSource(config.pose_source.address, name, X_WC=X_WC)
        self._t0 = self._robot_time()
        self._t_tick = 0.0
        self._read_state()
        self.wrench_bias = self._F_ext.copy()           # at rest, in free space
        self.q_connect = self._state.q.copy()
        try:
            self._wait_first_pose(first_pose_timeout)
        except SafetyStop:
            self.poses.close()
            raise

    # ------------------------------------------------------------------------------ connection
    def _joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """The connected robot's own joint limits (the URDF it serves: FR3 or Panda)."""
        model = pin.buildModelFromXML(self.robot.model_urdf)
        return model.lowerPositionLimit[:7].copy(), model.upperPositionLimit[:7].copy()

    def _wait_first_pose(self, timeout: float) -> None:
        deadline = _time.monotonic() + timeout
        while _time.monotonic() < deadline:
            self._poll_poses()
            if self._last_seen is not None and self._stale() is None:
                return
            _time.sleep(0.005)
        raise SafetyStop(f"pose stream: no fresh pose of '{self.poses.object}' on "
                         f"{self.config.pose_source.address} within {timeout:.0f} s")

    def recover(self) -> bool:
        """libfranka's automatic error recovery, on request only (never called by the backend)."""
        return bool(self.robot.recover_from_errors())

    def close(self) -> None:
        """Stop the robot (graceful torque stop) and let go of the sockets; the gripper keeps its grip
        (the robot connection stays readable: `robot.state`)."""
        try:
            self._end_tracker()
        except Exception as e:      # a lost link: the robot itself stops a motion it no longer hears
            log.warning("stopping the robot: %s: %s", type(e).__name__, e)
        finally:
            self.poses.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ------------------------------------------------------------------------------ observation
    def _robot_time(self) -> float:
        try:
            return self.robot.state.time.to_sec()
        except Exception as e:          # franky raises RuntimeError("Net Exception") once the link is gone
            self._robot_fault(f"{type(e).__name__}: {e}")

    @property
    def workspace(self):
        """robot.yaml's TCP fence (`safety.workspace`): targets outside it are refused."""
        return self.config.safety.workspace

    def time(self) -> float:
        return self._robot_time() - self._t0

    def _read_state(self) -> None:
        try:
            s = self.robot.state
        except Exception as e:
            self._robot_fault(f"{type(e).__name__}: {e}")
        q, dq = np.asarray(s.q, dtype=float), np.asarray(s.dq, dtype=float)
        # The twist from the measured joint velocities (libfranka's O_dP_EE_c is the last
        # *commanded* twist, not defined for torque control on a robot).
        self._state = RobotState(q=q, dq=dq, width=float(self.gripper.width), X_WE=_se3(s.O_T_EE),
                                 v_WE=self.kinematics.tcp_twist(q, dq))
        self._F_ext = np.asarray(s.O_F_ext_hat_K, dtype=float)

    def robot_state(self) -> RobotState:
        return self._state

    def contact_force(self, what: str) -> float:
        """|f| of the one wrench estimate, for "object" and "env" alike (module docstring)."""
        return float(np.linalg.norm(self._F_ext[:3] - self.wrench_bias[:3]))

    def _poll_poses(self) -> None:
        s = self.poses.latest()
        if s is not None:
            self._newest_seen = s.seen
        if s is not None and s.seen and (self._last_seen is None or s.t > self._last_seen.t):
            self._last_seen = s

    def _stale(self) -> str | None:
        """Why the newest pose in which the object was seen is too old, or None: by its capture
        stamp (the publisher's clock: synchronise the PCs) or by its arrival (this PC's clock)."""
        s = self._last_seen
        if s is None:
            return "no pose yet"
        now = _time.time()
        for age, limit, name, since in ((now - s.arrived, self.max_gap, "max_gap", "its arrival"),
                                        (now - s.t, self.max_age, "max_age", "its capture")):
            if age > limit:
                return (f"for {age * 1000:.0f} ms since {since} (limit pose_source.{name} = "
                        f"{limit * 1000:.0f} ms)")
        return None

    def observe_object(self) -> pin.SE3:
        self._watch()
        return self._last_seen.X

    def object_status(self) -> tuple[bool, float]:
        """(seen, age) of the pose `observe_object` gave: whether the newest message saw the object
        (a `seen: false` one leaves the last seen pose in use), and the time since its capture (s,
        on the publisher's clock as stamped)."""
        return self._newest_seen, _time.time() - self._last_seen.t

    # ------------------------------------------------------------------------------ commands
    def command_joint(self, q_target: Sequence[float], stiffness: Sequence[float] | None = None) -> None:
        q = np.asarray(q_target, dtype=float)[:7]
        self._refuse_unless(lambda: self.limits.check_joint_target(q))
        self._set_command("joint", q, JOINT_STIFFNESS if stiffness is None else np.asarray(stiffness, dtype=float), None)

    def command_cartesian(self, X_WE_target: pin.SE3, stiffness: Sequence[float] | None = None,
                          q_null: Sequence[float] | None = None) -> None:
        self._refuse_unless(lambda: self.limits.check_tcp(X_WE_target.translation))
        K = CARTESIAN_STIFFNESS if stiffness is None else np.asarray(stiffness, dtype=float)
        self._set_command("cartesian", X_WE_target.copy(), K,
                          None if q_null is None else np.asarray(q_null, dtype=float)[:7])

    def _refuse_unless(self, check) -> None:
        try:
            check()
        except SafetyStop as e:
            self.halt(e.reason)
            raise

    def _set_command(self, kind: str, target, stiffness, posture) -> None:
        if self._stopped:
            raise SafetyStop(self.stop_record["reason"] if self.stop_record else "robot stopped")
        self._cmd, self._kind_cmd = target, kind
        self._stiffness_cmd, self._posture_cmd = stiffness, posture

    def command_gripper(self, width: float, force: float = GRIP_FORCE) -> None:
        """Closing: franky's grasp (squeezes with `force` on whatever is between the fingers, any
        width from 0 to 8 cm accepted); opening: a move. Asynchronous (a blocking gripper call would
        stall the 60 Hz loop and its watchdog); a command is sent once, not every tick."""
        width = float(np.clip(width, 0.0, self.gripper.max_width or 0.08))
        key = (round(width, 4), round(float(force), 1))
        if key == self._grip_cmd:
            return
        self._grip_cmd = key
        if width < self._state.width - 1e-3:
            self._grip_future = self.gripper.grasp_async(width, GRIPPER_SPEED, float(force),
                                                         epsilon_inner=1.0, epsilon_outer=1.0)
            self._grip_pending_load = True
        else:
            self._grip_future = self.gripper.move_async(width, GRIPPER_SPEED)
            self._grip_pending_load = False
            if self._load:
                self._pause_and_set_load(0.0)

    def _poll_gripper(self) -> None:
        """When a grasp has closed on something, its weight becomes the payload (set_load)."""
        f = self._grip_future
        if f is None or not self._grip_pending_load or not f.wait(0.0):
            return
        self._grip_pending_load = False
        if self._state.width > HOLDS_OBJECT_WIDTH:
            self._pause_and_set_load(float(self.scene.object.mass))

    def _pause_and_set_load(self, mass: float) -> None:
        """libfranka takes set_load only with no motion running: the arm is brought to rest (it is
        still at a grasp or release), the load set, and the next step restarts the tracker."""
        self._end_tracker()
        self._set_load(mass)

    def _set_load(self, mass: float) -> None:
        obj = self.scene.object
        # The held object's centre is about at the TCP; its inertia about the box axes (aligned
        # with the flange, an approximation).
        F_x_C = self.F_T_TCP.translation if mass > 0 else np.zeros(3)
        inertia = pin.Inertia.FromBox(mass, *obj.extents).inertia if mass > 0 else np.zeros((3, 3))
        self.robot.set_load(float(mass), F_x_C.tolist(), inertia.flatten(order="F").tolist())
        self._load = mass

    # ------------------------------------------------------------------------------ the loop
    def step(self) -> None:
        """Send the current (limited) target, then wait until the robot clock reaches the next tick,
        watching the pose stream and the robot meanwhile."""
        if self._stopped:
            raise SafetyStop(self.stop_record["reason"] if self.stop_record else "robot stopped")
        self._poll_gripper()
        self._send()
        t_next = self._t_tick + self.control_dt
        while True:
            self._watch()
            now = self.time()
            if now >= t_next:
                break
            _time.sleep(0.001)
        # After a pause (planning between primitives) start afresh rather than catch up.
        self._t_tick = t_next if now - t_next < self.control_dt else now
        self.steps += 1
        self._read_state()

    def _send(self) -> None:
        if self._cmd is None:
            return
        franky = self._franky
        kind = self._kind_cmd
        posture_changed = (kind == "cartesian" and (
            (self._posture is None) != (self._posture_cmd is None) or
            (self._posture is not None and np.max(np.abs(self._posture - self._posture_cmd)) > 1e-3)))
        if self._tracker is None or kind != self._kind or posture_changed:
            self._start_tracker(kind)
        elif not np.array_equal(self._stiffness_cmd, self._stiffness):
            self._set_gains()
        dt = self.control_dt
        if kind == "cartesian":
            X, slowed = self.limits.limit_pose(self._sent, self._cmd, dt)
            self._tracker.set_target(_affine(X))
        else:
            s = self.limits.limit_joint_step(self._sent, self._cmd, dt)
            slowed = s < 1.0
            X = self._sent + s * (self._cmd - self._sent)
            self._tracker.set_target(X)
        self.speed_limited_ticks += int(slowed)
        self._sent = X

    def _start_tracker(self, kind: str) -> None:
        franky = self._franky
        lo, hi = self.limits.q_lo, self.limits.q_hi
        K = self._stiffness_cmd
        if kind == "cartesian":
            posture = (None if self._posture_cmd is None
                       else franky.PostureTask(self._posture_cmd, POSTURE_STIFFNESS))
            self._tracker = franky.CartesianImpedanceTracker(
                self.robot, gains=franky.CartesianImpedanceGains.diagonal(K), posture_task=posture,
                lower_joint_limits=lo, upper_joint_limits=hi)
            self._sent = self._state.X_WE.copy()
        else:
            self._tracker = franky.JointImpedanceTracker(self.robot, stiffness=K,
                                                         lower_joint_limits=lo, upper_joint_limits=hi)
            self._sent = self._state.q.copy()
        self._kind, self._stiffness, self._posture = kind, K.copy(), self._posture_cmd

    def _set_gains(self) -> None:
        K = self._stiffness_cmd
        if self._kind == "cartesian":
            self._tracker.set_gains(gains=self._franky.CartesianImpedanceGains.diagonal(K))
        else:
            self._tracker.set_gains(stiffness=K)
        self._stiffness = K.copy()

    def _stop_motion(self):
        return self._franky.TorqueStopMotion(damping=STOP_DAMPING, ramp_duration=0.0,
                                             velocity_epsilon=STOP_EPSILON, max_duration=STOP_MAX_DURATION,
                                             max_delta_tau=MAX_DELTA_TAU)

    def _end_tracker(self) -> None:
        """Bring the arm to rest with a damping-only torque law (franky's TorqueStopMotion)."""
        if self._tracker is None:
            return
        tracker, self._tracker, self._kind = self._tracker, None, None
        tracker.stop(self._stop_motion())
        self._wait_rest()

    def _wait_rest(self, timeout: float = 1.0, wall_timeout: float = 10.0) -> tuple[float, float] | None:
        """Wait until the TCP has moved slower than REST_SPEED for REST_HOLD; when it came below
        (wall time, robot time), or None if not within `timeout` s of the robot's clock (a
        simulator may run far below real time) or `wall_timeout` s of the wall clock."""
        wall_deadline = _time.time() + wall_timeout
        robot_deadline = self.robot.state.time.to_sec() + timeout
        since = None
        while _time.time() < wall_deadline:
            s = self.robot.state
            if s.time.to_sec() > robot_deadline:
                break
            v = self.kinematics.tcp_twist(s.q, s.dq)[:3]
            if np.linalg.norm(v) >= REST_SPEED:
                since = None
            elif since is None:
                since = (_time.time(), s.time.to_sec() - self._t0)
            elif _time.time() - since[0] >= REST_HOLD:
                return since
            _time.sleep(0.001)
        return None

    # ------------------------------------------------------------------------------ watchdog
    def _watch(self) -> None:
        if self._stopped:
            raise SafetyStop(self.stop_record["reason"])
        if self._tracker is not None and not self.robot.is_in_control:
            self._robot_fault()
        self._poll_poses()
        stale = self._stale()
        if stale is not None:
            newest = self.poses.latest()
            what = "not seen" if newest is not None and not newest.seen else "no new pose"
            self.halt(f"pose stream: {what} of '{self.poses.object}' {stale}")
            raise SafetyStop(self.stop_record["reason"])

    def _robot_fault(self, reason: str | None = None) -> None:
        """The robot stopped us: the tracker lost control (a reflex: libfranka's exception says why)
        or the link to the robot is gone (`reason`). Recorded, raised, never recovered here."""
        self._tracker, self._kind = None, None
        if reason is None:
            try:
                self.robot.join_motion()
                reason = "the robot left control without an error"
            except Exception as e:     # franky.ControlException and kin: the libfranka reason
                reason = f"{type(e).__name__}: {e}"
            try:
                reason += f"; errors: {self.robot.state.last_motion_errors}"
            except Exception:          # the link may be gone too
                pass
        self._stopped = True
        self.stop_record = {"reason": f"robot error (libfranka): {reason}; "
                                      "not recovered (recover_from_errors only when asked)"}
        raise SafetyStop(self.stop_record["reason"])

    def halt(self, reason: str) -> dict:
        """Stop now: the stop motion preempts the tracker, the arm is brought to rest, and the
        reason is recorded with the times from the last pose (by its capture stamp and by its
        arrival) to the stop being commanded and to rest."""
        if self._stopped:
            return self.stop_record
        t_halt, r_halt = _time.time(), self.time()
        # Where the arm and the object were when it was stopped (a refused target is then traceable
        # to the measured TCP or to the observed object it was computed from).
        at_stop = {"tcp_W": np.round(self._state.X_WE.translation, 4).tolist(),
                   "q": np.round(self._state.q, 4).tolist(),
                   "object_W": None if self._last_seen is None else np.round(self._last_seen.X.translation, 4).tolist()}
        if self._tracker is not None and self.robot.is_in_control:
            self.robot.move(self._stop_motion(), asynchronous=True)
        rest = self._wait_rest()
        if self._tracker is not None:
            self._tracker, self._kind = None, None
            try:
                self.robot.join_motion()
            except Exception as e:      # a stop that faults is reported, not raised over the reason
                log.warning("stopping the tracker: %s", e)
        self._stopped = True
        s = self._last_seen

        def since(t0, t1):
            return None if t0 is None or t1 is None else round(t1 - t0, 4)

        t_rest, r_rest = rest if rest is not None else (None, None)
        t_pose, t_arrived = (s.t, s.arrived) if s is not None else (None, None)
        self.stop_record = {
            "reason": reason,
            "last_pose_to_hold_s": since(t_pose, t_halt),
            "last_pose_to_rest_s": since(t_pose, t_rest),
            "last_arrival_to_hold_s": since(t_arrived, t_halt),
            "last_arrival_to_rest_s": since(t_arrived, t_rest),
            "hold_to_rest_s": since(t_halt, t_rest),
            "hold_to_rest_robot_clock_s": since(r_halt, r_rest),
            # what last_pose_to_rest_s is on a robot, whose clock is real time (a simulator's may
            # run slower: franky-sim at 0.2-0.3x real time on this loaded machine)
            "last_pose_to_rest_robot_clock_s": None if t_pose is None or r_rest is None
            else round(t_halt - t_pose + r_rest - r_halt, 4),
            "clock": ("wall (Unix): last_pose_* from the pose's capture stamp t, last_arrival_* from "
                      "its arrival here; hold = the stop commanded; rest = the TCP below "
                      f"{REST_SPEED * 1000:.0f} mm/s for {REST_HOLD * 1000:.0f} ms; "
                      "*_robot_clock_s: hold -> rest on the robot's clock"),
            **at_stop,
        }
        log.warning("robot stopped: %s", reason)
        return self.stop_record


__all__ = ["FrankaBackend"]
