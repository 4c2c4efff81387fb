"""Wing planform c(r), uniform scaling, and mass properties of body and wings.

The thesis traced a photograph of a Drosophila wing that is not available (thesis 6.1.1).
We use a documented substitute (``docs/conventions.md``, docs/model.md section 2): a
beta-distribution chord

    c(r) / cbar = rhat^(p-1) (1 - rhat)^(q-1) / B(p, q),   rhat = r / R,

with ``p = r1 nu``, ``q = (1 - r1) nu``, ``nu = r1 (1 - r1) / (r2^2 - r1^2) - 1``, which
reproduces the non-dimensional radii of the first and second moments of area exactly.
The Drosophila values r1 = 0.53, r2 = 0.58 (r3 = 0.62) are those of a digitised
D. melanogaster outline quoted in the project's model notes (docs/model.md section 2); the
beta-distribution description of insect planforms is Ellington's (1984), "The aerodynamics
of hovering insect flight. II. Morphological parameters", Phil. Trans. R. Soc. Lond. B 305,
17-40. With these values the third-moment radius of the fit is 0.618 (outline: 0.62).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.special import beta as beta_fn

from wingbeat.errors import InputError


@dataclass(frozen=True)
class BetaPlanform:
    """Non-dimensional chord chat(rhat) = c / cbar, a beta distribution matching r1, r2.

    Parameters
    ----------
    r1_hat, r2_hat : float
        Radii of the first and second moments of area over the wing length,
        0 < r1 < r2 < 1 with r2^2 < r1 (a chord that exists).
    """

    r1_hat: float = 0.53
    r2_hat: float = 0.58

    def __post_init__(self):
        r1, r2 = self.r1_hat, self.r2_hat
        if not 0 < r1 < r2 < 1 or not r2**2 < r1:
            raise InputError(
                "morphology.r2_hat", f"need 0 < r1_hat < r2_hat < sqrt(r1_hat) < 1; got r1={r1}, r2={r2}"
            )

    @property
    def shape_parameters(self) -> tuple[float, float]:
        """(p, q) of the beta distribution."""
        r1, r2 = self.r1_hat, self.r2_hat
        nu = r1 * (1 - r1) / (r2**2 - r1**2) - 1
        return r1 * nu, (1 - r1) * nu

    def chord(self, rhat: np.ndarray) -> np.ndarray:
        """chat(rhat), mean value 1 over [0, 1]."""
        p, q = self.shape_parameters
        rhat = np.asarray(rhat, dtype=float)
        return rhat ** (p - 1) * (1 - rhat) ** (q - 1) / beta_fn(p, q)

    def moment(self, k: int, power: int = 1) -> float:
        """Exact int_0^1 rhat^k chat^power drhat (power 1 or 2)."""
        p, q = self.shape_parameters
        if power == 1:
            return beta_fn(p + k, q) / beta_fn(p, q)
        if power == 2:
            return beta_fn(2 * p - 1 + k, 2 * q - 1) / beta_fn(p, q) ** 2
        raise ValueError("power must be 1 or 2")


@dataclass(frozen=True)
class RectangularPlanform:
    """Constant chord, chat = 1 (useful for closed-form checks)."""

    def chord(self, rhat: np.ndarray) -> np.ndarray:
        """chat(rhat) = 1."""
        return np.ones_like(np.asarray(rhat, dtype=float))

    def moment(self, k: int, power: int = 1) -> float:
        """Exact int_0^1 rhat^k chat^power drhat = 1 / (k + 1)."""
        return 1.0 / (k + 1)


Planform = BetaPlanform | RectangularPlanform


@dataclass(frozen=True)
class Morphology:
    """Geometry and mass properties of the vehicle (thesis Tables 6.1 and 6.3).

    Parameters
    ----------
    wing_length_m : float
        R (m).
    mean_chord_m : float
        cbar (m); wing area S = R cbar.
    thickness_m : float
        b (m), used as the semi-minor axis of the elliptic section for added inertia.
    pivot_fraction : float
        x0, pitching axis position from the leading edge in chords, in [0, 1].
    body_mass_kg, wing_mass_kg : float
        Masses (kg).
    wing_inertia_kg_m2 : ndarray (3, 3)
        Wing inertia about the joint in the wing frame (x span, y chord, z normal).
    planform : Planform
        Non-dimensional chord distribution.
    """

    wing_length_m: float
    mean_chord_m: float
    thickness_m: float
    pivot_fraction: float
    body_mass_kg: float
    wing_mass_kg: float
    wing_inertia_kg_m2: np.ndarray
    planform: Planform = field(default_factory=BetaPlanform)

    @property
    def wing_area_m2(self) -> float:
        """S = R cbar (m^2)."""
        return self.wing_length_m * self.mean_chord_m

    @property
    def total_mass_kg(self) -> float:
        """Body plus two wings (kg)."""
        return self.body_mass_kg + 2.0 * self.wing_mass_kg

    def chord(self, r_m: np.ndarray) -> np.ndarray:
        """Chord c(r) (m) at radius r (m) from the wing root."""
        return self.mean_chord_m * self.planform.chord(np.asarray(r_m) / self.wing_length_m)

    def weight_per_wing_N(self, gravity_m_s2: float) -> float:
        """Half the total weight (N): what each wing must lift in hover (docs/model.md section 9)."""
        return self.total_mass_kg * gravity_m_s2 / 2.0

    def scaled(self, n: float) -> Morphology:
        """Uniform scaling of the wings by n (thesis 6.2.1): lengths n, mass n^3, inertia n^5.

        The body mass is unchanged (the thesis' Mars vehicle keeps the fly's body).
        """
        if not n > 0:
            raise InputError("scale", f"must be > 0, got {n}")
        return replace(
            self,
            wing_length_m=self.wing_length_m * n,
            mean_chord_m=self.mean_chord_m * n,
            thickness_m=self.thickness_m * n,
            wing_mass_kg=self.wing_mass_kg * n**3,
            wing_inertia_kg_m2=np.asarray(self.wing_inertia_kg_m2) * n**5,
        )


def gauss_stations(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on rhat in [0, 1] for spanwise integrals (copies of
    the cached rule: the coupled loads ask for it at every integrator stage)."""
    x, w = _gauss_rule(int(n))
    return x.copy(), w.copy()


@functools.lru_cache(maxsize=32)
def _gauss_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def r2_radius_hat(planform: Planform) -> float:
    """Non-dimensional radius of the second moment of area, sqrt(int rhat^2 chat)."""
    return math.sqrt(planform.moment(2))
