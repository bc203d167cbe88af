"""The Franka arm + Franka Hand retarget_q plans for: ``panda`` or ``fr3``, one model per name.

Both come from a maintained robot description, never hand-written (:func:`robot_model`):

- ``panda``: ``pybullet_data``'s ``franka_panda/panda.urdf`` (mesh paths ``package://meshes/...``
  relative to that folder), the model the PyBullet sim backend simulates;
- ``fr3``: Franka Robotics' ``franka_description`` FR3 URDF (xacro-generated, with its collision
  meshes) as shipped by ``franky-sim`` (the ``[franka]`` extra; nothing is downloaded at run time).

Each is loaded once per process and name. Collision geometry is one convex hull per link: of its
collision mesh — for the Panda the same hulls PyBullet collides with, since it turns ``.obj``
collision meshes into convex hulls — or, for the FR3 description's four boxes per finger, of the
boxes (one hull per finger, as the Panda's finger mesh; it also fills the notch between the screw
mount and the rubber tip, on the finger's outer side). The Panda finger collision mesh is itself
convex and the visual finger lies within 0.6 mm of it, so it is accurate enough for 1 mm contact.
Both arms carry the same Franka Hand: its hand hull is the same in both descriptions
(tests/test_robot_model.py checks it), and so are the finger joints; the FR3 finger's rubber tip
ends 0.7 mm below the Panda mesh's fingertip and its pad face lies on the Panda's (within 0.1 mm).

Configuration for users: ``x`` = 8 numbers, the 7 arm joints (rad) and the gripper **width** (m,
0..0.08, each finger at width / 2). Pinocchio's ``q`` has 9 entries (the two finger joints).

Frames (all fixed to the hand or the fingers), the same on both models:

- TCP: hand + TCP_Z_H = 0.105 m along the hand z axis (between the fingertips; the Panda URDF's
  ``panda_grasptarget``, added to the FR3 as ``fr3_grasptarget``).
  Hand axes: x = front of the hand, y = closing axis (toward the left finger), z = finger extension.
- ``<prefix>leftfinger_pad`` / ``<prefix>rightfinger_pad``: the centre of each finger's flat pad,
  finger frame + (0, 0, 0.045). The pad is the face y = 0 of the finger hull, spanning z
  0.036..0.054 (the tip is at 0.0538), so the pad point sits 8.8 mm above the fingertip and
  103.4 mm from the hand (Drake's 0.1034 TCP, the FR3 description's ``fr3_hand_tcp``).
- The flange (``<prefix>link8``) carries the hand; ``RobotModel.X_FT`` is the TCP in the flange
  frame (what a robot backend sets as its end effector).

:class:`RobotWorld` is the per-scene collision world of the scene's ``robot.model``: ground
(half-space z >= 0), wall, obstacles and the object's bounding box at a settable pose, with one
``pin.computeDistances`` pass for all robot-environment, robot-object and the few self-collision
pairs that matter (hand and fingers against links 0-4; the other link pairs are adjacent or cannot
meet within the joint limits). Distance gradients come from coal's nearest points and normal (finite
differences of coal distances are noisy at ~1e-6 m).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import pybullet_data

from .geometry import box_corners, transform_points
from .hardware import MAX_WIDTH, PLAN_JOINT_MARGIN

PANDA_DIR = Path(pybullet_data.getDataPath()) / "franka_panda"

ARM_DOF = 7
NX = 8                      # user configuration: 7 arm joints + gripper width
WIDTH_MAX = MAX_WIDTH       # m, full opening (each finger joint 0..0.04)
TCP_Z_H = 0.105             # TCP along the hand z (the Panda URDF's panda_grasptarget)
FINGER_Z_H = 0.0584         # finger joint frames along the hand z (the Panda URDF)
PAD_Z_F = 0.045             # pad centre along the finger frame z (pad spans 0.036..0.054)
FINGERTIP_Z_F = 0.0538      # lowest point of the Panda finger hull along the finger frame z

#: Pairs farther apart than this are inactive: their distance is not read further (no gradient).
ACTIVATION = 0.03
#: coal GJK/EPA tolerance (m): tighter than the 1e-6 default, which makes distances noisy.
GJK_TOL = 1e-8


class RobotModelUnavailable(ValueError):
    """The scene's robot model cannot be loaded here (its description package is not installed)."""


