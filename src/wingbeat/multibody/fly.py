"""The fly as a multibody system: a main body and two wings on prescribed (rheonomic) joints.

:class:`FreeFlight` is the simulation driver: it builds the fly (:mod:`.flymodel`: bodies,
joints, the wings' prescribed motion), tabulates that motion on the RK4 stage grid
(:mod:`.flygrid`), picks the wing loads (:mod:`.flyloads`, a :class:`~.flyloads.LoadModel`
per ``aero`` mode), starts from the trimmed initial impulse of hover (:mod:`.flytrim`) and
integrates with MK-RK4 and joint projection into a :class:`~.flyresult.FlightResult`
(:mod:`.flyresult`: summary, dataset, save). The names of those modules are re-exported here.
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from wingbeat.errors import InputError
from wingbeat.liegroup import SO3, FloatArray
from wingbeat.multibody.added_inertia import fly_added_mass
from wingbeat.multibody.dae import MultibodySystem
from wingbeat.multibody.flycheckpoint import load_checkpoint, save_checkpoint
from wingbeat.multibody.flygrid import Motion, OffGridError, StageGrid, WingMotion, relative_motion
from wingbeat.multibody.flyloads import (
    AERO_MODES,
    COUPLED_STATIONS,
    CoupledQuasiSteadyLoads,
    LoadModel,
    TabulatedLoads,
    load_model,
)
from wingbeat.multibody.flymodel import S_MIRROR, FlyConfig, fly_bodies, wing_relative_motion
from wingbeat.multibody.flyresult import FlightResult, summarize, trajectory_dataset
from wingbeat.multibody.flytrim import initial_state, periodic_initial_impulse, trimmed_initial_impulse
from wingbeat.multibody.integrator import Record, records_after
from wingbeat.multibody.joints import FixedJoint, Joint, PrescribedJoint
from wingbeat.multibody.wingpair import flight_pair

if TYPE_CHECKING:
    from collections.abc import Sequence

    from wingbeat.case import Case

__all__ = [
    "AERO_MODES",
    "COUPLED_STATIONS",
    "S_MIRROR",
    "CoupledQuasiSteadyLoads",
    "FlightResult",
    "FlyConfig",
    "FreeFlight",
    "LoadModel",
    "OffGridError",
    "StageGrid",
    "TabulatedLoads",
    "WingMotion",
    "fly_bodies",
    "summarize",
    "trajectory_dataset",
    "wing_relative_motion",
]

Progress = Callable[[int, int], object]
_RECORDED = ("t", "x", "R", "V", "tau", "gerr", "paero")


class FreeFlight:
    """Free (or fixed-body) flight of a case's fly under gravity and wing loads.

    Parameters
    ----------
    case : wingbeat.case.Case
    aero : {"quasi-steady", "quasi-steady-coupled", "full", "off"}
        Wing loads: tabulated quasi-steady loads of hover ("quasi-steady"), quasi-steady loads
        with the body's motion fed back at every stage ("quasi-steady-coupled"), the tabulated
        full model's loads ("full"), or none.
    gravity : bool
        Apply the case's gravity.
    fixed_body : bool
        Weld the body to the inertial frame (standstill hover); joint torques and power are then
        those of a tethered fly.
    steps_per_cycle : int
        MK-RK4 steps per flapping period.
    config : FlyConfig
    initial_attitude : array_like (3,), optional
        Initial body rotation vector (rad), e.g. to study a perturbation.
    coupled_stations : int
        Gauss-Legendre span stations of the "quasi-steady-coupled" loads (the tabulated modes
        use the case's ``numerics.span_stations_qs``).
    added_inertia : bool
        Put the fluid's added inertia into the mass matrix (:mod:`.added_inertia`: the wings'
        strip-integrated BEM matrices, the body's spheroid) and leave the quasi-steady
        added-mass term out of the loads (default off; not with ``aero="full"``).
    wing_interaction : bool, optional
        With the added inertia, also the added mass the two wings share (:mod:`.wingpair`: the
        wing-wing blocks near the stroke reversals, their rate and configuration loads). None
        (default): included when the wings stay apart, else left out and said so
        (``pair_note``, the run's info); True: required (wings that pass through each other are
        refused); False: each body carries only its own block.

    Attributes
    ----------
    grid : StageGrid
        The RK4 stage times of one period, on which motion and loads are tabulated.
    motion : WingMotion
        The wings' prescribed motion relative to the body.
    loads : LoadModel
        The wing loads ``(t, x, R, V) -> (3, 6)``.
    system : MultibodySystem
    """

    def __init__(
        self,
        case: Case,
        aero: str = "quasi-steady",
        gravity: bool = True,
        fixed_body: bool = False,
        steps_per_cycle: int = 200,
        config: FlyConfig = FlyConfig(),
        initial_attitude: Sequence[float] | FloatArray | None = None,
        coupled_stations: int = COUPLED_STATIONS,
        added_inertia: bool = False,
        wing_interaction: bool | None = None,
    ):
        if aero not in AERO_MODES:
            raise InputError("aero", f"must be one of {', '.join(AERO_MODES)}, got {aero!r}")
        if int(coupled_stations) != coupled_stations or coupled_stations < 2:
            raise InputError("coupled_stations", f"must be an integer >= 2, got {coupled_stations}")
        if int(steps_per_cycle) != steps_per_cycle or steps_per_cycle < 16:
            raise InputError("steps_per_cycle", f"must be an integer >= 16, got {steps_per_cycle}")
        self.case = case
        self.aero = aero
        self.coupled = aero == "quasi-steady-coupled"
        self.coupled_stations = int(coupled_stations)
        self.fixed_body = bool(fixed_body)
        self.steps_per_cycle = int(steps_per_cycle)
        self.config = config
        self.kin = case.kinematics
        self.grid = StageGrid(self.kin.period_s, self.steps_per_cycle)
        self.h = self.grid.h
        self.added_inertia = bool(added_inertia) or aero == "full-coupled"
        self.added_mass = fly_added_mass(case, config) if self.added_inertia else None
        self._pair_wanted = wing_interaction if self.added_inertia else False
        self.pair, self.pair_note = flight_pair(case, config, self._pair_wanted)
        self.wing_interaction = self.pair is not None
        self.bodies = fly_bodies(
            case.morphology, config, None if self.added_mass is None else self.added_mass.as_list()
        )
        self.p_joint = config.joint(0)
        g = case.environment.gravity_m_s2 if gravity else 0.0
        self.gravity = np.array([0.0, 0.0, -g])
        self.R0 = np.eye(3) if initial_attitude is None else SO3.exp(np.asarray(initial_attitude)).matrix
        self.motion = WingMotion.tabulate(self.kin, self.grid)
        self.loads = load_model(aero, case, self.motion, config, self.coupled_stations, self.added_inertia)
        self.system = self.build_system(self.motion, self.loads)

    def build_system(self, motion: Motion, loads: LoadModel) -> MultibodySystem:
        """The fly's :class:`MultibodySystem` with the wings on ``motion`` under ``loads``
        (gravity, the body weld of ``fixed_body``)."""
        joints: list[Joint] = [
            PrescribedJoint(0, 1, self.p_joint, np.zeros(3), relative_motion(motion, 0)),
            PrescribedJoint(0, 2, self.config.joint(1), np.zeros(3), relative_motion(motion, 1)),
        ]
        if self.fixed_body:
            joints.append(FixedJoint(None, 0, np.zeros(3), np.zeros(3), self.R0))
        return MultibodySystem(self.bodies, joints, gravity=self.gravity, loads=loads, coupling=self.pair)

    # initial state (wingbeat.multibody.flytrim) -------------------------------------------
    def trimmed_initial_impulse(self, iterations: int = 8, tol_rad_per_cycle: float = 1e-6) -> FloatArray:
        """:func:`~.flytrim.trimmed_initial_impulse`: the initial impulse of periodic hover, by shooting."""
        return trimmed_initial_impulse(self, iterations, tol_rad_per_cycle)

    def periodic_initial_impulse(self) -> FloatArray:
        """:func:`~.flytrim.periodic_initial_impulse`: its first-order estimate."""
        return periodic_initial_impulse(self)

    def initial_state(
        self, impulse: Sequence[float] | FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:func:`~.flytrim.initial_state` with the total impulse ``impulse`` (linear, angular about
        the origin; default :meth:`periodic_initial_impulse`, which is zero without loads: the fly
        starts at rest as a whole)."""
        Pi = self.periodic_initial_impulse() if impulse is None else np.asarray(impulse, dtype=float)
        return initial_state(self, Pi)

    # run -----------------------------------------------------------------------------------
    def run(
        self,
        cycles: int = 1,
        progress: Progress | None = None,
        trim: bool = True,
        impulse: Sequence[float] | FloatArray | None = None,
        checkpoint: str | Path | None = None,
    ) -> FlightResult:
        """Integrate ``cycles`` flapping periods with MK-RK4 and joint projection.

        Parameters
        ----------
        cycles : int
        progress : callable ``(i, n)``, optional
        trim : bool
            Start from :meth:`trimmed_initial_impulse` (periodic hover) rather than from
            :meth:`periodic_initial_impulse` (first-order estimate).
        impulse : array_like (6,), optional
            Initial total impulse, overriding both (zero: the fly starts at rest as a whole).
        checkpoint : path, optional
            Save the state there after every wingbeat, and continue from it if it exists
            (:mod:`.flycheckpoint`: the same bits as a run never interrupted).

        Returns
        -------
        FlightResult
        """
        if int(cycles) != cycles or cycles < 1:
            raise InputError("cycles", f"must be an integer >= 1, got {cycles}")
        n, N = int(cycles) * self.steps_per_cycle, self.steps_per_cycle
        wall = _time.perf_counter()
        ck = None if checkpoint is None else Path(checkpoint)
        start = getattr(self.loads, "start", None)
        if start is not None:  # lockstep loads: plates at rest, for a run of n steps
            start(n * self.h)
        if ck is not None and ck.exists():
            i, state, recorded, Pi, _ = load_checkpoint(ck, self, n)
            out, record = self.recorder(self.system, self.loads, n, progress, recorded)
        else:
            Pi = self.start_impulse(trim, impulse)
            out, record = self.recorder(self.system, self.loads, n, progress)
            i, state = 0, self.initial_state(Pi)
            record(0, 0.0, *state)
        while i < n:
            k = min(N, n - i)
            x, R, V = state
            _, x, R, V = self.system.simulate(
                0.0, x, R, V, self.h, k, record=records_after(i, record), first_step=i
            )
            state = (x, R, V)
            i += k
            if ck is not None:
                save_checkpoint(ck, self, n, i, state, out, Pi)
        return self.result(out, cycles, _time.perf_counter() - wall, Pi)

    def start_impulse(
        self, trim: bool = True, impulse: Sequence[float] | FloatArray | None = None
    ) -> FloatArray:
        """The initial impulse of :meth:`run`: ``impulse``, else the trimmed (or first-order) one."""
        if impulse is not None:
            return np.asarray(impulse, dtype=float)
        if self.aero == "full-coupled":  # shooting would need the plates: the coupled QS fly's start
            return self.stand_in().start_impulse(trim)
        return self.trimmed_initial_impulse() if trim else self.periodic_initial_impulse()

    def stand_in(self) -> FreeFlight:
        """The same fly with the coupled quasi-steady loads and the added inertia in the mass
        matrix: the trimmed start of ``aero="full-coupled"`` (its shooting would run the plates)."""
        return FreeFlight(
            self.case,
            aero="quasi-steady-coupled",
            gravity=bool(self.gravity[2] != 0.0),
            fixed_body=self.fixed_body,
            steps_per_cycle=self.steps_per_cycle,
            config=self.config,
            initial_attitude=SO3(self.R0).log(),
            coupled_stations=self.coupled_stations,
            added_inertia=True,
            wing_interaction=self._pair_wanted,
        )

    @staticmethod
    def recorder(
        system: MultibodySystem,
        loads: LoadModel,
        n: int,
        progress: Progress | None = None,
        out: dict[str, list[object]] | None = None,
    ) -> tuple[dict[str, list[object]], Record]:
        """``(samples, record)``: the integrator's record callback and the lists it fills
        (``out``: lists recorded already, continued)."""
        s = system
        out = {k: [] for k in _RECORDED} if out is None else out

        advance = getattr(loads, "advance", None)  # lockstep loads step their plates here

        def record(i: int, t: float, x: FloatArray, R: FloatArray, V: FloatArray) -> None:
            if advance is not None and i < n:
                advance(i, t, x, R, V)
            _, lam = s.solve(t, x, R, V)
            CL = s.constraint_loads(t, x, R, V, lam)
            out["t"].append(t)
            out["x"].append(x.copy())
            out["R"].append(R.copy())
            out["V"].append(V.copy())
            out["tau"].append(CL[:2, 3:].copy())  # torque on each wing about its joint, wing axes
            out["gerr"].append(np.abs(s.constraint_residuals(t, x, R)).max())
            out["paero"].append(loads.power(t, x, R, V).copy())
            if progress is not None:
                progress(i, n)

        return out, record

    def _info(self, cycles: int, wall: float, impulse: FloatArray, loads: LoadModel) -> dict[str, object]:
        """The run's settings (:attr:`FlightResult.info`); ``loads``: the run's load model."""
        return {
            "case": self.case.name,
            "cycles": int(cycles),
            "steps_per_cycle": self.steps_per_cycle,
            "step_s": self.h,
            "aero": self.aero,
            "gravity_m_s2": float(-self.gravity[2]),
            "fixed_body": self.fixed_body,
            "wall_time_s": wall,
            "quasi_hover": self.loads.quasi_hover,
            **({"added_inertia": True} if self.added_inertia else {}),
            **({"wing_interaction": True} if self.wing_interaction else {}),
            **({"wing_interaction_left_out": self.pair_note} if self.pair_note else {}),
            "initial_impulse": [float(v) for v in impulse],
            **({"plate_resolution": loads.resolution()} if hasattr(loads, "resolution") else {}),
        }

    def result(
        self,
        samples: dict[str, list[object]],
        cycles: int,
        wall: float,
        impulse: FloatArray,
        motion: Motion | None = None,
        loads: LoadModel | None = None,
    ) -> FlightResult:
        """The recorded samples as a :class:`FlightResult` (powers, body-axes torques, attitude);
        ``motion`` and ``loads`` are the wings' motion and the load model of the run (default
        :attr:`motion`, :attr:`loads`)."""
        out = {k: np.array(v) for k, v in samples.items()}
        m = self.motion if motion is None else motion
        t, x, R, V = out["t"], out["x"], out["R"], out["V"]
        tau_w = out["tau"]  # (n, 2, 3)
        rel = [[m.at(side, float(tt)) for tt in t] for side in (0, 1)]
        Rrel = np.stack(
            [np.array([r[0] for r in rel[0]]), np.array([r[0] for r in rel[1]])], 1
        )  # (n, 2, 3, 3)
        wrel = np.stack([np.array([r[1] for r in rel[0]]), np.array([r[1] for r in rel[1]])], 1)
        p_mech = np.einsum("nsi,nsi->ns", tau_w, wrel)
        p_aero = out["paero"]
        tau_b = np.einsum("nsij,nsj->nsi", Rrel, tau_w)
        Rb = R[:, 0]
        so3 = SO3(Rb)
        dev = np.linalg.norm(SO3(np.einsum("ji,njk->nik", self.R0, Rb)).log(), axis=-1)
        com = np.array([self.system.centre_of_mass(xx, RR) for xx, RR in zip(x, R, strict=True)])
        return FlightResult(
            t=t,
            body_position=x[:, 0],
            body_quaternion=so3.as_quaternion(),
            body_rpy=so3.as_rpy(),
            body_velocity=np.einsum("nij,nj->ni", Rb, V[:, 0, :3]),
            body_omega=V[:, 0, 3:],
            system_com=com,
            joint_torque=tau_b,
            power_mech=p_mech,
            power_aero=p_aero,
            power_inertial=p_mech - p_aero,
            attitude_deviation=dev,
            constraint_error=out["gerr"],
            wing_position=x[:, 1:],
            wing_quaternion=np.stack([SO3(R[:, 1]).as_quaternion(), SO3(R[:, 2]).as_quaternion()], 1),
            info=self._info(cycles, wall, impulse, self.loads if loads is None else loads),
            wing_length_m=self.case.morphology.wing_length_m,
        )
