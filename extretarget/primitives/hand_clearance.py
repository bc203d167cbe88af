"""Clearance of the hand from the wall and the obstacles, from the robot's real geometry.

The primitives keep the paper's assumption (Sec. III: no robot-environment contact) by asking coal
for the signed distance between the hand (the hand body and both fingers at a given opening: the
convex hulls of the scene's robot model, `robot.robot_model`) and the fixtures, at the TCP poses
they are about to command: the designed push's pre-contact standoff, its descent beside a face,
its traverse over the object and its pushing poses ahead of the fingers; and the joint-space
lines of a relocation (`move_robot_to`, the push's traverse), through the arm's own forward
kinematics; and the push's and pull's commands, every tick. The hand and fingers are rigid in the
TCP frame at a fixed opening, so a pose query needs no kinematics: geometry is built once per use
and every query is a handful of coal distance calls (~20 us).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from ..formats import Scene
from ..robot import arm_kinematics, pin_q, robot_model

#: The links rigid with the TCP while the gripper is closed.
HAND_LINKS = ("hand", "leftfinger", "rightfinger")


class HandClearance:
    """Signed distances (m) of the closed hand at a TCP pose X_WE to the scene's wall and obstacles."""

    def __init__(self, scene: Scene, width: float = 0.0, links: tuple[str, ...] = HAND_LINKS):
        """`links`: the parts whose distance counts (all of HAND_LINKS by default; the grasp asks
        for the hand body alone: the convex hull of a stepped finger overstates it)."""
        self.model = scene.robot.model        # the arm whose hand this is ("panda" | "fr3")
        p = robot_model(self.model)
        data = p.model.createData()
        x = np.r_[np.asarray(scene.robot.home_q, dtype=float), width]
        geom_data = pin.GeometryData(p.geom)
        pin.framesForwardKinematics(p.model, data, pin_q(x))
        pin.updateGeometryPlacements(p.model, data, p.geom, geom_data)
        X_WT = data.oMf[p.tcp]
        #: (link, shape, X_TG): each hand part and its pose in the TCP frame.
        self.parts = []
        finger_pts = []
        for link in HAND_LINKS:
            for g in p.link_geoms(link):
                X_TG = X_WT.actInv(geom_data.oMg[g])
                shape = p.geom.geometryObjects[g].geometry
                if link in links:
                    self.parts.append((link, shape, X_TG))
                if link != "hand":
                    finger_pts.append(np.asarray(shape.points()) @ X_TG.rotation.T + X_TG.translation)
        #: The closed fingers' hull vertices in the TCP frame (how far they reach from the TCP).
        self.finger_points_T = np.vstack(finger_pts)
        self.fixtures = []
        if scene.wall is not None:
            self.fixtures.append(("wall", coal.Box(*scene.wall.size), scene.wall.X_WB))
        for ob in scene.obstacles:
            self.fixtures.append((ob.name, coal.Box(*ob.size), ob.X_WB))
        #: Height (m) of the highest fixture top: the hand is clear of everything above it.
        self.top = max(([scene.wall.height] if scene.wall is not None else []) +
                       [float(ob.size[2]) for ob in scene.obstacles], default=0.0)
        self._fixture_tf = [coal.Transform3s(X.rotation, X.translation) for _, _, X in self.fixtures]
        self._req = coal.DistanceRequest()
        self._req.enable_signed_distance = True

    def distance(self, X_WE: pin.SE3) -> float:
        """The smallest signed distance between the hand at X_WE and any fixture (inf without any)."""
        d = np.inf
        for _, shape, X_TG in self.parts:
            X = X_WE * X_TG
            tf = coal.Transform3s(X.rotation, X.translation)
            for (_, box, _), tf_b in zip(self.fixtures, self._fixture_tf):
                d = min(d, coal.distance(shape, tf, box, tf_b, self._req, coal.DistanceResult()))
        return float(d)

    def path_distance(self, X_a: pin.SE3, X_b: pin.SE3, step: float = 0.01) -> float:
        """The smallest clearance along the straight TCP path X_a -> X_b (the servo's path),
        sampled every `step` m (and every ~6 deg of the turn), both ends included."""
        if not self.fixtures:
            return np.inf
        dist = float(np.linalg.norm(X_b.translation - X_a.translation))
        ang = float(np.linalg.norm(pin.log3(X_a.rotation.T @ X_b.rotation)))
        n = max(1, int(np.ceil(max(dist / step, ang / 0.1))))
        return min(self.distance(pin.SE3.Interpolate(X_a, X_b, k / n)) for k in range(n + 1))

    def joint_line_clear(self, q_from, q_to, clearance: float, samples: int = 12) -> bool:
        """Whether the hand clears every fixture by `clearance` m at `samples` configurations along
        the joint-space line q_from -> q_to (7 arm joints; the TCP by the arm's own kinematics)."""
        if not self.fixtures:
            return True
        fk = arm_kinematics(self.model)
        q_from = np.asarray(q_from, dtype=float)[:7]
        dq = np.asarray(q_to, dtype=float)[:7] - q_from
        return all(self.distance(fk.tcp_pose(q_from + s * dq)) >= clearance
                   for s in np.linspace(0.0, 1.0, samples))

    def reach(self, R_WE: np.ndarray, direction_W: np.ndarray) -> float:
        """How far (m) the closed fingers extend from the TCP along the horizontal `direction_W`
        with the hand at R_WE (the standoff of the TCP from a face they touch)."""
        return float(np.max(self.finger_points_T @ (R_WE.T @ direction_W)))
