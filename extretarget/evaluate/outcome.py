"""What every harness records of one controller run, judged on the true object pose."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import geometry


@dataclass(kw_only=True)
class TrialOutcome:
    success: bool
    reason: str | None
    pos_err: float          # m, true object pose to the goal
    rot_err_deg: float
    sim_time: float         # s simulated
    wall_time: float        # s


def judged(backend, goal, run, t0: float, check_goal: bool = True) -> dict:
    """`run()` (a policy's run: its final `primitives.policy.Status`) judged on the backend's true
    object pose: a knocked-off object or a failed primitive is a failure with its reason, and with
    `check_goal` a success whose true pose is outside G_i (the controller saw a noisy one) too.
    The `TrialOutcome` fields; `t0` is the trial's `time.perf_counter()` start."""
    from ..backends.sim import ObjectKnockedOff
    from ..primitives.base import PrimitiveFailed

    try:
        out = run()
        ok, reason = out.succeeded, out.reason
    except (ObjectKnockedOff, PrimitiveFailed) as e:
        ok, reason = False, str(e)
    X = backend.object_pose()
    pos = float(np.linalg.norm(X.translation - goal.X.translation))
    rot = math.degrees(geometry.rotation_angle(X.rotation, goal.X.rotation))
    if ok and check_goal and not goal.contains(X):
        ok, reason = False, f"true pose outside G_i ({pos * 100:.1f} cm, {rot:.0f} deg)"
    return dict(success=ok, reason=reason, pos_err=pos, rot_err_deg=rot, sim_time=backend.time(),
                wall_time=time.perf_counter() - t0)
