"""What coupling the full model to the body changes (issue 17 item 5), plain script:

    python scripts/coupled_comparison.py CASE [--cycles 20] [--steps 200] [--out DIR] [--only AERO]

Flies CASE (gravity, trimmed start, ``--steps`` integrator steps per cycle) with the tabulated
full model (``--aero full``: quasi-hover, the BEM added inertia in its loads), the full model in
lockstep with the body (``--aero full-coupled``: added inertia in the mass matrix, the plates'
circulatory loads), and the coupled quasi-steady loads with the added inertia in the mass matrix.
Prints one row per run: final position, pitch at the end and largest attitude deviation, the
mean mechanical and positive power of the last cycle (both wings), the right wing's peak joint
torque in the last cycle, and the wall time. Each run's figures go to ``DIR/<aero>.json`` and a
finished run is not run again; the full-coupled run checkpoints every wingbeat
(``DIR/full-coupled.npz``) and continues after an interruption.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import wingbeat as wb
from wingbeat.multibody.fly import FreeFlight
from wingbeat.multibody.flyresult import summarize

RUNS = (("full", False), ("full-coupled", True), ("quasi-steady-coupled", True))


def figures(result, spc: int) -> dict:
    s = summarize(result)
    last = slice(len(result.t) - 1 - spc, len(result.t) - 1)
    return {
        "x_mm": 1e3 * s["final_position_m"][0],
        "z_mm": 1e3 * s["final_position_m"][2],
        "pitch_end_deg": s["final_rpy_deg"][1],
        "max_deviation_deg": s["max_attitude_deviation_deg"],
        "p_mech_W": s["mean_mechanical_power_W"],
        "p_positive_W": s["mean_positive_power_W"],
        "peak_torque_N_m": float(np.linalg.norm(result.joint_torque[last, 0], axis=-1).max()),
        "wall_s": s["wall_time_s"],
        "pitch_at_wingbeats_deg": np.degrees(result.body_rpy[::spc, 1]).round(3).tolist(),
        "z_at_wingbeats_mm": (1e3 * result.body_position[::spc, 2]).round(4).tolist(),
        "p_mech_per_wingbeat_W": [
            float(result.power_mech[k * spc : (k + 1) * spc].sum(1).mean())
            for k in range(len(result.t) // spc)
        ],
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--cycles", type=int, default=20)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--out", type=Path, default=Path("coupled_comparison"))
    ap.add_argument("--only", choices=[r[0] for r in RUNS], help="one of the runs")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    case = wb.load_case(a.case)
    print(f"{case.name}, {a.cycles} cycles, {a.steps} steps per cycle, gravity, trimmed start")
    for aero, ai in RUNS:
        if a.only is not None and aero != a.only:
            continue
        path = a.out / f"{aero}.json"
        if not path.exists():
            t0 = time.perf_counter()
            fly = FreeFlight(case, aero=aero, added_inertia=ai, steps_per_cycle=a.steps)
            ck = a.out / f"{aero}.npz" if aero == "full-coupled" else None
            r = fly.run(a.cycles, checkpoint=ck)
            row = figures(r, a.steps) | {"script_wall_s": time.perf_counter() - t0}
            path.write_text(json.dumps(row, indent=1))
        row = json.loads(path.read_text())
        print(
            f"{aero:22s} x, z {row['x_mm']:+8.3f} {row['z_mm']:+8.3f} mm   pitch {row['pitch_end_deg']:+7.2f} / "
            f"{row['max_deviation_deg']:6.2f} deg   P_mech {row['p_mech_W']:.4e} W   P+ {row['p_positive_W']:.4e} W   "
            f"peak torque {row['peak_torque_N_m']:.4e} N m   wall {row['script_wall_s']:.0f} s",
            flush=True,
        )


if __name__ == "__main__":
    main()
