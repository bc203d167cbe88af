"""The contact monitor reads only the robot's and the object's contacts; its per-pair records and its
collision criterion must be those of the full contact list (every point of every pair, summed per
pair per tick), whichever body PyBullet lists first in a pair."""

import numpy as np
import pinocchio as pin
import pybullet as pb
import pytest

from extretarget.backends.contact_monitor import COLLISION_FORCE, RobotCollision
from extretarget.backends.sim import SimBackend
from extretarget.formats import Scene


def _scene() -> Scene:
    # the object starts pressed into the obstacle's side (it is pushed out: object-obstacle
    # contact), the wall within reach of the pressing hand
    return Scene.model_validate(dict(
        name="t", wall={"x": 0.62}, obstacles=[{"size": [0.1, 0.1, 0.1], "xy": [0.45, 0.2]}],
        object="cracker", initial_pose={"xyz": [0.45, 0.095, 0.03], "rpy_deg": [0, 0, 0]}))


def _reference(backend) -> dict:
    """Per-pair summed normal force (N) of this tick, from every contact point of the world."""
    env = backend.contacts.env
    forces: dict = {}
    for cp in pb.getContactPoints(physicsClientId=backend.client):
        a, b, la, lb, f = cp[1], cp[2], cp[3], cp[4], cp[9] * backend.world.force_scale
        if f <= 0.0:
            continue
        if b in (backend.robot, backend.object):
            a, b, la = b, a, lb
        if a == backend.robot and b in env:
            key = ("r", la, b)
        elif a == backend.object and b in backend.contacts.obstacles:
            key = ("o", b)
        else:
            continue
        forces[key] = forces.get(key, 0.0) + f
    return forces


def _press(backend, dz: float) -> None:
    """Push the hand dz below its pose, straight down, turned toward the wall (links on the ground)."""
    X = backend.robot_state().X_WE
    backend.command_cartesian(pin.SE3(X.rotation, X.translation + np.array([0.15, 0.0, dz])),
                              stiffness=np.array([3000.0] * 3 + [100.0] * 3))


def test_records_match_the_full_contact_list():
    with SimBackend(_scene(), collision_force=None) as b:
        peaks: dict = {}
        times: dict = {}
        _press(b, -0.6)
        for _ in range(240):
            b.step()
            for k, f in _reference(b).items():
                peaks[k] = max(peaks.get(k, 0.0), f)
                times[k] = times.get(k, 0.0) + b.control_dt
        robot = {("r", link, body): s for (link, body), s in b.contacts.robot_env.items()}
        obj = {("o", body): s for body, s in b.contacts.object_obstacle.items()}
        got = robot | obj
        assert any(k[0] == "r" for k in peaks) and any(k[0] == "o" for k in peaks)   # both kinds happened
        assert set(got) == set(peaks)
        for k, s in got.items():
            assert s.peak_force == peaks[k]          # the same points, summed in the same order
            assert s.time == pytest.approx(times[k])


def test_collision_raised_on_the_first_tick_over_the_limit():
    with SimBackend(_scene(), collision_force=COLLISION_FORCE) as b:
        _press(b, -0.6)
        for tick in range(240):
            try:
                b.step()
            except RobotCollision as e:
                over = [f for k, f in _reference(b).items() if k[0] == "r" and f > COLLISION_FORCE]
                assert over and e.force in over
                break
            assert all(f <= COLLISION_FORCE for k, f in _reference(b).items() if k[0] == "r")
        else:
            pytest.fail("the hand pressed into the ground never exceeded the collision force")
