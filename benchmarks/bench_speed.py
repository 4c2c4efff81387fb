"""Speed of the full model over long runs and of the quasi-steady batch (issue 11), plain script:
``python benchmarks/bench_speed.py [--quick] [--earth]``.

(a) The whole wing, full model, case defaults (managed wake): ms per wingbeat at 1, 3, 10, 30
    and 100 cycles on both presets, and the ratio of the cost per wingbeat at 100 (or the
    longest run) to that at 3 cycles (target <= 1.3: a cost per wingbeat that does not grow).
(b) The same wing with the wake unmanaged (``merge_tolerance = 0``) at 1 and 2 cycles, side by
    side: the cost that grows with the square of the simulated time.
(c) One section, one cycle at the thesis resolution (100 steps, N_v = 10, thesis rule): the
    compiled plate against the plain-NumPy implementation of ``bench_vortex.py``.
(d) Quasi-steady wingbeats per second: ``QuasiSteady(case).run`` one at a time against
    :func:`wingbeat.qs_batch.batch_means` on 2,000 wingbeats (target >= 2,000 per second).

Targets (issue 11, this 2-core machine): <= 6 ms per wingbeat for the whole wing; cost per
wingbeat at 100 cycles within 1.3 times that at 3 cycles; >= 2,000 QS wingbeats per second.
All timings are after compilation; the machine is shared, so read the ratios.
"""

from __future__ import annotations

import dataclasses
import itertools
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, "..", "src"))
sys.path.insert(0, HERE)

import wingbeat as wb
from wingbeat.strip import FullModel, warm_up

TARGET_MS_PER_WINGBEAT = 6.0
TARGET_GROWTH = 1.3
TARGET_QS_PER_S = 2000.0


def per_wingbeat_ms(case, cycles: int) -> tuple[float, int]:
    """Solver ms per wingbeat of ``FullModel(case)`` over ``cycles`` cycles, and the largest wake."""
    r = FullModel(case).run(cycles=cycles)
    s = r.summary.models.need_full()
    return 1e3 * s.timing.per_cycle_s, max(int(sr.vortex.n_wake.max()) for sr in r.full_detail.sections)


def bench_long_runs(name: str, cycles: tuple[int, ...]) -> None:
    case = wb.load_case(name)
    print(f"(a) {name}, full model, defaults (merge tolerance {case.full_model.merge_tolerance:g}):")
    costs = {}
    for n in cycles:
        ms, nw = per_wingbeat_ms(case, n)
        costs[n] = ms
        print(
            f"    {n:4d} cycles: {ms:9.1f} ms per wingbeat   largest station wake {nw:6d}   "
            f"vs target {ms / TARGET_MS_PER_WINGBEAT:7.1f}x"
        )
    runs = sorted(costs)
    for a, b in itertools.pairwise(runs):  # the cost of the wingbeats a+1..b alone: does it still grow?
        marginal = (costs[b] * b - costs[a] * a) / (b - a)
        print(
            f"    wingbeats {a + 1}-{b}: {marginal:9.1f} ms per wingbeat (from the difference of the two runs)"
        )
    longest = max(costs)
    if 3 in costs and longest > 3:
        print(
            f"    cost per wingbeat at {longest} cycles / at 3 cycles: {costs[longest] / costs[3]:.2f} (target <= {TARGET_GROWTH})"
        )
    unmanaged = case.with_updates(full_model={"merge_tolerance": 0.0})
    print(f"(b) {name}, unmanaged wake, side by side:")
    for n in (1, 2):  # the unmanaged wake's cost grows with the square of the time: 3 cycles take ~10 min
        ms, nw = per_wingbeat_ms(unmanaged, n)
        print(
            f"    {n:4d} cycles: {ms:9.1f} ms per wingbeat   largest station wake {nw:6d}   "
            f"managed/unmanaged {costs.get(n, float('nan')) / ms:5.2f}"
        )


def bench_section() -> None:
    from bench_vortex import _best, numpy_plate

    from wingbeat.vortex import VortexPlate
    from wingbeat.vortex.cases import FRUIT_FLY_CHORD, fruit_fly_section
    from wingbeat.vortex.validation import THESIS_LITERAL

    motion = fruit_fly_section(100)
    plate = VortexPlate(FRUIT_FLY_CHORD, 0.25, 10, **THESIS_LITERAL)
    plate.run(motion)
    t_nb = _best(lambda: plate.run(motion), 20)
    t_np = _best(lambda: numpy_plate(motion, FRUIT_FLY_CHORD), 3)
    print(
        f"(c) one section cycle (100 steps, N_v = 10, thesis rule): compiled {1e3 * t_nb:7.2f} ms, "
        f"plain NumPy {1e3 * t_np:7.2f} ms, ratio {t_np / t_nb:6.1f}x"
    )


def bench_qs(n: int = 2000) -> None:
    case = wb.load_case("fruitfly-earth")
    k = case.kinematics
    kins = [
        dataclasses.replace(k, frequency_hz=150.0 + 0.01 * i, stroke_amplitude=1.3 + 1e-4 * i)
        for i in range(n)
    ]
    steps = case.numerics.steps_per_cycle
    args = (case.morphology, case.environment.density_kg_m3)
    wb.batch_means(*args, wb.stack_angles(kins[:4], steps), case.coefficients)  # compile or load the kernel
    t0 = time.perf_counter()
    m = wb.batch_means(*args, wb.stack_angles(kins, steps), case.coefficients, case.numerics.span_stations_qs)
    t_batch = time.perf_counter() - t0
    n_loop = 50
    t0 = time.perf_counter()
    for kin in kins[:n_loop]:
        c = case.with_updates(
            kinematics={
                "frequency_hz": kin.frequency_hz,
                "stroke_amplitude_deg": float(np.degrees(kin.stroke_amplitude)),
            }
        )
        wb.QuasiSteady(c).run(cycles=1)
    t_loop = (time.perf_counter() - t0) / n_loop
    print(
        f"(d) QS wingbeats per second: batch {n / t_batch:9.0f} (incl. kinematics evaluation; target "
        f">= {TARGET_QS_PER_S:.0f}), one analysis at a time {1 / t_loop:7.0f}, ratio {t_loop * n / t_batch:6.1f}x"
        f"   [mean lift of the first: {m.lift_N[0]:.4e} N]"
    )


def main() -> None:
    """``--quick``: 1, 2, 3 and 10 cycles; ``--upto N``: the cycle counts up to N; ``--earth`` /
    ``--mars``: that preset only; ``--long-only``: skip (c) and (d); ``--short-only``: only (c), (d)."""
    quick = "--quick" in sys.argv
    warm_up()
    if "--long-only" not in sys.argv:
        bench_qs()
        bench_section()
    if "--short-only" in sys.argv:
        return
    cycles = (1, 2, 3, 10) if quick else (1, 2, 3, 10, 30, 100)
    if "--upto" in sys.argv:
        upto = int(sys.argv[sys.argv.index("--upto") + 1])
        cycles = tuple(c for c in cycles if c <= upto)
    names = [
        n for n, flag in (("fruitfly-earth", "--earth"), ("fruitfly-mars", "--mars")) if flag in sys.argv
    ]
    for name in names or ("fruitfly-earth", "fruitfly-mars"):
        bench_long_runs(name, cycles)


if __name__ == "__main__":
    main()
