"""The added-mass coupling of the two wings: the wing-wing blocks of thesis 3.29 and their 3.34.

**Why.** With the fruit fly's stroke amplitude of pi/2 the spans are parallel at both stroke
reversals, and the sections at radius r face each other ``2 p_y`` apart (0.6 mm, for a 0.8 mm
chord). There the multi-body BEM (:mod:`wingbeat.bem.interaction`) gives an off-diagonal block
of 14-20 % of a wing's own added mass, and the neighbour changes the own block by up to 3.8 %.
The own blocks (:mod:`.added_inertia`) are constant in the wing axes; this coupling depends on
where the wings are, so it brings a configuration-dependent inertia into the equations.

**Model: strip theory for the pair.** At each span station k (the full model's) both wings'
sections at radius r_k are put into one plane fixed in the body, the plane normal to body x
(the spans' direction at the reversals; in-plane axes body y and z). A section's pivot
``P = p_joint + r R_rel e_x`` goes to ``(P_y, P_z)`` and its chord (leading to trailing edge)
``c`` to the angle ``theta = atan2(c_z, c_y)``. The two sections together in that plane (2D
BEM), minus each alone (already in the own blocks), give the interaction ``dm_k(s_k)`` (6x6,
per unit span) of the six plane coordinates s_k. The fluid's extra kinetic energy is

    T_int = 1/2 sum_k w_k u_k^T dm_k(s_k) u_k = 1/2 V_W^T M_int V_W,   u_k = J_k V_W,

with ``V_W = (V_R, V_L)`` the wings' twists in their own axes and ``J_k`` the sections' plane
velocities: the pivot's velocity along body y and z and the chord's rate of turn about body x.
Where the coupling matters (near the reversals: spans along body x, chords in the plane) the
projection is the exact 2D problem of the strip pair; away from them the sections are far
apart and ``dm_k`` vanishes (0.6 % of the own block 45 deg before the reversal).

**Equations** (Euler-Poincare with a configuration-dependent inertia, the multi-body form of
thesis 3.30-3.37). ``M_int`` depends only on the wings' poses relative to the body. For body i
with total momentum ``P_i = (M V)_i``:

    d/dt P_i + Q_vel(V_i, P_i) = Q_i + rho_i,   rho_i . xi = d/de T_int(g_i exp(e xi)), V fixed,

so the mass matrix gains ``M_int`` (the right-left blocks and the changes of the own blocks), the
load gains ``-dM_int/dt V_W`` and ``rho``. T_int does not change under a rigid motion of all
three bodies: the total impulse of bodies plus fluid is conserved, and the rho's of the three
bodies cancel on the fly as a whole (they load the joints, attracting or repelling the wings).

**Tables.** The wings' motion relative to the body is prescribed and periodic, so M_int and
its 12 pose derivatives (6 directions per wing; the body's follow by invariance, :meth:`rho`)
are functions of the wingbeat phase: tabulated at ``samples`` times per wingbeat, M_int by
cubic Hermite interpolation with its node rates from the pose derivatives along the relative
motion (so that its rate agrees with rho: the energy balance), the derivatives by periodic
cubic splines. At a sample each strip's ``dm_k`` and its six
derivatives in s_k come from the BEM (central differences); the pose derivatives then follow by
central differences on the linearised ``dm_k`` (no further BEM). The 2D sections are the full
model's thin ellipses with ``elements`` elements each (fewer than the own blocks' 300: the
interaction converges faster; docs/free_flight.md gives the figures at two refinements).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from wingbeat.bem.added_mass import added_mass_matrix
from wingbeat.bem.geometry import Polygon, thin_ellipse_section
from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray, exp_so3, hat
from wingbeat.multibody.added_inertia import wing_stations
from wingbeat.multibody.flymodel import FlyConfig, wing_relative_motion

if TYPE_CHECKING:
    from wingbeat.case import Case

__all__ = ["WingPairCoupling", "WingsOverlapError", "flight_pair", "wing_pair_coupling"]

#: Sample times per wingbeat and BEM elements per section of the default tables.
SAMPLES, ELEMENTS = 64, 96
_EX = np.array([1.0, 0.0, 0.0])
Pose = tuple[FloatArray, FloatArray]  # (R_rel, joint position) of a wing in body axes
_Linear = tuple[FloatArray, FloatArray, FloatArray]  # (s0, dm(s0), d dm / d s) of a strip pair


class WingsOverlapError(InputError):
    """The two wings' sections pass through each other: the pair's added mass is not defined."""


def _plane_pose(pose: Pose, r: float, left: bool) -> tuple[FloatArray, FloatArray]:
    """Plane coordinates ``(P_y, P_z, theta)`` of the section at r, and its chord ``c`` (body axes)."""
    R, p = pose
    P = p + r * R[:, 0]
    c = -R[:, 1] if left else R[:, 1]  # the left wing's y runs from trailing to leading edge
    return np.array([P[1], P[2], math.atan2(c[2], c[1])]), c


def _velocity_map(pose: Pose, r: float, c: FloatArray) -> FloatArray:
    """``(3, 6)``: the section's plane velocity (pivot along body y, z; chord's turn about body x)
    from the wing's twist in its axes."""
    R = pose[0]
    J = np.zeros((3, 6))
    J[:2, :3] = R[1:3, :]
    J[:2, 3:] = -r * (R @ hat(_EX))[1:3, :]
    grad = np.array([0.0, -c[2], c[1]]) / (c[1] ** 2 + c[2] ** 2)  # d theta / d c
    J[2, 3:] = np.cross(c, grad) @ R
    return J


