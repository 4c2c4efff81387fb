"""Added inertia in the fly's mass matrix (issue 17 items 1-2): closed forms, the full model's
strips, conservation in an ideal fluid and the swim against the reconstruction equation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import simpson, solve_ivp

from wingbeat.bem.interaction import wing_pair_at_reversal
from wingbeat.bem.loads import added_inertia_loads
from wingbeat.cases import fruitfly_earth, fruitfly_mars
from wingbeat.errors import InputError
from wingbeat.frames import SectionFrame
from wingbeat.liegroup import cross
from wingbeat.multibody.added_inertia import (
    fly_added_mass,
    section_matrices,
    spheroid_coefficients,
    wing_added_mass,
    wing_stations,
)
from wingbeat.multibody.fly import FreeFlight
from wingbeat.multibody.flymodel import FlyConfig, wing_relative_motion
from wingbeat.multibody.wingpair import WingPairCoupling, _plane_pose
from wingbeat.stations import station_motion

CASE = fruitfly_earth()


@pytest.mark.parametrize(
    ("aspect", "index", "value"),
    # H. Lamb, "The inertia-coefficients of an ellipsoid moving in fluid", ARC R&M 623 (1918),
    # table of the prolate spheroid (length/breadth, 3 decimals): k1 end-on, k2 broadside, k' rotation
    [
        (1.50, 0, 0.305),
        (2.00, 0, 0.209),
        (2.99, 0, 0.122),
        (9.97, 0, 0.021),
        (3.99, 1, 0.860),
        (9.02, 1, 0.954),
        (1.50, 2, 0.094),
        (2.51, 2, 0.367),
        (2.99, 2, 0.465),
        (6.97, 2, 0.805),
        (9.02, 2, 0.865),
    ],
)
def test_spheroid_coefficients_against_lamb_table(aspect, index, value):
    assert spheroid_coefficients(aspect)[index] == pytest.approx(value, abs=1.5e-3)
    assert spheroid_coefficients(1.0) == (0.5, 0.5, 0.0)


def test_wing_matrix_against_the_ellipse_closed_forms():
    """Strip integral of the exact thin-ellipse matrices (semi-axes a = c/2, b; pivot d = c/4
    ahead of the centre): normal rho pi a^2, chordwise rho pi b^2, pitch rho pi ((a^2-b^2)^2/8 + a^2 d^2),
    normal-pitch coupling; the BEM sections (300 elements) reproduce them."""
    m = CASE.morphology
    rho, b = CASE.environment.density_kg_m3, m.thickness_m
    sts = wing_stations(CASE)
    M = wing_added_mass(CASE)
    r = np.array([s.radius_m for s in sts])
    w = np.array([s.width_m for s in sts])
    a = 0.5 * np.array([s.chord_m for s in sts])
    d = 0.5 * a  # pivot at 0.25 chord: d = c/4 = a/2 from the centre
    mn, mc = rho * np.pi * a**2, rho * np.pi * b**2
    mt = rho * np.pi * ((a**2 - b**2) ** 2 / 8 + a**2 * d**2)
    expected = {
        (2, 2): np.sum(w * mn),
        (4, 4): np.sum(w * mn * r**2),
        (2, 4): -np.sum(w * mn * r),
        (1, 1): np.sum(w * mc),
        (5, 5): np.sum(w * mc * r**2),
        (3, 3): np.sum(w * mt),
    }
    for (i, j), val in expected.items():
        assert M[i, j] == pytest.approx(val, rel=3e-3), (i, j)
    assert np.all(M[0] == 0) and np.all(M[:, 0] == 0)  # no strip added mass along the span
    assert np.all(np.linalg.eigvalsh(M) > -1e-12 * np.abs(M).max())
    # the estimate rho pi cbar^2 R / 4 and the wing mass (thesis Table 6.1)
    est = rho * np.pi * m.mean_chord_m**2 * m.wing_length_m / 4
    assert est == pytest.approx(1.04e-9, rel=0.01)
    assert 0.4 < M[2, 2] / m.wing_mass_kg < 0.6


def _added_torque(case, spc):
    """Joint torque of the right wing (body axes) due to the added inertia alone: body fixed, no
    aerodynamic load, with minus without M_A in the mass matrix."""
    runs = [
        FreeFlight(
            case,
            aero="off",
            gravity=False,
            fixed_body=True,
            steps_per_cycle=spc,
            added_inertia=ai,
            wing_interaction=False,  # the identity below is that of the strips' own blocks
        ).run(1)
        for ai in (True, False)
    ]
    return runs[0].t, runs[0].joint_torque[:, 0] - runs[1].joint_torque[:, 0]


def test_joint_torque_equals_the_full_models_strip_added_inertia_plus_the_gyroscopic_term():
    """Nothing counted twice, nothing lost: the coupled equations' joint torque equals minus the
    moment about the joint of the full model's BEM strip loads (added_inertia_loads on the
    strip motions, same sections), plus the one term strip theory drops: the stroke rotation of
    the sections' pitch angular impulse, alphadot (sum_k w_k L_k) e_stroke (docs/free_flight.md)."""
    t, tau = _added_torque(CASE, 50)
    ang = CASE.kinematics.evaluate(t)
    assert np.all(ang.gamma == 0)  # the identity below is that of a stroke without deviation
    fr = SectionFrame.from_angles(ang)
    sts = wing_stations(CASE)
    rf = np.zeros((t.size, 2))
    pitch = np.zeros(t.size)
    L = np.zeros(t.size)
    for st, msec in zip(sts, section_matrices(CASE, sts)):
        ai = added_inertia_loads(station_motion(ang, t, st.radius_m), msec)
        rf += st.width_m * st.radius_m * np.stack([ai.fx, ai.fy], -1)
        pitch += st.width_m * ai.moment
        L += st.width_m * ai.impulse[:, 2]
    strip = np.cross(fr.e_span, fr.to_body(rf[:, 0], rf[:, 1])) - pitch[:, None] * fr.e_span
    gyro = ang.alpha_dot[:, None] * L[:, None] * fr.e_stroke
    peak = np.abs(tau).max()
    assert np.abs(tau + strip + gyro).max() < 1e-10 * peak
    assert 0.05 < np.abs(gyro).max() / peak < 0.15  # the strip model's missing term: 9 % of the peak


