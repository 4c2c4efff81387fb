"""A flight's saved state at a whole wingbeat, from which :meth:`FreeFlight.run` continues.

``FreeFlight.run(cycles, checkpoint=path)`` writes ``path`` (one ``.npz``, through a temporary
sibling and a rename: all or nothing) after every wingbeat: the step reached, the multibody
state there, everything recorded so far, the initial impulse and the load model's own state
(the lockstep plates' wakes and carries, :meth:`LockstepFullLoads.state`). Run again with the
same arguments after an interruption, it continues from the last wingbeat saved and gives the
bits of the run that was never interrupted (test). A checkpoint of another flight (case,
settings or length) is refused, naming what differs.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from wingbeat.errors import InputError
from wingbeat.io.files import save_npz_atomic

if TYPE_CHECKING:
    from wingbeat.multibody.fly import FreeFlight

__all__ = ["load_checkpoint", "save_checkpoint"]


def _identity(flight: FreeFlight, n_steps: int, extra: str) -> dict[str, str]:
    """What a checkpoint must match to be continued (``extra``: the caller's own settings)."""
    case = hashlib.sha256(flight.case.to_toml().encode()).hexdigest()
    settings = (
        f"{flight.aero}|{flight.steps_per_cycle}|{flight.fixed_body}|{flight.gravity.tolist()}|"
        f"{flight.added_inertia}|{flight.wing_interaction}|{flight.coupled_stations}|{flight.R0.tobytes().hex()}"
    )
    # always a control entry (an open loop's is that of ""): a closed loop's checkpoint is not
    # an open-loop flight's, nor the reverse
    control = hashlib.sha256(extra.encode()).hexdigest()
    return {"case": case, "settings": settings, "steps": str(n_steps), "control": control}


def save_checkpoint(
    path: Path,
    flight: FreeFlight,
    n_steps: int,
    step: int,
    state: tuple[Any, ...],
    out: dict[str, list[Any]],
    impulse: Any,
    loads: Any = None,
    identity: str = "",
    extra: dict[str, Any] | None = None,
) -> None:
    """Write the flight's state at ``step`` (of ``n_steps``) to ``path``, all or nothing.

    ``loads``: the load model whose state is saved (default ``flight.loads``); ``identity``: a
    text of the caller's settings that a continuation must match; ``extra``: the caller's own
    arrays (saved as ``extra_<name>``, returned by :func:`load_checkpoint`)."""
    x, R, V = state
    arrays: dict[str, Any] = {f"id_{k}": np.array(v) for k, v in _identity(flight, n_steps, identity).items()}
    arrays.update(step=np.array(step), x=x, R=R, V=V, impulse=np.asarray(impulse))
    arrays.update({f"out_{k}": np.array(v) for k, v in out.items()})
    loads_state = getattr(flight.loads if loads is None else loads, "state", None)
    if loads_state is not None:
        arrays.update({f"loads_{k}": v for k, v in loads_state().items()})
    arrays.update({f"extra_{k}": np.asarray(v) for k, v in (extra or {}).items()})
    save_npz_atomic(path, arrays)


def load_checkpoint(
    path: Path, flight: FreeFlight, n_steps: int, loads: Any = None, identity: str = ""
) -> tuple[int, tuple[Any, ...], dict[str, list[Any]], Any, dict[str, Any]]:
    """``(step, (x, R, V), recorded lists, impulse, extra arrays)`` of a checkpoint of this
    flight (and ``identity``, as saved); the load model's state is restored into ``loads``
    (default ``flight.loads``)."""
    with np.load(path) as f:
        d = {k: f[k] for k in f.files}
    for k, v in _identity(flight, n_steps, identity).items():
        if f"id_{k}" not in d or str(d[f"id_{k}"]) != v:
            raise InputError(
                "checkpoint",
                f"{path} was written by a different flight ({k} differs): delete it to start afresh",
            )
    out = {k[4:]: list(v) for k, v in d.items() if k.startswith("out_")}
    restore = getattr(flight.loads if loads is None else loads, "restore", None)
    if restore is not None:
        restore({k[6:]: v for k, v in d.items() if k.startswith("loads_")})
    extra = {k[6:]: v for k, v in d.items() if k.startswith("extra_")}
    return int(d["step"]), (d["x"], d["R"], d["V"]), out, d["impulse"], extra
