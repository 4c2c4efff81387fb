"""Kicks: the perturbations of a closed-loop flight (an angle, a rate or an angular impulse about
a body axis at the start of a wingbeat), and their command-line spelling."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from wingbeat.errors import InputError

__all__ = ["AXES", "Kick", "parse_kick"]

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
