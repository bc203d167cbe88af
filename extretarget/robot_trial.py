"""`extretarget execute --backend franka`: Algorithm 1 on a Franka (or its libfranka stand-in).

    connect (robot.yaml: FCI, gripper, pose stream, limits)  ->  plan for the robot model named there
    --dry-run:  every motion move_robot_to would command, checked by the same limits, printed;
                nothing is sent (the joints are read before and after: unchanged)
    otherwise:  execute.run_plan on the FrankaBackend (--confirm: Enter before each primitive)

Whatever ends a trial early (a safety stop, a libfranka error, Ctrl-C, any exception) stops the
robot (leaving the backend's context) and is recorded in the trial: `aborted: true`, the reason, and
the stop record. Outcomes are judged on the observed pose (`judged_on: observed`).
"""

from __future__ import annotations

import logging
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np
import pinocchio as pin

from .formats import Scene, TrialResult, load_demo, load_plan, load_scene
from .hardware import GRIP_FORCE
from .formats.robot_config import RobotConfig, load_robot_config

log = logging.getLogger(__name__)


def scene_for_robot(scene: Scene, model: str) -> Scene:
    """The scene with the robot model that will run the plan (retarget_q's kinematics and limits):
    the one place the model is chosen."""
    return scene.with_robot_model(model)


# ----------------------------------------------------------------------------------- dry run
@dataclass
class Motion:
    kind: str                  # "joint" | "cartesian" | "gripper"
    start: list
    end: list
    duration: float            # s the helper would take


@dataclass
class DryRunBackend:
    """A kinematic stand-in that the executor drives the motion coroutines (move_robot_to,
    move_joints, servo, retreat) on instead of the robot: every target is checked by the robot backend's limits and then
    reached at once; nothing is sent. Setpoints are grouped into motions (each helper starts from
    rest, so a zero-length setpoint step starts a new one)."""

    robot: object                                    # the connected FrankaBackend (read only)
    motions: list[Motion] = field(default_factory=list)

    def __post_init__(self):
        s = self.robot.robot_state()
        self.control_dt = self.robot.control_dt
        self.workspace = self.robot.workspace
        self._t = 0.0
        self._q, self._X, self._width = s.q.copy(), s.X_WE.copy(), s.width
        self._new = True

    def time(self) -> float:
        return self._t

    def observe_object(self) -> pin.SE3:
        return self.robot.observe_object()

    def robot_state(self):
        from .backends.base import RobotState

        return RobotState(q=self._q.copy(), dq=np.zeros(7), width=self._width, X_WE=self._X.copy(),
                          v_WE=np.zeros(6))

    def contact_force(self, what: str) -> float:
        return 0.0

    def _record(self, kind: str, start, end) -> None:
        if np.allclose(np.asarray(start, dtype=float), np.asarray(end, dtype=float), atol=1e-9):
            self._new = True                 # a helper starting (or waiting) at rest
            return
        m = self.motions[-1] if self.motions else None
        if m is not None and m.kind == kind and not self._new:
            m.end, m.duration = list(end), m.duration + self.control_dt
        else:
            self.motions.append(Motion(kind, list(start), list(end), self.control_dt))
        self._new = False

    def command_joint(self, q_target, stiffness=None) -> None:
        q = np.asarray(q_target, dtype=float)[:7]
        self.robot.limits.check_joint_target(q)
        X = self.robot.kinematics.tcp_pose(q)
        self._record("joint", np.round(self._q, 4).tolist(), np.round(q, 4).tolist())
        self._q, self._X = q, X

    def command_cartesian(self, X_WE_target: pin.SE3, stiffness=None, q_null=None) -> None:
        self.robot.limits.check_tcp(X_WE_target.translation)
        self._record("cartesian", np.round(self._X.translation, 4).tolist(),
                     np.round(X_WE_target.translation, 4).tolist())
        self._X = X_WE_target.copy()

    def command_gripper(self, width: float, force: float = GRIP_FORCE) -> None:
        if abs(width - self._width) > 1e-4:
            self.motions.append(Motion("gripper", [round(self._width, 4)], [round(float(width), 4)], 0.0))
            self._width = float(width)

    def step(self) -> None:
        self._t += self.control_dt