def _rotated(m: FloatArray, theta: float) -> FloatArray:
    """The 3x3 matrix ``m`` of a section (own frame, about its pivot) turned by ``theta``, in the plane's axes."""
    c, s = math.cos(theta), math.sin(theta)
    Q = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    out: FloatArray = Q @ m @ Q.T
    return out


def _wrap(d: FloatArray) -> FloatArray:
    """Plane-coordinate differences with the angles (entries 2, 5) wrapped to (-pi, pi]."""
    d = d.copy()
    d[[2, 5]] = (d[[2, 5]] + np.pi) % (2 * np.pi) - np.pi
    return d


class _Strip:
    """One span station's section pair: the BEM interaction ``dm(s)`` and its linearisation."""

    def __init__(self, case: Case, radius_m: float, width_m: float, chord_m: float, elements: int):
        m = case.morphology
        self.r, self.w, self.chord = float(radius_m), float(width_m), float(chord_m)
        self.rho = case.environment.density_kg_m3
        self.section: Polygon = thin_ellipse_section(chord_m, m.thickness_m, m.pivot_fraction, elements)
        self.alone = np.asarray(added_mass_matrix(self.section, self.rho), dtype=float)
        self.half_axes = (0.5 * chord_m, m.thickness_m)
        self.centre_x = (0.5 - m.pivot_fraction) * chord_m  # the ellipse's centre from the pivot

    def _check_apart(self, s: FloatArray, t: float) -> None:
        """Refuse sections that touch (a node of one inside the other's ellipse): the BEM of
        overlapping bodies means nothing."""
        a, b = self.half_axes
        nodes = np.asarray(self.section.nodes, dtype=float)
        for i, j in ((0, 3), (3, 0)):
            cj, sj = math.cos(s[j + 2]), math.sin(s[j + 2])
            pts = nodes @ np.array([[cj, sj], [-sj, cj]]) + s[j : j + 2]  # section j in the plane
            ci, si = math.cos(s[i + 2]), math.sin(s[i + 2])
            loc = (pts - s[i : i + 2]) @ np.array([[ci, -si], [si, ci]])  # ... in section i's frame
            if np.any(((loc[:, 0] - self.centre_x) / a) ** 2 + (loc[:, 1] / b) ** 2 < 1.0):
                raise WingsOverlapError(
                    "kinematics",
                    f"the wings' sections at r = {self.r * 1e3:.3g} mm overlap at t = {t:.4g} s (the "
                    "wings pass through each other); the wing-wing added mass needs them apart",
                )

    def interaction(self, s: FloatArray) -> FloatArray:
        """``dm(s)`` (6, 6): the pair's BEM matrix in the plane minus each section alone."""
        sec = self.section
        bodies = [sec.moved(s[0], s[1], s[2]), sec.moved(s[3], s[4], s[5])]
        ref = np.array([[s[0], s[1]], [s[3], s[4]]])
        m = np.asarray(added_mass_matrix(bodies, self.rho, ref), dtype=float)
        m[:3, :3] -= _rotated(self.alone, s[2])
        m[3:, 3:] -= _rotated(self.alone, s[5])
        return m

    def linearised(self, s0: FloatArray, t: float) -> _Linear:
        """``(s0, dm(s0), d dm / d s_j (6, 6, 6))`` by central differences. ``dm`` does not change
        when both sections move together, so the right section's translations are minus the
        left's (9 BEM solutions, not 13)."""
        self._check_apart(s0, t)
        steps = np.array([1e-4 * self.chord, 1e-4 * self.chord, 1e-4] * 2)
        dd = np.empty((6, 6, 6))
        for j in (2, 3, 4, 5):
            e = np.zeros(6)
            e[j] = steps[j]
            dd[j] = (self.interaction(s0 + e) - self.interaction(s0 - e)) / (2 * steps[j])
        dd[0], dd[1] = -dd[3], -dd[4]
        return s0, self.interaction(s0), dd

    def matrix(self, lin: _Linear, right: Pose, left: Pose) -> FloatArray:
        """``w J^T dm J`` (12, 12) at the wing poses, with ``dm`` linearised about ``lin``."""
        s0, dm0, dd = lin
        sR, cR = _plane_pose(right, self.r, False)
        sL, cL = _plane_pose(left, self.r, True)
        dm = dm0 + np.tensordot(_wrap(np.concatenate([sR, sL]) - s0), dd, axes=1)
        J = np.zeros((6, 12))
        J[:3, :6] = _velocity_map(right, self.r, cR)
        J[3:, 6:] = _velocity_map(left, self.r, cL)
        out: FloatArray = self.w * (J.T @ dm @ J)
        return out


