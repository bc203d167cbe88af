"""Low-level arm control: joint impedance and Cartesian impedance (operational space) torque laws.

The laws run at the physics rate inside the sim backend (torques recomputed every physics step from
the measured q, dq, as a real robot's 1 kHz loop does), while primitives move the setpoints at the
control rate. Dynamics come from Pinocchio on the very URDF the simulator loads (pybullet_data's
panda.urdf), so gravity/Coriolis compensation is exact for the simulated arm; Pinocchio's RNEA +
CRBA + Jacobian cost ~4 us per call, far less than PyBullet's own calls.

The fingers are position-controlled by the gripper command (force-limited motor), so the arm laws
treat them as a fixed load: only the 7x7 arm block of M and the first 7 Jacobian columns are used.
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
import pybullet_data
from scipy.linalg import lapack

from ..hardware import CARTESIAN_STIFFNESS, JOINT_STIFFNESS, POSTURE_STIFFNESS

ARM_DOF = 7
TCP_FRAME = "panda_grasptarget"
#: Franka joint torque limits (Nm), as in the URDF.
TORQUE_LIMIT = np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])
_EYE7 = np.eye(ARM_DOF)
_EYE6 = np.eye(6)


def panda_urdf() -> str:
    """pybullet_data's Panda + hand (the same file the retargeting robot model uses)."""
    return os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")


@functools.cache
def _panda_model() -> pin.Model:
    """The Panda's Pinocchio model, parsed once per process (the algorithms only read it; each
    `ArmDynamics` has its own data)."""
    return pin.buildModelFromUrdf(panda_urdf())


class ArmDynamics:
    """Pinocchio dynamics of the Panda (9 q: 7 arm + 2 fingers), built once per backend."""

    def __init__(self, dt: float = 1.0 / 240.0) -> None:
        self.dt = dt                # period of the torque updates (the discrete-time law's step)
        self.model = _panda_model()
        self.data = self.model.createData()
        self.tcp = self.model.getFrameId(TCP_FRAME)
        self.q_lo = self.model.lowerPositionLimit[:ARM_DOF].copy()
        self.q_hi = self.model.upperPositionLimit[:ARM_DOF].copy()
        # Live views of the TCP placement in `data` (updated in place by every `update`): the laws
        # read them each torque update without Pinocchio's per-access wrapper objects (~2 us each).
        X = self.data.oMf[self.tcp]
        self.p_WE, self.R_WE = X.translation, X.rotation

    def update(self, q9: np.ndarray, dq9: np.ndarray) -> None:
        """Per torque update: kinematics and velocities, TCP placement and nle (gravity + Coriolis)
        at (q, dq). (Pinocchio's nle does not update the placements oMi, so both passes run.)"""
        model, data = self.model, self.data
        pin.forwardKinematics(model, data, q9, dq9)
        pin.updateFramePlacement(model, data, self.tcp)
        self.nle = pin.nonLinearEffects(model, data, q9, dq9)[:ARM_DOF]

    def tcp_velocity(self) -> np.ndarray:
        """(6,) TCP twist in W at the last `update` (linear, angular: J dq without forming J)."""
        return pin.getFrameVelocity(self.model, self.data, self.tcp, pin.LOCAL_WORLD_ALIGNED).vector

    def update_inertia(self, q9: np.ndarray) -> None:
        """Per control tick (configuration-dependent terms change slowly): M and the TCP Jacobian."""
        # Pinocchio's Python crba returns M whole (its binding mirrors the upper triangle CRBA fills)
        self.M = pin.crba(self.model, self.data, q9)[:ARM_DOF, :ARM_DOF].copy()
        pin.computeJointJacobians(self.model, self.data, q9)
        self.J = pin.getFrameJacobian(self.model, self.data, self.tcp,
                                      pin.LOCAL_WORLD_ALIGNED)[:, :ARM_DOF].copy()

    def tcp_pose(self) -> pin.SE3:
        return self.data.oMf[self.tcp]


class _Law:
    """What the laws share: the configuration-dependent terms (M, J, Λ, the stable damping) are
    refreshed by `prepare` at a lower rate than the torque (the backend calls it every few control
    ticks; they change slowly), the eigenvalue check of the damping every `SCALE_EVERY` prepares."""

    SCALE_EVERY = 4

    def _scale_due(self) -> bool:
        """Whether this prepare re-checks the damping's stability (`damping_scale` into _scale)."""
        n = getattr(self, "_prepares", 0)
        self._prepares = n + 1
        return n % self.SCALE_EVERY == 0

    def restiffen(self) -> None:
        """Stiffness changed: recompute the damping scale at the next prepare."""
        self._prepares = 0


