"""Algorithm 1 (paper Sec. IV-E, compose_policy) on a backend: `extretarget execute`.

    plan = build_plan(demo, scene)                   (or a saved plan: its goals G_i)
    for each step i:
        x   = the OBSERVED object pose
        q   = retarget_q(σ_i^q, x)                    (re-solved online from what is seen)
        move_robot_to(q)                              (home -> pre-contact waypoint -> contact)
        run π_σi until x ∈ G_i or its time limit      (the primitive's own success check)
        withdraw
    success = the scene's task goal 𝒢 (FORMATS.md `goal`) on the true object pose
              (on a robot, which has none: on the observed pose; `judged_pose`)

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
from .primitives import REGISTRY, push_controller
from .primitives.push import PUSH_KINDS
from .primitives.base import (PrimitiveFailed, Task, hold, ik_posture, move_joints, move_robot_to,
                              observe_mean, pre_contact, retreat)

log = logging.getLogger(__name__)

#: Simulated-time budget of each primitive, s. The designed push is slow near walls and obstacles
#: (it re-contacts carefully) but keeps progressing: 30 s ended 2-4 cm short in a third of avoidance runs.
TIME_LIMITS = {"push": 60.0, "pull": 20.0, "pivot": 20.0, "grasp": 15.0}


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
    trace: a `trace.Trace` that gets one row per control tick and the header (FORMATS.md Trace).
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
        phase = [-1, "move_robot_to"]    # (plan step, primitive) running; -1 while relocating
        if trace is not None:
            trace.meta.update(trace_header(scene_m, plan_m, demo_m, seed, perturb, pose_noise,
                                           backend.control_dt))
            backend.observers.append(_trace_observer(backend, trace, phase))
        if attach is not None:
            attach(backend)
        recorder = None
        if video is not None:
            from .render import Recorder
            recorder = Recorder(backend)
        current = ["task_goal"]          # what runs: a step's primitive, or the task goal's check
        try:
            run_plan(backend, scene_m, plan_m, seed, result, push, push_policy, current=current,
                     ik=None if retargeter is None else retargeter.robot_ik, phase=phase)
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
             ik=None, phase: list | None = None) -> None:
    """Algorithm 1 on any `Backend`, then the task goal; fills `result` (success, or what failed and
    why: a step's primitive, or "task_goal" when every step succeeded but the task goal did not
    hold). `before_step(i, step)` runs before each primitive (--confirm); `current[0]` is kept
    naming what runs, for failures the backend raises from inside a step (a collision, the object
    knocked off). ik: the scene's `RobotIK` if the caller has one (built here otherwise).
    phase: kept as [plan step index, primitive] while a step runs, [-1, "move_robot_to"] while
    relocating (the trace's step and primitive columns)."""
    current = ["task_goal"] if current is None else current
    try:
        _execute(backend, scene, plan, seed, result, push, push_policy, before_step, current, ik, phase)
        current[0] = "task_goal"
        result.success, reason = _task_success(backend, scene, plan)
        if not result.success:
            result.failure_reason, result.failed_primitive = reason, "task_goal"
    except _Failed as e:
        result.failure_reason, result.failed_primitive = e.reason, e.primitive


def judged_pose(backend) -> pin.SE3:
    """The object pose outcomes are judged on: a simulator's true pose (`object_pose`); a robot has
    none, so there the observed pose averaged over 0.3 s with the hand held (TrialResult.judged_on)."""
    truth = getattr(backend, "object_pose", None)
    return truth() if truth is not None else observe_mean(backend)


def _record_contacts(result: TrialResult, summary: dict) -> None:
    result.robot_env_contacts = [ContactStat(**c) for c in summary["robot_env"]]
    result.object_obstacle_contacts = [ContactStat(**c) for c in summary["object_obstacle"]]


def _execute(backend, scene: Scene, plan, seed: int, result: TrialResult, push: str = "designed",
             push_policy: Path | None = None, before_step=None, current: list | None = None,
             ik=None, phase: list | None = None) -> None:
    """The plan's steps; `current[0]` names the running step's primitive, `phase` (if given)
    the step index and primitive, or -1 and "move_robot_to" while relocating."""
    if ik is None:
        from .retarget.robot_ik import RobotIK
        ik = RobotIK(scene)
    home = scene.robot.home_q
    for i, step in enumerate(plan.steps):
        prim = REGISTRY[step.primitive]
        if current is not None:
            current[0] = step.primitive
        log.info("step %d/%d: %s", i + 1, len(plan.steps), step.primitive)
        if before_step is not None:
            before_step(i, step)
        t0 = backend.time()
        if phase is not None:
            phase[:] = [-1, "move_robot_to"]
        X_obs = on_ground(observe_mean(backend), scene)   # robot still: averaged tracker frames
        q = relocate(backend, ik, step, X_obs, seed, home)
        if phase is not None:
            phase[:] = [i, step.primitive]
        task = Task(goal=step.goal, scene=scene, robot_q=q,
                    time_limit=TIME_LIMITS.get(step.primitive, 20.0),
                    posture_at=ik_posture(ik, seed))
        try:
            controller = push_controller(push, push_policy) if step.primitive == "push" else prim.controller()
            out = controller(backend, task)
        except PrimitiveFailed as e:
            out = None
            reason = str(e)
        X = judged_pose(backend)
        pos_err = float(np.linalg.norm(X.translation - step.goal.X.translation))
        rot_err = math.degrees(geometry.rotation_angle(X.rotation, step.goal.X.rotation))
        ok = out is not None and out.success
        reason = (out.reason if out is not None else reason) if not ok else None
        result.steps.append(StepResult(primitive=step.primitive, success=ok, failure_reason=reason,
                                       steps=round((backend.time() - t0) / backend.control_dt),
                                       sim_time=backend.time() - t0, final_pos_err=pos_err,
                                       final_rot_err_deg=rot_err))
        if not ok:
            raise _Failed(step.primitive, reason or "primitive failed")
        if step.primitive != "grasp":
            retreat(backend, up=0.05)


def relocate(backend, ik, step, X_obs: pin.SE3, seed: int, home) -> np.ndarray | None:
    """retarget_q at the observed pose and move_robot_to there (home first); a primitive without
    σ^q starts from home. Returns the contact configuration (None without σ^q)."""
    prim = REGISTRY[step.primitive]
    if prim.robot_object is None:
        move_joints(backend, home)
        return None
    q_seed = None if step.robot_q is None else np.asarray(step.robot_q)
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
    missed = move_robot_to(backend, r.q, q_pre=q_pre, home_q=home, scene=ik.scene)
    if missed is not None:
        raise _Failed(step.primitive, f"move_robot_to: {missed}")
    return r.q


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


def _task_success(backend, scene: Scene, plan) -> tuple[bool, str | None]:
    """The task goal 𝒢 on the judged object pose (`judged_pose`: the true one in simulation;
    FORMATS.md `goal`; default per its rules); a lifted goal is judged over a hold of `hold_s`."""
    goal = task_goal(scene, plan)
    X0 = None
    if isinstance(goal, LiftedGoal):
        X0 = judged_pose(backend)
        hold(backend, goal.hold_s)
    return judge_goal(goal, scene, judged_pose(backend), X_before=X0)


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


# ----------------------------------------------------------------------------------- trace
def trace_header(scene: Scene, plan, demo, seed: int, perturb, pose_noise, control_dt: float) -> dict:
    """The trace's header (FORMATS.md Trace): the scene as drawn, the plan's goals G_i and contact
    configurations σ_i, the robot model, the seed, and what a replay needs to rebuild the world."""
    return {
        "scene": scene.model_dump(mode="json", by_alias=True), "robot_model": scene.robot.model,
        "seed": int(seed), "demo": demo.name, "primitives": [s.primitive for s in plan.steps],
        "goals": [{"primitive": s.primitive, "xyz": list(s.goal.xyz), "quat_xyzw": list(s.goal.quat_xyzw),
                   "pos_tol": s.goal.pos_tol, "rot_tol_deg": s.goal.rot_tol_deg} for s in plan.steps],
        "contacts": [{"object_env": list(s.contacts.object_env), "robot_object": s.contacts.robot_object}
                     for s in plan.steps],
        "perturb": None if perturb.nominal else perturb.as_dict(),
        "pose_noise": [float(pose_noise[0]), float(pose_noise[1])], "control_dt": control_dt,
    }


def _trace_observer(backend, trace, phase: list):
    """A SimBackend observer recording one trace row per control tick (FORMATS.md Trace).

    Stands in for the executor's own per-tick recording (issue: primitives as policies) until that
    lands; it reads the backend from outside: the state before the tick (what the policy saw), the
    control law's target during the tick (joint targets as a TCP pose by forward kinematics), the
    last gripper command, the last tracker frame, and this tick's contact forces. Optional
    columns let a replay reproduce the command exactly: cmd_stiffness (the law's 6 or 7),
    cmd_q_null (7, NaN if none) and cmd_R (the Cartesian target's rotation matrix, row-major: a
    quaternion round trip changes it in the 16th digit, which a grasp amplified to 1.4 cm)."""
    import pybullet as pb

    from .backends.control import CartesianImpedance
    from .backends.sim import FINGER_LINKS
    from .hardware import GRIP_FORCE, MAX_WIDTH
    from .robot import arm_kinematics

    fk = arm_kinematics("panda")
    gripper = [MAX_WIDTH, GRIP_FORCE]           # reset() opened the hand before this wrapper exists
    command_gripper = backend.command_gripper

    def record_gripper(width: float, force: float = GRIP_FORCE) -> None:
        gripper[:] = [float(width), float(force)]
        command_gripper(width, force)

    backend.command_gripper = record_gripper
    nan7, nan9 = np.full(7, np.nan), np.full(9, np.nan)
    env = {backend.ground, *backend.fixtures}
    scale = backend.world.force_scale

    # Poses as xyz + quaternion xyzw by Pinocchio's SE3ToXYZQUAT (a few us; the sign as it gives
    # it): four conversions a tick through geometry.xyz_quat cost a third of the trial's time.
    to7 = pin.SE3ToXYZQUAT
    seen = [None, np.full(7, np.nan)]           # the last tracker report and its xyz + quat

    def state() -> dict:
        s = backend.robot_state()
        tcp, true = to7(s.X_WE), to7(backend.object_pose())
        obs = backend._last_obs                 # (time, pose) of the tracker's last report
        if obs is not None and obs is not seen[0]:
            seen[:] = [obs, to7(obs[1])]
        age = backend.time() - obs[0] + backend.latency if obs is not None else np.nan
        return {"t": backend.time(), "q": s.q.copy(), "dq": s.dq.copy(), "width": s.width,
                "tcp_xyz": tcp[:3], "tcp_quat_xyzw": tcp[3:], "obj_xyz": seen[1][:3],
                "obj_quat_xyzw": seen[1][3:], "obj_seen": obs is not None, "obj_age": age,
                "true_obj_xyz": true[:3], "true_obj_quat_xyzw": true[3:]}

    def stiffness7(k) -> np.ndarray:
        """A law's stiffness as 7 numbers: a joint law's 7, a Cartesian law's 6 and a NaN."""
        out = np.full(7, np.nan)
        k = np.asarray(k, dtype=float).ravel()
        out[:len(k)] = k
        return out

    before = [state()]

    def observe(_backend) -> None:
        law = backend._law
        if isinstance(law, CartesianImpedance):
            kind, X, q_cmd = "cartesian", law.X_target, nan7
            q_null = nan7 if law.q_null is None else law.q_null
            R = X.rotation.ravel()
        else:
            kind, q_cmd, q_null = "joint", np.array(law.q_target, dtype=float), nan7
            X, R = fk.tcp_pose(q_cmd), nan9
        cmd = to7(X)
        f_obj = f_env = 0.0
        for c in pb.getContactPoints(backend.robot, physicsClientId=backend.client):
            if c[2] == backend.object and c[3] in FINGER_LINKS:
                f_obj += c[9]
            elif c[2] in env:
                f_env += c[9]
        trace.record(**before[0], step=phase[0], primitive=phase[1], cmd_kind=kind, cmd_xyz=cmd[:3],
                     cmd_quat_xyzw=cmd[3:], cmd_q=q_cmd, cmd_width=gripper[0], cmd_force=gripper[1],
                     f_object=f_obj * scale, f_env=f_env * scale,
                     cmd_stiffness=stiffness7(law.stiffness), cmd_q_null=q_null, cmd_R=R)
        before[0] = state()

    return observe


__all__ = ["run_trial", "run_plan", "judged_pose", "task_goal", "judge_goal"]
