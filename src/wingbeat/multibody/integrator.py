"""Munthe-Kaas Runge-Kutta 4 on (R^3 x SO(3))^k (thesis 3.4, the step written out after 3.26).

The state of k rigid bodies is

* ``x`` (k, 3): position of each body's reference point in the inertial frame,
* ``R`` (k, 3, 3): orientation, body to inertial frame,
* ``V`` (k, 6): body-frame twist ``(v, omega)`` — velocity of the reference point and
  angular velocity, both in body axes (thesis 3.36 writes everything in body axes).

Kinematics: ``xdot = R v`` and ``Rdot = R hat(omega)``. Orientation is reconstructed as
``R_{i+1} = R_i exp(u)`` with ``udot = dexp^{-1}_u(omega)``, ``u(t_i) = 0`` (3.20, 3.22), and
that ODE, the position ODE and the velocity ODE ``Vdot = f(t, x, R, V)`` are advanced together
by the classical RK4 tableau, every stage evaluated on the group at ``R_i exp(u_s)``:

    k1 = h dexp^{-1}_0(w_i),               K1 = h f(t_i, ...)
    k2 = h dexp^{-1}_{k1/2}(w_i + K1/2),   K2 = h f(t_i + h/2, ...)
    k3 = h dexp^{-1}_{k2/2}(w_i + K2/2),   K3 = h f(t_i + h/2, ...)
    k4 = h dexp^{-1}_{k3}(w_i + K3),       K4 = h f(t_i + h, ...)
    w_{i+1} = w_i + (K1 + 2 K2 + 2 K3 + K4)/6,   R_{i+1} = R_i exp((k1 + 2 k2 + 2 k3 + k4)/6)

(Munthe-Kaas, "High order Runge-Kutta methods on manifolds", Appl. Numer. Math. 29 (1999);
the full dexp^{-1} is used, more than the p - 2 = 2 series terms order 4 needs.)
R stays orthonormal to round-off because it is only ever multiplied by exact rotations.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from wingbeat.liegroup import FloatArray, dexpinv_apply, exp_so3

__all__ = ["Accel", "PostStep", "Record", "State", "integrate", "mk_rk4_step", "records_after"]

#: ``(x, R, V)``, shapes (k, 3), (k, 3, 3), (k, 6) (see the module docstring).
State = tuple[FloatArray, FloatArray, FloatArray]
#: ``f(t, x, R, V) -> Vdot`` (k, 6).
Accel = Callable[[float, FloatArray, FloatArray, FloatArray], FloatArray]
#: ``post_step(t, x, R, V) -> (x, R, V)``, e.g. a constraint projection.
PostStep = Callable[[float, FloatArray, FloatArray, FloatArray], State]
#: ``record(i, t, x, R, V)``, called with the initial state and after every step.
Record = Callable[[int, float, FloatArray, FloatArray, FloatArray], object]


def mk_rk4_step(f: Accel, t: float, x: FloatArray, R: FloatArray, V: FloatArray, h: float) -> State:
    """One Munthe-Kaas RK4 step (thesis, after eq. 3.26).

    Parameters
    ----------
    f : callable ``f(t, x, R, V) -> Vdot``
        Body-frame accelerations, shape (k, 6), e.g. the DAE solution (3.19).
    t : float
        Time at the start of the step (s).
    x, R, V : ndarray, shapes (k, 3), (k, 3, 3), (k, 6)
        State at ``t`` (see module docstring).
    h : float
        Step (s).

    Returns
    -------
    x, R, V : ndarray
        State at ``t + h``.
    """
    c = (0.0, 0.5, 0.5, 1.0)
    ku: list[FloatArray] = []  # rotation-vector increments k_s
    kx: list[FloatArray] = []  # position increments
    kV: list[FloatArray] = []  # velocity increments K_s
    u = np.zeros_like(x)
    dx = np.zeros_like(x)
    dV = np.zeros_like(V)
    for s in range(4):
        Rs = R @ exp_so3(u) if s else R
        xs = x + dx
        Vs = V + dV
        kV.append(h * f(t + c[s] * h, xs, Rs, Vs))
        ku.append(h * dexpinv_apply(u, Vs[:, 3:]))
        kx.append(h * np.einsum("kij,kj->ki", Rs, Vs[:, :3]))
        if s < 3:
            a = 1.0 if s == 2 else 0.5
            u = a * ku[-1]
            dx = a * kx[-1]
            dV = a * kV[-1]
    U = (ku[0] + 2 * ku[1] + 2 * ku[2] + ku[3]) / 6.0
    x1 = x + (kx[0] + 2 * kx[1] + 2 * kx[2] + kx[3]) / 6.0
    V1 = V + (kV[0] + 2 * kV[1] + 2 * kV[2] + kV[3]) / 6.0
    R1 = R @ exp_so3(U)
    return x1, R1, V1


def integrate(
    f: Accel,
    t0: float,
    x0: ArrayLike,
    R0: ArrayLike,
    V0: ArrayLike,
    h: float,
    n_steps: int,
    post_step: PostStep | None = None,
    record: Record | None = None,
    first_step: int = 0,
) -> tuple[float, FloatArray, FloatArray, FloatArray]:
    """Run ``n_steps`` MK-RK4 steps from ``(x0, R0, V0)`` at ``t0 + first_step h``.

    Parameters
    ----------
    f : callable
        Accelerations, see :func:`mk_rk4_step`.
    post_step : callable ``(t, x, R, V) -> (x, R, V)``, optional
        Applied after each step (constraint projection).
    record : callable ``(i, t, x, R, V) -> None``, optional
        Called with the initial state (i = ``first_step``) and after every step i.
    first_step : int
        The index of the starting state: a run continued from step ``i0`` takes the times
        ``t0 + i h`` of the whole run, bit for bit.

    Returns
    -------
    t, x, R, V : the final state.
    """
    x = np.array(x0, dtype=float)
    R = np.array(R0, dtype=float)
    V = np.array(V0, dtype=float)
    t = float(t0) + first_step * h if first_step else float(t0)
    if record is not None:
        record(first_step, t, x, R, V)
    for i in range(first_step + 1, first_step + n_steps + 1):
        x, R, V = mk_rk4_step(f, t, x, R, V, h)
        t = t0 + i * h
        if post_step is not None:
            x, R, V = post_step(t, x, R, V)
        if record is not None:
            record(i, t, x, R, V)
    return t, x, R, V


def records_after(first: int, record: Record) -> Record:
    """``record`` for the steps after ``first`` (a chunk's starting state is recorded already)."""

    def rec(j: int, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> None:
        if j > first:
            record(j, t, x, R, V)

    return rec
