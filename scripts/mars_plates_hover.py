"""The Mars vehicle's hover on the full model's plates (issue 16, docs/flight_control.md).

    python scripts/mars_plates_hover.py [STEPS_PER_CYCLE] [OUT_DIR] [--wingbeats N] [--tethered W]
        [--open M] [--case NAME] [--lateral-from-qs] [--seed U1,...,U6 [--seed-weight W]]
        [--latencies-ms L1,L2,L3,L4] [--blend B] [--memory [--memory-wingbeats L] [--lateral-step S]]

Each step is saved to ``OUT_DIR`` as it finishes and read back, not rerun:

1. ``trim.json``, ``trim_path.npz``: the quasi-steady trim (added inertia in the mass matrix,
   as the plant has it) and the plates' hover trim followed from it by continuation
   (:func:`wingbeat.multibody.continuation.continue_trim`); the tether path is the plates' own
   wingbeat at that trim, held in the symmetry plane. A continuation that runs out of passes
   is saved (``trim_partial.npz``) and resumed (3 times a run); ``--seed``: start from these
   unknowns (relative to the QS trim: pitch rad, vx, vz m/s, q rad/s, stroke offset and
   amplitude rad) at the plates' weight ``--seed-weight`` (default 1), e.g. an earlier run's.
2. ``design.npz``, ``design.json``: the plates' stroboscopic map at their trim (the tether on
   that path, W wingbeats), linearised by forward differences (step 1e-3 of the scales, 18
   runs), its two blocks (:func:`~wingbeat.multibody.linearise.with_lateral`; with
   ``--lateral-from-qs`` the lateral one from the QS map at the QS trim); the modes beside the
   QS map's at the QS trim; the hover-weighted LQR with integral action over 5 wingbeats, latency one
   wingbeat (``--latencies-ms``: one per input, in the order of the inputs: stroke offset,
   amplitude asymmetry, pitch asymmetry, amplitude; the design's P and Q at those blend phases,
   the flight with them; ``--blend``: the blend's fraction of a wingbeat, default 0.5), and
   its closed-loop spectral radius.
3. ``hover.json`` and ``hover/``: that LQR flown for N wingbeats after the tether
   (checkpointed every wingbeat: ``hover-checkpoint.npz``), the state at every wingbeat start,
   and the largest position and attitude errors from the trim at the wingbeat starts and on
   every step.
4. ``open.json``: the same start without a controller for M wingbeats (``--open 0``: skip).

``--memory``: the design on the map with the wake's memory instead
(:func:`wingbeat.multibody.wakememory.identify_memory`: 26 released flights, central
differences of 3e-4 of the scales, ``--lateral-step`` (default the same) for the lateral
components and inputs, a memory of ``--memory-wingbeats`` (default 1) wingbeats; saved in
``memory.npz``, the map's modes in ``memory.json``), flown as ``hover_memory``.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wingbeat.cases import load_case
from wingbeat.io.files import save_npz_atomic, write_text_atomic
from wingbeat.liegroup import SO3
from wingbeat.multibody.bodystate import BodyState, load_path, save_path
from wingbeat.multibody.closedloop import ClosedLoopFlight
from wingbeat.multibody.continuation import ContinuationStep, ContinuedTrim, continue_trim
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
from wingbeat.multibody.wakememory import identify_memory


def _save_partial(ct: ContinuedTrim, out: Path) -> None:
    """A continuation's result, to resume from (``trim_partial.npz`` and its path)."""
    st = ct.steps
    if ct.path is not None:
        save_path(ct.path, out / "trim_partial_path.npz")
    save_npz_atomic(
        out / "trim_partial.npz",
        {
            "weight": np.array([s.weight for s in st]),
            "unknowns": np.array([s.unknowns for s in st]),
            "residual": np.array([s.residual for s in st]),
            "evaluations": np.array([s.evaluations for s in st]),
            "jacobian": ct.jacobian if ct.jacobian is not None else np.full((6, 6), np.nan),
            "map_runs": ct.trim.iterations,
            "has_path": ct.path is not None,
        },
    )


def _load_partial(out: Path, qs: HoverTrim, tol: float) -> ContinuedTrim | None:
    f = out / "trim_partial.npz"
    if not f.exists():
        return None
    a = np.load(f)
    steps = [
        ContinuationStep(float(w), u, r, int(e))
        for w, u, r, e in zip(a["weight"], a["unknowns"], a["residual"], a["evaluations"])
    ]
    body, u = trim_point(qs, steps[-1].unknowns)
    path = load_path(out / "trim_partial_path.npz") if bool(a["has_path"]) else None
    J = None if np.isnan(a["jacobian"]).any() else a["jacobian"]
    return ContinuedTrim(
        HoverTrim(body, u, float(np.abs(steps[-1].residual).max()), int(a["map_runs"])), path, steps, tol, J
    )


