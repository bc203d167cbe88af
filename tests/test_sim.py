"""Sim backend: world from a scene, torque-controlled arm, friction mapping, perception model."""

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest

from extretarget.backends.sim import FINGER_LINKS, SimBackend
from extretarget.formats import Scene


def _scene(**kw) -> Scene:
    base = dict(name="t", wall={"x": 0.75, "friction": 0.3}, ground={"friction": 0.4},
                obstacles=[{"size": [0.1, 0.1, 0.1], "xy": [0.3, 0.4]}], object="cracker",
                initial_pose={"xyz": [0.5, 0.0, 0.03], "rpy_deg": [0, 0, 0]})
    base.update(kw)
    return Scene.model_validate(base)


@pytest.fixture(scope="module")
def backend():
    with SimBackend(_scene()) as b:
        yield b


def test_world_bodies_and_friction_mapping(backend):
    c = backend.client
    # ground, wall, one obstacle, object, robot
    assert pb.getNumBodies(physicsClientId=c) == 5
    mu = lambda body, link=-1: pb.getDynamicsInfo(body, link, physicsClientId=c)[1]
    assert mu(backend.ground) == pytest.approx(0.4)
    assert mu(backend.fixtures[0]) == pytest.approx(0.3)
    assert mu(backend.object) == pytest.approx(0.5)
    assert mu(backend.robot, FINGER_LINKS[0]) == pytest.approx(1.0)
    # PyBullet multiplies: effective ground-object pair friction is the product.
    assert mu(backend.ground) * mu(backend.object) == pytest.approx(0.2)


def test_object_rests_and_reports_object_frame(backend):
    backend.reset(seed=0)
    X0 = backend.object_pose()
    for _ in range(60):
        backend.step()
    X = backend.object_pose()
    assert np.linalg.norm(X.translation - X0.translation) < 1e-3
    assert X.translation[2] == pytest.approx(0.03, abs=1e-3)


def test_joint_impedance_holds_home_against_gravity(backend):
    backend.reset(seed=0)
    q_home = np.array(backend.scene.robot.home_q)
    for _ in range(120):
        backend.step()
    assert np.max(np.abs(backend.robot_state().q - q_home)) < 2e-3


def test_cartesian_impedance_reaches_target(backend):
    backend.reset(seed=0)
    X0 = backend.robot_state().X_WE
    target = pin.SE3(X0.rotation, X0.translation + np.array([0.10, 0.08, -0.20]))
    backend.command_cartesian(target, q_null=backend.scene.robot.home_q)
    for _ in range(120):
        backend.step()
    s = backend.robot_state()
    assert np.linalg.norm(s.X_WE.translation - target.translation) < 2e-3
    assert np.linalg.norm(pin.log3(s.X_WE.rotation.T @ target.rotation)) < 0.01


def test_gripper_width_control(backend):
    backend.reset(seed=0, width=0.08)
    backend.command_gripper(0.03)
    for _ in range(60):
        backend.step()
    assert backend.robot_state().width == pytest.approx(0.03, abs=1e-3)


def test_reset_reuses_the_world(backend):
    n = pb.getNumBodies(physicsClientId=backend.client)
    X = pin.SE3(np.eye(3), np.array([0.45, 0.1, 0.03]))
    backend.reset(X_WO=X, q=[0.1, -0.5, 0, -2.2, 0, 1.7, 0.8], seed=1)
    assert pb.getNumBodies(physicsClientId=backend.client) == n
    assert np.allclose(backend.object_pose().translation, X.translation, atol=1e-9)
    assert backend.time() == 0.0


def test_rearrange_moves_the_fixtures_and_replaces_the_object():
    """Another scene of the same fixtures, moved, with another object: the same world's wall and
    obstacle bodies stand where it has them, the object is the new one; other fixtures, or a
    perturbed world, are refused."""
    from extretarget.backends.perturb import Perturbation

    moved = _scene(wall={"x": 0.70, "yaw_deg": 5.0, "friction": 0.3},
                   obstacles=[{"size": [0.1, 0.1, 0.1], "xy": [0.35, 0.42]}]).with_object("cereal")
    with SimBackend(_scene()) as b:
        n = pb.getNumBodies(physicsClientId=b.client)
        b.rearrange(moved)
        b.reset(X_WO=moved.initial_pose.X)
        assert pb.getNumBodies(physicsClientId=b.client) == n
        for body, spec in zip(b.fixtures, [moved.wall, *moved.obstacles]):
            p, q = pb.getBasePositionAndOrientation(body, physicsClientId=b.client)
            assert np.allclose(p, spec.X_WB.translation, atol=1e-9)
            assert np.allclose(pin.Quaternion(q[3], *q[:3]).matrix(), spec.X_WB.rotation, atol=1e-9)
        assert b.world.spec is moved.object and b.scene is moved
        with pytest.raises(ValueError, match="fixtures"):
            b.rearrange(_scene(obstacles=[]))
    with SimBackend(_scene(), perturb=Perturbation.parse("friction=0.8")) as b:
        with pytest.raises(ValueError, match="perturbed"):
            b.rearrange(moved)


def test_perception_noise_is_seeded_and_latency_delays():
    sc = _scene()
    poses = []
    for _ in range(2):
        with SimBackend(sc, seed=3, pose_noise=(0.005, 2.0)) as b:
            poses.append(b.observe_object().translation.copy())
    assert np.allclose(poses[0], poses[1])
    assert 1e-4 < np.linalg.norm(poses[0] - sc.initial_pose.X.translation) < 0.05
    with SimBackend(sc, seed=0, latency=0.2, perception_hz=1000.0) as b:
        X_true0 = b.object_pose()
        b.set_object_pose(pin.SE3(np.eye(3), np.array([0.55, 0.0, 0.03])))
        b.step()
        assert np.allclose(b.observe_object().translation, X_true0.translation, atol=1e-6)
        for _ in range(15):
            b.step()
        assert b.observe_object().translation[0] > 0.54


def test_render_png_and_gif(tmp_path, backend):
    import imageio.v2 as imageio

    from extretarget.render import Recorder, render_png

    backend.reset(seed=0)
    png = render_png(backend, tmp_path / "still.png", width=160, height=120)
    img = imageio.imread(png)
    assert img.shape == (120, 160, 3) and img.std() > 5      # a picture, not a blank frame
    rec = Recorder(backend, fps=20, width=80, height=60)
    backend.command_joint(np.array(backend.scene.robot.home_q) + 0.3)   # something to watch
    for _ in range(12):
        backend.step()
    backend.observers.remove(rec)
    gif = rec.save(tmp_path / "run.gif")
    assert len(rec.frames) >= 3 and len(imageio.mimread(gif)) >= 2
