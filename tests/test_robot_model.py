"""Robot model choice (issue 16, item 2): the FR3 from its description, checked against independent
loaders (MuJoCo on franky-sim's MJCF, the URDF's XML read here), the Franka Hand shared with the
Panda, plans for the FR3 within its limits, and one clear line where the FR3 cannot be had."""

import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from extretarget.formats import load_demo, load_plan, load_scene
from extretarget.formats.models import HOME_Q
from extretarget.evaluate.retarget import PyBulletChecker, check_plan
from extretarget.retarget.plan import build_plan
from extretarget.retarget.robot_ik import RobotIK
from extretarget.hardware import PLAN_JOINT_MARGIN
from extretarget.robot import (operating_limits, FINGERTIP_Z_F, TCP_Z_H, RobotModelUnavailable,
                               description, pin_q, robot_model)

ROOT = Path(__file__).resolve().parents[1]
franky_sim = pytest.importorskip("franky_sim", reason="the FR3 description needs the [franka] extra")


@pytest.fixture(scope="module")
def fr3():
    return robot_model("fr3")


#: Link frames compared with MuJoCo's bodies: link1..7, hand, both fingers (names without the prefix).
LINKS = [f"link{i}" for i in range(1, 8)] + ["hand", "leftfinger", "rightfinger"]


def test_models_cached_per_name_with_the_same_frames(fr3):
    assert robot_model("fr3") is fr3 and robot_model("panda") is not fr3
    assert fr3.name == "fr3" and fr3.tcp_frame == "fr3_grasptarget"
    assert robot_model("panda").tcp_frame == "panda_grasptarget"
    with pytest.raises(ValueError, match="unknown robot model 'ur5'"):
        description("ur5")


def test_fr3_forward_kinematics_matches_mujoco_on_the_mjcf(fr3):
    """franky-sim's fr3.xml (MuJoCo Menagerie's FR3 + the Franka Hand) read by MuJoCo, an
    independent loader of an independently written description, at random configurations."""
    mujoco = pytest.importorskip("mujoco")
    assets = Path(franky_sim.__file__).parent / "assets"
    root = ET.parse(assets / "fr3.xml").getroot()
    root.find("compiler").set("meshdir", str(assets / "meshes"))
    m = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    d = mujoco.MjData(m)
    joints = [f"fr3_joint{i}" for i in range(1, 8)] + ["finger_joint1", "finger_joint2"]
    bodies = [f"fr3_link{i}" for i in range(1, 8)] + ["hand", "left_finger", "right_finger"]
    data = fr3.model.createData()
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = pin_q(rng.uniform(fr3.lower, fr3.upper))
        for name, v in zip(joints, q):
            d.qpos[m.joint(name).qposadr[0]] = v
        mujoco.mj_kinematics(m, d)
        pin.framesForwardKinematics(fr3.model, data, q)
        for body, link in zip(bodies, LINKS):
            X = data.oMf[fr3.model.getFrameId(fr3.prefix + link)]
            np.testing.assert_allclose(d.body(body).xpos, X.translation, atol=1e-6, err_msg=body)
            np.testing.assert_allclose(d.body(body).xmat.reshape(3, 3), X.rotation, atol=1e-6, err_msg=body)
        # the TCP: TCP_Z_H along the hand z of MuJoCo's hand body
        R_H = d.body("hand").xmat.reshape(3, 3)
        np.testing.assert_allclose(d.body("hand").xpos + R_H[:, 2] * TCP_Z_H,
                                   data.oMf[fr3.tcp].translation, atol=1e-6)


def test_fr3_shares_the_pandas_kinematics(fr3):
    """Same link frames at the same q (what lets the plan picture draw an FR3 plan on PyBullet's
    Panda); the arms differ in joint limits and link meshes."""
    panda = robot_model("panda")
    dp, df = panda.model.createData(), fr3.model.createData()
    rng = np.random.default_rng(1)
    for _ in range(5):
        q = pin_q(rng.uniform(fr3.lower, fr3.upper))
        pin.framesForwardKinematics(panda.model, dp, q)
        pin.framesForwardKinematics(fr3.model, df, q)
        for link in LINKS + ["link8", "grasptarget", "leftfinger_pad", "rightfinger_pad"]:
            np.testing.assert_allclose(df.oMf[fr3.model.getFrameId("fr3_" + link)].translation,
                                       dp.oMf[panda.model.getFrameId("panda_" + link)].translation,
                                       atol=1e-9, err_msg=link)


