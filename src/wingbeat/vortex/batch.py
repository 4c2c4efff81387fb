"""Many plates advanced in one compiled call: the stations of a wing (or of several designs).

:func:`run_plates` prepares every plate's kernel inputs (:meth:`VortexPlate.prepare`), hands
them to :func:`_run_all` as typed lists, which runs :func:`wingbeat.vortex.stepper.run_plate`
on each in a ``prange`` loop, and wraps the outputs (:meth:`VortexPlate.finish`). This is the
one parallel layer of the full model: Numba's threads over plates, each plate's kernel serial
(``parallel_from`` is ignored inside), no Python per plate per step. Plates are handed out one
at a time, longest first, so that two threads stay busy when the costs are uneven (the tip
station of a wing takes several times the steps of the root).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence
from typing import Any

import numba
import numpy as np
from numba import njit, prange, typed
from numpy.typing import NDArray

from wingbeat.motion import PlanarMotion
from wingbeat.vortex.kernels import threads_usable as _threads_usable
from wingbeat.vortex.plate import PlateJob, VortexPlate
from wingbeat.vortex.result import SectionResult
from wingbeat.vortex.stepper import run_plate

Arr = NDArray[np.float64]
IntArr = NDArray[np.int64]


@njit(cache=True, error_model="numpy", parallel=True, nogil=True)
def _run_all(
    kins: Any,
    settings: Any,
    binvs: Any,
    core2: Arr,
    snaps: Any,
    outs: Any,
    wakes: Any,
    boxes: Any,
    carries: Any,
    order: IntArr,
    nws: IntArr,
) -> None:  # compiled: numba typed lists of each plate's kernel arguments
    """``run_plate`` on plate ``order[j]`` for every j, in parallel; wake sizes into ``nws``."""
    for j in prange(order.size):
        k = order[j]
        nws[k] = run_plate(
            kins[k], settings[k], binvs[k], core2[k], snaps[k], outs[k], wakes[k], boxes[k], carries[k]
        )


def run_plates(
    plates: Sequence[VortexPlate],
    motions: Sequence[PlanarMotion],
    snapshots: Sequence[Any] | None = None,
    threads: int = 0,
    progress: bool = False,
) -> list[SectionResult]:
    """Run ``plates[k]`` through ``motions[k]`` for every k in one parallel compiled call.

    ``snapshots[k]`` is the ``snapshots`` argument of :meth:`VortexPlate.run` for plate k
    (default: none); ``threads`` the Numba threads (0: all). Results are those of
    ``plates[k].run(motions[k], snapshots[k])``, bit for bit (each plate's kernel is the same
    serial code); ``wall_time_s`` of each is the wall time of the whole batch. ``progress``
    shows a tqdm bar of plate steps done, read from the kernels' per-step output while they run
    (the call releases the GIL).
    """
    if len(plates) != len(motions):
        raise ValueError("run_plates: one motion per plate")
    snapshots = [None] * len(plates) if snapshots is None else list(snapshots)
    jobs = [p.prepare(m, s) for p, m, s in zip(plates, motions, snapshots)]
    t0 = time.perf_counter()
    nws = run_jobs(jobs, threads, progress)
    wall = time.perf_counter() - t0
    return [p.finish(j, int(n), wall) for p, j, n in zip(plates, jobs, nws)]


def run_jobs(jobs: Sequence[PlateJob], threads: int = 0, progress: bool = False) -> IntArr:
    """Run prepared plate jobs (:meth:`VortexPlate.prepare`) in one parallel compiled call; the
    final wake size of each (the outputs, wakes and carries of the jobs are filled in place)."""
    serial = typed.List([j.kernel_args[1]._replace(parallel_min=2**62) for j in jobs])
    kins, binvs, snaps, outs, wakes, boxes, carries = (
        typed.List([j.kernel_args[i] for j in jobs]) for i in (0, 2, 4, 5, 6, 7, 8)
    )
    core2 = np.array([j.kernel_args[3] for j in jobs])
    order = np.argsort([-j.motion.n_steps for j in jobs], kind="stable").astype(np.int64)
    nws = np.zeros(len(jobs), dtype=np.int64)
    previous = numba.get_num_threads()
    numba.set_num_threads(min(previous, threads) if threads > 0 else previous)
    watch = _ProgressWatch([j.kernel_args[5].n_wake for j in jobs]) if progress else None
    try:
        if _threads_usable():
            with numba.parallel_chunksize(1):
                _run_all(kins, serial, binvs, core2, snaps, outs, wakes, boxes, carries, order, nws)
        else:  # a forked child of a process whose Numba threads already ran: one plate at a time
            for k in order:
                a = jobs[k].kernel_args
                nws[k] = run_plate(a[0], serial[k], *a[2:])
    finally:
        numba.set_num_threads(previous)
        if watch is not None:
            watch.stop()
    return nws


class _ProgressWatch:
    """A tqdm bar of plate steps done, polled from the kernels' ``n_wake`` outputs (nonzero once a
    step is done: every step sheds a trailing-edge vortex) by a background thread."""

    def __init__(self, counters: list[np.ndarray]):
        from wingbeat.progress import bar

        self._counters = counters
        self._bar = bar(sum(c.size for c in counters), "plate steps", "step")
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._poll, daemon=True)
        self._thread.start()

    def _poll(self) -> None:
        while not self._done.wait(0.5):
            self._update()

    def _update(self) -> None:
        self._bar.n = int(sum(np.count_nonzero(c) for c in self._counters))
        self._bar.refresh()

    def stop(self) -> None:
        self._done.set()
        self._thread.join()
        self._update()
        self._bar.close()
