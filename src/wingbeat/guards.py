"""Checks before any work: physical guard rails of a case and the size of the work asked for.

The case schema bounds each field on its own; some failures come from combinations: a wing
whose tip or pitching edge would move faster than incompressible flow allows, or a run of
10^6 cycles that is refused only by a ``MemoryError`` a minute later. :func:`preflight_run`
checks both for ``wingbeat run`` and ``wingbeat case check`` (the same checks, so a case
that passes ``check`` does not crash ``run``); :func:`preflight_fly` and
:func:`preflight_study` do it for the other commands.

The work estimates are rough (factor of a few) cost models measured on the reference
machine (see ``docs/reliability.md``): their job is to refuse what would take days or more
memory than a workstation has, with the estimate in the message, before it starts. The
limits are :data:`MAX_WORK_S` and :data:`MAX_MEMORY_BYTES`; the environment variables
``WINGBEAT_MAX_WORK_S`` and ``WINGBEAT_MAX_MEMORY_GB`` raise them for a deliberate big run.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from wingbeat.errors import InputError

#: Default limits of one command's estimated work: a day of computing, 8 GB of memory.
MAX_WORK_S = 86400.0
MAX_MEMORY_BYTES = 8e9
#: Highest wing speed accepted (m/s): the models are incompressible (Mach < 0.3 in air).
MAX_WING_SPEED_M_S = 100.0


@dataclass(frozen=True)
class Estimate:
    """Estimated wall time (s) and peak memory (bytes) of some work, and what it is."""

    seconds: float
    bytes: float
    what: str

    def __add__(self, other: Estimate) -> Estimate:
        return Estimate(
            self.seconds + other.seconds, max(self.bytes, other.bytes), f"{self.what}; {other.what}"
        )


def limits() -> tuple[float, float]:
    """(seconds, bytes) limits, from the environment if set there."""
    try:
        sec = float(os.environ.get("WINGBEAT_MAX_WORK_S", MAX_WORK_S))
        mem = float(os.environ.get("WINGBEAT_MAX_MEMORY_GB", MAX_MEMORY_BYTES / 1e9)) * 1e9
    except ValueError:
        raise InputError("WINGBEAT_MAX_WORK_S/WINGBEAT_MAX_MEMORY_GB", "must be numbers") from None
    return sec, mem


def check_work(est: Estimate, hint: str) -> Estimate:
    """Refuse work over the limits, with the estimate and what to lower (``hint``)."""
    sec, mem = limits()
    if est.seconds > sec or est.bytes > mem:
        raise InputError(
            "work",
            f"estimated {est.seconds:.3g} s and {est.bytes / 1e9:.3g} GB ({est.what}); "
            f"the limit is {sec:.3g} s and {mem / 1e9:.3g} GB (WINGBEAT_MAX_WORK_S, "
            f"WINGBEAT_MAX_MEMORY_GB); lower {hint}",
        )
    return est


def wing_speeds(case) -> tuple[float, float]:
    """Peak tip speed (m/s) and peak speed of the chord's edges about the pitch axis (m/s)."""
    kin = case.kinematics
    t = np.arange(400) / (400 * kin.frequency_hz)
    a = kin.evaluate(t)
    R = case.morphology.wing_length_m
    tip = R * np.sqrt((a.alpha_dot * np.cos(a.gamma)) ** 2 + a.gamma_dot**2)
    edge = case.morphology.mean_chord_m * np.abs(a.beta_dot)
    return float(np.max(tip)), float(np.max(edge))


def physical_checks(case) -> None:
    """Refuse wing speeds beyond incompressible flow, and any non-finite derived quantity."""
    spec = case.spec.kinematics
    source = f" with the wingbeat of {spec.resolve(case.base_dir)}" if spec.type == "sampled" else ""
    with np.errstate(all="ignore"):
        tip, edge = wing_speeds(case)
    if not (math.isfinite(tip) and math.isfinite(edge)):
        raise InputError("kinematics", f"the wing angles' rates are not finite{source} (samples too close?)")
    if tip > MAX_WING_SPEED_M_S:
        raise InputError(
            "kinematics.frequency_hz",
            f"the wing tip would reach {tip:.3g} m/s (R = "
            f"{case.morphology.wing_length_m:g} m{source}); the models are "
            f"incompressible, allowed up to {MAX_WING_SPEED_M_S:g} m/s",
        )
    if edge > MAX_WING_SPEED_M_S:
        pitch = "the table's pitch angles" if source else "pitch_shape, pitch_amplitude_deg"
        raise InputError(
            "kinematics.pitch_shape" if not source else "kinematics.frequency_hz",
            f"the pitching chord's edges would reach {edge:.3g} m/s{source}; allowed up to "
            f"{MAX_WING_SPEED_M_S:g} m/s (lower the pitch rate: {pitch} or frequency_hz)",
        )
    w = case.weight_per_wing_N
    if not (math.isfinite(w) and w > 0):
        raise InputError("environment.gravity_m_s2", f"weight per wing is {w}; must be finite and > 0")


