"""Reference section motions for the vortex plate: impulsive start and fruit-fly hover.

The fruit-fly section follows docs/model.md section 1 (thesis 6.1-6.2, Table 6.2) at one
spanwise radius ``r``: the pivot moves along the stroke direction by ``x = r alpha(t)``
and the chord angle is ``theta = -beta(t)`` (docs/conventions.md).
"""

from __future__ import annotations

import numpy as np

from wingbeat.errors import InputError
from wingbeat.kinematics import SmoothKinematics, time_grid
from wingbeat.motion import PlanarMotion

#: Fruit fly on Earth (thesis Tables 6.1-6.2, docs/model.md sections 1-2): mean chord (m),
#: flapping frequency (Hz), the radius of the reference section (m) and the wing thickness (m,
#: the semi-minor axis of the BEM ellipse). The fluid is :data:`wingbeat.atmosphere.EARTH`.
FRUIT_FLY_CHORD = 6.7e-4
FRUIT_FLY_FREQUENCY = 167.3
FRUIT_FLY_RADIUS = 1.5e-3
FRUIT_FLY_THICKNESS = 2.5e-5


def impulsive_start(
    speed: float, angle_of_attack: float, chord: float, semichords: float, ds: float
) -> PlanarMotion:
    """Plate translating at constant ``speed`` in -x from rest at t = 0 (Wagner's problem).

    The leading edge leads; ``angle_of_attack`` (rad) > 0 puts the leading edge up, so
    the lift is +y. ``semichords`` is the distance travelled ``s = U t / (c/2)`` at the
    last step and ``ds`` its increment per step.
    """
    if not (speed > 0 and chord > 0 and semichords > 0 and ds > 0):
        raise InputError("impulsive_start", "speed, chord, semichords and ds must be > 0")
    n = int(round(semichords / ds)) + 1
    t = np.arange(n) * ds * 0.5 * chord / speed
    th = -angle_of_attack
    return PlanarMotion.from_functions(
        t,
        lambda t: (-speed * t, 0.0 * t, th + 0.0 * t),
        lambda t: (-speed + 0.0 * t, 0.0 * t, 0.0 * t),
        lambda t: (0.0 * t, 0.0 * t, 0.0 * t),
    )


def fruit_fly_section(
    radius: float = FRUIT_FLY_RADIUS,
    cycles: int = 1,
    steps_per_cycle: int = 100,
    kinematics: SmoothKinematics | None = None,
) -> PlanarMotion:
    """Section motion at ``radius`` (m) of the thesis fruit-fly hover (docs/model.md section 1).

    Defaults: f = 167.3 Hz, alpha_m = pi/2, K_a = 0.7, beta_m = pi/4, K_b = 2,
    beta_a = pi/2 (45 deg angle of attack at mid-stroke), sampled uniformly with
    ``steps_per_cycle`` steps per period from t = 0 (mid-downstroke).
    """
    if not radius > 0:
        raise InputError("radius", f"is {radius}; must be > 0")
    kin = kinematics or SmoothKinematics(frequency_hz=FRUIT_FLY_FREQUENCY)
    t = time_grid(kin.frequency_hz, steps_per_cycle, cycles)
    w = kin.evaluate(t)
    z = np.zeros_like(t)
    return PlanarMotion(
        t=t,
        x=radius * w.alpha,
        y=z,
        theta=-w.beta,
        x_dot=radius * w.alpha_dot,
        y_dot=z.copy(),
        theta_dot=-w.beta_dot,
        x_ddot=radius * w.alpha_ddot,
        y_ddot=z.copy(),
        theta_ddot=-w.beta_ddot,
    )


def jones_wagner(s: np.ndarray) -> np.ndarray:
    """R. T. Jones' approximation of Wagner's function, ``s`` in semichords travelled."""
    s = np.asarray(s, dtype=float)
    phi: np.ndarray = 1.0 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)
    return phi


__all__ = [
    "FRUIT_FLY_CHORD",
    "FRUIT_FLY_FREQUENCY",
    "FRUIT_FLY_RADIUS",
    "FRUIT_FLY_THICKNESS",
    "fruit_fly_section",
    "impulsive_start",
    "jones_wagner",
]
