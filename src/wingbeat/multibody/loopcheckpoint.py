"""A closed-loop flight's saved state at a whole wingbeat, from which :meth:`ClosedLoopFlight.run` continues.

``ClosedLoopFlight.run(..., checkpoint=path)`` writes ``path`` after every wingbeat with
:func:`~.flycheckpoint.save_checkpoint` (all or nothing): the multibody state, everything
recorded, the plates' wakes, and what only a closed loop has, the loop's memory:

* the input schedule (every blend issued so far: its start, duration and target; re-adding
  them in order rebuilds the same schedule, since each blend starts from the previous target);
* the controller's samples (time, inputs, recorded memory), as JSON (Python writes a float's
  shortest round-tripping repr, so the values come back to the bit);
* the controller's own state (``state() -> dict of arrays`` and ``restore(dict)``; a
  controller without them cannot be checkpointed and is refused before the run).

The continued run gives the bits of the run never interrupted (tested). A checkpoint of another
loop (controller type and gains, latency, blend, kicks, tether, start, the tether's orbit) is refused, as one of
another flight is.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import FloatArray

if TYPE_CHECKING:
    from wingbeat.multibody.closedloop import BodyState, Controller, Kick
    from wingbeat.multibody.controlinputs import InputSchedule

__all__ = ["check_checkpointable", "controller_info", "loop_identity", "loop_state", "restore_loop"]

Sample = tuple[float, FloatArray, dict[str, float]]


class _Stateful(Protocol):
    def state(self) -> dict[str, Any]: ...

    def restore(self, state: dict[str, Any]) -> None: ...


def check_checkpointable(controller: Controller | None) -> None:
    """Refuse a controller whose memory cannot be saved (no ``state``/``restore`` methods)."""
    if controller is None:
        return
    if not (callable(getattr(controller, "state", None)) and callable(getattr(controller, "restore", None))):
        raise InputError(
            "checkpoint",
            f"needs a controller with state() and restore() methods ({type(controller).__name__} has none)",
        )


def controller_info(ctl: Controller | None) -> dict[str, object]:
    """A built-in controller's settings for the run's record (:attr:`FlightResult.info`): its
    kind, and the LQR weighting and integral action, the PI gains or the input limit it has."""
    gains = getattr(ctl, "gains", None)
    limit = getattr(ctl, "limit_rad", None)
    weighting = getattr(ctl, "weighting", "")
    return {
        **({"lqr_weighting": weighting} if weighting else {}),
        **({"lqr_integral_action": getattr(ctl, "sums", None) is not None} if hasattr(ctl, "sums") else {}),
        **({"pi_gains": dict(gains.__dict__)} if gains is not None else {}),
        **({"input_limit_deg": math.degrees(limit)} if limit is not None else {}),
        "control": type(ctl).__name__ if ctl is not None else "none",
    }


def loop_identity(
    controller: Controller | None,
    latency_s: float | tuple[float, ...],
    blend_fraction: float,
    kicks: Sequence[Kick],
    tethered: int,
    starts: Sequence[tuple[BodyState, Any] | None],
    path: Sequence[BodyState] | None = None,
) -> str:
    """The loop's settings, as a text that a continued run must match (``starts``: the run's
    start and its tether's orbit; ``path``: the tether's path, if one was given)."""
    gains = getattr(controller, "K", getattr(controller, "G", None))
    parts: list[str] = [
        type(controller).__name__,
        "" if gains is None else hashlib.sha256(np.asarray(gains, dtype=float).tobytes()).hexdigest(),
        repr(latency_s) if isinstance(latency_s, float) else repr([float(v) for v in latency_s]),
        repr(float(blend_fraction)),
        repr([(k.axis, k.kind, k.value, k.cycle) for k in kicks]),
        str(tethered),
    ]
    for start in starts:
        if start is None:
            parts.append("-")
            continue
        b, u = start
        for a in (b.position_m, b.attitude, b.velocity_m_s, b.omega_rad_s, np.asarray(u, dtype=float)):
            parts.append(np.asarray(a, dtype=float).tobytes().hex())
    if path is not None:
        h = hashlib.sha256()
        for b in path:
            for a in (b.position_m, b.attitude, b.velocity_m_s, b.omega_rad_s):
                h.update(np.asarray(a, dtype=float).tobytes())
        parts.append(h.hexdigest())
    return "|".join(parts)


def loop_state(
    schedule: InputSchedule, samples: Sequence[Sample], controller: Controller | None
) -> dict[str, np.ndarray]:
    """The loop's memory as arrays (for :func:`~.flycheckpoint.save_checkpoint`'s ``extra``)."""
    blends = schedule.blends()
    n = len(schedule.initial)
    out: dict[str, np.ndarray] = {
        "blend_start_s": np.array([b[0] for b in blends], dtype=float).reshape(len(blends), n),
        "blend_duration_s": np.array([b[1] for b in blends], dtype=float),
        "blend_to": np.array([b[2] for b in blends], dtype=float).reshape(len(blends), n),
        "samples": np.array(
            json.dumps([[t, [float(v) for v in u], mem] for t, u, mem in samples]),
        ),
    }
    if controller is not None:
        out |= {f"controller_{k}": np.asarray(v) for k, v in cast(_Stateful, controller).state().items()}
    return out


def restore_loop(
    extra: dict[str, np.ndarray], schedule: InputSchedule, controller: Controller | None
) -> list[Sample]:
    """Rebuild ``schedule`` and the controller's state from :func:`loop_state`'s arrays; the samples."""
    for t0, d, u in zip(extra["blend_start_s"], extra["blend_duration_s"], extra["blend_to"], strict=True):
        schedule.add(np.asarray(t0, dtype=float), float(d), u)  # (a start per input, or one for all)
    if controller is not None:
        n = len("controller_")
        cast(_Stateful, controller).restore(
            {k[n:]: v for k, v in extra.items() if k.startswith("controller_")}
        )
    return [
        (float(t), np.array(u, dtype=float), dict(mem)) for t, u, mem in json.loads(str(extra["samples"]))
    ]
