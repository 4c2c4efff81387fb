"""The Mars vehicle's full model converges on the whole wing (docs/full_model.md, "Convergence").

fruitfly-mars is periodic (its cycle means scatter 0.3 %), so its ladder is not blurred by a
chaotic wake, and its preset's wake merging (anywhere, wingbeat.cases) makes every rung cost
seconds. References: the model's own refined answers; what is tested is that refining moves
the means by less than the stated tolerance, and that the change shrinks with each refinement
(a limit exists). 4 wingbeats from rest, means over the last 2.
"""

import numpy as np

import wingbeat as wb
from wingbeat.strip import FullModel

MARS = wb.load_case("fruitfly-mars")


def _means(steps_per_cycle: int = 100, per_chord: float = 40.0, elements: int = 10) -> np.ndarray:
    case = MARS.with_updates(
        numerics={"steps_per_cycle": steps_per_cycle},
        full_model={
            "min_steps_per_chord": per_chord,
            "vortex_elements": elements,
            "cycles": 4,
            "average_cycles": 2,
        },
    )
    s = FullModel(case).run().summary.models.full
    return np.array([s.mean_lift_N, s.mean_drag_N, s.mean_power_W])


def _change(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(b / a - 1.0)))


def test_mars_whole_wing_converges_in_the_time_step():
    """100 -> 200 steps per cycle with >= 40 -> 80 plate steps per chord: within 1.5 % (measured
    Dec 2026 over 6 wingbeats: lift -0.09 %, drag +0.94 %, power -0.06 %; the next rung, 400
    and 160, moves them by 0.05 % or less)."""
    assert _change(_means(100, 40.0), _means(200, 80.0)) < 0.015


def test_mars_whole_wing_element_refinement_shrinks():
    """N_v 10 -> 20 -> 40 plate elements: each doubling moves the means by less than 3 %, and
    the second by less than the first (measured over 6 wingbeats: lift +2.3 %, +1.4 %; then
    +0.85 % and +0.45 % at 80 and 160)."""
    c10, c20, c40 = (_means(elements=n) for n in (10, 20, 40))
    assert _change(c10, c20) < 0.03 and _change(c20, c40) < 0.03, (c10, c20, c40)
    assert _change(c20, c40) < 0.8 * _change(c10, c20)
