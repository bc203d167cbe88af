"""Each primitive alone, over objects x seeded random starts: the primitive library's success table.

    python -m extretarget.evaluate.primitives [--primitive pivot ...] [--objects cracker ...]
        [--trials 10] [--seed 0] [--pose-noise 0,0] [--json out.json]

Every trial builds a random scene around one primitive's contact configuration σ (the state
retargeting would hand it), relocates the robot to the contact with `move_robot_to` where the
primitive has a robot contact, runs the controller and judges the result on the TRUE object pose:
- pivot: object lying flat, its bottom edge flush on a wall at x 0.65-0.85 m, yaw +-15 deg, placed
  +-10 cm along the wall, either horizontal axis toward the wall, +-2 deg yaw error; success =
  the controller's verified criterion (upright within 15 deg against the wall);
- grasp: the object standing against such a wall as a pivot leaves it (+-1 cm, +-3 deg); success =
  fingers on the object and lifted >= 8 cm;
- push: object flat at x 0.35-0.55, y +-0.2, any yaw; goal 5-30 cm away with a yaw change up to
  +-45 deg, half of the goals flush against a wall; success = true pose in G_i (2 cm, 15 deg);
- pull: object flat, goal 5-20 cm away in a random direction, same yaw; success = pose in G_i.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .. import geometry
from ..formats import GoalBall, Pose, Scene, Wall, catalogue_entry
from ..hardware import FINGER_HALF_THICKNESS
from ..primitives import REGISTRY
from ..primitives.base import (MAX_WIDTH, PrimitiveFailed, Task, hand_down, ik_posture, move_robot_to,
                   pre_contact)
from ..primitives.pivot import PivotGeometry
from .outcome import TrialOutcome, judged
from .tables import success_table

STANDARD = ("cracker", "cereal", "cocoa", "flapjack", "oat", "seasoning", "wafer")


@dataclass
class Scenario:
    scene: Scene
    goal: GoalBall
    contact: pin.SE3 | None = None      # TCP pose at the robot-object contact (σ^q), if any
    approach_W: np.ndarray | None = None
    width: float = 0.0
    time_limit: float = 20.0


def _wall(rng) -> dict:
    # Walls within the Panda's hand-down reach for a grasp of an object standing against them.
    return {"x": float(rng.uniform(0.65, 0.80)), "yaw_deg": float(rng.uniform(-15, 15))}


def _scene(name: str, obj: str, X_WO: pin.SE3, wall: dict | None) -> Scene:
    return Scene(name=name, object=catalogue_entry(obj), wall=wall, initial_pose=Pose.from_se3(X_WO))


def _lying_against_wall(obj: str, rng, yaw_err_deg: float):
    """The object flat on the ground, one horizontal axis along the wall normal, bottom edge flush."""
    spec = catalogue_entry(obj)
    wall = Wall(**_wall(rng))
    axis = int(rng.integers(2))                      # which horizontal object axis faces the wall
    yaw = wall.yaw + (0.0 if axis == 0 else math.pi / 2) + math.pi * int(rng.integers(2))
    yaw += math.radians(rng.uniform(-yaw_err_deg, yaw_err_deg))
    R = geometry.yaw_rotation(yaw)
    X = pin.SE3(R, np.zeros(3))
    corners = geometry.transform_points(X, spec.corners_O)
    reach = float(np.max(-(corners[:, :2] @ wall.normal_W[:2])))   # farthest corner toward the wall
    c = (wall.p_WF + (reach + 0.0005) * wall.normal_W + wall.tangent_W * rng.uniform(-0.1, 0.1))
    c[2] = geometry.rest_height(R, spec.corners_O)
    return spec, wall, pin.SE3(R, c)


def pivot_scenario(obj: str, rng) -> Scenario:
    spec, wall, X = _lying_against_wall(obj, rng, 2.0)
    scene = _scene("eval-pivot", obj, X, wall.model_dump())
    geo = PivotGeometry.of(X, spec.extents, spec.center_O, wall.normal_W)
    contact = pin.SE3(hand_down(-wall.normal_W), geo.face_point(X) + FINGER_HALF_THICKNESS * wall.normal_W)
    goal = Pose.from_se3(geo.stood_pose(X, scene.wall))
    return Scenario(scene, GoalBall(**goal.model_dump()), contact, wall.normal_W, 0.0)


def grasp_scenario(obj: str, rng) -> Scenario:
    spec, wall, X = _lying_against_wall(obj, rng, 0.0)
    geo = PivotGeometry.of(X, spec.extents, spec.center_O, wall.normal_W)
    X_up = geo.stood_pose(X, wall)
    dyaw = pin.SE3(geometry.yaw_rotation(math.radians(rng.uniform(-3, 3))), np.zeros(3))
    X_up = pin.SE3(dyaw.rotation @ X_up.rotation, X_up.translation)
    corners = geometry.transform_points(X_up, spec.corners_O)
    gap = float(np.min((corners[:, :2] - wall.p_WF[:2]) @ wall.normal_W[:2]))
    X_up.translation[:] += wall.normal_W * (0.0005 - gap + rng.uniform(0.0, 0.01))
    X_up.translation[2] = geometry.rest_height(X_up.rotation, spec.corners_O)
    scene = _scene("eval-grasp", obj, X_up, wall.model_dump())
    top = X_up.translation + np.array([0, 0, 0.5 * geo.length + 0.03])
    contact = pin.SE3(hand_down(wall.tangent_W), top)
    return Scenario(scene, GoalBall(**Pose.from_se3(X_up).model_dump()), contact,
                    np.array([0.0, 0.0, 1.0]), MAX_WIDTH)


def _flat(obj: str, rng, xy) -> tuple:
    spec = catalogue_entry(obj)
    R = geometry.yaw_rotation(rng.uniform(-math.pi, math.pi))
    return spec, pin.SE3(R, np.array([xy[0], xy[1], geometry.rest_height(R, spec.corners_O)]))


def push_scenario(obj: str, rng) -> Scenario:
    spec, X = _flat(obj, rng, (rng.uniform(0.35, 0.55), rng.uniform(-0.2, 0.2)))
    dist, dyaw = rng.uniform(0.05, 0.30), math.radians(rng.uniform(-45, 45))
    yaw_goal = math.atan2(X.rotation[1, 0], X.rotation[0, 0]) + dyaw
    wall = None
    if rng.integers(2):
        # Goal flush on a wall `dist` ahead, one face parallel to it (as retarget_x makes it for a
        # following pivot): the wall's yaw snapped to the goal yaw modulo 90 deg.
        wall_yaw = (yaw_goal + math.pi / 4) % (math.pi / 2) - math.pi / 4
        n = geometry.yaw_rotation(wall_yaw) @ np.array([-1.0, 0.0, 0.0])
        R_goal = geometry.yaw_rotation(yaw_goal)
        corners = geometry.transform_points(pin.SE3(R_goal, np.zeros(3)), spec.corners_O)
        reach = float(np.max(-(corners[:, :2] @ n[:2])))
        p_goal = X.translation - dist * n
        face = p_goal - reach * n
        wall = {"x": float(face[0]), "y": float(face[1]), "yaw_deg": math.degrees(wall_yaw)}
    else:
        R_goal = geometry.yaw_rotation(yaw_goal)
        heading = rng.uniform(-math.pi, math.pi)
        p_goal = X.translation + dist * np.array([math.cos(heading), math.sin(heading), 0.0])
        p_goal[:2] = np.clip(p_goal[:2], [0.3, -0.35], [0.65, 0.35])
    p_goal[2] = geometry.rest_height(R_goal, spec.corners_O)
    goal = GoalBall(**Pose.from_se3(pin.SE3(R_goal, p_goal)).model_dump())
    return Scenario(_scene("eval-push", obj, X, wall), goal, time_limit=30.0)


def pull_scenario(obj: str, rng) -> Scenario:
    spec, X = _flat(obj, rng, (rng.uniform(0.4, 0.6), rng.uniform(-0.2, 0.2)))
    heading = rng.uniform(-math.pi, math.pi)
    p_goal = X.translation + rng.uniform(0.05, 0.20) * np.array([math.cos(heading), math.sin(heading), 0.0])
    p_goal[:2] = np.clip(p_goal[:2], [0.3, -0.35], [0.65, 0.35])
    goal = GoalBall(**Pose.from_se3(pin.SE3(X.rotation, p_goal)).model_dump())
    top = X.translation + np.array([0.0, 0.0, float(geometry.transform_points(
        X, spec.corners_O)[:, 2].max() - X.translation[2]) + 0.02])
    contact = pin.SE3(hand_down(X.rotation[:, 0]), top)
    return Scenario(_scene("eval-pull", obj, X, None), goal, contact, np.array([0.0, 0.0, 1.0]), 0.0)


SCENARIOS = {"pivot": pivot_scenario, "grasp": grasp_scenario, "push": push_scenario,
             "pull": pull_scenario}


@dataclass
class TrialRecord(TrialOutcome):
    primitive: str
    object: str
    seed: int


def relocate(ex, ik, scene: Scene, requirement: str, seed: int) -> np.ndarray:
    """retarget_q at the observed pose, then move_robot_to it (`ex`: the `execute.Executor`;
    raises PrimitiveFailed)."""
    X_WO = ex.obs.object.X_WO
    r = ik.solve(requirement, X_WO, seed=seed)
    if not r.success:
        raise PrimitiveFailed(f"retarget_q found no '{requirement}' configuration "
                              f"({r.failed}: {r.best_residual:.1f})")
    ex.drive(move_robot_to(ex.io, r.q, q_pre=pre_contact(ik, r.q, X_WO, seed=seed),
                           home_q=scene.robot.home_q, scene=scene))
    return r.q


def run_one(primitive: str, obj: str, seed: int, pose_noise=(0.0, 0.0), gui: bool = False) -> TrialRecord:
    from ..backends.sim import SimBackend
    from ..execute import Executor
    from ..retarget.robot_ik import RobotIK

    rng = np.random.default_rng(seed)
    sc = SCENARIOS[primitive](obj, rng)
    t0 = time.perf_counter()
    ik = RobotIK(sc.scene)
    with SimBackend(sc.scene, seed=seed, pose_noise=pose_noise, gui=gui) as backend:
        def run():
            q, ex = None, Executor(backend)
            requirement = REGISTRY[primitive].robot_object
            if requirement is not None:
                q = relocate(ex, ik, sc.scene, requirement, seed)
            return ex.run(REGISTRY[primitive].policy(), Task(
                goal=sc.goal, scene=sc.scene, robot_q=q, time_limit=sc.time_limit,
                posture_at=ik_posture(ik, seed)))

        # push and pull are judged on the true pose; pivot and grasp on their own criteria
        return TrialRecord(primitive, obj, seed,
                           **judged(backend, sc.goal, run, t0, check_goal=primitive in ("push", "pull")))


def evaluate(primitives=tuple(SCENARIOS), objects=STANDARD, trials: int = 10, seed: int = 0,
             pose_noise=(0.0, 0.0), progress=None) -> list[TrialRecord]:
    records = []
    for p in primitives:
        for o in objects:
            for k in range(trials):
                records.append(run_one(p, o, seed + 1000 * STANDARD.index(o) + k
                                       if o in STANDARD else seed + k, pose_noise))
                if progress is not None:
                    progress(records[-1])
    return records


def table(records: list[TrialRecord]) -> str:
    """Markdown success table: rows objects, columns primitives, cells k/n."""
    return success_table(records, lambda r: r.object, lambda r: (r.primitive,), "object")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--primitive", nargs="*", default=list(SCENARIOS), choices=list(SCENARIOS))
    ap.add_argument("--objects", nargs="*", default=list(STANDARD))
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--pose-noise", default="0,0", help="POS_M,ROT_DEG")
    ap.add_argument("--json", default=None, help="write every trial record here")
    a = ap.parse_args(argv)
    noise = tuple(float(v) for v in a.pose_noise.split(","))
    from rich.console import Console
    console = Console()

    def show(r: TrialRecord) -> None:
        mark = "[green]ok[/]" if r.success else f"[red]FAIL[/] {r.reason}"
        console.print(f"{r.primitive:6s} {r.object:10s} seed {r.seed:5d}  {mark}  "
                      f"(err {r.pos_err * 100:.1f} cm {r.rot_err_deg:.0f} deg, sim {r.sim_time:.1f} s, "
                      f"wall {r.wall_time:.2f} s)", highlight=False)

    records = evaluate(a.primitive, a.objects, a.trials, a.seed, noise, progress=show)
    console.print(table(records), highlight=False)
    if a.json:
        with open(a.json, "w") as f:
            json.dump([r.__dict__ for r in records], f, indent=1)


if __name__ == "__main__":
    main()
