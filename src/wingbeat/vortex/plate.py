"""The 2D lumped-vortex plate with leading- and trailing-edge shedding (thesis chapter 5).

:class:`VortexPlate` holds the discretisation and model options (every thesis constant is
a parameter with the thesis value as default); :meth:`VortexPlate.run` takes a
:class:`~wingbeat.motion.PlanarMotion` and returns a :class:`SectionResult` of arrays.
One step follows thesis Fig. 5.1 / docs/model.md section 6:

1. geometry and kinematics at ``t_i``;
2. wake evolution (5.6-5.8): every free vortex moves with the velocity induced by all
   bound and free vortices at the end of step ``i-1`` (explicit Euler, or second-order
   Adams-Bashforth); circulations never change;
3. leading-edge vortex at ``p_LE(i) + 0.3 (p_LE(i-1) - p_LE(i))`` (5.9) with the thesis
   rule (5.10) or the leading-edge-suction criterion;
4. trailing-edge vortex at ``p_TE(i) + 0.3 (p_TE(i-1) - p_TE(i))`` (5.13), solved with the
   ``N_v`` bound circulations from no-penetration at the collocation points (5.14) and
   Kelvin's theorem (5.17), the ``(N_v + 1)`` system (5.18-5.20);
5. loads: Kutta-Joukowski per element (5.21-5.25), the unsteady-Bernoulli pressure jump,
   and the total force and moment from the vortex impulse of all bound and free vortices
   (Wu 1981).
"""

from __future__ import annotations

import math
import time
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from wingbeat.atmosphere import EARTH
from wingbeat.errors import InputError
from wingbeat.motion import PlanarMotion
from wingbeat.vortex import kernels, stepper
from wingbeat.vortex.loads import element_moment, flat_plate_added_mass
from wingbeat.vortex.plate_checks import (
    Snapshots,
    check_bounded,
    check_numerics,
    check_positive,
    check_rules,
    check_section,
    reference_speed,
    setting_choice,
    snapshot_steps,
)
from wingbeat.vortex.result import SectionResult
from wingbeat.vortex.settings import LAMB_OSEEN_ALPHA, CoreModel, KernelSettings
from wingbeat.vortex.spec import VortexSpec
from wingbeat.vortex.wake import allocate_wake, future_boxes

#: the defaults of every setting come from the one spec, the fluid's from the Earth atmosphere
_D = VortexSpec()

LOADS = ("kutta-joukowski", "unsteady-bernoulli", "impulse")


