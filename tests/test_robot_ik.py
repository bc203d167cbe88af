"""retarget_q: each σ^q requirement on satisfying and violating configurations, failure reasons.

Solutions are checked independently of the solver's own model where possible: penetration with
PyBullet's closest points (its own convex hulls of the same URDF), contact geometry recomputed here.
"""

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest

from extretarget.hardware import PLAN_JOINT_MARGIN
from scipy.spatial.transform import Rotation

from extretarget.geometry import transform_points
from extretarget.robot import pin_q, robot_model
from extretarget.retarget.robot_ik import MAX_ITER, RobotIK
from test_robot import CRACKER, make_scene

TOL = 1.0    # mm or deg


def wall_pose(scene, xy, yaw, standing=False) -> pin.SE3:
    """The object resting flat with a bottom edge flush on the wall's bottom edge (a pivot start),
    or, with `standing`, the pose after the pivot: turned 90 deg about the wall tangent, its former
    top face flush against the wall. `xy` picks the place along the wall, `yaw` is snapped to it."""
    w = scene.wall
    n, t = w.normal_W, w.tangent_W
    ext = np.asarray(scene.object.extents)
    yaw = w.yaw + np.round((yaw - w.yaw) / (np.pi / 2)) * np.pi / 2
    R = Rotation.from_euler("z", yaw).as_matrix()
    s = (np.r_[xy, 0.0] - w.p_WF) @ t
    e_n = abs(R[:, 0] @ n) * ext[0] + abs(R[:, 1] @ n) * ext[1]
    if not standing:
        return pin.SE3(R, w.p_WF + s * t + 0.5 * e_n * n + [0, 0, 0.5 * ext[2]])
    R_t = Rotation.from_rotvec(t * np.pi / 2).as_matrix()
    return pin.SE3(R_t @ R, w.p_WF + s * t + 0.5 * ext[2] * n + [0, 0, 0.5 * e_n])


class BulletChecker:
    """Independent penetration check in PyBullet: robot vs ground, wall, obstacles, object, and
    hand/fingers vs links 0-4."""

    def __init__(self, scene, X_WO):
        self.cid = pb.connect(pb.DIRECT)
        c = self.cid
        self.rob = pb.loadURDF(str(robot_model("panda").urdf), useFixedBase=True, physicsClientId=c)
        self.idx = {pb.getJointInfo(self.rob, j, physicsClientId=c)[12].decode(): j
                    for j in range(pb.getNumJoints(self.rob, physicsClientId=c))}
        self.idx["panda_link0"] = -1
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.bodies = {"ground": pb.createMultiBody(0, plane, physicsClientId=c)}
        boxes = [("wall", scene.wall.X_WB, scene.wall.size)] if scene.wall else []
        boxes += [(f"obstacle{i}", o.X_WB, o.size) for i, o in enumerate(scene.obstacles)]
        boxes.append(("object", X_WO * pin.SE3(np.eye(3), scene.object.center_O), scene.object.extents))
        for name, X, size in boxes:
            shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=0.5 * np.asarray(size),
                                            physicsClientId=c)
            self.bodies[name] = pb.createMultiBody(0, shape, -1, X.translation,
                                                   Rotation.from_matrix(X.rotation).as_quat(),
                                                   physicsClientId=c)

    def close(self):
        pb.disconnect(self.cid)

    def distances(self, x) -> dict[str, float]:
        """Smallest signed distance of each robot link to each body (and of the self pairs)."""
        c, rob = self.cid, self.rob
        joints = [f"panda_link{i}" for i in range(1, 8)] + ["panda_leftfinger", "panda_rightfinger"]
        for name, v in zip(joints, pin_q(x)):
            pb.resetJointState(rob, self.idx[name], v, physicsClientId=c)
        pb.performCollisionDetection(physicsClientId=c)
        links = [f"panda_link{i}" for i in range(8)] + ["panda_hand", "panda_leftfinger",
                                                          "panda_rightfinger"]
        out = {}
        for body_name, body in self.bodies.items():
            for link in links:
                if body_name == "ground" and link in ("panda_link0", "panda_link1"):
                    continue      # link0 stands on the ground
                pts = pb.getClosestPoints(rob, body, 0.05, linkIndexA=self.idx[link], physicsClientId=c)
                if pts:
                    out[f"{link}-{body_name}"] = min(p[8] for p in pts)
        for a in ("panda_hand", "panda_leftfinger", "panda_rightfinger"):
            for b in ("panda_link0", "panda_link1", "panda_link2", "panda_link3", "panda_link4"):
                pts = pb.getClosestPoints(rob, rob, 0.05, linkIndexA=self.idx[a],
                                          linkIndexB=self.idx[b], physicsClientId=c)
                if pts:
                    out[f"{a}-{b}"] = min(p[8] for p in pts)
        return out


