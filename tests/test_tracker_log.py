"""Tracker logs: a camera-frame CSV round trip reproduces the demo, every supported layout reads the
same track, gaps and outliers are reported with their times, and malformed logs give one-line errors
naming file, line and field (exit 2 from the CLI)."""

from __future__ import annotations

import json
import math

import numpy as np
import pinocchio as pin
import pytest
import yaml
from scipy.spatial.transform import Rotation
from typer.testing import CliRunner

from extretarget.cli import app
from extretarget.demos import record, tracker_log
from extretarget.formats import FormatError, Pose, load_demo, load_scene

from conftest import SCENES

X_WC = pin.SE3(Rotation.from_euler("xyz", [-120, 5, 80], degrees=True).as_matrix(), np.array([1.3, -0.4, 0.9]))


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """A recorded grasping demo (PyBullet, tracker noise) written to disk and loaded back."""
    out = tmp_path_factory.mktemp("demo") / "grasping.yaml"
    res = CliRunner().invoke(app, ["record-demo", "--from-sim", str(SCENES / "grasping_demo.yaml"),
                                   "--task", "grasping", "--noise", "0.003,2", "--seed", "3", "-o", str(out)])
    assert res.exit_code == 0, res.output
    return load_demo(out)


def _same_track(track, demo, tol=1e-6):
    t, xyz, quat = demo.trajectory.arrays
    assert np.max(np.abs(track.t - t)) < tol
    assert np.max(np.abs(track.xyz - xyz)) < tol
    angle = (Rotation.from_quat(track.quat).inv() * Rotation.from_quat(quat)).magnitude()
    assert np.max(angle) < tol


@pytest.mark.parametrize("extrinsic", ["pose", "matrix", "bare"])
def test_camera_frame_round_trip(demo, tmp_path, extrinsic):
    log = tmp_path / "log.csv"
    tracker_log.export_log(demo, log, X_WC)
    camera = tracker_log.read_log(log)
    assert np.max(np.abs(camera.xyz - np.asarray(demo.trajectory.xyz))) > 0.1   # really another frame
    ext = tmp_path / "X_WC.yaml"
    M = X_WC.homogeneous.tolist()
    ext.write_text(yaml.safe_dump({"pose": Pose.from_se3(X_WC).model_dump(exclude_none=True),
                                   "matrix": {"matrix": M}, "bare": M}[extrinsic]))
    _same_track(camera.transformed(tracker_log.load_extrinsic(ext)), demo)


def test_cli_import_reproduces_demo(demo, tmp_path):
    log, ext, out = tmp_path / "log.csv", tmp_path / "X_WC.yaml", tmp_path / "imported.yaml"
    tracker_log.export_log(demo, log, X_WC)
    ext.write_text(yaml.safe_dump(Pose.from_se3(X_WC).model_dump(exclude_none=True)))
    scene = demo._scene_path
    res = CliRunner().invoke(app, ["record-demo", "--from-log", str(log), "--scene", str(scene),
                                   "--primitives", "push,pivot,grasp", "--extrinsic", str(ext), "-o", str(out)])
    assert res.exit_code == 0, res.output
    imported = load_demo(out)
    track = tracker_log.Track(*imported.trajectory.arrays, np.zeros(0))
    _same_track(track, demo)
    assert imported.primitives == ["push", "pivot", "grasp"]
    assert imported.source.kind == "tracker"
    assert np.max(np.abs(np.subtract(imported.switch_times, demo.switch_times))) < 0.25


def test_layouts_read_the_same_track(demo, tmp_path):
    t, xyz, quat = demo.trajectory.arrays
    M = np.repeat(np.eye(4)[None], len(t), axis=0)
    M[:, :3, :3], M[:, :3, 3] = Rotation.from_quat(quat).as_matrix(), xyz
    t0 = 1.7e9                                                  # Unix-time stamps, in ms below
    csv_m = tmp_path / "m.csv"
    cols = ["t_ms", "score"] + list(tracker_log.MATRIX_KEYS)
    body = np.column_stack([(t + t0) * 1e3, np.ones(len(t)), M.reshape(len(t), 16)])
    csv_m.write_text(",".join(cols) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in body))
    jl_pose, jl_mat = tmp_path / "p.jsonl", tmp_path / "m.jsonl"
    jl_pose.write_text("\n".join(json.dumps({"t": a, "xyz": b.tolist(), "quat_xyzw": c.tolist(), "id": 7})
                                 for a, b, c in zip(t, xyz, quat)))
    jl_mat.write_text("# tracker v2\n" + "\n".join(json.dumps({"timestamp": a, "matrix": m.tolist()})
                                                   for a, m in zip(t, M)))
    for path, tol in ((csv_m, 1e-5), (jl_pose, 1e-9), (jl_mat, 1e-9)):   # ms stamps near 1.7e12 lose ~1e-7 s
        track = tracker_log.read_log(path)
        _same_track(track, demo, tol)
    assert any("ignored column(s) score" in w for w in tracker_log.read_log(csv_m).warnings)


