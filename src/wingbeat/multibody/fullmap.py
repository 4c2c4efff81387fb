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

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray
from wingbeat.multibody.closedloop import BodyState, fly_state
from wingbeat.multibody.flylockstep import LockstepFullLoads
from wingbeat.multibody.integrator import integrate
from wingbeat.multibody.linearise import WingbeatMap

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from wingbeat.case import Case
    from wingbeat.multibody.linearise import HoverTrim

__all__ = ["FullCoupledMap"]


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
    """

    def __init__(
        self,
        case: Case,
        trim: HoverTrim,
        steps_per_cycle: int = 50,
        blend_fraction: float = 0.5,
        latency_s: float = 0.0,
        tethered: int = 3,
        orbit: HoverTrim | None = None,
    ):
        if int(tethered) != tethered or tethered < 1:
            raise InputError("tethered", f"must be an integer >= 1 wingbeats, got {tethered}")
        super().__init__(case, steps_per_cycle, blend_fraction, latency_s, aero="full-coupled")
        self.trim = trim
        self.orbit_trim = trim if orbit is None else orbit
        self.tethered = int(tethered)
        self.wake: dict[str, np.ndarray] | None = None

    def build_wake(self) -> dict[str, np.ndarray]:
        """The plates' state at the release (built on the first call, then kept)."""
        if self.wake is None:
            f = self.loop.flight
            N = f.steps_per_cycle
            path = self.loop.orbit(self.orbit_trim.start())
            _, motion, loads, system = self.loop.build(self.trim.inputs)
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
        schedule, motion, loads, system = self.loop.build(u_from)
        assert isinstance(loads, LockstepFullLoads)
        self.blend(schedule, t0, u_from, u_to)
        loads.start(None)
        loads.restore(wake)
        loads.state_jumped()  # every call alike: no extrapolation across the release
        st = fly_state(f, system, motion, t0, replace(body, t_s=t0))
        _, record = f.recorder(system, loads, i0 + N)
        t, x, R, V = system.simulate(0.0, *st, f.h, N, record=record, first_step=i0)
        self.calls += 1
        return BodyState.of(1, t, x, R, V)
