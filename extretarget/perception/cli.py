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
