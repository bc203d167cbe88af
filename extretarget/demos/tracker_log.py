"""Pose-tracker logs: read a time-stamped object pose track (CSV or JSON lines), convert it to the
world frame, report gaps and outliers; and write a demo back out as a log (for round trips).

Log format
----------
CSV: a header row naming the columns, then one sample per row. JSON lines (``.jsonl``/``.json``/
``.ndjson``, or any file whose first data line starts with ``{``): one object per line.
Blank lines and lines starting with ``#`` are skipped.

- time: ``t`` in s (aliases ``time``, ``timestamp``, ``stamp``), or ``t_ms`` / ``t_us`` / ``t_ns``.
  Any origin (e.g. Unix time): the track is shifted to start at 0. Must be strictly increasing.
- pose of the object O, either
    ``x, y, z, qx, qy, qz, qw``   position (m) and quaternion (xyzw, |norm - 1| <= 1e-3), or
    ``m00, m01, ..., m33``         the 4x4 homogeneous matrix, row-major (16 columns).
  JSON lines may also give ``xyz`` + ``quat_xyzw`` lists, or ``matrix`` (4x4 nested or 16 numbers).
- other columns/keys (tracker scores, frame ids) are ignored and named once in a warning.

Frame: with an extrinsic X_WC (the camera's pose in the world = robot base frame) the logged poses
are X_CO and become X_WO = X_WC X_CO; without one they are already world poses.
Extrinsic file (YAML): ``{xyz: [..], quat_xyzw: [..]}`` (or ``rpy_deg``), ``{matrix: 4x4}``, or a
bare 4x4 nested list.

Gaps (time steps above a threshold) and outliers (jumps implying an implausible linear or angular
speed) are reported as warnings with their times; the track is never smoothed or patched here.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml
from scipy.spatial.transform import Rotation

from ..formats import FormatError, Pose
from ..formats.loader import read_text, read_yaml, validate
from ..formats.models import QUAT_NORM_TOL, Demo, Source

TIME_KEYS = {"t": 1.0, "time": 1.0, "timestamp": 1.0, "stamp": 1.0,
             "t_ms": 1e-3, "t_us": 1e-6, "t_ns": 1e-9}
POSE_KEYS = ("x", "y", "z", "qx", "qy", "qz", "qw")
MATRIX_KEYS = tuple(f"m{i}{j}" for i in range(4) for j in range(4))
ORTHO_TOL = 1e-3      # max |R^T R - I| entry of a logged rotation matrix
JSON_SUFFIXES = (".jsonl", ".json", ".ndjson")


@dataclass
class Track:
    """A pose track in one frame. `lines[i]` is the file line of sample i (for messages)."""

    t: np.ndarray          # (n,) s, starting at 0
    xyz: np.ndarray        # (n, 3) m
    quat: np.ndarray       # (n, 4) xyzw, unit
    lines: np.ndarray      # (n,) int
    warnings: list[str] = field(default_factory=list)

    def transformed(self, X_WC: pin.SE3) -> "Track":
        """The track expressed in W, given its frame C's pose X_WC."""
        xyz = self.xyz @ X_WC.rotation.T + X_WC.translation
        quat = (Rotation.from_matrix(X_WC.rotation) * Rotation.from_quat(self.quat)).as_quat()
        return Track(self.t, xyz, quat, self.lines, list(self.warnings))


@dataclass(frozen=True)
class QualityLimits:
    """Thresholds of the gap and outlier reports (defaults suit a hand-moved box tracked at >= 5 Hz)."""

    gap_s: float = 0.2              # a step longer than max(gap_s, gap_factor * median step) is a gap
    gap_factor: float = 2.5
    max_speed: float = 1.5          # m/s
    min_jump: float = 0.03          # m: below this a step is never an outlier (tracker noise)
    max_ang_speed_deg: float = 360.0
    min_ang_jump_deg: float = 20.0


# ------------------------------------------------------------------------------------- reading
def _is_json(path: Path, first: str) -> bool:
    return path.suffix.lower() in JSON_SUFFIXES or first.lstrip().startswith("{")


def _data_lines(path: Path) -> list[tuple[int, str]]:
    text = read_text(path)
    out = [(i + 1, ln) for i, ln in enumerate(text.splitlines())
           if ln.strip() and not ln.lstrip().startswith("#")]
    if not out:
        raise FormatError(path, "", None, "the log is empty (no samples)")
    return out