def _record(ff, cycles):
    s = ff.system
    out = {k: [] for k in ("t", "E", "Pi", "P", "com", "scale")}

    def record(i, t, x, R, V):
        _, lam = s.solve(t, x, R, V)
        CL = s.constraint_loads(t, x, R, V, lam)
        w = np.array([ff.motion.at(k, t)[1] for k in (0, 1)])
        P = s.momenta(t, V)[:, :3]
        out["t"].append(t)
        out["E"].append(s.kinetic_energy(t, V))
        out["Pi"].append(s.impulse(t, x, R, V))
        out["P"].append(np.sum(CL[:2, 3:] * w))
        out["com"].append(s.centre_of_mass(x, R))
        out["scale"].append(np.linalg.norm(P, axis=1).sum())

    x0, R0, V0 = ff.initial_state(np.zeros(6))
    s.simulate(0.0, x0, R0, V0, ff.h, cycles * ff.steps_per_cycle, record=record)
    return {k: np.array(v) for k, v in out.items()}


@pytest.fixture(scope="module")
def ideal_flight():
    """The flapping fly in an ideal fluid: added inertia (each body's own block), no wake, no
    gravity, from rest, 1 cycle (the wing-wing blocks: test_fly_wing_pair.py)."""
    ff = FreeFlight(
        CASE, aero="off", gravity=False, steps_per_cycle=200, added_inertia=True, wing_interaction=False
    )
    return ff, _record(ff, 1)


def test_ideal_fluid_conserves_impulse_and_energy(ideal_flight):
    """Total impulse of bodies plus fluid stays zero; the joint torques' work equals the change of
    kinetic energy of bodies plus fluid (to RK4's accuracy: both errors fall as h^4)."""
    _, r = ideal_flight
    scale = r["scale"].max()
    assert np.abs(r["Pi"][:, :3]).max() < 3e-6 * scale
    assert np.abs(r["Pi"][:, 3:]).max() < 3e-6 * scale * CASE.morphology.wing_length_m
    t, E, P = r["t"], r["E"], r["P"]
    for k in range(20, t.size, 20):
        W = simpson(P[: k + 1], x=t[: k + 1])
        assert abs(W - (E[k] - E[0])) < 1e-5 * E.max()


