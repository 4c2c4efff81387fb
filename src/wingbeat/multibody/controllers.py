"""Controllers of the hovering fly: the PI law of the experiments and an LQR on the linearised map.

Both sample the body once per wingbeat (:class:`~.closedloop.BodyState`) and return the
inputs of :data:`~.controlinputs.INPUTS` about the trim of a :class:`~.linearise.HoverTrim`,
each limited to ``+-limit_rad``. The state error ``z`` is that of :mod:`.linearise` about the
trimmed start (position from the trim's start point, attitude as the rotation vector from the
trim attitude in body axes, velocity, body rates).

* :class:`PIController` — the law fitted to freely flying Drosophila (Ristroph et al. 2010 for
  yaw, Beatus et al. 2015 for roll, Whitehead et al. 2015 for pitch): each input proportional
  to the body rate about its axis and to its integral, the angle,
  ``du = -s (K_p omega + K_i theta)``: pitch -> stroke offset, roll -> amplitude asymmetry,
  yaw -> pitch asymmetry; and the same on height (vertical speed, height) -> amplitude.
  ``s`` is the sign of the input's effect on the rate (from the control-effectiveness matrix B).
  The published fitted gains are for the experiments' own wing-angle definitions; **the gains
  here are ours**, chosen by :func:`.pidesign.design_pi` (documented rule), so recovery times are
  predictions, not fits.
* :class:`LQRController` — discrete LQR on the stroboscopic map with the latency in the
  model (:func:`augmented_system`: the state augmented with the inputs still in the pipeline),
  optionally with integral action on position and heading (``design_lqr(...,
  integral_wingbeats=...)``): four more states, the sums over the wingbeats of the x, y, z and
  yaw errors, one per input. A constant load the design's model lacks (the full model's mean
  force and moment against the quasi-steady ones it was designed on) then leaves no steady
  position or heading error; without them it leaves one (tested on the linear loop and on a
  plant the design does not know).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
import numpy.typing as npt

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray
from wingbeat.multibody.closedloop import BodyState
from wingbeat.multibody.controlinputs import INPUTS
from wingbeat.multibody.linearise import HoverTrim, Linearisation, to_vector

__all__ = [
    "INTEGRATED",
    "LQRController",
    "LQRWeighting",
    "PIController",
    "PIGains",
    "augmented_system",
    "closed_loop_eigenvalues",
    "design_lqr",
    "lqr_maxima",
    "pi_matrix",
]

_NU = len(INPUTS)
#: (input index, angle/height state index, rate/velocity state index) of each PI channel.
CHANNELS = {"pitch": (0, 4, 10), "roll": (1, 3, 9), "yaw": (2, 5, 11), "height": (3, 2, 8)}
#: The velocity state (vx, vy) of the optional velocity term of the pitch and roll channels.
VELOCITY = {"pitch": 6, "roll": 7}
#: The state components (x, y, z, yaw) whose sums over the wingbeats the integral action feeds
#: back: one per input, so that a constant disturbance has a steady state with all four at zero
#: (pitch and roll settle where the forces balance, as a helicopter's do).
INTEGRATED = (0, 1, 2, 5)


@dataclass(frozen=True)
class PIGains:
    """Gains of :class:`PIController` (input in rad).

    ``*_kp_s``: rad of input per rad/s of body rate (s); ``*_ki``: rad per rad of angle;
    height: ``height_kp_s_per_m`` rad per m/s of climb rate, ``height_ki_per_m`` rad per m.
    ``pitch_kv_s_per_m`` / ``roll_kv_s_per_m``: rad per m/s of forward / sideways velocity
    (inertial x / y), in the same sense as the rate term (``du = -s (K_p omega + K_i theta +
    K_v v)``); any sign. Zero (the default) is the papers' attitude-only law; the velocity
    terms are the extra feedback of Sun et al. 2007 (see :mod:`.pidesign`).
    """

    pitch_kp_s: float = 0.0
    pitch_ki: float = 0.0
    roll_kp_s: float = 0.0
    roll_ki: float = 0.0
    yaw_kp_s: float = 0.0
    yaw_ki: float = 0.0
    height_kp_s_per_m: float = 0.0
    height_ki_per_m: float = 0.0
    pitch_kv_s_per_m: float = 0.0
    roll_kv_s_per_m: float = 0.0

    def __post_init__(self) -> None:
        for k, v in self.__dict__.items():
            if not math.isfinite(v) or (v < 0 and "_kv_" not in k):
                raise InputError(f"control.{k}", f"must be a finite gain >= 0, got {v}")

    def triples(self) -> dict[str, tuple[float, float, float]]:
        """Channel -> (K_p, K_i, K_v) (K_v = 0 on yaw and height)."""
        kv = {"pitch": self.pitch_kv_s_per_m, "roll": self.roll_kv_s_per_m}
        g = list(self.__dict__.values())
        return {c: (g[2 * i], g[2 * i + 1], kv.get(c, 0.0)) for i, c in enumerate(CHANNELS)}


def pi_matrix(gains: PIGains, lin: Linearisation) -> FloatArray:
    """The PI law as a state feedback ``du = -G z``, G (4, 12); signs from ``lin.B``."""
    G = np.zeros((_NU, 12))
    B = lin.B
    for c, (kp, ki, kv) in gains.triples().items():
        i, ang, rate = CHANNELS[c]
        s = float(np.sign(B[rate, i]))
        G[i, ang], G[i, rate] = s * ki, s * kp
        if c in VELOCITY:
            G[i, VELOCITY[c]] = s * kv
    return G


def augmented_system(lin: Linearisation, integral: bool = False) -> tuple[FloatArray, FloatArray]:
    """``(Aa, Ba)`` of the map with the latency: state ``(z_k, du_{k-1}, ..., du_{k-m-1})``,
    and with ``integral`` the sums ``w_k`` of the :data:`INTEGRATED` errors after them.

    With the latency ``(m + phi) T`` the input issued at ``t_k`` blends in from ``t_{k+m} +
    phi T``, so ``z_{k+1} = A z_k + P du_{k-m-1} + Q du_{k-m}`` (P, Q taken at phase phi);
    ``w_{k+1} = w_k + C z_k`` (C picks x, y, z, yaw). With a latency per input each input's
    columns of P and Q sit at its own delay ``m_c``; the register is as long as the longest.
    With the wake's memory of L wingbeats (``lin.M``, ``lin.N``, :mod:`.wakememory`) the state
    also carries ``z_{k-1}, ..., z_{k-L}`` after ``z_k``, and ``z_{k+1}`` gains ``sum_l M_l
    z_{k-l} + N_l du_{k-m-1-l}``.
    """
    nz = 12 * (lin.memory_wingbeats + 1)
    d = lin.register_blocks
    n = nz + d * _NU
    Aa = np.zeros((n, n))
    Ba = np.zeros((n, _NU))
    Aa[:nz, :nz] = lin.state_matrix()
    lags = [(lin.Q, 0), (lin.P, 1)] + ([] if lin.N is None else [(n, 1 + i) for i, n in enumerate(lin.N, 1)])
    for c, m in enumerate(lin.delays):  # input c issued `lag` wingbeats ago: register block lag - 1
        for mat, j in lags:
            lag = int(m) + j
            if lag == 0:
                Ba[:12, c] = mat[:, c]
            else:
                Aa[:12, nz + (lag - 1) * _NU + c] = mat[:, c]
    reg = [slice(nz + i * _NU, nz + (i + 1) * _NU) for i in range(d)]
    Ba[reg[0]] = np.eye(_NU)
    for i in range(1, d):
        Aa[reg[i], reg[i - 1]] = np.eye(_NU)
    if not integral:
        return Aa, Ba
    k = len(INTEGRATED)
    Ai = np.zeros((n + k, n + k))
    Ai[:n, :n] = Aa
    Ai[n:, n:] = np.eye(k)
    Ai[np.arange(n, n + k), list(INTEGRATED)] = 1.0
    return Ai, np.vstack([Ba, np.zeros((k, _NU))])


def _has_integral(lin: Linearisation, K: FloatArray) -> bool:
    """Whether the gain ``K`` acts on the integral states too (its width tells)."""
    base = 12 * (lin.memory_wingbeats + 1) + lin.register_blocks * _NU
    if K.shape[1] not in (12, base, base + len(INTEGRATED)):
        raise InputError(
            "K",
            f"a gain on this linearisation has 12, {base} or {base + len(INTEGRATED)} columns, got {K.shape[1]}",
        )
    return bool(K.shape[1] == base + len(INTEGRATED))


def closed_loop_eigenvalues(
    lin: Linearisation, K: FloatArray, drop: tuple[int, ...] = ()
) -> npt.NDArray[np.complex128]:
    """Eigenvalues of ``Aa - Ba K`` (K on z only (4, 12) or on the augmented state); the state
    components ``drop`` (e.g. (0, 1): horizontal position, which a PI law does not feed back
    and nothing depends on) are left out."""
    Aa, Ba = augmented_system(lin, _has_integral(lin, K))
    Kf = np.zeros((_NU, Aa.shape[0]))
    Kf[:, : K.shape[1]] = K
    M = Aa - Ba @ Kf
    keep = [i for i in range(M.shape[0]) if i not in drop]
    return np.asarray(np.linalg.eigvals(M[np.ix_(keep, keep)]), dtype=np.complex128)


def _limit(du: FloatArray, limit_rad: float) -> FloatArray:
    out: FloatArray = np.clip(du, -limit_rad, limit_rad)
    return out


@dataclass
class PIController:
    """The PI law (module docstring) about ``trim``; a :class:`~.closedloop.Controller`."""

    gains: PIGains
    lin: Linearisation
    limit_rad: float = math.radians(20.0)
    _last: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.G = pi_matrix(self.gains, self.lin)
        self.trim: HoverTrim = self.lin.trim

    def __call__(self, state: BodyState) -> FloatArray:
        z = to_vector(state, self.trim.body) - to_vector(self.trim.body, self.trim.body)
        du = _limit(-(self.G @ z), self.limit_rad)
        self._last = {f"{c}_error": float(z[CHANNELS[c][1]]) for c in CHANNELS}
        u: FloatArray = self.trim.inputs + du
        return u

    def memory(self) -> dict[str, float]:
        """The integral states (angle errors in rad, height error in m) at the last sample."""
        return dict(self._last)

    def state(self) -> dict[str, FloatArray]:
        """Nothing to keep between wingbeats: the angle errors are the integrals of the rates
        (for :mod:`.loopcheckpoint`)."""
        return {}

    def restore(self, state: dict[str, FloatArray]) -> None:
        """Take :meth:`state` back (nothing)."""


class LQRWeighting(str, Enum):
    """Bryson maxima of :func:`design_lqr` (the cost ``sum (z_i / zmax_i)^2 + sum (du / umax)^2``).

    * ``ATTITUDE`` (default): attitude 5 deg, rates 5 deg per wingbeat, position 100 wing
      lengths, velocity 100 wing lengths per wingbeat, inputs 10 deg. Attitude first, translation
      nearly free: the fly's fast reflexes hold attitude and leave position to a slow loop (the
      drift mode keeps a multiplier of about 0.999 per wingbeat). It recovers the 40 deg pitch,
      100 deg roll and 40 deg yaw kicks of the experiments (docs/flight_control.md).
    * ``HOVER``: attitude 2 deg, rates 2 deg per wingbeat, position 0.1 wing length, velocity
      0.1 wing length per wingbeat, inputs 10 deg: a tight station keeper, which holds an
      undisturbed hover but overshoots and does not recover from a 40 deg pitch kick (its
      saturated inputs, in the latency's pipeline, throw the body past the trim).
    """

    ATTITUDE = "attitude"
    HOVER = "hover"


#: (attitude deg, position in wing lengths) of each weighting; rates and velocities per wingbeat.
_MAXIMA = {LQRWeighting.ATTITUDE: (5.0, 100.0), LQRWeighting.HOVER: (2.0, 0.1)}


def lqr_maxima(weighting: LQRWeighting, wing_length_m: float, period_s: float) -> dict[str, float]:
    """The Bryson maxima of ``weighting`` (keys of :func:`design_lqr`'s ``weights``)."""
    att_deg, pos_r = _MAXIMA[LQRWeighting(weighting)]
    return {
        "position_m": pos_r * wing_length_m,
        "attitude_rad": math.radians(att_deg),
        "velocity_m_s": pos_r * wing_length_m / period_s,
        "rate_rad_s": math.radians(att_deg) / period_s,
        "input_rad": math.radians(10.0),
    }


def design_lqr(
    lin: Linearisation,
    wing_length_m: float,
    weights: dict[str, float] | None = None,
    weighting: LQRWeighting = LQRWeighting.ATTITUDE,
    integral_wingbeats: float | None = None,
) -> FloatArray:
    """LQR gain (4, 12 + 4 (m + 1)) on :func:`augmented_system`, Bryson's rule: cost
    ``sum (z_i / zmax_i)^2 + sum (du / umax)^2`` with the maxima of ``weighting``
    (:class:`LQRWeighting`); ``weights`` overrides them (position_m, attitude_rad, velocity_m_s,
    rate_rad_s, input_rad). ``integral_wingbeats`` adds integral action (4 more columns): the
    maximum of each sum is its component's maximum times that many wingbeats (larger: slower
    integral action)."""
    from scipy.linalg import solve_discrete_are

    if integral_wingbeats is not None and not (0 < integral_wingbeats <= 1e5):
        raise InputError(
            "control.lqr_integral_wingbeats", f"must be in (0, 1e5] wingbeats, got {integral_wingbeats}"
        )
    w = lqr_maxima(weighting, wing_length_m, lin.period_s) | (weights or {})
    Aa, Ba = augmented_system(lin, integral_wingbeats is not None)
    zmax = np.repeat([w["position_m"], w["attitude_rad"], w["velocity_m_s"], w["rate_rad_s"]], 3)
    Qd = np.zeros(Aa.shape)
    Qd[:12, :12] = np.diag(1.0 / zmax**2)
    if integral_wingbeats is not None:
        k = len(INTEGRATED)
        Qd[-k:, -k:] = np.diag(1.0 / (integral_wingbeats * zmax[list(INTEGRATED)]) ** 2)
    Rd = np.eye(_NU) / w["input_rad"] ** 2
    X = solve_discrete_are(Aa, Ba, Qd, Rd)
    K: FloatArray = np.linalg.solve(Rd + Ba.T @ X @ Ba, Ba.T @ X @ Aa)
    return K


@dataclass
class LQRController:
    """``du_k = -K (z_k, du_{k-1}, ..., du_{k-m-1}[, w_k])`` about the trim of ``lin``; it
    remembers the inputs it issued (after the limit), which are still on their way through the
    latency, and, if ``K`` has integral action, the sums ``w_k`` of the x, y, z and yaw errors.
    On a map with the wake's memory of L wingbeats (``lin.M``) it also remembers the last L
    samples' ``z``: the state is :func:`augmented_system`'s ``(z_k, z_{k-1}, ..., z_{k-L},
    du_{k-1}, ..., du_{k-m-1-L}[, w_k])``."""

    K: FloatArray
    lin: Linearisation
    limit_rad: float = math.radians(20.0)
    weighting: str = ""  # the design's weighting, for the run's record (LQRWeighting value or "")

    def __post_init__(self) -> None:
        self.trim: HoverTrim = self.lin.trim
        self.register = np.zeros(self.lin.register_blocks * _NU)
        self.last: FloatArray | None = (
            None if self.lin.M is None else np.zeros(12 * self.lin.memory_wingbeats)
        )
        self.sums: FloatArray | None = np.zeros(len(INTEGRATED)) if _has_integral(self.lin, self.K) else None

    def __call__(self, state: BodyState) -> FloatArray:
        z = to_vector(state, self.trim.body) - to_vector(self.trim.body, self.trim.body)
        parts = [z] + ([] if self.last is None else [self.last]) + [self.register]
        xa = np.concatenate(parts + ([] if self.sums is None else [self.sums]))
        du = _limit(-(self.K @ xa[: self.K.shape[1]]), self.limit_rad)
        self.register = np.concatenate([du, self.register[:-_NU]])
        if self.last is not None:
            self.last = np.concatenate([z, self.last[:-12]])
        if self.sums is not None:
            self.sums = self.sums + z[list(INTEGRATED)]
        u: FloatArray = self.trim.inputs + du
        return u

    def state(self) -> dict[str, FloatArray]:
        """The register of issued inputs, the error sums and the last L samples' states (for
        :mod:`.loopcheckpoint`)."""
        out = {"register": self.register.copy()} | ({} if self.sums is None else {"sums": self.sums.copy()})
        return out | ({} if self.last is None else {"last": self.last.copy()})

    def restore(self, state: dict[str, FloatArray]) -> None:
        """Take :meth:`state` back."""
        self.register = np.array(state["register"], dtype=float)
        if self.sums is not None:
            self.sums = np.array(state["sums"], dtype=float)
        if self.last is not None:
            self.last = np.array(state["last"], dtype=float)

    def memory(self) -> dict[str, float]:
        """The issued input deviations still in the pipeline (rad), newest first, and the error
        sums of the integral action (m, m, m, rad; summed over wingbeats)."""
        out = {
            f"du_{name}_{j}_rad": float(v)
            for j, blk in enumerate(self.register.reshape(-1, _NU))
            for name, v in zip(INPUTS, blk, strict=True)
        }
        if self.sums is not None:
            names = ("x_m", "y_m", "z_m", "yaw_rad")
            out |= {f"sum_{n}": float(v) for n, v in zip(names, self.sums, strict=True)}
        return out