class VortexPlate:
    """Lumped-vortex thin plate with LE and TE vortex shedding (thesis chapter 5).

    Parameters
    ----------
    chord : float
        Chord c (m).
    pivot : float
        Pivot position x0 as a chord fraction from the leading edge (thesis 0.25).
    n_elements : int
        Number N_v of lumped-vortex elements (thesis 10); bound vortex at 1/4 and
        collocation point at 3/4 of each element (5.2).
    core_radius : float or None
        Core radius (m): the blob's radius at birth (None: 0.005 chord), or r_c of the
        thesis and Rankine cores (None: the thesis' 1e-5 m, 5.4).
    core_model : {"blob", "thesis", "rankine"}
        "blob" (default): algebraic vortex blob (Krasny 1986) with source and target cores
        added in quadrature, growing by viscous diffusion (Lamb-Oseen); the bound vortices
        are point vortices. "thesis": inside the core the speed is held at its core-edge
        value (5.4); "rankine": solid-body rotation inside the core.
    viscosity : float
        Dynamic viscosity mu (Pa s) of the fluid, which grows the blob cores
        (``delta^2 = r_0^2 + 4 * 1.25643 * mu / rho * age``); 0 keeps them at their birth size.
    newborn_core : {"step-average", "half-step", "initial"}
        Blob with viscous growth: the core of a vortex in the step that sheds it (see
        :class:`~wingbeat.vortex.settings.NewbornCore`). "step-average" (default): the
        vorticity shed over the step has ages spread over the step, so its velocity at the
        collocation points is the blob kernel averaged over those ages, and its core from then
        on that of half a step's age; "half-step": that core throughout; "initial": born with
        ``r_0`` (before issue 9's time-step study; first order in the step at low Reynolds number).
    density : float
        Fluid density rho (kg/m^3); 1.184 (air, thesis Table 6.1).
    lev : {"lesp", "thesis", "none"}
        LEV rule. "lesp" (default): Ramesh et al. (2014) leading-edge suction criterion:
        when ``|A0| > lesp_critical`` (A0 the thin-airfoil leading-edge coefficient with
        ``lesp_reference_speed``) shed the LEV whose strength brings ``|A0|`` back to
        ``lesp_critical``; critical value 0 is the Kutta condition at a sharp edge.
        "thesis" (5.10) as a rate: while the incidence is at or above ``lev_threshold``,
        shed ``Gamma_LEV = lev_fraction * Gamma_{lev_element}(i-1) * dt / lev_release_time``
        (``lev_release_time`` 0: once per step, the thesis read literally). "none": no LEV.
    lev_threshold : float
        alpha_L (rad), thesis pi/8 as read from the OCR.
    lev_fraction : float
        Fraction of the element circulation released (thesis 1).
    lev_element : int
        Which bound vortex feeds the LEV (0 = nearest the leading edge).
    lev_release_time : float
        Thesis rule: time (s) over which the element's circulation is released; 0 = one step.
    aoa : {"geometric", "effective", "leading-edge"}
        Incidence for the threshold: angle between the chord line and the velocity of
        the pivot relative to still air ("geometric", default), relative to the air moved
        by the free vortices at the pivot ("effective"), or of the leading edge
        ("leading-edge"); folded to [0, pi/2].
    lesp_critical : float
        Critical LESP (dimensionless); default 0, a sharp leading edge. Ramesh et al. use
        0.11-0.21 for rounded aerofoils and flat plates at their Reynolds numbers.
    lesp_reference_speed : float or None
        Reference speed U_ref (m/s) of the LESP; None uses the RMS pivot speed of the
        motion (for a constant-speed run, the freestream speed as in Ramesh et al.).
    lesp_estimator : {"discrete", "thin-airfoil"}
        How A0 is measured. "discrete" (default): from the leading-edge bound vortex,
        ``A0 U_ref = kappa Gamma_1`` with ``kappa`` such that it is exact for the steady
        plate; consistent with the lumped discretisation, so the control is stable.
        "thin-airfoil": ``A0 U = -(1/pi) int_0^pi w_ext dphi`` of the external downwash
        (closed form per vortex), as in LDVM; it does not see the lumped discretisation
        and can be erratic when new LEVs sit closer to the plate than an element.
    placement_rule : {"previous-vortex", "edge-travel"}
        New vortices a fraction ``placement`` of the way from the edge to the vortex shed
        from it at the last step (Ramesh et al. 2014; edge travel for the first of an
        episode, or when that vortex is further than one element), or of the edge's travel
        over the last step (thesis 5.9, 5.13).
    placement : float
        The placement fraction (default 1/3; thesis 0.3 of the edge travel).
    wake_scheme : {"ab2", "euler"}
        Wake update: second-order Adams-Bashforth (default) or explicit Euler (5.7, thesis).
    load : {"kutta-joukowski", "unsteady-bernoulli", "impulse"}
        Load returned by :attr:`SectionResult.force`; all three are always computed.
        "impulse": total force and moment from the vortex impulse of all bound and free
        vortices (Wu 1981), robust when shed vortices sit closer to the plate than an
        element (see docs/vortex.md).
    merge_tolerance, merge_distance_chords : float
        Far-wake amalgamation (blob core only; tolerance 0 turns it off): see
        :func:`wingbeat.vortex.wake.merge_far_wake`.
    parallel_from : int
        Number of free vortices from which the O(n^2) wake step runs on all Numba threads
        (``numba.prange``); below it the step is serial. Default 2000: on a loaded machine
        threads cost more than they save for small wakes.
    """

    def __init__(
        self,
        chord: float,
        pivot: float = 0.25,
        n_elements: int = _D.vortex_elements,
        *,
        core_radius: float | None = None,
        core_model: str = _D.core_model,
        viscosity: float = EARTH.viscosity_pa_s,
        density: float = EARTH.density_kg_m3,
        lev: str = _D.lev,
        lev_threshold: float = math.radians(_D.lev_threshold_deg),
        lev_fraction: float = _D.lev_fraction,
        lev_element: int = 0,
        lev_release_time: float = 0.0,
        aoa: str = _D.aoa,
        lesp_critical: float = _D.lesp_critical,
        lesp_reference_speed: float | None = None,
        lesp_estimator: str = _D.lesp_estimator,
        placement_rule: str = _D.placement_rule,
        newborn_core: str = _D.newborn_core,
        placement: float = _D.placement,
        wake_scheme: str = _D.wake_scheme,
        load: str = _D.load,
        merge_tolerance: float = _D.merge_tolerance,
        merge_distance_chords: float = _D.merge_distance_chords,
        parallel_from: int = kernels.PARALLEL_MIN,
    ):
        if core_radius is None:
            core_radius = _D.blob_core_chords * chord if core_model == "blob" else _D.core_radius_m
        check_section(chord, pivot, n_elements, core_radius, core_model, viscosity, density)
        check_positive("lev_release_time", lev_release_time, allow_zero=True)
        self._enums = {
            name: setting_choice(name, value)
            for name, value in (
                ("core_model", core_model),
                ("lev", lev),
                ("aoa", aoa),
                ("wake_scheme", wake_scheme),
                ("lesp_estimator", lesp_estimator),
                ("placement_rule", placement_rule),
                ("newborn_core", newborn_core),
            )
        }
        if load not in LOADS:
            raise InputError("load", f"is {load!r}; must be one of {', '.join(LOADS)}")
        check_rules(n_elements, lev_threshold, lev_fraction, lev_element, lesp_critical, placement)
        check_numerics(parallel_from, lesp_reference_speed, merge_tolerance, merge_distance_chords)
        self.chord, self.pivot, self.n_elements = float(chord), float(pivot), int(n_elements)
        self.core_radius, self.core_model = float(core_radius), core_model
        self.viscosity, self.density = float(viscosity), float(density)
        self.lev, self.lev_threshold, self.lev_fraction = lev, float(lev_threshold), float(lev_fraction)
        self.lev_element, self.lev_release_time = int(lev_element), float(lev_release_time)
        self.aoa, self.lesp_critical = aoa, float(lesp_critical)
        self.lesp_reference_speed = lesp_reference_speed
        self.lesp_estimator, self.placement_rule = lesp_estimator, placement_rule
        self.placement, self.newborn_core = float(placement), newborn_core
        self.wake_scheme, self.load, self.parallel_from = wake_scheme, load, int(parallel_from)
        self.merge_tolerance = float(merge_tolerance)
        self.merge_distance_chords = float(merge_distance_chords)
        self._factorise()

    def _factorise(self) -> None:
        """The plate's constant influence block, inverted once, and the LESP estimator's scale."""
        # the plate of the blob model is made of point vortices; the thesis and Rankine cores
        # apply to every vortex, bound ones included (as the thesis writes 5.4)
        blob = self._enums["core_model"] == CoreModel.BLOB
        self._bound_core2 = 0.0 if blob else self.core_radius**2
        # the bound-on-collocation block of (5.18) is constant in the plate frame
        a = kernels.bound_influence(
            self.chord, self.n_elements, self._bound_core2, int(self._enums["core_model"])
        )
        self._binv = np.ascontiguousarray(np.linalg.inv(a))
        # steady plate: Gamma = B^-1 (-U sin a) 1 and A0 U = -U sin a, so A0 U = kappa Gamma_1
        self._lesp_kappa = 1.0 / float(self._binv[0].sum())

    @classmethod
    def from_spec(
        cls,
        spec: VortexSpec,
        chord: float,
        pivot: float,
        density: float,
        viscosity: float,
        period: float | None = None,
        **overrides: Any,
    ) -> VortexPlate:
        """The plate of a section of chord ``chord`` (m) with the settings of ``spec``.

        ``viscosity`` is the fluid's dynamic viscosity (Pa s), used by the blob's viscous core
        growth when ``spec.viscous_core``; ``period`` (s) sets the thesis rule's release time
        ``spec.lev_release_period_fraction * period`` (required for ``lev = "thesis"``).
        ``overrides`` are passed on as constructor keywords (e.g. ``parallel_from``).
        """
        if spec.lev == "thesis" and not (period and period > 0):
            raise InputError(
                "period", "the thesis LEV rule needs the flapping period to set its release time"
            )
        kw: dict[str, Any] = dict(
            n_elements=spec.vortex_elements,
            core_model=spec.core_model,
            density=density,
            core_radius=spec.blob_core_chords * chord if spec.core_model == "blob" else spec.core_radius_m,
            viscosity=viscosity if spec.viscous_core else 0.0,
            lev=spec.lev,
            lev_threshold=math.radians(spec.lev_threshold_deg),
            lev_fraction=spec.lev_fraction,
            lev_release_time=spec.lev_release_period_fraction * (period or 0.0)
            if spec.lev == "thesis"
            else 0.0,
            aoa=spec.aoa,
            lesp_critical=spec.lesp_critical,
            lesp_estimator=spec.lesp_estimator,
            placement_rule=spec.placement_rule,
            newborn_core=spec.newborn_core,
            placement=spec.placement,
            wake_scheme=spec.wake_scheme,
            load=spec.load,
            merge_tolerance=spec.merge_tolerance,
            merge_distance_chords=spec.merge_distance_chords,
        )
        kw.update(overrides)
        return cls(chord, pivot, **kw)

    def settings(self, u_ref: float) -> KernelSettings:
        """The kernel's view of this plate, with the LESP reference speed ``u_ref`` (m/s)."""
        e = self._enums
        blob = e["core_model"] == CoreModel.BLOB
        return KernelSettings(
            chord=self.chord,
            pivot=self.pivot,
            n_elements=self.n_elements,
            density=self.density,
            lev_rule=int(e["lev"]),
            lev_threshold=self.lev_threshold,
            lev_fraction=self.lev_fraction,
            lev_element=self.lev_element,
            lev_release_time=self.lev_release_time,
            aoa_mode=int(e["aoa"]),
            lesp_critical=self.lesp_critical,
            lesp_reference_speed=float(u_ref),
            lesp_kappa=self._lesp_kappa,
            lesp_estimator=int(e["lesp_estimator"]),
            placement_rule=int(e["placement_rule"]),
            placement=self.placement,
            core_model=int(e["core_model"]),
            core_radius=self.core_radius,
            core_growth=4.0 * LAMB_OSEEN_ALPHA * self.viscosity / self.density if blob else 0.0,
            wake_scheme=int(e["wake_scheme"]),
            parallel_min=self.parallel_from if kernels.threads_usable() else 2**62,
            merge_tolerance=self.merge_tolerance,
            merge_distance_chords=self.merge_distance_chords,
            newborn_core=int(e["newborn_core"]),
        )

    def __repr__(self) -> str:
        return (
            f"VortexPlate(chord={self.chord}, pivot={self.pivot}, n_elements={self.n_elements}, "
            f"lev={self.lev!r}, load={self.load!r}, wake_scheme={self.wake_scheme!r})"
        )

    def run(self, motion: PlanarMotion, snapshots: Snapshots = None) -> SectionResult:
        """Simulate the plate under a prescribed motion, starting from rest at ``motion.t[0]``.

        Parameters
        ----------
        motion : PlanarMotion
            Pivot position and chord angle with derivatives; every sample is a time step.
        snapshots : None, "all", int or sequence of int
            Steps at which to keep wake positions: None keeps only the final wake, "all"
            every step, an int ``k`` every k-th step (and the last), a sequence those steps.

        Returns
        -------
        SectionResult
        """
        job = self.prepare(motion, snapshots)
        t0 = time.perf_counter()
        nw = stepper.run_plate(*job.kernel_args)
        return self.finish(job, nw, time.perf_counter() - t0)

    def prepare(self, motion: PlanarMotion, snapshots: Snapshots = None) -> PlateJob:
        """The kernel's inputs and preallocated outputs of :meth:`run` (for batched runs,
        :func:`wingbeat.vortex.batch.run_plates`)."""
        if not isinstance(motion, PlanarMotion):
            raise InputError("motion", "must be a wingbeat.motion.PlanarMotion")
        n = motion.n_steps
        steps = snapshot_steps(snapshots, n)
        snap_index = np.full(n, -1, dtype=np.int64)
        snap_index[steps] = np.arange(steps.size)
        cap = 2 * n
        u_ref = self.lesp_reference_speed
        if u_ref is None:
            u_ref = reference_speed(motion, self.chord)
        out = stepper.allocate_outputs(n, self.n_elements, steps.size, cap)
        wake = allocate_wake(cap)
        # contiguous float64 arrays: one kernel signature
        kin = stepper.Kinematics(
            *(np.ascontiguousarray(getattr(motion, k), dtype=np.float64) for k in stepper.Kinematics._fields)
        )
        boxes = np.empty((n, 4))
        future_boxes(kin.x, kin.y, self.chord * max(self.pivot, 1.0 - self.pivot), boxes)
        args = (kin, self.settings(u_ref), self._binv, float(self._bound_core2), snap_index, out, wake)
        return PlateJob(motion, steps, float(u_ref), (*args, boxes, stepper.allocate_carry(self.n_elements)))

    def finish(self, job: PlateJob, nw: int, wall: float) -> SectionResult:
        """The :class:`SectionResult` of a prepared run whose kernel returned the wake size ``nw``."""
        motion, steps = job.motion, job.steps
        out, wake = job.kernel_args[5], job.kernel_args[6]
        check_bounded(motion, out.gamma_bound, out.force_impulse, self.chord)
        f_kj, f_ub, f_imp, m_imp = out.force_kj, out.force_ub, out.force_impulse, out.moment_impulse
        force_kj = f_kj.sum(axis=1)
        force_ub = f_ub.sum(axis=1)
        f_nc, m_nc = flat_plate_added_mass(motion, self.chord, self.pivot, self.density)
        m_kj = element_moment(f_kj, motion.theta, self.chord, self.pivot)
        m_ub = element_moment(f_ub, motion.theta, self.chord, self.pivot)
        return SectionResult(
            t=motion.t,
            x=motion.x,
            y=motion.y,
            theta=motion.theta,
            x_dot=motion.x_dot,
            gamma_bound=out.gamma_bound,
            gamma_tev=out.gamma_tev,
            gamma_lev=out.gamma_lev,
            n_wake=out.n_wake,
            wake_x=wake.x[:nw].copy(),
            wake_y=wake.y[:nw].copy(),
            wake_gamma=wake.gamma[:nw].copy(),
            wake_origin=wake.origin[:nw].copy(),
            wake_birth=wake.birth[:nw].copy(),
            wake_core=np.sqrt(wake.core2[:nw]),
            snapshot_steps=steps,
            snapshot_x=out.snapshot_x,
            snapshot_y=out.snapshot_y,
            snapshot_gamma=out.snapshot_gamma,
            snapshot_origin=out.snapshot_origin,
            aoa=out.aoa,
            lesp=out.lesp,
            total_circulation=out.total_circulation,
            circulation_scale=out.circulation_scale,
            element_force_kj=f_kj,
            element_force_ub=f_ub,
            force_kj=force_kj,
            force_ub=force_ub,
            force_ub_noncirculatory=f_nc,
            force_ub_circulatory=force_ub - f_nc,
            moment_kj=m_kj,
            moment_ub=m_ub,
            moment_ub_noncirculatory=m_nc,
            moment_ub_circulatory=m_ub - m_nc,
            force_impulse=f_imp,
            force_impulse_circulatory=f_imp - f_nc,
            moment_impulse=m_imp,
            moment_impulse_circulatory=m_imp - m_nc,
            load=self.load,
            chord=self.chord,
            pivot=self.pivot,
            wall_time_s=wall,
            extra={"lesp_reference_speed": job.u_ref},
        )


class PlateJob(NamedTuple):
    """A prepared plate run: the motion, the snapshot steps, U_ref and the kernel's arguments
    ``(kinematics, settings, B^-1, bound core^2, snapshot slots, outputs, wake, boxes, carry)``."""

    motion: PlanarMotion
    steps: NDArray[np.int64]
    u_ref: float
    kernel_args: tuple[Any, ...]
