"""Benchmark of the Mars vehicle's wake merging, plain script:
``python benchmarks/bench_mars_merge.py [--cycles 2]``.

``fruitfly-mars`` merges its wake anywhere (``merge_distance_chords = 0``, wingbeat.cases),
where the default rule keeps every vortex within 0.5 chords of the region the plate sweeps.
Side by side in one process, the same whole-wing full model (``FullModel``) with the default
rule (the baseline) and with the preset's, kernels warmed first: wall time, largest strip
wake, and the difference of the last wingbeat's mean lift (the accuracy against the unmanaged
wake is in docs/vortex.md, "Wake management").
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import wingbeat as wb
from wingbeat.strip import FullModel


def run(case, cycles: int) -> tuple[float, int, float]:
    """Wall time (s), largest strip wake and last-wingbeat mean lift (N)."""
    t0 = time.perf_counter()
    r = FullModel(case).run(cycles=cycles)
    wall = time.perf_counter() - t0
    steps = case.numerics.steps_per_cycle
    lift = float(r.dataset["full_lift_total"].values[-steps:].mean())
    return wall, max(int(s.vortex.n_wake.max()) for s in r.full_detail.sections), lift


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cycles", type=int, default=2)
    a = ap.parse_args()
    case = wb.load_case("fruitfly-mars").with_updates(full_model={"average_cycles": 1})
    run(case, 1)  # compile / load the kernels
    base = run(case.with_updates(full_model={"merge_distance_chords": 0.5}), a.cycles)
    now = run(case, a.cycles)
    print(f"fruitfly-mars, full model, {a.cycles} wingbeats from rest (2 cores):")
    print(f"  default rule (0.5 chords): {base[0]:7.1f} s, largest strip wake {base[1]:6d}")
    print(f"  preset rule (anywhere):    {now[0]:7.1f} s, largest strip wake {now[1]:6d}")
    print(
        f"  speed-up x{base[0] / now[0]:.1f}; last wingbeat's mean lift differs by {100 * (now[2] / base[2] - 1):+.3f} %"
    )


if __name__ == "__main__":
    main()
