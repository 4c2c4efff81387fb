"""Wake management (issue 11): amalgamation keeps the cost per wingbeat bounded and the loads
those of the unmanaged wake, on the fruit fly's flapping sections.

Reference: the same section with ``merge_tolerance = 0`` (every shed vortex kept), an
independent run, not an earlier output. Tolerances of the issue: cycle-mean force within
0.5 %, instantaneous force within 2 % rms. The whole-wing figures (both presets) are in
docs/vortex.md, "Wake management".
"""

from __future__ import annotations

import numpy as np

import wingbeat as wb
from wingbeat.kinematics import time_grid
from wingbeat.stations import refine, station_motion, stations, substeps
from wingbeat.strip import vortex_plate

CASE = wb.load_case("fruitfly-earth")


def _station_run(k: int, cycles: int, base=CASE, **updates):
    fm = base.full_model
    kin = base.kinematics
    t = time_grid(kin.frequency_hz, base.numerics.steps_per_cycle, cycles)
    st = stations(base.morphology, fm.span_stations)[k]
    m = substeps(
        station_motion(kin.evaluate(t), t, st.radius_m),
        st.chord_m,
        base.morphology.pivot_fraction,
        fm.min_steps_per_chord,
    )
    tf = refine(t, m)
    case = base.with_updates(full_model=updates) if updates else base
    return vortex_plate(st.chord_m, case).run(
        station_motion(kin.evaluate(tf), tf, st.radius_m)
    ), tf.size // cycles


def _assert_loads_agree(managed, full, per: int) -> None:
    """The issue's tolerances over the last wingbeat: means within 0.5 %, 2 % rms."""
    last = slice(-per, None)
    f, g = managed.force_impulse[last], full.force_impulse[last]
    rms = np.sqrt(np.mean(np.sum(g**2, axis=1)))
    assert np.all(np.abs(f.mean(axis=0) - g.mean(axis=0)) < 0.005 * rms)
    assert np.sqrt(np.mean(np.sum((f - g) ** 2, axis=1))) < 0.02 * rms


def test_managed_wake_gives_the_loads_of_the_unmanaged_wake():
    """Mid-span station (r = 1.55 mm), two wingbeats from rest: the station meets its own wake
    on every return stroke, where a careless merge shows most."""
    managed, per = _station_run(3, 2)
    full, _ = _station_run(3, 2, merge_tolerance=0.0)
    assert managed.n_wake[-1] < 0.6 * full.n_wake[-1]  # it really merges
    _assert_loads_agree(managed, full, per)
    assert abs(managed.total_circulation[-1]) < 1e-12 * managed.circulation_scale[-1] + 1e-18


def test_wake_stops_growing_at_the_root():
    """The root strip never leaves its wake (its path is two chords long); unmanaged, its wake
    grows by two vortices a step for ever. Managed, it stops growing: the wake after six
    wingbeats is no larger than after three."""
    r, per = _station_run(0, 6)
    at = r.n_wake[per - 1 :: per]
    assert at[-1] <= 1.05 * at[2]
    assert at[-1] < 0.3 * 2 * r.n_wake.size  # far below one vortex per edge per step


def test_mars_vehicle_merges_in_the_swept_region_and_keeps_the_unmanaged_loads():
    """fruitfly-mars merges anywhere (``merge_distance_chords = 0``, wingbeat.cases): at Re ~ 10
    the blobs' cores grow to chords within a wingbeat, and the core-aware estimate alone bounds
    the error. Station 4 (r = 8.7 mm), two wingbeats from rest, against the unmanaged wake, and
    against the default rule's wake size (it merges vortices the plate meets again). On
    fruitfly-earth the same rule fails these tolerances at the same station (6.5 % rms, Dec
    2026): there the cores stay thin and the wake is chaotic."""
    mars = wb.load_case("fruitfly-mars")
    assert mars.full_model.merge_distance_chords == 0.0
    managed, per = _station_run(4, 2, mars)
    full, _ = _station_run(4, 2, mars, merge_tolerance=0.0)
    default, _ = _station_run(4, 2, mars, merge_distance_chords=0.5)
    assert managed.n_wake.max() < 0.5 * default.n_wake.max() < 0.5 * full.n_wake.max()
    _assert_loads_agree(managed, full, per)
