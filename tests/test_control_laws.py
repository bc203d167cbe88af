"""The torque laws' fast paths (matrices written in place, terms skipped when unused, live TCP views,
LAPACK directly) compute the laws as documented in backends/control.py, written out plainly here."""

import numpy as np
import pinocchio as pin
import pytest

from extretarget.backends.control import (ARM_DOF, ArmDynamics, CartesianImpedance, JointImpedance,
                                          damping_scale)
from extretarget.primitives.base import hand_down, nearest_hand_yaw


def _dyn(seed: int) -> tuple[ArmDynamics, np.ndarray, np.ndarray]:
    dyn = ArmDynamics(dt=1.0 / 60.0)
    rng = np.random.default_rng(seed)
    q9 = pin.randomConfiguration(dyn.model)
    dq9 = rng.normal(0.0, 0.5, 9)
    dyn.update(q9, dq9)
    dyn.update_inertia(q9)
    return dyn, q9, dq9


@pytest.mark.parametrize("seed", range(5))
def test_dynamics_terms(seed):
    dyn, q9, dq9 = _dyn(seed)
    model, data = dyn.model, dyn.model.createData()
    M = pin.crba(model, data, q9)[:ARM_DOF, :ARM_DOF]
    assert np.array_equal(dyn.M, dyn.M.T)                    # whole, not one triangle
    np.testing.assert_allclose(dyn.M, np.triu(M) + np.triu(M, 1).T, atol=1e-12)
    pin.computeJointJacobians(model, data, q9)
    pin.framesForwardKinematics(model, data, q9)
    J = pin.getFrameJacobian(model, data, dyn.tcp, pin.LOCAL_WORLD_ALIGNED)[:, :ARM_DOF]
    np.testing.assert_allclose(dyn.J, J, atol=1e-12)
    X = data.oMf[dyn.tcp]
    np.testing.assert_allclose(dyn.p_WE, X.translation, atol=1e-12)      # the live views
    np.testing.assert_allclose(dyn.R_WE, X.rotation, atol=1e-12)
    np.testing.assert_allclose(dyn.nle, pin.rnea(model, data, q9, dq9, np.zeros(9))[:ARM_DOF], atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("posture", [False, True])
def test_cartesian_impedance_is_the_documented_law(seed, posture):
    dyn, q9, dq9 = _dyn(seed)
    rng = np.random.default_rng(100 + seed)
    X_t = pin.SE3(pin.exp3(rng.normal(0.0, 0.2, 3)) @ dyn.R_WE, dyn.p_WE + rng.normal(0.0, 0.02, 3))
    q_null = q9[:ARM_DOF] + rng.normal(0.0, 0.1, ARM_DOF) if posture else None
    law = CartesianImpedance(X_t, q_null=q_null)
    q, dq = q9[:ARM_DOF], dq9[:ARM_DOF]
    for _ in range(2):                       # a prepare that checks the damping, one that reuses it
        law.prepare(dyn)
        tau = law.torque(dyn, q, dq)
    # written out: D = 2 sqrt(K Λ_ii), N^T = I - J^T Λ J M^-1, B = J^T D J + N^T D_null,
    # tau = J^T K e - s B dq - N^T K_null (q - q_null) + nle (s: damping_scale of B)
    M, J = dyn.M, dyn.J
    Minv = np.linalg.inv(M)
    Lam = np.linalg.inv(J @ Minv @ J.T)
    K = law.stiffness
    D = np.diag(2.0 * np.sqrt(K * np.maximum(np.diag(Lam), 1e-3)))
    Nt = np.eye(ARM_DOF) - J.T @ Lam @ J @ Minv
    B = J.T @ D @ J + Nt @ np.diag(2.0 * np.sqrt(law.null_stiffness * np.diag(M)))
    s = min(1.0, 0.8 / (np.max(np.abs(np.linalg.eigvals(Minv @ B))) * dyn.dt))
    assert law._scale == pytest.approx(s, rel=1e-9)
    e = np.concatenate([X_t.translation - dyn.p_WE, pin.log3(X_t.rotation @ dyn.R_WE.T)])
    want = J.T @ (K * e) + dyn.nle
    if posture:
        want -= s * B @ dq + law.null_stiffness * Nt @ (q - q_null)
    else:
        want -= s * (J.T @ D @ J) @ dq
    np.testing.assert_allclose(tau, want, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_joint_impedance_is_the_documented_law(seed):
    dyn, q9, dq9 = _dyn(seed)
    q_t = q9[:ARM_DOF] + 0.1
    law = JointImpedance(q_t)
    law.prepare(dyn)
    tau = law.torque(dyn, q9[:ARM_DOF], dq9[:ARM_DOF])
    d = 2.0 * np.sqrt(law.stiffness * np.diag(dyn.M))
    s = damping_scale(dyn, np.diag(d))
    assert 0.0 < s <= 1.0
    np.testing.assert_allclose(tau, law.stiffness * (q_t - q9[:ARM_DOF]) - s * d * dq9[:ARM_DOF] + dyn.nle,
                               rtol=1e-12, atol=1e-12)


def test_nearest_hand_yaw_picks_the_smaller_rotation():
    rng = np.random.default_rng(0)
    for k in range(2000):
        a, b = rng.uniform(-np.pi, np.pi, 2)
        R_t = hand_down([np.cos(a), np.sin(a)])
        R_now = pin.exp3(rng.normal(0.0, 0.3 if k % 2 else 2.0, 3)) @ hand_down([np.cos(b), np.sin(b)])
        flipped = R_t @ np.diag([-1.0, -1.0, 1.0])
        angles = [np.linalg.norm(pin.log3(R_now.T @ R)) for R in (R_t, flipped)]
        if abs(angles[0] - angles[1]) < 1e-9:
            continue                         # a tie: either is right
        want = (R_t, flipped)[int(np.argmin(angles))]
        assert np.array_equal(nearest_hand_yaw(R_t, R_now), want)
