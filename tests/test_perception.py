"""The tag tracker (extretarget/perception) on a video rendered here: the scripted pivot-grasp demo
filmed with tagged boxes and a hand over the object. Tracked poses against the rendered truth,
hidden frames reported as gaps, outlier tags rejected, the filter's gate, the pose stream, and
`record-demo --from-video` through `segment`; malformed camera.yaml / tags.yaml / video: one line, exit 2."""

from __future__ import annotations

import subprocess
import sys
import time

import numpy as np
import pinocchio as pin
import pytest
import yaml
from typer.testing import CliRunner

from conftest import ROOT, SCENES

cv2 = pytest.importorskip("cv2")

from extretarget.cli import app  # noqa: E402
from extretarget.formats import FormatError, load_demo, load_scene  # noqa: E402
from extretarget.perception import evaluate, synth  # noqa: E402
from extretarget.perception.config import load_camera, load_tags  # noqa: E402
from extretarget.perception.tracker import (Detection, ObjectEstimator, PoseFilter, TagTracker,  # noqa: E402
                                            TrackerParams)
from extretarget.perception.video import track_video  # noqa: E402

SCENE = SCENES / "grasping_pivot_demo.yaml"
FPS = 15.0          # half the real rate: half the rendering time of the test


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    """The whole pivot-grasp demo (7 s, 105 frames) rendered at 640x480, the hand over the pivot."""
    return synth.render_demo(SCENE, "grasping_pivot", tmp_path_factory.mktemp("video"), synth.VideoSpec(fps=FPS))


@pytest.fixture(scope="module")
def tracked(rendered):
    tags = load_tags(rendered.tags)
    return track_video(rendered.video, load_camera(rendered.camera), tags, ["cracker"])["cracker"]


def test_tracked_poses_match_the_rendered_truth(rendered, tracked):
    a = evaluate.accuracy(tracked, rendered.truth)
    assert a.frames >= 100 and a.hidden >= 8
    assert a.pos_mm[0] <= 3.0 and a.rot_deg[0] <= 1.0, a
    assert a.pos_mm[1] <= 8.0 and a.rot_deg[1] <= 3.0, a
    # Every frame the hand covered is a gap, never a made-up pose; the object is seen elsewhere.
    assert a.hidden_tracked == 0, a
    assert a.other_unseen <= 3, a
    t0, t1 = rendered.hidden
    gaps = tracked.gaps()
    assert any(a_ <= t0 + 1 / FPS and b_ >= t1 - 1 / FPS for a_, b_ in gaps), gaps


def _frame(rendered, k):
    cap = cv2.VideoCapture(str(rendered.video))
    cap.set(cv2.CAP_PROP_POS_FRAMES, k)
    ok, img = cap.read()
    assert ok
    truth = np.loadtxt(rendered.truth, delimiter=",", skiprows=1)[k]
    return img, pin.XYZQUATToSE3(truth[1:8])


def test_a_tag_that_disagrees_is_rejected_and_the_pose_kept(rendered):
    cam, tags = load_camera(rendered.camera), load_tags(rendered.tags)
    tracker = TagTracker(cam, tags)
    img, X_true = _frame(rendered, 10)
    dets = tracker.detector.detect(img)
    assert len(dets) >= 2
    est = ObjectEstimator(cam, tags.of("cracker"), TrackerParams())
    X_CO, inliers, rejected, rms = est.estimate(dets, None)
    # The same corners relabelled as another of the box's tags: a pose 20 cm off the others.
    fake = next(t.id for t in tags.tags if t.id not in {d.id for d in dets})
    X_CO2, inliers2, rejected2, _ = est.estimate(dets + [Detection(fake, dets[0].corners)], None)
    assert rejected2 == [fake] and inliers2 == inliers
    assert np.allclose(X_CO2.homogeneous, X_CO.homogeneous, atol=1e-9)
    X_WO = cam.X_WC.X * X_CO
    assert np.linalg.norm(X_WO.translation - X_true.translation) < 0.005
    # A tag of no object in tags.yaml is ignored; no tag of the object at all: not seen.
    assert est.estimate([Detection(500, dets[0].corners)], None)[0] is None


