"""``--aero full-coupled``: the full model's vortex plates in lockstep with the multibody equations.

Every spanwise station of both wings has its own vortex plate (the full model's
:class:`~wingbeat.section_model.SectionModel`, the case's ``[full_model]`` settings and
stations), advanced one integrator step at a time (:class:`~wingbeat.vortex.stepped.SteppedPlates`,
all plates in one parallel call per step). Nothing is tabulated and nothing assumes
hover: each section moves relative to the still air with

* the prescribed wing motion relative to the body, as in the full model (``x = r alpha``,
  ``y = r gamma``, ``theta = -beta``, :func:`wingbeat.stations.station_motion`), plus
* the body's own motion at the section: ``u_b = v_joint + omega x (r e_span)`` (body axes)
  resolved on the section's stroke and normal directions, and ``-omega . e_span`` on its pitch
  rate. The section plane's own rotation is left out, as strip theory leaves out the stroke's.

The left wing is the right wing of the mirrored motion (``S v``, ``-S omega``), mirrored back.
The added inertia is in the mass matrix (:mod:`.added_inertia`, the same BEM sections), so the
loads are the plates' circulatory loads only (nothing counted twice).

**The step.** At ``t_i`` (the record callback, after the projection) the body's part of every
section's velocity is known; over ``(t_i, t_i + h]`` it is extrapolated linearly from its values
at ``t_{i-1}`` and ``t_i`` (the wings' own part is exact at every plate sub-step) and the plates
step through it (``m`` sub-steps per step, the full model's ``min_steps_per_chord`` rule). The
RK4 stages at ``t_i``, ``t_i + h/2`` and ``t_i + h`` then take the plates' loads at those times
(at ``h/2`` the mean of the two neighbouring sub-steps when ``m`` is odd). With the body fixed
the plates step through exactly the full model's section motions (test).

**Far-wake merging** needs the box each plate stays in for the rest of the run
(:mod:`wingbeat.vortex.stepped`): here the prescribed path's box (a whole stroke, or the rest of
the run when less is left), moved with the body's displacement so far. A body that later drifts
back by more than ``merge_distance_chords`` into wake it left behind meets merged vortices there.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.frames import SectionFrame
from wingbeat.liegroup import FloatArray
from wingbeat.motion import PlanarMotion
from wingbeat.multibody.flygrid import Motion, StageGrid
from wingbeat.multibody.flymodel import S_MIRROR, FlyConfig
from wingbeat.stations import station_motion, stations, substeps

if TYPE_CHECKING:
    from wingbeat.case import Case
    from wingbeat.kinematics import WingAngles
    from wingbeat.multibody.flyloads import WingLoadTable
    from wingbeat.vortex.stepped import PieceLoads, SteppedPlates

__all__ = ["LockstepError", "LockstepFullLoads"]


class LockstepError(ValueError):
    """The lockstep loads were asked for at a time outside the step the plates have reached."""


class LockstepFullLoads:
    """Wing loads of the vortex plates stepped with the integrator (see the module docstring).

    Parameters
    ----------
    case : wingbeat.case.Case
    motion : WingMotion or ControlledMotion
        The wings' motion relative to the body on the stage grid (to turn loads into wing
        axes); a :class:`~.controlinputs.ControlledMotion` also gives the controlled angles
        between the stages (``angles_over``), and its inputs grow the far-wake boxes.
    config : FlyConfig
    hover : WingLoadTable
        Quasi-steady hover loads without their added-mass term, for the initial-impulse estimate.
    substeps : sequence of int, optional
        Plate sub-steps per integrator step of each station (default: the full model's rule on
        the wings' motion at the run's start inputs, :meth:`_substeps`): given, for runs that
        must step alike whatever their inputs (the calls of a stroboscopic map).
    """

    quasi_hover = False

    def __init__(
        self,
        case: Case,
        motion: Motion,
        config: FlyConfig,
        hover: WingLoadTable,
        substeps: Sequence[int] | None = None,
    ):
        fm = case.full_model
        self.case, self.motion = case, motion
        self.hover: WingLoadTable | None = hover
        self.kin = case.kinematics
        self.grid: StageGrid = motion.grid
        self.h = self.grid.h
        self.stations = stations(case.morphology, fm.span_stations, fm.one_station)
        self.joints = (config.joint(0), config.joint(1))
        self.width = np.array([st.width_m for st in self.stations])
        self.radius = np.array([st.radius_m for st in self.stations])
        pivot = case.morphology.pivot_fraction
        self.m = (
            self._substeps(pivot, fm.min_steps_per_chord) if substeps is None else [int(v) for v in substeps]
        )
        if len(self.m) != len(self.stations) or min(self.m) < 1:
            raise ValueError(f"LockstepFullLoads: one sub-step count >= 1 per station, got {self.m}")
        self.least = np.full(len(self.stations), np.inf)  # the fewest steps per chord met so far
        self.reach = [st.chord_m * max(pivot, 1.0 - pivot) for st in self.stations]
        self._cycle = [self._fine_motion(k, 0.0, self.kin.period_s) for k in range(len(self.stations))]
        self.t_end: float | None = None
        self.plates: SteppedPlates | None = None

    # set-up -----------------------------------------------------------------------------------
    def _substeps(self, pivot: float, min_steps_per_chord: float) -> list[int]:
        """Plate sub-steps per integrator step of each station: the full model's rule
        (:func:`~wingbeat.stations.substeps`) on the wings' motion at the run's start inputs,
        never fewer than on the case's own wingbeat. A trim's amplitude input speeds the
        stroke (the Mars vehicle's quasi-steady trim, +0.44 rad on pi/2: 28 % faster), and the
        rule on the case's wingbeat alone would then resolve a chord's travel in fewer steps
        than the setting asks."""
        t: FloatArray = np.arange(self.grid.steps_per_cycle + 1, dtype=float) * self.h
        angles = [self.kin.evaluate(t), self.angles(0, t), self.angles(1, t)]
        return [
            max(
                substeps(station_motion(a, t, st.radius_m), st.chord_m, pivot, min_steps_per_chord)
                for a in angles
            )
            for st in self.stations
        ]

    def resolution(self) -> dict[str, list[float]]:
        """Each station's sub-steps per integrator step and the fewest plate steps per chord
        of edge travel met so far (the body's motion and the control inputs included; the
        full model asks for ``min_steps_per_chord``), for the run's record."""
        return {"substeps": [int(v) for v in self.m], "least_steps_per_chord": [float(v) for v in self.least]}

    def _track_resolution(self, pieces: list[PlanarMotion]) -> None:
        """Lower :attr:`least` to the steps per chord of edge travel the pieces just stepped had."""
        S = len(self.stations)
        for j, p in enumerate(pieces):
            k = j % S
            speed = float(np.max(np.hypot(p.x_dot, p.y_dot) + np.abs(p.theta_dot) * self.reach[k]))
            if speed > 0:
                self.least[k] = min(self.least[k], self.stations[k].chord_m * self.m[k] / (speed * self.h))

    def _fine_motion(self, k: int, t0: float, t1: float) -> PlanarMotion:
        """Station ``k``'s prescribed motion sampled on its plate grid over ``[t0, t1]``."""
        n = max(1, round((t1 - t0) / self.h * self.m[k]))
        t = t0 + (t1 - t0) * np.arange(n + 1) / n
        return station_motion(self.kin.evaluate(t), t, float(self.radius[k]))

    def _new_plates(self) -> SteppedPlates:
        from wingbeat.section_model import SectionModel
        from wingbeat.strip import STATION_THREADS
        from wingbeat.vortex.plate_checks import fastest_point_speed, reference_speed
        from wingbeat.vortex.stepped import SteppedPlates

        plates, u_max = [], []
        for _side in (0, 1):
            for st, cyc in zip(self.stations, self._cycle, strict=True):
                plate = SectionModel.of_case(self.case, st.chord_m).plate()
                plate.lesp_reference_speed = reference_speed(cyc, st.chord_m)
                plates.append(plate)
                u_max.append(fastest_point_speed(cyc, st.chord_m))
        return SteppedPlates(plates, u_max, threads=STATION_THREADS)

    def start(self, t_end: float | None = None) -> None:
        """Plates at rest, for a run that ends at ``t_end`` (None: open-ended)."""
        S = len(self.stations)
        self.t_end = t_end
        self.plates = self._new_plates()
        self.least = np.full(S, np.inf)
        self.t_now = math.nan
        self.delta_prev: FloatArray | None = None
        self.offset = np.zeros((2, S, 3))  # body-made displacement of each section (x, y, theta)
        self.x_end = np.zeros((2, S))  # prescribed x at the step's end (continued when there is deviation)
        self.margin = 0.0  # the largest stroke change the control inputs made so far (rad)
        self.last = np.zeros((2 * S, 3))  # (fx, fy, moment) of each plate at t_i
        self._last_speed = np.zeros((2 * S, 3))  # its (x_dot, y_dot, theta_dot) there
        self.history: list[FloatArray] = []  # (fx, fy, moment) of every plate at every step time
        self.t_step = math.nan
        self.stage: dict[int, tuple[FloatArray, FloatArray]] = {}

    # one step -----------------------------------------------------------------------------------
    def angles(self, side: int, t: FloatArray) -> WingAngles:
        """Wing ``side``'s angles relative to the body at times ``t`` (the left's as the right
        wing of the mirrored motion): the case's, or those of the control inputs."""
        over = getattr(self.motion, "angles_over", None)
        return self.kin.evaluate(t) if over is None else over(self.kin, side, t)

    def frame(self, side: int, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(e_span, e_stroke, e_up)`` of wing ``side``'s sections at ``t`` (body axes, mirrored)."""
        f = SectionFrame.from_angles(self.angles(side, np.array([t])))
        return f.e_span[0], f.e_stroke[0], f.e_up[0]

    def body_part(self, t: float, V: FloatArray) -> FloatArray:
        """(2, S, 3): the body's part of each section's (x_dot, y_dot, theta_dot) at ``t``."""
        v0, w = V[0, :3], V[0, 3:]
        out = np.zeros((2, len(self.stations), 3))
        for side in (0, 1):
            e_span, e_stroke, e_up = self.frame(side, t)
            v_root = v0 + np.cross(w, self.joints[side])
            vr, wr = (v_root, w) if side == 0 else (S_MIRROR @ v_root, -(S_MIRROR @ w))
            u = vr[None, :] + self.radius[:, None] * np.cross(wr, e_span)[None, :]
            out[side, :, 0] = u @ e_stroke
            out[side, :, 1] = u @ e_up
            out[side, :, 2] = -(wr @ e_span)
        return out

    def advance(self, i: int, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> None:
        """Step the plates over ``(t, t + h]`` from the state at ``t`` (``i`` = step index)."""
        if self.plates is None or (i == 0) != math.isnan(self.t_now):
            raise LockstepError("LockstepFullLoads.advance: start() first, then every step in order")
        first = i == 0
        delta = self.body_part(t, V)
        slope = np.zeros_like(delta) if self.delta_prev is None else (delta - self.delta_prev) / self.h
        S = len(self.stations)
        self._track_inputs(t)
        pieces: list[PlanarMotion] = []
        for side in (0, 1):
            for k in range(S):
                p = self._prescribed(side, k, t, first)
                self.x_end[side, k] = p.x[-1]
                piece, self.offset[side, k] = _with_body(
                    p, t, delta[side, k], slope[side, k], self.offset[side, k]
                )
                pieces.append(piece if first else _drop_first(piece))
        self._track_resolution(pieces)
        ahead = [self._ahead(j // S, j % S, t + self.h, self.offset[j // S, j % S]) for j in range(2 * S)]
        loads = self.plates.advance(pieces, ahead)
        self._stage_loads(t, pieces, loads, first)
        self.delta_prev, self.t_now = delta, t

    def _prescribed(self, side: int, k: int, t: float, first: bool) -> PlanarMotion:
        """Station ``k``'s prescribed motion at its sub-steps of ``[t, t + h]``, continuing the
        last step's x (equal to ``r alpha`` without deviation)."""
        m = self.m[k]
        tau = t + self.h * np.arange(m + 1) / m
        p = station_motion(self.angles(side, tau), tau, float(self.radius[k]))
        return p if first else replace(p, x=p.x + (self.x_end[side, k] - p.x[0]))

    def _track_inputs(self, t: float) -> None:
        """The largest change of the stroke angle's range the control inputs made (rad), now and
        at the step's end: stroke offset + amplitude change + half the asymmetry."""
        inputs = getattr(self.motion, "inputs", None)
        if inputs is not None:
            for u in (inputs(t), inputs(t + self.h)):
                self.margin = max(self.margin, abs(u[0]) + abs(u[3]) + 0.5 * abs(u[1]))

    def _ahead(self, side: int, k: int, t: float, off: FloatArray) -> FloatArray | None:
        """The box plate ``k`` of wing ``side`` stays in after ``t`` (module docstring), grown by
        the control inputs' largest stroke change so far; None at the run's end."""
        if self.t_end is not None and t >= self.t_end - 1e-9 * self.h:
            return None
        if self.t_end is None or self.t_end - t >= self.kin.period_s:
            x, y = self._cycle[k].x, self._cycle[k].y
        else:
            path = self._fine_motion(k, t, self.t_end)
            x, y = path.x + (self.x_end[side, k] - path.x[0]), path.y
        r = self.reach[k] + self.margin * float(self.radius[k])
        return np.array(
            [x.min() + off[0] - r, x.max() + off[0] + r, y.min() + off[1] - r, y.max() + off[1] + r]
        )

    def _stage_loads(
        self, t: float, pieces: list[PlanarMotion], loads: list[PieceLoads], first: bool
    ) -> None:
        """The wing loads and powers at the step's three stage times."""
        S = len(self.stations)
        at = np.zeros((3, 2 * S, 3))  # stage (t, t + h/2, t + h) x plate x (fx, fy, moment)
        speed = np.zeros((3, 2 * S, 3))  # the plates' (x_dot, y_dot, theta_dot) there
        for j, (pc, ld) in enumerate(zip(pieces, loads, strict=True)):
            f = np.column_stack([ld.force, ld.moment])
            v = np.column_stack([pc.x_dot, pc.y_dot, pc.theta_dot])
            if not first:  # a later piece starts after t: the last step's end goes in front
                f, v = np.vstack([self.last[j], f]), np.vstack([self._last_speed[j], v])
            m = self.m[j % S]
            lo, hi = m // 2, (m + 1) // 2  # the sample at t + h/2, or the two around it
            at[:, j] = f[0], 0.5 * (f[lo] + f[hi]), f[m]
            speed[:, j] = v[0], 0.5 * (v[lo] + v[hi]), v[m]
        self.last, self._last_speed = at[2].copy(), speed[2].copy()
        if first:
            self.history.append(at[0].copy())
        self.history.append(at[2].copy())
        self.stage = {c: self.wing_loads(t + 0.5 * c * self.h, at[c], speed[c]) for c in range(3)}
        self.t_step = t

    def wing_loads(self, t: float, f: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``(Q (3, 6), power (2,))`` at ``t`` from every plate's load ``f`` (per unit span:
        force in the plate's frame, moment about the pivot) and motion ``v``: the strips summed
        into each wing's generalised force, body-fixed, and the aerodynamic power."""
        S = len(self.stations)
        Q, P = np.zeros((3, 6)), np.zeros(2)
        for side in (0, 1):
            e_span, e_stroke, e_up = self.frame(side, t)
            fs = f[side * S : (side + 1) * S]
            w = self.width
            F2, rf, mp = w @ fs[:, :2], (w * self.radius) @ fs[:, :2], w @ fs[:, 2]
            F = F2[0] * e_stroke + F2[1] * e_up
            M = np.cross(e_span, rf[0] * e_stroke + rf[1] * e_up) - mp * e_span
            if side == 1:
                F, M = S_MIRROR @ F, -(S_MIRROR @ M)
            Rt = self.motion.at(side, t)[0].T
            Q[1 + side, :3], Q[1 + side, 3:] = Rt @ F, Rt @ M
            P[side] = -np.sum(w * np.einsum("kj,kj->k", fs, v[side * S : (side + 1) * S]))
        return Q, P

    def state_jumped(self) -> None:
        """The state was changed between steps (a kick): do not extrapolate across the jump."""
        self.delta_prev = None

    # saved state (wingbeat.multibody.flycheckpoint) -------------------------------------------
    def state(self) -> dict[str, np.ndarray]:
        """Everything :meth:`advance` carries from step to step, the plates' wakes included."""
        assert self.plates is not None
        d = {f"plates_{k}": v for k, v in self.plates.state().items()}
        d.update(
            delta_prev=np.full((2, len(self.stations), 3), np.nan)
            if self.delta_prev is None
            else self.delta_prev,
            offset=self.offset,
            x_end=self.x_end,
            last=self.last,
            last_speed=self._last_speed,
            history=np.array(self.history),
            times=np.array([self.t_now, self.t_step, self.margin]),
            least_steps_per_chord=self.least,
            stage_Q=np.array([self.stage[c][0] for c in range(3)]),
            stage_P=np.array([self.stage[c][1] for c in range(3)]),
        )
        return {k: np.array(v, copy=True) for k, v in d.items()}

    def restore(self, d: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`state` (after :meth:`start` for the same run)."""
        assert self.plates is not None
        self.plates.restore({k[7:]: v for k, v in d.items() if k.startswith("plates_")})
        dp = d["delta_prev"]
        self.delta_prev = None if np.isnan(dp).all() else dp.copy()
        self.offset, self.x_end, self.last = d["offset"].copy(), d["x_end"].copy(), d["last"].copy()
        self._last_speed = d["last_speed"].copy()
        self.history = list(d["history"])
        self.t_now, self.t_step, self.margin = (float(v) for v in d["times"])
        self.least = d["least_steps_per_chord"].copy()
        self.stage = {c: (d["stage_Q"][c].copy(), d["stage_P"][c].copy()) for c in range(3)}

    # the LoadModel interface ----------------------------------------------------------------
    def _lookup(self, t: float) -> tuple[FloatArray, FloatArray]:
        c = (t - self.t_step) / (0.5 * self.h)
        j = round(c) if math.isfinite(c) else -1
        if j not in (0, 1, 2) or abs(c - j) > 1e-9:
            raise LockstepError(
                f"full-coupled loads asked at t = {t!r} s; the plates have reached the step from "
                f"{self.t_step!r} s (stage times t, t + h/2, t + h only)"
            )
        return self.stage[j]

    def __call__(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Loads (3, 6) per body in its axes (force; moment about the wing joint), body 0 none."""
        return self._lookup(t)[0]

    def power(self, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> FloatArray:
        """Aerodynamic (circulatory) power (W) of the (right, left) wing, shape (2,)."""
        return self._lookup(t)[1]


def _with_body(
    p: PlanarMotion, t: float, d: FloatArray, s: FloatArray, off: FloatArray
) -> tuple[PlanarMotion, FloatArray]:
    """The prescribed motion ``p`` plus the body's part: velocities ``d + s (tau - t)`` for
    (x, y, theta) integrated from the offsets ``off``; the offsets at the end."""
    dt = p.t - t
    pos = off[None, :] + dt[:, None] * d[None, :] + 0.5 * dt[:, None] ** 2 * s[None, :]
    vel = d[None, :] + dt[:, None] * s[None, :]
    moved = PlanarMotion(
        t=p.t,
        x=p.x + pos[:, 0],
        y=p.y + pos[:, 1],
        theta=p.theta + pos[:, 2],
        x_dot=p.x_dot + vel[:, 0],
        y_dot=p.y_dot + vel[:, 1],
        theta_dot=p.theta_dot + vel[:, 2],
        x_ddot=p.x_ddot + s[0],
        y_ddot=p.y_ddot + s[1],
        theta_ddot=p.theta_ddot + s[2],
    )
    return moved, pos[-1].copy()


def _drop_first(p: PlanarMotion) -> PlanarMotion:
    return PlanarMotion(**{k: getattr(p, k)[1:] for k in PlanarMotion.__dataclass_fields__})
