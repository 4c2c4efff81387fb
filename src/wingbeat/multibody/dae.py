"""Constrained multibody dynamics as an index-1 DAE (thesis 3.19, 3.27, 3.35-3.37).

For k bodies with body-frame twists ``V`` (k x 6) the equations of motion are

    [[M, C^T], [C, 0]] [Vdot; lambda] = [Q; zeta]                                   (3.19)

    M = M_B + M_A(t)                                                                 (3.27)
    Q = Q_ext + Q_vort - Q_vel - Q_AM                                                (3.37)

with ``M`` block-diagonal (one 6x6 block per body, see :mod:`.bodies`), ``Q_ext`` gravity plus
user loads (``Q_vort`` and any other load is passed in through the same ``loads`` callable),
``Q_vel`` the gyroscopic load of writing Newton-Euler in moving axes and ``Q_AM = dM_A/dt V``
the load of a time-varying added mass (3.34). For a body with ``(P, L) = M V``:

    Q_vel = (omega x P,  omega x L + v x P)

(the Kirchhoff equations; for ``M = diag(m I, J)`` this is ``(m omega x v, omega x J omega)`` of
3.14). ``d/dt(M V) + Q_vel = Q`` is the body-axes form of ``dPi/dt = Q_spatial`` (3.30) for the
spatial impulse ``Pi = (R P, x x R P + R L)`` (3.31-3.32).

Constraint stabilisation (the "hidden constraints" of section 3.3): either Baumgarte's
``zeta -> zeta - 2 a (C V - eta) - b^2 g`` or, after each step, a projection of positions
(Gauss-Newton on ``g = 0``) and velocities (``C V = eta``) in the metric of ``M`` — the
correction ``M^{-1} C^T mu`` is an internal constraint impulse, so it changes neither the
linear nor the angular impulse of the system.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol, overload

import numpy as np
from numpy.typing import ArrayLike

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray, cross, exp_so3
from wingbeat.multibody.bodies import RigidBody
from wingbeat.multibody.integrator import Record, State, integrate
from wingbeat.multibody.joints import Joint

__all__ = ["MultibodySystem"]

#: ``loads(t, x, R, V) -> (k, 6)``: further loads on each body in its axes (force; torque about its origin).
Loads = Callable[[float, FloatArray, FloatArray, FloatArray], ArrayLike]


class Coupling(Protocol):
    """Added mass shared by two bodies that depends on their poses relative to a third
    (:class:`~wingbeat.multibody.wingpair.WingPairCoupling`): ``matrix(t)`` (12, 12) on the twists
    of bodies ``WINGS``, its time derivative ``rate(t)``, and ``rho(t, x, R, V)`` (3, 6), the
    configuration loads on bodies ``(BODY, *WINGS)``."""

    BODY: int
    WINGS: tuple[int, int]

    def matrix(self, t: float) -> FloatArray: ...

    def rate(self, t: float) -> FloatArray: ...

    def rho(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray: ...


class MultibodySystem:
    """Rigid bodies, joints, gravity and external loads; the DAE (3.19) and its integration.

    Parameters
    ----------
    bodies : sequence of RigidBody
    joints : sequence of Joint
        Indices refer to ``bodies``; ``parent=None`` is the inertial frame.
    gravity : array_like (3,)
        Gravitational acceleration in the inertial frame (m/s^2), applied at each centre of mass.
    loads : callable ``(t, x, R, V) -> (k, 6)``, optional
        Further loads on each body in its body axes: force, then torque about the body
        origin (``Q_ext + Q_vort`` of 3.36).
    stabilisation : {"projection", "baumgarte", "none"}
        Constraint stabilisation (default projection after every step).
    baumgarte : (a, b)
        Baumgarte rates (1/s) for ``stabilisation="baumgarte"``.
    coupling : Coupling, optional
        Added mass shared by two bodies (the wing-wing blocks): the mass matrix is then dense,
        and the load gains ``-dM/dt V`` of the shared blocks and their configuration loads
        ``rho`` (:mod:`.wingpair`).
    """

    def __init__(
        self,
        bodies: Sequence[RigidBody],
        joints: Sequence[Joint] = (),
        gravity: ArrayLike = (0.0, 0.0, 0.0),
        loads: Loads | None = None,
        stabilisation: str = "projection",
        baumgarte: tuple[float, float] = (10.0, 10.0),
        projection_tol: float = 1e-13,
        coupling: Coupling | None = None,
    ):
        self.bodies = list(bodies)
        self.joints = list(joints)
        self.k = len(self.bodies)
        self.gravity = np.asarray(gravity, dtype=float).reshape(3)
        self.loads = loads
        if stabilisation not in ("projection", "baumgarte", "none"):
            raise InputError("stabilisation", "must be 'projection', 'baumgarte' or 'none'")
        self.stabilisation = stabilisation
        self.baumgarte = (float(baumgarte[0]), float(baumgarte[1]))
        self.projection_tol = projection_tol
        for j in self.joints:
            for idx in (j.parent, j.child):
                if idx is not None and not (0 <= idx < self.k):
                    raise InputError("joints", f"body index {idx} out of range 0..{self.k - 1}")
        self.m = sum(j.n for j in self.joints)
        self._MB = [b.spatial_inertia() for b in self.bodies]
        self._time_dependent = any(callable(b.added_mass) for b in self.bodies)
        self._Mcache: tuple[float, FloatArray, FloatArray] | None = None
        self.coupling = coupling
        self._Acache: tuple[float, FloatArray] | None = None
        if coupling is not None:
            self._slots = np.concatenate([np.arange(6 * i, 6 * i + 6) for i in coupling.WINGS])

    # inertia ------------------------------------------------------------------------------
    def inertia(self, t: float) -> tuple[FloatArray, FloatArray]:
        """Per-body total inertia ``M_B + M_A(t)`` and ``dM_A/dt``, arrays (k, 6, 6)."""
        if self._Mcache is not None and (not self._time_dependent or self._Mcache[0] == t):
            return self._Mcache[1], self._Mcache[2]
        M = np.empty((self.k, 6, 6))
        dM = np.empty((self.k, 6, 6))
        for i, b in enumerate(self.bodies):
            MA, dMA = b.added(t)
            M[i] = self._MB[i] + MA
            dM[i] = dMA
        self._Mcache = (t, M, dM)
        return M, dM

    def mass_matrix(self, t: float) -> FloatArray:
        """The whole mass matrix (6k, 6k): the bodies' blocks plus the shared (coupling) ones."""
        if self._Acache is not None and self._Acache[0] == t:
            return self._Acache[1]
        M, _ = self.inertia(t)
        A = np.zeros((6 * self.k, 6 * self.k))
        for i in range(self.k):
            A[6 * i : 6 * i + 6, 6 * i : 6 * i + 6] = M[i]
        if self.coupling is not None:
            A[np.ix_(self._slots, self._slots)] += self.coupling.matrix(t)
        self._Acache = (t, A)
        return A

    def momenta(self, t: float, V: FloatArray) -> FloatArray:
        """Each body's momentum ``(P, L)`` in its axes, ``(M V)_i`` (k, 6), shared blocks included."""
        if self.coupling is None:
            M, _ = self.inertia(t)
            out: FloatArray = np.einsum("kij,kj->ki", M, V)
            return out
        return (self.mass_matrix(t) @ V.reshape(-1)).reshape(self.k, 6)

    def _coupling_load(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """``rho - dM_shared/dt V`` of the coupling (k, 6) (its Q_vel is in the momenta)."""
        c = self.coupling
        assert c is not None
        Q = np.zeros((self.k, 6))
        Q[np.array([c.BODY, *c.WINGS])] += c.rho(t, x, R, V)
        Q.reshape(-1)[self._slots] -= c.rate(t) @ V.reshape(-1)[self._slots]
        return Q

    # constraints --------------------------------------------------------------------------
    def _pose(self, idx: int | None, x: FloatArray, R: FloatArray, V: FloatArray) -> State:
        if idx is None:
            return np.zeros(3), np.eye(3), np.zeros(6)
        return x[idx], R[idx], V[idx]

    def constraint_jacobian(self, t: float, x: FloatArray, R: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``C`` (m, 6k) and ``eta`` (m,) of the velocity constraint ``C V = eta`` (3.16)."""
        C = np.zeros((self.m, 6 * self.k))
        eta = np.zeros(self.m)
        r = 0
        for j in self.joints:
            xa, Ra = (np.zeros(3), np.eye(3)) if j.parent is None else (x[j.parent], R[j.parent])
            xb, Rb = x[j.child], R[j.child]
            Ca, Cb = j.jacobian(t, xa, Ra, xb, Rb)
            if j.parent is not None:
                C[r : r + j.n, 6 * j.parent : 6 * j.parent + 6] += Ca
            C[r : r + j.n, 6 * j.child : 6 * j.child + 6] += Cb
            eta[r : r + j.n] = j.velocity_rhs(t, xa, Ra, xb, Rb)
            r += j.n
        return C, eta

    @overload
    def constraint_residuals(self, t: float, x: FloatArray, R: FloatArray, V: None = None) -> FloatArray: ...
    @overload
    def constraint_residuals(
        self, t: float, x: FloatArray, R: FloatArray, V: FloatArray
    ) -> tuple[FloatArray, FloatArray]: ...
    def constraint_residuals(
        self, t: float, x: FloatArray, R: FloatArray, V: FloatArray | None = None
    ) -> FloatArray | tuple[FloatArray, FloatArray]:
        """Position residual ``g`` (m,) and, if ``V`` is given, velocity residual ``C V - eta``."""
        g = np.zeros(self.m)
        r = 0
        for j in self.joints:
            if j.parent is None:
                xa, Ra = np.zeros(3), np.eye(3)
            else:
                xa, Ra = x[j.parent], R[j.parent]
            g[r : r + j.n] = j.residual(t, xa, Ra, x[j.child], R[j.child])
            r += j.n
        if V is None:
            return g
        C, eta = self.constraint_jacobian(t, x, R)
        return g, C @ V.reshape(-1) - eta

    def _zeta(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        z = np.zeros(self.m)
        r = 0
        for j in self.joints:
            xa, Ra, Va = self._pose(j.parent, x, R, V)
            z[r : r + j.n] = j.accel_rhs(t, xa, Ra, Va, x[j.child], R[j.child], V[j.child])
            r += j.n
        return z

    # loads --------------------------------------------------------------------------------
    def gravity_loads(self, R: FloatArray) -> FloatArray:
        """Gravity on each body in body axes: ``(m R^T g, c x m R^T g)``, (k, 6)."""
        Q = np.zeros((self.k, 6))
        if not np.any(self.gravity):
            return Q
        for i, b in enumerate(self.bodies):
            f = b.mass * (R[i].T @ self.gravity)
            Q[i, :3] = f
            Q[i, 3:] = cross(b.com, f)
        return Q

    def generalized_load(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """``Q = Q_ext + Q_vort - Q_vel - Q_AM`` (3.37), (k, 6)."""
        _, dM = self.inertia(t)
        PL = self.momenta(t, V)
        v, w = V[:, :3], V[:, 3:]
        P, L = PL[:, :3], PL[:, 3:]
        Qvel = np.concatenate([cross(w, P), cross(w, L) + cross(v, P)], axis=1)
        Q: FloatArray = self.gravity_loads(R) - Qvel
        if self._time_dependent:
            Q -= np.einsum("kij,kj->ki", dM, V)
        if self.coupling is not None:
            Q += self._coupling_load(t, x, R, V)
        if self.loads is not None:
            extra: FloatArray = np.asarray(self.loads(t, x, R, V), dtype=float).reshape(self.k, 6)
            Q = Q + extra
        return Q

    # the DAE ------------------------------------------------------------------------------
    def solve(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Solve (3.19): body-frame accelerations ``Vdot`` (k, 6) and multipliers ``lambda`` (m,)."""
        Q = self.generalized_load(t, x, R, V).reshape(-1)
        n = 6 * self.k
        if self.m == 0 and self.coupling is not None:
            Vd = np.asarray(np.linalg.solve(self.mass_matrix(t), Q), dtype=float)
            return Vd.reshape(self.k, 6), np.zeros(0)
        if self.m == 0:
            M, _ = self.inertia(t)
            Vdot = np.asarray(np.linalg.solve(M, Q.reshape(self.k, 6, 1))[..., 0], dtype=float)
            return Vdot, np.zeros(0)
        C, eta = self.constraint_jacobian(t, x, R)
        zeta = self._zeta(t, x, R, V)
        if self.stabilisation == "baumgarte":
            a, b = self.baumgarte
            g = self.constraint_residuals(t, x, R)
            zeta = zeta - 2.0 * a * (C @ V.reshape(-1) - eta) - b * b * g
        A = np.zeros((n + self.m, n + self.m))
        A[:n, :n] = self.mass_matrix(t)
        A[:n, n:] = C.T
        A[n:, :n] = C
        sol = np.linalg.solve(A, np.concatenate([Q, zeta]))
        return sol[:n].reshape(self.k, 6), sol[n:]

    def accelerations(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """``Vdot`` only (the right-hand side for :func:`~.integrator.mk_rk4_step`)."""
        return self.solve(t, x, R, V)[0]

    def constraint_loads(
        self, t: float, x: FloatArray, R: FloatArray, V: FloatArray, lam: FloatArray | None = None
    ) -> FloatArray:
        """Per joint, the constraint load ``-C_b^T lambda_j`` on its child (body axes), (n_joints, 6)."""
        if lam is None:
            lam = self.solve(t, x, R, V)[1]
        out = np.zeros((len(self.joints), 6))
        r = 0
        for q, j in enumerate(self.joints):
            xa, Ra = (np.zeros(3), np.eye(3)) if j.parent is None else (x[j.parent], R[j.parent])
            _, Cb = j.jacobian(t, xa, Ra, x[j.child], R[j.child])
            out[q] = -Cb.T @ lam[r : r + j.n]
            r += j.n
        return out

    # stabilisation by projection ----------------------------------------------------------
    def _minv_ct(self, t: float, C: FloatArray) -> FloatArray:
        if self.coupling is not None:
            return np.asarray(np.linalg.solve(self.mass_matrix(t), C.T), dtype=float)
        M, _ = self.inertia(t)
        Minv = np.linalg.inv(M)
        MiCt = np.zeros((6 * self.k, self.m))
        for i in range(self.k):
            MiCt[6 * i : 6 * i + 6] = Minv[i] @ C[:, 6 * i : 6 * i + 6].T
        return MiCt

    def project(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray, max_iter: int = 6) -> State:
        """Project ``(x, R)`` onto ``g = 0`` and ``V`` onto ``C V = eta``, in the metric of M."""
        if self.m == 0:
            return x, R, V
        x = x.copy()
        R = R.copy()
        for _ in range(max_iter):
            g = self.constraint_residuals(t, x, R)
            if np.max(np.abs(g)) < self.projection_tol:
                break
            C, _ = self.constraint_jacobian(t, x, R)
            MiCt = self._minv_ct(t, C)
            d = -(MiCt @ np.linalg.solve(C @ MiCt, g)).reshape(self.k, 6)
            x = x + np.einsum("kij,kj->ki", R, d[:, :3])
            R = R @ exp_so3(d[:, 3:])
        C, eta = self.constraint_jacobian(t, x, R)
        MiCt = self._minv_ct(t, C)
        res = C @ V.reshape(-1) - eta
        V = V - (MiCt @ np.linalg.solve(C @ MiCt, res)).reshape(self.k, 6)
        return x, R, V

    # invariants ---------------------------------------------------------------------------
    def kinetic_energy(self, t: float, V: FloatArray) -> float:
        """``1/2 V^T (M_B + M_A) V`` summed over bodies, shared blocks included (J)."""
        if self.coupling is not None:
            return 0.5 * float(np.sum(V * self.momenta(t, V)))
        M, _ = self.inertia(t)
        return 0.5 * float(np.einsum("ki,kij,kj->", V, M, V))

    def potential_energy(self, x: FloatArray, R: FloatArray) -> float:
        """Gravitational potential ``-sum m g . x_com`` (J)."""
        return float(-sum(b.mass * self.gravity @ (x[i] + R[i] @ b.com) for i, b in enumerate(self.bodies)))

    def impulse(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Spatial impulse (3.31-3.32): linear ``sum R P`` and angular ``sum x x R P + R L`` about
        the inertial origin, shape (6,)."""
        PL = self.momenta(t, V)
        P = np.einsum("kij,kj->ki", R, PL[:, :3])
        L = np.einsum("kij,kj->ki", R, PL[:, 3:])
        return np.concatenate([P.sum(0), (cross(x, P) + L).sum(0)])

    def centre_of_mass(self, x: FloatArray, R: FloatArray) -> FloatArray:
        """Centre of mass of all bodies (inertial frame), (3,)."""
        mt = sum(b.mass for b in self.bodies)
        com: FloatArray = (
            np.asarray(sum(b.mass * (x[i] + R[i] @ b.com) for i, b in enumerate(self.bodies))) / mt
        )
        return com

    # integration --------------------------------------------------------------------------
    def simulate(
        self,
        t0: float,
        x0: ArrayLike,
        R0: ArrayLike,
        V0: ArrayLike,
        h: float,
        n_steps: int,
        record: Record | None = None,
        first_step: int = 0,
    ) -> tuple[float, FloatArray, FloatArray, FloatArray]:
        """Integrate with Munthe-Kaas RK4 (thesis 3.4), projecting after every step if asked
        (``first_step``: continue a run at its step ``first_step``, :func:`~.integrator.integrate`).

        Parameters
        ----------
        t0, x0, R0, V0
            Initial time and state (shapes (k, 3), (k, 3, 3), (k, 6)).
        h : float
            Step (s).
        n_steps : int
        record : callable ``(i, t, x, R, V)``, optional
            Called at the start and after every step.

        Returns
        -------
        t, x, R, V : final state
        """
        post = self.project if self.stabilisation == "projection" else None
        return integrate(self.accelerations, t0, x0, R0, V0, h, n_steps, post, record, first_step)