def test_the_filter_gates_a_jump_and_restarts_on_a_persistent_one():
    f = PoseFilter(TrackerParams())
    X = pin.SE3(np.eye(3), np.array([0.4, 0.0, 0.03]))
    far = pin.SE3(np.eye(3), np.array([0.9, 0.0, 0.03]))
    assert f.update(X, 0.0) is not None and f.update(X, 1 / 30) is not None
    assert f.update(far, 2 / 30) is None and f.update(far, 3 / 30) is None    # gated: not seen
    assert np.allclose(f.update(far, 4 / 30).translation, far.translation)     # third in a row: restart
    assert f.update(X, 1.0) is not None                                          # after a gap: restart


def test_record_demo_from_video_through_segment(rendered, tmp_path):
    out = tmp_path / "demo.yaml"
    res = CliRunner().invoke(app, ["record-demo", "--from-video", str(rendered.video), "--camera",
                                   str(rendered.camera), "--tags", str(rendered.tags), "--scene", str(SCENE),
                                   "-o", str(out)])
    assert res.exit_code == 0, res.output
    demo = load_demo(out)
    assert demo.primitives == rendered.primitives                     # proposed by segment, right
    assert np.all(np.abs(np.subtract(demo.switch_times, rendered.switch_times)) <= 0.25)
    t = np.asarray(demo.trajectory.t)
    t0, t1 = rendered.hidden
    assert not np.any((t > t0 + 1e-6) & (t < t1 - 1e-6))               # the hidden stretch stays a gap
    assert np.allclose(np.diff(t)[np.diff(t) < 1.5 / FPS], 1 / FPS, atol=1e-6)  # time = frame index / fps
    assert demo.source.kind == "tracker"