def dry_run(backend, scene: Scene, plan, seed: int, say: Callable[[str], None]) -> dict:
    """Every motion the plan's relocations would command (retarget_q at the observed pose for the
    first step, at the plan's expected start pose for the later ones: the primitives, closed loops
    on the moving object, are not run), each checked by the limits; the robot's joints are read
    before and after to show that nothing moved."""
    from .backends.safety import SafetyStop
    from .execute import Executor, on_ground, relocate
    from .primitives.base import observe_mean, retreat
    from .retarget.robot_ik import RobotIK

    q_before = np.asarray(backend.robot.state.q, dtype=float)
    dry = DryRunBackend(backend)
    ex = Executor(dry)
    ik = RobotIK(scene)
    refused = None
    for i, step in enumerate(plan.steps):
        X = on_ground(ex.drive(observe_mean(ex.io)) if i == 0 else step.start.X, scene)
        n = len(dry.motions)
        try:
            relocate(ex, ik, step, X, seed, scene.robot.home_q)
        except SafetyStop as e:
            refused = e.reason
        for m in dry.motions[n:]:
            say(f"  step {i + 1} move_robot_to: {m.kind:9s} {m.start} -> {m.end}  ({m.duration:.1f} s)")
        say(f"  step {i + 1} {step.primitive}: closed loop toward G_i {np.round(step.goal.xyz, 3).tolist()} "
            f"(not run in a dry run)")
        if refused:
            say(f"  REFUSED: {refused}")
            break
        if step.primitive != "grasp":
            n = len(dry.motions)
            ex.drive(retreat(ex.io, up=0.05))
            for m in dry.motions[n:]:
                say(f"  step {i + 1} retreat:       {m.kind:9s} {m.start} -> {m.end}")
    q_after = np.asarray(backend.robot.state.q, dtype=float)
    change = float(np.max(np.abs(q_after - q_before)))
    say(f"dry run: {len(dry.motions)} motions, nothing sent; joints changed by {change:.2e} rad")
    return {"motions": [m.__dict__ for m in dry.motions], "refused": refused,
            "max_joint_change_rad": change, "q_before": q_before.tolist(), "q_after": q_after.tolist()}


# ----------------------------------------------------------------------------------- a trial
def run_robot_trial(demo: Path, scene: Path, robot: Path | RobotConfig, *, object: str | None = None,
                    seed: int = 0, retarget_x: bool = True, push: str = "designed",
                    plan: Path | None = None, push_policy: Path | None = None, dry_run_only: bool = False,
                    confirm: Callable[[int, object], None] | None = None,
                    say: Callable[[str], None] = print, trace=None) -> TrialResult:
    """One trial of `demo` retargeted onto `scene` on the robot robot.yaml names (module docstring).
    Bad input (files, options) raises FormatError / ValueError; everything else is a TrialResult.
    trace: a `trace.Trace` recording every control tick (the sim's columns; true poses NaN)."""
    from .backends.franka import FrankaBackend
    from .backends.safety import SafetyStop
    from .execute import run_plan
    from .primitives.push import PUSH_KINDS
    from .retarget.plan import Infeasible, build_plan

    if push not in PUSH_KINDS:
        raise ValueError(f"push controller {push!r} is not available (available: {', '.join(PUSH_KINDS)})")
    t_wall = time.perf_counter()
    cfg = robot if isinstance(robot, RobotConfig) else load_robot_config(robot)
    demo_m = load_demo(demo)
    scene_m = load_scene(scene)
    if object is not None:
        scene_m = scene_m.with_object(object)
    scene_m = scene_for_robot(scene_m, cfg.model)
    result = TrialResult(scene=str(scene), demo=str(demo), object=scene_m.object.name, task=demo_m.name,
                         backend="franka", retarget_x=retarget_x, seed=seed, push=push, success=False,
                         judged_on="observed")
    current = {"step": None}

    def before_step(i, step):
        current["step"] = step.primitive
        if confirm is not None:
            confirm(i, step)

    try:
        plan_m = (load_plan(plan, cfg.model, robot="the robot", fix=" (robot.yaml model): plan for it")
                  if plan is not None else build_plan(demo_m, scene_m, retarget_x=retarget_x, seed=seed))
    except Infeasible as e:
        result.failure_reason, result.failed_primitive = f"infeasible plan: {e}", e.primitive
        return result
    backend = None
    try:
        with FrankaBackend(cfg, scene_m) as backend:
            if dry_run_only:
                result.dry_run = dry_run(backend, scene_m, plan_m, seed, say)
                result.failure_reason = ("dry run: " + result.dry_run["refused"] if result.dry_run["refused"]
                                         else "dry run: nothing executed")
                return result
            try:
                run_plan(backend, scene_m, plan_m, seed, result, push, push_policy, before_step, trace=trace)
            finally:
                result.sim_time = backend.steps * backend.control_dt   # s of control ticks
    except SafetyStop as e:
        _aborted(result, e.reason, current["step"])
    except KeyboardInterrupt:
        _aborted(result, "aborted by the operator (Ctrl-C); robot stopped", current["step"])
    except Exception as e:             # any other error: the robot is stopped, the trial says why
        # The traceback as text: a kept exception would keep the backend (and its connections) alive.
        log.error("trial aborted:\n%s", traceback.format_exc())
        _aborted(result, f"aborted: {type(e).__name__}: {e}", current["step"])
    finally:
        if backend is not None:
            result.safety_stop = backend.stop_record
        result.wall_time = time.perf_counter() - t_wall
    return result


def _aborted(result: TrialResult, reason: str, primitive: str | None) -> None:
    result.success, result.aborted = False, True
    result.failure_reason, result.failed_primitive = reason, primitive


__all__ = ["run_robot_trial", "dry_run", "DryRunBackend", "scene_for_robot"]
