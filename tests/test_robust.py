"""The primitives under model error (issue 17 scope 5): the true box is not the catalogue's, the
frictions and the mass are off. Each case failed before its fix (noted per test)."""

import numpy as np

from extretarget import geometry
from extretarget.robot import arm_kinematics
from extretarget.backends.perturb import Perturbation
from extretarget.backends.sim import SimBackend
from extretarget.evaluate import primitives as ev
from extretarget.primitives.base import (TOUCH_FORCE, Task, ik_posture, move_robot_to, observe_mean,
                                         pre_contact)
from extretarget.execute import Executor
from extretarget.primitives.pull import PullPolicy
from extretarget.retarget.robot_ik import RobotIK


def _relocate(b, scene, requirement, seed):
    ik, ex = RobotIK(scene), Executor(b)
    X = ex.drive(observe_mean(ex.io))
    r = ik.solve(requirement, X, seed=seed)
    assert r.success
    return r.q, ex.drive(move_robot_to(ex.io, r.q, q_pre=pre_contact(ik, r.q, X, seed=seed),
                                       home_q=scene.robot.home_q, scene=scene))


def test_move_robot_to_a_grasp_around_a_box_5mm_wider_than_planned():
    # Before: the open hand came down on the top face of the true (wider) box and reported
    # "contact not reached (30.1 mm off)".
    sc = ev.grasp_scenario("flapjack", np.random.default_rng(0))
    with SimBackend(sc.scene, perturb=Perturbation.parse("size=0.005")) as b:
        q, missed = _relocate(b, sc.scene, "grasp", 0)
        assert missed is None
        top = float(geometry.transform_points(b.object_pose(), b.true_scene.object.corners_O)[:, 2].max())
        z = b.robot_state().X_WE.translation[2]
        assert abs(z - arm_kinematics("panda").tcp_pose(q[:7]).translation[2]) < 0.004        # at grasp depth,
        assert z < top - 0.01                                           # around the object


def test_move_robot_to_ends_on_a_top_contact_that_is_higher_than_planned():
    # The true box 2 cm taller than the catalogue's: the closed fingers meet its top 1 cm above
    # retarget_q's contact pose (before: "contact not reached (5.9 mm off)" while pressing on it).
    sc = ev.pull_scenario("wafer", np.random.default_rng(0))
    with SimBackend(sc.scene, perturb=Perturbation.parse("size=0:0:0.02")) as b:
        q, missed = _relocate(b, sc.scene, "top", 0)
        assert missed is None
        assert b.contact_force("object") > TOUCH_FORCE
        assert b.robot_state().X_WE.translation[2] > arm_kinematics("panda").tcp_pose(q[:7]).translation[2] + 0.005


def test_pull_keeps_its_contact_on_a_heavier_box_with_slippery_fingers():
    # Mass x1.3, ground friction x1.3, finger friction x0.7: the fixed 15 mm (22 N) press is too
    # little, the box stayed put and the fingers slid off its top ("pull: lost the top contact
    # while dragging"); pressing deeper each time the hand slides over the top face holds it.
    sc = ev.pull_scenario("cereal", np.random.default_rng(1))
    pert = Perturbation.parse("friction_fingers=0.7,friction_ground=1.3,mass=1.3")
    with SimBackend(sc.scene, seed=1, perturb=pert) as b:
        ik, ex = RobotIK(sc.scene), Executor(b)
        q = ev.relocate(ex, ik, sc.scene, "top", 1)
        out = ex.run(PullPolicy(), Task(goal=sc.goal, scene=sc.scene, robot_q=q, time_limit=sc.time_limit,
                                        posture_at=ik_posture(ik, 1)))
        assert out.succeeded, out.reason
        assert sc.goal.contains(b.object_pose())