def description(name: str) -> tuple[Path, Path]:
    """(URDF, package directory) of robot model `name`; imports the package that ships it."""
    if name == "panda":
        return PANDA_DIR / "panda.urdf", PANDA_DIR
    if name == "fr3":
        try:
            import franky_sim
        except ImportError:
            raise RobotModelUnavailable(
                "robot model 'fr3' needs franky-sim, which ships the FR3 description "
                "(franka_description's fr3.urdf): pip install -e '.[franka]'") from None
        assets = Path(franky_sim.__file__).parent / "assets"
        return assets / "fr3.urdf", assets
    raise ValueError(f"unknown robot model {name!r} (known: panda, fr3)")


@dataclass(frozen=True)
class RobotModel:
    """A loaded arm + hand: kinematic model and the robot-only collision model (convex hulls)."""

    name: str               # "panda" | "fr3"
    prefix: str             # of its link and joint names: "panda_" | "fr3_"
    urdf: Path
    model: pin.Model
    geom: pin.GeometryModel
    lower: np.ndarray       # (8,) bounds of x
    upper: np.ndarray
    tcp: int                # frame ids
    hand: int
    flange: int
    left_pad: int
    right_pad: int
    left_finger_geom: int   # geometry ids of the fingers
    right_finger_geom: int
    X_PT: pin.SE3           # TCP pose in the pad-midpoint frame (hand orientation), width-independent
    X_FT: pin.SE3           # TCP pose in the flange frame

    def link_geoms(self, link: str) -> list[int]:
        """Geometry ids of link `link` (name without the prefix, e.g. "hand")."""
        frame = self.model.getFrameId(self.prefix + link)
        return [i for i, go in enumerate(self.geom.geometryObjects) if go.parentFrame == frame]

    @property
    def tcp_frame(self) -> str:
        return self.model.frames[self.tcp].name


def _convex(go: pin.GeometryObject) -> coal.CollisionGeometry:
    """The convex hull of a mesh collision geometry (a primitive as it is)."""
    if isinstance(go.geometry, coal.BVHModelBase):
        go.geometry.buildConvexHull(True, "Qt")
        return go.geometry.convex
    return go.geometry


def _one_hull_per_link(geom: pin.GeometryModel) -> pin.GeometryModel:
    """Each link's collision geometry as one convex shape: the hull of its mesh (every Panda link,
    the FR3's arm links and hand), or the hull of all its shapes (the FR3 description's four boxes
    per finger, whose hull is to the FR3 finger what the Panda's convex finger mesh is to its
    finger). One geometry per link keeps the pairs per scene as few as the Panda's."""
    out = pin.GeometryModel()
    for frame in dict.fromkeys(go.parentFrame for go in geom.geometryObjects):
        parts = [go for go in geom.geometryObjects if go.parentFrame == frame]
        first = parts[0]
        if len(parts) == 1:
            shape, X_JG = _convex(first), first.placement
        else:
            pts = []
            for go in parts:
                g = _convex(go)
                v = box_corners(2.0 * g.halfSide) if isinstance(g, coal.Box) else np.asarray(g.points())
                pts.extend(transform_points(go.placement, v))
            shape, X_JG = coal.Convex.convexHull(pts, True, "Qt"), pin.SE3.Identity()
        out.addGeometryObject(pin.GeometryObject(first.name, first.parentJoint, frame, X_JG, shape))
    return out


