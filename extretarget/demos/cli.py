"""`extretarget record-demo` and `extretarget segment` (mounted by extretarget/cli.py). Thin: parse,
call the library, print."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import typer
from rich.table import Table

from ..console import console, err_console
from ..console import fail as _fail
from ..console import parse_pair


def _warn(lines):
    for w in lines:
        err_console.print(f"[yellow]warning:[/] {w}", highlight=False, soft_wrap=True)


def _print_segments(result, title: str) -> None:
    table = Table(title=title)
    for col in ("#", "t (s)", "label", "proposed", "tilt deg", "lift cm", "moved cm"):
        table.add_column(col, no_wrap=True)
    for k, (g, label) in enumerate(zip(result.segments, result.primitives)):
        mark = "" if g.label == label else "[yellow]"
        table.add_row(str(k + 1), f"{g.t0:.2f}-{g.t1:.2f}", label, f"{mark}{g.label}", f"{g.tilt_deg:.0f}",
                      f"{g.lift * 100:.1f}", f"{g.move * 100:.1f}")
    console.print(table)
    for k, g in enumerate(result.segments):
        console.print(f"{k + 1}: {g.label}: {g.reason}", highlight=False)
    console.print("switch times: " + (", ".join(f"{x:.2f}" for x in result.switch_times) or "none")
                  + " s (in the freestanding rests "
                  + ", ".join(f"{a:.2f}-{b:.2f}" for a, b in result.rests) + ")", highlight=False)
    for n in result.notes:
        console.print(f"note: {n}", highlight=False)
    _warn(f"label disagreement: {d}" for d in result.disagreements)


def record_demo(
    output: Path = typer.Option(..., "-o", "--output", help="Demo YAML to write."),
    from_sim: Optional[Path] = typer.Option(None, "--from-sim", metavar="SCENE",
                                            help="Record with the scripted demonstrator in this demo scene."),
    task: Optional[str] = typer.Option(None, "--task", help="avoidance | storage | grasping_pivot | grasping "
                                       "| retrieval | grasping_short | push_pivot | push_push_pivot_grasp "
                                       "(with --from-sim)."),
    noise: Optional[str] = typer.Option(None, "--noise", metavar="M,DEG",
                                        help="Tracker noise: position std (m) and rotation std (deg), per "
                                        "axis, e.g. 0.003,2 (with --from-sim)."),
    drop: float = typer.Option(0.0, "--drop", help="Fraction of tracker samples lost (with --from-sim)."),
    seed: int = typer.Option(0, "--seed", help="Seed of the tracker noise and drops."),
    clearance: Optional[float] = typer.Option(None, "--clearance", metavar="M",
                                              help="How far past the obstacles the demonstrator pulls out "
                                              "or goes around (with --from-sim; default 0.03)."),
    from_log: Optional[Path] = typer.Option(None, "--from-log", metavar="LOG",
                                            help="Import a tracker log (CSV or JSON lines; see "
                                            "extretarget.demos.tracker_log for the columns)."),
    from_video: Optional[Path] = typer.Option(None, "--from-video", metavar="VIDEO",
                                              help="Track the scene object's tags through a video (needs "
                                              "--camera, --tags, --scene; the perception extra)."),
    camera: Optional[Path] = typer.Option(None, "--camera", help="camera.yaml (with --from-video)."),
    tags: Optional[Path] = typer.Option(None, "--tags", help="tags.yaml (with --from-video)."),
    scene: Optional[Path] = typer.Option(None, "--scene", help="Demo scene of the log or video "
                                         "(with --from-log / --from-video)."),
    primitives: Optional[str] = typer.Option(None, "--primitives", metavar="P1,P2,..",
                                             help="The demonstrator's labels, e.g. push,pivot,grasp "
                                             "(with --from-log / --from-video; proposed by segmentation if omitted)."),
    extrinsic: Optional[Path] = typer.Option(None, "--extrinsic", metavar="X_WC.yaml",
                                             help="Camera pose in the world if the log is in the camera frame: "
                                             "{xyz, quat_xyzw}, {matrix: 4x4} or a 4x4 list."),
    name: Optional[str] = typer.Option(None, "--name", help="Demo name (default: the output file stem)."),
):
    """Record a demonstration: scripted in simulation, imported from a pose-tracker log, or tracked
    from a video of tagged objects."""
    from ..formats import FormatError, dump_yaml, load_scene, to_yaml_dict
    from . import record, segment, tracker_log

    if sum(x is not None for x in (from_sim, from_log, from_video)) != 1:
        _fail("give exactly one of --from-sim SCENE, --from-log LOG or --from-video VIDEO")
    name = name or output.stem
    try:
        if from_sim is not None:
            if task is None:
                _fail("--from-sim needs --task (" + ", ".join(record.TASKS) + ")")
            scene_model = load_scene(from_sim)
            params = record.TaskParams() if clearance is None else record.TaskParams(clearance=clearance)
            if params.clearance < 0:
                _fail(f"--clearance must be non-negative, got {clearance}")
            rec = record.record_sim(scene_model, task, params)
            pos_std, rot_std = parse_pair(noise, "--noise", "M,DEG") if noise else (0.0, 0.0)
            if not 0.0 <= drop < 1.0:
                _fail(f"--drop must be in [0, 1), got {drop}")
            rec.t, rec.xyz, rec.quat = record.corrupt(rec.t, rec.xyz, rec.quat, (pos_std, rot_std), drop, seed)
            notes = (f"record-demo --from-sim --task {task} --noise {pos_std:g},{rot_std:g} --drop {drop:g} "
                     f"--seed {seed} --clearance {params.clearance:g}; labels and switch times are the ground truth (middles of the rests)")
            scene_rel = os.path.relpath(from_sim.resolve(), output.resolve().parent)
            demo = record.demo_from_recording(rec, scene_rel, name, notes)
            dump_yaml(to_yaml_dict(demo), output)
            console.print(f"wrote {output}: {task} {'-'.join(rec.primitives)}, {rec.t[-1]:.1f} s, "
                          f"{len(rec.t)} samples, switches at "
                          + ", ".join(f"{x:.2f}" for x in rec.switch_times) + " s; hand tracking error "
                          f"{rec.max_track_err * 1e3:.1f} mm, max drift at rest "
                          f"{max(rec.rest_drift, default=0) * 1e3:.2f} mm", highlight=False)
            return
        source = from_log or from_video
        if scene is None:
            _fail(f"--from-{'log' if from_log else 'video'} needs --scene SCENE (the demo scene)")
        scene_model = load_scene(scene)
        labels = [p.strip() for p in primitives.split(",")] if primitives else None
        if from_log is not None:
            track = tracker_log.read_log(from_log)
            if extrinsic is not None:
                track = track.transformed(tracker_log.load_extrinsic(extrinsic))
            notes = f"imported from {from_log}" + (f" with extrinsic {extrinsic}" if extrinsic else "")
        else:
            if camera is None or tags is None:
                _fail("--from-video needs --camera camera.yaml and --tags tags.yaml")
            track, notes = _track_video(from_video, camera, tags, scene_model.object.name)
        _warn(track.warnings)
        raw = tracker_log.demo_from_track(track, scene, output, name=name, primitives=labels, notes=notes)
        result = segment.segment_demo(raw, scene_model)
        demo = segment.apply(raw, result)
    except (FormatError, ValueError) as e:  # FormatError, SegmentationError, DemonstratorError
        _fail(str(e))
    dump_yaml(to_yaml_dict(demo), output)
    _print_segments(result, f"{source} -> {output}")


def _track_video(video: Path, camera: Path, tags: Path, obj: str):
    """The world-frame track of `obj` in a video (frames where it was not seen are gaps), and notes."""
    from rich.progress import Progress

    from ..formats import FormatError
    from ..perception import require_opencv
    from ..perception.config import load_camera, load_tags
    from ..perception.video import track_video

    require_opencv()
    cam, tag_set = load_camera(camera), load_tags(tags)
    if obj not in tag_set.objects:
        raise FormatError(tags, "tags", None, f"no tag is on the scene's object {obj!r} (tags.yaml has "
                          + ", ".join(repr(o) for o in tag_set.objects) + ")")
    with Progress(console=err_console, transient=True) as bar:
        job = bar.add_task(f"tracking {video.name}", total=None)
        tv = track_video(video, cam, tag_set, [obj], camera_path=camera,
                         progress=lambda k, n: bar.update(job, completed=k, total=n or None))[obj]
    gaps = tv.gaps()
    console.print(f"tracked {obj} in {int(tv.seen.sum())} of {len(tv.t)} frames ({len(tv.t) / tv.seconds:.0f} "
                  f"frames/s); not seen in {len(gaps)} stretch(es)"
                  + (": " + ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in gaps[:10]) if gaps else ""), highlight=False)
    return tv.track(str(video)), f"tracked from {video} (camera {camera}, tags {tags})"


def segment(
    demo: Path = typer.Argument(..., help="Demo YAML with a full pose track."),
    output: Optional[Path] = typer.Option(None, "-o", "--output",
                                          help="Write the segmented demo here (may be the input file); "
                                          "without it nothing is written."),
    ignore_labels: bool = typer.Option(False, "--ignore-labels",
                                       help="Propose labels even if the demo has some (and write those)."),
    strict: bool = typer.Option(False, "--strict", help="Exit 1 if a proposed label disagrees with the demo's."),
):
    """Find the freestanding rests and contact switches of a demo, propose a label per segment and check
    them against the demo's labels."""
    from ..formats import FormatError, dump_yaml, load_demo, to_yaml_dict
    from . import segment as seg

    try:
        raw = load_demo(demo, unsegmented=True)
        result = seg.segment_demo(raw, raw.scene_model, use_labels=not ignore_labels)
        out = seg.apply(raw, result)
    except (FormatError, ValueError) as e:
        _fail(str(e))
    _print_segments(result, str(demo))
    if output is not None:
        dump_yaml(to_yaml_dict(out), output)
        console.print(f"wrote {output}")
    if strict and result.disagreements:
        raise typer.Exit(1)
