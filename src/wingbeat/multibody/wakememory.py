"""The wake's memory: a stroboscopic map of the plates that remembers the wingbeat before.

:class:`~.fullmap.FullCoupledMap` runs one wingbeat from a wake built on the trim's path, so
its linearisation ``z_{k+1} = A z_k + P du_{k-m-1} + Q du_{k-m}`` (:mod:`.linearise`) assumes
that the body state at a wingbeat's start is all the flight remembers. On the full model's
plates it is not: a wingbeat flown off the trim sheds a different wake, and that wake acts on
the next wingbeat. Measured on the Mars vehicle's plates at their hover trim
(``scripts/plates_markov.py``, docs/flight_control.md "The wake's memory"): released along the
map's most unstable lateral eigenvector, the body grows by the map's 9.8 in the first wingbeat
and by 7.3, 6.5, 5.9 in the next three, where the map predicts 9.8, 8.5, 7.2; the map misses
62 to 81 % of each later wingbeat's change. A design on that map holds its own linear model
and loses the plant (the closed loop grew by about 6 a wingbeat, alternating in sign).

:func:`identify_memory` measures the next term of the map on released flights, each the
trim's tether followed by a few free wingbeats beside the unperturbed one:

    z_{k+1} = A z_k + M z_{k-1} + sum_c [Q_c du_{k-m_c} + P_c du_{k-m_c-1} + N_c du_{k-m_c-2}]

* a state perturbation ``h e_j`` at the release: ``A e_j = dz_1 / h`` (the map's column, on
  the flight's own path) and ``M e_j = (dz_2 - A dz_1) / h`` (the wake shed in the first
  wingbeat acting on the second);
* an input pulse ``h`` on input c (issued at the release, taken back at the next sample): its
  first effect ``Q_c = dz_{m+1} / h``, then ``P_c = (dz_{m+2} - A dz_{m+1}) / h`` (the input
  held until the blend phase, and the wake it shed), then ``N_c = (dz_{m+3} - A dz_{m+2} - M
  dz_{m+1}) / h`` (that wake a wingbeat later).

The memory of two wingbeats back and more is left out; ``scripts/plates_markov.py --memory``
measures what it leaves on an independent direction. Positions do not enter (their columns
are the identity in ``A`` and zero in ``M``): nothing in the flight depends on where it is.
The result is a :class:`~.linearise.Linearisation` with ``M`` and ``N`` set, which
:func:`~.controllers.augmented_system`, :func:`~.controllers.design_lqr` and
:class:`~.controllers.LQRController` take as they take the first-order map.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray
from wingbeat.multibody.closedloop import BodyState, ClosedLoopFlight
from wingbeat.multibody.controlinputs import INPUTS, input_latencies
from wingbeat.multibody.linearise import Linearisation, from_vector, to_vector

__all__ = ["identify_memory"]

_MOVED = tuple(range(3, 12))  # the state components perturbed: attitude, velocity, rates


@dataclass
class _Pulse:
    """A controller issuing ``inputs + du`` at its first sample and ``inputs`` after."""

    inputs: FloatArray
    du: FloatArray
    calls: int = 0

    def __call__(self, state: BodyState) -> FloatArray:
        self.calls += 1
        out: FloatArray = self.inputs + (self.du if self.calls == 1 else 0.0)
        return out


def _starts(
    loop: ClosedLoopFlight, lin: Linearisation, body: BodyState, n: int, W: int, path: Sequence[BodyState]
) -> list[FloatArray]:
    """``z`` (about the trim) at the release and the ``n`` wingbeat starts after it."""
    res = loop.run(W + n, start=(body, lin.trim.inputs), tethered_cycles=W, tether_path=path)
    N = loop.flight.steps_per_cycle
    ref = lin.trim.body
    return [to_vector(res.body_state(k * N), ref) for k in range(W, W + n + 1)]


def identify_memory(
    loop: ClosedLoopFlight,
    lin: Linearisation,
    tethered: int,
    path: Sequence[BodyState],
    step_scale: float = 1e-3,
    progress: Callable[[str], object] | None = None,
) -> Linearisation:
    """``lin`` with ``A``, ``P``, ``Q`` measured anew on released flights and the wake's memory
    ``M``, ``N`` (module docstring): 9 state and 4 input runs beside the unperturbed one, each
    the tether and ``max delay + 3`` free wingbeats.

    ``loop`` is the plant (``aero="full-coupled"``, the design's latency and blend, the
    plates' sub-steps set); its controller is replaced in each run and restored. ``path`` is the
    tether's (one wingbeat), ``lin`` the first-order map at the trim (its latency, trim and
    scales are used; the scales must be set). The input steps are ``step_scale`` rad.
    """
    if lin.scales is None:
        raise InputError("lin.scales", "identify_memory needs the linearisation's scales (set by linearise)")
    if not np.allclose(input_latencies(loop.latency_s), input_latencies(lin.latency_s), rtol=0, atol=1e-12):
        raise InputError("loop.latency_s", f"must be the design's {lin.latency_s!r}, got {loop.latency_s!r}")
    if int(tethered) != tethered or tethered < 1:
        raise InputError("tethered", f"must be an integer >= 1 wingbeats, got {tethered}")
    d = np.asarray(lin.scales, dtype=float)
    delays = [int(m) for m in lin.delays]
    n = max(delays) + 3
    saved = loop.controller
    say = progress or (lambda _msg: None)
    try:
        loop.controller = None
        base = _starts(loop, lin, lin.trim.body, n, tethered, path)
        runs = {}
        for j in _MOVED:
            e = np.zeros(12)
            e[j] = step_scale * d[j]
            run = _starts(loop, lin, _at_rest(from_vector(base[0] + e, lin.trim.body)), n, tethered, path)
            runs[j] = [r - b for r, b in zip(run, base, strict=True)]
            say(f"state column {j} ({j - 2} of 9)")
        pulses = []
        for c in range(len(INPUTS)):
            loop.controller = _Pulse(
                np.asarray(lin.trim.inputs, dtype=float), step_scale * np.eye(len(INPUTS))[c]
            )
            run = _starts(loop, lin, lin.trim.body, n, tethered, path)
            pulses.append([r - b for r, b in zip(run, base, strict=True)])
            say(f"input pulse {c} ({INPUTS[c]})")
    finally:
        loop.controller = saved
    return _assemble(lin, runs, pulses, step_scale, d, delays)


def _assemble(
    lin: Linearisation,
    runs: dict[int, list[FloatArray]],
    pulses: list[list[FloatArray]],
    step_scale: float,
    d: FloatArray,
    delays: list[int],
) -> Linearisation:
    """The map's matrices from the runs' differences ``dz_k`` (module docstring)."""
    A, M = lin.A.copy(), np.zeros((12, 12))
    for j, dz in runs.items():
        A[:, j] = dz[1] / (step_scale * d[j])
    for j, dz in runs.items():
        M[:, j] = (dz[2] - A @ dz[1]) / (step_scale * d[j])
    P, Q, N = (np.zeros((12, len(INPUTS))) for _ in range(3))
    for c, (dz, m) in enumerate(zip(pulses, delays, strict=True)):
        Q[:, c] = dz[m + 1] / step_scale
        P[:, c] = (dz[m + 2] - A @ dz[m + 1]) / step_scale
        N[:, c] = (dz[m + 3] - A @ dz[m + 2] - M @ dz[m + 1]) / step_scale
    return replace(lin, A=A, P=P, Q=Q, M=M, N=N)


def _at_rest(b: BodyState) -> BodyState:
    """``b`` at t = 0 of wingbeat 0 (the start a run takes)."""
    return BodyState(0, 0.0, b.position_m, b.attitude, b.velocity_m_s, b.omega_rad_s)