def _time_key(keys, path: Path, line: int) -> str:
    found = [k for k in keys if k in TIME_KEYS]
    if len(found) != 1:
        raise FormatError(path, "t", line, ("several time columns: " + ", ".join(found)) if found else
                          "missing time column (one of: " + ", ".join(TIME_KEYS) + ")")
    return found[0]


def _pose_keys(keys, path: Path, line: int) -> tuple[str, ...]:
    keys = set(keys)
    has_q, has_m = keys & set(POSE_KEYS), keys & set(MATRIX_KEYS)
    if has_q and has_m:
        raise FormatError(path, "", line, "give the pose as x..qw or as m00..m33, not both")
    want = MATRIX_KEYS if has_m else POSE_KEYS
    missing = [k for k in want if k not in keys]
    if missing:
        raise FormatError(path, missing[0], line, "missing column(s) " + ", ".join(missing) +
                          " (need t and x, y, z, qx, qy, qz, qw, or t and m00 .. m33)")
    return want


def _to_float(value, path: Path, line: int, key: str) -> float:
    if isinstance(value, bool):
        raise FormatError(path, key, line, f"not a number: {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise FormatError(path, key, line, f"not a number: {value!r}") from None


def _read_csv(path: Path, lines: list[tuple[int, str]]) -> tuple[list[str], np.ndarray, np.ndarray]:
    head_line, head = lines[0]
    header = [h.strip() for h in next(csv.reader([head]))]
    if len(set(header)) != len(header):
        dup = next(h for h in header if header.count(h) > 1)
        raise FormatError(path, dup, head_line, "duplicate column")
    rows, nums = [], []
    for line, text in lines[1:]:
        row = next(csv.reader(io.StringIO(text)))
        if len(row) != len(header):
            raise FormatError(path, "", line, f"row has {len(row)} fields, the header has {len(header)}")
        rows.append(row)
        nums.append(line)
    if not rows:
        raise FormatError(path, "", head_line, "the log is empty (a header but no samples)")
    return header, np.array(rows, dtype=object), np.array(nums)


def _columns(path, header, cells, line_no, keys) -> np.ndarray:
    """The float columns `keys` (n, k); a cell that is not a number is reported at its line."""
    idx = [header.index(k) for k in keys]
    sub = cells[:, idx]
    try:
        return sub.astype(float)
    except ValueError:
        for r in range(sub.shape[0]):
            for c, k in enumerate(keys):
                _to_float(sub[r, c].strip(), path, int(line_no[r]), k)
        raise


def _json_record(path: Path, line: int, rec) -> dict[str, float]:
    """Flatten one JSON-lines record to the CSV column names."""
    if not isinstance(rec, dict):
        raise FormatError(path, "", line, "expected a JSON object per line")
    flat = {}
    for k, v in rec.items():
        if k in ("xyz", "quat_xyzw", "matrix"):
            arr = v
            names = {"xyz": POSE_KEYS[:3], "quat_xyzw": POSE_KEYS[3:], "matrix": MATRIX_KEYS}[k]
            if k == "matrix" and isinstance(v, list) and v and all(isinstance(r, list) for r in v):
                if len(v) != 4 or any(len(r) != 4 for r in v):
                    raise FormatError(path, k, line, "matrix must be 4x4 (or 16 numbers, row-major)")
                arr = [x for r in v for x in r]
            if not isinstance(arr, list) or len(arr) != len(names):
                raise FormatError(path, k, line, f"expected a list of {len(names)} numbers")
            for name, x in zip(names, arr):
                flat[name] = _to_float(x, path, line, k)
        else:
            flat[k] = v
    return flat


def _read_jsonl(path: Path, lines: list[tuple[int, str]]):
    records, nums = [], []
    for line, text in lines:
        try:
            rec = json.loads(text)
        except json.JSONDecodeError as e:
            raise FormatError(path, "", line, f"invalid JSON: {e.msg} (column {e.colno})") from None
        records.append(_json_record(path, line, rec))
        nums.append(line)
    keys = list(records[0])
    tkey = _time_key(keys, path, nums[0])
    pkeys = _pose_keys(keys, path, nums[0])
    ignored = sorted(set(keys) - {tkey, *pkeys})
    data = np.empty((len(records), 1 + len(pkeys)))
    for r, (rec, line) in enumerate(zip(records, nums)):
        for c, k in enumerate((tkey, *pkeys)):
            if k not in rec:
                raise FormatError(path, k, line, "missing key")
            data[r, c] = _to_float(rec[k], path, line, k)
    return tkey, pkeys, ignored, data, np.array(nums)


def read_log(path: str | Path, limits: QualityLimits = QualityLimits()) -> Track:
    """Parse and check a tracker log (module docstring); a malformed log raises a one-line
    `FormatError` naming the file, the line and the field."""
    path = Path(path)
    lines = _data_lines(path)
    if _is_json(path, lines[0][1]):
        tkey, pkeys, ignored, data, line_no = _read_jsonl(path, lines)
    else:
        header, cells, line_no = _read_csv(path, lines)
        tkey = _time_key(header, path, lines[0][0])
        pkeys = _pose_keys(header, path, lines[0][0])
        ignored = [h for h in header if h not in (tkey, *pkeys)]
        data = _columns(path, header, cells, line_no, (tkey, *pkeys))
    keys = (tkey, *pkeys)
    bad = ~np.isfinite(data)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise FormatError(path, keys[c], int(line_no[r]), f"not a finite number ({data[r, c]})")
    t = data[:, 0] * TIME_KEYS[tkey]
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0)) + 1
        raise FormatError(path, tkey, int(line_no[i]), f"time {data[i, 0]:.9g} is not after the previous "
                          f"sample's {data[i - 1, 0]:.9g} (time must increase strictly)")
    if pkeys == POSE_KEYS:
        xyz, quat = data[:, 1:4], data[:, 4:8]
        norm = np.linalg.norm(quat, axis=1)
        off = np.abs(norm - 1.0) > QUAT_NORM_TOL
        if off.any():
            i = int(np.argmax(off))
            raise FormatError(path, "qx..qw", int(line_no[i]), f"quaternion norm is {norm[i]:.4f}, not 1 "
                              f"(tolerance {QUAT_NORM_TOL})")
        quat = quat / norm[:, None]
    else:
        M = data[:, 1:].reshape(-1, 4, 4)
        xyz, quat = _matrices_to_poses(M, lambda i, field, msg: FormatError(path, field, int(line_no[i]), msg))
    track = Track(t - t[0], xyz, quat, line_no)
    if ignored:
        track.warnings.append(f"{path}: ignored column(s) " + ", ".join(ignored))
    track.warnings += [f"{path}: {w}" for w in track_warnings(track.t, track.xyz, track.quat, limits)]
    return track