def quasi_steady_work(case, cycles: int) -> Estimate:
    """Cost model of the quasi-steady benchmark: ~0.6 us and ~250 bytes per sample and station."""
    n = case.numerics.steps_per_cycle * cycles
    cells = n * case.numerics.span_stations_qs
    return Estimate(
        6e-7 * cells,
        250.0 * cells + 1e8,
        f"quasi-steady: {n} steps x {case.numerics.span_stations_qs} stations",
    )


#: Cost model of the vortex plate (``wingbeat.vortex``), measured on the reference machine (2 cores,
#: shared with another heavy job, Dec 2026): one step costs ~1e-9 s per free-vortex pair (the O(N_w^2)
#: wake step; 1.07e10 pairs took 10.7 s with uncapped wakes, 4.9e8 pairs 0.31 s with amalgamation) and
#: ~3e-9 s per bound-element pair (200 elements: 0.025 s for 200 steps).
PLATE_PAIR_S = 1.0e-9
PLATE_ELEMENT_PAIR_S = 3e-9
#: Memory of a plate run per step (bytes): outputs (~25 series), element forces (40 bytes per element),
#: wake buffers.
PLATE_STEP_BYTES = 1500.0
PLATE_ELEMENT_BYTES = 40.0
#: With amalgamation (blob cores) a plate's wake stops growing: a vortex is merged once it lies
#: half a chord outside the region the plate still sweeps (docs/vortex.md, "Wake management"), so
#: the wake holds what was shed over the last ``NEAR_WAKE_CHORDS + LINGER_EXTENTS * extent`` chords
#: of pivot travel (``extent`` the size of the pivot's path in chords: a flapping plate keeps the
#: vortices it will meet again on the return stroke) plus :data:`FAR_WAKE_VORTICES` merged ones. A
#: plate whose path is shorter than half the merge distance is taken to keep its whole wake.
#: Measured peaks (Dec 2026, defaults, 2 wingbeats from rest, the fruit fly's six strips): what
#: was shed over 4.8 to 7.3 chords of travel at extents 1.9 to 3.6, 8.9 to 10.5 at 5.2, 15.5 to
#: 16.4 at 9.2 and 34.5 at the tip (26.4): about ``3 + 1.2 extent`` chords; the model takes twice
#: that (the wake still grows slowly over later wingbeats: the tip strip's 3922 at 2 became 4357
#: at 4). Earth 731 to 3922 vortices (tip), Mars 1374 to 5690 (tip).
NEAR_WAKE_CHORDS = 6.0
LINGER_EXTENTS = 2.5
FAR_WAKE_VORTICES = 600.0
#: A frame of ``wingbeat animate`` (matplotlib, 700 x 400 pixels, kept in memory until the GIF is
#: written): measured 0.23 s and ~1.5 MB a frame (200 frames: 46 s, peak memory +300 MB).
GIF_FRAME_S = 0.25
GIF_FRAME_BYTES = 1.6e6


@dataclass(frozen=True)
class PlateRun:
    """What the cost of a plate run depends on: steps, the pivot's path length and extent (chords)."""

    steps: int
    travel_chords: float
    extent_chords: float

    @classmethod
    def of_motion(cls, motion, chord: float, cycles: float = 1.0) -> PlateRun:
        """From a :class:`~wingbeat.motion.PlanarMotion`; ``cycles`` repeats a periodic one (steps, travel)."""
        travel = float(np.sum(np.hypot(np.diff(motion.x), np.diff(motion.y)))) / chord
        extent = float(np.hypot(np.ptp(motion.x), np.ptp(motion.y))) / chord
        return cls(int(round(motion.n_steps * cycles)), travel * cycles, extent)


def wake_cap(run: PlateRun, spec) -> float:
    """Largest wake (free vortices) of a plate run with the vortex settings ``spec`` (a VortexSpec).

    Without amalgamation (thesis or Rankine cores, ``merge_tolerance = 0``), or for a plate whose path
    is shorter than half the merge distance, the wake grows by :func:`shed_per_step` every step.
    """
    shed = shed_per_step(spec)
    full = float(shed) * run.steps
    if not amalgamates(spec) or run.travel_chords <= 0 or run.extent_chords < spec.merge_distance_chords / 2:
        return full
    chords = NEAR_WAKE_CHORDS + LINGER_EXTENTS * run.extent_chords
    return min(full, shed * run.steps / run.travel_chords * chords + FAR_WAKE_VORTICES)


