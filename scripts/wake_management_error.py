"""The error of the managed wake on the whole wing (issue 11), plain script:

    python scripts/wake_management_error.py CASE [--cycles 2]

Runs ``FullModel(case)`` for ``--cycles`` wingbeats from rest twice, with the case's far-wake
merging and with none (``merge_tolerance = 0``: every shed vortex kept, the reference), and
prints the relative differences of the last cycle's mean lift, drag and power, the rms of the
lift difference over the last cycle relative to the rms of the lift, the wall times and the
largest station wake. The issue's tolerances: means within 0.5 %, instantaneous lift within 2 % rms.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import wingbeat as wb
from wingbeat.strip import FullModel


def run(case, cycles: int):
    t0 = time.perf_counter()
    r = FullModel(case).run(cycles=cycles)
    wall = time.perf_counter() - t0
    ds, steps = r.dataset, case.numerics.steps_per_cycle
    last = slice(-steps, None)
    series = {q: ds[f"full_{q}_total"].values[last] for q in ("lift", "drag", "power")}
    wake = max(int(s.vortex.n_wake.max()) for s in r.full_detail.sections)
    return series, wall, wake


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--cycles", type=int, default=2)
    a = ap.parse_args()
    case = wb.load_case(a.case).with_updates(full_model={"average_cycles": 1})
    managed, wall_m, wake_m = run(case, a.cycles)
    ref, wall_u, wake_u = run(case.with_updates(full_model={"merge_tolerance": 0.0}), a.cycles)
    means = {q: (managed[q].mean() - ref[q].mean()) / abs(ref[q].mean()) for q in ref}
    rms = np.sqrt(np.mean((managed["lift"] - ref["lift"]) ** 2)) / np.sqrt(np.mean(ref["lift"] ** 2))
    print(
        f"{case.name}, {a.cycles} wingbeats from rest, last cycle: managed - unmanaged mean lift / drag / power "
        f"{100 * means['lift']:+.3f} / {100 * means['drag']:+.3f} / {100 * means['power']:+.3f} %, "
        f"rms of the lift difference / rms of the lift {100 * rms:.3f} %; wall {wall_m:.0f} s managed, "
        f"{wall_u:.0f} s unmanaged; largest station wake {wake_m} / {wake_u}"
    )


if __name__ == "__main__":
    main()
