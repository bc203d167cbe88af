"""`PushPrimitiveEnv`: the push primitive's task on a drawn scene, as a gymnasium env (id
"extretarget/Push-v0", registered when this module is imported), driven through the executor.

An episode is one push of a suite cell's demo: `reset(seed=...)` draws a cell's push step (`PushStep`:
the generalization suite's nominal cells whose demos push, by default), an object of the cell, and a
test scene from the cell's scene family (`families.SceneFamily.draw`), retargets the demo onto it
(`retarget.plan.Retargeter`: the plan's G_i of that step is the goal; the object starts where the
scene puts it, or for a push after another primitive at that primitive's goal G_{i-1}), moves the
simulated world there (the wall and obstacles moved, the object replaced: one PyBullet world per
fixture layout, built the first time it is drawn, not per reset) and runs the learned push's
approach (`push_learned.ArmPusher.start`) through the `execute.Executor`. Each `step(action)` is
one 10 Hz step of the learned push's actuation (`ArmPusher.command`: the TCP's planar velocity
target through Cartesian impedance, 6 backend ticks at 60 Hz), driven by the executor.

Observation: the learned push's observation vector (`push_observation.Observer` via
`ArmPusher.observe`) from the tracked object pose (the sim backend's tracker: noise-free unless
`pose_noise`), float32, its layout fixed by `obs_dim` (`push_observation.obs_layout`: 21 the
fingertip's, 23 with the hand's yaw (the shipped `policies/push.npz`), +8 with the nearest obstacle,
+4 with the arm's reach); the names and bounds are `observation_names` / `observation_space` (see
docs/envs.md). Positions and distances in m, velocities in m/s and rad/s, in the planar frame of the
goal the policy is shown (with `lookahead`, a sub-goal on the line from the start to G_i).
Action: Box([-1, -1], [1, 1]): the TCP's planar velocity in that goal frame, in units of
`push_observation.MAX_SPEED` (0.15 m/s); out past the arm's reach it is cut.
Reward, termination: `envs.reward.Judge` on the true object pose and G_i (success inside G_i's
tolerances: terminated; failure (50 cm off, tipped, the TCP 30 cm off after 3 s, the object knocked
off the world: -5): terminated; `max_steps` steps without either: truncated). info: success,
pos_err (m), rot_err (rad) after each step; after reset the episode (`PushEpisode` fields).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import gymnasium
import numpy as np
import pinocchio as pin
from gymnasium import spaces

from ..families import SceneFamily, apply_variant
from ..formats import Pose, Scene, load_demo, load_scene
from ..primitives.base import Task, ik_posture
from ..primitives.push_learned import ArmPusher, LearnedPushPolicy
from ..primitives.push_observation import OBSTACLE_RANGE, WALL_RANGE, Observer, obs_dim, obs_layout, obs_names
from .reward import EPISODE_STEPS, Judge

ENV_ID = "extretarget/Push-v0"
ROOT = Path(__file__).resolve().parents[2]
GENERALIZATION = ROOT / "scenes" / "suites" / "generalization.yaml"
#: m: a goal this near the wall counts as a goal at the wall (for the success split, as the
#: training tasks' "flush" goals, 0-1 cm, and the learned push's own test).
AT_WALL = 0.02
MAX_DRAWS = 20


@dataclass(frozen=True)
class PushStep:
    """A push of a demo, retargeted onto scenes drawn about a test scene: `step` is its index in
    the demo's primitives; `objects` the catalogue objects it is drawn with."""
    name: str
    demo: Path
    scene: Path
    family: SceneFamily
    objects: tuple[str, ...]
    step: int


def suite_push_steps(suite: str | Path = GENERALIZATION, cells: list[str] | None = None) -> list[PushStep]:
    """Every push step of the suite's nominal cells with a scene family (no model error: the
    realistic cells draw the same scenes), or of the named `cells` only."""
    from ..report.suite import load_suite

    s = load_suite(suite)
    picked = [c for c in s.cells if c.family is not None and (c.perturb is None if cells is None else c.name in cells)]
    if cells is not None and len(picked) != len(set(cells)):
        unknown = sorted(set(cells) - {c.name for c in picked})
        raise ValueError(f"suite {s.name}: no cell with a scene family named {', '.join(unknown)}")
    out = []
    for c in picked:
        family = s.families[c.family] if isinstance(c.family, str) else c.family
        prims = load_demo(c.demo).primitives
        out += [PushStep(f"{c.name}#{i}", Path(c.demo), Path(c.scene), family, tuple(c.objects), i)
                for i, p in enumerate(prims) if p == "push"]
    if not out:
        raise ValueError(f"suite {s.name}: no push in the demos of {', '.join(cells) if cells else 'its cells'}")
    return out


