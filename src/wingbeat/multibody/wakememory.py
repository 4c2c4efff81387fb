"""The wake's memory: a stroboscopic map of the plates that remembers the wingbeats before.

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

:func:`identify_memory` measures the next terms of the map on released flights, pairs of
them (central differences), each the trim's tether followed by a few free wingbeats:

    z_{k+1} = A z_k + sum_l M_l z_{k-l}
              + sum_c [Q_c du_{k-m_c} + P_c du_{k-m_c-1} + sum_l N_lc du_{k-m_c-1-l}]

(l = 1..L, the wingbeats the memory reaches back). For L = 1:

* a state perturbation ``h e_j`` at the release: ``A e_j = dz_1 / h`` (the map's column, on
  the flight's own path) and ``M_1 e_j = (dz_2 - A dz_1) / h`` (the wake shed in the first
  wingbeat acting on the second);
* an input pulse ``h`` on input c (issued at the release, taken back at the next sample): its
  first effect ``Q_c = dz_{m+1} / h``, then ``P_c = (dz_{m+2} - A dz_{m+1}) / h`` (the input
  held until the blend phase, and the wake it shed), then ``N_1c = (dz_{m+3} - A dz_{m+2} -
  M_1 dz_{m+1}) / h`` (that wake a wingbeat later); longer memories go on the same way.

The memory further back than L is left out; ``scripts/plates_markov.py --memory`` measures
what it leaves on an independent direction. On the Mars plates this does not converge in L
(docs/flight_control.md): one wingbeat of memory predicts the second wingbeat within 4 %, two
the third within 12 %, and neither design held the plant. Positions do not enter (their columns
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
from wingbeat.multibody.linearise import (
    LATERAL,
    HoverTrim,
    Linearisation,
    from_vector,
    to_vector,
    with_lateral,
)

__all__ = ["identify_memory", "released_starts"]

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


def released_starts(
    loop: ClosedLoopFlight, trim: HoverTrim, body: BodyState, n: int, W: int, path: Sequence[BodyState]
) -> list[FloatArray]:
    """``z`` about ``trim``'s body at the release and the ``n`` wingbeat starts after it: ``loop``
    flown with ``trim``'s inputs from ``body``, after ``W`` wingbeats held on ``path``."""
    res = loop.run(W + n, start=(body, trim.inputs), tethered_cycles=W, tether_path=path)
    N = loop.flight.steps_per_cycle
    return [to_vector(res.body_state(k * N), trim.body) for k in range(W, W + n + 1)]


def identify_memory(
    loop: ClosedLoopFlight,
    lin: Linearisation,
    tethered: int,
    path: Sequence[BodyState],
    step_scale: float = 1e-3,
    progress: Callable[[str], object] | None = None,
    wingbeats: int = 1,
    lateral_step_scale: float | None = None,
) -> Linearisation:
    """``lin`` with ``A``, ``P``, ``Q`` measured anew on released flights and the wake's memory
    ``M``, ``N`` of ``wingbeats`` (L) wingbeats back (module docstring), by central
    differences: 9 state and 4 input perturbations, each flown both ways (26 runs of the tether
    and ``max delay + L + 2`` free wingbeats). The lateral perturbations grow by up to 10 a
    wingbeat, so their quadratic rest in a forward difference, which by the mirror symmetry
    falls on the longitudinal rows, reaches the size of the memory itself (measured); central
    differences cancel it, and ``lateral_step_scale`` (default ``step_scale``) keeps their
    cubic rest small over the free wingbeats. The blocks that couple the longitudinal and
    lateral parts, zero at first order by the symmetry, are set to zero
    (:func:`~.linearise.with_lateral`).

    ``loop`` is the plant (``aero="full-coupled"``, the design's latency and blend, the
    plates' sub-steps set); its controller is replaced in each run and restored. ``path`` is the
    tether's (one wingbeat), ``lin`` the first-order map at the trim (its latency, trim and
    scales are used; the scales must be set). The input steps are the same numbers in rad.
    """
    if lin.scales is None:
        raise InputError("lin.scales", "identify_memory needs the linearisation's scales (set by linearise)")
    if not np.allclose(input_latencies(loop.latency_s), input_latencies(lin.latency_s), rtol=0, atol=1e-12):
        raise InputError("loop.latency_s", f"must be the design's {lin.latency_s!r}, got {loop.latency_s!r}")
    if int(tethered) != tethered or tethered < 1:
        raise InputError("tethered", f"must be an integer >= 1 wingbeats, got {tethered}")
    if int(wingbeats) != wingbeats or not 1 <= wingbeats <= 8:
        raise InputError("wingbeats", f"the memory must reach back 1 to 8 wingbeats, got {wingbeats}")
    d = np.asarray(lin.scales, dtype=float)
    delays = [int(m) for m in lin.delays]
    n = max(delays) + int(wingbeats) + 2
    lat_step = step_scale if lateral_step_scale is None else lateral_step_scale
    h = {j: (lat_step if j in LATERAL else step_scale) for j in range(12)}
    hu = [lat_step if c in (1, 2) else step_scale for c in range(len(INPUTS))]
    saved = loop.controller
    say = progress or (lambda _msg: None)
    trim = lin.trim

    def both_ways(
        start: Callable[[float], BodyState], pulse: Callable[[float], FloatArray]
    ) -> list[FloatArray]:
        pair = []
        for sign in (1.0, -1.0):
            loop.controller = _Pulse(np.asarray(trim.inputs, dtype=float), pulse(sign))
            pair.append(released_starts(loop, trim, start(sign), n, tethered, path))
        return [(a - b) / 2 for a, b in zip(*pair, strict=True)]

    z0 = to_vector(trim.body, trim.body)
    try:
        runs = {}
        for j in _MOVED:
            e = h[j] * d[j] * np.eye(12)[j]
            runs[j] = both_ways(_state_start(trim.body, z0, e), _no_pulse)
            say(f"state column {j} ({j - 2} of 9)")
        pulses = []
        for c in range(len(INPUTS)):
            du = hu[c] * np.eye(len(INPUTS))[c]
            pulses.append(both_ways(_state_start(trim.body, z0, np.zeros(12)), _pulse_of(du)))
            say(f"input pulse {c} ({INPUTS[c]})")
    finally:
        loop.controller = saved
    mats = _assemble(lin.A, runs, pulses, h, hu, d, delays, int(wingbeats))
    one = replace(lin, A=mats["A"], P=mats["P"], Q=mats["Q"], M=mats["M"], N=mats["N"])
    return with_lateral(one, one)