def test_fr3_joint_limits_are_the_descriptions(fr3):
    """The limits read from the URDF's XML here, not through pinocchio."""
    root = ET.parse(description("fr3")[0]).getroot()
    lim = {j.get("name"): j.find("limit") for j in root.iter("joint") if j.find("limit") is not None}
    lower = [float(lim[f"fr3_joint{i}"].get("lower")) for i in range(1, 8)]
    upper = [float(lim[f"fr3_joint{i}"].get("upper")) for i in range(1, 8)]
    np.testing.assert_array_equal(fr3.lower[:7], lower)
    np.testing.assert_array_equal(fr3.upper[:7], upper)
    assert float(lim["fr3_finger_joint1"].get("upper")) * 2 == fr3.upper[7]
    # they differ from the Panda's (the FR3 is not a renamed Panda), and the default home fits both
    assert not np.allclose(fr3.lower, robot_model("panda").lower)
    for r in (fr3, robot_model("panda")):
        assert np.all(r.lower[:7] <= HOME_Q) and np.all(np.asarray(HOME_Q) <= r.upper[:7])


def test_collision_geometry_is_one_convex_hull_per_link(fr3):
    assert all(type(go.geometry).__name__ == "Convex" for go in fr3.geom.geometryObjects)
    for link in [f"link{i}" for i in range(8)] + ["hand", "leftfinger", "rightfinger"]:
        assert len(fr3.link_geoms(link)) == 1, link
    assert fr3.link_geoms("leftfinger") == [fr3.left_finger_geom]
    # the finger hull holds every corner of the description's four finger boxes (read from the
    # URDF's XML here), and no point beyond them: its extent is theirs
    root = ET.parse(description("fr3")[0]).getroot()
    link = next(ln for ln in root.iter("link") if ln.get("name") == "fr3_leftfinger")
    corners = []
    for c in link.iter("collision"):
        xyz = [float(v) for v in c.find("origin").get("xyz").split()]
        rpy = [float(v) for v in c.find("origin").get("rpy").split()]
        size = np.array([float(v) for v in c.find("geometry/box").get("size").split()])
        X = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
        corners.extend(X.act(0.5 * size * np.array([sx, sy, sz])) for sx in (-1, 1) for sy in (-1, 1)
                       for sz in (-1, 1))
    corners = np.array(corners)
    hull = fr3.geom.geometryObjects[fr3.left_finger_geom]
    for u in np.vstack([np.eye(3), -np.eye(3), np.ones((1, 3)) / np.sqrt(3)]):
        assert _support(hull, hull.placement, u) == pytest.approx(np.max(corners @ u), abs=1e-9)


def _support(go, X_HG: pin.SE3, u: np.ndarray) -> float:
    """max over the convex geometry of u · p, in its parent frame."""
    pts = np.asarray(go.geometry.points())
    return float(np.max((pts @ X_HG.rotation.T + X_HG.translation) @ u))


def test_the_franka_hand_is_the_same_on_both_models(fr3):
    """Numerically: hand hull, finger joints, pads, TCP and flange offset of the FR3 equal the
    Panda's; the FR3's finger boxes agree with the Panda finger mesh where contacts use them."""
    panda = robot_model("panda")
    frames = {}
    for r in (panda, fr3):
        data = r.model.createData()
        pin.framesForwardKinematics(r.model, data, pin_q(np.r_[HOME_Q, 0.06]))
        X_WH = data.oMf[r.hand]
        frames[r.name] = {k: X_WH.actInv(data.oMf[f]) for k, f in
                          (("tcp", r.tcp), ("left_pad", r.left_pad), ("right_pad", r.right_pad),
                           ("flange", r.flange))}
    for k in ("tcp", "flange"):
        np.testing.assert_allclose(frames["fr3"][k].homogeneous, frames["panda"][k].homogeneous,
                                   atol=1e-9, err_msg=k)
    # pads are points (the FR3's right finger frame is turned half a turn about z, the Panda's not)
    for k in ("left_pad", "right_pad"):
        np.testing.assert_allclose(frames["fr3"][k].translation, frames["panda"][k].translation,
                                   atol=1e-9, err_msg=k)
    np.testing.assert_allclose(fr3.X_PT.homogeneous, panda.X_PT.homogeneous, atol=1e-12)
    np.testing.assert_allclose(fr3.X_FT.homogeneous, panda.X_FT.homogeneous, atol=1e-9)
    # hand collision hull: the same support in 26 directions (to 0.01 mm)
    dirs = np.array([[a, b, c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)
                     if (a, b, c) != (0, 0, 0)], dtype=float)
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    (hp,), (hf,) = panda.link_geoms("hand"), fr3.link_geoms("hand")
    for u in dirs:
        assert _support(fr3.geom.geometryObjects[hf], fr3.geom.geometryObjects[hf].placement, u) == \
            pytest.approx(_support(panda.geom.geometryObjects[hp], panda.geom.geometryObjects[hp].placement, u),
                          abs=1e-5)
    # fingertip (lowest point along the finger z) within 1 mm of the Panda hull's, the pad face
    # (the inner face, finger y = 0) within 0.1 mm, the finger's reach along x and y within 1 mm
    f_p, f_f = (r.geom.geometryObjects[r.left_finger_geom] for r in (panda, fr3))
    assert _support(f_f, f_f.placement, np.array([0.0, 0.0, 1.0])) == pytest.approx(FINGERTIP_Z_F, abs=1e-3)
    assert _support(f_f, f_f.placement, np.array([0.0, -1.0, 0.0])) == pytest.approx(0.0, abs=1e-4)
    for u in (np.array([1.0, 0, 0]), np.array([0, 1.0, 0])):
        assert _support(f_f, f_f.placement, u) == pytest.approx(_support(f_p, f_p.placement, u), abs=1e-3)


