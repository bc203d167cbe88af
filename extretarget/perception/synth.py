"""Rendered test videos: the scripted demonstrator (`record-demo --from-sim`) filmed by a virtual
camera, with AprilTags on the object's faces, a hand that hides the object for a while, and the
ground truth. Nothing is downloaded: tags come from OpenCV, images from PyBullet's CPU renderer
(TinyRenderer).

A PyBullet GEOM_BOX spreads one texture over every face, so the tagged box is an OBJ written here
with one UV rectangle per face into a texture atlas that holds each face's image (a tag centred on a
plain face). The world is the scene's (ground, wall, obstacles); the object is a visual-only body
placed at the recorded pose of each frame, so the truth is exactly the pose that was rendered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from .. import geometry
from ..formats.models import Pose, Scene

# Outward normal n and tag x axis u of each box face; the tag's y axis is n x u (T = (u, n x u, n)).
FACES = {"+z": ((0, 0, 1), (1, 0, 0)), "-z": ((0, 0, -1), (1, 0, 0)),
         "+x": ((1, 0, 0), (0, 1, 0)), "-x": ((-1, 0, 0), (0, -1, 0)),
         "+y": ((0, 1, 0), (-1, 0, 0)), "-y": ((0, -1, 0), (1, 0, 0))}
FACE_RGB = (214, 196, 160)          # cardboard
HAND_RGBA = (0.87, 0.67, 0.55, 1.0)


@dataclass(frozen=True)
class TagLayout:
    """One tag centred on each face of a box: `fill` of the face's shorter edge, at most `max_size`."""

    first_id: int = 0
    fill: float = 0.7
    max_size: float = 0.10
    px_per_m: float = 2500.0         # texture resolution

    def tags(self, extents, obj: str) -> list[dict]:
        """tags.yaml entries (id, size, object, X_OT) of a box centred on O."""
        out = []
        for k, (name, (n, u)) in enumerate(FACES.items()):
            n, u = np.array(n, float), np.array(u, float)
            v = np.cross(n, u)
            side = min(np.abs(u) @ extents, np.abs(v) @ extents)
            size = round(float(min(self.fill * side, self.max_size)), 4)
            X_OT = pin.SE3(np.column_stack([u, v, n]), 0.5 * (np.abs(n) @ extents) * n)
            out.append({"id": self.first_id + k, "size": size, "object": obj,
                        "X_OT": Pose.from_se3(X_OT).model_dump()})
        return out


def _face_image(width_m: float, height_m: float, tag_id: int, tag_size: float, px_per_m: float) -> np.ndarray:
    import cv2
    w, h = max(8, round(width_m * px_per_m)), max(8, round(height_m * px_per_m))
    img = np.empty((h, w, 3), np.uint8)
    img[:] = FACE_RGB
    s = round(tag_size * px_per_m)
    quiet = round(s / 8)            # one cell of white around the black square
    d = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_APRILTAG_36h11)
    mark = cv2.cvtColor(cv2.aruco.generateImageMarker(d, tag_id, s), cv2.COLOR_GRAY2RGB)
    y0, x0 = (h - s) // 2, (w - s) // 2
    img[max(0, y0 - quiet):y0 + s + quiet, max(0, x0 - quiet):x0 + s + quiet] = 255
    img[y0:y0 + s, x0:x0 + s] = mark
    return img