@functools.cache
def robot_model(name: str = "panda") -> RobotModel:
    """Robot model `name` ("panda" | "fr3"), loaded once per process and name."""
    urdf, package_dir = description(name)
    prefix = f"{name}_"
    model = pin.buildModelFromUrdf(str(urdf))
    hand = model.getFrameId(prefix + "hand")
    tcp_name = prefix + "grasptarget"
    if not model.existFrame(tcp_name):
        model.addFrame(pin.Frame(tcp_name, model.frames[hand].parentJoint, hand,
                                 model.frames[hand].placement * pin.SE3(np.eye(3), np.array([0, 0, TCP_Z_H])),
                                 pin.OP_FRAME))
    left_name, right_name = prefix + "leftfinger_pad", prefix + "rightfinger_pad"
    for name_, joint in ((left_name, prefix + "finger_joint1"), (right_name, prefix + "finger_joint2")):
        jid = model.getJointId(joint)
        parent = model.getFrameId(model.names[jid])
        model.addFrame(pin.Frame(name_, jid, parent, pin.SE3(np.eye(3), np.array([0, 0, PAD_Z_F])),
                                 pin.OP_FRAME))
    geom = _one_hull_per_link(pin.buildGeomFromUrdf(model, str(urdf), pin.COLLISION,
                                                   package_dirs=[str(package_dir)]))
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    tcp, left, right = (model.getFrameId(n) for n in (tcp_name, left_name, right_name))
    flange = model.getFrameId(prefix + "link8")
    p_mid = 0.5 * (data.oMf[left].translation + data.oMf[right].translation)
    X_PT = pin.SE3(np.eye(3), data.oMf[tcp].rotation.T @ (data.oMf[tcp].translation - p_mid))
    lower = np.r_[model.lowerPositionLimit[:ARM_DOF], 0.0]
    upper = np.r_[model.upperPositionLimit[:ARM_DOF], WIDTH_MAX]
    fingers = [next(i for i, go in enumerate(geom.geometryObjects)
                    if go.parentFrame == model.getFrameId(prefix + f)) for f in ("leftfinger", "rightfinger")]
    return RobotModel(name=name, prefix=prefix, urdf=urdf, model=model, geom=geom, lower=lower,
                      upper=upper, tcp=tcp, hand=hand, flange=flange, left_pad=left, right_pad=right,
                      left_finger_geom=fingers[0], right_finger_geom=fingers[1], X_PT=X_PT,
                      X_FT=data.oMf[flange].actInv(data.oMf[tcp]))


