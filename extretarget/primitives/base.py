"""What a primitive declares (its contact configuration σ, its policy π_σ and default tolerances),
the task its policy is given, and the motion coroutines the policies share (`servo`, `hold`,
`move_robot_to`, ...: `policy.CoroutinePolicy`; each yields at the end of every tick)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pinocchio as pin

from .. import geometry
from ..formats import GoalBall, Scene
from ..hardware import (BLOCKED_LAG, CARTESIAN_STIFFNESS, DESCENT_SPEED, FIXTURE_MARGIN, FIXTURE_SPEED,
                        GRIP_FORCE, MAX_WIDTH, NEAR_GROUND)
from ..robot import arm_kinematics
from .hand_clearance import HandClearance
from .policy import Coroutine, Outcome, Policy, PrimitiveFailed  # noqa: F401  (re-exported)


@dataclass(frozen=True)
class Primitive:
    """A primitive of the library (paper Sec. IV-A): σ = (σ^x, σ^q) and a factory of its policy.

    σ^x (`object_env`) names the object-environment contact requirements of `contacts` that the
    object must meet at the primitive's start and goal (retarget_x); σ^q (`robot_object`) the
    robot-object contact retarget_q solves for at its start (None: the policy makes its own
    contact, as the push does). `from_previous_contact`: the primitive starts from the previous
    primitive's hand contact (e.g. it keeps holding the object): no retreat and no relocation
    before it, and retarget_q is not asked for its start (σ^q then names the contact it keeps).
    `policy(**options)` builds a fresh `policy.Policy` for one run.
    """
    name: str
    object_env: tuple[str, ...]
    robot_object: str | None
    policy: Callable[..., Policy] = field(compare=False)
    description: str = ""
    # Default ε-ball of the goal G_i this primitive is asked to reach (m, deg).
    pos_tol: float = 0.02
    rot_tol_deg: float = 15.0
    time_limit: float = 20.0            # s of (simulated) time its policy gets
    from_previous_contact: bool = False
    source: str = "built-in"            # or the plugin distribution that provides it


def ik_posture(ik, seed: int = 0) -> Callable[[pin.SE3], np.ndarray | None]:
    """`Task.posture_at` from retarget_q (`ik`: the scene's `retarget.robot_ik.RobotIK`, built by
    the caller: primitives sit below the retargeting): the 'top' configuration at X_WO backed off
    7 cm up (a collision-free configuration hovering over the object)."""

    def posture(X_WO: pin.SE3) -> np.ndarray | None:
        r = ik.solve("top", X_WO, seed=seed)
        if not r.success:
            return None
        a = ik.approach(r.q, X_WO, distance=0.07, seed=seed)
        return np.asarray(a.q[:7]) if a.success else None

    return posture


@dataclass
class Task:
    """One step of a plan as its policy sees it."""

    goal: GoalBall                      # G_i
    scene: Scene                        # environment E and object O (geometry only)
    robot_q: np.ndarray | None = None   # retarget_q result (7 arm + width), if the primitive has σ^q
    time_limit: float = 20.0            # s of (simulated) time before giving up
    # An arm posture for working close to the object at a given pose (e.g. retarget_q's 'top'
    # configuration there), for primitives without σ^q whose contacts move (push).
    posture_at: Callable[[pin.SE3], np.ndarray | None] | None = None
    # The robot's TCP fence (`Backend.workspace`: `min`, `max` in W, m), None where there is none:
    # the poses a policy chooses (a push's re-contacts) stay inside it (`hardware.in_reach`).
    workspace: object | None = None

    @property
    def posture(self) -> np.ndarray:
        """Arm posture for the null space of Cartesian moves: the retargeted q, else home."""
        q = self.robot_q if self.robot_q is not None else self.scene.robot.home_q
        return np.asarray(q, dtype=float)[:7]


def top_height(X_WO: pin.SE3, obj) -> float:
    """Height (m) of the highest corner of the object `obj` (an ObjectSpec) at pose X_WO."""
    return float(geometry.transform_points(X_WO, obj.corners_O)[:, 2].max())


def hand_down(x_axis_W) -> np.ndarray:
    """Rotation of a TCP pointing straight down whose x axis is the horizontal direction given."""
    # y = z × x with z = -e_z, written out: np.cross and np.column_stack cost ~40 us per call here
    n = math.sqrt(x_axis_W[0] * x_axis_W[0] + x_axis_W[1] * x_axis_W[1])
    c, s = x_axis_W[0] / n, x_axis_W[1] / n
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])


_FLIP_XY = np.array([-1.0, -1.0, 1.0])     # columns of a rotation turned 180 deg about its z


def nearest_hand_yaw(R_target: np.ndarray, R_now: np.ndarray, q7: float | None = None,
                     q7_range: tuple[float, float] | None = None) -> np.ndarray:
    """The target, or the target turned 180 deg about its z (the hand is symmetric), whichever is
    closer to the current hand orientation (so the wrist never spins half a turn). Given the wrist
    joint's angle q7 and its range, the closer one that keeps joint 7 in range: a turn of the hand
    about its z turns joint 7 by as much, and nearest turns alone wound an FR3's joint 7 into its
    limit over a long push."""
    # The closer of two rotations is the one with the larger trace of R_now^T R (the angle is
    # arccos((trace - 1) / 2)); turning by 180 deg about z flips the sign of the x and y columns'
    # share of that trace, so the flipped target is closer iff that share is negative.
    flipped = R_target * _FLIP_XY
    near, far = (flipped, R_target) if float((R_now[:, :2] * R_target[:, :2]).sum()) < 0.0 else (R_target, flipped)
    if q7 is not None:
        lo, hi = q7_range
        for R in (near, far):
            if lo <= q7 + pin.log3(R_now.T @ R)[2] <= hi:
                return R
    return near


def servo(io, X_target: pin.SE3, *, tol: float = 0.005, max_time: float = 3.0,
          speed: float = 0.25, stiffness=None, q_null=None, until=None) -> Coroutine:
    """Move the TCP to `X_target` along a straight line at `speed` m/s (Cartesian impedance), then
    wait until within `tol`. Returns whether it arrived (or `until(state)` fired) in `max_time`.
    A line down to near the ground comes down at DESCENT_SPEED at most (the impedance's overshoot)."""
    X0 = io.robot_state().X_WE
    dist = float(np.linalg.norm(X_target.translation - X0.translation))
    drop = float(X0.translation[2] - X_target.translation[2])
    if X_target.translation[2] < NEAR_GROUND and drop > 0.0:
        speed = min(speed, DESCENT_SPEED * dist / drop)
    ang = float(np.linalg.norm(pin.log3(X0.rotation.T @ X_target.rotation)))
    duration = max(dist / speed, ang / 1.5, io.control_dt)
    t0 = io.time()
    # per tick: loop invariants hoisted, math.dist (numpy's norm wrapper costs ~3 us here)
    K = CARTESIAN_STIFFNESS if stiffness is None else stiffness
    p_target = X_target.translation
    at_end = False                                  # the end of the line commanded: held from then on
    while True:
        t = io.time() - t0
        s = min(t / duration, 1.0)
        s = s * s * (3.0 - 2.0 * s)                 # smooth start and stop
        if not at_end:
            io.command_cartesian(pin.SE3.Interpolate(X0, X_target, s), stiffness=K, q_null=q_null)
            at_end = s >= 1.0
        yield
        if until is not None and until(io.robot_state()):
            return True
        if s >= 1.0 and math.dist(io.robot_state().X_WE.translation, p_target) < tol:
            return True
        if t > duration + max_time:
            return False


def descend(io, X_to: pin.SE3, clear: HandClearance, *, q_null=None, speed: float = 0.3, tol: float = 0.008,
            max_time: float = 0.3) -> Coroutine:
    """Down the straight line to X_to, as `servo` does (at `speed`, within `tol` in `max_time`),
    except where the hand passes a fixture's top within FIXTURE_MARGIN (by the scene's model of it):
    from a centimetre short of there (reached at DESCENT_SPEED at most) until the hand is beside
    the fixture (its clearance stops falling), at FIXTURE_SPEED, stopping where the hand stops
    following the line (BLOCKED_LAG above it: it rests on a fixture that stands nearer than
    modelled). Returns whether it got down."""
    X0 = io.robot_state().X_WE
    n = max(1, math.ceil(float(np.linalg.norm(X_to.translation - X0.translation)) / 0.01))
    line = [pin.SE3.Interpolate(X0, X_to, k / n) for k in range(n + 1)]
    ds = [clear.distance(X) for X in line]
    near = next((k for k in range(n + 1) if ds[k] < FIXTURE_MARGIN), None)
    if near is not None:
        past = next(k for k in range(near, n + 1) if ds[k] <= min(ds[k:]) + 0.002)
        if near > 1:
            # a centimetre short: the impedance overshoots the line's end by ~1 cm at this speed
            yield from servo(io, line[near - 1], tol=0.008, speed=min(speed, DESCENT_SPEED), max_time=0.3,
                             q_null=q_null)
        X_a, X_b = io.robot_state().X_WE, line[min(past + 1, n)]
        ticks = max(1, math.ceil(float(np.linalg.norm(X_b.translation - X_a.translation))
                                 / (FIXTURE_SPEED * io.control_dt)))
        for k in range(1, ticks + 1):
            X = pin.SE3.Interpolate(X_a, X_b, k / ticks)
            io.command_cartesian(X, q_null=q_null)
            yield
            X_WE = io.robot_state().X_WE
            if X_WE.translation[2] - X.translation[2] > BLOCKED_LAG:
                io.command_cartesian(X_WE, q_null=q_null)       # rest where it stopped
                yield
                return False
    yield from servo(io, X_to, tol=tol, speed=speed, max_time=max_time, q_null=q_null)
    return True


def hold(io, seconds: float) -> Coroutine:
    """Keep the current commands for a while (settling)."""
    for _ in range(max(1, round(seconds / io.control_dt))):
        yield


def gripper_to(io, width: float, force: float = GRIP_FORCE, max_time: float = 1.5) -> Coroutine:
    """Command the gripper and wait until the fingers stop moving; returns the width reached."""
    io.command_gripper(width, force)
    last = io.robot_state().width
    t0 = io.time()
    still = 0
    while io.time() - t0 < max_time:
        yield
        w = io.robot_state().width
        still = still + 1 if abs(w - last) < 2e-4 else 0
        last = w
        if still >= 5:
            break
    return last


def retreat(io, up: float = 0.08, back_W=None, speed: float = 0.2, q_null=None) -> Coroutine:
    """Lift the TCP off the object (and back along `back_W`), keeping the hand orientation."""
    X = io.robot_state().X_WE
    p = X.translation + np.array([0.0, 0.0, up])
    if back_W is not None:
        p = p + np.asarray(back_W, dtype=float)
    yield from servo(io, pin.SE3(X.rotation, p), tol=0.02, max_time=1.0, speed=speed, q_null=q_null)


def move_joints(io, q_target, *, speed: float = 1.2, tol: float = 0.02, max_time: float = 3.0,
                tcp_pose: Callable[[np.ndarray], pin.SE3] | None = None) -> Coroutine:
    """Joint-impedance move along a straight joint-space line (peak joint speed `speed` rad/s).
    Given the arm's kinematics (`tcp_pose`), the TCP comes down at DESCENT_SPEED at most while it is
    less than NEAR_GROUND above the ground, as `servo` does: a joint move down to a pre-contact
    waypoint 3 mm above an obstacle lagged 3 mm at 0.15 m/s and pressed the hand on it at 80 N."""
    q0 = io.robot_state().q
    q_target = np.asarray(q_target, dtype=float)[:7]
    dq = q_target - q0
    duration = max(float(np.max(np.abs(dq))) * 1.5 / speed, io.control_dt)
    if tcp_pose is not None:
        duration = max(duration, _descent_duration(tcp_pose, q0, dq))
    t0 = io.time()
    at_end = False                                  # q_target commanded: held from then on
    while True:
        t = io.time() - t0
        s = min(t / duration, 1.0)
        if not at_end:
            io.command_joint(q0 + (s * s * (3.0 - 2.0 * s)) * dq)
            at_end = s >= 1.0
        yield
        if s >= 1.0 and np.max(np.abs(io.robot_state().q - q_target)) < tol:
            return True
        if t > duration + max_time:
            return False


def _descent_duration(tcp_pose, q0: np.ndarray, dq: np.ndarray, samples: int = 41) -> float:
    """The shortest duration of move_joints' smoothstep q0 -> q0 + dq that keeps the TCP's descent
    at DESCENT_SPEED or slower where it is below NEAR_GROUND (s = 3u^2 - 2u^3, ds/du = 6u(1-u))."""
    u = np.linspace(0.0, 1.0, samples)
    s = u * u * (3.0 - 2.0 * u)
    z = np.array([tcp_pose(q0 + k * dq).translation[2] for k in s])
    dz_du = np.gradient(z, u)
    low = (z < NEAR_GROUND) & (dz_du < 0.0)
    return float(np.max(-dz_du[low])) / DESCENT_SPEED if low.any() else 0.0


#: How far the pre-contact waypoint backs off from the contact along the approach normal, m (the
#: authors' vicinity ray first; closer where that is not collision-free, e.g. an obstacle behind).
APPROACH_DISTANCES = (0.07, 0.05, 0.035)


#: m the hand keeps from the fixtures at the pre-contact waypoint and along move_robot_to's
#: joint-space line to it (a line that comes closer is replaced by a move across above and down):
#: the joint move's few mm of tracking error (waypoints RobotIK admitted 0.5-2 mm into obstacle 3
#: pressed on it at 21-36 N; at 1 cm, waypoints 6-7 mm clear that had worked were refused).
RELOCATION_CLEARANCE = 0.003


def pre_contact(ik, q, X_WO: pin.SE3, seed: int = 0):
    """retarget_q's configuration q backed off along the approach normal (RobotIK.approach), at the
    largest of APPROACH_DISTANCES that is collision-free with the hand RELOCATION_CLEARANCE from
    every fixture (RobotIK's check admits touching); None if none is."""
    clear, fk = None, arm_kinematics(ik.scene.robot.model)
    for d in APPROACH_DISTANCES:
        r = ik.approach(q, X_WO, distance=d, seed=seed)
        if not r.success:
            continue
        clear = clear or HandClearance(ik.scene, width=float(r.q[7]) if len(r.q) > 7 else MAX_WIDTH)
        if clear.distance(fk.tcp_pose(r.q[:7])) >= RELOCATION_CLEARANCE:
            return r.q
    return None


#: Finger-object force at which a guarded approach has met the object, N (the pull's touch force).
TOUCH_FORCE = 2.0
#: How much wider than planned an open hand comes down again after a finger landed on the object, m.
REOPEN = 0.02


def move_robot_to(io, q_goal, *, q_pre, home_q, scene: Scene, drop: float = 0.10) -> Coroutine:
    """Collision-free relocation to a contact configuration (the paper's move_robot_to).

    Joint impedance along joint-space lines, as the authors do, to the home configuration and to
    the pre-contact waypoint `q_pre` (retarget_q's configuration backed off along the approach
    normal, collision-free: `pre_contact`); then in to `q_goal` (7 arm joints + gripper
    width) along the straight Cartesian line of the approach normal with the posture held at
    q_goal, slowly, so the fingers never sweep sideways into the object: a guarded approach
    (`approach_contact`), which ends on the contact where the true object is not the planned one.
    Without a pre-contact waypoint (none collision-free along the approach normal, e.g. an
    obstacle right behind the contact) the hand comes down vertically instead: Cartesian moves
    from home to `drop` m above the contact and straight down to it, posture held at q_goal.
    A joint-space line from home to the waypoint can sweep the hand through an obstacle beside the
    contact: where the hand would come within RELOCATION_CLEARANCE of a fixture on it, the hand
    moves across at the home height and straight down onto the waypoint instead, if that path is
    clear (Cartesian, posture held at q_pre).
    `scene`: its fixtures, and its arm's kinematics (which put the Cartesian stretches' ends).
    Returns None if every waypoint was reached (the contact: made), else which one was missed and
    by how much (it goes on to the next waypoint either way, as before, so the caller decides).
    """
    tcp_pose = arm_kinematics(scene.robot.model).tcp_pose
    q_goal = np.asarray(q_goal, dtype=float)
    width = float(q_goal[7]) if len(q_goal) > 7 else MAX_WIDTH
    io.command_gripper(width)
    missed = []

    def joints(name, q):
        if not (yield from move_joints(io, q, tcp_pose=tcp_pose)):
            err = float(np.max(np.abs(io.robot_state().q - np.asarray(q)[:7])))
            missed.append(f"{name} not reached ({np.degrees(err):.1f} deg off)")

    yield from joints("home", home_q)
    X_goal = tcp_pose(q_goal[:7])
    if q_pre is not None:
        q_pre = np.asarray(q_pre, dtype=float)[:7]
        X_from = tcp_pose(q_pre)
        clear = HandClearance(scene, width=width)
        X_home = tcp_pose(np.asarray(home_q, dtype=float)[:7])
        X_over = pin.SE3(X_from.rotation, np.append(X_from.translation[:2], X_home.translation[2]))
        # joint-line samples ~2 cm apart along the TCP's chord (a 12-sample line skipped past a corner)
        samples = max(12, int(np.ceil(np.linalg.norm(X_from.translation - X_home.translation) / 0.02)))
        if clear.joint_line_clear(home_q, q_pre, RELOCATION_CLEARANCE, samples) or \
                min(clear.path_distance(X_home, X_over), clear.path_distance(X_over, X_from)) < RELOCATION_CLEARANCE:
            yield from joints("pre-contact waypoint", q_pre)
        else:
            yield from servo(io, X_over, q_null=q_pre, tol=0.02, speed=0.3)
            if not (yield from servo(io, X_from, q_null=q_pre, tol=0.01, speed=0.3)):
                err = float(np.linalg.norm(io.robot_state().X_WE.translation - X_from.translation))
                missed.append(f"pre-contact waypoint not reached from above ({err * 1e3:.1f} mm off)")
    else:
        X_from = pin.SE3(X_goal.rotation, X_goal.translation + np.array([0.0, 0.0, drop]))
        if not (yield from servo(io, X_from, q_null=q_goal[:7], tol=0.01, speed=0.3)):
            err = float(np.linalg.norm(io.robot_state().X_WE.translation - X_from.translation))
            missed.append(f"point above the contact not reached ({err * 1e3:.1f} mm off)")
    miss = yield from approach_contact(io, X_from, X_goal, q_goal[:7], width)
    if miss is not None:
        missed.append(miss)
    return "; ".join(missed) or None


def approach_contact(io, X_from: pin.SE3, X_goal: pin.SE3, q_null, width: float, *,
                     tol: float = 0.004, speed: float = 0.08) -> Coroutine:
    """The last, guarded stretch of move_robot_to: from X_from in to the contact pose X_goal along
    the straight line, stopping where the fingers feel the object (`contact_force("object")`).

    A closed hand (`width` ~ 0: the 'top' and 'antipodal' contacts) that meets the object before
    X_goal has made its contact there: the true object is bigger than the catalogue's, or stands
    nearer than the tracker saw it; it stops on it. One that reaches X_goal without a touch stops
    there, as planned (those primitives close the last gap themselves, guarded).
    An open hand (the 'grasp' contact) must come down around the object: a finger that meets it on
    the way (a wider true object, a pose estimate off by millimetres) backs off to X_from, opens
    REOPEN wider and comes down again, once (the grasp then re-centres on the observed object).
    Returns None when the contact is made, else why not."""
    touching = lambda s: io.contact_force("object") > TOUCH_FORCE
    for attempt in range(2):
        yield from servo(io, X_goal, tol=tol, speed=speed, max_time=1.0, q_null=q_null, until=touching)
        X = io.robot_state().X_WE
        err = float(np.linalg.norm(X.translation - X_goal.translation))
        touched = touching(None)
        if err < tol or (touched and width < 0.005):
            if touched:
                io.command_cartesian(X, stiffness=CARTESIAN_STIFFNESS, q_null=q_null)   # stop on it
            return None
        if not touched or attempt or width >= MAX_WIDTH:
            break
        yield from servo(io, X_from, tol=0.01, speed=speed, max_time=1.0, q_null=q_null)
        width = min(MAX_WIDTH, width + REOPEN)
        yield from gripper_to(io, width)
    what = "a finger on the object" if touched else "no touch"
    return f"contact not reached ({err * 1e3:.1f} mm off, {what})"


@dataclass
class Progress:
    """Progress toward G_i: stalled when the error (in units of the tolerances) has not dropped by
    `step` for `seconds`."""
    seconds: float
    since: float
    least: float = math.inf
    step: float = 0.25

    def stalled(self, err: float, t: float) -> bool:
        if err < self.least - self.step:
            self.least, self.since = err, t
            return False
        return t - self.since > self.seconds


class PoseFilter:
    """Exponential smoothing of the tracked object pose with time constant `tau` (s): a moving
    object's estimate for decisions that tracker noise would otherwise flip every frame. Lags a
    moving object by about its speed times tau."""

    def __init__(self, tau: float = 0.08):
        self.tau = tau
        self._X: pin.SE3 | None = None
        self._t = 0.0

    def __call__(self, io) -> pin.SE3:
        X, t = io.observe_object(), io.time()
        if self._X is None:
            self._X = X
        else:
            self._X = pin.SE3.Interpolate(self._X, X, 1.0 - math.exp(-(t - self._t) / self.tau))
        self._t = t
        return self._X


def observe_frames(io, seconds: float = 0.3) -> Coroutine:
    """The tracker's object poses over the next `seconds` (commands held), one per new frame."""
    frames = [io.observe_object()]
    for _ in range(max(1, round(seconds / io.control_dt))):
        yield
        X = io.observe_object()
        if X is not frames[-1]:
            frames.append(X)
    return frames


def mean_pose(frames: list[pin.SE3]) -> pin.SE3:
    """The mean of object poses (positions averaged, rotations by their chordal mean)."""
    from scipy.spatial.transform import Rotation

    p = np.mean([X.translation for X in frames], axis=0)
    R = Rotation.from_matrix(np.stack([X.rotation for X in frames])).mean().as_matrix()
    return pin.SE3(R, p)


def observe_mean(io, seconds: float = 0.3) -> Coroutine:
    """The object pose averaged over the tracker frames of the next `seconds` (commands held):
    a still object's estimate with the tracker's frame-to-frame noise averaged out."""
    return mean_pose((yield from observe_frames(io, seconds)))


def surely_within(goal: GoalBall, frames: list[pin.SE3], z: float = 2.0) -> bool:
    """Is the mean of `frames` inside the goal ball shrunk by z standard errors of that mean (from
    the frames' spread)? With a noise-free tracker and the object at rest: `goal.contains`."""
    from ..geometry import rotation_angle

    X = mean_pose(frames)
    n = len(frames)
    d = np.array([X.translation - F.translation for F in frames])
    a = np.array([math.degrees(rotation_angle(X.rotation, F.rotation)) for F in frames])
    sem_p = float(np.sqrt((d ** 2).sum() / max(n - 1, 1) / n))
    sem_r = float(np.sqrt((a ** 2).sum() / max(n - 1, 1) / n))
    return (float(np.linalg.norm(X.translation - goal.X.translation)) <= goal.pos_tol - z * sem_p and
            math.degrees(rotation_angle(X.rotation, goal.X.rotation)) <= goal.rot_tol_deg - z * sem_r)


def confirmed_in(io, goal: GoalBall, X_hold: pin.SE3, stiffness, posture) -> Coroutine:
    """Hold the hand still at X_hold and confirm on an averaged estimate (the object at rest) that
    it is inside the goal with a margin for tracker noise: how push and pull decide they are done."""
    io.command_cartesian(X_hold, stiffness=stiffness, q_null=posture)
    return (yield from settled_in(io, goal, 0.25))


def settled_in(io, goal: GoalBall, seconds: float) -> Coroutine:
    """Whether the object, observed for `seconds` with the commands held, is inside the goal: its
    mean pose within 0.85 of the tolerances, and surely inside given the spread of the tracker's
    frames (`surely_within`; the fixed margin alone accepted means 3-6 mm off the true pose under
    5 mm tracker noise, and the push or pull ended outside G_i)."""
    frames = yield from observe_frames(io, seconds)
    return within(goal, mean_pose(frames), 0.85) and surely_within(goal, frames)


def within(goal: GoalBall, X: pin.SE3, fraction: float = 1.0) -> bool:
    """X inside the goal ball shrunk to `fraction` of its tolerances (a margin for noise)."""
    from ..geometry import rotation_angle

    return (float(np.linalg.norm(X.translation - goal.X.translation)) <= fraction * goal.pos_tol and
            np.degrees(rotation_angle(X.rotation, goal.X.rotation)) <= fraction * goal.rot_tol_deg)