def _matrices_to_poses(M: np.ndarray, error) -> tuple[np.ndarray, np.ndarray]:
    """(xyz, quat) of homogeneous matrices (n, 4, 4); `error(i, field, msg)` builds the exception."""
    bottom = np.abs(M[:, 3] - np.array([0.0, 0.0, 0.0, 1.0])).max(axis=1) > ORTHO_TOL
    if bottom.any():
        i = int(np.argmax(bottom))
        raise error(i, "m30..m33", f"bottom row is {M[i, 3].tolist()}, not [0, 0, 0, 1]")
    R = M[:, :3, :3]
    ortho = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    if np.any(ortho > ORTHO_TOL):
        i = int(np.argmax(ortho > ORTHO_TOL))
        raise error(i, "m00..m22", f"rotation part is not orthonormal (max |R^T R - I| = {ortho[i]:.2g}, "
                    f"tolerance {ORTHO_TOL})")
    det = np.linalg.det(R)
    if np.any(det < 0):
        i = int(np.argmax(det < 0))
        raise error(i, "m00..m22", "rotation part is a reflection (determinant -1)")
    return M[:, :3, 3].copy(), Rotation.from_matrix(R).as_quat()


def track_warnings(t: np.ndarray, xyz: np.ndarray, quat: np.ndarray,
                   limits: QualityLimits = QualityLimits()) -> list[str]:
    """Gaps and outliers of a track, one message each kind, listing the times."""
    out = []
    if len(t) < 2:
        return out
    dt = np.diff(t)
    gap = max(limits.gap_s, limits.gap_factor * float(np.median(dt)))
    gaps = np.flatnonzero(dt > gap)
    if gaps.size:
        out.append(f"{gaps.size} gap(s) longer than {gap:.3f} s: " +
                   _times([f"{t[i]:.3f}-{t[i + 1]:.3f} s" for i in gaps]))
    dp = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    rot = Rotation.from_quat(quat)
    dth = (rot[:-1].inv() * rot[1:]).magnitude()
    jump_p = dp > np.maximum(limits.max_speed * dt, limits.min_jump)
    jump_r = dth > np.maximum(math.radians(limits.max_ang_speed_deg) * dt,
                              math.radians(limits.min_ang_jump_deg))
    jumps = np.flatnonzero(jump_p | jump_r)
    if jumps.size:
        out.append(f"{jumps.size} outlier step(s) (jump above {limits.max_speed} m/s or "
                   f"{limits.max_ang_speed_deg:g} deg/s, and above {limits.min_jump * 1e3:g} mm or "
                   f"{limits.min_ang_jump_deg:g} deg): " +
                   _times([f"t={t[i + 1]:.3f} s ({dp[i] * 1e3:.0f} mm, {math.degrees(dth[i]):.0f} deg)"
                           for i in jumps]))
    return out