def plate_seconds(run: PlateRun, spec) -> float:
    """Wall time (s) of a plate run: its wake grows by :func:`shed_per_step` a step up to :func:`wake_cap`.

    Sum over the steps of the pairs ``N_w (N_w + N_v)`` and ``N_v^2``, with ``N_w = min(shed i, cap)``
    (closed form: a ramp, then the cap).
    """
    shed, cap, n = shed_per_step(spec), wake_cap(run, spec), float(run.steps)
    ramp = min(n, cap / shed)
    rest = max(n - ramp, 0.0)
    sum_w2 = shed**2 * ramp**3 / 3 + cap**2 * rest
    sum_w = shed * ramp**2 / 2 + cap * rest
    nv = float(spec.vortex_elements)
    return PLATE_PAIR_S * (sum_w2 + nv * sum_w) + PLATE_ELEMENT_PAIR_S * nv**2 * n


def plate_bytes(run: PlateRun, spec, snapshots: int = 0) -> float:
    """Memory (bytes) of a plate run's outputs; each kept wake snapshot holds 2 steps slots of 25 bytes."""
    return run.steps * (PLATE_STEP_BYTES + PLATE_ELEMENT_BYTES * spec.vortex_elements + 50.0 * snapshots)


def amalgamates(spec) -> bool:
    """True if the plate amalgamates its far wake (blob cores and a positive tolerance)."""
    return spec.core_model == "blob" and spec.merge_tolerance > 0


def shed_per_step(spec) -> int:
    """Free vortices shed per plate step: the trailing edge, and the leading edge unless ``lev = "none"``."""
    return 1 if spec.lev == "none" else 2


def station_plates(case, cycles: int) -> list[PlateRun]:
    """The plate run of each strip station of the full model over ``cycles`` cycles.

    The steps include the station's sub-steps (``stations.substeps``, from ``min_steps_per_chord``),
    computed from one cycle of the station's motion as the model does.
    """
    from wingbeat import stations as strip_stations
    from wingbeat.kinematics import time_grid

    fm, kin, spc = case.full_model, case.kinematics, case.numerics.steps_per_cycle
    t = time_grid(kin.frequency_hz, spc, 1)
    runs = []
    with np.errstate(all="ignore"):
        ang = kin.evaluate(t)
        for st in strip_stations.stations(case.morphology, fm.span_stations, fm.one_station):
            m = strip_stations.station_motion(ang, t, st.radius_m)
            sub = strip_stations.substeps(
                m, st.chord_m, case.morphology.pivot_fraction, fm.min_steps_per_chord
            )
            one = PlateRun.of_motion(m, st.chord_m)
            # the samples miss the path's closing step: a cycle's travel is spc / (spc - 1) of theirs
            runs.append(
                PlateRun(spc * sub * cycles, one.travel_chords * spc / (spc - 1) * cycles, one.extent_chords)
            )
    return runs


def full_model_work(case, cycles: int) -> Estimate:
    """Cost model of the full model: per station a plate run (sub-steps, the wake up to its cap) and a BEM solve.

    Measured (``FullModel(case).run()``, 6 stations on 2 threads, Dec 2026, the 2 cores shared with
    another heavy job), wall time / estimate: fruitfly-earth 8 cycles 9.1 s / 29 s at 100 steps per
    cycle, 36 s / 79 s at 400; 24 cycles 38 s / 168 s (peak memory 0.31 GB / 0.37 GB); fruitfly-mars
    8 cycles 47 s / 97 s at 100, 53 s / 119 s at 400. The old model (wake growing every output step,
    no sub-steps) gave 3 s for all four 8-cycle runs and 1.3e5 s (refused) for 1000 steps x 30 cycles,
    now 2.1e4 s. The estimate is meant as an upper bound, 2 to 5 times the measured times; 1e5 steps
    per cycle x 1000 cycles is 7e14 s.
    """
    from wingbeat.strip import STATION_THREADS

    fm = case.full_model
    runs = station_plates(case, cycles)
    threads = max(
        1, min(STATION_THREADS or os.cpu_count() or 1, len(runs))
    )  # stations run in parallel threads
    seconds = sum(plate_seconds(r, fm) + 1e-10 * float(fm.bem_elements) ** 3 for r in runs) / threads
    n_out = case.numerics.steps_per_cycle * cycles
    memory = (
        sum(plate_bytes(r, fm, snapshots=6) for r in runs) + 2e3 * n_out + 24.0 * fm.bem_elements**2 + 2e8
    )
    return Estimate(
        seconds,
        memory,
        f"full model: {n_out} steps (up to {max(r.steps for r in runs)} plate steps "
        f"with sub-steps) x {len(runs)} stations, {fm.vortex_elements} vortex and "
        f"{fm.bem_elements} BEM elements",
    )


