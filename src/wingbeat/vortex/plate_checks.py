"""Input checks of :class:`wingbeat.vortex.plate.VortexPlate`: one-line errors before any work.

Each raises :class:`~wingbeat.errors.InputError` naming the setting and its allowed range
(or :class:`~wingbeat.errors.ModelDivergedError` for a run whose circulation ran away).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

from wingbeat.errors import InputError, ModelDivergedError
from wingbeat.motion import PlanarMotion
from wingbeat.vortex.settings import NAMES

#: wake snapshots kept by a run: None (the final wake), "all", every k-th step, or those steps
Snapshots = str | int | Sequence[int] | None


def fastest_point_speed(motion: PlanarMotion, chord: float) -> float:
    """An upper bound of the speed of any point of the plate over ``motion`` (m/s): the pivot's
    speed plus the pitch rate times the chord."""
    return float(np.max(np.hypot(motion.x_dot, motion.y_dot) + np.abs(motion.theta_dot) * chord))


def reference_speed(motion: PlanarMotion, chord: float) -> float:
    """The default LESP reference speed of a plate over ``motion`` (m/s): the pivot's rms
    speed, else (a plate pitching in place) the rms pitch rate times the chord, else 1."""
    u = float(np.sqrt(np.mean(motion.x_dot**2 + motion.y_dot**2)))
    if not u > 0.0:
        u = float(np.sqrt(np.mean(motion.theta_dot**2))) * chord or 1.0
    return u


def check_bounded(
    motion: PlanarMotion, gamma_bound: np.ndarray, force: np.ndarray, chord: float, u_max: float | None = None
) -> None:
    """Refuse a run whose plate circulation ran away or went non-finite.

    A plate's bound circulation cannot physically exceed that of a steady plate broadside to
    the fastest flow it meets, ``pi c U_max`` (thin-airfoil theory at 90 deg); ten times that
    (``U_max`` the fastest point of the plate, over ``motion`` unless given: a piece of a longer
    motion is judged by the whole's) is the bound. A runaway shedding feedback (docs/vortex.md,
    "Known limits") crosses it within a few steps.
    """
    if u_max is None:
        u_max = fastest_point_speed(motion, chord)
    limit = 10.0 * math.pi * chord * max(u_max, 1e-300)
    total = np.abs(gamma_bound.sum(axis=1))
    bad = ~np.isfinite(total) | (total > limit) | ~np.all(np.isfinite(force), axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        raise ModelDivergedError(
            "vortex plate",
            f"chord {chord:.4g} m: the model diverged at t = {motion.t[i]:.6g} s (step {i}): bound "
            f"circulation {total[i]:.3g} m^2/s, bound 10 pi c U_max = {limit:.3g}; refine or coarsen the time step",
        )


def check_section(
    chord: float,
    pivot: float,
    n_elements: int,
    core_radius: float,
    core_model: str,
    viscosity: float,
    density: float,
) -> None:
    """InputError unless the geometry, the core and the fluid of a plate are in range."""
    check_positive("chord", chord)
    if not (math.isfinite(pivot) and 0.0 <= pivot <= 1.0):
        raise InputError("pivot", f"is {pivot}; must be a chord fraction in [0, 1]")
    if int(n_elements) != n_elements or n_elements < 1:
        raise InputError("n_elements", f"is {n_elements}; must be an integer >= 1")
    check_positive("core_radius", core_radius, allow_zero=core_model != "blob")
    check_positive("viscosity", viscosity, allow_zero=True)
    check_positive("density", density)


def check_rules(
    n_elements: int,
    lev_threshold: float,
    lev_fraction: float,
    lev_element: int,
    lesp_critical: float,
    placement: float,
) -> None:
    """InputError unless the shedding and placement settings are in range."""
    if not (math.isfinite(lev_threshold) and 0.0 <= lev_threshold <= math.pi / 2):
        raise InputError("lev_threshold", f"is {lev_threshold}; must be in [0, pi/2] rad")
    if not math.isfinite(lev_fraction):
        raise InputError("lev_fraction", "must be finite")
    if int(lev_element) != lev_element or not 0 <= lev_element < n_elements:
        raise InputError(
            "lev_element", f"is {lev_element}; must be an element index in [0, {n_elements - 1}]"
        )
    check_positive("lesp_critical", lesp_critical, allow_zero=True)
    if not (math.isfinite(placement) and 0.0 <= placement <= 1.0):
        raise InputError("placement", f"is {placement}; must be in [0, 1]")


def check_numerics(
    parallel_from: int,
    lesp_reference_speed: float | None,
    merge_tolerance: float,
    merge_distance_chords: float,
) -> None:
    """InputError unless the threading, LESP reference speed and wake-merging settings are in range."""
    if int(parallel_from) != parallel_from or parallel_from < 0:
        raise InputError("parallel_from", f"is {parallel_from}; must be an integer >= 0")
    if lesp_reference_speed is not None:
        check_positive("lesp_reference_speed", lesp_reference_speed)
    check_positive("merge_tolerance", merge_tolerance, allow_zero=True)
    check_positive("merge_distance_chords", merge_distance_chords, allow_zero=True)


def check_positive(name: str, value: float, allow_zero: bool = False) -> None:
    ok = math.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        raise InputError(name, f"is {value}; must be {'>= 0' if allow_zero else '> 0'} and finite")


def setting_choice(name: str, value: str) -> IntEnum:
    """The enum member named ``value`` among the choices of setting ``name``."""
    allowed = NAMES[name]
    if value not in allowed:
        raise InputError(name, f"is {value!r}; must be one of {', '.join(allowed)}")
    return allowed[value]


def snapshot_steps(snapshots: Snapshots, n: int) -> NDArray[np.int64]:
    if snapshots is None:
        return np.zeros(0, dtype=np.int64)
    if isinstance(snapshots, str):
        if snapshots != "all":
            raise InputError("snapshots", f"is {snapshots!r}; must be None, 'all', an int or a list of steps")
        return np.arange(n, dtype=np.int64)
    if isinstance(snapshots, (int, np.integer)):
        if snapshots < 1:
            raise InputError("snapshots", f"is {snapshots}; a stride must be >= 1")
        s = np.arange(0, n, int(snapshots), dtype=np.int64)
        return np.union1d(s, [n - 1]).astype(np.int64)
    s = np.asarray(snapshots, dtype=np.int64)
    if s.ndim != 1 or np.any(s < 0) or np.any(s >= n):
        raise InputError("snapshots", f"steps must lie in [0, {n - 1}]")
    return np.unique(s)
