"""Object poses over ZeroMQ (FORMATS.md "Pose stream"): what a pose estimator publishes and the robot
backend subscribes to.

One JSON object per message, PUB/SUB:

    {"t": 1797512000.125, "object": "cracker", "xyz": [0.45, -0.1, 0.03],
     "quat_xyzw": [0, 0, 0.7071, 0.7071], "seen": true}

`t` is the capture time in seconds on the publisher's wall clock (Unix time); `seen: false` (pose
fields omitted or null) says the object was looked for and not found. Other keys are ignored.

A pose estimator node (MegaPose, FoundationPose, mocap, the tag tracker) publishes with

    with PosePublisher("tcp://*:5557") as pub:
        pub.publish(PoseSample(t=time.time(), object="cracker", X=X_CO))

pyzmq is an optional extra (`pip install -e ".[franka]"`); it is imported when a socket is made.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class PoseSample:
    """One message: the pose X of the object frame O in the publisher's frame, or None (not seen)."""

    t: float                      # capture time, s, publisher's Unix clock
    object: str
    X: pin.SE3 | None
    arrived: float = math.nan     # when the subscriber received it, s, its own Unix clock (not sent)

    @property
    def seen(self) -> bool:
        return self.X is not None


def encode(sample: PoseSample) -> bytes:
    msg: dict = {"t": sample.t, "object": sample.object, "seen": sample.seen}
    if sample.X is not None:
        msg["xyz"] = sample.X.translation.tolist()
        msg["quat_xyzw"] = pin.Quaternion(sample.X.rotation).coeffs().tolist()   # pinocchio: x y z w
    return json.dumps(msg).encode()


def decode(data: bytes) -> PoseSample:
    """A message as a PoseSample; a malformed one raises ValueError saying what is wrong."""
    try:
        msg = json.loads(data)
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"pose message is not JSON: {e}") from None
    if not isinstance(msg, dict):
        raise ValueError("pose message must be a JSON object")
    t, name = msg.get("t"), msg.get("object")
    if not isinstance(t, (int, float)) or not math.isfinite(t):
        raise ValueError(f"pose message 't' must be a number (s), got {t!r}")
    if not isinstance(name, str):
        raise ValueError(f"pose message 'object' must be a string, got {name!r}")
    if msg.get("seen", True) is False or msg.get("xyz") is None or msg.get("quat_xyzw") is None:
        if msg.get("seen", True) is not False:
            raise ValueError("pose message has no 'xyz' / 'quat_xyzw' and does not say seen: false")
        return PoseSample(float(t), name, None)
    xyz = np.asarray(msg["xyz"], dtype=float)
    quat = np.asarray(msg["quat_xyzw"], dtype=float)
    if xyz.shape != (3,) or quat.shape != (4,) or not (np.all(np.isfinite(xyz)) and np.all(np.isfinite(quat))):
        raise ValueError("pose message 'xyz' must be 3 numbers and 'quat_xyzw' 4")
    n = float(np.linalg.norm(quat))
    if abs(n - 1.0) > 1e-3:
        raise ValueError(f"pose message quaternion norm is {n:.4f}, not 1")
    R = pin.Quaternion(*(quat[[3, 0, 1, 2]] / n)).toRotationMatrix()   # pin.Quaternion(w, x, y, z)
    return PoseSample(float(t), name, pin.SE3(R, xyz))


class _Socket:
    """A ZeroMQ socket owner usable as a context manager (closed on exit)."""

    _sock = None

    def close(self) -> None:
        self._sock.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class PosePublisher(_Socket):
    """PUB socket bound to `address` (e.g. "tcp://127.0.0.1:5557")."""

    def __init__(self, address: str):
        import zmq

        self._ctx = zmq.Context.instance()
        self._sock = self._ctx.socket(zmq.PUB)
        self._sock.setsockopt(zmq.LINGER, 0)
        self._sock.bind(address)

    @property
    def endpoint(self) -> str:
        """The address bound (a port given as * resolved), for subscribers to connect to."""
        import zmq

        return self._sock.getsockopt(zmq.LAST_ENDPOINT).decode()

    def publish(self, sample: PoseSample) -> None:
        self._sock.send(encode(sample))


class ZmqPoseSource(_Socket):
    """Subscribes to a pose stream and keeps the newest sample of one object, mapped into W.

    `latest()` drains what has arrived (non-blocking, so it is cheap at the control rate) and returns
    the newest sample of `object` with its pose as X_WO = X_WC * X_CO, or None before the first one;
    its `arrived` is the time it was drained (called every ~1 ms by the robot backend).
    Malformed messages are counted in `bad_messages`, never turned into poses."""

    def __init__(self, address: str, object: str, X_WC: pin.SE3 | None = None):
        import zmq

        self._zmq = zmq
        self._ctx = zmq.Context.instance()
        self._sock = self._ctx.socket(zmq.SUB)
        self._sock.setsockopt(zmq.LINGER, 0)
        self._sock.setsockopt(zmq.SUBSCRIBE, b"")
        self._sock.connect(address)
        self.object = object
        self.X_WC = X_WC
        self.bad_messages = 0
        self._latest: PoseSample | None = None

    def latest(self) -> PoseSample | None:
        zmq = self._zmq
        now = time.time()
        while True:
            try:
                data = self._sock.recv(zmq.NOBLOCK)
            except zmq.Again:
                break
            try:
                s = decode(data)
            except ValueError:
                self.bad_messages += 1
                continue
            if s.object != self.object or (self._latest is not None and s.t < self._latest.t):
                continue
            X = s.X if (s.X is None or self.X_WC is None) else self.X_WC * s.X
            self._latest = PoseSample(s.t, s.object, X, now)
        return self._latest


__all__ = ["PoseSample", "PosePublisher", "ZmqPoseSource", "encode", "decode"]
