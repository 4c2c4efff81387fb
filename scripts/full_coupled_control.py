"""Flight control on the full model's plates stepped with the body (issue 16 with issue 17's
``--aero full-coupled``), plain script:

    python scripts/full_coupled_control.py [CASE] [STEPS_PER_CYCLE] [OUT_DIR] [--only LABEL]

The controllers are the quasi-steady ones of ``scripts/flight_control_demo.py`` (trim and
linearisation of the coupled quasi-steady model with the added inertia in the mass matrix, as
the plant has it; the default attitude-first LQR with the latency of each experiment); the
plant is the full-coupled fly, started from the quasi-steady trim with the plates at rest. Runs: the pitch kick of 40 deg (latency 10 ms, Whitehead et al. 2015) and the
roll kick of 100 deg (latency 5 ms, Beatus et al. 2015) at wingbeat 3, 16 wingbeats, and a
hover of 20 wingbeats; prints the recovery (time to enter and stay within 10 % of the kick for
three wingbeats, :func:`wingbeat.multibody.controlmetrics.recovery`), the largest attitude error
and position excursion. Each run's figures go to ``OUT_DIR/<label>.json`` (a finished run is not
run again).
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wingbeat.cases import load_case
from wingbeat.multibody.closedloop import AXES, ClosedLoopFlight, parse_kick
from wingbeat.multibody.controllers import LQRController, design_lqr
from wingbeat.multibody.controlmetrics import attitude_error, recovery
from wingbeat.multibody.linearise import StroboscopicMap, linearise, trim_hover

RUNS = (
    ("pitch40", 10e-3, 0.3, "pitch:40deg@cycle3", 16),
    ("roll100", 5e-3, 0.15, "roll:100deg@cycle3", 16),
    ("hover", None, 0.5, None, 20),
)


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    args = [a for a in args if a != only]
    name = args[0] if args else "fruitfly-earth"
    spc = int(args[1]) if len(args) > 1 else 50
    out = Path(args[2]) if len(args) > 2 else Path("full_coupled_control")
    out.mkdir(parents=True, exist_ok=True)
    case = load_case(name)
    T, R = case.kinematics.period_s, case.morphology.wing_length_m
    trim = trim_hover(StroboscopicMap(case, steps_per_cycle=spc, added_inertia=True))
    for label, latency, blend, kick_text, cycles in RUNS:
        if only is not None and label != only:
            continue
        path = out / f"{label}.json"
        if not path.exists():
            latency_s = T if latency is None else latency
            lin = linearise(
                StroboscopicMap(
                    case, steps_per_cycle=spc, latency_s=latency_s, blend_fraction=blend, added_inertia=True
                ),
                trim,
            )
            kicks = [parse_kick(kick_text)] if kick_text else []
            ctl = LQRController(design_lqr(lin, R), lin)
            t0 = time.perf_counter()
            fl = ClosedLoopFlight(
                case,
                ctl,
                latency_s=latency_s,
                blend_fraction=blend,
                steps_per_cycle=spc,
                kicks=kicks,
                aero="full-coupled",
            )
            res = fl.run(cycles, start=trim.start())
            err = attitude_error(res, trim.body.attitude)
            entry: dict[str, object] = {
                "latency_s": latency_s,
                "cycles": cycles,
                "max_position_wing_lengths": float(
                    np.abs(res.body_position - res.body_position[0]).max() / R
                ),
                "max_attitude_error_deg": math.degrees(err.max()),
                "max_attitude_error_at_wingbeat_starts_deg": math.degrees(err[::spc].max()),
                "final_attitude_error_deg": math.degrees(err[-1]),
                "wall_s": time.perf_counter() - t0,
            }
            if kicks:
                entry["recovery"] = recovery(res, kicks[0]).__dict__
                entry["wingbeat_start_angle_deg"] = (
                    np.degrees(res.body_rpy[::spc, AXES.index(kicks[0].axis)]).round(2).tolist()
                )
            path.write_text(json.dumps(entry, indent=1, default=str))
        print(label, json.loads(path.read_text()), flush=True)


if __name__ == "__main__":
    main()
