"""The stroboscopic map of the fly on the full model's plates, for a design on the full model.

:class:`~.linearise.StroboscopicMap` runs the coupled quasi-steady fly for one wingbeat. The
same map on the full model's plates (``aero="full-coupled"``, :mod:`.flylockstep`) needs a wake:
plates that start from rest shed starting vortices that pitch the body by degrees in the first
wingbeat (docs/free_flight.md). :class:`FullCoupledMap` therefore builds the wake once, over
``tethered`` wingbeats with the body held on the quasi-steady trimmed orbit
(:meth:`~.closedloop.ClosedLoopFlight.orbit`), saves the plates' state, and runs every call of
the map for one wingbeat from that state, the body released in the given state. So the map is
the wingbeat after a tethered start, the flight that :meth:`ClosedLoopFlight.run(...,
tethered_cycles=...) <.closedloop.ClosedLoopFlight.run>` flies.

Its point of linearisation is the quasi-steady trim, which is not a fixed point of this map: the
full model's mean loads differ from the quasi-steady ones, and ``map(trim) - trim`` (the
``offset``) is that difference over one wingbeat. A design on it should carry integral action
(``design_lqr(..., integral_wingbeats=...)``), which removes a constant offset. On Earth the
wake is chaotic (docs/full_model.md): the map is that of one wake state, and its later
wingbeats' loads scatter about it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray
from wingbeat.multibody.closedloop import BodyState, fly_state
from wingbeat.multibody.flylockstep import LockstepFullLoads
from wingbeat.multibody.integrator import integrate
from wingbeat.multibody.linearise import (
    LONGITUDINAL,
    TRIM_INPUTS,
    TRIM_STATE,
    HoverTrim,
    Linearisation,
    WingbeatMap,
    from_vector,
    scales,
    to_vector,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from wingbeat.case import Case

__all__ = [
    "FullCoupledMap",
    "PlatesTrim",
    "broyden",
    "newton",
    "trim_jacobian",
    "trim_on_plates",
    "trim_point",
    "trim_step",
]

_UNKNOWN_Z = TRIM_STATE  # (the unknowns and equations of trim_hover)
_UNKNOWN_U = TRIM_INPUTS
_ROWS = list(LONGITUDINAL)


class FullCoupledMap(WingbeatMap):
    """``(body state at release, u_from, u_to) -> body state one wingbeat later`` on the plates.

    Parameters
    ----------
    case : wingbeat.case.Case
    trim : HoverTrim
        The quasi-steady trim (with the added inertia in the mass matrix, as this plant has it):
        the orbit of the tether and the inputs during it.
    steps_per_cycle, blend_fraction, latency_s
        As for :class:`~.linearise.StroboscopicMap` (the latency's fraction of a wingbeat sets
        the phase at which ``u_to`` blends in).
    tethered : int
        Wingbeats of wake built on the orbit before the released wingbeat (>= 1).
    orbit : HoverTrim, optional
        The quasi-steady trim whose orbit holds the body in the tether (default ``trim``), the
        wings flapping with ``trim``'s inputs: for a ``trim`` on the plates
        (:func:`~.linearise.trim_step`), whose wingbeat is no quasi-steady orbit.
    substeps : sequence of int, optional
        The plates' sub-steps per station, the same in every call (default: those of ``trim``'s
        inputs), so that a change of the inputs never changes how the plates step: a
        derivative by finite differences would see the jump of a sub-step count.
    path : sequence of BodyState, optional
        The tether's path instead of ``orbit``'s quasi-steady one: the main body at every step
        of one wingbeat, e.g. :attr:`released` of an earlier call (the plates' own wingbeat).

    Attributes
    ----------
    released : list of BodyState
        The main body at every step of the last call's released wingbeat (times from its start).
    """

    def __init__(
        self,
        case: Case,
        trim: HoverTrim,
        steps_per_cycle: int = 50,
        blend_fraction: float = 0.5,
        latency_s: float | Sequence[float] = 0.0,
        tethered: int = 3,
        orbit: HoverTrim | None = None,
        substeps: Sequence[int] | None = None,
        path: Sequence[BodyState] | None = None,
    ):
        if int(tethered) != tethered or tethered < 1:
            raise InputError("tethered", f"must be an integer >= 1 wingbeats, got {tethered}")
        super().__init__(case, steps_per_cycle, blend_fraction, latency_s, aero="full-coupled")
        self.trim = trim
        self.orbit_trim = trim if orbit is None else orbit
        self.tethered = int(tethered)
        self.wake: dict[str, np.ndarray] | None = None
        loads = self.loop.build(trim.inputs, substeps)[2]
        assert isinstance(loads, LockstepFullLoads)
        self.substeps = list(loads.m)
        self.path = None if path is None else self.loop.checked_path(path, "path")
        self.released: list[BodyState] = []

    def build_wake(self) -> dict[str, np.ndarray]:
        """The plates' state at the release (built on the first call, then kept)."""
        if self.wake is None:
            f = self.loop.flight
            N = f.steps_per_cycle
            path = self.path if self.path is not None else self.loop.orbit(self.orbit_trim.start())
            _, motion, loads, system = self.loop.build(self.trim.inputs, self.substeps)
            assert isinstance(loads, LockstepFullLoads)
            loads.start(None)

            def held(t: float, *_: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
                return self.loop.held(system, motion, path, t)

            _, record = f.recorder(system, loads, self.tethered * N)
            st = fly_state(f, system, motion, 0.0, path[0])
            integrate(system.accelerations, 0.0, *st, f.h, self.tethered * N, post_step=held, record=record)
            self.wake = loads.state()
        return self.wake

    def __call__(self, body: BodyState, u_from: ArrayLike, u_to: ArrayLike | None = None) -> BodyState:
        wake = self.build_wake()
        f = self.loop.flight
        N = f.steps_per_cycle
        i0 = self.tethered * N
        t0 = i0 * f.h
        schedule, motion, loads, system = self.loop.build(u_from, self.substeps)
        assert isinstance(loads, LockstepFullLoads)
        self.blend(schedule, t0, u_from, u_to)
        loads.start(None)
        loads.restore(wake)
        loads.state_jumped()  # every call alike: no extrapolation across the release
        st = fly_state(f, system, motion, t0, replace(body, t_s=t0))
        out, record = f.recorder(system, loads, i0 + N)
        t, x, R, V = system.simulate(0.0, *st, f.h, N, record=record, first_step=i0)
        self.calls += 1
        self.released = [
            BodyState.of(0, k * f.h, *(np.asarray(out[q][k], dtype=float) for q in ("x", "R", "V")))
            for k in range(N)
        ]
        return BodyState.of(1, t, x, R, V)


def trim_jacobian(lin: Linearisation) -> FloatArray:
    """d(residual)/d(unknowns) of the trim from ``lin``: ``(A - I)`` on the unknown state
    components and ``B`` on the two inputs, the longitudinal rows."""
    J: FloatArray = np.hstack(
        [(lin.A - np.eye(12))[np.ix_(_ROWS, _UNKNOWN_Z)], lin.B[np.ix_(_ROWS, _UNKNOWN_U)]]
    )
    return J


def trim_point(ref: HoverTrim, p: FloatArray) -> tuple[BodyState, FloatArray]:
    """The body state and inputs of the unknowns ``p``, relative to ``ref``."""
    z = to_vector(ref.body, ref.body)
    z[_UNKNOWN_Z] += p[:4]
    u = ref.inputs.copy()
    u[_UNKNOWN_U] += p[4:]
    return from_vector(z, ref.body), u


def trim_step(lin: Linearisation) -> tuple[BodyState, FloatArray]:
    """One Newton step of :func:`~.linearise.trim_hover` on the map that ``lin`` linearises, from its
    Jacobian (``A``, ``B``) and its residual at ``lin.trim`` (:attr:`Linearisation.offset`):
    ``(body, inputs)`` that make the linearised map periodic (same unknowns and equations as
    :func:`~.linearise.trim_hover`). For a map too costly to trim by iteration (:class:`FullCoupledMap`); its
    residual is what the map itself gives there, which only a run of it tells."""
    if lin.offset is None:
        raise InputError(
            "lin.offset", "a trim step needs the map's residual at the trim (linearise gives it)"
        )
    step = np.asarray(np.linalg.solve(trim_jacobian(lin), -lin.offset[_ROWS]), dtype=np.float64)
    return trim_point(lin.trim, step)


@dataclass(frozen=True)
class PlatesTrim:
    """A hover trim on the plates (:func:`trim_on_plates`).

    Attributes
    ----------
    trim : HoverTrim
        The evaluated point of smallest residual (its ``residual`` in the units of
        :func:`~.linearise.trim_hover`; ``iterations``: the map evaluations made).
    history : list of (unknowns, residual)
        Every point, the start (the quasi-steady trim, residual ``lin.offset``) first: the
        unknowns (6,) relative to the quasi-steady trim (pitch rad, vx and vz m/s, q rad/s,
        stroke offset and amplitude rad) and the residual's longitudinal rows (6,), scaled.
    tether_path : list of BodyState or None
        The path the tether held the body on in :attr:`trim`'s evaluation (``follow_orbit``),
        None for the quasi-steady orbit: a flight from this trim repeats that evaluation with
        ``ClosedLoopFlight.run(..., tether_path=...)``.
    """

    trim: HoverTrim
    history: list[tuple[FloatArray, FloatArray]]
    tether_path: list[BodyState] | None = None

    @property
    def best(self) -> tuple[FloatArray, FloatArray]:
        """The history's entry of smallest largest residual (the point of :attr:`trim`)."""
        return _smallest(self.history)


def _smallest(history: list[tuple[FloatArray, FloatArray]]) -> tuple[FloatArray, FloatArray]:
    """The entry whose residual's largest component is smallest."""
    return min(history, key=lambda h: float(np.abs(h[1]).max()))


def broyden(
    residual: Callable[[FloatArray], FloatArray],
    J: FloatArray,
    r0: FloatArray,
    evaluations: int,
    tol: float,
) -> list[tuple[FloatArray, FloatArray]]:
    """Broyden's method ("good" update) from the unknowns 0 with residual ``r0`` and Jacobian
    ``J``: at most ``evaluations`` calls of ``residual``, stopping below ``tol`` (largest
    component); every point and its residual, the start first."""
    p, r = np.zeros(len(r0)), np.asarray(r0, dtype=float)
    J = np.array(J, dtype=float)
    history = [(p, r)]
    for _ in range(evaluations):
        if np.abs(r).max() <= tol:
            break
        s = np.linalg.solve(J, -r)
        p_new = p + s
        r_new = residual(p_new)
        J = J + np.outer(r_new - r - J @ s, s) / (s @ s)
        p, r = p_new, r_new
        history.append((p, r))
    return history


def newton(
    residual: Callable[[FloatArray], FloatArray],
    J: FloatArray,
    r0: FloatArray,
    iterations: int,
    tol: float,
    fd_step: float = 1e-3,
    halvings: int = 3,
    on_step: Callable[[FloatArray], FloatArray] | None = None,
) -> list[tuple[FloatArray, FloatArray]]:
    """Newton's method from the unknowns 0 with residual ``r0``: the first step from ``J``,
    each later one from the Jacobian by forward differences of ``residual`` at the point
    (step ``fd_step``, one call per unknown), halved up to ``halvings`` times while the
    residual's largest component does not fall. For a map whose Jacobian the starting
    linearisation does not give (on the plates the wake remembers the inputs, so a held input
    change moves the trim more than the linearisation's does); at most ``iterations`` steps,
    stopping below ``tol``. Every point and its residual, the start first (the differencing
    points too). ``on_step(p)``, if given, is called at each accepted point and returns its
    residual anew (a residual that the step changes itself, such as a tether's path)."""
    p, r = np.zeros(len(r0)), np.asarray(r0, dtype=float)
    J = np.array(J, dtype=float)
    history = [(p, r)]
    for it in range(iterations):
        if np.abs(r).max() <= tol:
            break
        if it > 0:
            for j in range(len(p)):
                e = np.zeros(len(p))
                e[j] = fd_step
                rj = residual(p + e)
                history.append((p + e, rj))
                J[:, j] = (rj - r) / fd_step
        s = np.linalg.solve(J, -r)
        for _ in range(halvings + 1):
            q, rq = p + s, residual(p + s)
            history.append((q, rq))
            if np.abs(rq).max() < np.abs(r).max():
                break
            s = 0.5 * s
        p, r = q, rq
        if on_step is not None:
            r = np.asarray(on_step(p), dtype=float)
            history.append((p, r))
    return history


def trim_on_plates(
    fmap: FullCoupledMap,
    lin: Linearisation,
    evaluations: int = 3,
    tol: float = 1e-3,
    report: Callable[[FloatArray, FloatArray], object] | None = None,
    newton_steps: int = 0,
    follow_orbit: bool = False,
    orbit: HoverTrim | None = None,
) -> PlatesTrim:
    """The periodic hover of the plates' map: Broyden's method on the unknowns of
    :func:`~.linearise.trim_hover`, from the quasi-steady trim ``lin.trim`` with the Jacobian
    and residual of ``lin`` (``linearise(fmap, trim, ...)``, its ``offset``); the first step is
    :func:`trim_step`'s. Each evaluation builds the wake anew with the point's inputs (the body
    held on the quasi-steady orbit of ``lin.trim``, the plates stepping as ``fmap``'s) and flies one released wingbeat from the
    point's body state: ``fmap.tethered + 1`` wingbeats on the plates. A sustained input change
    also changes the wake, which the linearisation (the wake built with the trim's inputs)
    does not see, hence the updates. ``report(unknowns, residual)`` after each evaluation.

    ``newton_steps`` > 0: :func:`newton` instead, that many steps, each after the first with
    the Jacobian by forward differences of this residual (7 evaluations or more a step;
    ``evaluations`` is then not used). Broyden's secant updates diverged on the Mars vehicle,
    whose plates' trim lies far from the quasi-steady one (docs/flight_control.md).
    ``follow_orbit`` (with ``newton_steps``): after each Newton step the tether holds the body
    on the plates' own wingbeat from the accepted point (:attr:`FullCoupledMap.released`)
    instead of the quasi-steady orbit, and the residual there is taken again (one more
    evaluation a step): at a trim the wake is then built on the orbit it is the trim of.
    ``orbit``: the quasi-steady trim whose orbit the tether holds (default ``lin.trim``), for a
    ``lin`` taken about a point that is not a quasi-steady trim (an earlier trim on the plates;
    the unknowns are then relative to that point).
    """
    if lin.offset is None:
        raise InputError("lin.offset", "a trim on the plates needs the map's residual at the trim")
    if int(evaluations) != evaluations or evaluations < 1:
        raise InputError("evaluations", f"must be an integer >= 1, got {evaluations}")
    if int(newton_steps) != newton_steps or newton_steps < 0:
        raise InputError("newton_steps", f"must be an integer >= 0, got {newton_steps}")
    qs = lin.trim
    sc = scales(fmap)
    unknown = np.concatenate([sc[_UNKNOWN_Z], [1.0, 1.0]])

    tether: dict[str, list[BodyState] | None] = {"path": None}
    released: dict[bytes, list[BodyState]] = {}
    held_on: dict[bytes, list[BodyState] | None] = {}  # (point, residual) -> the tether's path

    def residual(ph: FloatArray) -> FloatArray:
        body, u = trim_point(qs, ph * unknown)
        m = FullCoupledMap(
            fmap.loop.flight.case,
            HoverTrim(body, u, math.nan, 0),
            fmap.loop.flight.steps_per_cycle,
            fmap.blend_fraction,
            fmap.latency_s,
            fmap.tethered,
            orbit=qs if orbit is None else orbit,
            substeps=fmap.substeps,
            path=tether["path"],
        )
        b1 = m(body, u)
        released[np.asarray(ph, dtype=float).tobytes()] = m.released
        r: FloatArray = ((to_vector(b1, body) - to_vector(body, body)) / sc)[_ROWS]
        held_on[np.asarray(ph, dtype=float).tobytes() + r.tobytes()] = tether["path"]
        if report is not None:
            report(ph * unknown, r)
        return r

    def follow(ph: FloatArray) -> FloatArray:
        tether["path"] = released[np.asarray(ph, dtype=float).tobytes()]
        return residual(ph)

    J = trim_jacobian(lin) * unknown[None, :] / sc[_ROWS, None]
    r0 = lin.offset[_ROWS] / sc[_ROWS]
    if newton_steps:
        history = newton(residual, J, r0, int(newton_steps), tol, on_step=follow if follow_orbit else None)
    else:
        history = broyden(residual, J, r0, int(evaluations), tol)
    ph, r = _smallest(history)
    path = held_on.get(np.asarray(ph, dtype=float).tobytes() + np.asarray(r, dtype=float).tobytes())
    body, u = trim_point(qs, ph * unknown)
    history = [(q * unknown, rq) for q, rq in history]
    return PlatesTrim(HoverTrim(body, u, float(np.abs(r).max()), len(history) - 1), history, path)
