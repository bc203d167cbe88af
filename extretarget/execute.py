"""Algorithm 1 (paper Sec. IV-E, compose_policy) on a backend: `extretarget execute`.

    plan = build_plan(demo, scene)                   (or a saved plan: its goals G_i)
    for each step i:
        x   = the OBSERVED object pose
        q   = retarget_q(σ_i^q, x)                    (re-solved online from what is seen)
        move_robot_to(q)                              (home -> pre-contact waypoint -> contact)
        run π_σi until x ∈ G_i or its time limit      (the primitive's own success check)
        withdraw                                      (not before a primitive that keeps the contact)
    success = the scene's task goal 𝒢 (FORMATS.md `goal`) on the true object pose
              (on a robot, which has none: on the observed pose; `judged_pose`)

`Executor` is the one control loop under all of it: each tick it observes the backend, lets the
running policy (a primitive's π_σ, `primitives.policy.Policy`) or motion (relocation, withdrawal)
act on that observation, sends the command and steps the backend; `--trace` records those ticks.

Every outcome is a `formats.TrialResult`: infeasible plans, unreachable goals, an object knocked off
the table or a primitive that times out give `success: false` with the reason and the failing
primitive, never an exception. Also failures (the paper's assumptions, Sec. III): move_robot_to not
reaching its waypoints (reason "move_robot_to: ..."), and any robot link pressing on the ground, wall
or an obstacle above 20 N (a collision, naming link and body: a real Franka's reflex stops there);
below that the contacts' peak force and time are recorded, as is the object striking an obstacle.
A task goal that fails after every step succeeded is attributed to "task_goal". Bad input
(unreadable files, unknown options) raises FormatError / ValueError as everywhere else.
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

from . import geometry
from .formats import (ContactStat, LiftedGoal, PoseGoal, RegionGoal, Scene, StepResult, TrialResult,
                      load_demo, load_plan, load_scene)
from .primitives import REGISTRY
from .primitives.base import Task, hold, ik_posture, move_joints, move_robot_to, observe_mean, pre_contact, retreat
from .primitives.policy import CartesianTarget, Command, Observation, PolicyIO, Status
from .primitives.push import PUSH_KINDS

log = logging.getLogger(__name__)

#: s a policy may run past its task's time limit before the executor ends it: every primitive
#: watches its own limit from when its main phase starts; this is the backstop for the phases
#: around it (approach, retreat, settling) and for a plugin that never ends.
GRACE_S = 30.0


class Executor:
    """The one control loop (Algorithm 1's inner loop): observe the backend, let the running policy
    or motion act on the observation, send its command, advance the backend one control period.

    Only the executor steps a backend. `run(policy, task)` runs a `policy.Policy` until its status
    is no longer running (or its time limit and GRACE_S have passed); `drive(coroutine)` runs one
    of the motion coroutines of `primitives.base` written against `self.io` (relocation, retreat,
    settling) and returns its value. The backend's own safety (the sim's contact monitor and
    workspace check, the robot's pose watchdog and fences) acts inside its `step` and raises there.
    With a `trace` (`trace.Trace`), every tick's observation and command is recorded; `label` and
    `step_index` name what runs (the trace's primitive and step columns)."""

    def __init__(self, backend, *, trace=None, tcp_pose=None):
        self.backend, self.trace = backend, trace
        self.io = PolicyIO(Observation.of_backend(backend))
        self.label, self.step_index = "move_robot_to", -1
        # for the trace: forward kinematics of joint targets, and what the arm and gripper hold
        self._tcp_pose, self._arm, self._grip = tcp_pose, None, None
        self._seen, self._kind = None, "hold"

    @property
    def obs(self) -> Observation:
        return self.io.obs

    def resync(self) -> None:
        """Observe anew (after the backend was reset from outside the loop)."""
        self.io.obs = Observation.of_backend(self.backend)

    def run(self, policy, task: Task, time_limit: float | None = None) -> Status:
        """Run `policy` on `task` from the current tick until it ends; its final status."""
        limit = task.time_limit if time_limit is None else time_limit
        end = self.io.obs.t + limit + GRACE_S
        policy.reset(task, self.io.obs)
        while True:
            self._send(policy.act(self.io.obs))
            status = policy.status
            if not status.running:
                return status
            if self.io.obs.t > end:
                return Status("failed", f"{self.label}: still running {limit + GRACE_S:.0f} s after it "
                                        f"started (time limit {limit:.0f} s)")
            self._advance()

    def drive(self, coroutine):
        """Run a motion coroutine written against `self.io` to its end; its return value."""
        cmd = self.io.command           # one object, cleared once sent
        while True:
            try:
                next(coroutine)
            except StopIteration as end:
                self._send(cmd)
                cmd.arm = cmd.gripper = None
                return end.value
            self._send(cmd)
            cmd.arm = cmd.gripper = None
            self._advance()

    def _send(self, cmd: Command) -> None:
        b, arm, grip = self.backend, cmd.arm, cmd.gripper
        if arm is not None:
            if type(arm) is CartesianTarget:
                b.command_cartesian(arm.X_WE, stiffness=arm.stiffness, q_null=arm.q_null)
                self._kind = "cartesian"
            else:
                b.command_joint(arm.q, stiffness=arm.stiffness)
                self._kind = "joint"
            self._arm = arm
        if grip is not None:
            b.command_gripper(grip.width, grip.force)
            self._grip = grip

    def _advance(self) -> None:
        if self.trace is not None:
            self._record(self._kind)
        self._kind = "hold"
        self.backend.step()
        self.io.obs = Observation.of_backend(self.backend)

    def _record(self, kind: str) -> None:
        """One trace row per control tick, before the step: the tick's observation as the policy saw
        it (the object as last read by a policy: the recorder never asks the tracker itself), and
        the commands the step applies (`kind`: whether this tick sent a new arm target)."""
        obs, nan3, nan4, nan7 = self.io.obs, [math.nan] * 3, [math.nan] * 4, [math.nan] * 7
        r = obs.robot
        self._seen = obs.object_if_read or self._seen
        seen = self._seen
        truth = getattr(self.backend, "object_pose", None)
        X_true = truth() if truth is not None else None
        arm, grip = self._arm, self._grip
        if arm is None:
            X_cmd, q_cmd = None, nan7
        elif type(arm) is CartesianTarget:
            X_cmd, q_cmd = arm.X_WE, nan7
        else:
            q_cmd = np.asarray(arm.q, dtype=float)[:7]
            X_cmd = self._tcp_pose(q_cmd) if self._tcp_pose is not None else None
        self.trace.record(
            t=obs.t, step=self.step_index, primitive=self.label, q=r.q, dq=r.dq, width=r.width,
            tcp_xyz=r.X_WE.translation, tcp_quat_xyzw=geometry.matrix_quat(r.X_WE.rotation),
            obj_xyz=seen.X_WO.translation if seen else nan3,
            obj_quat_xyzw=geometry.matrix_quat(seen.X_WO.rotation) if seen else nan4,
            obj_seen=bool(seen.seen) if seen else False, obj_age=seen.age if seen else math.nan,
            true_obj_xyz=X_true.translation if X_true is not None else nan3,
            true_obj_quat_xyzw=geometry.matrix_quat(X_true.rotation) if X_true is not None else nan4,
            cmd_kind=kind, cmd_xyz=X_cmd.translation if X_cmd is not None else nan3,
            cmd_quat_xyzw=geometry.matrix_quat(X_cmd.rotation) if X_cmd is not None else nan4, cmd_q=q_cmd,
            cmd_width=grip.width if grip is not None else math.nan,
            cmd_force=grip.force if grip is not None else math.nan,
            f_object=obs.contact_force("object"), f_env=obs.contact_force("env"),
            **_exact_command(arm))


_NAN7, _NAN9 = np.full(7, np.nan), np.full(9, np.nan)


def _exact_command(arm) -> dict:
    """Optional trace columns (FORMATS.md: new optional columns may be added) with which a replay
    (`generate --replay`) sends each arm command exactly as it was sent: cmd_stiffness (the given
    6 or 7 values, NaN-padded; all NaN: none given, the law kept its own), cmd_q_null (7, NaN:
    none) and cmd_R (the Cartesian target's rotation matrix, row-major: a quaternion round trip
    changes it in the 16th digit, which a grasp amplified to 1.4 cm)."""
    k, q_null, R = _NAN7, _NAN7, _NAN9
    if arm is not None:
        if arm.stiffness is not None:
            k = np.full(7, np.nan)
            stiff = np.asarray(arm.stiffness, dtype=float).ravel()
            k[:len(stiff)] = stiff
        if type(arm) is CartesianTarget:
            R = arm.X_WE.rotation.ravel().copy()
            if arm.q_null is not None:
                q_null = np.asarray(arm.q_null, dtype=float)
    return {"cmd_stiffness": k, "cmd_q_null": q_null, "cmd_R": R}


class _Failed(Exception):
    def __init__(self, primitive: str | None, reason: str):
        super().__init__(reason)
        self.primitive, self.reason = primitive, reason


_DEMOS: dict[Path, tuple] = {}


def _stat(path: Path) -> tuple[int, int]:
    st = path.stat()
    return st.st_mtime_ns, st.st_size


def _load_demo_once(path: Path):
    """`load_demo`, kept per process while the demo file and its demo scene are unchanged: a
    worker runs many trials of one demo, and parsing its trajectory cost ~0.1 s per trial."""
    key = Path(path).resolve()
    hit = _DEMOS.get(key)
    try:
        if hit is not None and hit[0] == _stat(key) and hit[1] == _stat(hit[2]):
            return hit[3]
    except OSError:
        pass                       # gone or unreadable: load_demo names the problem
    demo = load_demo(path)
    scene_path = key.parent / demo.scene
    _DEMOS[key] = (_stat(key), _stat(scene_path), scene_path, demo)
    return demo


def trial_scene(scene: Path, *, object: str | None = None, seed: int = 0,
                start_jitter: tuple[float, float] = (0.0, 0.0), variant: dict | None = None) -> Scene:
    """The scene a trial runs on: the scene file with `object`, the drawn scene-family member
    `variant` (`families.apply_variant`) and the seeded start jitter (see `run_trial`). Every
    backend of a suite trial runs this scene, so a trial key means one scene on each."""
    scene_m = load_scene(scene)
    if object is not None:
        scene_m = scene_m.with_object(object)
    if variant:
        from .families import apply_variant
        scene_m = apply_variant(scene_m, variant)
    if any(start_jitter):
        rng = np.random.default_rng([seed, 1])       # a stream apart from the perception noise's
        scene_m = scene_m.with_moved_start(rng.uniform(-start_jitter[0], start_jitter[0], 2),
                                           np.radians(rng.uniform(-start_jitter[1], start_jitter[1])))
    return scene_m


def run_trial(demo: Path, scene: Path, *, object: str | None = None, seed: int = 0,
              retarget_x: bool = True, pose_noise: tuple[float, float] = (0.0, 0.0),
              push: str = "designed", plan: Path | None = None, video: Path | None = None,
              gui: bool = False, start_jitter: tuple[float, float] = (0.0, 0.0),
              push_policy: Path | None = None, perturb=None, variant: dict | None = None,
              trace=None, attach=None) -> TrialResult:
    """Run one trial of `demo` retargeted onto `scene` in simulation (see the module docstring).

    start_jitter (m, deg): the object is placed up to this far (uniformly, in x and y) and turned up
    to this much from the scene's initial pose, drawn from `seed` (like a person putting the object
    down for each hardware trial); 0 keeps the scene's pose exactly. push_policy: the learned push's
    policy file (default: the shipped one). perturb: model error of the simulated world
    (`backends.perturb.Perturbation`, its dict, or `--perturb` text); its tracker noise, if set,
    replaces pose_noise. variant: a drawn scene-family member (`families.apply_variant`).
    trace: a `trace.Trace` that records every control tick (its header: `trace_header`).
    attach(backend): called once the simulated world exists (e.g. cameras joining its observers)."""
    from .backends.contact_monitor import COLLISION_FORCE, RobotCollision
    from .backends.perturb import Perturbation
    from .backends.sim import ObjectKnockedOff, SimBackend
    from .retarget.plan import Infeasible, Retargeter

    if isinstance(perturb, str):
        perturb = Perturbation.parse(perturb)
    elif isinstance(perturb, dict):
        perturb = Perturbation.from_dict(perturb)
    perturb = perturb or Perturbation()
    if perturb.noise is not None:
        pose_noise = perturb.noise

    if push not in PUSH_KINDS:
        raise ValueError(f"push controller {push!r} is not available (available: {', '.join(PUSH_KINDS)})")
    t_wall = time.perf_counter()
    demo_m = _load_demo_once(demo)
    scene_m = trial_scene(scene, object=object, seed=seed, start_jitter=start_jitter, variant=variant)
    result = TrialResult(scene=str(scene), demo=str(demo), object=scene_m.object.name,
                         task=demo_m.name, retarget_x=retarget_x, seed=seed,
                         pose_noise=[float(pose_noise[0]), float(pose_noise[1])], push=push,
                         start_jitter=[float(start_jitter[0]), float(start_jitter[1])],
                         success=False, perturb=None if perturb.nominal else perturb.as_dict(),
                         variant=variant or None,
                         scene_drawn=scene_m.model_dump(mode="json", by_alias=True) if variant else None)
    # one retargeter per trial: its RobotIK (robot model, collision world) serves the plan and
    # the online retargeting in _execute
    retargeter = Retargeter(scene_m) if plan is None else None
    try:
        plan_m = load_plan(plan, scene_m.robot.model) if plan is not None else retargeter.plan(
            demo_m, retarget_x=retarget_x, seed=seed)
    except Infeasible as e:
        result.failure_reason, result.failed_primitive = f"infeasible plan: {e}", e.primitive
        result.wall_time = time.perf_counter() - t_wall
        return result

    with SimBackend(scene_m, seed=seed, pose_noise=pose_noise, gui=gui, perturb=perturb,
                    collision_force=COLLISION_FORCE, visuals=video is not None) as backend:
        if attach is not None:
            attach(backend)
        recorder = None
        if video is not None:
            from .render import Recorder
            recorder = Recorder(backend)
        current = ["task_goal"]          # what runs: a step's primitive, or the task goal's check
        try:
            run_plan(backend, scene_m, plan_m, seed, result, push, push_policy, current=current,
                     ik=None if retargeter is None else retargeter.robot_ik, trace=trace)
        except ObjectKnockedOff as e:
            result.failure_reason, result.failed_primitive = f"object knocked off: {e}", current[0]
        except RobotCollision as e:
            result.failure_reason, result.failed_primitive = f"collision: {e}", current[0]
            result.collision = ContactStat(a=e.link, b=e.body, peak_force=e.force, time=e.t)
        _record_contacts(result, backend.contacts.summary())
        result.sim_time = backend.time()
        if recorder is not None and recorder.frames:
            recorder.save(video)
    result.wall_time = time.perf_counter() - t_wall
    log.info("trial %s: %s", "succeeded" if result.success else "failed",
             result.failure_reason or f"{len(result.steps)} steps")
    return result


def run_plan(backend, scene: Scene, plan, seed: int, result: TrialResult, push: str = "designed",
             push_policy: Path | None = None, before_step=None, current: list | None = None,
             ik=None, trace=None) -> None:
    """Algorithm 1 on any `Backend`, then the task goal; fills `result` (success, or what failed and
    why: a step's primitive, or "task_goal" when every step succeeded but the task goal did not
    hold). `before_step(i, step)` runs before each primitive (--confirm); `current[0]` is kept
    naming what runs, for failures the backend raises from inside a step (a collision, the object
    knocked off). ik: the scene's `RobotIK` if the caller has one (built here otherwise). trace: a
    `trace.Trace` to record every tick into (its header is filled here)."""
    from .robot import arm_kinematics

    current = ["task_goal"] if current is None else current
    if trace is not None:
        trace.meta.update(trace_header(scene, plan, seed))
    ex = Executor(backend, trace=trace, tcp_pose=arm_kinematics(scene.robot.model).tcp_pose)
    try:
        _execute(ex, scene, plan, seed, result, push, push_policy, before_step, current, ik)
        current[0] = ex.label = "task_goal"
        result.success, reason = _task_success(ex, scene, plan)
        if not result.success:
            result.failure_reason, result.failed_primitive = reason, "task_goal"
    except _Failed as e:
        result.failure_reason, result.failed_primitive = e.reason, e.primitive


def trace_header(scene: Scene, plan, seed: int) -> dict:
    """What a trace's reader needs besides its rows (FORMATS.md Trace): the scene as run, the plan's
    goals G_i and contact configurations, the robot model, the seed."""
    return {"scene": scene.model_dump(mode="json", by_alias=True), "robot_model": scene.robot.model,
            "seed": seed, "demo": plan.demo, "primitives": [s.primitive for s in plan.steps],
            "goals": [{"primitive": s.primitive, "xyz": [float(v) for v in s.goal.X.translation],
                       "quat_xyzw": [float(v) for v in geometry.matrix_quat(s.goal.X.rotation)],
                       "pos_tol": s.goal.pos_tol, "rot_tol_deg": s.goal.rot_tol_deg} for s in plan.steps],
            "contacts": [s.contacts.model_dump(mode="json") for s in plan.steps]}


def judged_pose(ex: Executor) -> pin.SE3:
    """The object pose outcomes are judged on: a simulator's true pose (`object_pose`); a robot has
    none, so there the observed pose averaged over 0.3 s with the hand held (TrialResult.judged_on)."""
    truth = getattr(ex.backend, "object_pose", None)
    return truth() if truth is not None else ex.drive(observe_mean(ex.io))


def _record_contacts(result: TrialResult, summary: dict) -> None:
    result.robot_env_contacts = [ContactStat(**c) for c in summary["robot_env"]]
    result.object_obstacle_contacts = [ContactStat(**c) for c in summary["object_obstacle"]]


def _execute(ex: Executor, scene: Scene, plan, seed: int, result: TrialResult, push: str = "designed",
             push_policy: Path | None = None, before_step=None, current: list | None = None,
             ik=None) -> None:
    """The plan's steps; `current[0]` names the running step's primitive."""
    if ik is None:
        from .retarget.robot_ik import RobotIK
        ik = RobotIK(scene)
    home = scene.robot.home_q
    dt = ex.backend.control_dt
    q = None
    for i, step in enumerate(plan.steps):
        prim = REGISTRY[step.primitive]
        if current is not None:
            current[0] = step.primitive
        log.info("step %d/%d: %s", i + 1, len(plan.steps), step.primitive)
        if before_step is not None:
            before_step(i, step)
        t0 = ex.obs.t
        ex.label, ex.step_index = "move_robot_to", -1
        if not prim.from_previous_contact:
            # robot still: averaged tracker frames
            X_obs = on_ground(ex.drive(observe_mean(ex.io)), scene)
            q = relocate(ex, ik, step, X_obs, seed, home)
        ex.label, ex.step_index = step.primitive, i
        task = Task(goal=step.goal, scene=scene, robot_q=q, time_limit=prim.time_limit,
                    posture_at=ik_posture(ik, seed), workspace=getattr(ex.backend, "workspace", None))
        options = {"kind": push, "network": push_policy} if step.primitive == "push" else {}
        status = ex.run(prim.policy(**options), task)
        X = judged_pose(ex)
        pos_err = float(np.linalg.norm(X.translation - step.goal.X.translation))
        rot_err = math.degrees(geometry.rotation_angle(X.rotation, step.goal.X.rotation))
        ok = status.succeeded
        reason = None if ok else status.reason
        result.steps.append(StepResult(primitive=step.primitive, success=ok, failure_reason=reason,
                                       steps=round((ex.obs.t - t0) / dt), sim_time=ex.obs.t - t0,
                                       final_pos_err=pos_err, final_rot_err_deg=rot_err))
        if not ok:
            raise _Failed(step.primitive, reason or "primitive failed")
        holding = i + 1 < len(plan.steps) and REGISTRY[plan.steps[i + 1].primitive].from_previous_contact
        if step.primitive != "grasp" and not holding:
            ex.label, ex.step_index = "move_robot_to", -1
            ex.drive(retreat(ex.io, up=0.05))


#: s of tracker frames averaged before a relocation is tried again (0.3 s the first time).
RELOCATE_RETRY_OBSERVE_S = 1.0


def relocate(ex: Executor, ik, step, X_obs: pin.SE3, seed: int, home) -> np.ndarray | None:
    """retarget_q at the observed pose and move_robot_to there (home first); a primitive without
    σ^q starts from home. Returns the contact configuration (None without σ^q)."""
    prim = REGISTRY[step.primitive]
    if prim.robot_object is None:
        ex.drive(move_joints(ex.io, home))
        return None
    q_seed = None if step.robot_q is None else np.asarray(step.robot_q)
    for attempt in range(2):
        # A contact configuration with a collision-free way in along the approach normal; other
        # seeds if the first has none; else move_robot_to comes down on it from above.
        for k in range(3):
            r = ik.solve(prim.robot_object, X_obs, seed=seed + k, q_seed=q_seed if k == 0 else None)
            q_pre = pre_contact(ik, r.q, X_obs, seed=seed) if r.success else None
            if q_pre is not None:
                break
        if not r.success:
            raise _Failed(step.primitive, f"retarget_q: no '{prim.robot_object}' contact at the "
                                          f"observed pose ({r.failed}, residual {r.best_residual:.1f})")
        missed = ex.drive(move_robot_to(ex.io, r.q, q_pre=q_pre, home_q=home, scene=ik.scene))
        if missed is None:
            return r.q
        if attempt:
            raise _Failed(step.primitive, f"move_robot_to: {missed}")
        # Missed once (e.g. a finger on a box nearly as wide as the open hand: the 0.3 s estimate
        # a few mm off under tracker noise): up off the object, a longer look, and again.
        ex.drive(retreat(ex.io, up=0.05))
        X_obs = on_ground(ex.drive(observe_mean(ex.io, RELOCATE_RETRY_OBSERVE_S)), ik.scene)
        q_seed = r.q


def on_ground(X: pin.SE3, scene: Scene, max_tilt_deg: float = 10.0) -> pin.SE3:
    """A tracked pose of an object resting on a face, refined onto the ground (as the authors
    refine every tracker pose "on table"): the face exactly down, the box touching the ground.
    Tracker noise otherwise tilts the contact configurations retarget_q computes (an approach
    ray into the ground). Poses farther than `max_tilt_deg` from resting are left alone."""
    from scipy.spatial.transform import Rotation

    R = X.rotation
    i = int(np.argmax(np.abs(R[2, :])))
    axis = R[:, i] * np.sign(R[2, i])
    if geometry.resting_tilt_deg(R) > max_tilt_deg:
        return X
    R_fix, _ = Rotation.align_vectors([[0.0, 0.0, 1.0]], [axis])
    R_new = R_fix.as_matrix() @ R
    c = X.act(np.asarray(scene.object.center_O, dtype=float))
    X_new = pin.SE3(R_new, c - R_new @ np.asarray(scene.object.center_O, dtype=float))
    X_new.translation[2] = geometry.rest_height(R_new, scene.object.corners_O)
    return X_new


def _task_success(ex: Executor, scene: Scene, plan) -> tuple[bool, str | None]:
    """The task goal 𝒢 on the judged object pose (`judged_pose`: the true one in simulation;
    FORMATS.md `goal`; default per its rules); a lifted goal is judged over a hold of `hold_s`."""
    goal = task_goal(scene, plan)
    X0 = None
    if isinstance(goal, LiftedGoal):
        X0 = judged_pose(ex)
        ex.drive(hold(ex.io, goal.hold_s))
    return judge_goal(goal, scene, judged_pose(ex), X_before=X0)


def task_goal(scene: Scene, plan=None):
    """The task goal 𝒢 of `scene` (FORMATS.md `goal`): its own, else lifted after a final grasp,
    else the plan's last goal G_n. A scene without a goal needs the plan."""
    if scene.goal is not None:
        return scene.goal
    if plan is None:
        raise ValueError(f"scene {scene.name!r} has no task goal: its default comes from the plan")
    last = plan.steps[-1]
    return LiftedGoal(kind="lifted") if last.primitive == "grasp" else last.goal


def judge_goal(goal, scene: Scene, X: pin.SE3, X_before: pin.SE3 | None = None) -> tuple[bool, str | None]:
    """Whether the true object pose X meets `goal` (from `task_goal`), and why not. A lifted object
    counts at its lower height of X and X_before (the pose before a hold), if given."""
    if isinstance(goal, LiftedGoal):
        z = X.translation[2] if X_before is None else min(X.translation[2], X_before.translation[2])
        lift = z - geometry.rest_height(X.rotation, scene.object.corners_O)
        if lift >= goal.height:
            return True, None
        return False, f"task goal: object lifted {lift * 100:.1f} cm, needs {goal.height * 100:.0f} cm"
    if isinstance(goal, RegionGoal):
        c = X.act(np.asarray(scene.object.center_O, dtype=float))
        if np.all(c >= goal.min) and np.all(c <= goal.max):
            return True, None
        return False, f"task goal: object centre {np.round(c, 3).tolist()} outside the region"
    if isinstance(goal, PoseGoal):
        pos = float(np.linalg.norm(X.translation - np.asarray(goal.xyz)))
        rot = 0.0
        if goal.yaw_deg is not None:
            yaw = math.degrees(math.atan2(X.rotation[1, 0], X.rotation[0, 0]))
            rot = abs((yaw - goal.yaw_deg + 180.0) % 360.0 - 180.0)
        if pos <= goal.pos_tol and rot <= goal.rot_tol_deg:
            return True, None
        return False, f"task goal: {pos * 100:.1f} cm, {rot:.0f} deg from the goal pose"
    if goal.contains(X):
        return True, None
    return False, "task goal: final pose outside the last goal"


__all__ = ["Executor", "run_trial", "trial_scene", "run_plan", "judged_pose", "task_goal", "judge_goal"]
