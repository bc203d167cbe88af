"""Model error: what the robot believes (the scene file) and what the simulated world is differ.

The planner, retarget_q and the primitives see only the scene file and the tracker. A `Perturbation`
changes the world the sim backend builds from it:

- friction: a scale per pair kind (ground, wall, obstacles, fingers) of the pair's coefficient with
  the object. PyBullet multiplies the two bodies' coefficients, so scaling the environment body's
  (or the fingers') coefficient scales exactly that pair;
- mass: a scale of the object's mass (and, with it, its inertia);
- size: the true box's extents minus the catalogue's, per axis of the object frame (m), the same
  centre (the tracker reports the pose of the true box);
- noise (m, deg), latency (s) and dropped tracker frames (probability per frame);
- wall: the true wall stands `dx` m farther from the robot (along its normal, away from the robot)
  and turned `dyaw_deg` about its bottom edge's centre; an object that starts against the wall
  (within 1 cm) starts against the true wall.

`--perturb friction=0.7,mass=1.3,size=0.005,latency=0.05,wall=0.01:2` gives one trial's values;
suites draw them per trial from ranges (`PerturbRanges`). Every value used is in the trial record.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ..formats import Scene

FRICTION_KINDS = ("ground", "wall", "obstacles", "fingers")
KEYS = ("friction", *(f"friction_{k}" for k in FRICTION_KINDS), "mass", "size", "noise", "latency",
        "drop", "wall")
SYNTAX = ("KEY=VALUE[,...] with KEY one of " + ", ".join(KEYS) +
          "; size A or AX:AY:AZ (m), noise POS_M:ROT_DEG, wall DX_M:DYAW_DEG")


@dataclass(frozen=True)
class Perturbation:
    friction: dict[str, float] = field(default_factory=lambda: dict.fromkeys(FRICTION_KINDS, 1.0))
    mass: float = 1.0
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)
    noise: tuple[float, float] | None = None      # None: the trial's pose_noise
    latency: float = 0.0
    drop: float = 0.0
    wall: tuple[float, float] = (0.0, 0.0)        # m, deg

    @classmethod
    def parse(cls, text: str) -> "Perturbation":
        """`KEY=VALUE,...` (see SYNTAX); ValueError naming the bad item."""
        p = cls()
        for item in filter(None, (s.strip() for s in text.split(","))):
            key, eq, value = item.partition("=")
            key = key.strip()
            if not eq or key not in KEYS:
                raise ValueError(f"--perturb: bad item {item!r} (expected {SYNTAX})")
            try:
                nums = tuple(float(v) for v in value.split(":"))
            except ValueError:
                raise ValueError(f"--perturb: {key} needs numbers, got {value!r}") from None
            p = p.with_value(key, nums)
        return p

    def with_value(self, key: str, nums: tuple[float, ...]) -> "Perturbation":
        """This perturbation with one KEY set (the items of `parse`, the draws of `PerturbRanges`)."""
        def need(n: int, what: str) -> tuple[float, ...]:
            if len(nums) not in (n,) + ((1,) if key == "size" else ()):
                raise ValueError(f"--perturb: {key} needs {what}, got {':'.join(map(str, nums))}")
            return nums
        if key == "friction" or key.startswith("friction_"):
            (s,) = need(1, "one scale")
            if s < 0:
                raise ValueError(f"--perturb: {key} must be >= 0, got {s}")
            kinds = FRICTION_KINDS if key == "friction" else (key.removeprefix("friction_"),)
            return replace(self, friction={**self.friction, **dict.fromkeys(kinds, s)})
        if key == "mass":
            (s,) = need(1, "one scale")
            if s <= 0:
                raise ValueError(f"--perturb: mass must be > 0, got {s}")
            return replace(self, mass=s)
        if key == "size":
            v = need(3, "A or AX:AY:AZ")
            return replace(self, size=tuple(v * 3) if len(v) == 1 else v)
        if key == "noise":
            v = need(2, "POS_M:ROT_DEG")
            if min(v) < 0:
                raise ValueError(f"--perturb: noise must be >= 0, got {value_str(v)}")
            return replace(self, noise=v)
        if key in ("latency", "drop"):
            (s,) = need(1, "one number")
            if s < 0 or (key == "drop" and s >= 1):
                raise ValueError(f"--perturb: {key} must be in {'[0, 1)' if key == 'drop' else '[0, inf)'}, got {s}")
            return replace(self, **{key: s})
        return replace(self, wall=need(2, "DX_M:DYAW_DEG"))      # wall

    def as_dict(self) -> dict:
        d = asdict(self)
        d["size"], d["wall"] = list(self.size), list(self.wall)
        d["noise"] = None if self.noise is None else list(self.noise)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Perturbation":
        return cls(friction={**dict.fromkeys(FRICTION_KINDS, 1.0), **d.get("friction", {})},
                   mass=d.get("mass", 1.0), size=tuple(d.get("size", (0.0, 0.0, 0.0))),
                   noise=None if d.get("noise") is None else tuple(d["noise"]),
                   latency=d.get("latency", 0.0), drop=d.get("drop", 0.0),
                   wall=tuple(d.get("wall", (0.0, 0.0))))

    @property
    def nominal(self) -> bool:
        return self == Perturbation()

    # ------------------------------------------------------------------------------ the true world
    def true_scene(self, scene: Scene) -> Scene:
        """The world as it is: the scene with the true object box and wall pose, the object started
        where it really is (resting, and against the true wall if the scene has it against the wall)."""
        obj = scene.object
        if any(self.size):
            if obj.box is None:
                raise ValueError(f"--perturb size needs a box object ({obj.name} is a mesh)")
            box = np.add(obj.box, self.size)
            if np.any(box <= 0.005):
                raise ValueError(f"--perturb size {list(self.size)} leaves {obj.name} no box ({box.tolist()})")
            obj = obj.model_copy(update={"box": box.tolist()})
            obj = type(obj).model_validate(obj.model_dump(by_alias=True))    # its bounds anew
        true = scene.with_object(obj) if obj is not scene.object else scene
        wall = scene.wall
        if wall is not None and any(self.wall):
            dx, dyaw = self.wall
            p = wall.p_WF - dx * wall.normal_W
            true = true.with_wall(wall.model_copy(update={"x": float(p[0]), "y": float(p[1]),
                                                          "yaw_deg": wall.yaw_deg + dyaw}))
        return true


def value_str(v) -> str:
    return ":".join(f"{x:g}" for x in v)


def scale_world(client: int, world, robot: int, finger_links, p: Perturbation, scene: Scene,
                finger_friction: float) -> None:
    """Apply the friction and mass scales to a built world (`backends.world.World`)."""
    import pybullet as pb

    f = p.friction
    bodies = [(world.ground, scene.ground.friction * f["ground"])]
    fixtures = list(world.fixtures)
    if scene.wall is not None:
        bodies.append((fixtures.pop(0), scene.wall.friction * f["wall"]))
    bodies += [(b, ob.friction * f["obstacles"]) for b, ob in zip(fixtures, scene.obstacles)]
    for body, mu in bodies:
        pb.changeDynamics(body, -1, lateralFriction=mu, physicsClientId=client)
    for link in finger_links:
        pb.changeDynamics(robot, link, lateralFriction=finger_friction * f["fingers"], physicsClientId=client)
    if p.mass != 1.0:
        info = pb.getDynamicsInfo(world.object, -1, physicsClientId=client)
        pb.changeDynamics(world.object, -1, mass=info[0] * p.mass,
                          localInertiaDiagonal=(np.asarray(info[2]) * p.mass).tolist(),
                          physicsClientId=client)


__all__ = ["FRICTION_KINDS", "Perturbation", "scale_world"]