def _trim(
    case,
    spc: int,
    W: int,
    out: Path,
    qs_lin: Linearisation,
    seed: list[float] | None,
    seed_weight: float = 1.0,
) -> tuple[HoverTrim, list, list[int]]:
    """The plates' trim, its tether path and the plates' sub-steps (continuation, resumed from
    ``trim_partial.npz`` or from ``seed``, the unknowns at ``seed_weight``, if given; read back)."""
    f, fp = out / "trim.json", out / "trim_path.npz"
    if not f.exists():
        wall = time.perf_counter()

        def report(w, p, r):
            print(
                f"w={w:.4f} {time.perf_counter() - wall:6.0f} s max|r| {np.abs(r).max():.3g} p {np.round(p, 5).tolist()}",
                flush=True,
            )

        tol = 1e-3
        resume = _load_partial(out, qs_lin.trim, tol)
        if resume is None and seed is not None:
            st = ContinuationStep(seed_weight, np.array(seed), np.full(6, np.inf), 0)
            b, u = trim_point(qs_lin.trim, st.unknowns)
            resume = ContinuedTrim(HoverTrim(b, u, math.inf, 0), None, [st], tol)
        for _ in range(RESUMES):
            ct = continue_trim(case, qs_lin, spc, W, tol=tol, report=report, resume=resume)
            _save_partial(ct, out)
            if ct.converged:
                break
            resume = ct
        if not ct.converged:
            raise SystemExit(
                f"the continuation stopped at weight {ct.steps[-1].weight if ct.steps else 0}, residual {ct.trim.residual:.3g}"
            )
        entry = {
            "unknowns": ct.steps[-1].unknowns.tolist(),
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
            "seeded": seed is not None,
            "substeps": FullCoupledMap(case, qs_lin.trim, spc, tethered=W).substeps,
            "wall_s": time.perf_counter() - wall,
        }
        assert ct.path is not None
        save_path(ct.path, fp)
        write_text_atomic(f, json.dumps(entry, indent=1))
    d = json.loads(f.read_text())
    body, u = trim_point(qs_lin.trim, np.array(d["unknowns"]))
    return HoverTrim(body, u, d["residual"], d["map_runs"]), load_path(fp), d["substeps"]


#: ``--lateral-from-qs``: the design's lateral block from the QS map at the QS trim, not the plates'
LATERAL_FROM_QS = False

#: continuations a run makes at most (each resuming the last: more passes of the tether's path)
RESUMES = 3


#: ``--latencies-ms`` (s, one per input; None: one wingbeat for every input) and ``--blend``
LATENCY: tuple[float, ...] | None = None
BLEND = 0.5

#: ``--memory``: design on the map with the wake's memory (:func:`_memory`), of that many
#: wingbeats (``--memory-wingbeats``), the lateral steps ``--lateral-step``
MEMORY = False
MEMORY_WINGBEATS = 1
LATERAL_STEP = 3e-4


def _memory(case, spc, W, out, lin: Linearisation, path, substeps) -> Linearisation:
    """The map with the wake's memory at the trim (``memory.npz``; measured once, read back)."""
    f = out / "memory.npz"
    if not f.exists():
        loop = ClosedLoopFlight(
            case,
            None,
            latency_s=lin.latency_s,
            blend_fraction=BLEND,
            steps_per_cycle=spc,
            aero="full-coupled",
        )
        loop.substeps = list(substeps)
        wall = time.perf_counter()
        mem = identify_memory(
            loop,
            lin,
            W,
            path,
            3e-4,
            progress=lambda m: print("memory:", m, flush=True),
            wingbeats=MEMORY_WINGBEATS,
            lateral_step_scale=LATERAL_STEP,
        )
        save_npz_atomic(f, {k: getattr(mem, k) for k in ("A", "P", "Q", "M", "N")})
        info = {"modes": mem.summary()["modes"], "wall_s": time.perf_counter() - wall}
        write_text_atomic(out / "memory.json", json.dumps(info, indent=1))
    a = np.load(f)
    return replace(lin, A=a["A"], P=a["P"], Q=a["Q"], M=a["M"], N=a["N"])