def _moved(pose: Pose, direction: int, eps: float) -> Pose:
    """A wing's relative pose after ``H exp(eps e_direction)`` (twists ordered (v, omega))."""
    R, p = pose
    e = np.zeros(3)
    e[direction % 3] = eps
    return (R, p + R @ e) if direction < 3 else (R @ exp_so3(e), p)


class WingPairCoupling:
    """The wing-wing added mass of a case's prescribed wingbeat (module docstring).

    ``matrix(t)`` (12, 12) acts on ``(V_R, V_L)``, the twists of bodies ``WINGS`` in their axes;
    ``rate(t)`` is its time derivative; ``rho(t, x, R, V)`` (3, 6) the configuration loads on the
    body and both wings (their axes).
    """

    BODY, WINGS = 0, (1, 2)

    def __init__(
        self, case: Case, config: FlyConfig = FlyConfig(), samples: int = SAMPLES, elements: int = ELEMENTS
    ):
        if int(samples) != samples or samples < 8:
            raise InputError("wing_interaction.samples", f"must be an integer >= 8, got {samples}")
        if int(elements) != elements or elements < 16:
            raise InputError("wing_interaction.elements", f"must be an integer >= 16, got {elements}")
        kin = case.kinematics
        self.period_s = kin.period_s
        sts = wing_stations(case)
        chords = case.morphology.chord(np.array([st.radius_m for st in sts]))
        self.strips = [
            _Strip(case, st.radius_m, st.width_m, float(ch), int(elements))
            for st, ch in zip(sts, chords, strict=True)
        ]
        t = np.arange(int(samples)) * self.period_s / samples
        ang = kin.evaluate(t)
        (RR, wR, _), (RL, wL, _) = wing_relative_motion(ang, left=False), wing_relative_motion(ang, left=True)
        pR, pL = config.joint(0), config.joint(1)
        M = np.empty((len(t), 12, 12))
        D = np.empty((len(t), 12, 12, 12))
        memo: dict[tuple[float, ...], _Linear] = {}
        for n in range(len(t)):
            M[n], D[n] = self._sample((RR[n], pR), (RL[n], pL), float(t[n]), memo)
        # dM/dt at the samples from the pose derivatives along the wings' relative motion, so that
        # the rate of the interpolated M agrees with rho (the energy balance)
        xi = np.zeros((len(t), 12))
        xi[:, 3:6], xi[:, 9:12] = wR, wL
        dM = np.einsum("nd,ndab->nab", xi, D)
        tt = np.append(t, self.period_s)
        self._M = CubicHermiteSpline(tt, np.concatenate([M, M[:1]]), np.concatenate([dM, dM[:1]]), axis=0)
        self._D = CubicSpline(tt, np.concatenate([D, D[:1]]), bc_type="periodic", axis=0)
        self._dM = self._M.derivative()

    def _sample(
        self, right: Pose, left: Pose, t: float, memo: dict[tuple[float, ...], _Linear]
    ) -> tuple[FloatArray, FloatArray]:
        """M_int and its 12 pose derivatives (right wing, left wing) at one configuration
        (``memo``: the strips' linearisations by plane configuration, shared by the samples)."""
        lins = []
        for k, st in enumerate(self.strips):
            sR, _ = _plane_pose(right, st.r, False)
            sL, _ = _plane_pose(left, st.r, True)
            s0 = np.concatenate([sR, sL])
            # a symmetric wingbeat repeats its plane configurations half a wingbeat later
            key = (k, *np.round(s0 / np.array([st.chord, st.chord, 1.0] * 2), 10).tolist())
            if key not in memo:
                memo[key] = st.linearised(s0, t)
            lins.append(memo[key])

        def total(r: Pose, lft: Pose) -> FloatArray:
            out: FloatArray = sum(
                (st.matrix(lin, r, lft) for st, lin in zip(self.strips, lins, strict=True)),
                np.zeros((12, 12)),
            )
            return out

        D = np.empty((12, 12, 12))
        scale = self.strips[-1].r
        for d in range(12):
            side, j = divmod(d, 6)
            eps = 1e-5 * (scale if j < 3 else 1.0)
            if side == 0:
                plus, minus = total(_moved(right, j, eps), left), total(_moved(right, j, -eps), left)
            else:
                plus, minus = total(right, _moved(left, j, eps)), total(right, _moved(left, j, -eps))
            D[d] = (plus - minus) / (2 * eps)
        return total(right, left), D

    def _phase(self, t: float) -> float:
        return float(t) % self.period_s

    def matrix(self, t: float) -> FloatArray:
        """``M_int(t)`` (12, 12)."""
        out: FloatArray = self._M(self._phase(t))
        return out

    def rate(self, t: float) -> FloatArray:
        """``dM_int/dt`` (12, 12)."""
        out: FloatArray = self._dM(self._phase(t))
        return out

    def pose_derivatives(self, t: float) -> FloatArray:
        """``D_{i, xi} M_int`` (12, 12, 12) of the right and the left wing, directions (v, omega)."""
        out: FloatArray = self._D(self._phase(t))
        return out

    def rho(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """``rho_i = 1/2 V_W^T D_i V_W`` (3, 6) on body, right and left wing (their axes). The
        body's follows from the wings' by the invariance under a rigid motion of all three,
        ``rho_B = -sum_w Ad_w^T rho_w`` at the current relative poses, so that the three cancel
        on the fly as a whole to the last bit: the impulse is conserved whatever the tables' error."""
        VW = np.concatenate([V[1], V[2]])
        out = np.zeros((3, 6))
        out[1:] = 0.5 * np.einsum("a,dab,b->d", VW, self.pose_derivatives(t), VW).reshape(2, 6)
        for w in (1, 2):
            Rr = R[0].T @ R[w]
            p = R[0].T @ (x[w] - x[0])
            out[0, :3] -= Rr @ out[w, :3]
            out[0, 3:] -= hat(p) @ Rr @ out[w, :3] + Rr @ out[w, 3:]
        return out


_TABLES: dict[tuple[str, FlyConfig, int, int], WingPairCoupling] = {}


def wing_pair_coupling(
    case: Case, config: FlyConfig = FlyConfig(), samples: int = SAMPLES, elements: int = ELEMENTS
) -> WingPairCoupling:
    """:class:`WingPairCoupling`, built once per process for a case's content (its fingerprint:
    the table takes seconds, and every flight of the same case and fly shares it)."""
    key = (case.fingerprint(), config, int(samples), int(elements))
    if key not in _TABLES:
        if len(_TABLES) >= 8:
            _TABLES.pop(next(iter(_TABLES)))
        _TABLES[key] = WingPairCoupling(case, config, samples, elements)
    return _TABLES[key]


def flight_pair(
    case: Case, config: FlyConfig, wanted: bool | None
) -> tuple[WingPairCoupling | None, str | None]:
    """The pair coupling of a flight and, if it is left out, why.

    ``wanted`` True: required (a wingbeat whose wings overlap is refused); None: included when
    the wings stay apart, else left out with the reason returned (the caller says so); False: off.
    """
    if wanted is False:
        return None, None
    try:
        return wing_pair_coupling(case, config), None
    except WingsOverlapError as err:
        if wanted:
            raise
        return None, f"wing-wing added mass left out: {err.message}"
