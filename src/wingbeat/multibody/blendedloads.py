"""A blend of the coupled quasi-steady loads and the full model's plates: a homotopy for a trim.

The plates' hover of the Mars vehicle lies far from the quasi-steady one (released from the QS
trim its plates pitch the body by 26 deg in one wingbeat), too far for Newton's method on the
one-wingbeat residual (docs/flight_control.md). :class:`BlendedLoads` gives the released
wingbeat the loads ``(1 - w) Q_qs + w Q_plates``, so that a trim can be followed in steps of
``w`` from the QS trim (``w = 0``, exactly) to the plates' (``w = 1``,
:mod:`~wingbeat.multibody.continuation`). The blend is a device of that solver, not a model:
only ``w = 1`` is a result. The plates step whatever ``w`` is (their wake does not depend on
it: they see the body's motion, not its loads).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from wingbeat.liegroup import FloatArray

if TYPE_CHECKING:
    import numpy as np

    from wingbeat.multibody.flyloads import CoupledQuasiSteadyLoads
    from wingbeat.multibody.flylockstep import LockstepFullLoads

__all__ = ["BlendedLoads"]


class BlendedLoads:
    """``(1 - weight)`` of ``qs`` plus ``weight`` of ``plates`` (a :class:`LoadModel`); the
    plates' stepping and saved state are theirs (:meth:`advance`, :meth:`state`, ...).

    Parameters
    ----------
    qs : CoupledQuasiSteadyLoads
        With the added inertia's term left out (it is in the mass matrix, as for the plates).
    plates : LockstepFullLoads
    weight : float
        The plates' share, in [0, 1].
    """

    quasi_hover = False

    def __init__(self, qs: CoupledQuasiSteadyLoads, plates: LockstepFullLoads, weight: float):
        if not 0.0 <= weight <= 1.0:
            raise ValueError(f"BlendedLoads: weight must be in [0, 1], got {weight}")
        self.qs, self.plates, self.weight = qs, plates, float(weight)
        self.hover = plates.hover

    def __call__(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """The blended loads (3, 6) at stage time ``t``."""
        w = self.weight
        out: FloatArray = (1.0 - w) * self.qs(t, x, R, V) + w * self.plates(t, x, R, V)
        return out

    def power(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """The blended aerodynamic power (W) of the (right, left) wing."""
        w = self.weight
        out: FloatArray = (1.0 - w) * self.qs.power(t, x, R, V) + w * self.plates.power(t, x, R, V)
        return out

    def advance(self, i: int, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> None:
        """Step the plates (:meth:`LockstepFullLoads.advance`)."""
        self.plates.advance(i, t, x, R, V)

    def start(self, t_end: float | None = None) -> None:
        self.plates.start(t_end)

    def restore(self, d: dict[str, np.ndarray]) -> None:
        self.plates.restore(d)

    def state(self) -> dict[str, np.ndarray]:
        return self.plates.state()

    def state_jumped(self) -> None:
        self.plates.state_jumped()

    def resolution(self) -> dict[str, list[float]]:
        return self.plates.resolution()
