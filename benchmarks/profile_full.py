"""Where the full model's time goes (issue 11), plain script:

    python benchmarks/profile_full.py CASE [--cycles 10]

Runs ``FullModel(case)`` at its defaults and prints, per span station: chord, plate sub-steps
per output step, plate steps per wingbeat, the station's wake (mean and largest over the last
wingbeat) and the blob pair interactions of its wake step per wingbeat (``n (n - 1) / 2`` per
plate step, each pair once: ``kernels.blob_mutual_sum``), then the solver's wall time per
wingbeat and the time per pair interaction it implies (both over the whole run; 2 threads over
stations). The table is of the last wingbeat.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import wingbeat as wb
from wingbeat.strip import FullModel, warm_up


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--cycles", type=int, default=10)
    a = ap.parse_args()
    case = wb.load_case(a.case)
    warm_up()
    r = FullModel(case).run(cycles=a.cycles)
    timing = r.summary.models.need_full().timing
    print(f"{case.name}, full model defaults, {a.cycles} wingbeats; the last profiled")
    print("  station  r (mm)  chord (mm)  sub-steps  steps/wingbeat  wake mean / max  pairs per wingbeat")
    total, run_pairs = 0.0, 0.0
    for k, s in enumerate(r.full_detail.sections):
        n = s.vortex.n_wake.astype(float)
        per = n.size // a.cycles
        last = n[-per:]
        pairs = float(np.sum(last * (last - 1) / 2))
        total += pairs
        run_pairs += float(np.sum(n * (n - 1) / 2)) / a.cycles
        print(
            f"  {k:7d}  {1e3 * s.station.radius_m:6.3f}  {1e3 * s.station.chord_m:10.3f}  {s.substeps:9d}  "
            f"{per:14d}  {last.mean():7.0f} / {last.max():5.0f}  {pairs:.3e}"
        )
    wall = timing.per_cycle_s
    print(
        f"  all stations: {total:.3e} pairs in the last wingbeat, {run_pairs:.3e} per wingbeat over the run; "
        f"solver {wall:.2f} s per wingbeat over the run = {1e9 * wall / run_pairs:.2f} ns per pair (2 threads)"
    )


if __name__ == "__main__":
    main()