def write_tagged_box(extents, tags: list[dict], out_dir: Path, stem: str, px_per_m: float) -> tuple[Path, Path]:
    """An OBJ of the box (centred on O) with per-face UVs, and its texture atlas (PNG)."""
    import cv2
    extents = np.asarray(extents, float)
    faces, images = [], []
    for (name, (n, u)), tag in zip(FACES.items(), tags):
        n, u = np.array(n, float), np.array(u, float)
        v = np.cross(n, u)
        a, b = np.abs(u) @ extents, np.abs(v) @ extents
        faces.append((n, u, v, a, b))
        images.append(_face_image(a, b, tag["id"], tag["size"], px_per_m))
    width = max(im.shape[1] for im in images)
    atlas = np.full((sum(im.shape[0] for im in images), width, 3), 255, np.uint8)
    lines, row, vi = [f"# tagged box {stem}: one UV rectangle per face"], 0, 1
    for (n, u, v, a, b), im in zip(faces, images):
        h, w = im.shape[:2]
        atlas[row:row + h, :w] = im
        # Texture v runs up from the atlas' bottom edge (OpenGL); the face image's top row is at +v.
        u0, u1 = 0.0, w / width
        v1 = 1.0 - row / atlas.shape[0]
        v0 = 1.0 - (row + h) / atlas.shape[0]
        c = 0.5 * (np.abs(n) @ extents) * n
        for su, sv, tu, tv in ((-1, -1, u0, v0), (1, -1, u1, v0), (1, 1, u1, v1), (-1, 1, u0, v1)):
            p = c + 0.5 * su * a * u + 0.5 * sv * b * v
            lines += [f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}", f"vt {tu:.6f} {tv:.6f}",
                      f"vn {n[0]:.0f} {n[1]:.0f} {n[2]:.0f}"]
        q = [f"{vi + k}/{vi + k}/{vi + k}" for k in range(4)]
        lines += [f"f {q[0]} {q[1]} {q[2]}", f"f {q[0]} {q[2]} {q[3]}"]
        vi += 4
        row += h
    out_dir.mkdir(parents=True, exist_ok=True)
    obj, png = out_dir / f"{stem}.obj", out_dir / f"{stem}.png"
    obj.write_text("\n".join(lines) + "\n")
    cv2.imwrite(str(png), cv2.cvtColor(atlas, cv2.COLOR_RGB2BGR))
    return obj, png


def write_board(board, out_dir: Path, px_per_m: float = 2500.0, margin: float = 0.02) -> tuple[Path, Path]:
    """A ChArUco board (`calibrate.Board`) as a flat card: an OBJ quad in its xy plane (facing +z,
    centred on its frame) with a white margin, and its texture."""
    import cv2
    w, h = board.squares[0] * board.square, board.squares[1] * board.square
    px = (round((w + 2 * margin) * px_per_m), round((h + 2 * margin) * px_per_m))
    img = board.opencv().generateImage(px, marginSize=round(margin * px_per_m))
    a, b = 0.5 * (w + 2 * margin), 0.5 * (h + 2 * margin)
    lines = ["# ChArUco card"]
    for x, y, u, v in ((-a, -b, 0, 0), (a, -b, 1, 0), (a, b, 1, 1), (-a, b, 0, 1)):
        lines += [f"v {x:.6f} {y:.6f} 0", f"vt {u} {v}", "vn 0 0 1"]
    lines += ["f 1/1/1 2/2/2 3/3/3", "f 1/1/1 3/3/3 4/4/4"]
    out_dir.mkdir(parents=True, exist_ok=True)
    obj, png = out_dir / "board.obj", out_dir / "board.png"
    obj.write_text("\n".join(lines) + "\n")
    cv2.imwrite(str(png), img)
    return obj, png


