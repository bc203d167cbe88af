"""A trial's trace (60 Hz control ticks) down-sampled to a dataset's frames (`fps`).

Frame k is the trace row at t = k / fps: the observation the policy saw at that tick and the
command it sent then. Frames and units as the trace's (FORMATS.md Trace): poses in the world
(robot base) frame W, metres, quaternions xyzw, joints rad, gripper width m.
"""

from __future__ import annotations

import numpy as np

from ..hardware import MAX_WIDTH
from ..trace import Trace

RELOCATING = "move_robot_to"     # the trace's primitive while relocating (step -1)
RELOCATING_SIGMA = "relocating"  # σ of those frames: the robot moves in free space to the next contact
POSE_NAMES = ["x", "y", "z", "qx", "qy", "qz", "qw"]

#: feature -> (shape, names); float32 vectors of the frames (LeRobot's `features`)
VECTORS = {
    "observation.state": [f"q{i}" for i in range(1, 8)] + ["gripper_width"],
    "observation.ee_pose": POSE_NAMES,
    "observation.object_pose": POSE_NAMES,
    "action": POSE_NAMES + ["gripper_width"],
}


def check_fps(fps: int, control_dt: float) -> int:
    """The number of control ticks per frame; ValueError unless `fps` divides the control rate
    (frames then fall on ticks exactly, and their timestamps are k / fps as LeRobot requires)."""
    rate = 1.0 / control_dt
    ticks = rate / fps if fps > 0 else 0.0
    if fps <= 0 or abs(ticks - round(ticks)) > 1e-6:
        divisors = [d for d in range(1, int(round(rate)) + 1) if round(rate) % d == 0]
        raise ValueError(f"--fps {fps}: must divide the control rate {rate:g} Hz ({', '.join(map(str, divisors))})")
    return int(round(ticks))


def sigma_label(contacts: dict) -> str:
    """A contact configuration σ as one string: object-environment contacts | robot-object contact."""
    return f"{'+'.join(contacts['object_env']) or 'none'} | {contacts['robot_object']}"


def episode_frames(trace: Trace, fps: int) -> dict[str, np.ndarray]:
    """The frames of a trace at `fps`: the VECTORS features (float32), the plan step (-1 while
    relocating), and the primitive and σ of each frame as strings (indexed by the writer, which
    knows every episode's vocabulary)."""
    every = check_fps(fps, trace.meta["control_dt"])
    c = trace.columns()
    rows = np.arange(0, len(trace), every)
    sigmas = [sigma_label(s) for s in trace.meta["contacts"]]
    step = c["step"][rows]
    frames = {
        "observation.state": np.column_stack([c["q"][rows], c["width"][rows]]),
        "observation.ee_pose": np.column_stack([c["tcp_xyz"][rows], c["tcp_quat_xyzw"][rows]]),
        "observation.object_pose": np.column_stack([c["obj_xyz"][rows], c["obj_quat_xyzw"][rows]]),
        "action": np.column_stack([c["cmd_xyz"][rows], c["cmd_quat_xyzw"][rows], c["cmd_width"][rows]]),
    }
    # No NaN reaches a learner's normalisation. Before the tracker's first report there is no
    # observed pose: those frames get the first one reported. Before the first arm command the
    # arm holds where it was reset (the action: its measured TCP pose), before the first gripper
    # command the hand is open as reset left it (MAX_WIDTH).
    pose = frames["observation.object_pose"]
    seen = ~np.isnan(pose).any(axis=1)
    if seen.any() and not seen.all():
        first = int(np.argmax(seen))
        pose[:first] = pose[first]
    action = frames["action"]
    no_arm = np.isnan(action[:, :7]).any(axis=1)
    action[no_arm, :7] = frames["observation.ee_pose"][no_arm]
    action[np.isnan(action[:, 7]), 7] = MAX_WIDTH
    frames = {k: v.astype(np.float32) for k, v in frames.items()}
    frames["step_index"] = step.astype(np.int64)
    frames["primitive"] = c["primitive"][rows].astype(str)
    frames["sigma"] = np.array([sigmas[s] if s >= 0 else RELOCATING_SIGMA for s in step], dtype=str)
    frames["t"] = c["t"][rows]
    return frames
