"""`extretarget track` (mounted by extretarget/cli.py): run the tag tracker on a video or a camera,
publish the poses on ZeroMQ (FORMATS.md pose stream) and/or write them as a tracker log. Thin: parse,
call the library, print."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Optional

import typer

from ..console import console, err_console
from ..console import fail as _fail


def track(
    camera: Path = typer.Option(..., "--camera", help="camera.yaml (intrinsics and X_WC)."),
    tags: Path = typer.Option(..., "--tags", help="tags.yaml (tags and the objects they are on)."),
    video: Optional[Path] = typer.Option(None, "--video", help="A video file."),
    device: Optional[str] = typer.Option(None, "--device", help="A camera: OpenCV index or URL (0, "
                                         "rtsp://..), or realsense[:SERIAL] (the realsense extra)."),
    publish: Optional[str] = typer.Option(None, "--publish", metavar="ADDRESS",
                                          help="Publish every pose on this ZeroMQ PUB address, e.g. "
                                          "tcp://127.0.0.1:5557 (the perception extra)."),
    objects: Optional[str] = typer.Option(None, "--objects", metavar="A,B", help="Track only these "
                                          "objects (default: every object of tags.yaml)."),
    log: Optional[Path] = typer.Option(None, "-o", "--log", help="Also write the world-frame poses of the "
                                       "first object as a tracker-log CSV (seen frames only; "
                                       "record-demo --from-log reads it)."),
    pace: bool = typer.Option(True, "--pace/--no-pace", help="Play a video file at its frame rate (as a "
                              "live camera would deliver it; only with --publish)."),
    max_frames: Optional[int] = typer.Option(None, "--max-frames", help="Stop after this many frames."),
):
    """Track tagged objects in a video or a live camera and publish their poses X_WO."""
    from ..formats import FormatError
    from . import require_opencv

    if (video is None) == (device is None):
        _fail("give exactly one of --video FILE or --device DEVICE")
    if publish is None and log is None:
        _fail("nothing to do: give --publish ADDRESS and/or -o LOG")
    try:
        require_opencv()
        from .config import load_camera, load_tags
        from .sources import open_source
        from .tracker import TagTracker
        from .video import check_size
        cam, tag_set = load_camera(camera), load_tags(tags)
        names = [o.strip() for o in objects.split(",")] if objects else tag_set.objects
        unknown = [o for o in names if o not in tag_set.objects]
        if unknown:
            raise FormatError(tags, "tags", None, f"no tag is on {unknown[0]!r} (tags.yaml has "
                              + ", ".join(repr(o) for o in tag_set.objects) + ")")
        src = open_source(video, device, cam.size)
        check_size(cam, src.size, str(video or device), camera)
        tracker = TagTracker(cam, tag_set, names)
        publisher = _publisher(publish) if publish else None
    except (FormatError, ValueError) as e:
        _fail(str(e))
    live = video is None
    t0 = time.time()
    rows, seen, n = [], dict.fromkeys(names, 0), 0
    start = time.perf_counter()
    try:
        for k, t, img in src:
            if max_frames is not None and k >= max_frames:
                break
            stamp = t if live else t0 + t          # capture time on this machine's clock
            if not live and publisher is not None and pace:
                time.sleep(max(0.0, stamp - time.time()))
            for est in tracker.update(img, t):
                seen[est.object] += est.seen
                if publisher is not None:
                    publisher.publish(_sample(stamp, est))
                if log is not None and est.object == names[0] and est.seen:
                    rows.append((t, est.X_WO))
            n = k + 1
    except KeyboardInterrupt:
        err_console.print("interrupted")
    finally:
        if publisher is not None:
            publisher.close()
    secs = time.perf_counter() - start
    if log is not None:
        _write_log(log, rows)
    console.print(f"{n} frames in {secs:.1f} s ({n / max(secs, 1e-9):.0f} frames/s); seen: "
                  + ", ".join(f"{o} {seen[o]}/{n}" for o in names)
                  + (f"; published on {publish}" if publish else "") + (f"; wrote {log}" if log else ""),
                  highlight=False)


def _publisher(address: str):
    from ..backends.pose_stream import PosePublisher
    try:
        return PosePublisher(address)
    except ImportError:
        raise ValueError("--publish needs pyzmq (the perception extra): pip install pyzmq") from None
    except Exception as e:  # zmq.ZMQError: bad address, port in use
        raise ValueError(f"--publish {address}: {e}") from None


def _sample(stamp: float, est):
    from ..backends.pose_stream import PoseSample
    return PoseSample(t=stamp, object=est.object, X=est.X_WO)


def _write_log(path: Path, rows) -> None:
    """A tracker-log CSV (t, x, y, z, qx, qy, qz, qw) in W, written atomically."""
    import numpy as np

    from ..geometry import xyz_quat
    body = np.array([[t, *xyz_quat(X)[0], *xyz_quat(X)[1]] for t, X in rows]).reshape(-1, 8)
    tmp = path.with_name(path.name + ".tmp")
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(tmp, body, delimiter=",", fmt="%.9g", header="t,x,y,z,qx,qy,qz,qw", comments="")
    tmp.replace(path)


def calibrate_camera(
    images: list[Path] = typer.Argument(..., help="Images of a ChArUco board, or one video (every "
                                        "--every-th frame is used)."),
    output: Path = typer.Option(..., "-o", "--output", help="camera.yaml to write."),
    squares: str = typer.Option("7x5", "--squares", metavar="NXxNY", help="Chessboard squares along x and y."),
    square: float = typer.Option(0.04, "--square", help="Edge of a chessboard square, m."),
    marker: float = typer.Option(0.03, "--marker", help="Edge of a marker, m."),
    dictionary: str = typer.Option("DICT_4X4_50", "--dictionary", help="The board's ArUco dictionary."),
    extrinsic: Optional[Path] = typer.Option(None, "--extrinsic", metavar="X_WC.yaml",
                                             help="The camera pose in W: {xyz, quat_xyzw | rpy_deg}, "
                                             "{matrix: 4x4} or a 4x4 list (default: identity, to edit)."),
    every: int = typer.Option(10, "--every", min=1, help="With a video: use every N-th frame."),
    name: Optional[str] = typer.Option(None, "--name", help="camera_name to write."),
):
    """Fit a camera's intrinsics (K, plumb_bob distortion) to views of a ChArUco board and write camera.yaml."""
    import pinocchio as pin

    from ..demos.tracker_log import load_extrinsic
    from ..formats import FormatError, dump_yaml
    from . import require_opencv

    try:
        cv2 = require_opencv()
        from .calibrate import Board, calibrate
        from .config import Camera, camera_yaml
        try:
            nx, ny = (int(v) for v in squares.lower().split("x"))
        except ValueError:
            raise ValueError(f"--squares must be NXxNY, e.g. 7x5, got {squares!r}") from None
        X_WC = load_extrinsic(extrinsic) if extrinsic is not None else pin.SE3.Identity()
        frames = list(_calibration_images(cv2, images, every))
        cal = calibrate(frames, Board((nx, ny), square, marker, dictionary))
    except (FormatError, ValueError) as e:
        _fail(str(e))
    data = camera_yaml(cal.K, cal.size, X_WC, name)
    data["distortion_coefficients"]["data"] = cal.dist.tolist()
    Camera.model_validate(data)
    dump_yaml(data, output)
    console.print(f"wrote {output}: {cal.views} views, reprojection rms {cal.rms_px:.3f} px, fx {cal.K[0, 0]:.1f} "
                  f"fy {cal.K[1, 1]:.1f} cx {cal.K[0, 2]:.1f} cy {cal.K[1, 2]:.1f}", highlight=False)
    if extrinsic is None:
        err_console.print(f"[yellow]warning:[/] X_WC in {output} is the identity: set the camera's pose in W",
                          highlight=False)


def _calibration_images(cv2, paths: list[Path], every: int):
    from ..formats import FormatError
    from .sources import VideoFile
    if len(paths) == 1 and paths[0].suffix.lower() not in (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"):
        yield from (img for k, _, img in VideoFile(paths[0]) if k % every == 0)
        return
    for p in paths:
        img = cv2.imread(str(p)) if p.is_file() else None
        if img is None:
            raise FormatError(p, "", None, "no such file" if not p.is_file() else "not a readable image")
        yield img
