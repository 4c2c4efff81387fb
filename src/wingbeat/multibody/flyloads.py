"""Aerodynamic loads of free flight: one :class:`LoadModel` per kind of wing loads.

A load model maps time and state to the generalised forces on the fly's bodies:
``model(t, x, R, V) -> Q`` (3, 6), body 0 (the main body) none, each wing its force and its
moment about the wing joint in the wing's axes (the ``loads`` of
:class:`~wingbeat.multibody.dae.MultibodySystem`; gravity is applied by the system). The
state ``(x, R, V)`` is the multibody state of :mod:`wingbeat.multibody.integrator`.

* :class:`TabulatedLoads` — **prescribed-motion loads**: the aerodynamic force and moment
  about the joint of the right wing (mirrored for the left), in the body frame, of the
  quasi-steady model (:func:`quasi_steady_table`, :func:`wingbeat.quasisteady.wing_loads`) or
  of the full model (:func:`full_model_table`, the phase-averaged periodic last cycles of
  :class:`wingbeat.strip.FullModel`, interpolated). **Quasi-hover assumption**: both take
  the wing angles relative to still air, so the body's own velocity is not fed back; the
  loads are a function of time only and are tabulated once per run on the
  :class:`~wingbeat.multibody.flygrid.StageGrid`. Asked for a time off that grid they raise
  :class:`~wingbeat.multibody.flygrid.OffGridError`.
* :class:`CoupledQuasiSteadyLoads` — **coupled quasi-steady** (``aero="quasi-steady-coupled"``):
  the quasi-steady loads evaluated at every RK stage from the current state, with the velocity
  of each wing joint relative to the still air and the body's angular velocity (body axes)
  passed to :func:`~wingbeat.quasisteady.wing_loads` as ``root_velocity_body`` and
  ``body_rate_body``; the left wing is evaluated as the mirror image of the mirrored motion.
  The body motion enters the translational and rotational terms (not the added mass). One call
  per stage does both wings at ``coupled_stations`` span stations (default 16: the loads differ
  from the 64-station tabulation by 1e-4 of their peak; a call takes about 0.5 ms). The wing
  angles come from the grid, so these loads too exist only at stage times.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray, cross
from wingbeat.multibody.flygrid import Motion, WingMotion
from wingbeat.multibody.flymodel import S_MIRROR, FlyConfig

if TYPE_CHECKING:
    from wingbeat.case import Case
    from wingbeat.kinematics import WingAngles
    from wingbeat.quasisteady import WingLoads

__all__ = [
    "AERO_MODES",
    "COUPLED_STATIONS",
    "CoupledQuasiSteadyLoads",
    "LoadModel",
    "TabulatedLoads",
    "WingLoadTable",
    "full_model_table",
    "load_model",
    "qs_components",
    "quasi_steady_table",
]

AERO_MODES = ("quasi-steady", "quasi-steady-coupled", "full", "full-coupled", "off")
COUPLED_STATIONS = 16  # default span stations of the coupled quasi-steady loads


class LoadModel(Protocol):
    """Wing loads of free flight as a function of time and state.

    Attributes
    ----------
    quasi_hover : bool
        The loads ignore the body's motion (prescribed-motion loads of hover).
    hover : WingLoadTable or None
        The right wing's loads of hover on the stage grid, which the initial-impulse estimate
        (:mod:`wingbeat.multibody.flytrim`) integrates; None without aerodynamic loads.
    """

    quasi_hover: bool
    hover: WingLoadTable | None

    def __call__(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Loads (3, 6) per body in its axes (force; moment about the wing joint), body 0 none.

        Raises :class:`~wingbeat.multibody.flygrid.OffGridError` if ``t`` is not a stage time.
        """
        ...

    def power(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Aerodynamic power (W) the (right, left) wing delivers to the air, shape (2,)."""
        ...


@dataclass(frozen=True)
class WingLoadTable:
    """The right wing's loads over one period on the stage grid (2N points).

    Attributes
    ----------
    force_body : (2N, 3) N, force of the air on the wing, body axes
    moment_joint : (2N, 3) N m, its moment about the wing joint, body axes
    power : (2N,) W, aerodynamic power delivered to the air
    """

    force_body: FloatArray
    moment_joint: FloatArray
    power: FloatArray


def qs_components(added_inertia: bool) -> tuple[str, ...]:
    """The quasi-steady components a load model sums: all of them, or without the added-mass
    term when the added inertia is in the mass matrix (:mod:`.added_inertia`: never counted twice)."""
    from wingbeat.quasisteady import COMPONENTS

    return tuple(c for c in COMPONENTS if not (added_inertia and c == "added_mass"))


def _sum_components(
    wl: WingLoads, components: tuple[str, ...] | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Force, moment about the joint and power of a :class:`WingLoads`, summed over ``components``
    (default all)."""
    comps = qs_components(False) if components is None else components
    zero = np.zeros(())  # sum's start, as the int 0 it replaces: 0 + a == a, bit for bit
    F = sum((wl.force_body[c] for c in comps), zero)
    M = sum((wl.moment_joint[c] for c in comps), zero)
    P = sum((wl.power[c] for c in comps), zero)
    return F, M, P


def quasi_steady_table(
    case: Case, angles: WingAngles, components: tuple[str, ...] | None = None
) -> WingLoadTable:
    """Quasi-steady hover loads of the right wing at ``angles`` (the case's ``span_stations_qs``),
    summed over ``components`` (default all)."""
    from wingbeat.quasisteady import wing_loads

    env = case.environment
    wl = wing_loads(
        case.morphology, env.density_kg_m3, angles, case.coefficients, case.numerics.span_stations_qs
    )
    return WingLoadTable(*_sum_components(wl, components))


def full_model_table(case: Case, times: FloatArray) -> WingLoadTable:
    """Full-model force, moment about the joint and power of the right wing at times ``times``.

    The full model (``wingbeat.strip.FullModel``, the case's [full_model] settings) is run
    from rest for its cycles; the phase average of its last ``average_cycles`` cycles (the
    cycles its means are taken over: the wake is not exactly periodic, and one cycle's
    half-stroke asymmetry would act as a spurious mean moment) is interpolated periodically
    (cubic spline) onto the RK4 stage times. Same quasi-hover assumption as the
    quasi-steady loads.
    """
    from scipy.interpolate import CubicSpline

    from wingbeat.strip import FullModel

    res = FullModel(case).run()
    steps = case.numerics.steps_per_cycle
    period = case.kinematics.period_s
    ts = res.dataset["time"].values[-steps:]
    phase = (ts - ts[0]) / period
    knots = np.append(phase, 1.0)
    out = []
    k = int(res.summary["models"]["full"]["average_cycles"])
    detail = res.full_detail
    assert detail is not None  # FullModel.run always fills it
    for arr in (detail.force_body_N, detail.moment_joint_N_m, detail.power_W):
        last = arr[-k * steps :].reshape(k, steps, *arr.shape[1:]).mean(axis=0)
        spline = CubicSpline(knots, np.concatenate([last, last[:1]]), bc_type="periodic", axis=0)
        out.append(np.asarray(spline(np.mod((times - ts[0]) / period, 1.0)), dtype=float))
    return WingLoadTable(out[0], out[1], out[2])


class TabulatedLoads:
    """Prescribed-motion (quasi-hover) loads, tabulated on the stage grid (see the module docstring).

    Parameters
    ----------
    table : WingLoadTable or None
        The right wing's loads (the left's are their mirror image); None: no loads.
    motion : WingMotion
        The wings' motion on the same grid (to turn the loads into wing axes).
    """

    quasi_hover: bool

    def __init__(self, table: WingLoadTable | None, motion: WingMotion):
        self.hover = table
        self.quasi_hover = table is not None
        self.grid = motion.grid
        n = self.grid.size
        self.Q = np.zeros((n, 3, 6))  # loads per body in body axes (body 0 gets none)
        self.p_aero = np.zeros(n)
        if table is not None:
            F, M = table.force_body, table.moment_joint
            for side, (FF, MM) in enumerate(((F, M), (F @ S_MIRROR, -(M @ S_MIRROR)))):
                Rt = np.swapaxes(motion.rotation(side), -1, -2)
                self.Q[:, 1 + side, :3] = np.einsum("nij,nj->ni", Rt, FF)
                self.Q[:, 1 + side, 3:] = np.einsum("nij,nj->ni", Rt, MM)
            self.p_aero = table.power

    def __call__(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """The tabulated loads (3, 6) at stage time ``t`` (the state is not used)."""
        Q: FloatArray = self.Q[self.grid.index(t)]
        return Q

    def power(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Aerodynamic power of the (right, left) wing at stage time ``t`` (equal: mirror images)."""
        return np.repeat(self.p_aero[self.grid.index(t)], 2)


class CoupledQuasiSteadyLoads:
    """Quasi-steady loads of both wings from the current body motion (see the module docstring).

    Parameters
    ----------
    case : wingbeat.case.Case
    motion : Motion
        The wings' prescribed motion on the stage grid (a :class:`WingMotion`, or a controlled
        motion, whose two wings may differ).
    config : FlyConfig
        Where the wing joints are.
    stations : int
        Gauss-Legendre span stations per call.
    hover : WingLoadTable
        The tabulated hover loads (for the initial-impulse estimate only).
    components : tuple of str, optional
        The quasi-steady components summed (default all; :func:`qs_components`).
    """

    quasi_hover = False

    def __init__(
        self,
        case: Case,
        motion: Motion,
        config: FlyConfig,
        stations: int,
        hover: WingLoadTable,
        components: tuple[str, ...] | None = None,
    ):
        self.components = components
        self.case = case
        self.motion = motion
        self.joints = (config.joint(0), config.joint(1))
        self.stations = stations
        self.hover: WingLoadTable | None = hover
        self._cache: tuple[tuple[float, bytes], tuple[FloatArray, FloatArray]] | None = None

    def __call__(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Loads (3, 6) per body in body axes (force; moment about the wing joint), body 0 none."""
        return self.evaluate(t, V)[0]

    def power(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Aerodynamic power (W) of the (right, left) wing, shape (2,)."""
        return self.evaluate(t, V)[1]

    def evaluate(self, t: float, V: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(Q (3, 6), p_aero (2,))`` at stage time ``t`` for body velocities ``V`` (3, 6).

        ``V`` holds each body's velocities (linear, angular) in its own axes; only the main
        body's enter. The last evaluation is cached (the integrator's record step asks again).
        """
        key = (t, V[0].tobytes())
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        from wingbeat.kinematics import WingAngles
        from wingbeat.quasisteady import wing_loads

        right, left = self.motion.angles_at(t)
        ang = WingAngles(*(np.array([r, l]) for r, l in zip(right, left, strict=True)))
        v0, w = V[0, :3], V[0, 3:]  # body centre of mass velocity and angular velocity, body axes
        v_right = v0 + cross(w, self.joints[0])
        v_left = v0 + cross(w, self.joints[1])
        # the left wing as the right wing of the mirrored motion: polar vectors S v, axial -S w
        v_root = np.stack([v_right, S_MIRROR @ v_left])
        omega = np.stack([w, -(S_MIRROR @ w)])
        env = self.case.environment
        wl = wing_loads(
            self.case.morphology,
            env.density_kg_m3,
            ang,
            self.case.coefficients,
            self.stations,
            root_velocity_body=v_root,
            body_rate_body=omega,
        )
        F, M, P = _sum_components(wl, self.components)
        Q = np.zeros((3, 6))
        for side, (FF, MM) in enumerate(((F[0], M[0]), (S_MIRROR @ F[1], -(S_MIRROR @ M[1])))):
            Rt = self.motion.at(side, t)[0].T
            Q[1 + side, :3] = Rt @ FF
            Q[1 + side, 3:] = Rt @ MM
        out = (Q, P)
        self._cache = (key, out)
        return out


def load_model(
    aero: str, case: Case, motion: WingMotion, config: FlyConfig, stations: int, added_inertia: bool = False
) -> LoadModel:
    """The :class:`LoadModel` of an ``aero`` mode (one of :data:`AERO_MODES`); with
    ``added_inertia`` the quasi-steady loads leave out their added-mass term (it is in the mass
    matrix; the full model's tabulated loads carry the BEM added inertia and are refused).
    ``"full-coupled"`` (:class:`~wingbeat.multibody.flylockstep.LockstepFullLoads`, the vortex
    plates stepped with the integrator) needs ``added_inertia``."""
    if aero == "off":
        return TabulatedLoads(None, motion)
    if aero == "full":
        if added_inertia:
            raise InputError(
                "added_inertia",
                "not available with aero 'full': its tabulated loads carry the BEM added inertia "
                "(aero 'full-coupled' puts it in the mass matrix)",
            )
        return TabulatedLoads(full_model_table(case, motion.grid.times()), motion)
    comps = qs_components(added_inertia) if added_inertia else None
    hover = quasi_steady_table(case, motion.angles, comps)
    if aero == "full-coupled":
        from wingbeat.multibody.flylockstep import LockstepFullLoads

        if not added_inertia:
            raise InputError(
                "added_inertia", "aero 'full-coupled' needs the added inertia in the mass matrix"
            )
        return LockstepFullLoads(case, motion, config, hover)
    if aero == "quasi-steady":
        return TabulatedLoads(hover, motion)
    return CoupledQuasiSteadyLoads(case, motion, config, stations, hover, comps)
