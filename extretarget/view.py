"""`extretarget view`: a trial in rerun, from a trace (`execute --trace`, FORMATS.md Trace) or a
dataset episode (its full-rate trace, `generate`).

Entities, all in the world (robot base) frame W, m:
    world/robot/<link geometry>      the Panda's visual meshes from its URDF, posed per tick by
                                     forward kinematics of the traced q and gripper width
    world/object, world/object_seen  the true object box and the box at the pose the policy saw
    world/wall, world/obstacles/*    the scene as drawn (static)
    world/goals/G<i>                 the plan's goal poses G_i, the object box at each
    world/tcp_target                 the commanded TCP position
    forces/f_object, forces/f_env    contact force readings, N
    plan/step, plan/primitive        the primitive timeline (step index; a log line per change)
Timeline `t`: the trace's clock, s.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .extras import import_extra
from .trace import Trace, load_trace

GOAL_COLOURS = [(51, 178, 76), (242, 204, 51), (76, 128, 230), (178, 89, 204), (76, 204, 204)]
OBJECT_RGB, SEEN_RGB, WALL_RGB, OBSTACLE_RGB = (210, 70, 50), (250, 160, 140), (150, 150, 160), (110, 110, 130)


def load_source(source, episode: int = 0) -> Trace:
    """The trace of `source`: a trace file, or a dataset directory's episode `episode`."""
    source = Path(source)
    if source.is_dir():
        from .dataset.generate import episode_row

        return load_trace(source / episode_row(source, episode)["extretarget/trace"])
    return load_trace(source)


def view(source, *, episode: int = 0, save: str | Path | None = None) -> None:
    """Log the trial to rerun: into `save` (.rrd), else to a newly spawned viewer."""
    rr = import_extra("rerun", "view", "extretarget view")
    trace = load_source(source, episode)
    name = Path(source).name + (f" episode {episode}" if Path(source).is_dir() else "")
    rr.init("extretarget", recording_id=re.sub(r"[^A-Za-z0-9_-]+", "-", name), spawn=save is None)
    if save is not None:
        rr.save(str(save))
    log_trace(rr, trace)
    if save is not None:
        rr.disconnect()      # flush and close the file


def log_trace(rr, trace: Trace) -> None:
    from .formats import Scene
    from .geometry import xyz_quat

    c, m = trace.columns(), trace.meta
    if len(trace) == 0:
        raise ValueError("the trace has no rows")
    scene = Scene.model_validate(m["scene"])
    times = rr.TimeColumn("t", duration=c["t"])
    rr.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    if scene.wall is not None:
        rr.log("world/wall", _box(rr, scene.wall.size, scene.wall.X_WB, WALL_RGB, xyz_quat), static=True)
    for ob in scene.obstacles:
        rr.log(f"world/obstacles/{ob.name}", _box(rr, ob.size, ob.X_WB, OBSTACLE_RGB, xyz_quat), static=True)
    obj = scene.object
    from .geometry import se3
    for i, g in enumerate(m.get("goals", [])):
        X = se3(g["xyz"], g["quat_xyzw"]) * se3(obj.center_O, [0, 0, 0, 1])
        rr.log(f"world/goals/G{i + 1}", _box(rr, obj.extents, X, GOAL_COLOURS[i % len(GOAL_COLOURS)], xyz_quat,
                                             label=f"G{i + 1} {g['primitive']}", wire=True), static=True)
    for path, xyz, quat, rgb in (("world/object", c["true_obj_xyz"], c["true_obj_quat_xyzw"], OBJECT_RGB),
                                 ("world/object_seen", c["obj_xyz"], c["obj_quat_xyzw"], SEEN_RGB)):
        rr.log(path + "/box", rr.Boxes3D(half_sizes=[0.5 * obj.extents], centers=[obj.center_O], colors=[rgb],
                                         fill_mode="solid" if path == "world/object" else "majorwireframe"), static=True)
        ok = ~np.isnan(xyz).any(axis=1)     # no true pose on a robot, no observed one before the first
        rr.send_columns(path, indexes=[rr.TimeColumn("t", duration=c["t"][ok])],
                        columns=rr.Transform3D.columns(translation=xyz[ok], quaternion=quat[ok]))
    rr.send_columns("world/tcp_target", indexes=[times],
                    columns=rr.Points3D.columns(positions=c["cmd_xyz"]).partition([1] * len(trace)))
    _log_robot(rr, c, times)
    for k in ("f_object", "f_env"):
        rr.send_columns(f"forces/{k}", indexes=[times], columns=rr.Scalars.columns(scalars=c[k]))
    rr.send_columns("plan/step", indexes=[times], columns=rr.Scalars.columns(scalars=c["step"].astype(float)))
    prev = None
    for t, step, prim in zip(c["t"], c["step"], c["primitive"]):
        if (step, prim) != prev:
            rr.set_time("t", duration=float(t))
            rr.log("plan/primitive", rr.TextLog(f"step {step + 1}: {prim}" if step >= 0 else str(prim)))
            prev = (step, prim)