def _design(case, spc, W, out, trim, path, substeps, qs_lin) -> tuple[Linearisation, np.ndarray]:
    f = out / "design.npz"
    T = case.kinematics.period_s
    lat = T if LATENCY is None else LATENCY
    if f.exists():
        a = np.load(f)
        lin = Linearisation(a["A"], a["P"], a["Q"], T, lat, trim, 1e-3, a["offset"])
    else:
        fmap = FullCoupledMap(
            case, trim, spc, BLEND, lat, tethered=W, orbit=qs_lin.trim, substeps=substeps, path=path
        )
        wall = time.perf_counter()
        lin = linearise(fmap, trim, 1e-3, central=False)
        save_npz_atomic(f, {"A": lin.A, "P": lin.P, "Q": lin.Q, "offset": lin.offset})
        info = {
            "plates_modes": lin.summary()["modes"],
            "qs_modes_at_qs_trim": qs_lin.summary()["modes"],
            "offset": lin.offset.tolist(),
            "wall_s": time.perf_counter() - wall,
        }
        write_text_atomic(out / "design.json", json.dumps(info, indent=1))
    lin = replace(lin, scales=qs_lin.scales)
    if MEMORY:
        lin = _memory(case, spc, W, out, lin, path, substeps)
    # the plates' own blocks (their cross terms, zero by the symmetry, dropped), or the QS lateral
    design = lin if MEMORY else with_lateral(lin, qs_lin if LATERAL_FROM_QS else lin)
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


def _logged(inner: LQRController, trim: HoverTrim, R: float):
    """The LQR, printing the state it samples (position in R, attitude in deg, input change)."""

    def logged(s):
        u = inner(s)
        z = to_vector(s, trim.body) - to_vector(trim.body, trim.body)
        print(
            f"k={s.cycle:3d} pos/R {np.round(z[:3] / R, 4).tolist()} att deg {np.round(np.degrees(z[3:6]), 3).tolist()}"
            f" du deg {np.round(np.degrees(u - trim.inputs), 2).tolist()}",
            flush=True,
        )
        return u

    logged.memory = inner.memory  # type: ignore[attr-defined]
    logged.state = inner.state  # type: ignore[attr-defined]  # (the checkpoint keeps its memory)
    logged.restore = inner.restore  # type: ignore[attr-defined]
    return logged


def main() -> None:
    args, opts = (
        [],
        {
            "--wingbeats": "100",
            "--tethered": "3",
            "--open": "12",
            "--case": "fruitfly-mars",
            "--seed": "",
            "--seed-weight": "1",
            "--latencies-ms": "",
            "--blend": "0.5",
            "--memory-wingbeats": "1",
            "--lateral-step": "3e-4",
        },
    )
    global LATERAL_FROM_QS, LATENCY, BLEND, MEMORY, MEMORY_WINGBEATS, LATERAL_STEP
    LATERAL_FROM_QS = "--lateral-from-qs" in sys.argv
    MEMORY = "--memory" in sys.argv
    it = iter(a for a in sys.argv[1:] if a not in ("--lateral-from-qs", "--memory"))
    for a in it:
        if a in opts:
            opts[a] = next(it)
        else:
            args.append(a)
    case = load_case(opts["--case"])
    if opts["--latencies-ms"]:
        LATENCY = tuple(1e-3 * float(v) for v in opts["--latencies-ms"].split(","))
    BLEND = float(opts["--blend"])
    MEMORY_WINGBEATS, LATERAL_STEP = int(opts["--memory-wingbeats"]), float(opts["--lateral-step"])
    spc = int(args[0]) if args else 50
    out = Path(args[1]) if len(args) > 1 else Path("mars_plates_hover")
    out.mkdir(parents=True, exist_ok=True)
    W, n, m = int(opts["--tethered"]), int(opts["--wingbeats"]), int(opts["--open"])
    T, R = case.kinematics.period_s, case.morphology.wing_length_m
    smap = StroboscopicMap(case, steps_per_cycle=spc, added_inertia=True, latency_s=T)
    qs_trim = trim_hover(smap)
    qs_lin = linearise(smap, qs_trim)
    seed = [float(v) for v in opts["--seed"].split(",")] if opts["--seed"] else None
    trim, path, substeps = _trim(case, spc, W, out, qs_lin, seed, float(opts["--seed-weight"]))
    print("plates' trim inputs", trim.inputs.tolist(), "residual", trim.residual, flush=True)
    design, K = _design(case, spc, W, out, trim, path, substeps, qs_lin)
    hover = "hover_memory" if MEMORY else "hover"
    runs = {hover: (_logged(LQRController(K, design), trim, R), n)} | ({"open": (None, m)} if m else {})
    for label, (ctl, cycles) in runs.items():
        if (out / f"{label}.json").exists():
            continue
        wall = time.perf_counter()
        lat = T if LATENCY is None else LATENCY
        fl = ClosedLoopFlight(
            case, ctl, latency_s=lat, blend_fraction=BLEND, steps_per_cycle=spc, aero="full-coupled"
        )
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
        write_text_atomic(out / f"{label}.json", json.dumps(entry, indent=1))
        print(label, json.dumps({k: v for k, v in entry.items() if k != "starts"}), flush=True)


if __name__ == "__main__":
    main()