def _fr3_scene(name="grasping_test"):
    return load_scene(ROOT / "scenes" / f"{name}.yaml").with_robot_model("fr3")


def test_push_pivot_grasp_plan_solves_for_the_fr3_within_its_limits(fr3):
    demo = load_demo(ROOT / "demos" / "grasping.yaml")
    panda_plan = build_plan(demo, load_scene(ROOT / "scenes" / "grasping_test.yaml"))
    plan = build_plan(demo, _fr3_scene())
    assert plan.robot_model == "fr3" and panda_plan.robot_model == "panda"
    assert [s.contacts.robot_object for s in plan.steps] == ["none", "antipodal", "grasp"]
    # independently of coal and the solver: PyBullet's collision detection on the FR3 URDF
    checker = PyBulletChecker("fr3")
    checker.set_scene(_fr3_scene())
    assert check_plan(plan, _fr3_scene(), checker) == []
    for st, st_p in zip(plan.steps, panda_plan.steps):
        assert set(st.residuals) == set(st_p.residuals)
        assert max(st.residuals.values(), default=0.0) <= 1.0       # mm / deg, as the Panda's
        if st.robot_q is not None:
            q = np.asarray(st.robot_q)
            assert np.all(q >= fr3.lower) and np.all(q <= fr3.upper)


def test_retarget_q_keeps_each_models_own_limits(fr3):
    """Close to the base a `top` solution bends joint 4 far (the Panda's reached -3.14 rad before
    the operating margin, past the FR3's -3.077): each model's solve stays inside its own operating
    range; a configuration outside only the FR3's joint-6 range is flagged by the FR3's check alone."""
    from test_robot import make_scene
    base = make_scene(wall_x=1.2)
    ik = {m: RobotIK(base.with_robot_model(m)) for m in ("panda", "fr3")}
    assert ik["fr3"].world.robot is fr3
    for x in (0.20, 0.25):
        X = pin.SE3(np.eye(3), np.array([x, 0.0, 0.03]))
        for m in ("panda", "fr3"):
            r = ik[m].solve("top", X, seed=0)
            lo, hi = operating_limits(m)
            assert r.success
            assert np.all(r.q >= lo - 1e-9) and np.all(r.q <= hi + 1e-9)
            assert r.residuals["joint_limits_deg"] == 0.0 and max(r.residuals.values()) <= 1.0
    q_bad = np.r_[HOME_Q, 0.04]
    q_bad[5] = 0.2                     # inside the Panda's joint 6 (>= -0.0873), below the FR3's 0.4398
    X = pin.SE3(np.eye(3), np.array([0.45, 0.0, 0.03]))
    assert ik["fr3"].check("top", q_bad, X)["joint_limits_deg"] == pytest.approx(
        np.degrees(0.4398 + PLAN_JOINT_MARGIN - 0.2))
    assert ik["panda"].check("top", q_bad, X)["joint_limits_deg"] == 0.0


def test_world_pairs_are_the_pandas_for_the_fr3(fr3):
    w = _fr3_scene().robot_world()
    names = " ".join(w.pair_names)
    assert "fr3_leftfinger_0-object" in names and "fr3_rightfinger_0-wall" in names
    assert len(w.pair_names) == len(load_scene(ROOT / "scenes" / "grasping_test.yaml").robot_world().pair_names)
    assert "fr3_hand_0-fr3_link0_0" in names or "fr3_link0_0-fr3_hand_0" in names