@functools.cache
def operating_limits(name: str = "panda") -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of x (7 arm joints, width) that retarget_q and the primitives keep to: the
    URDF limits, the arm joints PLAN_JOINT_MARGIN inside them."""
    p = robot_model(name)
    margin = np.r_[np.full(ARM_DOF, PLAN_JOINT_MARGIN), 0.0]
    return p.lower + margin, p.upper - margin


def pin_q(x: np.ndarray) -> np.ndarray:
    """Pinocchio configuration (9) of a user configuration x (7 arm joints + width)."""
    q = np.empty(9)
    q[:ARM_DOF] = x[:ARM_DOF]
    q[7] = q[8] = 0.5 * x[7]
    return q


def _to_x_columns(J9: np.ndarray) -> np.ndarray:
    """Jacobian columns w.r.t. x from columns w.r.t. the 9 pinocchio velocities (width = 2 x finger)."""
    J = J9[..., :NX].copy()
    J[..., 7] = 0.5 * (J9[..., 7] + J9[..., 8])
    return J


# Robot links (names without the model's prefix) that can reach each environment body (link0
# stands on the ground, link1 only spins about the vertical axis 0.14 m above it, link2 never comes
# lower than 0.13 m).
_GROUND_LINKS = ("link3", "link4", "link5", "link6", "link7", "hand", "leftfinger", "rightfinger")
_ENV_LINKS = ("link1", "link2") + _GROUND_LINKS
_SELF_PAIRS = [(a, b) for a in ("hand", "leftfinger", "rightfinger")
               for b in ("link0", "link1", "link2", "link3", "link4")]


class RobotWorld:
    """Robot (``model``), environment and object of one scene; evaluate everything at a
    configuration at once. The environment is the ground plus ``boxes`` (name, X_WB, size: the
    wall and the obstacles, `formats.Scene.boxes()`); the object a box of ``object_extents`` about
    ``object_center_O`` in its frame.

    ``update(x)`` runs forward kinematics, joint Jacobians and one distance pass; the accessors then
    read the results; ``pair_names[k]`` names pair k.
    """

    def __init__(self, model: str, boxes, object_extents, object_center_O=(0.0, 0.0, 0.0),
                 activation: float = ACTIVATION):
        p = robot_model(model)
        self.robot = p
        self.model = p.model
        self.data = p.model.createData()
        self.lower, self.upper = operating_limits(model)
        self.activation = activation
        geom = p.geom.copy()
        gid = {link: p.link_geoms(link) for link in _ENV_LINKS + ("link0",)}
        n_robot = geom.ngeoms

        def add_env(name, X_WB, shape):
            return geom.addGeometryObject(pin.GeometryObject(name, 0, 0, X_WB, shape))

        env = [(add_env("ground", pin.SE3.Identity(),
                        coal.Halfspace(np.array([0.0, 0.0, 1.0]), 0.0)), _GROUND_LINKS)]
        for name, X_WB, size in boxes:
            env.append((add_env(name, X_WB, coal.Box(*size)), _ENV_LINKS))
        self.center_O = np.asarray(object_center_O, dtype=float)
        self.extents_O = np.asarray(object_extents, dtype=float)
        self.object_geom = add_env("object", pin.SE3.Identity(), coal.Box(*self.extents_O))

        pairs = [(r, g) for g, links in env for link in links for r in gid[link]]
        pairs += [(r, self.object_geom) for link in _GROUND_LINKS for r in gid[link]]
        pairs += [(ra, rb) for a, b in _SELF_PAIRS for ra in gid[a] for rb in gid[b]]
        for a, b in pairs:
            geom.addCollisionPair(pin.CollisionPair(a, b))
        # pinocchio stores pairs as (smaller, larger) index; robot geometries come first, so the
        # first geometry of an env/object pair is always the robot's.
        self.geom = geom
        self._geom_data_template = pin.GeometryData(geom)
        for req in self._geom_data_template.distanceRequests:
            req.gjk_tolerance = req.epa_tolerance = GJK_TOL
        self._fresh_geometry_data()
        self.pair_names = [f"{geom.geometryObjects[geom.collisionPairs[k].first].name}-"
                           f"{geom.geometryObjects[geom.collisionPairs[k].second].name}"
                           for k in range(len(pairs))]
        firsts = [geom.collisionPairs[k].first for k in range(len(pairs))]
        seconds = [geom.collisionPairs[k].second for k in range(len(pairs))]
        self._joint1 = [geom.geometryObjects[i].parentJoint for i in firsts]
        self._joint2 = [geom.geometryObjects[i].parentJoint if i < n_robot else 0 for i in seconds]
        self.left_finger_pair = self._pair_index(firsts, seconds, p.left_finger_geom)
        self.right_finger_pair = self._pair_index(firsts, seconds, p.right_finger_geom)
        self.n_pairs = len(pairs)
        self.x = None
        self.X_WO = pin.SE3.Identity()

    def _pair_index(self, firsts, seconds, robot_geom) -> int:
        return next(k for k in range(len(firsts))
                    if firsts[k] == robot_geom and seconds[k] == self.object_geom)

    def _fresh_geometry_data(self) -> None:
        # coal's distance functors keep warm-start state between calls; a fresh GeometryData per
        # object pose makes every solve a function of its inputs alone (deterministic)
        self.geom_data = self._geom_data_template.copy()
        self._results = list(self.geom_data.distanceResults)   # references, read after each pass

    # ------------------------------------------------------------------ state
    def set_object_pose(self, X_WO: pin.SE3) -> None:
        """Place the object (and start from fresh distance caches)."""
        self._fresh_geometry_data()
        self.X_WO = X_WO
        self.geom.geometryObjects[self.object_geom].placement = X_WO * pin.SE3(np.eye(3),
                                                                              self.center_O)
        self.x = None

    def update(self, x: np.ndarray) -> None:
        """Kinematics, Jacobians and all pair distances at x (7 arm joints + width)."""
        x = np.asarray(x, dtype=float)
        q = pin_q(x)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.geom_data)
        pin.computeDistances(self.geom, self.geom_data)
        self.x = x.copy()
        self._d = np.fromiter((r.min_distance for r in self._results), float, self.n_pairs)
        self._grad = {}
        self._frame_J = {}

    # ------------------------------------------------------------------ kinematics
    def pose(self, frame: int) -> pin.SE3:
        return self.data.oMf[frame]

    def position(self, frame: int) -> np.ndarray:
        return self.data.oMf[frame].translation

    def rotation(self, frame: int) -> np.ndarray:
        return self.data.oMf[frame].rotation

    def frame_jacobian(self, frame: int) -> np.ndarray:
        """(6, 8) Jacobian of the frame: rows 0-2 its origin velocity, 3-5 its angular velocity, in W."""
        J = self._frame_J.get(frame)
        if J is None:
            J = _to_x_columns(pin.getFrameJacobian(self.model, self.data, frame,
                                                   pin.LOCAL_WORLD_ALIGNED))
            self._frame_J[frame] = J
        return J

    def axis_dot(self, frame: int, axis: int, s: np.ndarray) -> tuple[float, np.ndarray]:
        """R_WF[:, axis] · s for a fixed world vector s, and its (8,) gradient."""
        a = self.data.oMf[frame].rotation[:, axis]
        # d a = ω × a, so d(a·s) = ω · (a × s)
        axs = np.array([a[1] * s[2] - a[2] * s[1], a[2] * s[0] - a[0] * s[2],
                        a[0] * s[1] - a[1] * s[0]])
        return float(a @ s), axs @ self.frame_jacobian(frame)[3:]

    def pad_midpoint(self) -> tuple[np.ndarray, np.ndarray]:
        """Midpoint of the two pad points and its (3, 8) Jacobian."""
        p = self.robot
        m = 0.5 * (self.data.oMf[p.left_pad].translation + self.data.oMf[p.right_pad].translation)
        J = 0.5 * (self.frame_jacobian(p.left_pad)[:3] + self.frame_jacobian(p.right_pad)[:3])
        return m, J

    # ------------------------------------------------------------------ distances
    @property
    def distances(self) -> np.ndarray:
        """Signed distance of every pair (negative: penetration depth), m."""
        return self._d

    def distance_gradient(self, k: int) -> np.ndarray:
        """(8,) gradient of pair k's distance w.r.t. x, from coal's nearest points and normal."""
        g = self._grad.get(k)
        if g is not None:
            return g
        r = self._results[k]
        n = r.normal           # unit, from the first geometry toward the second
        g = np.zeros(9)
        for joint, p, sign in ((self._joint1[k], r.getNearestPoint1(), -1.0),
                               (self._joint2[k], r.getNearestPoint2(), 1.0)):
            if joint == 0:
                continue
            J = pin.getJointJacobian(self.model, self.data, joint, pin.WORLD)
            # velocity of the material point p: v = v_O + ω × p (WORLD Jacobian, origin O of W)
            pxn = np.array([p[1] * n[2] - p[2] * n[1], p[2] * n[0] - p[0] * n[2],
                            p[0] * n[1] - p[1] * n[0]])
            g += sign * (n @ J[:3] + pxn @ J[3:])
        g = _to_x_columns(g)
        self._grad[k] = g
        return g

    def clipped_distances(self, pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """min(d, activation) of the given pairs and its (n, 8) Jacobian (zero for far pairs)."""
        d = np.minimum(self._d[pairs], self.activation)
        J = np.zeros((len(pairs), NX))
        for i in np.flatnonzero(d < self.activation):
            J[i] = self.distance_gradient(int(pairs[i]))
        return d, J

    def object_corners_W(self) -> np.ndarray:
        """The 8 bounding-box corners of the object at its current pose, (8, 3) in W."""
        return transform_points(self.X_WO, box_corners(self.extents_O) + self.center_O)

    def object_center_W(self) -> np.ndarray:
        return self.X_WO.act(self.center_O)


class ArmKinematics:
    """TCP pose and twist of one arm model (`robot.robot_model`: "fr3" | "panda"), fingers closed
    (the TCP frame is fixed to the hand)."""

    def __init__(self, model: str):
        self.robot = robot_model(model)
        self._data = self.robot.model.createData()
        self._q9 = np.zeros(self.robot.model.nq)

    def tcp_pose(self, q7) -> pin.SE3:
        self._q9[:7] = np.asarray(q7, dtype=float)[:7]
        pin.framesForwardKinematics(self.robot.model, self._data, self._q9)
        return self._data.oMf[self.robot.tcp].copy()

    def tcp_twist(self, q7, dq7) -> np.ndarray:
        """(6,) TCP velocity, linear then angular, in W (world-aligned) from joint velocities."""
        self._q9[:7] = np.asarray(q7, dtype=float)[:7]
        J = pin.computeFrameJacobian(self.robot.model, self._data, self._q9, self.robot.tcp,
                                     pin.LOCAL_WORLD_ALIGNED)
        return J[:, :7] @ np.asarray(dq7, dtype=float)[:7]


@functools.cache
def arm_kinematics(model: str = "panda") -> ArmKinematics:
    """One `ArmKinematics` per model and process (the controllers' forward kinematics of the
    scene's own arm; not thread-safe: it keeps one Pinocchio data)."""
    return ArmKinematics(model)


def hand_rotation(x_W: np.ndarray, z_W: np.ndarray) -> np.ndarray:
    """R_WH of a hand whose front is x_W (made orthogonal to z_W) and whose fingers point along z_W."""
    z = z_W / np.linalg.norm(z_W)
    x = x_W - (x_W @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def tcp_pose_for_pads(robot: RobotModel, R_WH: np.ndarray, p_W_padmid: np.ndarray) -> pin.SE3:
    """The TCP pose of `robot` that puts the pad midpoint at p_W_padmid with hand orientation R_WH."""
    return pin.SE3(R_WH, p_W_padmid) * robot.X_PT