def _standing_pull(obj: str, heading_O: int):
    """A box standing on its small face (its long axis up), to be pulled 15 cm along one of its
    horizontal axes (object-frame axis `heading_O`)."""
    import pinocchio as pin

    from extretarget.formats import GoalBall, Pose, catalogue_entry

    spec = catalogue_entry(obj)
    R = pin.utils.rotate("x", np.pi / 2)                    # object y up
    X = pin.SE3(R, np.array([0.5, 0.05, geometry.rest_height(R, spec.corners_O)]))
    p = X.translation - 0.15 * R[:, heading_O]
    goal = GoalBall(**Pose.from_se3(pin.SE3(R, p)).model_dump())
    return ev._scene("standing-pull", obj, X, None), goal


def test_pull_of_a_tall_box_that_tips_presses_again_nearer_its_trailing_edge():
    # The cracker standing 21 cm tall, dragged along its 15.8 cm axis with ground friction x1.3 and
    # finger friction x0.75:
    # pressed at the top-face centre it tipped over its leading bottom edge until the fingers lost
    # the top ("pull: lost the top contact while dragging").
    scene, goal = _standing_pull("cracker", 0)
    with SimBackend(scene, seed=0, perturb=Perturbation.parse("friction_ground=1.3,friction_fingers=0.75")) as b:
        ik, ex = RobotIK(scene), Executor(b)
        q = ev.relocate(ex, ik, scene, "top", 0)
        out = ex.run(PullPolicy(), Task(goal=goal, scene=scene, robot_q=q, time_limit=20.0,
                                        posture_at=ik_posture(ik, 0)))
        assert out.succeeded, out.reason
        assert goal.contains(b.object_pose())


def test_storage_pull_slides_along_a_wall_that_stands_nearer_than_believed():
    # A tuning-split trial of the storage family under the realistic model error: the true wall
    # 7.8 mm nearer and turned 1 deg. Before: the drag, still aimed into the wall, pressed the box
    # on it, wall friction held it 1.5 cm short along the wall at 53 N ("pull ended 2.6 cm, 2 deg
    # from G_i"); the pull now slides it along the wall once it stops moving toward it.
    from pathlib import Path

    from extretarget.execute import run_trial

    root = Path(__file__).resolve().parents[1]
    perturb = {"friction": {"ground": 1.0358650340262199, "wall": 1.0665630400326536,
                            "obstacles": 1.2838380220914622, "fingers": 0.979016085674113},
               "mass": 0.7343672703849308, "noise": [0.005, 2.0], "latency": 0.05, "drop": 0.0,
               "size": [-0.00024278934774264477, 0.0025355383907497055, -0.00034042642023559416],
               "wall": [-0.00779855692716872, 1.0220877734971503]}
    variant = {"wall": [0.01656375967559878, 1.275137214332247],
               "obstacles": [[0.0032314258612203845, -0.002779243286215689]],
               "start": [-0.013835520920153853, 0.004148522768178758, -8.625381070395788], "goal_with": "wall"}
    r = run_trial(root / "demos" / "storage.yaml", root / "scenes" / "storage_test.yaml", object="cracker",
                  seed=1055031803, pose_noise=(0.005, 2.0), perturb=perturb, variant=variant)
    assert r.success, r.failure_reason
    assert r.steps[-1].primitive == "pull" and r.steps[-1].final_pos_err < 0.02


def test_pull_never_targets_the_tcp_below_the_ground():
    # A press is a target below the contact height; robot-sim refused one at z = 0 (the robot's
    # workspace fence ends at the ground) when a flung box was dragged.
    sc = ev.pull_scenario("wafer", np.random.default_rng(0))
    with SimBackend(sc.scene) as b:
        zs = []
        command = b.command_cartesian
        b.command_cartesian = lambda X, **kw: (zs.append(float(X.translation[2])), command(X, **kw))[1]
        X = b.robot_state().X_WE
        down = type(X)(X.rotation, np.append(X.translation[:2] + 0.3, -0.05))   # away from the box
        ctl, ex = PullPolicy(), Executor(b)
        assert ex.drive(ctl._press_down(ex.io, Task(goal=sc.goal, scene=sc.scene), down, np.full(6, 1500.0))) is None
        assert zs and min(zs) >= ctl.min_target_z - 1e-12