def _fr3_scene_file(tmp_path) -> Path:
    """scenes/grasping_test.yaml with `robot: {model: fr3}` (the shipped file has no robot section)."""
    text = (ROOT / "scenes" / "grasping_test.yaml").read_text()
    assert "robot:" not in text
    p = tmp_path / "grasping_test_fr3.yaml"
    p.write_text(text.rstrip() + "\nrobot:\n  model: fr3\n")
    return p


def test_scene_robot_model_field_and_plan_field(tmp_path):
    assert load_scene(_fr3_scene_file(tmp_path)).robot.model == "fr3"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nrobot:\n  model: ur5\nobject: cracker\n"
                   "initial_pose: {xyz: [0.45, 0, 0.03], quat_xyzw: [0, 0, 0, 1]}\n")
    with pytest.raises(Exception, match=r"bad.yaml:3.*robot.model"):
        load_scene(bad)
    with pytest.raises(ValueError, match="unknown robot model 'ur5'"):
        _fr3_scene().with_robot_model("ur5")
    # an old plan (no robot_model) loads as the Panda's
    old = tmp_path / "old_plan.yaml"
    old.write_text(textwrap.dedent("""\
        demo: d
        scene: s
        steps:
          - primitive: push
            start: {xyz: [0.4, 0, 0.03], quat_xyzw: [0, 0, 0, 1]}
            goal: {xyz: [0.5, 0, 0.03], quat_xyzw: [0, 0, 0, 1]}
        """))
    assert load_plan(old).robot_model == "panda"


def test_sim_backend_refuses_an_fr3_scene_in_one_line():
    from extretarget.backends.sim import SimBackend
    with pytest.raises(ValueError, match="simulates the Panda only.*'fr3'"):
        SimBackend(_fr3_scene())


def test_fr3_without_franky_sim_fails_with_one_line(tmp_path):
    """Planning for the FR3 with franky-sim not importable: exit 2, one line naming the extra."""
    scene = _fr3_scene_file(tmp_path)
    code = textwrap.dedent(f"""\
        import sys
        sys.modules["franky_sim"] = None          # as if the [franka] extra were not installed
        sys.argv = ["extretarget", "retarget", {str(ROOT / 'demos' / 'grasping.yaml')!r}, {str(scene)!r},
                    "-o", {str(tmp_path / 'plan.yaml')!r}]
        from extretarget.cli import app
        app()
        """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    lines = [ln for ln in out.stderr.splitlines() if ln.strip() and "pybullet build time" not in ln]
    assert len(lines) == 1 and "franky-sim" in lines[0] and ".[franka]" in lines[0], out.stderr
    assert "Traceback" not in out.stderr and not (tmp_path / "plan.yaml").exists()
    with pytest.raises(RobotModelUnavailable):
        import builtins
        real = builtins.__import__

        def no_franky(name, *a, **kw):
            if name == "franky_sim":
                raise ImportError(name)
            return real(name, *a, **kw)
        builtins.__import__ = no_franky
        try:
            description("fr3")
        finally:
            builtins.__import__ = real


def test_execute_refuses_a_plan_made_for_another_arm(tmp_path):
    from extretarget.execute import run_trial
    from extretarget.formats import dump_yaml, to_yaml_dict
    plan = build_plan(load_demo(ROOT / "demos" / "grasping.yaml"), _fr3_scene())
    path = tmp_path / "plan_fr3.yaml"
    dump_yaml(to_yaml_dict(plan), path)
    assert load_plan(path).robot_model == "fr3"
    with pytest.raises(ValueError, match="made for the fr3, the scene's robot is the panda"):
        run_trial(ROOT / "demos" / "grasping.yaml", ROOT / "scenes" / "grasping_test.yaml", plan=path)


def test_execute_on_the_sim_backend_with_an_fr3_scene_exits_2_in_one_line(tmp_path):
    out = tmp_path / "trial.json"
    r = subprocess.run([sys.executable, "-m", "extretarget.cli", "execute", "demos/grasping.yaml",
                        str(_fr3_scene_file(tmp_path)), "--backend", "sim", "-o", str(out)],
                       cwd=ROOT, capture_output=True, text=True, timeout=300)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.returncode == 2, r.stderr
    assert len(lines) == 1 and "simulates the Panda only" in lines[0], r.stderr
    assert "Traceback" not in r.stderr and not out.exists()
