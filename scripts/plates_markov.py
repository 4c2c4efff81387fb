"""Is the plates' stroboscopic map a map of the body state alone? (issue 16,
docs/flight_control.md "The wake's memory of a lateral perturbation").

    python scripts/plates_markov.py DIR [--released N] [--amplitudes A1,A2] [--qs] [--memory]

``DIR`` is the folder of ``scripts/mars_plates_hover.py 50 DIR ...`` (its ``trim.json``,
``trim_path.npz`` and ``design.npz``: the plates' hover trim, its tether path and the map
linearised there, with the latencies of ``--latencies-ms``; the released flights here have no
controller, so the latencies do not enter).

A linearisation of the stroboscopic map, ``z_{k+1} = A z_k`` (inputs held), assumes that the
body state ``z`` at a wingbeat's start is all the flight remembers. On the plates the wake
remembers too: a wingbeat flown off the trim sheds a different wake, which acts on the
wingbeats after it. The map's columns are taken from a wake built on the trim's path, so they
see none of that. The check: the body released from the trim's tether with a perturbation
``eps * v`` (``v`` the map's most unstable lateral eigenvector, scaled components), flown
without a controller for N wingbeats beside the unperturbed release (same plates, same
tether); at each wingbeat start the difference ``dz_k`` of the two, and the map's one-wingbeat
prediction ``A dz_k`` against the flight's ``dz_{k+1}``. The first wingbeat is the map's own
(it should agree to the linearisation's error); a miss in the later ones is the wake's memory.
Two amplitudes show the misses are linear, not the perturbation's nonlinear rest.

``--memory``: also the prediction of the map with the wake's memory, ``A dz_k + sum_l M_l dz_{k-l}``
(``DIR/memory.npz`` of ``scripts/mars_plates_hover.py --memory``, identified on unit
perturbations of each component at 1e-3 of the scales: the eigenvector's run here is an
independent check of it), its miss as ``miss_memory``.

``--qs``: the same check on the coupled quasi-steady plant about its own trim (no wake: the
misses there measure the method, nonlinearity and the finite-difference error of ``A``).

Writes ``DIR/markov.json`` (or ``markov_qs.json``) and prints a table.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from wingbeat.cases import load_case
from wingbeat.io.files import write_text_atomic
from wingbeat.multibody.bodystate import load_path
from wingbeat.multibody.closedloop import ClosedLoopFlight
from wingbeat.multibody.fullmap import trim_point
from wingbeat.multibody.linearise import (
    LATERAL,
    HoverTrim,
    StroboscopicMap,
    from_vector,
    linearise,
    scales,
    to_vector,
    trim_hover,
)
from wingbeat.multibody.wakememory import released_starts

SPC = 50
TETHERED = 3


def unstable_lateral(A: np.ndarray, d: np.ndarray) -> tuple[complex, np.ndarray]:
    """The most unstable lateral multiplier of ``A`` and its eigenvector (scaled, unit norm)."""
    lat = list(LATERAL)
    As = A * d[None, :] / d[:, None]
    mu, vec = np.linalg.eig(As[np.ix_(lat, lat)])
    j = int(np.argmax(np.abs(mu)))
    v = np.zeros(12)
    v[lat] = np.real(vec[:, j])
    return complex(mu[j]), v / np.linalg.norm(v)


def check(fl, trim, A, d, path, W, n, amplitudes, M=None) -> dict[str, object]:
    """The misses of ``A dz_k`` (and ``A dz_k + M dz_{k-1}``) against ``dz_{k+1}`` along the
    released flights (scaled)."""
    mu, v = unstable_lateral(A, d)
    As = A * d[None, :] / d[:, None]
    Ms = [] if M is None else [Ml * d[None, :] / d[:, None] for Ml in M]
    z0 = to_vector(trim.body, trim.body)
    base = released_starts(fl, trim, trim.body, n, W, path)
    out: dict[str, object] = {"multiplier": [mu.real, mu.imag], "vector_scaled": v.tolist(), "runs": []}
    for eps in amplitudes:
        run = released_starts(fl, trim, from_vector(z0 + eps * v * d, trim.body), n, W, path)
        dz = [(p - b) / d for p, b in zip(run, base, strict=True)]
        rows = []
        for k in range(n):
            pred = As @ dz[k]
            if M is not None:
                mem = pred + sum(
                    (Ml @ dz[k - 1 - i] for i, Ml in enumerate(Ms) if k - 1 - i >= 0), np.zeros(12)
                )
                extra = {
                    "miss_memory": float(np.linalg.norm(dz[k + 1] - mem) / np.linalg.norm(dz[k + 1])),
                    "predicted_growth_memory": float(np.linalg.norm(mem) / np.linalg.norm(dz[k])),
                }
            else:
                extra = {}
            rows.append(
                extra
                | {
                    "wingbeat": k + 1,
                    "norm_before": float(np.linalg.norm(dz[k])),
                    "norm_after": float(np.linalg.norm(dz[k + 1])),
                    "growth": float(np.linalg.norm(dz[k + 1]) / np.linalg.norm(dz[k])),
                    "predicted_growth": float(np.linalg.norm(pred) / np.linalg.norm(dz[k])),
                    "miss": float(np.linalg.norm(dz[k + 1] - pred) / np.linalg.norm(dz[k + 1])),
                    "along_vector": float(dz[k + 1] @ v / (dz[k] @ v)),
                }
            )
        out["runs"].append({"amplitude": eps, "wingbeats": rows})  # type: ignore[union-attr]
    return out


def main() -> None:
    args = sys.argv[1:]
    opt = {"--released": "4", "--amplitudes": "1e-4,1e-5"}
    it = iter(args)
    pos = []
    for a in it:
        if a in opt:
            opt[a] = next(it)
        elif a not in ("--qs", "--memory"):
            pos.append(a)
    qs_only = "--qs" in args
    out = Path(pos[0])
    n = int(opt["--released"])
    amps = [float(a) for a in opt["--amplitudes"].split(",")]
    case = load_case("fruitfly-mars")
    T = case.kinematics.period_s
    smap = StroboscopicMap(case, steps_per_cycle=SPC, added_inertia=True, latency_s=T)
    qs = trim_hover(smap)
    d = scales(smap)
    wall = time.perf_counter()
    if qs_only:
        A = linearise(smap, qs).A
        fl = ClosedLoopFlight(case, None, latency_s=T, steps_per_cycle=SPC, added_inertia=True)
        rep = check(fl, qs, A, d, None, 0, n, amps)
        name = "markov_qs.json"
    else:
        tr = json.loads((out / "trim.json").read_text())
        body, u = trim_point(qs, np.array(tr["unknowns"]))
        trim = HoverTrim(body, u, tr["residual"], tr["map_runs"])
        A = np.load(out / "design.npz")["A"]
        fl = ClosedLoopFlight(case, None, latency_s=T, steps_per_cycle=SPC, aero="full-coupled")
        fl.substeps = list(tr["substeps"])
        M = np.load(out / "memory.npz")["M"] if "--memory" in args else None
        rep = check(fl, trim, A, d, load_path(out / "trim_path.npz"), TETHERED, n, amps, M)
        name = "markov.json"
    rep["wall_s"] = time.perf_counter() - wall
    write_text_atomic(out / name, json.dumps(rep, indent=1))
    print(f"most unstable lateral multiplier of A: {rep['multiplier']}")
    print("amplitude  wingbeat  growth  predicted  along-v  miss  (with the memory: predicted, miss)")
    for r in rep["runs"]:  # type: ignore[union-attr]
        for w in r["wingbeats"]:
            print(
                f"{r['amplitude']:9.0e}  {w['wingbeat']:8d}  {w['growth']:6.3f}  {w['predicted_growth']:9.3f}"
                f"  {w['along_vector']:7.3f}  {w['miss']:.2e}"
                + (
                    f"  {w['predicted_growth_memory']:7.3f}  {w['miss_memory']:.2e}"
                    if "miss_memory" in w
                    else ""
                )
            )


if __name__ == "__main__":
    main()