def _assemble(
    A0: FloatArray,
    runs: dict[int, list[FloatArray]],
    pulses: list[list[FloatArray]],
    h: dict[int, float],
    hu: list[float],
    d: FloatArray,
    delays: list[int],
    L: int,
) -> dict[str, FloatArray]:
    """The map's matrices from the runs' differences ``dz_k`` (module docstring): a state run
    ``dz_{l+1} = A dz_l + sum_{i<=l} M_i dz_{l-i}``, a pulse on input c of delay m
    ``dz_{m+1+j} = A dz_{m+j} + sum_{1<=i<j} M_i dz_{m+j-i} + B_j h`` (``B_0 = Q``, ``B_1 =
    P``, ``B_{1+l} = N_l``)."""
    A = A0.copy()
    for j, dz in runs.items():
        A[:, j] = dz[1] / (h[j] * d[j])
    M = np.zeros((L, 12, 12))

    def remembered(dz: list[FloatArray], k: int, upto: int) -> FloatArray:
        """``A dz_{k-1} + sum_{1<=i<=upto} M_i dz_{k-1-i}`` (the model's part of ``dz_k``)."""
        out: FloatArray = A @ dz[k - 1]
        for i in range(1, upto + 1):
            if k - 1 - i >= 0:
                out = out + M[i - 1] @ dz[k - 1 - i]
        return out

    for lag in range(1, L + 1):
        for j, dz in runs.items():
            M[lag - 1][:, j] = (dz[lag + 1] - remembered(dz, lag + 1, lag - 1)) / (h[j] * d[j])
    B = np.zeros((L + 2, 12, len(INPUTS)))
    for c, (dz, m) in enumerate(zip(pulses, delays, strict=True)):
        B[0][:, c] = dz[m + 1] / hu[c]
        for j in range(1, L + 2):
            B[j][:, c] = (dz[m + 1 + j] - remembered(dz[m:], 1 + j, j - 1)) / hu[c]
    return {"A": A, "M": M, "Q": B[0], "P": B[1], "N": B[2:]}


def _state_start(ref: BodyState, z0: FloatArray, e: FloatArray) -> Callable[[float], BodyState]:
    """sign -> the body at the release, ``z0 + sign e`` about ``ref``."""
    return lambda sign: from_vector(z0 + sign * e, ref)  # (a state at t = 0 of wingbeat 0)


def _pulse_of(du: FloatArray) -> Callable[[float], FloatArray]:
    return lambda sign: sign * du


def _no_pulse(sign: float) -> FloatArray:
    return np.zeros(len(INPUTS))