def section_work(
    run: PlateRun, spec, bem_elements: int = 0, snapshots: int = 0, gif_frames: int = 0
) -> Estimate:
    """Cost model of one 2D section in prescribed motion (``wingbeat section``/``animate``).

    ``spec``: the vortex settings (a VortexSpec); ``bem_elements``: the BEM added mass (``section``;
    0: none); ``snapshots``: wake snapshots kept (figures, frames); ``gif_frames``: frames drawn into
    a GIF (``animate``), each :data:`GIF_FRAME_S` and :data:`GIF_FRAME_BYTES` (all are held until the
    GIF is written).
    """
    seconds = plate_seconds(run, spec) + 1e-10 * float(bem_elements) ** 3 + GIF_FRAME_S * gif_frames
    memory = plate_bytes(run, spec, snapshots) + 24.0 * bem_elements**2 + 2e8 + GIF_FRAME_BYTES * gif_frames
    what = f"section: {run.steps} steps, {spec.vortex_elements} vortex elements"
    what += f", {bem_elements} BEM elements" if bem_elements else ""
    what += f", {snapshots} wake snapshots" + (f", {gif_frames} GIF frames" if gif_frames else "")
    return Estimate(seconds, memory, what)


def preflight_run(case, model: str = "both", cycles: int | None = None) -> Estimate:
    """All checks of ``wingbeat run`` before it computes (also what ``case check`` runs)."""
    physical_checks(case)
    with_full = model in ("full", "both")
    ncyc = cycles or (case.full_model.cycles if with_full else case.numerics.cycles)
    est = quasi_steady_work(case, ncyc)
    if with_full:
        est = est + full_model_work(case, ncyc)
    return check_work(est, "--cycles, numerics.steps_per_cycle or the element counts")


def mass_properties_checks(case) -> None:
    """The fly's rigid bodies must be physical: the wing inertia about its centre of mass > 0.

    The wing's centre of mass follows from the wing length (``r1 R``) and the product of
    inertia, so a consistent inertia becomes inconsistent when the length or mass is edited
    alone; the error names the case fields, not the multibody model's internals.
    """
    from wingbeat.multibody.fly import fly_bodies

    m = case.morphology
    try:
        fly_bodies(m)
    except InputError as exc:
        raise InputError(
            "morphology.wing_inertia_kg_m2",
            f"does not fit wing_length_m = {m.wing_length_m:g} m and "
            f"wing_mass_kg = {m.wing_mass_kg:g} kg ({exc.message})",
        ) from None


def preflight_fly(case, aero: str, cycles: int, steps_per_cycle: int) -> Estimate:
    """Checks of ``wingbeat fly``: physics, the fly's bodies (inertia), the integration's size."""
    physical_checks(case)
    mass_properties_checks(case)
    n = cycles * steps_per_cycle
    per_step = {
        "quasi-steady": 2e-3,
        "quasi-steady-coupled": 4e-3,
        "full": 2e-3,
        "full-coupled": 2e-2,
        "off": 1.5e-3,
    }
    est = Estimate(1.0 + per_step[aero] * n, 2e8 + 4e3 * n, f"free flight: {n} integrator steps")
    if aero == "full":
        est = est + full_model_work(case, case.full_model.cycles)
    elif aero == "full-coupled":  # both wings' plates, over the flight's cycles
        wing = full_model_work(case, cycles)
        est = est + wing + wing
    return check_work(est, "--cycles or --steps-per-cycle")


def preflight_study(cases: list) -> Estimate:
    """Checks of ``wingbeat study``: the physics of each variation's case and their summed work."""
    seconds, memory = 0.0, 0.0
    for c in cases:
        physical_checks(c)
        est = full_model_work(c, c.full_model.cycles)
        seconds, memory = seconds + est.seconds, max(memory, est.bytes)
    return check_work(
        Estimate(seconds, memory, f"study of {len(cases)} full-model runs"),
        "the case's full_model or numerics settings",
    )
