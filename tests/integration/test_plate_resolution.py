"""The full-coupled plates resolve the stroke the control inputs make, not only the case's own.

A trim's amplitude input speeds the stroke (the Mars vehicle's quasi-steady trim: +0.44 rad on
a half amplitude of pi/2). The plates' sub-steps are set so that an edge travels at most
1/``min_steps_per_chord`` chords per step (docs/full_model.md), so they must follow the
controlled motion. The reference is the rule's own definition evaluated on the pieces the plates
stepped (edge speed = pivot speed + pitch rate x the longer arm). Small settings: 3 stations, 10
steps per chord.
"""

import math

import numpy as np

from wingbeat.cases import load_case
from wingbeat.kinematics import time_grid
from wingbeat.multibody.closedloop import BodyState, ClosedLoopFlight
from wingbeat.multibody.flytrim import initial_state
from wingbeat.stations import station_motion, stations, substeps

SMALL = {"span_stations": 3, "min_steps_per_chord": 10.0, "cycles": 1, "average_cycles": 1}
N = 32  # integrator steps per wingbeat


def _nominal_substeps(case):
    t = time_grid(case.kinematics.frequency_hz, N, 1)
    fm, m = case.full_model, case.morphology
    return [
        substeps(
            station_motion(case.kinematics.evaluate(t), t, st.radius_m), st.chord_m, m.pivot_fraction, 10.0
        )
        for st in stations(m, fm.span_stations, fm.one_station)
    ]


def test_plates_resolve_the_stroke_of_an_amplitude_input():
    case = load_case("fruitfly-earth").with_updates(full_model=SMALL)
    u0 = np.array([0.0, 0.0, 0.0, 0.44])  # the stroke 28 % faster
    loop = ClosedLoopFlight(case, None, steps_per_cycle=N, aero="full-coupled")
    f = loop.flight
    x, R, V = initial_state(f, f.start_impulse())
    res = loop.run(1, start=(BodyState.of(0, 0.0, x, R, V), u0))
    got = res.info["plate_resolution"]
    nominal = _nominal_substeps(case)
    scale = 1 + 0.44 / (math.pi / 2)
    for m, m0 in zip(got["substeps"], nominal, strict=True):
        assert m >= m0
        assert m >= math.floor(0.9 * scale * m0)  # the stroke part of the edge speed scales by 1.28
    assert got["substeps"][-1] > nominal[-1]
    least = np.array(got["least_steps_per_chord"])
    # the body's own motion adds a little to the wings' edge speed: within 10 % of the setting
    assert np.all(least >= 0.9 * 10.0), least
    # with the case's own sub-steps the stroke would have been resolved in too few steps
    assert np.any(least * np.array(nominal) / np.array(got["substeps"]) < 0.85 * 10.0)


def test_zero_inputs_keep_the_case_sub_steps():
    case = load_case("fruitfly-earth").with_updates(full_model=SMALL)
    loop = ClosedLoopFlight(case, None, steps_per_cycle=N, aero="full-coupled")
    _, _, loads, _ = loop.build(np.zeros(4))
    assert loads.m == _nominal_substeps(case)


def test_a_map_steps_its_plates_alike_whatever_the_inputs():
    """A stroboscopic map on the plates keeps the sub-steps of its trim's inputs in every call:
    a finite-difference derivative would otherwise see a sub-step count jump."""
    from wingbeat.multibody.fullmap import FullCoupledMap
    from wingbeat.multibody.linearise import HoverTrim

    case = load_case("fruitfly-earth").with_updates(full_model=SMALL)
    loop = ClosedLoopFlight(case, None, steps_per_cycle=N, aero="full-coupled")
    f = loop.flight
    x, R, V = initial_state(f, f.start_impulse())
    trim = HoverTrim(BodyState.of(0, 0.0, x, R, V), np.array([0.0, 0.0, 0.0, 0.44]), 0.0, 0)
    fmap = FullCoupledMap(case, trim, steps_per_cycle=N, tethered=1)
    assert fmap.substeps == loop.build(trim.inputs)[2].m
    free = loop.build(np.zeros(4))[2].m  # the sub-steps of the inputs of another call
    assert free != fmap.substeps
    assert fmap.loop.build(np.zeros(4), fmap.substeps)[2].m == fmap.substeps
