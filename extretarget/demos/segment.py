"""Segment a demonstration (paper Sec. IV-D): find the freestanding states, place the contact switches
in them, and propose a primitive label per segment from the object's motion and its scene contacts.

Rest detection. The track is resampled on a uniform grid (dropped samples are bridged by
interpolation), rotations are unwrapped into an integrated rotation vector, a running median removes
single-sample tracker spikes, and a Savitzky-Golay filter over `window_s` gives linear and angular
velocities. The object is at rest where both speeds are under their thresholds; rests shorter than
`min_rest_s`, rests with the object off the ground (held in the air: not freestanding) and motions
with no net displacement are discarded. Each contact switch is the middle of a rest between two
motions: the filter smears both ends of a rest by the same amount, so the middle is unbiased.

Labels, from the poses at the rests bounding each motion and the track in between:
- lifted (lowest bounding-box corner rises > `lift` above the ground)          -> grasp
- tilted by ~90 deg about a horizontal axis (the object stood up), at the wall  -> pivot
- planar (tilt < `planar_tilt_deg`): pull if it starts confined, i.e. against the wall and not moving
  toward it, or boxed in between two fixtures on opposite sides (obstacles / wall), since a side push
  has no room there; otherwise push.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin
from scipy.signal import medfilt, savgol_filter
from scipy.spatial.transform import Rotation

from .. import geometry
from ..formats.loader import validate
from ..formats.models import Demo, Scene


class SegmentationError(ValueError):
    """The track cannot be segmented as asked (printed as one line, exit 2)."""


@dataclass(frozen=True)
class SegmentParams:
    rate_hz: float = 30.0              # resampling rate
    median_s: float = 0.2              # running median (spike removal)
    window_s: float = 0.8              # Savitzky-Golay window for the velocities
    v_rest: float = 0.02               # m/s: slower than this (and w_rest) is at rest
    w_rest_deg: float = 10.0           # deg/s
    min_rest_s: float = 0.3            # shorter rests are pauses inside a motion
    min_move: float = 0.01             # m: a motion must displace the object this much ...
    min_turn_deg: float = 5.0          # ... or turn it this much
    support_tol: float = 0.015         # m: lowest corner this close to the ground = standing on it
    lift: float = 0.03                 # m: lowest corner higher than this = lifted (grasp)
    planar_tilt_deg: float = 20.0      # tilt below this = planar motion
    pivot_tilt_deg: tuple[float, float] = (50.0, 130.0)
    horizontal_axis_deg: float = 30.0  # pivot axis within this of the horizontal plane
    contact: float = 0.015             # m: object-fixture distance counted as touching
    enclosure_gap: float = 0.04        # m: fixtures this close on opposite sides box the object in
    toward_wall: float = 0.01          # m: moving this much toward the wall is a push to the wall
    stop_tol: float = 0.0005           # m: a rest ends where the pose leaves it by this (or the noise) ...
    stop_tol_deg: float = 0.2          # ... or turns by this


@dataclass
class Segment:
    t0: float
    t1: float
    label: str                    # proposed primitive
    reason: str
    tilt_deg: float
    lift: float                   # m, max height of the lowest corner
    move: float                   # m, net displacement


@dataclass
class SegmentResult:
    switch_times: list[float]
    rests: list[tuple[float, float]]          # freestanding intervals used as switches
    segments: list[Segment]
    primitives: list[str]                     # the labels written: the user's if given, else proposed
    proposed: list[str]
    disagreements: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


# ------------------------------------------------------------------------------------- signals
def _odd(n: float) -> int:
    n = max(3, int(round(n)))
    return n if n % 2 else n + 1


@dataclass
class _Smoothed:
    t: np.ndarray
    xyz: np.ndarray               # (n, 3) filtered positions
    rot: Rotation                 # resampled rotations (unfiltered)
    v: np.ndarray                 # (n,) m/s
    w: np.ndarray                 # (n,) rad/s
    low: np.ndarray               # (n,) filtered height of the lowest bounding-box corner
    ang: np.ndarray               # (n, 3) filtered integrated rotation vector, rad


def _smooth(t, xyz, quat, corners_O, p: SegmentParams) -> _Smoothed:
    dt = 1.0 / p.rate_hz
    tu = np.arange(0.0, t[-1] + 1e-9, dt)
    pos, q = geometry.interpolate_poses(t, xyz, quat, tu)
    rot = Rotation.from_quat(q)
    # Integrated world-frame rotation vector: continuous through any number of turns.
    inc = (rot[1:] * rot[:-1].inv()).as_rotvec()
    ang = np.vstack([np.zeros(3), np.cumsum(inc, axis=0)])
    k_med, k_sg = _odd(p.median_s * p.rate_hz), _odd(p.window_s * p.rate_hz)
    if len(tu) < k_sg + 2:
        raise SegmentationError(f"the track is too short ({t[-1]:.2f} s) to segment")
    med = lambda a: np.column_stack([medfilt(a[:, k], k_med) for k in range(a.shape[1])])
    pos_m, ang_m = med(pos), med(ang)
    v = np.linalg.norm(savgol_filter(pos_m, k_sg, 2, deriv=1, delta=dt, axis=0), axis=1)
    w = np.linalg.norm(savgol_filter(ang_m, k_sg, 2, deriv=1, delta=dt, axis=0), axis=1)
    low = np.min(np.einsum("nij,cj->nci", rot.as_matrix(), corners_O)[:, :, 2], axis=1) + pos[:, 2]
    low = savgol_filter(medfilt(low, k_med), k_sg, 2)
    return _Smoothed(tu, savgol_filter(pos_m, k_sg, 2, axis=0), rot, v, w, low,
                     savgol_filter(ang_m, k_sg, 2, axis=0))


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """[start, end) index runs where mask is True."""
    d = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


# ------------------------------------------------------------------------------------- scene contacts
class _Fixtures:
    """coal boxes of the object's bounding box, the wall and the obstacles."""

    def __init__(self, scene: Scene):
        obj = scene.object
        self.obj = coal.Box(*obj.extents)
        self.X_OC = pin.SE3(np.eye(3), np.asarray(obj.center_O, dtype=float))
        self.scene = scene
        self.bodies: list[tuple[str, coal.Box, coal.Transform3s]] = []
        if scene.wall is not None:
            self.bodies.append(("wall", coal.Box(*scene.wall.size), _tf(scene.wall.X_WB)))
        for ob in scene.obstacles:
            self.bodies.append((ob.name, coal.Box(*ob.size), _tf(ob.X_WB)))

    def distances(self, X_WO: pin.SE3) -> list[tuple[str, float, np.ndarray]]:
        """(name, distance, unit horizontal direction from the object centre to the body) per fixture."""
        X = X_WO * self.X_OC
        tf, out = _tf(X), []
        for name, shape, tf_b in self.bodies:
            res = coal.DistanceResult()
            d = coal.distance(self.obj, tf, shape, tf_b, coal.DistanceRequest(), res)
            u = (np.asarray(res.getNearestPoint2()) - X.translation)[:2]
            out.append((name, float(d), u / max(np.linalg.norm(u), 1e-9)))
        return out

    def wall_distance(self, X_WO: pin.SE3) -> float | None:
        return next((d for n, d, _ in self.distances(X_WO) if n == "wall"), None) \
            if self.scene.wall is not None else None

    def enclosed(self, X_WO: pin.SE3, gap: float) -> tuple[str, str] | None:
        """Two fixtures closer than `gap` on opposite sides of the object, if any."""
        near = [(n, u) for n, d, u in self.distances(X_WO) if d < gap]
        for i in range(len(near)):
            for j in range(i + 1, len(near)):
                if float(near[i][1] @ near[j][1]) < -0.5:
                    return near[i][0], near[j][0]
        return None


