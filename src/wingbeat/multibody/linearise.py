"""Linearised flight dynamics: the stroboscopic (once-per-wingbeat) map of the coupled-QS fly.

The map ``Phi`` takes the main body's state at the start of a wingbeat (position, attitude,
velocity, angular velocity; the wings follow from the joints) and the inputs to the state one
wingbeat later (:class:`StroboscopicMap`, one MK-RK4 run of a period with the coupled
quasi-steady loads). Its state vector ``z`` (12) relative to a reference body state is

    z = (position (m, inertial), log(R_ref^T R) (rad, body axes), velocity (m/s, inertial),
         angular velocity (rad/s, body axes)).

* :func:`trim_hover` finds the periodic hover: the longitudinal body state (pitch, forward and
  vertical velocity, pitch rate at phase 0) and the stroke offset and amplitude that make the
  map return the same state with zero displacement (Newton, forward-difference Jacobian); the
  lateral part is zero by the mirror symmetry.
* :func:`linearise` differentiates the map about it by central differences: ``A`` (12, 12)
  (the position columns are exactly the identity: nothing depends on position) and, for an
  input change from ``u_{k-1}`` to ``u_k`` blended in from phase ``phi`` of the wingbeat,
  ``z_{k+1} = A z_k + P u_{k-1} + Q u_k``; ``B = P + Q`` is the control effectiveness (state
  change per unit input held over one wingbeat).
* :class:`Linearisation` gives the Floquet multipliers ``mu`` (eigenvalues of ``A``), the
  equivalent continuous-time eigenvalues ``ln(mu)/T`` and the modes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy.linalg

from wingbeat.liegroup import SO3, FloatArray
from wingbeat.multibody.closedloop import BodyState
from wingbeat.multibody.controlinputs import INPUTS, input_latencies
from wingbeat.multibody.wingbeatmap import Map, StroboscopicMap, WingbeatMap, blend_phase

__all__ = [
    "LATERAL",
    "LONGITUDINAL",
    "STATE_NAMES",
    "HoverTrim",
    "Linearisation",
    "Mode",
    "StroboscopicMap",
    "WingbeatMap",
    "blend_phase",
    "linearise",
    "trim_hover",
    "with_lateral",
]

#: The 12 state components of ``z`` (units: m, rad, m/s, rad/s).
STATE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "p", "q", "r")
LONGITUDINAL = (0, 2, 4, 6, 8, 10)
LATERAL = (1, 3, 5, 7, 9, 11)
IntArray = npt.NDArray[np.int64]

#: The unknowns of a hover trim: pitch, vx, vz, q of ``z``, and the stroke offset and amplitude
#: inputs (the equations: the :data:`LONGITUDINAL` rows of the map's return).
TRIM_STATE = [4, 6, 8, 10]
TRIM_INPUTS = [0, 3]


def to_vector(body: BodyState, ref: BodyState) -> FloatArray:
    """``z`` of ``body`` relative to the attitude of ``ref`` (module docstring)."""
    rot = SO3(ref.attitude.T @ body.attitude).log()
    return np.concatenate([body.position_m, rot, body.velocity_m_s, body.omega_rad_s])


def from_vector(z: FloatArray, ref: BodyState) -> BodyState:
    """The body state of ``z`` relative to the attitude of ``ref`` at t = 0."""
    R = ref.attitude @ SO3.exp(z[3:6]).matrix
    return BodyState(0, 0.0, z[:3].copy(), R, z[6:9].copy(), z[9:12].copy())


_LEVEL = BodyState(0, 0.0, np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3))


@dataclass(frozen=True)
class HoverTrim:
    """Periodic hover of the coupled-QS fly (see :func:`trim_hover`).

    Attributes
    ----------
    body : BodyState at t = 0 (position at the origin)
    inputs : (4,) rad, the trim inputs
    residual : float, largest |Phi(z) - z| over the trimmed components, in units of the
        scales (wing length; rad; wing length per period; rad per period)
    iterations : int
    """

    body: BodyState
    inputs: FloatArray
    residual: float
    iterations: int

    def start(self) -> tuple[BodyState, FloatArray]:
        """``(body, inputs)``: the start of :meth:`ClosedLoopFlight.run`."""
        return self.body, self.inputs


def scales(smap: Map) -> FloatArray:
    """Scale of each z component: R, 1 rad, R/T, 1/T (R the wing length, T the period)."""
    R = smap.loop.flight.case.morphology.wing_length_m
    T = smap.period_s
    return np.repeat([R, 1.0, R / T, 1.0 / T], 3)


def trim_hover(smap: StroboscopicMap, tol: float = 1e-9, iterations: int = 8) -> HoverTrim:
    """Periodic hover by Newton on (pitch, vx, vz, q, stroke offset, amplitude); the start
    guess is the uncontrolled fly's trimmed start (:meth:`FreeFlight.trimmed_initial_impulse`)."""
    f = smap.loop.flight
    x0, R0, V0 = f.initial_state(f.trimmed_initial_impulse())
    guess = BodyState.of(0, 0.0, x0, R0, V0)
    sc = scales(smap)
    idx = np.array(TRIM_STATE)
    rows = np.array(LONGITUDINAL)
    z = to_vector(guess, _LEVEL)
    z[list(LATERAL)] = 0.0
    z[:3] = 0.0
    u = np.zeros(len(INPUTS))
    unk_scale = np.concatenate([sc[idx], [1.0, 1.0]])

    def residual(p: FloatArray) -> FloatArray:
        zz, uu = z.copy(), u.copy()
        zz[idx] = p[:4]
        uu[TRIM_INPUTS] = p[4:]
        z1 = to_vector(smap(from_vector(zz, _LEVEL), uu), _LEVEL)
        r: FloatArray = ((z1 - zz) / sc)[rows]
        return r

    p = np.concatenate([z[idx], u[TRIM_INPUTS]])
    r = residual(p)
    it = 0
    while np.abs(r).max() > tol and it < iterations:
        J = np.empty((6, 6))
        for j in range(6):
            dp = np.zeros(6)
            dp[j] = 1e-6 * unk_scale[j]
            J[:, j] = (residual(p + dp) - r) / dp[j]
        p = p - np.linalg.solve(J, r)
        r = residual(p)
        it += 1
    z[idx] = p[:4]
    u[TRIM_INPUTS] = p[4:]
    return HoverTrim(from_vector(z, _LEVEL), u, float(np.abs(r).max()), it)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of the stroboscopic map.

    Attributes
    ----------
    multiplier : complex, Floquet multiplier mu (per wingbeat)
    eigenvalue_per_s : complex, ln(mu) / T
    kind : "longitudinal", "lateral" or "neutral" (mu = 1: position, yaw)
    period_s : float or None, 2 pi / |Im lambda| of an oscillatory mode
    doubling_time_s, half_time_s : float or None, ln 2 / |Re lambda| of a growing / decaying mode
    vector : (12,) complex, the eigenvector (scaled components, largest 1)
    condition : float, the eigenvalue's condition number ``|y| |x| / |y^T x|`` (``x``, ``y``: its
        right and left eigenvectors, of ``A`` in the :attr:`Linearisation.scales`): an error
        ``dA`` in the map's entries moves ``mu`` by up to about ``condition * |dA|``. 1 for a
        normal map; large where modes are nearly defective, whose split then follows rounding
        and the time step more than the physics (the Mars vehicle's slow lateral pair: 2800 to
        9200, docs/flight_control.md)
    """

    multiplier: complex
    eigenvalue_per_s: complex
    kind: str
    period_s: float | None
    doubling_time_s: float | None
    half_time_s: float | None
    vector: FloatArray = field(repr=False)
    condition: float = math.nan


@dataclass(frozen=True)
class Linearisation:
    """The linearised stroboscopic map about a :class:`HoverTrim` (see the module docstring).

    Attributes
    ----------
    A : (12, 12); P, Q : (12, 4) (see the module docstring)
    period_s : float
    latency_s : float or tuple of 4 floats, the latency (one, or one per input) whose blend
        phase P and Q were taken at
    trim : HoverTrim
    step_scale : float, the finite-difference steps in units of the scales
    offset : (12,) or None, ``map(trim) - trim``: zero at a trim of the map itself, the mean-load
        difference over a wingbeat when the map is not the one trimmed (:mod:`.fullmap`)
    scales : (12,) or None, the scale of each component (:func:`scales`), in which the modes'
        eigenvectors and condition numbers are taken (None: the SI units of ``z``)
    M : (L, 12, 12) or None; N : (L, 12, 4) or None
        The wake's memory of the L wingbeats before (:mod:`.wakememory`): ``z_{k+1}`` gains
        ``sum_l M[l-1] z_{k-l}`` and, for an input of delay ``m``, ``sum_l N[l-1]
        du_{k-m-1-l}`` (``P`` then also carries the wake's memory of ``du_{k-m-1}``). None:
        the map is one of the body state alone.
    """

    A: FloatArray
    P: FloatArray
    Q: FloatArray
    period_s: float
    latency_s: float | tuple[float, ...]
    trim: HoverTrim
    step_scale: float
    offset: FloatArray | None = None
    scales: FloatArray | None = None
    M: FloatArray | None = None
    N: FloatArray | None = None

    @property
    def B(self) -> FloatArray:
        """Control effectiveness (12, 4): state change per unit input held over one wingbeat."""
        B: FloatArray = self.P + self.Q
        return B

    @property
    def delays(self) -> IntArray:
        """Whole wingbeats of each input's latency (its blend starts at phase latency/T - delay)."""
        lat = input_latencies(self.latency_s)
        return np.floor(lat / self.period_s + 1e-9).astype(np.int64)

    @property
    def delay_wingbeats(self) -> int:
        """Whole wingbeats of the longest latency (the pipeline an LQR keeps, :attr:`delays`)."""
        return int(self.delays.max())

    @property
    def memory_wingbeats(self) -> int:
        """L: the wingbeats the wake's memory reaches back (0 without it)."""
        return 0 if self.M is None else len(self.M)

    @property
    def register_blocks(self) -> int:
        """Past inputs an LQR keeps: the longest latency's whole wingbeats plus one (plus L
        more with the wake's memory of the inputs, :attr:`N`)."""
        return self.delay_wingbeats + 1 + (0 if self.N is None else len(self.N))

    def state_matrix(self) -> FloatArray:
        """``A``, or with the wake's memory the companion of ``(z_k, z_{k-1}, ..., z_{k-L})``:
        ``[A, M_1, ..., M_L]`` on top, the identity shifting the rest down."""
        if self.M is None:
            return self.A
        L = len(self.M)
        out: FloatArray = np.zeros((12 * (L + 1), 12 * (L + 1)))
        out[:12] = np.hstack([self.A, *self.M])
        out[12:, :-12] = np.eye(12 * L)
        return out

    def modes(self) -> list[Mode]:
        """The modes, most unstable first (with the wake's memory: the 12 (L + 1) of
        :meth:`state_matrix`, each vector's ``z_k`` part)."""
        As = self.state_matrix()
        d = np.ones(12) if self.scales is None else np.asarray(self.scales, dtype=float)
        d = np.tile(d, As.shape[0] // 12)
        mu, left, vec = scipy.linalg.eig(As * d[None, :] / d[:, None], left=True)
        out = []
        for k in np.argsort(-np.abs(mu)):
            m = complex(mu[k])
            if abs(m) < 1e-12:  # (the companion's: a z_{k-1} component nothing remembers)
                continue
            lam = complex(np.log(m)) / self.period_s
            x, y = vec[:, k], left[:, k]
            cond = float(np.linalg.norm(x) * np.linalg.norm(y) / abs(np.vdot(y, x)))
            v = x[:12] / x[np.argmax(np.abs(x[:12]))]
            lon = np.linalg.norm(v[list(LONGITUDINAL)])
            lat = np.linalg.norm(v[list(LATERAL)])
            neutral = abs(m - 1) < 1e-6
            kind = "neutral" if neutral else ("longitudinal" if lon >= lat else "lateral")
            per = 2 * math.pi / abs(lam.imag) if abs(lam.imag) > 1e-9 else None
            grow = math.log(2) / lam.real if lam.real > 0 and not neutral else None
            half = math.log(2) / -lam.real if lam.real < 0 and not neutral else None
            out.append(Mode(m, lam, kind, per, grow, half, v, cond))
        return out

    def summary(self) -> dict[str, Any]:
        """The modes as plain numbers (for JSON, the docs and reports)."""
        return {
            "period_s": self.period_s,
            "trim_inputs_rad": dict(zip(INPUTS, map(float, self.trim.inputs), strict=True)),
            "modes": [
                {
                    "kind": m.kind,
                    "multiplier": [m.multiplier.real, m.multiplier.imag],
                    "abs_multiplier": abs(m.multiplier),
                    "eigenvalue_per_s": [m.eigenvalue_per_s.real, m.eigenvalue_per_s.imag],
                    "period_s": m.period_s,
                    "doubling_time_s": m.doubling_time_s,
                    "half_time_s": m.half_time_s,
                    "condition": m.condition,
                }
                for m in self.modes()
            ],
        }


def _difference(f: Callable[[float], FloatArray], step: float, base: FloatArray | None) -> FloatArray:
    """``df/dp`` at 0: central, or forward from ``base = f(0)`` when given."""
    if base is None:
        return (f(step) - f(-step)) / (2 * step)
    return (f(step) - base) / step


def _columns(smap: Map, trim: HoverTrim, eps: FloatArray, base: FloatArray | None) -> FloatArray:
    """Differences of ``z_1`` with respect to the 9 non-position components of ``z``."""
    ref = trim.body
    z0 = to_vector(ref, ref)
    cols = np.zeros((12, 12))
    cols[:3, :3] = np.eye(3)  # translation invariance: exact

    for j in range(3, 12):

        def after(d: float, j: int = j) -> FloatArray:
            z = z0.copy()
            z[j] += d
            return to_vector(smap(from_vector(z, ref), trim.inputs), ref)

        cols[:, j] = _difference(after, float(eps[j]), base)
    return cols


def linearise(
    smap: Map,
    trim: HoverTrim,
    step_scale: float = 1e-4,
    input_step_rad: float | None = None,
    central: bool = True,
    state_columns: FloatArray | None = None,
) -> Linearisation:
    """Finite-difference linearisation of ``smap`` about ``trim`` (steps ``step_scale`` times
    the scales of :func:`scales`; inputs ``input_step_rad``, default ``step_scale`` rad):
    central differences (35 runs of the map), or forward ones (18, for a costly map such as
    :class:`~.fullmap.FullCoupledMap`; the run at the trim itself gives :attr:`Linearisation.offset`
    either way). ``state_columns``: the ``A`` of another latency's linearisation of the same
    map, reused (the latency changes only P and Q)."""
    eps = step_scale * scales(smap)
    ref = trim.body
    z1 = to_vector(smap(ref, trim.inputs), ref)
    base = None if central else z1
    A = _columns(smap, trim, eps, base) if state_columns is None else np.array(state_columns, dtype=float)
    du = step_scale if input_step_rad is None else input_step_rad
    PQ = []
    for which in ("from", "to"):
        M = np.zeros((12, len(INPUTS)))
        for i in range(len(INPUTS)):

            def after(d: float, i: int = i, which: str = which) -> FloatArray:
                u = trim.inputs.copy()
                u[i] += d
                args = (u, trim.inputs) if which == "from" else (trim.inputs, u)
                return to_vector(smap(ref, *args), ref)

            M[:, i] = _difference(after, du, base)
        PQ.append(M)
    offset = z1 - to_vector(ref, ref)
    return Linearisation(
        A, PQ[0], PQ[1], smap.period_s, smap.latency_s, trim, step_scale, offset, scales(smap)
    )


def with_lateral(lon: Linearisation, lat: Linearisation) -> Linearisation:
    """``lon``'s longitudinal block with ``lat``'s lateral one (its trim, latency and offset
    ``lon``'s): for the plates, whose lateral differences do not converge in the step (their
    wakes' merges part; docs/flight_control.md), with the quasi-steady map's lateral block. The
    blocks decouple by the mirror symmetry of a hover, so the cross terms are zero; the wake's
    memory (``M``, ``N``), where ``lon`` has it, is split the same way (``lat``'s, or zero)."""
    lo, la = list(LONGITUDINAL), list(LATERAL)

    def states(a: FloatArray, b: FloatArray | None) -> FloatArray:
        out = np.zeros((12, 12))
        out[np.ix_(lo, lo)] = a[np.ix_(lo, lo)]
        if b is not None:
            out[np.ix_(la, la)] = b[np.ix_(la, la)]
        return out

    def inputs(a: FloatArray, b: FloatArray | None) -> FloatArray:
        out = np.zeros((12, len(INPUTS)))
        out[np.ix_(lo, [0, 3])] = a[np.ix_(lo, [0, 3])]
        if b is not None:
            out[np.ix_(la, [1, 2])] = b[np.ix_(la, [1, 2])]
        return out

    M = N = None
    if lon.M is not None and lon.N is not None:
        L = len(lon.M)
        lat_M = [None] * L if lat.M is None else list(lat.M)
        lat_N = [None] * L if lat.N is None else list(lat.N)
        M = np.array([states(a, b) for a, b in zip(lon.M, lat_M, strict=True)])
        N = np.array([inputs(a, b) for a, b in zip(lon.N, lat_N, strict=True)])
    return replace(lon, A=states(lon.A, lat.A), P=inputs(lon.P, lat.P), Q=inputs(lon.Q, lat.Q), M=M, N=N)