def test_gaps_and_outliers_are_reported_not_smoothed(demo, tmp_path):
    t, xyz, quat = (a.copy() for a in demo.trajectory.arrays)
    keep = (t < 2.0) | (t > 2.5)                               # a 0.5 s gap
    xyz[100] += [0.10, 0.0, 0.0]                                # a 10 cm single-sample jump
    log = tmp_path / "log.csv"
    log.write_text("t,x,y,z,qx,qy,qz,qw\n" + "\n".join(
        ",".join(repr(float(v)) for v in (a, *b, *c)) for a, b, c in zip(t[keep], xyz[keep], quat[keep])))
    track = tracker_log.read_log(log)
    gaps = [w for w in track.warnings if "gap(s) longer" in w]
    outliers = [w for w in track.warnings if "outlier step(s)" in w]
    assert len(gaps) == 1 and "1 gap(s)" in gaps[0] and "1.9" in gaps[0] and "2.5" in gaps[0]
    assert len(outliers) == 1 and "2 outlier step(s)" in outliers[0] and f"t={t[100]:.3f}" in outliers[0]
    assert np.allclose(track.xyz, xyz[keep])                    # nothing patched
    clean = tmp_path / "clean.csv"
    tracker_log.export_log(demo, clean)
    assert tracker_log.read_log(clean).warnings == []           # 3 mm / 2 deg noise alone is no outlier