def assert_valid(ik, r, scene, X_WO, allow_contact=()):
    """Residuals within 1 mm / 1 deg, joint limits, no penetration over 1 mm (PyBullet)."""
    assert r.success, (r.message, r.residuals, r.attempts)
    assert r.failed is None
    assert max(r.residuals.values()) <= TOL
    w = ik.world
    assert np.all(r.q >= w.lower) and np.all(r.q <= w.upper)
    chk = BulletChecker(scene, X_WO)
    try:
        d = chk.distances(r.q)
    finally:
        chk.close()
    worst = min(d.items(), key=lambda kv: kv[1]) if d else ("none", 1.0)
    assert worst[1] >= -1e-3, worst
    return d


# ----------------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def scene():
    return make_scene(wall_x=0.75)


@pytest.fixture(scope="module")
def ik(scene):
    return RobotIK(scene)


# ----------------------------------------------------------------------------------- antipodal
@pytest.mark.parametrize("wall_yaw", [-20.0, 0.0, 20.0])
def test_antipodal_satisfied_and_independently_checked(wall_yaw):
    sc = make_scene(wall_x=0.75, wall_yaw_deg=wall_yaw)
    ik = RobotIK(sc)
    X = wall_pose(sc, [0.45, 0.05], np.deg2rad(wall_yaw + 10))
    r = ik.solve("antipodal", X)
    d = assert_valid(ik, r, sc, X)
    # both fingers touch the object within 1 mm (PyBullet's distances)
    for f in ("panda_leftfinger", "panda_rightfinger"):
        assert abs(d[f"{f}-object"]) <= 1e-3
    # pad points in the π/6 cone about the wall normal from the box centre, fingers down
    w = ik.world
    w.update(r.q)
    c = X.translation
    for frame in (w.robot.left_pad, w.robot.right_pad):
        v = w.position(frame) - c
        assert np.degrees(np.arccos(v @ sc.wall.normal_W / np.linalg.norm(v))) <= 30.0 + TOL
    assert np.degrees(np.arccos(-w.rotation(w.robot.hand)[2, 2])) <= 30.0 + TOL


def test_antipodal_violated_by_perturbations(scene, ik):
    X = wall_pose(scene, [0.45, 0.0], 0.0)
    r = ik.solve("antipodal", X)
    assert r.success
    for joint, delta in ((1, -0.05), (0, 0.3), (5, 0.6)):
        q = r.q.copy()
        q[joint] += delta
        res = ik.check("antipodal", q, X)
        assert max(res["antipodal_mm"], res["antipodal_deg"], res["collision_free_mm"]) > TOL, res
    # the home configuration is nowhere near the object
    assert ik.check("antipodal", None, X)["antipodal_mm"] > 100


# ----------------------------------------------------------------------------------- top
def test_top_satisfied_and_independently_checked(scene, ik):
    X = pin.SE3(Rotation.from_euler("z", 0.4).as_matrix(), np.array([0.45, -0.08, 0.03]))
    r = ik.solve("top", X)
    d = assert_valid(ik, r, scene, X)
    assert r.q[7] == pytest.approx(0.0, abs=1e-6)        # closed for pulling
    for f in ("panda_leftfinger", "panda_rightfinger"):   # just above the top face
        assert -1e-3 <= d[f"{f}-object"] <= 0.011
    w = ik.world
    w.update(r.q)
    m, _ = w.pad_midpoint()
    np.testing.assert_allclose(m[:2], X.translation[:2], atol=1e-3)   # over the top-face centre
    assert m[2] > 0.06


def test_top_violated(scene, ik):
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    r = ik.solve("top", X)
    q = r.q.copy()
    q[3] -= 0.1                    # elbow: fingers move off the centre and away from the top
    assert ik.check("top", q, X)["top_mm"] > TOL
    q = r.q.copy()
    q[7] = 0.04                    # open gripper
    assert ik.check("top", q, X)["top_mm"] > TOL


# ----------------------------------------------------------------------------------- grasp
@pytest.mark.parametrize("wall_yaw", [-20.0, 0.0, 20.0])
def test_grasp_of_stood_up_box_against_wall(wall_yaw):
    sc = make_scene(wall_x=0.70, wall_yaw_deg=wall_yaw)
    ik = RobotIK(sc)
    X = wall_pose(sc, [0.45, -0.05], np.deg2rad(wall_yaw), standing=True)
    r = ik.solve("grasp", X)
    d = assert_valid(ik, r, sc, X)
    assert r.q[7] == pytest.approx(0.06 + 0.01, abs=1e-4)     # short extent + margin
    for f in ("panda_leftfinger", "panda_rightfinger"):        # clear of the object, open
        assert d.get(f"{f}-object", 1.0) > 0.002
    w = ik.world
    w.update(r.q)
    R = w.rotation(w.robot.hand)
    assert np.degrees(np.arccos(-R[2, 2])) <= 15.0 + TOL       # top-down
    # closing axis along the short extent, which stands along the wall normal after the pivot
    assert abs(R[:, 1] @ sc.wall.normal_W) >= np.cos(np.radians(TOL))
    top = transform_points(X, sc.object.corners_O)[:, 2].max()
    m, _ = w.pad_midpoint()
    np.testing.assert_allclose(m[:2], X.translation[:2], atol=1e-3)
    assert 0.01 - 1e-3 <= top - m[2] <= 0.03 + 1e-3


