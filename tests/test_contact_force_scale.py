"""The sim backend's contact forces are in N whatever its physics substeps: the collision criterion
(20 N) and the primitives' touch thresholds read the same scale as a Franka's wrench estimate."""

import pybullet as pb
import pytest

from extretarget.backends.world import build_world
from extretarget.formats import load_scene

from conftest import SCENES


@pytest.mark.parametrize("substeps", [1, 4])
def test_a_resting_object_presses_on_the_ground_with_its_weight(substeps):
    scene = load_scene(SCENES / "grasping_test.yaml")
    client = pb.connect(pb.DIRECT)
    try:
        world = build_world(client, scene, dt=1.0 / 240.0 / substeps * 4, substeps=substeps)
        for _ in range(240):
            pb.stepSimulation(physicsClientId=client)
        normal = sum(cp[9] for cp in pb.getContactPoints(world.object, world.ground, physicsClientId=client))
        weight = pb.getDynamicsInfo(world.object, -1, physicsClientId=client)[0] * 9.81
        assert normal * world.force_scale == pytest.approx(weight, rel=0.02)
    finally:
        pb.disconnect(client)