def _times(items: list[str], limit: int = 10) -> str:
    return ", ".join(items[:limit]) + (f", ... ({len(items) - limit} more)" if len(items) > limit else "")


# ------------------------------------------------------------------------------------- extrinsic
def load_extrinsic(path: str | Path) -> pin.SE3:
    """X_WC from a YAML file: a pose mapping {xyz, quat_xyzw | rpy_deg}, {matrix: 4x4} or a bare 4x4."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise FormatError(path, "", None, "no such file") from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise FormatError(path, "", mark.line + 1 if mark else None, "invalid YAML") from None
    if isinstance(data, dict) and "matrix" not in data:
        data, node = read_yaml(path)
        return validate(Pose, data, node, path).X
    where = "matrix" if isinstance(data, dict) else ""
    M = data["matrix"] if isinstance(data, dict) else data
    if isinstance(data, dict) and set(data) != {"matrix"}:
        raise FormatError(path, next(k for k in data if k != "matrix"), None, "unknown key")
    try:
        M = np.asarray(M, dtype=float)
    except (TypeError, ValueError):
        raise FormatError(path, where, None, "expected a 4x4 matrix of numbers") from None
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise FormatError(path, where, None, f"expected a finite 4x4 matrix, got shape {M.shape}")
    xyz, quat = _matrices_to_poses(M[None], lambda i, f, msg: FormatError(path, where or f, None, msg))
    return pin.SE3(Rotation.from_quat(quat[0]).as_matrix(), xyz[0])


# ------------------------------------------------------------------------------------- demo I/O
def demo_from_track(track: Track, scene_path: str | Path, out_path: str | Path, *, name: str,
                    primitives: list[str] | None = None, notes: str | None = None) -> Demo:
    """An unsegmented Demo (no switch times yet) holding a world-frame track."""
    scene_rel = os.path.relpath(Path(scene_path).resolve(), Path(out_path).resolve().parent)
    data = {"name": name, "scene": scene_rel, "primitives": list(primitives or []),
            "trajectory": {"t": track.t.tolist(), "xyz": track.xyz.tolist(), "quat_xyzw": track.quat.tolist()},
            "source": Source(kind="tracker", notes=notes).model_dump(exclude_none=True)}
    return validate(Demo, data, None, out_path, context={"unsegmented": True})


def export_log(demo: Demo, path: str | Path, X_WC: pin.SE3 | None = None) -> None:
    """Write a demo's track as a CSV log (t, x, y, z, qx, qy, qz, qw) in frame C (world if None)."""
    t, xyz, quat = demo.trajectory.arrays
    track = Track(t, xyz, quat, np.zeros(len(t), int))
    if X_WC is not None:
        track = track.transformed(X_WC.inverse())
    body = np.column_stack([track.t, track.xyz, track.quat])
    buf = io.StringIO()
    buf.write("t," + ",".join(POSE_KEYS) + "\n")
    np.savetxt(buf, body, delimiter=",", fmt="%.17g")
    Path(path).write_text(buf.getvalue())