def _reconstruction_com(ff, cycles):
    """Centre of mass of the fly after ``cycles`` cycles from the reconstruction equation alone:
    zero total impulse (3.31-3.32) fixes the body's twist from the prescribed wing motion at each
    instant (Kanso et al. 2005, J. Nonlinear Sci. 15:255), integrated by DOP853 on the continuous
    kinematics (no DAE, no mass-matrix solve, no stage grid)."""
    bodies = ff.bodies
    M = [b.spatial_inertia() + b.added(0.0)[0] for b in bodies]
    pj = [ff.config.joint(0), ff.config.joint(1)]

    def pose_twists(t, x0, R0, v0, w0):
        ang = ff.kin.evaluate(np.array([t]))
        xs, Rs, Vs = [x0], [R0], [np.concatenate([v0, w0])]
        for side in (0, 1):
            Rr, wr, _ = wing_relative_motion(ang, left=side == 1)
            xs.append(x0 + R0 @ pj[side])
            Rs.append(R0 @ Rr[0])
            Vs.append(np.concatenate([Rr[0].T @ (v0 + np.cross(w0, pj[side])), Rr[0].T @ w0 + wr[0]]))
        return xs, Rs, Vs

    def impulse(t, x0, R0, v0, w0):
        xs, Rs, Vs = pose_twists(t, x0, R0, v0, w0)
        Pi = np.zeros(6)
        for x, R, V, Mi in zip(xs, Rs, Vs, M):
            PL = Mi @ V
            Pi[:3] += R @ PL[:3]
            Pi[3:] += cross(x, R @ PL[:3]) + R @ PL[3:]
        return Pi

    def rhs(t, y):
        x0, q = y[:3], y[3:] / np.linalg.norm(y[3:])
        from wingbeat.liegroup import SO3

        R0 = SO3.from_quaternion(q).matrix
        b = impulse(t, x0, R0, np.zeros(3), np.zeros(3))
        A = np.column_stack([impulse(t, x0, R0, *np.split(e, 2)) - b for e in np.eye(6)])
        V = np.linalg.solve(A, -b)
        w, qv = V[3:], q
        dq = 0.5 * np.array(
            [
                -qv[1] * w[0] - qv[2] * w[1] - qv[3] * w[2],
                qv[0] * w[0] + qv[2] * w[2] - qv[3] * w[1],
                qv[0] * w[1] + qv[3] * w[0] - qv[1] * w[2],
                qv[0] * w[2] + qv[1] * w[1] - qv[2] * w[0],
            ]
        )
        return np.concatenate([R0 @ V[:3], dq])

    T = ff.kin.period_s
    sol = solve_ivp(
        rhs, (0.0, cycles * T), np.array([0, 0, 0, 1.0, 0, 0, 0]), method="DOP853", rtol=1e-10, atol=1e-16
    )
    from wingbeat.liegroup import SO3

    x0, R0 = sol.y[:3, -1], SO3.from_quaternion(sol.y[3:, -1] / np.linalg.norm(sol.y[3:, -1])).matrix
    xs, Rs, _ = pose_twists(cycles * T, x0, R0, np.zeros(3), np.zeros(3))
    mt = sum(b.mass for b in bodies)
    return sum(b.mass * (x + R @ b.com) for b, x, R in zip(bodies, xs, Rs)) / mt


def test_swim_per_cycle_against_the_reconstruction_equation(ideal_flight):
    """Shape changes with configuration-dependent added inertia swim in an ideal fluid (Saffman
    1967): the DAE's net displacement over a cycle equals the kinematic reconstruction's."""
    ff, r = ideal_flight
    swim = r["com"][-1] - r["com"][0]
    ref = _reconstruction_com(ff, 1) - r["com"][0]
    R = CASE.morphology.wing_length_m
    assert np.linalg.norm(swim) > 1e-3 * R  # it does swim (without M_A the centre of mass stays, test_fly.py)
    assert np.linalg.norm(swim - ref) < 1e-4 * np.linalg.norm(ref)


def test_added_inertia_option():
    with pytest.raises(InputError, match="added_inertia"):
        FreeFlight(CASE, aero="full", added_inertia=True)
    ff = FreeFlight(CASE, aero="quasi-steady", steps_per_cycle=16, added_inertia=True, wing_interaction=False)
    assert ff.system.coupling is None
    fam = fly_added_mass(CASE)
    np.testing.assert_array_equal(ff.bodies[1].added_mass, fam.right_wing)
    # the left wing's is the mirror image; its kinetic energy for mirrored twists is the right's
    V = np.arange(1.0, 7.0)
    Vm = np.diag([1.0, -1, 1, -1, 1, -1]) @ V
    assert Vm @ fam.left_wing @ Vm == pytest.approx(V @ fam.right_wing @ V, rel=1e-14)
    assert ff.bodies[0].added_mass[1, 1] == pytest.approx(
        0.8126 * CASE.environment.density_kg_m3 * 4 / 3 * np.pi * 1.25e-3 * 0.4e-3**2, rel=1e-3
    )


# the wing-wing added mass (issue 17 item 3, wingbeat.multibody.wingpair) ------------------------


@pytest.fixture(scope="module")
def pair():
    """A coarse table (64 samples, 32 elements per section: 3 s) of the Earth fly's wing pair."""
    return WingPairCoupling(CASE, samples=64, elements=32)