@dataclass(frozen=True)
class PushEpisode:
    """What `reset` drew: the push step, the object, the scene as drawn (object at the start), the
    family's variant (`families.apply_variant`), start X_start and goal G_i (X_goal, tolerances)."""
    step: str
    object: str
    scene: Scene = field(repr=False)
    variant: dict
    X_start: pin.SE3
    X_goal: pin.SE3
    pos_tol: float                   # m
    rot_tol: float                   # rad
    at_wall: bool                    # G_i within AT_WALL of the wall

    def info(self) -> dict:
        return {"step": self.step, "object": self.object, "variant": self.variant, "at_wall": self.at_wall,
                "start_xyz_quat": pin.SE3ToXYZQUAT(self.X_start).tolist(),
                "goal_xyz_quat": pin.SE3ToXYZQUAT(self.X_goal).tolist()}


@lru_cache(maxsize=None)
def _demo(path: Path):
    return load_demo(path)


@lru_cache(maxsize=None)
def _scene(path: Path, obj: str) -> Scene:
    return load_scene(path).with_object(obj)


def draw_episode(steps: list[PushStep], rng: np.random.Generator) -> PushEpisode:
    """A push step, object and scene-family member from `rng`, and its G_i from the demo's plan on
    that scene; a draw whose plan is infeasible is redrawn from the same stream."""
    from ..execute import on_ground
    from ..retarget.plan import Infeasible, Retargeter

    last = None
    for _ in range(MAX_DRAWS):
        spec = steps[int(rng.integers(len(steps)))]
        obj = spec.objects[int(rng.integers(len(spec.objects)))]
        base = _scene(spec.scene, obj)
        variant = spec.family.draw(base, rng)
        scene = apply_variant(base, variant)
        try:
            plan = Retargeter(scene).plan(_demo(spec.demo), seed=int(rng.integers(2 ** 31)))
        except Infeasible as e:
            last = f"{spec.name} with {obj}: {e}"
            continue
        goal = plan.steps[spec.step].goal
        # A push after another primitive starts where that one's goal left the object.
        X_start = scene.initial_pose.X if spec.step == 0 else on_ground(plan.steps[spec.step - 1].goal.X, scene)
        scene = scene.model_copy(update={"initial_pose": Pose.from_se3(X_start)})
        clear = scene.wall_clearance(goal.X)
        return PushEpisode(spec.name, obj, scene, variant, X_start, goal.X, goal.pos_tol,
                           math.radians(goal.rot_tol_deg), clear is not None and clear < AT_WALL)
    raise ValueError(f"no feasible plan in {MAX_DRAWS} draws (last: {last})")


def _layout(scene: Scene) -> tuple:
    """What a sim world is built with besides poses and the object: the fixtures' sizes and frictions."""
    wall = None if scene.wall is None else scene.wall.model_dump(exclude={"x", "y", "yaw_deg"})
    return (scene.ground.friction, str(wall), tuple((tuple(o.size), o.friction) for o in scene.obstacles))


#: Bounds of the observation inputs (by name) that have them; every other input is unbounded
#: (positions, velocities: an object pushed off far or flung reads beyond any fixed box).
BOUNDS = {name: (-1.0, 1.0) for name in ("sin_dyaw", "cos_dyaw", "wall_nx_G", "wall_ny_G", "prev_ax", "prev_ay",
                                         "hand_sin2yaw_G", "hand_cos2yaw_G", "reach_nx_G", "reach_ny_G",
                                         "obst_sin2yaw_G", "obst_cos2yaw_G")} | {
    "half_x": (0.0, math.inf), "half_y": (0.0, math.inf), "box_dist": (0.0, math.inf),
    "wall_near": (0.0, 1.0), "wall_dist_G": (-math.inf, WALL_RANGE),
    "obst_near": (0.0, 1.0), "obst_half_x": (0.0, math.inf), "obst_half_y": (0.0, math.inf),
    "tip_obst_dist": (-math.inf, OBSTACLE_RANGE)}


def observation_names(dim: int) -> tuple[str, ...]:
    """The names of the `dim` inputs of a push policy's observation (`push_observation.obs_layout`)."""
    hand, obstacles, reach = obs_layout(dim)
    return obs_names("hand" if hand else "fingertip", obstacles, reach)


def observation_space(dim: int) -> spaces.Box:
    names = observation_names(dim)
    lo, hi = zip(*(BOUNDS.get(n, (-math.inf, math.inf)) for n in names))
    return spaces.Box(np.array(lo, dtype=np.float32), np.array(hi, dtype=np.float32), dtype=np.float32)