HEAD = "t,x,y,z,qx,qy,qz,qw\n"
OK = "0.0,0.5,0.0,0.03,0,0,0,1\n"
MALFORMED = {
    "empty": ("", None, None, "empty"),
    "comments only": ("# nothing\n\n", None, None, "empty"),
    "header only": (HEAD, 1, None, "no samples"),
    "missing column": ("t,x,y,z,qx,qy,qz\n0,1,2,3,0,0,0\n", 1, "qw", "missing column"),
    "no time column": ("x,y,z,qx,qy,qz,qw\n1,2,3,0,0,0,1\n", 1, "t", "missing time column"),
    "short row": (HEAD + OK + "0.1,0.5,0.0,0,0,0,1\n", 3, None, "7 fields"),
    "not a number": (HEAD + OK + "0.1,0.5,abc,0.03,0,0,0,1\n", 3, "y", "not a number"),
    "NaN": (HEAD + OK + OK.replace("0.0,0.5", "0.1,nan") + OK.replace("0.0,", "0.2,", 1), 3, "x", "finite"),
    "non-monotonic time": (HEAD + OK + OK.replace("0.0,", "0.2,", 1) + OK.replace("0.0,", "0.1,", 1), 4, "t",
                           "not after"),
    "repeated time": (HEAD + OK + OK, 3, "t", "not after"),
    "non-unit quaternion": (HEAD + OK + "0.1,0.5,0.0,0.03,0,0,0,0.98\n", 3, "qx..qw", "norm is 0.9800"),
    "non-orthonormal matrix": ("t," + ",".join(tracker_log.MATRIX_KEYS) + "\n0," +
                               ",".join(str(v) for v in (np.diag([1.0, 1.1, 1.0, 1.0]).ravel())) + "\n",
                               2, "m00..m22", "not orthonormal"),
    "reflection matrix": ("t," + ",".join(tracker_log.MATRIX_KEYS) + "\n0," +
                          ",".join(str(v) for v in (np.diag([1.0, 1.0, -1.0, 1.0]).ravel())) + "\n",
                          2, "m00..m22", "reflection"),
    "both pose layouts": ("t,x,y,z,qx,qy,qz,qw,m00\n0,1,2,3,0,0,0,1,1\n", 1, None, "not both"),
    "bad JSON": ('{"t": 0, "xyz": [0, 0, 0], "quat_xyzw": [0, 0, 0, 1]}\n{"t": 0.1, "xyz": [0, 0\n',
                 2, None, "invalid JSON"),
    "JSON short xyz": ('{"t": 0, "xyz": [0, 0], "quat_xyzw": [0, 0, 0, 1]}\n', 1, "xyz", "3 numbers"),
    "JSON missing key": ('{"t": 0, "xyz": [0, 0, 0], "quat_xyzw": [0, 0, 0, 1]}\n{"t": 0.1, "xyz": [0, 0, 0]}\n',
                         2, "qx", "missing key"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_malformed_log_one_line_error(tmp_path, case):
    text, line, field, words = MALFORMED[case]
    path = tmp_path / ("log.jsonl" if case.startswith("JSON") or "JSON" in case else "log.csv")
    path.write_text(text)
    with pytest.raises(FormatError) as e:
        tracker_log.read_log(path)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith(str(path))
    assert words in msg
    assert e.value.line == line
    if field is not None:
        assert e.value.field == field


@pytest.mark.parametrize("case", ["empty", "NaN", "non-monotonic time", "non-unit quaternion"])
def test_malformed_log_cli_exit_2(tmp_path, case):
    log = tmp_path / "log.csv"
    log.write_text(MALFORMED[case][0])
    res = CliRunner().invoke(app, ["record-demo", "--from-log", str(log), "--scene",
                                   str(SCENES / "grasping_demo.yaml"), "-o", str(tmp_path / "d.yaml")])
    assert res.exit_code == 2
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and "log.csv" in lines[0]
    assert not (tmp_path / "d.yaml").exists()


@pytest.mark.parametrize("text, words", [
    ("xyz: [0, 0, 1]\nquat_xyzw: [0, 0, 0, 2]\n", "norm"),
    ("matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]\n", "4x4"),
    ("[[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n", "orthonormal"),
    ("xyz: [0, 0, 1]\nquat_xyz: [0, 0, 0, 1]\n", "unknown key"),
])
def test_bad_extrinsic(tmp_path, text, words):
    ext = tmp_path / "X_WC.yaml"
    ext.write_text(text)
    with pytest.raises(FormatError, match=words):
        tracker_log.load_extrinsic(ext)


def test_scripted_track_noise_is_seeded():
    scene = load_scene(SCENES / "grasping_demo.yaml")
    t, xyz, quat, _ = record.scripted_track(scene, "grasping")
    a = record.corrupt(t, xyz, quat, (0.003, 2.0), 0.1, seed=5)
    b = record.corrupt(t, xyz, quat, (0.003, 2.0), 0.1, seed=5)
    c = record.corrupt(t, xyz, quat, (0.003, 2.0), 0.1, seed=6)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert len(a[0]) != len(c[0]) or not np.array_equal(a[1], c[1])
    err = np.linalg.norm(a[1] - xyz[np.isin(t, a[0])], axis=1)
    assert 0.003 < np.sqrt(np.mean(err ** 2)) < 0.007           # 3 mm per axis -> ~5.2 mm RMS
    assert abs(1 - len(a[0]) / len(t)) == pytest.approx(0.1, abs=0.04)
    assert math.isclose(a[0][0], 0.0) and a[0][-1] == t[-1]


def test_cli_import_proposes_labels_and_rejects_unknown_ones(demo, tmp_path):
    log, out = tmp_path / "log.jsonl", tmp_path / "imported.yaml"
    t, xyz, quat = demo.trajectory.arrays
    log.write_text("\n".join(json.dumps({"t": a, "xyz": b.tolist(), "quat_xyzw": c.tolist()})
                             for a, b, c in zip(t, xyz, quat)))
    args = ["record-demo", "--from-log", str(log), "--scene", str(demo._scene_path), "-o", str(out)]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert load_demo(out).primitives == ["push", "pivot", "grasp"]
    res = CliRunner().invoke(app, args + ["--primitives", "push,pivt,grasp"])
    assert res.exit_code == 2 and "unknown primitive 'pivt'" in res.output
    assert len([ln for ln in res.output.splitlines() if ln.strip()]) == 1
    res = CliRunner().invoke(app, args + ["--primitives", "push,pivot,pull,grasp"])
    assert res.exit_code == 2 and "found 3 motion(s)" in res.output