def _tf(X: pin.SE3) -> coal.Transform3s:
    return coal.Transform3s(X.rotation, X.translation)


# ------------------------------------------------------------------------------------- labels
def _label(A: pin.SE3, B: pin.SE3, lift: float, fx: _Fixtures, scene: Scene,
           p: SegmentParams) -> tuple[str, str, float]:
    z = np.array([0.0, 0.0, 1.0])
    tilt = math.degrees(math.acos(np.clip((A.rotation.T @ z) @ (B.rotation.T @ z), -1.0, 1.0)))
    if lift > p.lift:
        return "grasp", f"lifted {lift * 100:.0f} cm off the ground", tilt
    wall_A, wall_B = fx.wall_distance(A), fx.wall_distance(B)
    at_wall = lambda d: d is not None and d < p.contact
    if p.pivot_tilt_deg[0] <= tilt <= p.pivot_tilt_deg[1]:
        axis = pin.log3(B.rotation @ A.rotation.T)
        elev = math.degrees(math.asin(min(1.0, abs(axis[2]) / max(np.linalg.norm(axis), 1e-12))))
        what = f"tilted {tilt:.0f} deg about an axis {elev:.0f} deg off horizontal"
        if elev > p.horizontal_axis_deg:
            return "pivot", what + " (not horizontal: unusual pivot)", tilt
        if not (at_wall(wall_A) or at_wall(wall_B)):
            return "pivot", what + " away from any wall (a pivot needs the wall)", tilt
        return "pivot", what + ", at the wall", tilt
    if tilt > p.planar_tilt_deg:
        return ("pivot" if tilt > 45 else "push"), f"tilted {tilt:.0f} deg: neither planar nor a pivot", tilt
    box = fx.enclosed(A, p.enclosure_gap)
    if box is not None and fx.enclosed(B, p.enclosure_gap) is None:
        return "pull", f"planar, out from between {box[0]} and {box[1]}", tilt
    if at_wall(wall_A):
        toward = float((A.translation - B.translation) @ scene.wall.normal_W)
        if toward < p.toward_wall:
            return "pull", f"planar, starts against the wall and moves {'along' if abs(toward) < 0.02 else 'away from'} it", tilt
    to = " to the wall" if at_wall(wall_B) and not at_wall(wall_A) else ""
    return "push", f"planar on the ground{to}", tilt