class PushPrimitiveEnv(gymnasium.Env):
    """The learned push's task on the arm beside the suites' fixtures (module docstring).

    steps: the push steps episodes are drawn from (default: `suite_push_steps()`, the generalization
    suite's); obs_dim: the policy's observation layout (default 23: hand yaw, as policies/push.npz);
    max_steps: 10 Hz steps before truncation; settle: success needs the object at rest in G_i
    (`Judge`); pose_noise: the tracker's (m, deg); lookahead, goal_stop, short: as the learned push
    primitive's (`LearnedPushPolicy`, whose defaults they take; lookahead None: the policy is shown
    G_i itself), which set the goal the policy is shown and where its outward push stops."""

    metadata = {"render_modes": []}

    def __init__(self, steps: list[PushStep] | None = None, obs_dim: int = obs_dim("panda"),
                 max_steps: int = EPISODE_STEPS, settle: bool = False, pose_noise: tuple[float, float] = (0.0, 0.0),
                 lookahead: float | None = LearnedPushPolicy.lookahead, goal_stop: bool = LearnedPushPolicy.goal_stop,
                 short: float = LearnedPushPolicy.short):
        if max_steps < 1:
            raise ValueError(f"max_steps must be at least 1, got {max_steps}")
        self.steps = suite_push_steps() if steps is None else list(steps)
        self.obs_dim, self.max_steps, self.settle = obs_dim, max_steps, settle
        self.pose_noise = pose_noise
        self.arm_options = dict(lookahead=lookahead, goal_stop=goal_stop, short=short)
        self.observation_space = observation_space(obs_dim)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        self._worlds: dict[tuple, tuple] = {}        # fixture layout -> (SimBackend, Executor)
        self.episode: PushEpisode | None = None

    def close(self) -> None:
        for backend, _ in self._worlds.values():
            backend.close()
        self._worlds.clear()

    def _world(self, scene: Scene):
        """The sim backend and executor of `scene`'s fixture layout, built the first time; made
        `scene` (fixtures moved, object replaced)."""
        from ..backends.sim import SimBackend
        from ..execute import Executor

        key = _layout(scene)
        hit = self._worlds.get(key)
        if hit is None:
            backend = SimBackend(scene, pose_noise=self.pose_noise, visuals=False)
            hit = self._worlds[key] = (backend, Executor(backend))
        else:
            hit[0].rearrange(scene)
        return hit

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        from ..backends.sim import ObjectKnockedOff
        from ..retarget.robot_ik import RobotIK

        super().reset(seed=seed)
        rng = self.np_random
        for _ in range(MAX_DRAWS):
            ep = draw_episode(self.steps, rng)
            backend, ex = self._world(ep.scene)
            backend.reset(X_WO=ep.X_start, width=0.0, seed=int(rng.integers(2 ** 31)))
            ex.resync()
            goal_ball = _goal(ep)
            task = Task(goal=goal_ball, scene=ep.scene, time_limit=self.max_steps / 10.0,
                        posture_at=ik_posture(RobotIK(ep.scene), int(rng.integers(2 ** 31))))
            arm = ArmPusher(ex.io, task, self.obs_dim, **self.arm_options)
            try:
                ex.drive(arm.start())
            except ObjectKnockedOff:        # the approach swept it off: another draw of the stream
                continue
            break
        else:
            raise RuntimeError(f"the approach knocked the object off in {MAX_DRAWS} draws")
        self.episode, self.backend, self.executor, self.arm = ep, backend, ex, arm
        self.t = 0
        X = backend.object_pose()
        # Judged against G_i itself (the policy may be shown a sub-goal short of it).
        self.judge = Judge(Observer(ep.X_goal, ep.scene.object, ep.scene.wall), X, arm.tcp_xy(), self.settle,
                           ep.pos_tol, ep.rot_tol)
        obs = arm.observe(ex.io.observe_object(), np.zeros(2))
        return obs, ep.info()

    def step(self, action):
        from ..backends.sim import ObjectKnockedOff

        if self.episode is None:
            raise RuntimeError("step() before reset()")
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        self.t += 1
        try:
            self.executor.drive(self.arm.command(a))
        except ObjectKnockedOff:
            # The last tracked pose stands in for the observation; the object is gone.
            X = self.executor.io.observe_object()
            e, dyaw = self.judge.observer.errors(X)
            return self.arm.observe(X, a), -5.0, True, False, {
                "success": False, "pos_err": float(np.linalg.norm(e)), "rot_err": abs(dyaw)}
        reward, success, failed, info = self.judge(self.backend.object_pose(), self.arm.tcp_xy(), self.t)
        obs = self.arm.observe(self.executor.io.observe_object(), a)
        truncated = not (success or failed) and self.t >= self.max_steps
        return obs, float(reward), success or failed, truncated, info


def _goal(ep: PushEpisode):
    from ..formats import GoalBall

    return GoalBall(**Pose.from_se3(ep.X_goal).model_dump(), pos_tol=ep.pos_tol, rot_tol_deg=math.degrees(ep.rot_tol))


gymnasium.register(id=ENV_ID, entry_point="extretarget.envs.push:PushPrimitiveEnv")

__all__ = ["ENV_ID", "PushEpisode", "PushPrimitiveEnv", "PushStep", "draw_episode", "observation_names",
           "observation_space", "suite_push_steps"]
