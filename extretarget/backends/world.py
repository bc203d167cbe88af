"""The PyBullet world of a Scene, built one way for every simulation here: the sim backend (which adds
the Panda), the scripted demonstrator (which adds a free-floating hand) and the push-training env
(which adds a fingertip). Ground, wall, obstacles and the object from the catalogue or a mesh, with
the scene's frictions (PyBullet multiplies the coefficients of the two bodies in contact) and no
restitution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pybullet as pb
import pybullet_data

from .. import geometry
from ..formats import ObjectSpec, Scene

WALL_RGBA, OBSTACLE_RGBA, OBJECT_RGBA = (0.75, 0.75, 0.8, 1), (0.6, 0.5, 0.4, 1), (0.85, 0.3, 0.2, 1)


@dataclass
class World:
    """Body ids of a built scene in one physics client. The object's body frame is its inertial
    (COM) frame, put at the bounding-box centre p_OI; poses here are in the object frame O."""
    client: int
    ground: int
    fixtures: list[int]
    object: int
    p_OI: np.ndarray
    spec: ObjectSpec                 # the object the body was built from
    #: getContactPoints' normal force times this is the contact force in N: with numSubSteps > 1
    #: PyBullet divides a substep's impulse by the whole step, so it reads 1/numSubSteps of the
    #: force (a resting 0.37 kg box: 0.907 N of its 3.63 N weight at 4 substeps).
    force_scale: float = 1.0

    def __post_init__(self) -> None:
        self._offset()

    def _offset(self) -> None:
        # X_IO, built once per object (object_pose runs every control tick); None: O is the COM frame
        self._X_IO = pin.SE3(np.eye(3), -self.p_OI) if self.p_OI.any() else None

    def object_pose(self) -> pin.SE3:
        return self.pose_of(self.object_xyzquat())

    def object_xyzquat(self) -> tuple[float, ...]:
        """The object body's raw pose: COM position and quaternion xyzw, as PyBullet gives it."""
        p, q = pb.getBasePositionAndOrientation(self.object, physicsClientId=self.client)
        return p + q

    def pose_of(self, xyzquat) -> pin.SE3:
        """X_WO of a raw body pose (`object_xyzquat`)."""
        # pin.XYZQUATToSE3 takes xyz + quaternion in xyzw order, and is ~50x cheaper than scipy.
        X = pin.XYZQUATToSE3(np.array(xyzquat))
        return X if self._X_IO is None else X * self._X_IO

    def set_object_pose(self, X_WO: pin.SE3) -> None:
        p, q = geometry.xyz_quat(X_WO * pin.SE3(np.eye(3), self.p_OI))
        pb.resetBasePositionAndOrientation(self.object, p.tolist(), q.tolist(), physicsClientId=self.client)
        pb.resetBaseVelocity(self.object, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def replace_object(self, obj: ObjectSpec) -> None:
        """Another object in place of the current one (the rest of the world stays); the same one
        again is kept as it is."""
        if obj is self.spec:
            return
        pb.removeBody(self.object, physicsClientId=self.client)
        self.object, self.p_OI = make_object(self.client, obj)
        self.spec = obj
        self._offset()

    def move_fixtures(self, scene: Scene) -> None:
        """The wall and obstacle bodies where `scene` puts them: a scene of the same fixtures (the
        wall's and each obstacle's size and friction), moved, e.g. a scene family's draw."""
        specs = ([scene.wall] if scene.wall is not None else []) + list(scene.obstacles)
        if len(specs) != len(self.fixtures):
            raise ValueError(f"scene {scene.name!r} has {len(specs)} fixtures, the world {len(self.fixtures)}")
        for body, spec in zip(self.fixtures, specs):
            p, q = geometry.xyz_quat(spec.X_WB)
            pb.resetBasePositionAndOrientation(body, p.tolist(), q.tolist(), physicsClientId=self.client)


def build_world(client: int, scene: Scene, *, dt: float, substeps: int = 1,
                solver_iterations: int = 50) -> World:
    """Reset `client` and build `scene` in it. One stepSimulation call advances `substeps` physics
    steps of `dt` (PyBullet's internal loop, no Python per physics step)."""
    pb.resetSimulation(physicsClientId=client)
    pb.setPhysicsEngineParameter(fixedTimeStep=dt * substeps, numSubSteps=substeps,
                                 numSolverIterations=solver_iterations, physicsClientId=client)
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=client)
    ground = pb.loadURDF("plane.urdf", physicsClientId=client)
    set_friction(client, ground, -1, scene.ground.friction)
    fixtures = []
    if scene.wall is not None:
        fixtures.append(make_box(client, scene.wall.size, scene.wall.X_WB, 0.0, scene.wall.friction, WALL_RGBA))
    for ob in scene.obstacles:
        fixtures.append(make_box(client, ob.size, ob.X_WB, 0.0, ob.friction, OBSTACLE_RGBA))
    body, p_OI = make_object(client, scene.object)
    world = World(client, ground, fixtures, body, p_OI, scene.object, force_scale=float(substeps))
    world.set_object_pose(scene.initial_pose.X)
    return world


def set_friction(client: int, body: int, link: int, friction: float) -> None:
    pb.changeDynamics(body, link, lateralFriction=friction, restitution=0.0, physicsClientId=client)


def make_box(client: int, size, X_WB: pin.SE3, mass: float, friction: float, rgba) -> int:
    half = (0.5 * np.asarray(size)).tolist()
    col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=client)
    p, q = geometry.xyz_quat(X_WB)
    body = pb.createMultiBody(mass, col, vis, p.tolist(), q.tolist(), physicsClientId=client)
    set_friction(client, body, -1, friction)
    return body


def make_object(client: int, obj: ObjectSpec) -> tuple[int, np.ndarray]:
    """The object's body and p_OI, its COM (the bounding-box centre) in the object frame."""
    p_OI = np.asarray(obj.center_O, dtype=float)
    if obj.box is not None:
        half = (0.5 * np.asarray(obj.box)).tolist()
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
        vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=OBJECT_RGBA,
                                   physicsClientId=client)
    else:
        import trimesh
        mesh = trimesh.load(obj.mesh, force="mesh")
        verts = (np.asarray(mesh.vertices) * obj.scale - p_OI).tolist()
        # A dynamic PyBullet mesh collides as its convex hull (as Drake's proximity queries do).
        col = pb.createCollisionShape(pb.GEOM_MESH, vertices=verts, physicsClientId=client)
        vis = pb.createVisualShape(pb.GEOM_MESH, vertices=verts,
                                   indices=np.asarray(mesh.faces).ravel().tolist(),
                                   rgbaColor=OBJECT_RGBA, physicsClientId=client)
    body = pb.createMultiBody(obj.mass, col, vis, physicsClientId=client)
    set_friction(client, body, -1, obj.friction)
    return body, p_OI
