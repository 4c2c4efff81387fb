"""Kicks: the perturbations of a closed-loop flight (an angle, a rate or an angular impulse about
a body axis at the start of a wingbeat), and their command-line spelling."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import SO3
from wingbeat.multibody.bodystate import BodyState, State, fly_state

if TYPE_CHECKING:
    from wingbeat.multibody.dae import MultibodySystem
    from wingbeat.multibody.fly import FreeFlight
    from wingbeat.multibody.flygrid import Motion

__all__ = ["AXES", "Kick", "apply_kick", "parse_kick"]

#: Body axes of kicks and attitude errors: roll about x (forward), pitch about y (to the right
#: wing; pitch > 0 is nose down), yaw about z (up).
AXES = ("roll", "pitch", "yaw")


@dataclass(frozen=True)
class Kick:
    """A perturbation about a body axis at the start of wingbeat ``cycle``.

    Attributes
    ----------
    axis : "roll", "pitch" or "yaw"
    kind : "angle" (rad: the body is turned, the wings with it, its velocities kept),
        "rate" (rad/s added to the body's angular velocity) or "impulse" (N m s: an angular
        impulse on the body, shared with the wings through the joints)
    value : float, in the unit of ``kind``
    cycle : int >= 0
    """

    axis: str
    kind: str
    value: float
    cycle: int

    def __post_init__(self) -> None:
        if self.axis not in AXES:
            raise InputError("perturb", f"axis must be one of {', '.join(AXES)}, got {self.axis!r}")
        if self.kind not in ("angle", "rate", "impulse"):
            raise InputError("perturb", f"kind must be angle, rate or impulse, got {self.kind!r}")
        if self.cycle < 0:
            raise InputError("perturb", f"cycle must be >= 0, got {self.cycle}")


_UNITS = {"deg": ("angle", np.pi / 180), "rad": ("angle", 1.0), "deg/s": ("rate", np.pi / 180)}
_UNITS |= {"rad/s": ("rate", 1.0), "Nms": ("impulse", 1.0)}


def parse_kick(text: str) -> Kick:
    """``AXIS:VALUE UNIT@cycleK``, e.g. ``pitch:40deg@cycle3``, ``roll:-2000deg/s@cycle2``,
    ``yaw:1e-13Nms@cycle0``; units deg, rad, deg/s, rad/s, Nms."""
    m = re.fullmatch(r"\s*(\w+):([-+0-9.eE]+)\s*(deg/s|rad/s|deg|rad|Nms)@cycle(\d+)\s*", text)
    if m is None:
        raise InputError(
            "--perturb",
            f"expected AXIS:VALUE UNIT@cycleK (e.g. pitch:40deg@cycle3; units deg, rad, deg/s, rad/s, Nms), got {text!r}",
        )
    try:
        value = float(m.group(2))
    except ValueError:
        raise InputError("--perturb", f"not a number: {m.group(2)!r}") from None
    kind, scale = _UNITS[m.group(3)]
    return Kick(m.group(1), kind, value * scale, int(m.group(4)))


def apply_kick(
    flight: FreeFlight, system: MultibodySystem, motion: Motion, t: float, state: State, kick: Kick
) -> State:
    """``state`` after ``kick`` (see :class:`Kick`)."""
    x, R, V = state
    body = BodyState.of(0, t, x, R, V)
    e = np.eye(3)[AXES.index(kick.axis)]
    if kick.kind == "angle":
        Rk = body.attitude @ SO3.exp(kick.value * e).matrix  # about the body axis
        body = BodyState(0, t, body.position_m, Rk, body.velocity_m_s, body.omega_rad_s)
        return fly_state(flight, system, motion, t, body)
    if kick.kind == "rate":
        body = BodyState(
            0, t, body.position_m, body.attitude, body.velocity_m_s, body.omega_rad_s + kick.value * e
        )
        return fly_state(flight, system, motion, t, body)
    V = V.copy()  # angular impulse on the body: M dV = dP, then the joints share it (projection in M)
    M, _ = system.inertia(t)
    V[0] += np.linalg.solve(M[0], np.concatenate([np.zeros(3), kick.value * e]))
    return system.project(t, x, R, V)