def test_track_publishes_the_pose_stream(rendered, tmp_path):
    zmq = pytest.importorskip("zmq")
    from extretarget.backends.pose_stream import decode
    with socket_port() as port:
        ctx = zmq.Context.instance()
        sub = ctx.socket(zmq.SUB)
        sub.setsockopt(zmq.SUBSCRIBE, b"")
        sub.setsockopt(zmq.RCVTIMEO, 20000)
        sub.connect(f"tcp://127.0.0.1:{port}")
        log = tmp_path / "log.csv"
        proc = subprocess.Popen([sys.executable, "-m", "extretarget.cli", "track", "--camera", str(rendered.camera),
                                 "--tags", str(rendered.tags), "--video", str(rendered.video), "--publish",
                                 f"tcp://127.0.0.1:{port}", "--max-frames", "40", "-o", str(log)],
                                cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        msgs = []
        try:
            while proc.poll() is None or sub.poll(200):
                if sub.poll(200):
                    msgs.append(decode(sub.recv()))
        finally:
            out, err = proc.communicate(timeout=60)
            sub.close()
    assert proc.returncode == 0, err
    assert len(msgs) >= 20 and {m.object for m in msgs} == {"cracker"}      # paced: the late joiner misses few
    stamps = np.array([m.t for m in msgs])
    assert np.all(np.diff(stamps) > 0) and abs(stamps[-1] - time.time()) < 60
    truth = np.loadtxt(rendered.truth, delimiter=",", skiprows=1)
    logged = np.loadtxt(log, delimiter=",", skiprows=1)
    k = np.round(logged[:, 0] * FPS).astype(int)
    assert len(k) >= 25 and not truth[k, 8].any()                       # none logged while hidden
    assert np.median(np.linalg.norm(logged[:, 1:4] - truth[k, 1:4], axis=1)) < 0.003
    assert sum(not m.seen for m in msgs) >= 5                            # the hidden frames say seen: false
    seen = [m for m in msgs if m.seen]
    assert seen and all(np.isfinite(m.X.translation).all() for m in seen)


class socket_port:
    """A free TCP port on localhost."""

    def __enter__(self) -> int:
        import socket
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        return port

    def __exit__(self, *exc):
        return False


# ------------------------------------------------------------------------------------- bad input
CAMERA = """image_width: 640
image_height: 480
camera_matrix: {rows: 3, cols: 3, data: [600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0.0, 0.0, 0.0, 0.0, 0.0]}
X_WC: {xyz: [0.30, -0.55, 0.60], rpy_deg: [-120, 0, 0]}
"""
TAGS = """family: tag36h11
tags:
  - id: 11
    size: 0.06
    object: cracker
    X_OT: {xyz: [0.0, 0.0, 0.03], quat_xyzw: [0, 0, 0, 1]}
  - id: 12
    size: 0.045
    object: cracker
    X_OT: {xyz: [-0.08, 0.0, 0.0], rpy_deg: [0, -90, 0]}
"""


def test_the_formats_examples_load(tmp_path):
    (tmp_path / "c.yaml").write_text(CAMERA)
    (tmp_path / "t.yaml").write_text(TAGS)
    cam, tags = load_camera(tmp_path / "c.yaml"), load_tags(tmp_path / "t.yaml")
    assert cam.K[0, 0] == 600 and cam.dist.shape == (5,) and tags.objects == ["cracker"]
    assert np.allclose(tags.tags[1].corners_O[:, 0], -0.08)     # the second tag lies in the face x = -0.08


@pytest.mark.parametrize("which,old,new,where", [
    ("camera", "data: [600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0]", "data: [600.0, 0.0, 320.0]",
     ":3: camera_matrix.data: has 3 numbers"),
    ("camera", "image_height: 480", "image_height: 480\nimage_hieght: 480", ":3: image_hieght: unknown key"),
    ("camera", "cols: 5, data: [0.0, 0.0, 0.0, 0.0, 0.0]", "cols: 3, data: [0.0, 0.0, 0.0]",
     ":5: distortion_coefficients: plumb_bob needs"),
    ("camera", "rpy_deg: [-120, 0, 0]", "quat_xyzw: [0, 0, 0, 2]", ":6: X_WC: quaternion norm"),
    ("camera", "600.0, 240.0", "-600.0, 240.0", ":3: camera_matrix.data: focal lengths"),
    ("tags", "id: 12", "id: 11", ":7: tags[1].id: duplicate tag id 11"),
    ("tags", "size: 0.045", "size: -0.045", ":8: tags[1].size:"),
    ("tags", "family: tag36h11", "family: tag25h9", ":1: family:"),
    ("tags", "    object: cracker\n    X_OT: {xyz: [0.0, 0.0, 0.03]", "    object: cracker\n    X_OT: {xyz: [0.0, 0.0]",
     ":6: tags[0].X_OT.xyz:"),
])
def test_malformed_camera_or_tags_one_line_exit_2(tmp_path, which, old, new, where):
    files = {"camera": tmp_path / "camera.yaml", "tags": tmp_path / "tags.yaml"}
    files["camera"].write_text(CAMERA.replace(old, new) if which == "camera" else CAMERA)
    files["tags"].write_text(TAGS.replace(old, new) if which == "tags" else TAGS)
    assert (CAMERA if which == "camera" else TAGS).count(old) == 1
    video = tmp_path / "v.mp4"
    video.write_bytes(b"")        # never opened: the files are checked first
    res = CliRunner().invoke(app, ["record-demo", "--from-video", str(video), "--camera", str(files["camera"]),
                                   "--tags", str(files["tags"]), "--scene", str(SCENE), "-o", str(tmp_path / "d.yaml")])
    out = " ".join(res.output.split())
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    assert f"{files[which]}{where}" in out, out
    assert not (tmp_path / "d.yaml").exists()


def test_unreadable_or_mismatched_video_one_line_exit_2(rendered, tmp_path):
    junk = tmp_path / "junk.mp4"
    junk.write_text("not a video\n")
    cases = [(junk, rendered.camera, f"{junk}: not a readable video"),
             (tmp_path / "missing.mp4", rendered.camera, f"{tmp_path / 'missing.mp4'}: no such file")]
    small = tmp_path / "camera.yaml"
    small.write_text(rendered.camera.read_text().replace("image_width: 640", "image_width: 320"))
    cases.append((rendered.video, small, f"{rendered.video}: frames are 640x480, but {small} gives"))
    for video, camera, msg in cases:
        for cmd in (["record-demo", "--from-video", str(video), "--scene", str(SCENE), "-o", str(tmp_path / "d.yaml")],
                    ["track", "--video", str(video), "-o", str(tmp_path / "log.csv")]):
            res = CliRunner().invoke(app, cmd + ["--camera", str(camera), "--tags", str(rendered.tags)])
            out = " ".join(res.output.split())
            assert res.exit_code == 2 and "Traceback" not in res.output and msg in out, (cmd, res.output)
            assert len(res.output.strip().splitlines()) <= 2                  # one line (rich may wrap it)
    assert not (tmp_path / "d.yaml").exists() and not (tmp_path / "log.csv").exists()


def test_tags_of_another_object_exit_2(rendered, tmp_path):
    other = tmp_path / "tags.yaml"
    other.write_text(rendered.tags.read_text().replace("object: cracker", "object: salt"))
    res = CliRunner().invoke(app, ["record-demo", "--from-video", str(rendered.video), "--camera", str(rendered.camera),
                                   "--tags", str(other), "--scene", str(SCENE), "-o", str(tmp_path / "d.yaml")])
    assert res.exit_code == 2 and "no tag is on the scene's object 'cracker'" in " ".join(res.output.split())
    with pytest.raises(FormatError):
        load_tags(tmp_path / "missing.yaml")


def test_a_device_source_stamps_frames_with_the_wall_clock(rendered):
    from extretarget.perception.sources import Device, open_source
    # OpenCV's VideoCapture opens a file name like a device URL: a stand-in camera.
    src = open_source(device=str(rendered.video))
    assert isinstance(src, Device) and src.size == (640, 480)
    frames = [(k, t) for k, t, _ in src]
    t = np.array([t for _, t in frames])
    assert len(frames) >= 100 and np.all(np.diff(t) >= 0) and abs(t[-1] - time.time()) < 60
    with pytest.raises(FormatError, match="cannot open the camera device"):
        open_source(device="/dev/no-such-camera")


def test_calibrate_camera_from_rendered_charuco_views(tmp_path):
    from extretarget.perception.calibrate import Board
    board = Board()
    obj, png = synth.write_board(board, tmp_path)
    K = synth.pinhole(640, 480, 600.0)
    X_WC = synth.look_at([0.0, 0.0, 0.5], [0.5, 0.0, 0.2])
    r = synth.TagRenderer(load_scene(SCENE), K, (640, 480), X_WC, obj, png)
    rng = np.random.default_rng(0)
    paths = []
    try:
        for k in range(14):     # the card 0.45-0.6 m away, across the view, tilted up to 45 deg
            uvz = np.array([rng.uniform(-0.25, 0.25), rng.uniform(-0.15, 0.15), rng.uniform(0.45, 0.6)])
            R_C = pin.exp3(np.array([np.pi, 0, 0])) @ pin.exp3(np.radians(rng.uniform(-45, 45, 3)) * [1, 1, 0.3])
            img = r.render(X_WC * pin.SE3(R_C, uvz * [uvz[2], uvz[2], 1]))
            paths.append(tmp_path / f"view{k}.png")
            cv2.imwrite(str(paths[-1]), cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
    finally:
        r.close()
    pose = tmp_path / "X_WC.yaml"
    pose.write_text(yaml.safe_dump({"xyz": X_WC.translation.tolist(),
                                    "quat_xyzw": pin.Quaternion(X_WC.rotation).coeffs().tolist()}))
    out = tmp_path / "camera.yaml"
    res = CliRunner().invoke(app, ["calibrate-camera", *map(str, paths), "--extrinsic", str(pose), "-o", str(out)])
    assert res.exit_code == 0, res.output
    cam = load_camera(out)
    assert abs(cam.K[0, 0] / 600.0 - 1) < 0.01 and abs(cam.K[1, 1] / 600.0 - 1) < 0.01, cam.K
    assert np.abs(cam.K[:2, 2] - K[:2, 2]).max() < 8.0, cam.K          # the principal point is the loosest
    assert np.allclose(cam.X_WC.X.homogeneous, X_WC.homogeneous, atol=1e-6)
    # Bad input: one line, exit 2, nothing written.
    junk = tmp_path / "junk.png"
    junk.write_text("no image")
    for args, msg in ((["--squares", "7by5"], "--squares must be NXxNY"), ([], f"{junk}: not a readable image"),
                      (["--marker", "0.05"], "must be smaller than the square")):
        bad = tmp_path / "bad.yaml"
        res = CliRunner().invoke(app, ["calibrate-camera", *(map(str, paths[:5]) if args else [str(junk)]), *args,
                                       "-o", str(bad)])
        assert res.exit_code == 2 and msg in " ".join(res.output.split()) and not bad.exists(), res.output


def test_the_evaluation_command_helps_and_refuses_a_directory_that_is_not_a_rendered_demo(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        evaluate.main(["--help"])
    assert e.value.code == 0 and "rendered video" in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        evaluate.main([str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert e.value.code == 2 and err[-1].endswith(f"{tmp_path}: not a rendered demo (no meta.yaml, tags.yaml, "
                                                  "camera.yaml, truth.csv)")
