"""The Mars vehicle's hover on the full model's plates (issue 16, docs/flight_control.md).

    python scripts/mars_plates_hover.py [STEPS_PER_CYCLE] [OUT_DIR] [--wingbeats N] [--tethered W]
        [--open M] [--case NAME]

Each step is saved to ``OUT_DIR`` as it finishes and read back, not rerun:

1. ``trim.json``, ``trim_path.npz``: the quasi-steady trim (added inertia in the mass matrix,
   as the plant has it) and the plates' hover trim followed from it by continuation
   (:func:`wingbeat.multibody.continuation.continue_trim`); the tether path is the plates' own
   wingbeat at that trim.
2. ``design.npz``, ``design.json``: the plates' stroboscopic map at their trim (the tether on
   that path, W wingbeats), linearised by forward differences (step 1e-3 of the scales, 18
   runs); its longitudinal block with the quasi-steady map's lateral one
   (:func:`~wingbeat.multibody.linearise.with_lateral`); the modes beside the QS map's at the
   QS trim; the hover-weighted LQR with integral action over 5 wingbeats, latency one
   wingbeat, and its closed-loop spectral radius.
3. ``hover.json`` and ``hover/``: that LQR flown for N wingbeats after the tether
   (checkpointed every wingbeat: ``hover-checkpoint.npz``), the state at every wingbeat start,
   and the largest position and attitude errors from the trim at the wingbeat starts and on
   every step.
4. ``open.json``: the same start without a controller for M wingbeats (``--open 0``: skip).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wingbeat.cases import load_case
from wingbeat.liegroup import SO3
from wingbeat.multibody.bodystate import BodyState, load_path, save_path
from wingbeat.multibody.closedloop import ClosedLoopFlight
from wingbeat.multibody.continuation import continue_trim
from wingbeat.multibody.controllers import LQRController, LQRWeighting, closed_loop_eigenvalues, design_lqr
from wingbeat.multibody.fullmap import FullCoupledMap, trim_point
from wingbeat.multibody.linearise import (
    HoverTrim,
    Linearisation,
    StroboscopicMap,
    linearise,
    to_vector,
    trim_hover,
    with_lateral,
)


def _trim(case, spc: int, W: int, out: Path, qs_lin: Linearisation) -> tuple[HoverTrim, list, list[int]]:
    """The plates' trim, its tether path and the plates' sub-steps (continuation; read back)."""
    f, fp = out / "trim.json", out / "trim_path.npz"
    if not f.exists():
        wall = time.perf_counter()

        def report(w, p, r):
            print(
                f"w={w:.4f} {time.perf_counter() - wall:6.0f} s max|r| {np.abs(r).max():.3g} p {np.round(p, 5).tolist()}",
                flush=True,
            )

        ct = continue_trim(case, qs_lin, spc, W, report=report)
        if not ct.converged:
            raise SystemExit(f"the continuation stopped at weight {ct.steps[-1].weight if ct.steps else 0}")
        body = ct.trim.body
        entry = {
            "unknowns": (to_vector(body, qs_lin.trim.body) - to_vector(qs_lin.trim.body, qs_lin.trim.body))[
                [4, 6, 8, 10]
            ].tolist()
            + (ct.trim.inputs - qs_lin.trim.inputs)[[0, 3]].tolist(),
            "inputs_rad": ct.trim.inputs.tolist(),
            "qs_inputs_rad": qs_lin.trim.inputs.tolist(),
            "residual": ct.trim.residual,
            "map_runs": ct.trim.iterations,
            "steps": [
                {
                    "weight": s.weight,
                    "unknowns": s.unknowns.tolist(),
                    "residual": s.residual.tolist(),
                    "map_runs": s.evaluations,
                }
                for s in ct.steps
            ],
            "substeps": FullCoupledMap(case, qs_lin.trim, spc, tethered=W).substeps,
            "wall_s": time.perf_counter() - wall,
        }
        assert ct.path is not None
        save_path(ct.path, fp)
        f.write_text(json.dumps(entry, indent=1))
    d = json.loads(f.read_text())
    body, u = trim_point(qs_lin.trim, np.array(d["unknowns"]))
    return HoverTrim(body, u, d["residual"], d["map_runs"]), load_path(fp), d["substeps"]


def _design(case, spc, W, out, trim, path, substeps, qs_lin) -> tuple[Linearisation, np.ndarray]:
    f = out / "design.npz"
    T = case.kinematics.period_s
    if f.exists():
        a = np.load(f)
        lin = Linearisation(a["A"], a["P"], a["Q"], T, T, trim, 1e-3, a["offset"])
    else:
        fmap = FullCoupledMap(
            case, trim, spc, latency_s=T, tethered=W, orbit=qs_lin.trim, substeps=substeps, path=path
        )
        wall = time.perf_counter()
        lin = linearise(fmap, trim, 1e-3, central=False)
        np.savez(f, A=lin.A, P=lin.P, Q=lin.Q, offset=lin.offset)
        info = {
            "plates_modes": lin.summary()["modes"],
            "qs_modes_at_qs_trim": qs_lin.summary()["modes"],
            "offset": lin.offset.tolist(),
            "wall_s": time.perf_counter() - wall,
        }
        (out / "design.json").write_text(json.dumps(info, indent=1))
    design = with_lateral(lin, qs_lin)
    K = design_lqr(
        design, case.morphology.wing_length_m, weighting=LQRWeighting.HOVER, integral_wingbeats=5.0
    )
    print("plates' modes at their trim:", json.dumps(lin.summary()["modes"]), flush=True)
    print("closed-loop radius", float(np.abs(closed_loop_eigenvalues(design, K)).max()), flush=True)
    return design, K


def _errors(res, trim: HoverTrim, path: list[BodyState], W: int, T: float, R: float) -> dict[str, object]:
    """Position (R) and attitude (deg) errors after the release from the trimmed orbit
    (``path``, the plates' own wingbeat at the trim, which closes on itself within the trim's
    residual) on every step, and at the wingbeat starts (where the orbit is the trim state),
    with the roll, pitch and yaw there."""
    N = len(path)
    starts, every = [], []
    for i in range(W * N, len(res.t)):
        Rm = SO3.from_quaternion(res.body_quaternion[i]).matrix
        ref = path[i % N]
        pos = float(np.linalg.norm(res.body_position[i] - ref.position_m)) / R
        att = float(np.degrees(np.linalg.norm(SO3(ref.attitude.T @ Rm).log())))
        every.append((pos, att))
        if i % N == 0:
            rpy = np.degrees(SO3(Rm).as_rpy() - trim.body.rpy_rad)
            starts.append([round(float(res.t[i]) / T), pos, att, *rpy.tolist()])
    e, s = np.array(every), np.array([row[1:3] for row in starts])
    return {
        "max_position_R_at_starts": float(s[:, 0].max()),
        "max_attitude_deg_at_starts": float(s[:, 1].max()),
        "max_position_R_from_orbit": float(e[:, 0].max()),
        "max_attitude_deg_from_orbit": float(e[:, 1].max()),
        "starts": starts,
    }


def main() -> None:
    args, opts = [], {"--wingbeats": "100", "--tethered": "3", "--open": "12", "--case": "fruitfly-mars"}
    it = iter(sys.argv[1:])
    for a in it:
        if a in opts:
            opts[a] = next(it)
        else:
            args.append(a)
    case = load_case(opts["--case"])
    spc = int(args[0]) if args else 50
    out = Path(args[1]) if len(args) > 1 else Path("mars_plates_hover")
    out.mkdir(parents=True, exist_ok=True)
    W, n, m = int(opts["--tethered"]), int(opts["--wingbeats"]), int(opts["--open"])
    T, R = case.kinematics.period_s, case.morphology.wing_length_m
    smap = StroboscopicMap(case, steps_per_cycle=spc, added_inertia=True, latency_s=T)
    qs_trim = trim_hover(smap)
    qs_lin = linearise(smap, qs_trim)
    trim, path, substeps = _trim(case, spc, W, out, qs_lin)
    print("plates' trim inputs", trim.inputs.tolist(), "residual", trim.residual, flush=True)
    design, K = _design(case, spc, W, out, trim, path, substeps, qs_lin)
    runs = {"hover": (LQRController(K, design), n)} | ({"open": (None, m)} if m else {})
    for label, (ctl, cycles) in runs.items():
        if (out / f"{label}.json").exists():
            continue
        wall = time.perf_counter()
        fl = ClosedLoopFlight(case, ctl, latency_s=T, steps_per_cycle=spc, aero="full-coupled")
        fl.substeps = list(substeps)

        def progress(i, total, wall=wall, label=label):
            if i % spc == 0:
                print(
                    f"{label}: wingbeat {i // spc}/{total // spc} {time.perf_counter() - wall:.0f} s",
                    flush=True,
                )

        res = fl.run(
            W + cycles,
            start=trim.start(),
            tethered_cycles=W,
            tether_path=path,
            checkpoint=out / f"{label}-checkpoint.npz" if ctl is not None else None,
            progress=progress,
        )
        res.save(out / label)
        entry = _errors(res, trim, path, W, T, R) | {
            "wall_s": time.perf_counter() - wall,
            "wingbeats": cycles,
        }
        (out / f"{label}.json").write_text(json.dumps(entry, indent=1))
        print(label, json.dumps({k: v for k, v in entry.items() if k != "starts"}), flush=True)


if __name__ == "__main__":
    main()
