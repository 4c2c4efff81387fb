"""A plate run in pieces (:class:`wingbeat.vortex.stepped.SteppedPlates`) against one run of the
whole motion: the same bits, through a save and restore too. The reference is the plate's
ordinary one-call run, an independent path through the same kernel."""

from __future__ import annotations

import numpy as np
import pytest

from wingbeat.motion import PlanarMotion
from wingbeat.vortex import VortexPlate
from wingbeat.vortex.cases import FRUIT_FLY_CHORD, fruit_fly_section
from wingbeat.vortex.stepped import SteppedPlates
from wingbeat.vortex.wake import future_boxes


def _piece(m: PlanarMotion, a: int, b: int) -> PlanarMotion:
    return PlanarMotion(**{k: getattr(m, k)[a:b] for k in PlanarMotion.__dataclass_fields__})


def _ahead(m: PlanarMotion, b: int, reach: float) -> np.ndarray | None:
    """The box of the plate from sample ``b`` to the end (None past the end)."""
    if b >= m.n_steps:
        return None
    boxes = np.empty((m.n_steps - b, 4))
    future_boxes(m.x[b:], m.y[b:], reach, boxes)
    return boxes[0]


@pytest.mark.parametrize("load", ["impulse", "kutta-joukowski"])
def test_pieces_give_the_bits_of_one_run(load: str) -> None:
    motion = fruit_fly_section(cycles=2, steps_per_cycle=200)
    u_ref = float(np.sqrt(np.mean(motion.x_dot**2 + motion.y_dot**2)))
    plate = VortexPlate(FRUIT_FLY_CHORD, 0.25, 10, lesp_reference_speed=u_ref, load=load)
    whole = plate.run(motion)
    reach = FRUIT_FLY_CHORD * 0.75
    # uneven pieces, a save and restore in the middle (into a fresh object)
    cuts = [0, 2, 3, 37, 150, 151, 260, 333, motion.n_steps]
    stepped = SteppedPlates([plate], [1.0])
    forces, moments = [], []
    for j, (a, b) in enumerate(zip(cuts, cuts[1:])):
        if j == 4:
            state = stepped.state()
            stepped = SteppedPlates([plate], [1.0])
            stepped.restore(state)
        (piece,) = stepped.advance([_piece(motion, a, b)], [_ahead(motion, b, reach)])
        forces.append(piece.force)
        moments.append(piece.moment)
    assert stepped.steps_done == [motion.n_steps]
    assert np.array_equal(np.concatenate(forces), whole.circulatory_force)
    assert np.array_equal(np.concatenate(moments), whole.circulatory_moment)
    nw = stepped.n_wake[0]
    assert nw == whole.wake_x.size
    assert np.array_equal(stepped.wakes[0].x[:nw], whole.wake_x)
    assert np.array_equal(stepped.wakes[0].gamma[:nw], whole.wake_gamma)


def test_refusals() -> None:
    with pytest.raises(ValueError, match="lesp_reference_speed"):
        SteppedPlates([VortexPlate(FRUIT_FLY_CHORD)], [1.0])
    plate = VortexPlate(FRUIT_FLY_CHORD, lesp_reference_speed=1.0)
    with pytest.raises(ValueError, match="two samples"):
        SteppedPlates([plate], [1.0]).advance([_piece(fruit_fly_section(), 0, 1)], [None])
