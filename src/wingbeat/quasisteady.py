"""Quasi-steady blade-element benchmark (thesis 6.1.4; Sane & Dickinson 2001, 2002).

Per spanwise strip of chord c at radius r, with pivot velocity V in the section plane
(``docs/conventions.md``: xi along the stroke, zeta up), chord unit vector
``d = (-cos beta, sin beta)`` (trailing to leading edge) and wing-fixed normal
``n = (sin beta, cos beta)``, the force per unit span is the sum of

* translational circulation (6.3)-(6.6): ``1/2 rho |V|^2 c (C_L(delta) e_L + C_D(delta) e_D)``,
  ``e_D = -V/|V|``, ``e_L`` perpendicular to V on the side the leading edge points to;
  ``C_L = 0.225 + 1.58 sin(2.13 delta - 7.2)``, ``C_D = 1.92 - 1.55 cos(2.04 delta - 9.82)``
  (delta in degrees; the thesis prints 1.95 for 1.92, the published fit of Sane & Dickinson 2001);
* rotational circulation (6.7): ``rho C_R c^2 |V| betadot n``: with the wing-fixed normal n the
  thesis' ``betadot`` form holds on both half-strokes (pitching up adds to the normal force);
* added mass (6.8): ``-rho pi c^2/4 * d/dt(v_n) n`` with ``v_n`` the normal velocity of the
  mid-chord, ``d/dt(v_n) = Vdot . n - betadot V . d - (1/2 - x0) c betaddot``.  Integrated over
  the span for a pure stroke this is thesis (6.8) along the lift-side normal,
  ``rho pi/4 R^2 cbar^2 (alphaddot sin delta + alphadot deltadot cos delta) int rhat chat^2``
  ``+ rho pi/16 cbar^3 R deltaddot int chat^3`` for x0 = 1/4, with two corrections of the
  printed formula that the strip integral of the 2D added mass dictates (and
  ``tests/validation/test_bem_strip_theory.py`` confirms against the BEM): the second term
  integrates ``chat^3`` (the per-strip term is ``rho pi c^3/16``), not ``chat^2``, and it has the
  sign of the first, since a nose-up pitch rate about a pivot ahead of the mid-chord moves the
  mid-chord the way the translation does.

Points of action (for moments and power): translational and rotational forces at the pivot
(the quarter chord in the thesis cases, the thin-airfoil centre of pressure); the added-mass
force at the mid-chord plus the added rotary inertia ``rho pi c^4/128`` of a plate about its
mid-chord. Strip theory ignores the spanwise and centripetal components of the section
velocity and acceleration, as the thesis' formulas do.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from wingbeat.frames import SectionFrame as SectionFrame  # re-exported: defined in wingbeat.frames
from wingbeat.frames import angle_of_attack as _section_angle_of_attack
from wingbeat.frames import horizontal, horizontal_drag
from wingbeat.kinematics import WingAngles, time_grid
from wingbeat.liegroup import cross
from wingbeat.morphology import Morphology, gauss_stations, r2_radius_hat
from wingbeat.qs_coefficients import QuasiSteadyCoefficients as QuasiSteadyCoefficients
from wingbeat.qs_coefficients import check_reynolds as check_reynolds
from wingbeat.qs_coefficients import reynolds_number as reynolds_number
from wingbeat.qs_kernels import coefficient_vector, strip_loads
from wingbeat.results import Result, add_wing_force, variable

COMPONENTS = ("translational", "rotational", "added_mass")
Array = NDArray[np.float64]


@dataclass
class WingLoads:
    """Quasi-steady loads on the right wing, per component.

    Attributes
    ----------
    force_body : dict[str, ndarray (n_t, 3)]
        Force of the air on the wing (N) in the body frame, per component.
    moment_joint : dict[str, ndarray (n_t, 3)]
        Moment about the wing joint (N m) in the body frame, per component.
    pitch_moment : dict[str, ndarray (n_t,)]
        Moment about the pitch axis (N m), positive in the sense of increasing beta.
    power : dict[str, ndarray (n_t,)]
        Aerodynamic power (W) delivered by the wing to the air (``-F.v - M betadot``).
    angle_of_attack : ndarray (n_t, n_r)
        delta (rad) at each station; ``stations_m`` gives the radii.
    frame : SectionFrame
        Section frames (at the wing's span axis).
    """

    force_body: dict[str, Array]
    moment_joint: dict[str, Array]
    pitch_moment: dict[str, Array]
    power: dict[str, Array]
    angle_of_attack: Array
    stations_m: Array
    frame: SectionFrame

    def lift(self, component: str) -> Array:
        """Vertical (+z) force (N)."""
        return self.force_body[component][:, 2]

    def horizontal(self, component: str) -> np.ndarray:
        """Signed horizontal force along the stroke direction e_stroke (N)."""
        return horizontal(self.force_body[component], self.frame.e_stroke)

    def drag(self, component: str, alpha_dot: np.ndarray) -> np.ndarray:
        """Horizontal force opposing the stroke velocity (N), positive on average."""
        return horizontal_drag(self.force_body[component], self.frame.e_stroke, alpha_dot)[1]


def wing_loads(
    morphology: Morphology,
    density_kg_m3: float,
    angles: WingAngles,
    coefficients: QuasiSteadyCoefficients = QuasiSteadyCoefficients(),
    n_stations: int = 64,
    root_velocity_body: np.ndarray | None = None,
    body_rate_body: np.ndarray | None = None,
) -> WingLoads:
    """Quasi-steady loads on the right wing for given wing angles (thesis 6.3-6.8).

    By default the wing flaps in still air about a fixed joint (hover). ``root_velocity_body``
    and ``body_rate_body`` add the motion of the body that carries the wing: the pivot of the
    strip at radius r then moves relative to the air at

        ``v = r d(e_span)/dt + v_root + omega_body x (r e_span)``,

    of which the section-plane part ``(v . e_stroke, v . e_up)`` is the 2D velocity V of the
    translational (6.3-6.6) and rotational (6.7) terms (the spanwise part is dropped, as strip
    theory does throughout), and the rotational term's pitch rate becomes
    ``betadot + omega_body . e_span``. The added-mass term (6.8) keeps the prescribed
    kinematics (its V, Vdot and betadot are those of the flapping alone): the body's motion
    changes slowly on the wingbeat scale, so its acceleration contribution is neglected. The
    power uses the corrected V (the power the strip delivers to the air it moves through).
    Without both arguments, or with zeros, the result is that of hover bit for bit.

    Parameters
    ----------
    morphology : Morphology
        Wing geometry (R, cbar, planform, pivot x0).
    density_kg_m3 : float
        Air density rho.
    angles : WingAngles
        Wing angles and derivatives at n_t instants, relative to still air (hover).
    coefficients : QuasiSteadyCoefficients
        C_R, C_L(delta), C_D(delta).
    n_stations : int
        Gauss-Legendre points over the span.
    root_velocity_body : array_like (n_t, 3) or (3,), optional
        Velocity (m/s) of the wing joint relative to the still air, in the body frame, at each
        instant. Default: zero (the joint is at rest).
    body_rate_body : array_like (n_t, 3) or (3,), optional
        Angular velocity (rad/s) of the body frame relative to the air, in body axes. Default:
        zero.

    Returns
    -------
    WingLoads
        With the body motion given, ``angle_of_attack`` and ``power`` are those of the
        corrected section velocity.
    """
    R = morphology.wing_length_m
    rhat, w = gauss_stations(n_stations)
    r = rhat * R  # (n_r,)
    frame = SectionFrame.from_angles(angles)
    flap = _section_velocity(angles, r)
    v_xi, v_ze, bd_rot = _air_velocity(angles, frame, r, flap, root_velocity_body, body_rate_body)
    out = _strip_kernel(angles, morphology, r, flap, v_xi, v_ze, bd_rot, density_kg_m3, coefficients)
    force, moment, pitch, power = _span_integrals(out, frame, r, w * R, v_xi, v_ze, bd_rot)
    return WingLoads(force, moment, pitch, power, out[7], r, frame)


def _col(v: ArrayLike) -> Array:
    """A time series as a column (n_t, 1), to broadcast against stations."""
    return np.asarray(v, dtype=float)[:, None]


def _air_velocity(
    a: WingAngles,
    frame: SectionFrame,
    r: Array,
    flap: tuple[Array, Array, Array, Array],
    root_velocity_body: ArrayLike | None,
    body_rate_body: ArrayLike | None,
) -> tuple[Array, Array, Array]:
    """Section velocity relative to the air ``(v_xi, v_zeta)`` (n_t, n_r) and the rotational
    term's pitch rate (n_t, 1), with the body's motion if given (see :func:`wing_loads`)."""
    v_xi, v_ze = flap[0], flap[1]
    bd = _col(a.beta_dot)
    if root_velocity_body is None and body_rate_body is None:
        return v_xi, v_ze, bd
    shape = (v_xi.shape[0], 3)
    zeros = np.zeros(shape)
    v_root = (
        zeros
        if root_velocity_body is None
        else np.broadcast_to(np.asarray(root_velocity_body, dtype=float), shape)
    )
    omega = (
        zeros if body_rate_body is None else np.broadcast_to(np.asarray(body_rate_body, dtype=float), shape)
    )
    # v_root + omega x (r e_span), projected on e_stroke and e_up (per time and station):
    # (omega x e_span) . e = omega . (e_span x e)
    w_xi = np.einsum("ij,ij->i", omega, cross(frame.e_span, frame.e_stroke))
    w_ze = np.einsum("ij,ij->i", omega, cross(frame.e_span, frame.e_up))
    v_xi = v_xi + _col(np.einsum("ij,ij->i", v_root, frame.e_stroke)) + _col(w_xi) * r
    v_ze = v_ze + _col(np.einsum("ij,ij->i", v_root, frame.e_up)) + _col(w_ze) * r
    return v_xi, v_ze, bd + _col(np.einsum("ij,ij->i", omega, frame.e_span))


def _strip_kernel(
    a: WingAngles,
    morphology: Morphology,
    r: Array,
    flap: tuple[Array, Array, Array, Array],
    v_xi: Array,
    v_ze: Array,
    bd_rot: Array,
    rho: float,
    coefficients: QuasiSteadyCoefficients,
) -> Array:
    """The compiled strip law at every (time, station): ``out`` (8, n_t, n_r), the rows of
    :func:`wingbeat.qs_kernels.strip_load` (the added-mass term keeps the flapping velocity)."""
    n_t = v_xi.shape[0]

    def full(v: Array) -> Array:
        return np.ascontiguousarray(np.broadcast_to(v, (n_t, r.size)), dtype=float)

    bd, bdd = _col(a.beta_dot), _col(a.beta_ddot)
    v0_xi, v0_ze, vd_xi, vd_ze = flap
    out = np.empty((8, n_t, r.size))
    strip_loads(
        full(v_xi),
        full(v_ze),
        full(v0_xi),
        full(v0_ze),
        full(vd_xi),
        full(vd_ze),
        np.ascontiguousarray(a.beta, dtype=float),
        bd[:, 0].copy(),
        np.ascontiguousarray(bd_rot[:, 0]),
        bdd[:, 0].copy(),
        np.ascontiguousarray(morphology.chord(r), dtype=float),
        float(rho),
        float(morphology.pivot_fraction),
        coefficient_vector(coefficients),
        out,
    )
    return out


def _span_integrals(
    out: Array, frame: SectionFrame, r: Array, dr: Array, v_xi: Array, v_ze: Array, bd_rot: Array
) -> tuple[dict[str, Array], dict[str, Array], dict[str, Array], dict[str, Array]]:
    """Force, moment about the joint, pitch moment and power of each component, summed over the span."""
    force, moment, pitch, power = {}, {}, {}, {}
    for name, fx, fz, mp in (
        ("translational", out[0], out[1], None),
        ("rotational", out[2], out[3], None),
        ("added_mass", out[4], out[5], out[6]),
    ):
        fxi, fze = fx @ dr, fz @ dr
        force[name] = frame.to_body(fxi, fze)
        # moment about the joint: r e_span x F (pivot on the span axis) + pitch couple
        rf_xi, rf_ze = (fx * r) @ dr, (fz * r) @ dr
        m = cross(frame.e_span, frame.to_body(rf_xi, rf_ze))
        mp_total = np.zeros_like(fxi) if mp is None else mp @ dr
        moment[name] = m + mp_total[:, None] * frame.e_span
        pitch[name] = mp_total
        power[name] = -((fx * v_xi + fz * v_ze) @ dr) - mp_total * bd_rot[:, 0]
    return force, moment, pitch, power


def _section_velocity(a: WingAngles, r: Array) -> tuple[Array, Array, Array, Array]:
    """Section-plane pivot velocity V = (r alphadot cos g, r gammadot) and its rate, (n_t, n_r)."""
    cg, sg = np.cos(a.gamma)[:, None], np.sin(a.gamma)[:, None]
    v_xi = a.alpha_dot[:, None] * cg * r
    v_ze = a.gamma_dot[:, None] * r
    vd_xi = (a.alpha_ddot[:, None] * cg - (a.alpha_dot * a.gamma_dot)[:, None] * sg) * r
    vd_ze = a.gamma_ddot[:, None] * r
    return v_xi, v_ze, vd_xi, vd_ze


def angle_of_attack(angles: WingAngles, r_m: float) -> np.ndarray:
    """Geometric angle of attack delta (rad, in [0, pi]) of the section at radius r_m."""
    v_xi, v_ze, _, _ = _section_velocity(angles, np.array([r_m]))
    return _section_angle_of_attack(angles.beta, v_xi[:, 0], v_ze[:, 0])


class QuasiSteady:
    """The quasi-steady benchmark of a case as an analysis: ``QuasiSteady(case).run()``.

    Parameters
    ----------
    case : wingbeat.case.Case
        Morphology, environment, kinematics, coefficients and numerics.
    """

    name = "quasi_steady"

    def __init__(self, case: Any):
        self.case = case

    def run(self, cycles: int | None = None) -> Result:
        """Time series over ``cycles`` periods (default: the case's) and last-cycle means.

        Returns
        -------
        wingbeat.results.Result
            Dataset variables ``qs_lift_<component>``, ``qs_drag_<component>``,
            ``qs_horizontal_<component>``, ``qs_power_<component>`` (N, W) for the components
            translational, rotational, added_mass and total; ``qs_fx/fy/fz`` (N, body frame);
            angles ``alpha, beta, gamma`` and ``angle_of_attack`` at r2 (rad). Summary with
            the schema of :mod:`wingbeat.results`.
        """
        case = self.case
        start = _time.perf_counter()
        steps = case.numerics.steps_per_cycle
        ncyc = cycles or case.numerics.cycles
        kin = case.kinematics
        t = time_grid(kin.frequency_hz, steps, ncyc)
        ang = kin.evaluate(t)
        env = case.environment
        loads = wing_loads(
            case.morphology, env.density_kg_m3, ang, case.coefficients, case.numerics.span_stations_qs
        )
        ds, means = _dataset(case, t, ang, loads, steps)
        re = reynolds_number(case.morphology, kin.evaluate(t[-steps:]), env.density_kg_m3, env.viscosity_pa_s)
        weight = case.weight_per_wing_N
        model_summary = {
            **means["total"],
            "lift_to_weight": means["total"]["mean_lift_N"] / weight,
            "components": {c: means[c] for c in COMPONENTS},
        }
        summary = {
            "case": case.name,
            "weight_per_wing_N": weight,
            "reynolds": re,
            "reynolds_note": f"rho U_tip cbar / mu with mu = {env.viscosity_pa_s:g} Pa s",
            "models": {"quasi_steady": model_summary},
            "wall_time_s": _time.perf_counter() - start,
        }
        return Result(ds, summary, case.to_toml())


def _dataset(
    case: Any, t: Array, ang: WingAngles, loads: WingLoads, steps: int
) -> tuple[xr.Dataset, dict[str, dict[str, float]]]:
    """The quasi-steady time series of a run and the last cycle's means per component."""
    r2 = r2_radius_hat(case.morphology.planform) * case.morphology.wing_length_m
    data: dict[str, Any] = {
        "alpha": variable(ang.alpha, "rad", "stroke angle"),
        "beta": variable(ang.beta, "rad", "pitch angle"),
        "gamma": variable(ang.gamma, "rad", "deviation angle"),
        "angle_of_attack": variable(angle_of_attack(ang, r2), "rad", "geometric angle of attack at r2"),
    }
    means = {}
    total_force = cast(Array, sum(loads.force_body[c] for c in COMPONENTS))
    for comp in (*COMPONENTS, "total"):
        if comp == "total":
            force, power = total_force, cast(Array, sum(loads.power[c] for c in COMPONENTS))
        else:
            force, power = loads.force_body[comp], loads.power[comp]
        means[comp] = add_wing_force(
            data, "qs", "quasi-steady", comp, force, power, loads.frame.e_stroke, ang.alpha_dot, steps
        )[0]
    for i, axis in enumerate("xyz"):
        data[f"qs_f{axis}"] = variable(
            total_force[:, i], "N", f"quasi-steady total force, body {axis}, one wing"
        )
    ds = xr.Dataset(data, coords={"time": ("time", t, {"units": "s", "long_name": "time"})})
    ds.attrs.update(
        case=case.name,
        model="quasi-steady (Sane & Dickinson; thesis 6.1.4)",
        frequency_hz=case.kinematics.frequency_hz,
        steps_per_cycle=steps,
    )
    return ds, means
