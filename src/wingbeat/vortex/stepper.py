"""Time loop of the lumped-vortex plate (thesis Fig. 5.1) as a few step kernels over grouped state.

:func:`run_plate` advances the plate through a prescribed motion. Its state is grouped in
named tuples of preallocated arrays (:mod:`wingbeat.vortex.state`): :class:`Kinematics` (the motion), :class:`~wingbeat.vortex.wake.Wake` (the free
vortices and their velocities), :class:`Outputs` (what the caller keeps); the settings come as
one :class:`~wingbeat.vortex.settings.KernelSettings`. One step:

1. plate geometry at ``t_i`` (:func:`_plate_points`);
2. wake update with the velocities of the end of step ``i-1`` and, for the blob core, the
   cores grown to the vortices' ages (:func:`~wingbeat.vortex.wake.grow_cores`);
3. positions of the new trailing- and leading-edge vortices
   (:func:`~wingbeat.vortex.shedding.new_vortex_position`);
4. the ``(N_v + 1)`` system of no-penetration and Kelvin's theorem by its Schur complement
   (:func:`~wingbeat.vortex.shedding.schur_solve`), the LEV strength from the chosen rule
   (:func:`~wingbeat.vortex.shedding.lev_strength`);
5. loads: element Kutta-Joukowski and unsteady Bernoulli (:func:`_element_loads`) and the
   vortex impulse (:func:`_impulse_about`).

These are compiled kernels over arrays (documented exceptions to the project's 60-line rule
for functions): splitting them further would only pass more arrays around.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from wingbeat.vortex.kernels import (
    _INV_2PI,
    Arr,
    IntArr,
    _kahan_total,
    impulse_moments,
    induce_at,
    inv_d_point,
    wake_velocity,
)
from wingbeat.vortex.settings import CoreModel, KernelSettings, LespEstimator, LevRule, NewbornCore
from wingbeat.vortex.shedding import (
    incidence,
    lev_strength,
    new_vortex_position,
    schur_solve,
    thin_airfoil_a0,
)
from wingbeat.vortex.state import Carry, Kinematics, Outputs, allocate_carry, allocate_outputs
from wingbeat.vortex.wake import (
    Wake,
    advect_wake,
    append_vortex,
    grow_cores,
    merge_far_wake,
    newborn_age,
)

__all__ = ["Carry", "Kinematics", "Outputs", "allocate_carry", "allocate_outputs", "run_plate"]


@njit(cache=True, error_model="numpy")
def _plate_points(
    lex: float, ley: float, ex: float, ey: float, dc: float, nv: int, bx: Arr, by: Arr, cx: Arr, cy: Arr
) -> None:
    """Bound vortices at 1/4 and collocation points at 3/4 of each element (5.2)."""
    for j in range(nv):
        bx[j] = lex + (j + 0.25) * dc * ex
        by[j] = ley + (j + 0.25) * dc * ey
        cx[j] = lex + (j + 0.75) * dc * ex
        cy[j] = ley + (j + 0.75) * dc * ey


@njit(cache=True, error_model="numpy")
def _impulse_about(
    bx: Arr, by: Arr, gb: Arr, nv: int, wake: Wake, nw: int, ox: float, oy: float
) -> tuple[float, float, float]:
    """First and second circulation moments of bound plus free vortices about ``(ox, oy)``."""
    sx, sy, q = impulse_moments(bx, by, gb, nv, ox, oy)
    sxw, syw, qw = impulse_moments(wake.x, wake.y, wake.gamma, nw, ox, oy)
    return sx + sxw, sy + syw, q + qw


@njit(cache=True, error_model="numpy")
def _element_loads(
    kin: Kinematics,
    i: int,
    s: KernelSettings,
    dt: float,
    ex: float,
    ey: float,
    nx: float,
    ny: float,
    geo: tuple[Arr, ...],
    gb: Arr,
    g_t: float,
    g_l: float,
    shed_lev: bool,
    q_prev: Arr,
    q_now: Arr,
    out: Outputs,
) -> None:
    """Kutta-Joukowski (5.21-5.25) and unsteady-Bernoulli element forces of step ``i``.

    ``geo`` = (bx, by, bd2, cx, cy, ufx, ufy, utx, uty, ulx, uly): bound and collocation
    points, the bound cores, the existing wake's velocity at the collocation points and the
    velocity there of a unit new TEV and LEV.
    """
    bx, by, bd2, cx, cy, ufx, ufy, utx, uty, ulx, uly = geo
    nv = s.n_elements
    dc = s.chord / nv
    rho = s.density
    cum = 0.0
    for j in range(nv):
        ub, vbb = induce_at(cx[j], cy[j], bx, by, gb, bd2, nv, s.core_model)
        u = ufx[j] + g_t * utx[j] + ub
        v = ufy[j] + g_t * uty[j] + vbb
        if shed_lev:
            u += g_l * ulx[j]
            v += g_l * uly[j]
        rx = u - (kin.x_dot[i] - kin.theta_dot[i] * (cy[j] - kin.y[i]))
        ry = v - (kin.y_dot[i] + kin.theta_dot[i] * (cx[j] - kin.x[i]))
        # Kutta-Joukowski: F = rho v_rel x (Gamma k)
        out.force_kj[i, j, 0] = rho * gb[j] * ry
        out.force_kj[i, j, 1] = -rho * gb[j] * rx
        # unsteady Bernoulli: f = -rho [Gamma v_t + d/dt int_element Gamma(xi) dxi] n
        q_now[j] = dc * cum + 0.75 * dc * gb[j]
        cum += gb[j]
        fn = -rho * (gb[j] * (rx * ex + ry * ey) + (q_now[j] - q_prev[j]) / dt)
        out.force_ub[i, j, 0] = fn * nx
        out.force_ub[i, j, 1] = fn * ny


@njit(cache=True, error_model="numpy")
def _edge_unit_velocities(
    cx: Arr,
    cy: Arr,
    nv: int,
    px_: float,
    py_: float,
    d2: float,
    spread: float,
    core_model: int,
    nx: float,
    ny: float,
    ux_: Arr,
    uy_: Arr,
    an: Arr,
) -> None:
    """Velocity at the collocation points of a unit vortex at ``(px_, py_)`` and its normal part.

    ``spread`` > 0 (blob): the squared core is spread uniformly over ``[d2, d2 + spread]``, the
    ages of the vorticity shed over the step, and the kernel is averaged over it.
    """
    for j in range(nv):
        dx = cx[j] - px_
        dy = cy[j] - py_
        r2 = dx * dx + dy * dy
        if spread > 0.0:
            f = math.log1p(spread / (r2 + d2)) / spread * _INV_2PI
        else:
            f = inv_d_point(r2, d2, core_model) * _INV_2PI
        ux_[j] = -dy * f
        uy_[j] = dx * f
        an[j] = ux_[j] * nx + uy_[j] * ny


@njit(cache=True, error_model="numpy", nogil=True)
def run_plate(
    kin: Kinematics,
    s: KernelSettings,
    binv: Arr,
    bound_core2: float,
    snap_index: IntArr,
    out: Outputs,
    wake: Wake,
    boxes: Arr,
    carry: Carry,
) -> int:
    """Advance the plate through every sample of ``kin``, from where ``carry`` left it (a fresh
    carry: from rest); return the final wake size and leave the plate's state in ``carry``.

    ``binv`` is the inverse of the bound-on-collocation influence matrix (constant in the
    plate frame), ``bound_core2`` the squared core of the bound vortices, ``snap_index[i]``
    the snapshot slot of step ``i`` (or -1), ``boxes[i]`` the box that holds the plate from step
    ``i`` on (:func:`~wingbeat.vortex.wake.future_boxes`, the far-wake merge rule). Run in
    pieces, one motion gives the same bits as in one call (the wake's velocity is computed at
    the end of every step, the last too, for the step that follows). The vortex impulse ``S = sum Gamma (r - o)``,
    ``Q = sum Gamma |r - o|^2`` of the state at the end of steps ``i-1`` and ``i`` is taken
    about the mid-step pivot ``o`` held fixed over the difference, so the backward
    difference is centred at ``t_{i-1/2}`` and a bound vortex translating with the plate
    gives exactly its Kutta-Joukowski moment (docs/vortex.md, "Loads").

    Compiled kernel (Numba), exempt from the ~60-line rule: it is the time loop over the step
    kernels above (wake, LEV, TEV and bound solve, loads), kept in one compiled function so
    that no Python runs per step.
    """
    n = kin.t.size
    nv = s.n_elements
    c = s.chord
    dc = c / nv
    bx, by, cx, cy = np.empty(nv), np.empty(nv), np.empty(nv), np.empty(nv)
    bd2 = np.full(nv, bound_core2)
    # the state carried from step to step lives in ``carry`` (views written in place)
    bxp, byp, gb_prev, q_prev = carry.bound[0], carry.bound[1], carry.bound[2], carry.bound[3]
    le_p, te_p = carry.edges[0:2], carry.edges[2:4]
    step0, nw, last_te, last_le = carry.counters[0], carry.counters[1], carry.counters[2], carry.counters[3]
    t_last, x_last, y_last, dt_prev = carry.last[0], carry.last[1], carry.last[2], carry.last[3]
    gb, zt, zl, r0 = np.zeros(nv), np.empty(nv), np.empty(nv), np.empty(nv)
    q_now = np.empty(nv)
    ufx, ufy, utx, uty, ulx, uly = (
        np.empty(nv),
        np.empty(nv),
        np.empty(nv),
        np.empty(nv),
        np.empty(nv),
        np.empty(nv),
    )
    at, al = np.empty(nv), np.empty(nv)
    r02 = s.core_radius * s.core_radius
    a0 = np.zeros(3)
    for i in range(n):
        ex, ey = math.cos(kin.theta[i]), math.sin(kin.theta[i])
        nx, ny = -ey, ex
        lex = kin.x[i] - s.pivot * c * ex
        ley = kin.y[i] - s.pivot * c * ey
        tex, tey = lex + c * ex, ley + c * ey
        _plate_points(lex, ley, ex, ey, dc, nv, bx, by, cx, cy)
        ox, oy = kin.x[i], kin.y[i]
        sxp, syp, qp = 0.0, 0.0, 0.0
        if step0 + i == 0:
            dt = kin.t[1] - kin.t[0]
            # from rest at t[0]: previous edge positions by backward extrapolation
            om, vx, vy = kin.theta_dot[0], kin.x_dot[0], kin.y_dot[0]
            le_p[0] = lex - dt * (vx - om * (ley - kin.y[0]))
            le_p[1] = ley - dt * (vy + om * (lex - kin.x[0]))
            te_p[0] = tex - dt * (vx - om * (tey - kin.y[0]))
            te_p[1] = tey - dt * (vy + om * (tex - kin.x[0]))
        else:
            dt = kin.t[i] - t_last
            ox, oy = 0.5 * (x_last + kin.x[i]), 0.5 * (y_last + kin.y[i])
            sxp, syp, qp = _impulse_about(bxp, byp, gb_prev, nv, wake, nw, ox, oy)
            advect_wake(
                wake.x,
                wake.y,
                nw,
                wake.ux,
                wake.uy,
                wake.ux_prev,
                wake.uy_prev,
                wake.have_prev,
                dt,
                dt_prev,
                s.wake_scheme,
            )
            grow_cores(wake, nw, kin.t[i], s)
        age0 = newborn_age(s, dt)
        new_core2 = r02 + s.core_growth * age0 if s.core_model == CoreModel.BLOB else r02
        # existing wake at the collocation points: right-hand side of no-penetration
        for j in range(nv):
            u, v = induce_at(cx[j], cy[j], wake.x, wake.y, wake.gamma, wake.core2, nw, s.core_model)
            ufx[j], ufy[j] = u, v
            vbx = kin.x_dot[i] - kin.theta_dot[i] * (cy[j] - kin.y[i])
            vby = kin.y_dot[i] + kin.theta_dot[i] * (cx[j] - kin.x[i])
            r0[j] = (vbx - u) * nx + (vby - v) * ny
        out.aoa[i] = incidence(kin, i, s, ex, ey, lex, ley, wake, nw)
        tvx, tvy = new_vortex_position(tex, tey, te_p[0], te_p[1], last_te, wake, s)
        lvx, lvy = new_vortex_position(lex, ley, le_p[0], le_p[1], last_le, wake, s)
        spread = s.core_growth * dt if s.newborn_core == NewbornCore.STEP_AVERAGE and age0 > 0.0 else 0.0
        d2u = r02 if spread > 0.0 else new_core2
        _edge_unit_velocities(cx, cy, nv, tvx, tvy, d2u, spread, s.core_model, nx, ny, utx, uty, at)
        _edge_unit_velocities(cx, cy, nv, lvx, lvy, d2u, spread, s.core_model, nx, ny, ulx, uly, al)
        g0, g1 = schur_solve(binv, r0, at, al, gb_prev.sum(), nv, gb, zt, zl)
        if s.lev_rule == LevRule.LESP and s.lesp_estimator == LespEstimator.THIN_AIRFOIL:
            a0 = thin_airfoil_a0(
                kin, i, s, lex, ley, ex, ey, nx, ny, wake, nw, (tvx, tvy), (lvx, lvy), math.sqrt(new_core2)
            )
        g_l, shed_lev = lev_strength(s, i, dt, out.aoa[i], gb_prev, gb, zt, zl, g0, g1, a0)
        g_t = g0 + g1 * g_l
        for j in range(nv):
            gb[j] = gb[j] - g_l * zl[j] - g_t * zt[j]
        if s.lesp_estimator == LespEstimator.THIN_AIRFOIL:
            out.lesp[i] = (a0[0] + g_t * a0[1] + g_l * a0[2]) / s.lesp_reference_speed
        else:
            out.lesp[i] = s.lesp_kappa * gb[0] / s.lesp_reference_speed
        # append the new free vortices: LEV first, then TEV (shedding order)
        last_le = -1
        if shed_lev:
            last_le = nw
            nw = append_vortex(wake, nw, lvx, lvy, g_l, new_core2, kin.t[i] - age0, 1, step0 + i)
            if nw == last_le:
                last_le = -1
        last_te = nw
        nw = append_vortex(wake, nw, tvx, tvy, g_t, new_core2, kin.t[i] - age0, 0, step0 + i)
        if nw == last_te:
            last_te = -1
        out.gamma_lev[i] = g_l
        out.gamma_tev[i] = g_t
        out.gamma_bound[i, :] = gb
        out.total_circulation[i], out.circulation_scale[i] = _kahan_total(gb, nv, wake.gamma, nw)
        geo = (bx, by, bd2, cx, cy, ufx, ufy, utx, uty, ulx, uly)
        _element_loads(kin, i, s, dt, ex, ey, nx, ny, geo, gb, g_t, g_l, shed_lev, q_prev, q_now, out)
        # vortex impulse (Wu 1981): F = -dI/dt, I = rho sum Gamma (y, -x); M = -dA/dt,
        # A = -(rho/2) sum Gamma |r|^2, both about the mid-step pivot
        sx1, sy1, q1 = _impulse_about(bx, by, gb, nv, wake, nw, ox, oy)
        out.force_impulse[i, 0] = -s.density * (sy1 - syp) / dt
        out.force_impulse[i, 1] = s.density * (sx1 - sxp) / dt
        out.moment_impulse[i] = 0.5 * s.density * (q1 - qp) / dt
        q_prev[:] = q_now
        gb_prev[:] = gb
        bxp[:] = bx
        byp[:] = by
        le_p[0], le_p[1], te_p[0], te_p[1] = lex, ley, tex, tey
        dt_prev = dt
        t_last, x_last, y_last = kin.t[i], kin.x[i], kin.y[i]
        # far-wake amalgamation after the loads: the next step's impulse difference starts
        # from the merged state, which has the same first moment
        newest = min(last_te if last_te >= 0 else nw, last_le if last_le >= 0 else nw)
        n_before = nw
        nw = merge_far_wake(wake, nw, kin.t[i], s, boxes[i], newest)
        if last_te >= 0:
            last_te -= n_before - nw
        if last_le >= 0:
            last_le -= n_before - nw
        out.n_wake[i] = nw
        if snap_index[i] >= 0:
            k = snap_index[i]
            out.snapshot_x[k, :nw] = wake.x[:nw]
            out.snapshot_y[k, :nw] = wake.y[:nw]
            out.snapshot_gamma[k, :nw] = wake.gamma[:nw]
            out.snapshot_origin[k, :nw] = wake.origin[:nw]
        # the wake velocity that the next step moves the wake with (after the last step too: pieces)
        wake_velocity(
            wake.x,
            wake.y,
            wake.gamma,
            wake.core2,
            nw,
            bx,
            by,
            gb,
            bd2,
            nv,
            s.core_model,
            wake.ux,
            wake.uy,
            s.parallel_min,
        )
    carry.counters[0], carry.counters[1], carry.counters[2], carry.counters[3] = (
        step0 + n,
        nw,
        last_te,
        last_le,
    )
    carry.last[0], carry.last[1], carry.last[2], carry.last[3] = t_last, x_last, y_last, dt_prev
    return int(nw)
