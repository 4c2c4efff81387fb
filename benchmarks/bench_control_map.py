"""Benchmark of one wingbeat of the coupled quasi-steady fly (the stroboscopic map that the
trim, the linearisation and every controller design run some 70 times), plain script:
``python benchmarks/bench_control_map.py [--steps-per-cycle 50] [--repeat 5]``.

Side by side in one process: the map as it is, and a baseline with the two per-stage costs it
no longer pays put back (``numpy.cross`` on 3-vectors instead of ``liegroup.cross``, and the
Gauss-Legendre rule recomputed at every stage instead of cached). Both give the same bits
(checked here); the figure is the ratio of their median times.
"""

from __future__ import annotations

import argparse
from contextlib import contextmanager

import numpy as np
from bench_multibody import _time  # (run as a script: benchmarks/ is on the path)

import wingbeat.multibody.bodystate as bodystate
import wingbeat.multibody.flyloads as flyloads
import wingbeat.quasisteady as quasisteady
from wingbeat.cases import load_case
from wingbeat.multibody.linearise import StroboscopicMap, trim_hover


def _uncached_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@contextmanager
def _baseline():
    """The map's modules with numpy's cross and an uncached quadrature rule."""
    saved = [(m, m.cross) for m in (quasisteady, flyloads, bodystate)]
    rule = quasisteady.gauss_stations
    try:
        for m, _ in saved:
            m.cross = np.cross
        quasisteady.gauss_stations = _uncached_rule
        yield
    finally:
        for m, c in saved:
            m.cross = c
        quasisteady.gauss_stations = rule


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps-per-cycle", type=int, default=50)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    case = load_case("fruitfly-earth")
    smap = StroboscopicMap(case, steps_per_cycle=args.steps_per_cycle, added_inertia=True)
    trim = trim_hover(smap)
    now = _time(lambda: smap(*trim.start()), args.repeat)
    with _baseline():
        base = _time(lambda: smap(*trim.start()), args.repeat)
        b_base = smap(*trim.start())
    b_now = smap(*trim.start())
    same = np.array_equal(b_now.omega_rad_s, b_base.omega_rad_s) and np.array_equal(
        b_now.attitude, b_base.attitude
    )
    print(f"one wingbeat of the coupled-QS fly, {args.steps_per_cycle} steps, added inertia:")
    print(f"  baseline (numpy cross, rule per stage): {base * 1e3:8.1f} ms")
    print(f"  now:                                    {now * 1e3:8.1f} ms   ratio {base / now:.2f}x")
    print(f"  same bits: {same}")


if __name__ == "__main__":
    main()