def look_at(eye, target, up=(0.0, 0.0, 1.0)) -> pin.SE3:
    """X_WC of an OpenCV camera at `eye` looking at `target` (image up toward `up`)."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    return pin.SE3(np.column_stack([x, np.cross(z, x), z]), eye)


def pinhole(width: int, height: int, f: float) -> np.ndarray:
    """K (OpenCV convention: pixel centres at integer coordinates) of TinyRenderer's image for a
    vertical focal length f in pixels. TinyRenderer samples window coordinate x at pixel column x and
    writes row H - 1 - y, hence cx = W/2 and cy = H/2 - 1; a fit of 300 detected tag corners against
    their true projections agreed (cx 320.0, cy 238.8 at 640x480; residual 0.5 px rms either way)."""
    return np.array([[f, 0.0, 0.5 * width], [0.0, f, 0.5 * height - 1.0], [0.0, 0.0, 1.0]])


class TagRenderer:
    """A scene with a tagged object, rendered by TinyRenderer through an OpenCV pinhole camera."""

    def __init__(self, scene: Scene, K: np.ndarray, size: tuple[int, int], X_WC: pin.SE3,
                 obj_path: Path, texture_path: Path, hand_size: float = 0.16):
        import pybullet as pb

        from ..backends.world import build_world
        self.pb, self.size = pb, size
        self.c = pb.connect(pb.DIRECT)
        w = build_world(self.c, scene, dt=1.0 / 240.0)
        pb.removeBody(w.object, physicsClientId=self.c)     # replaced by the tagged, visual-only box
        vis = pb.createVisualShape(pb.GEOM_MESH, fileName=str(obj_path), physicsClientId=self.c)
        self.object = pb.createMultiBody(0.0, -1, vis, physicsClientId=self.c)
        tex = pb.loadTexture(str(texture_path), physicsClientId=self.c)
        pb.changeVisualShape(self.object, -1, textureUniqueId=tex, rgbaColor=[1, 1, 1, 1], physicsClientId=self.c)
        half = [0.5 * hand_size, 0.5 * hand_size, 0.01]
        hv = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=HAND_RGBA, physicsClientId=self.c)
        self.hand = pb.createMultiBody(0.0, -1, hv, [0, 0, -10], physicsClientId=self.c)
        self.X_WC = X_WC
        z, y = X_WC.rotation[:, 2], X_WC.rotation[:, 1]
        eye = X_WC.translation
        self.view = pb.computeViewMatrix(eye.tolist(), (eye + z).tolist(), (-y).tolist())
        W, H = size
        fov_deg = math.degrees(2.0 * math.atan(0.5 * H / K[1, 1]))
        self.proj = pb.computeProjectionMatrixFOV(fov_deg, W / H, 0.05, 5.0)

    def render(self, X_WO: pin.SE3, hand: pin.SE3 | None = None) -> np.ndarray:
        """RGB image (H, W, 3) uint8 with the object at X_WO and the hand at `hand` (or out of view)."""
        pb, c = self.pb, self.c
        p, q = geometry.xyz_quat(X_WO)
        pb.resetBasePositionAndOrientation(self.object, p.tolist(), q.tolist(), physicsClientId=c)
        hp, hq = geometry.xyz_quat(hand) if hand is not None else (np.array([0, 0, -10.0]), np.array([0, 0, 0, 1.0]))
        pb.resetBasePositionAndOrientation(self.hand, hp.tolist(), hq.tolist(), physicsClientId=c)
        W, H = self.size
        img = pb.getCameraImage(W, H, self.view, self.proj, renderer=pb.ER_TINY_RENDERER,
                                lightDirection=(self.X_WC.translation + [0, 0, 1.0]).tolist(),
                                lightAmbientCoeff=0.6, lightDiffuseCoeff=0.45, lightSpecularCoeff=0.0,
                                shadow=0, flags=pb.ER_NO_SEGMENTATION_MASK, physicsClientId=c)[2]
        return np.asarray(img, np.uint8).reshape(H, W, 4)[:, :, :3]

    def hand_over(self, X_WO: pin.SE3, frac: float = 0.45) -> pin.SE3:
        """A hand between the camera and the object, `frac` of the way from the object, facing the camera."""
        eye = self.X_WC.translation
        p = X_WO.translation + frac * (eye - X_WO.translation)
        X = look_at(eye, p)
        return pin.SE3(X.rotation, p)

    def close(self) -> None:
        self.pb.disconnect(physicsClientId=self.c)


@dataclass(frozen=True)
class VideoSpec:
    size: tuple[int, int] = (640, 480)
    f_px: float = 600.0
    fps: float = 30.0
    eye_offset: tuple[float, float, float] = (-0.45, -0.35, 0.45)   # camera position from the scene's target
    fourcc: str = "mp4v"                 # FFV1 (in .avi/.mkv) is lossless
    hide_s: float = 0.6                  # how long the hand hides the object, in the middle of stroke 0
    max_s: float | None = None           # render only the first max_s seconds (short test clips)


@dataclass
class RenderedDemo:
    video: Path
    camera: Path
    tags: Path
    truth: Path                          # tracker-log CSV of the rendered X_WO per frame, + `hidden`
    primitives: list[str]
    switch_times: list[float]
    hidden: tuple[float, float]          # s, the hand's window


def render_demo(scene_path: Path, task: str, out_dir: Path, spec: VideoSpec = VideoSpec(),
                progress=None) -> RenderedDemo:
    """Play the scripted demonstrator of `task` in the demo scene (physics, as `record-demo
    --from-sim`), film it and write video, camera.yaml, tags.yaml and truth.csv into out_dir.
    `progress(i, n)` is called per frame."""
    import cv2

    from ..demos import record
    from ..formats import dump_yaml, load_scene
    from .config import camera_yaml

    scene = load_scene(scene_path)
    params = record.TaskParams()
    script = record.schedule(record.plan_task(scene, task, params), params)
    rec = record.play(scene, script, task, rate_hz=spec.fps)
    t, xyz, quat = rec.t - rec.t[0], rec.xyz, rec.quat
    if spec.max_s is not None:
        keep = t <= spec.max_s
        t, xyz, quat = t[keep], xyz[keep], quat[keep]
    s0 = script.strokes[0]
    mid = script.starts[0] + 0.5 * s0.duration
    hidden = (mid - 0.5 * spec.hide_s, mid + 0.5 * spec.hide_s)

    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    target = np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.05])
    X_WC = look_at(target + np.asarray(spec.eye_offset), target)
    K = pinhole(*spec.size, spec.f_px)
    out_dir.mkdir(parents=True, exist_ok=True)
    layout = TagLayout()
    tags = layout.tags(scene.object.extents, scene.object.name)
    obj, png = write_tagged_box(scene.object.extents, tags, out_dir, "tagged_" + scene.object.name, layout.px_per_m)
    cam_path, tags_path = out_dir / "camera.yaml", out_dir / "tags.yaml"
    dump_yaml(camera_yaml(K, spec.size, X_WC, name="rendered"), cam_path)
    dump_yaml({"family": "tag36h11", "tags": tags}, tags_path)

    suffix = ".mp4" if spec.fourcc == "mp4v" else ".avi"
    video = out_dir / f"{task}{suffix}"
    writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*spec.fourcc), spec.fps, spec.size)
    if not writer.isOpened():
        raise RuntimeError(f"OpenCV cannot write {video} with codec {spec.fourcc}")
    renderer = TagRenderer(scene, K, spec.size, X_WC, obj, png)
    hid = (t >= hidden[0]) & (t <= hidden[1])
    try:
        for i in range(len(t)):
            X = geometry.se3(xyz[i], quat[i])
            img = renderer.render(X, renderer.hand_over(X) if hid[i] else None)
            writer.write(cv2.cvtColor(img, cv2.COLOR_RGB2BGR))
            if progress is not None:
                progress(i + 1, len(t))
    finally:
        writer.release()
        renderer.close()
    truth = out_dir / "truth.csv"
    body = np.column_stack([t, xyz, quat, hid.astype(int)])
    np.savetxt(truth, body, delimiter=",", fmt=["%.6f"] + ["%.9f"] * 7 + ["%d"],
               header="t,x,y,z,qx,qy,qz,qw,hidden", comments="")
    dump_yaml({"scene": str(Path(scene_path).resolve()), "task": task, "video": video.name,
               "primitives": rec.primitives, "switch_times": [round(x, 4) for x in rec.switch_times],
               "hidden_s": [round(x, 4) for x in hidden], "fps": spec.fps}, out_dir / "meta.yaml")
    return RenderedDemo(video, cam_path, tags_path, truth, rec.primitives, rec.switch_times, hidden)