def _box(rr, size, X, rgb, xyz_quat, label=None, wire=False):
    p, q = xyz_quat(X)
    return rr.Boxes3D(half_sizes=[0.5 * np.asarray(size)], centers=[p], quaternions=[rr.Quaternion(xyzw=q)],
                      colors=[rgb], labels=None if label is None else [label],
                      fill_mode="majorwireframe" if wire else "solid")


def _log_robot(rr, c: dict, times) -> None:
    """The URDF's visual meshes (static, in their own frames), moved per tick by forward
    kinematics (Pinocchio) of the traced arm joints and gripper width."""
    import pinocchio as pin

    from .backends.control import panda_urdf

    urdf = panda_urdf()
    model = pin.buildModelFromUrdf(urdf)
    visual = pin.buildGeomFromUrdf(model, urdf, pin.VISUAL, package_dirs=[str(Path(urdf).parent)])
    data, gdata = model.createData(), visual.createData()
    n = len(c["t"])
    poses = np.zeros((len(visual.geometryObjects), n, 7))
    q9 = np.zeros(model.nq)
    for k in range(n):
        q9[:7] = c["q"][k]
        q9[7:9] = 0.5 * c["width"][k]
        pin.forwardKinematics(model, data, q9)
        pin.updateGeometryPlacements(model, data, visual, gdata)
        for g, X in enumerate(gdata.oMg):
            poses[g, k, :3] = X.translation
            poses[g, k, 3:] = pin.Quaternion(X.rotation).coeffs()    # x, y, z, w
    for g, go in enumerate(visual.geometryObjects):
        path = f"world/robot/{go.name}"
        if go.meshPath:
            rr.log(path, rr.Asset3D(path=go.meshPath), static=True)
        rr.send_columns(path, indexes=[times],
                        columns=rr.Transform3D.columns(translation=poses[g, :, :3], quaternion=poses[g, :, 3:]))


def render_png(source, path: str | Path, *, episode: int = 0) -> Path:
    """A still of what `view` shows, for documents (rerun's viewer needs a GPU to draw; its headless
    mode panics on this machine's software OpenGL): PyBullet pictures of the world at the start of
    each step and at the end, the goals G_i as coloured boxes, above the contact forces over time
    with the primitive timeline shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pybullet as pb

    from . import render
    from .backends.sim import SimBackend
    from .formats import Scene
    from .geometry import se3

    trace = load_source(source, episode)
    c, m = trace.columns(), trace.meta
    scene = Scene.model_validate(m["scene"])
    starts = [int(np.argmax(c["step"] == i)) for i in range(len(m["goals"])) if (c["step"] == i).any()]
    ticks = [*starts, len(trace) - 1]
    panels = []
    with SimBackend(scene, visuals=True) as world:
        camera = {"target": (0.5, 0.0, 0.1), "distance": 1.2, "yaw": 50.0, "pitch": -30.0}
        for j, k in enumerate(ticks):
            world.reset(X_WO=se3(c["true_obj_xyz"][k], c["true_obj_quat_xyzw"][k]), q=c["q"][k], width=c["width"][k])
            ghost = None
            if j < len(starts):      # the step's goal G_i (the CPU renderer draws it opaque: one at a time)
                g = m["goals"][j]
                ghost = render._ghost(world, scene.object, se3(g["xyz"], g["quat_xyzw"]),
                                      tuple(v / 255 for v in GOAL_COLOURS[j % len(GOAL_COLOURS)]) + (1.0,))
            label = (f"t={c['t'][k]:.1f} s: step {j + 1} {m['goals'][j]['primitive']}, its goal G{j + 1}"
                     if ghost is not None else f"t={c['t'][k]:.1f} s: end")
            panels.append((label, render.frame(world, 480, 360, **camera)))
            if ghost is not None:
                pb.removeBody(ghost, physicsClientId=world.client)
    fig = plt.figure(figsize=(3.2 * len(panels), 5.6))
    for j, (label, img) in enumerate(panels):
        ax = fig.add_subplot(2, len(panels), j + 1)
        ax.imshow(img)
        ax.set_title(label, fontsize=8)
        ax.axis("off")
    ax = fig.add_subplot(2, 1, 2)
    ax.plot(c["t"], c["f_object"], label="f_object (fingers-object), N", lw=0.8)
    ax.plot(c["t"], c["f_env"], label="f_env (robot-environment), N", lw=0.8)
    edges = np.flatnonzero((c["step"][1:] != c["step"][:-1]) | (c["primitive"][1:] != c["primitive"][:-1])) + 1
    bounds = [0, *edges.tolist(), len(trace) - 1]
    for a, b in zip(bounds[:-1], bounds[1:]):
        s = int(c["step"][a])
        colour = "0.9" if s < 0 else tuple(v / 255 for v in GOAL_COLOURS[s % len(GOAL_COLOURS)])
        ax.axvspan(c["t"][a], c["t"][b], color=colour, alpha=0.35, lw=0)
        ax.text(0.5 * (c["t"][a] + c["t"][b]), 1.0, str(c["primitive"][a]), ha="center", va="bottom",
                fontsize=7, transform=ax.get_xaxis_transform())
    ax.set_xlabel("t, s")
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"{m.get('demo', '')}: contact forces and the primitive timeline (grey: move_robot_to)",
                 fontsize=9, pad=14)
    return render.save_figure(fig, path)