@dataclass
class JointImpedance(_Law):
    """tau = K (q_d - q) - D dq + nle; D critically damped against the arm's own inertia."""

    q_target: np.ndarray
    stiffness: np.ndarray = field(default_factory=JOINT_STIFFNESS.copy)

    def prepare(self, dyn: ArmDynamics) -> None:
        d = 2.0 * np.sqrt(self.stiffness * dyn.M.diagonal())
        if self._scale_due():
            self._scale = damping_scale(dyn, np.diag(d))
        self._damping = d * self._scale

    def torque(self, dyn: ArmDynamics, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        return self.stiffness * (self.q_target - q) - self._damping * dq + dyn.nle


class CartesianImpedance(_Law):
    """Operational-space impedance of the TCP.

    F = K e - D v (e: position error and rotation-vector error in W), D = 2 sqrt(K Λ_ii) (critically
    damped per axis against the operational-space inertia Λ), tau = J^T F + nle plus a posture
    term in the dynamically consistent null space. K is a real stiffness (N/m, Nm/rad): the force a
    primitive presses with is K times the offset it commands, whatever the arm configuration.
    """

    def __init__(self, X_target: pin.SE3, stiffness=None, q_null=None, null_stiffness: float = POSTURE_STIFFNESS):
        self.X_target = X_target
        self.stiffness = CARTESIAN_STIFFNESS.copy() if stiffness is None else np.asarray(stiffness)
        self.q_null = q_null
        self.null_stiffness = null_stiffness

    def prepare(self, dyn: ArmDynamics) -> None:
        J, M = dyn.J, dyn.M
        Jt = J.T
        # M and J M^-1 J^T are SPD: LAPACK's Cholesky solve directly (numpy.linalg's wrappers
        # cost more than the 7x7 solve itself). Products by ndarray.dot: the same BLAS call and
        # result as `@`, at half its dispatch cost on these small matrices (here and in `torque`).
        Minv_Jt = _spd_solve(M, Jt)
        Lam = _spd_solve(J.dot(Minv_Jt), _EYE6)
        damping = 2.0 * np.sqrt(self.stiffness * np.maximum(Lam.diagonal(), 1e-3))
        B_task = Jt.dot(damping[:, None] * J)
        # The null-space terms: for the posture term, and for the stability check (which includes
        # the posture's damping either way); skipped when neither needs them.
        posture, due = self.q_null is not None, self._scale_due()
        if posture or due:
            # Null-space projector N^T = I - J^T Λ J M^-1 keeps the posture term off the task.
            Nt = _EYE7 - Jt.dot(Lam).dot(Minv_Jt.T)
            B = B_task + Nt * (2.0 * np.sqrt(self.null_stiffness * M.diagonal()))
        if due:
            self._scale = damping_scale(dyn, B)
        # Per-step law folded into one matrix: tau = A e - B dq - N (q - q_null) + nle
        # = W [e; dq; q - q_null] + nle, W = [A, -scale B, -N], written in place, and the vector
        # filled in place (one product per torque update).
        W = self._W = np.empty((ARM_DOF, 20 if posture else 13))
        np.multiply(Jt, self.stiffness, out=W[:, :6])
        np.multiply(B if posture else B_task, -self._scale, out=W[:, 6:13])
        if posture:
            np.multiply(Nt, -self.null_stiffness, out=W[:, 13:])
        if len(getattr(self, "_v", ())) != W.shape[1]:
            v = self._v = np.empty(W.shape[1])
            self._v_p, self._v_r, self._v_dq, self._v_q = v[:3], v[3:6], v[6:13], v[13:]

    def torque(self, dyn: ArmDynamics, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        np.subtract(self._p_t, dyn.p_WE, out=self._v_p)
        self._v_r[:] = pin.log3(self._R_t.dot(dyn.R_WE.T))
        self._v_dq[:] = dq
        if self.q_null is not None:
            np.subtract(q, self.q_null, out=self._v_q)
        tau = self._W.dot(self._v)
        tau += dyn.nle
        return tau

    @property
    def X_target(self) -> pin.SE3:
        return pin.SE3(self._R_t, self._p_t)

    @X_target.setter
    def X_target(self, X: pin.SE3) -> None:
        self._p_t, self._R_t = X.translation.copy(), X.rotation.copy()


def _spd_solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A^-1 B for a symmetric positive definite A (LAPACK dposv)."""
    _, x, info = lapack.dposv(A, B)
    if info != 0:
        raise np.linalg.LinAlgError(f"dposv: matrix not positive definite (info {info})")
    return x


def damping_scale(dyn: ArmDynamics, B: np.ndarray, limit: float = 0.8) -> float:
    """Factor (<= 1) keeping a damping matrix B stable under an explicit torque update every dt.

    The velocity error decays by (I - dt M^-1 B) per update; where the arm is light in some
    direction (the wrist) the largest eigenvalue of dt M^-1 B exceeds 2 and the damping itself
    makes the joints chatter at the update rate. Scaling B so that eigenvalue stays below `limit`
    keeps every mode damped monotonically.
    """
    # LAPACK's dgeev directly, as numpy.linalg.eigvals does (its wrapper costs more than the 7x7)
    wr, wi, _, _, info = lapack.dgeev(_spd_solve(dyn.M, B), compute_vl=0, compute_vr=0)
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeev: eigenvalues did not converge (info {info})")
    lam = float(np.max(np.hypot(wr, wi))) * dyn.dt
    return min(1.0, limit / lam) if lam > 0 else 1.0
