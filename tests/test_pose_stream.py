"""The pose-stream message (FORMATS.md) and robot.yaml: round trips and one-line errors."""

import time

import numpy as np
import pinocchio as pin
import pytest

from extretarget.backends.pose_stream import PoseSample, decode, encode
from extretarget.formats import FormatError
from extretarget.formats.robot_config import load_robot_config


def test_message_round_trip_keeps_the_pose_and_reads_the_contract_example():
    X = pin.SE3(pin.utils.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.45, -0.1, 0.03]))
    s = decode(encode(PoseSample(12.5, "cracker", X)))
    assert s.t == 12.5 and s.object == "cracker" and s.seen
    assert np.allclose(s.X.homogeneous, X.homogeneous, atol=1e-12)
    ex = decode(b'{"t": 1797512000.125, "object": "cracker", "xyz": [0.45, -0.1, 0.03], '
                b'"quat_xyzw": [0, 0, 0.7071, 0.7071], "seen": true, "extra": 1}')
    assert np.allclose(ex.X.rotation @ [1, 0, 0], [0, 1, 0], atol=1e-3)    # 90 deg about z
    assert not decode(b'{"t": 1.0, "object": "cracker", "seen": false}').seen


@pytest.mark.parametrize("msg, words", [
    (b"not json", "not JSON"), (b"[1]", "JSON object"), (b'{"object": "a", "seen": false}', "'t'"),
    (b'{"t": 1, "object": "a"}', "seen: false"), (b'{"t": 1, "object": "a", "xyz": [0, 0], "quat_xyzw": [0, 0, 0, 1]}', "3 numbers"),
    (b'{"t": 1, "object": "a", "xyz": [0, 0, 0], "quat_xyzw": [0, 0, 0, 2]}', "norm"),
])
def test_malformed_messages_are_refused_saying_why(msg, words):
    with pytest.raises(ValueError, match=words):
        decode(msg)


def test_subscriber_keeps_the_newest_pose_of_its_object_in_the_world_frame():
    pytest.importorskip("zmq")
    from extretarget.backends.pose_stream import PosePublisher, ZmqPoseSource

    X_WC = pin.SE3(pin.utils.rpyToMatrix(0, 0, np.pi / 2), np.array([1.0, 0.0, 0.5]))
    X_CO = pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.0]))
    with PosePublisher("tcp://127.0.0.1:55791") as pub, \
            ZmqPoseSource("tcp://127.0.0.1:55791", "cracker", X_WC=X_WC) as src:
        deadline = time.monotonic() + 5.0
        while src.latest() is None and time.monotonic() < deadline:   # slow joiner: resend
            pub.publish(PoseSample(1.0, "cracker", X_CO))
            time.sleep(0.01)
        first = src.latest()
        pub.publish(PoseSample(2.0, "other", X_CO))
        pub._sock.send(b"garbage")
        pub.publish(PoseSample(3.0, "cracker", None))
        time.sleep(0.05)
        s = src.latest()
    assert np.allclose(first.X.translation, [1.0, 0.1, 0.5])      # X_WC * X_CO
    assert np.allclose(first.X.rotation, X_WC.rotation)
    assert s.t == 3.0 and not s.seen and src.bad_messages == 1


def test_robot_yaml_defaults_and_one_line_errors(tmp_path):
    good = tmp_path / "robot.yaml"
    good.write_text("model: fr3\nfci_host: 127.0.0.1\nrealtime: ignore\n")
    cfg = load_robot_config(good)
    assert cfg.gripper == "127.0.0.1" and cfg.pose_source.max_age == 0.1
    bad = tmp_path / "bad.yaml"
    bad.write_text("model: fr3\nfci_host: 127.0.0.1\nsafety:\n  max_tcp_speed: -1\n")
    with pytest.raises(FormatError) as e:
        load_robot_config(bad)
    assert str(e.value).startswith(f"{bad}:4: safety.max_tcp_speed:")
