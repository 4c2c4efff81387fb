"""Grouped state of the plate's time loop: the prescribed motion and the per-step outputs.

Named tuples of preallocated arrays, passed whole to the compiled kernels of
:mod:`wingbeat.vortex.stepper` and :mod:`wingbeat.vortex.shedding`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from wingbeat.vortex.kernels import Arr


class Kinematics(NamedTuple):
    """Prescribed motion: time (s), pivot position (m), chord angle (rad) and their rates."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    x_dot: np.ndarray
    y_dot: np.ndarray
    theta_dot: np.ndarray


class Outputs(NamedTuple):
    """Per-step results (see :class:`wingbeat.vortex.plate.SectionResult`)."""

    gamma_bound: np.ndarray
    gamma_tev: np.ndarray
    gamma_lev: np.ndarray
    n_wake: np.ndarray
    aoa: np.ndarray
    lesp: np.ndarray
    force_kj: np.ndarray
    force_ub: np.ndarray
    force_impulse: np.ndarray
    moment_impulse: np.ndarray
    total_circulation: np.ndarray
    circulation_scale: np.ndarray
    snapshot_x: np.ndarray
    snapshot_y: np.ndarray
    snapshot_gamma: np.ndarray
    snapshot_origin: np.ndarray


class Carry(NamedTuple):
    """What one plate step hands the next, so that a run can stop and go on where it stopped.

    ``counters`` = (steps done, wake size, index of the last trailing-edge vortex shed, of the
    last leading-edge vortex; -1: none); ``last`` = (t, pivot x, pivot y, dt) of the last step
    done; ``edges`` = its leading- and trailing-edge positions (x, y, x, y); ``bound`` (4, N_v)
    its bound vortices' x, y and circulations and the elements' circulation integrals (the
    unsteady-Bernoulli term). A fresh carry is the plate at rest before its first step.
    """

    counters: np.ndarray
    last: np.ndarray
    edges: np.ndarray
    bound: np.ndarray


def allocate_carry(nv: int) -> Carry:
    """The carry of a plate of ``nv`` elements that has not moved yet."""
    return Carry(np.array([0, 0, -1, -1], dtype=np.int64), np.zeros(4), np.zeros(4), np.zeros((4, nv)))


def allocate_outputs(n: int, nv: int, n_snapshots: int, capacity: int) -> Outputs:
    """Zeroed output arrays for ``n`` steps of a plate of ``nv`` elements."""

    def z(*shape: int) -> Arr:
        return np.zeros(shape)

    return Outputs(
        z(n, nv),
        z(n),
        z(n),
        np.zeros(n, dtype=np.int64),
        z(n),
        z(n),
        z(n, nv, 2),
        z(n, nv, 2),
        z(n, 2),
        z(n),
        z(n),
        z(n),
        z(n_snapshots, capacity),
        z(n_snapshots, capacity),
        z(n_snapshots, capacity),
        np.zeros((n_snapshots, capacity), dtype=np.int8),
    )
