"""What the wing-wing added mass (issue 17 item 3, :mod:`wingbeat.multibody.wingpair`) changes,
plain script:

    python scripts/wing_interaction_effect.py [CASE] [--samples 64] [--elements 96] [--cycles 20]

Runs, each with and without the coupling (added inertia in the mass matrix):

* body fixed, tabulated quasi-steady loads (the tethered fly): the right wing's peak joint
  torque per axis (body axes), the mean mechanical power and the mean positive power, over the
  second wingbeat;
* free flight, coupled quasi-steady loads, trimmed start, ``--cycles`` wingbeats: the body's
  position and pitch at the end.

Prints one table row per run and the relative change; pass ``--samples``/``--elements``
twice as large for the refinement.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wingbeat.cases import load_case
from wingbeat.multibody import fly as flymod
from wingbeat.multibody.wingpair import WingPairCoupling


def _option(name: str, default: int) -> int:
    return int(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def _last_cycle(res, spc: int) -> dict[str, float]:
    sl = slice(-spc - 1, None)
    tau = res.joint_torque[sl, 0]
    p = res.power_mech[sl]
    p = p.sum(axis=-1) if p.ndim > 1 else p  # both wings
    t = res.t[sl]
    return {
        **{f"tau_{a}_peak_Nm": float(np.abs(tau[:, i]).max()) for i, a in enumerate("xyz")},
        "p_mech_W": float(np.trapezoid(p, t) / (t[-1] - t[0])),
        "p_positive_W": float(np.trapezoid(np.clip(p, 0, None), t) / (t[-1] - t[0])),
    }


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    name = args[0] if args else "fruitfly-earth"
    samples, elements, cycles = _option("--samples", 64), _option("--elements", 96), _option("--cycles", 20)
    case = load_case(name)
    t0 = time.perf_counter()
    pair = WingPairCoupling(case, samples=samples, elements=elements)
    print(f"{name}: table {samples} samples, {elements} elements, built in {time.perf_counter() - t0:.1f} s")
    flymod.flight_pair = lambda c, cfg, wanted: (pair if wanted is not False else None, None)  # this table
    spc = 200
    rows = {}
    for wi in (False, True):
        fixed = flymod.FreeFlight(
            case,
            aero="quasi-steady",
            fixed_body=True,
            steps_per_cycle=spc,
            added_inertia=True,
            wing_interaction=wi,
        ).run(2)
        rows[("fixed", wi)] = _last_cycle(fixed, spc)
        free = flymod.FreeFlight(
            case, aero="quasi-steady-coupled", steps_per_cycle=spc, added_inertia=True, wing_interaction=wi
        ).run(cycles)
        R = case.morphology.wing_length_m
        d = free.body_position[-1] - free.body_position[0]
        rows[("free", wi)] = {
            "x_mm": float(d[0] * 1e3),
            "z_mm": float(d[2] * 1e3),
            "pitch_end_deg": float(np.degrees(free.body_rpy[-1, 1])),
            "max_dev_deg": float(np.degrees(np.abs(free.attitude_deviation).max())),
            "p_mech_W": _last_cycle(free, spc)["p_mech_W"],
            "x_over_R": float(np.linalg.norm(d) / R),
        }
    for kind in ("fixed", "free"):
        off, on = rows[(kind, False)], rows[(kind, True)]
        for key in off:
            rel = (on[key] - off[key]) / abs(off[key]) if off[key] else float("nan")
            print(
                f"{kind:5s} {key:16s} without {off[key]:+.5e}  with {on[key]:+.5e}  change {100 * rel:+.2f} %"
            )


if __name__ == "__main__":
    main()
