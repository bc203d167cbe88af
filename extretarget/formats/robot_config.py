"""`robot.yaml`: how to reach a real Franka (or the robot-sim stand-in) and how far it may go.

Read by `extretarget execute --backend franka --robot robot.yaml`; written by `extretarget robot-sim`.
Frames: W is the robot base frame (as everywhere); the tracker's frame C is mapped into W by `X_WC`.

```yaml
model: fr3                          # fr3 | panda: the arm retarget_q plans for (the plan is made for it)
fci_host: 172.16.0.2                # the robot's FCI address
gripper_host: 172.16.0.2            # default: fci_host
realtime: enforce                   # enforce (a PREEMPT_RT kernel) | ignore (simulators only)
relative_dynamics_factor: 0.15      # franky's velocity / acceleration / jerk scale, (0, 1]
pose_source:
  kind: zmq                         # the FORMATS.md pose stream
  address: tcp://127.0.0.1:5557
  object: cracker                   # the object name in the messages (default: the scene object's)
  max_age: 0.1                      # s since the newest pose's capture time t (its stamp)
  max_gap: 0.05                     # s since the newest pose arrived here
X_WC: {xyz: [0, 0, 0], quat_xyzw: [0, 0, 0, 1]}   # tracker frame in W (default: poses arrive in W)
safety:
  workspace: {min: [0.15, -0.6, 0.0], max: [0.9, 0.6, 0.6]}   # TCP fence in W, m
  joint_margin: 0.05                # rad kept inside the model's joint limits
  max_tcp_speed: 0.25               # m/s of the commanded TCP setpoint
collision:                          # libfranka reflex thresholds (Robot.set_collision_behavior)
  torque_thresholds: [20, 20, 18, 18, 16, 14, 12]   # Nm, joints 1-7
  force_thresholds: [20, 20, 20, 25, 25, 25]        # N, Nm: TCP wrench x y z, rx ry rz
```

Pose age, two limits, checked every control tick and every ~1 ms while a tick waits; either one
stops the robot (poses with `seen: false` do not count as poses of the object):
- `max_age` ages the newest pose from its capture time `t` (the FORMATS.md stamp, the publisher's
  clock: synchronise the two PCs). It catches an estimator that lags (frames queued, a slow
  network) and must exceed the stream's latency + one frame period + jitter.
- `max_gap` ages it from its arrival at the backend (this PC's clock). It catches a stream that
  stops and needs only one frame period + jitter, whatever the latency: a stream of 30 Hz at 50 ms
  latency (robot-sim's `--latency 0.05`) is 50-83 ms old by its stamp in normal running but never
  more than ~33 ms past its last arrival, so only the arrival limit can stop the robot within
  100 ms of the last pose. The stop record gives both times (`safety_stop` in the trial JSON).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from .loader import load
from .models import Pose, Strict, Vec3

Positive = Annotated[float, Field(gt=0)]


class PoseSourceConfig(Strict):
    kind: Literal["zmq"] = "zmq"
    address: str = "tcp://127.0.0.1:5557"
    object: str | None = None
    max_age: Positive = 0.1          # s, from the pose's capture stamp t
    max_gap: Positive = 0.05         # s, from the pose's arrival

    @model_validator(mode="after")
    def _address(self):
        if not self.address.startswith(("tcp://", "ipc://", "inproc://")):
            raise ValueError(f"address must be a ZeroMQ endpoint (tcp://host:port), got {self.address!r}")
        return self


class Workspace(Strict):
    min: Vec3
    max: Vec3

    @model_validator(mode="after")
    def _ordered(self):
        if any(lo >= hi for lo, hi in zip(self.min, self.max)):
            raise ValueError("workspace.min must be below workspace.max on every axis")
        return self


class Safety(Strict):
    workspace: Workspace = Field(default_factory=lambda: Workspace(min=[0.15, -0.6, 0.0], max=[0.9, 0.6, 0.6]))
    joint_margin: Annotated[float, Field(ge=0, le=0.5)] = 0.05
    max_tcp_speed: Annotated[float, Field(gt=0, le=1.7)] = 0.25   # 1.7 m/s: the Franka's own TCP limit


class Collision(Strict):
    torque_thresholds: Annotated[list[Positive], Field(min_length=7, max_length=7)] = [20, 20, 18, 18, 16, 14, 12]
    force_thresholds: Annotated[list[Positive], Field(min_length=6, max_length=6)] = [20, 20, 20, 25, 25, 25]


class RobotConfig(Strict):
    model: Literal["fr3", "panda"] = "fr3"
    fci_host: str
    gripper_host: str | None = None
    realtime: Literal["enforce", "ignore"] = "enforce"
    relative_dynamics_factor: Annotated[float, Field(gt=0, le=1)] = 0.15
    pose_source: PoseSourceConfig = Field(default_factory=PoseSourceConfig)
    X_WC: Pose | None = None
    safety: Safety = Field(default_factory=Safety)
    collision: Collision = Field(default_factory=Collision)

    @property
    def gripper(self) -> str:
        return self.gripper_host or self.fci_host


def load_robot_config(path: str | Path) -> RobotConfig:
    """A robot.yaml; a bad one is a FormatError naming file, field and line."""
    return load(RobotConfig, path)


__all__ = ["RobotConfig", "PoseSourceConfig", "Safety", "Workspace", "Collision", "load_robot_config"]