# ------------------------------------------------------------------------------------- segmentation
def _rest_middle(s: _Smoothed, r: list[int], p: SegmentParams) -> int:
    """Middle of a rest between where the object stops and starts moving. The speed thresholds
    find the rest's core; its edges are then moved out to where the pose leaves the core's mean by
    more than the noise there (or `stop_tol`), so slow and fast motions around it end alike."""
    a, b = r
    dp = np.linalg.norm(s.xyz - s.xyz[a:b].mean(axis=0), axis=1)
    da = np.linalg.norm(s.ang - s.ang[a:b].mean(axis=0), axis=1)
    tol_p = max(p.stop_tol, 4.0 * float(np.median(dp[a:b])))
    tol_a = max(math.radians(p.stop_tol_deg), 4.0 * float(np.median(da[a:b])))
    moving = (dp > tol_p) | (da > tol_a)
    before, after = np.flatnonzero(moving[:a]), np.flatnonzero(moving[b:])
    start = before[-1] + 1 if before.size else a
    end = b + after[0] - 1 if after.size else b - 1
    return (start + end) // 2


def segment_track(t, xyz, quat, scene: Scene, labels: list[str] | None = None,
                  params: SegmentParams = SegmentParams()) -> SegmentResult:
    """Freestanding rests, contact switches and proposed labels of a world-frame pose track."""
    p = params
    t, xyz, quat = (np.asarray(a, dtype=float) for a in (t, xyz, quat))
    if len(t) < 10 or np.median(np.diff(t)) > 0.25:
        raise SegmentationError(f"segment needs a full pose track (>= 4 Hz); this one has {len(t)} samples "
                                f"over {t[-1]:.1f} s (a keyframe demo?)")
    corners = scene.object.corners_O
    s = _smooth(t, xyz, quat, corners, p)
    rest = (s.v < p.v_rest) & (s.w < math.radians(p.w_rest_deg))
    min_rest = int(round(p.min_rest_s * p.rate_hz))
    notes = []
    runs = [[a, b] for a, b in _runs(rest) if b - a >= min_rest]
    n, k_end = len(s.t), _odd(p.window_s * p.rate_hz)

    def pose(r) -> pin.SE3:
        """Mean pose over a rest [a, b) (a window at the track's ends): one sample is too noisy."""
        a, b = (0, k_end) if r[1] <= 1 else (n - k_end, n) if r[0] >= n - 1 else r
        return pin.SE3(s.rot[a:b].mean().as_matrix(), s.xyz[a:b].mean(axis=0))

    # The track's ends act as rests; consecutive rests with no net displacement between them (the
    # filter's edge effects, the hand bumping the object) are one rest.
    mid = lambda r: (r[0] + r[1] - 1) // 2
    merged: list[list[int]] = []
    for r in [[0, 1], *runs, [n - 1, n]]:
        if merged:
            A, B = pose(merged[-1]), pose(r)
            if (np.linalg.norm(B.translation - A.translation) < p.min_move and
                    math.degrees(geometry.rotation_angle(A.rotation, B.rotation)) < p.min_turn_deg):
                if merged[-1][1] > 1 and r[0] < n - 1 and r[0] > merged[-1][1]:
                    notes.append(f"motion {s.t[merged[-1][1]]:.2f}-{s.t[r[0]]:.2f} s moves the object < "
                                 f"{p.min_move * 100:.0f} cm / {p.min_turn_deg:g} deg: ignored")
                merged[-1] = [min(merged[-1][0], r[0]), max(merged[-1][1], r[1])]
                continue
        merged.append(r)
    if len(merged) < 2:
        raise SegmentationError("the object never moves more than "
                                f"{p.min_move * 100:.0f} cm / {p.min_turn_deg:g} deg")
    # A switch needs a freestanding state: on the ground, not held still in the air.
    interior = []
    for r in merged[1:-1]:
        low = float(np.median(s.low[r[0]:r[1]]))
        if low > p.support_tol:
            notes.append(f"rest {s.t[r[0]]:.2f}-{s.t[r[1] - 1]:.2f} s is {low * 100:.1f} cm off the ground: "
                         "held, not freestanding; not a switch")
        else:
            interior.append(r)
    n_motion = len(interior) + 1
    if labels:
        if n_motion < len(labels):
            raise SegmentationError(
                f"found {n_motion} motion(s) separated by {len(interior)} freestanding rest(s) "
                f"({', '.join(f'{s.t[a]:.1f}-{s.t[b - 1]:.1f} s' for a, b in interior) or 'none'}) but the "
                f"demo names {len(labels)} primitives {labels}; each contact switch needs the object at rest "
                f"on the ground for >= {p.min_rest_s} s")
        if n_motion > len(labels):
            # Keep the longest rests as the switches: pauses inside a primitive are shorter.
            longest = sorted(sorted(interior, key=lambda r: r[1] - r[0])[len(interior) - len(labels) + 1:])
            dropped = [r for r in interior if r not in longest]
            notes.append(f"{n_motion} motions for {len(labels)} labels: the rest(s) at "
                         + ", ".join(f"{s.t[a]:.1f}-{s.t[b - 1]:.1f} s" for a, b in dropped)
                         + " are taken as pauses inside a primitive")
            interior = longest
    switch_idx = [_rest_middle(s, r, p) for r in interior]
    switch_times = [float(s.t[i]) for i in switch_idx]
    # Each motion runs between the middles of the rests around it; its end poses are their mean poses.
    bounds = [mid(merged[0]), *switch_idx, mid(merged[-1])]
    ends = [merged[0], *interior, merged[-1]]
    fx = _Fixtures(scene)
    segments = []
    for k, (i0, i1) in enumerate(zip(bounds[:-1], bounds[1:])):
        A, B = pose(ends[k]), pose(ends[k + 1])
        lift = float(np.max(s.low[i0:i1 + 1]))
        label, reason, tilt = _label(A, B, lift, fx, scene, p)
        segments.append(Segment(float(s.t[i0]), float(s.t[i1]), label, reason, tilt, lift,
                                float(np.linalg.norm(B.translation - A.translation))))
    proposed = [g.label for g in segments]
    disagreements = [f"segment {k + 1} ({g.t0:.1f}-{g.t1:.1f} s): the demo says {user}, the motion looks "
                     f"like {g.label} ({g.reason})"
                     for k, (g, user) in enumerate(zip(segments, labels or [])) if g.label != user]
    return SegmentResult(switch_times, [(float(s.t[a]), float(s.t[b - 1])) for a, b in interior],
                         segments, list(labels) if labels else proposed, proposed, disagreements, notes)


def segment_demo(demo: Demo, scene: Scene, params: SegmentParams = SegmentParams(),
                 use_labels: bool = True) -> SegmentResult:
    """Segment a demo's track against its labels (if it has any and `use_labels`)."""
    return segment_track(*demo.trajectory.arrays, scene, demo.primitives if use_labels else None, params)


def apply(demo: Demo, result: SegmentResult) -> Demo:
    """The demo with the detected switch times and the labels of `result` (validated)."""
    data = demo.model_dump(mode="json", by_alias=True, exclude_none=True)
    data.update(primitives=result.primitives, switch_times=[round(x, 4) for x in result.switch_times])
    out = validate(Demo, data, None, demo.name)
    out._scene_model, out._scene_path = demo._scene_model, demo._scene_path
    return out
