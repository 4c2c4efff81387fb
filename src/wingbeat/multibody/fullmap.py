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

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray
from wingbeat.multibody.blendedloads import BlendedLoads
from wingbeat.multibody.closedloop import BodyState, fly_state
from wingbeat.multibody.flyloads import CoupledQuasiSteadyLoads, qs_components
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
    to_vector,
)

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from wingbeat.case import Case

__all__ = ["FullCoupledMap", "trim_jacobian", "trim_point", "trim_step"]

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
    plates_weight : float
        The plates' share of the released wingbeat's loads, the coupled quasi-steady loads the
        rest (:class:`~.blendedloads.BlendedLoads`, a trim's homotopy); 1 (the default): the plates.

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
        plates_weight: float = 1.0,
    ):
        if int(tethered) != tethered or tethered < 1:
            raise InputError("tethered", f"must be an integer >= 1 wingbeats, got {tethered}")
        if not 0.0 <= plates_weight <= 1.0:
            raise InputError("plates_weight", f"must be in [0, 1], got {plates_weight}")
        self.plates_weight = float(plates_weight)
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
        schedule, motion, plates, system = self.loop.build(u_from, self.substeps)
        assert isinstance(plates, LockstepFullLoads)
        loads: LockstepFullLoads | BlendedLoads = plates
        if self.plates_weight < 1.0:
            comps = qs_components(True)  # the added inertia is in this plant's mass matrix
            hover = plates.hover
            assert hover is not None  # (the plates always carry it)
            qs = CoupledQuasiSteadyLoads(f.case, motion, f.config, f.coupled_stations, hover, comps)
            loads = BlendedLoads(qs, plates, self.plates_weight)
            system = f.build_system(motion, loads)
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