def test_grasp_violated(scene, ik):
    X = wall_pose(scene, [0.45, 0.0], 0.0, standing=True)
    r = ik.solve("grasp", X)
    assert r.success
    q = r.q.copy()
    q[6] += 0.2                      # yaw the hand: closing axis off the short extent
    assert ik.check("grasp", q, X)["grasp_deg"] > TOL
    q = r.q.copy()
    q[7] = 0.03                      # too narrow to pass around the box
    res = ik.check("grasp", q, X)
    assert res["grasp_mm"] > TOL and res["collision_free_mm"] > TOL


def test_grasp_too_wide_names_grasp(scene, ik):
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))     # flat: both extents > 0.08
    r = ik.solve("grasp", X)
    assert not r.success and r.failed == "grasp"
    assert "opening" in r.message and r.best_residual > TOL
    assert r.attempts == []          # rejected before any solve (its time: tests/bench_retarget_q.py)


# ----------------------------------------------------------------------------------- failures, API
def test_out_of_reach_fails_fast_with_reason():
    sc = make_scene(wall_x=1.40)
    ik = RobotIK(sc)
    X = wall_pose(sc, [1.3, 0.0], 0.0)
    r = ik.solve("antipodal", X)
    assert not r.success
    assert r.failed in ("antipodal", "collision_free", "joint_limits")
    assert r.failed in r.message and r.best_residual > TOL
    # Fails fast: a bounded number of capped solves, not a search until some timeout.
    assert r.restarts == 3 and len(r.attempts) == 4
    assert all(int(a.split()[1]) <= MAX_ITER for a in r.attempts), r.attempts
    assert np.all(np.isfinite(r.q)) and r.q.shape == (8,)


def test_bad_requests_raise_value_error(ik):
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    with pytest.raises(ValueError, match="unknown"):
        ik.solve("hug", X)
    with pytest.raises(ValueError, match="7 .* or 8"):
        ik.solve("top", X, q_seed=[0.0, 1.0])
    no_wall = make_scene().model_copy(update={"wall": None})
    with pytest.raises(ValueError, match="wall"):
        RobotIK(no_wall).solve("antipodal", X)


def test_deterministic_and_seeded(scene, ik):
    X = wall_pose(scene, [0.42, 0.1], 0.3)
    a, b = ik.solve("antipodal", X, seed=3), ik.solve("antipodal", X, seed=3)
    np.testing.assert_array_equal(a.q, b.q)


def test_approach_retreats_collision_free(scene, ik):
    for req, standing in (("antipodal", False), ("grasp", True), ("top", False)):
        X = wall_pose(scene, [0.45, 0.0], 0.0, standing=standing)
        r = ik.solve(req, X)
        a = ik.approach(r.q, X, 0.07)
        d = assert_valid(ik, a, scene, X)
        assert min(d.get(f"{f}-object", 1.0) for f in ("panda_leftfinger", "panda_rightfinger")) > 0.0
        w = ik.world
        w.update(r.q)
        X0 = w.pose(w.robot.tcp).copy()
        ray = w.pad_midpoint()[0] - X.act(scene.object.center_O)
        w.update(a.q)
        X1 = w.pose(w.robot.tcp)
        np.testing.assert_allclose(X1.translation - X0.translation, 0.07 * ray / np.linalg.norm(ray),
                                   atol=1e-3)
        assert np.degrees(np.linalg.norm(pin.log3(X0.rotation.T @ X1.rotation))) <= TOL
        if req != "antipodal":       # straight up for top-down contacts
            assert X1.translation[2] - X0.translation[2] == pytest.approx(0.07, abs=1e-3)


def test_collision_with_obstacle_is_avoided():
    # an obstacle right where the home-seeded arm would pass on its way to the box
    sc = make_scene(wall_x=0.75, obstacles=[((0.10, 0.10, 0.25), (0.45, -0.20))])
    ik = RobotIK(sc)
    X = wall_pose(sc, [0.45, -0.08], 0.0)
    r = ik.solve("antipodal", X)
    assert_valid(ik, r, sc, X)


def test_joint_limit_violation_is_reported(scene, ik):
    X = wall_pose(scene, [0.45, 0.0], 0.0)
    r = ik.solve("antipodal", X)
    q = r.q.copy()
    q[3] = 0.2                       # joint 4: above its URDF limit (0) and the operating range's
    res = ik.check("antipodal", q, X)
    assert ik.world.upper[3] == pytest.approx(-PLAN_JOINT_MARGIN)
    assert res["joint_limits_deg"] == pytest.approx(np.degrees(0.2 + PLAN_JOINT_MARGIN), abs=1e-6)
    q = r.q.copy()
    q[7] = 0.09                      # wider than the hand opens
    assert ik.check("antipodal", q, X)["joint_limits_mm"] == pytest.approx(10.0, abs=1e-6)