def test_pair_at_the_reversal_is_the_multibody_bem_of_the_facing_sections(pair):
    """At the stroke reversal the strip pair in the body's plane is the configuration of
    bem.interaction.wing_pair_at_reversal (spans parallel, chords vertical, pivots 2 p_y apart),
    built independently: the interaction equals that BEM's matrix minus each section alone."""
    T = CASE.kinematics.period_s
    ang = CASE.kinematics.evaluate(np.array([0.25 * T]))
    assert abs(abs(ang.alpha[0]) - np.pi / 2) < 1e-12 and abs(ang.beta[0] - np.pi / 2) < 1e-12
    poses = [(wing_relative_motion(ang, left=side)[0][0], FlyConfig().joint(side)) for side in (0, 1)]
    case = CASE.with_updates(full_model={"bem_elements": 32})
    ratios = []
    for st in pair.strips:
        s = np.concatenate([_plane_pose(poses[0], st.r, False)[0], _plane_pose(poses[1], st.r, True)[0]])
        ref = wing_pair_at_reversal(case, st.r, 0.0, FlyConfig().joint_offset_m[1])
        expected = ref.matrix - np.block([[ref.alone[0], np.zeros((3, 3))], [np.zeros((3, 3)), ref.alone[1]]])
        scale = np.abs(expected).max()
        assert np.abs(st.interaction(s) - expected).max() < 1e-9 * scale
        ratios.append(abs(ref.matrix[0, 3]) / ref.alone[0][0, 0])  # normal-normal (plane x: chords vertical)
    assert max(ratios) > 0.15 and min(ratios) > 0.01  # the facing sections couple (docs/free_flight.md)


def test_pair_table_rate_agrees_with_its_pose_derivatives_between_samples(pair):
    """dM_int/dt of the interpolated table against the pose derivatives (central differences of
    the wings' poses, no time involved) along the wings' relative motion, half-way between samples."""
    T = pair.period_s
    t = (np.arange(64) + 0.5) * T / 64
    ang = CASE.kinematics.evaluate(t)
    xi = np.zeros((t.size, 12))
    xi[:, 3:6] = wing_relative_motion(ang, left=False)[1]
    xi[:, 9:12] = wing_relative_motion(ang, left=True)[1]
    rate = np.stack([pair.rate(float(x)) for x in t])
    pred = np.stack([np.einsum("d,dab->ab", xi[n], pair.pose_derivatives(float(x))) for n, x in enumerate(t)])
    assert np.abs(rate - pred).max() < 2e-2 * np.abs(rate).max()
    own = wing_added_mass(CASE)
    M = np.stack([pair.matrix(float(x)) for x in t])
    assert np.abs(M[:, 2, 8]).max() > 0.1 * own[2, 2]  # normal-normal coupling near the reversals
    assert np.abs(M[np.abs(np.cos(2 * np.pi * t / T)) > 0.9, 2, 8]).max() < 1e-2 * own[2, 2]  # mid-stroke


def test_wings_that_overlap_are_refused():
    with pytest.raises(InputError, match="overlap"):
        WingPairCoupling(CASE, FlyConfig(joint_offset_m=(0.0, 0.0, 0.1e-3)), samples=8, elements=16)


def test_ideal_fluid_with_the_wing_pair_conserves_impulse_and_energy(pair, monkeypatch):
    """With the wing-wing blocks (configuration-dependent, with their rate and configuration
    loads) the total impulse of bodies plus fluid stays zero and the joint torques' work equals
    the change of kinetic energy, to the same tolerances as with the own blocks alone."""
    monkeypatch.setattr("wingbeat.multibody.fly.flight_pair", lambda case, config, wanted: (pair, None))
    ff = FreeFlight(CASE, aero="off", gravity=False, steps_per_cycle=200, added_inertia=True)
    assert ff.system.coupling is pair
    r = _record(ff, 1)
    scale = r["scale"].max()
    assert np.abs(r["Pi"][:, :3]).max() < 3e-6 * scale
    assert np.abs(r["Pi"][:, 3:]).max() < 3e-6 * scale * CASE.morphology.wing_length_m
    t, E, P = r["t"], r["E"], r["P"]
    for k in range(20, t.size, 20):
        assert abs(simpson(P[: k + 1], x=t[: k + 1]) - (E[k] - E[0])) < 1e-5 * E.max()


def test_the_mars_wings_pass_through_each_other_so_the_pair_is_left_out_and_said_so():
    """fruitfly-mars puts 3.9 mm chords on joints 0.3 mm off the midplane: its wings pitch through
    each other at the reversals (docs/free_flight.md), so the pair's added mass is not defined."""
    mars = fruitfly_mars()
    ff = FreeFlight(mars, aero="off", gravity=False, steps_per_cycle=16, added_inertia=True)
    assert ff.system.coupling is None and "overlap" in ff.pair_note
    assert ff.run(1, trim=False).info["wing_interaction_left_out"] == ff.pair_note
    with pytest.raises(InputError, match="overlap"):
        FreeFlight(mars, aero="off", steps_per_cycle=16, added_inertia=True, wing_interaction=True)
