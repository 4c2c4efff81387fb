"""Flight control with the coupled quasi-steady loads: zero inputs reproduce the uncontrolled
flight bit for bit; the linearised wingbeat map predicts the nonlinear flight; the LQR closed
loop is stable (eigenvalues inside the unit circle) and holds the nonlinear fly in hover; a
user-supplied PI law runs through the same API; the CLI writes the control record."""

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from wingbeat.cases import load_case
from wingbeat.cli import app
from wingbeat.errors import InputError
from wingbeat.multibody.closedloop import ClosedLoopFlight, parse_kick
from wingbeat.multibody.controllers import (
    LQRController,
    LQRWeighting,
    PIController,
    PIGains,
    closed_loop_eigenvalues,
    design_lqr,
    pi_matrix,
)
from wingbeat.multibody.controlmetrics import attitude_error, recovery
from wingbeat.multibody.fly import FreeFlight
from wingbeat.multibody.linearise import (
    LATERAL,
    LONGITUDINAL,
    StroboscopicMap,
    from_vector,
    linearise,
    to_vector,
    trim_hover,
)
from wingbeat.multibody.pidesign import design_pi

CASE = load_case("fruitfly-earth")
SPC = 32
R_WING = CASE.morphology.wing_length_m
T = CASE.kinematics.period_s


@pytest.fixture(scope="module")
def lin():
    smap = StroboscopicMap(CASE, steps_per_cycle=SPC, latency_s=T)  # one wingbeat of latency
    trim = trim_hover(smap)
    return smap, linearise(smap, trim, 1e-4)


def test_zero_controller_reproduces_the_uncontrolled_flight_bit_for_bit():
    a = FreeFlight(CASE, aero="quasi-steady-coupled", steps_per_cycle=SPC).run(3)
    b = ClosedLoopFlight(CASE, controller=lambda s: np.zeros(4), steps_per_cycle=SPC).run(3)
    for k in (
        "t",
        "body_position",
        "body_quaternion",
        "body_omega",
        "joint_torque",
        "power_mech",
        "power_aero",
    ):
        assert np.array_equal(getattr(a, k), getattr(b, k)), k
    assert b.control is not None and np.array_equal(b.control.commanded, np.zeros((3, 4)))


def test_trim_and_linearisation(lin):
    smap, L = lin
    assert L.trim.residual < 1e-9
    # mirror symmetry: longitudinal and lateral decouple (independent of the FD)
    lon, lat = list(LONGITUDINAL), list(LATERAL)
    scale = np.abs(L.A).max()
    assert np.abs(L.A[np.ix_(lon, lat)]).max() < 1e-6 * scale
    assert np.abs(L.A[np.ix_(lat, lon)]).max() < 1e-6 * scale
    # the linear map predicts the nonlinear flight of a small perturbation over 4 wingbeats
    ref = L.trim.body
    dz = np.zeros(12)
    dz[4], dz[3], dz[6] = 1e-3, 1e-3, 1e-3 * R_WING / T
    from wingbeat.multibody.linearise import from_vector

    z0 = to_vector(ref, ref)
    body = from_vector(z0 + dz, ref)
    u = L.trim.inputs
    _ztrim, _zpert = z0.copy(), z0 + dz
    btrim = ref
    for _ in range(4):
        body, btrim = smap(body, u), smap(btrim, u)
        body = from_vector(to_vector(body, ref), ref)
        btrim = from_vector(to_vector(btrim, ref), ref)
    d_nl = to_vector(body, ref) - to_vector(btrim, ref)
    d_lin = np.linalg.matrix_power(L.A, 4) @ dz
    assert np.abs(d_nl - d_lin).max() < 2e-3 * np.abs(d_lin).max()
    modes = L.modes()
    # an unstable longitudinal oscillation (period of tens of wingbeats) and a lateral divergence,
    # as the free flights of docs/free_flight.md show (pitch oscillation growing over ~50 cycles,
    # roll e-folding in about 5 cycles)
    osc = [m for m in modes if m.kind == "longitudinal" and m.period_s and m.doubling_time_s]
    assert osc and 20 < osc[0].period_s / T < 100
    div = [m for m in modes if m.kind == "lateral" and m.doubling_time_s and m.period_s is None]
    assert div and 2 < div[0].doubling_time_s / T / np.log(2) < 10


def test_lqr_closed_loop_is_stable_and_holds_hover(lin):
    _, L = lin
    K = design_lqr(L, R_WING)
    assert np.abs(closed_loop_eigenvalues(L, K)).max() < 1.0
    r = ClosedLoopFlight(CASE, LQRController(K, L), latency_s=T, steps_per_cycle=SPC).run(
        100, start=L.trim.start()
    )  # issue 16: hover held for 100 wingbeats within 0.1 wing lengths and 2 deg
    assert np.abs(r.body_position - r.body_position[0]).max() < 0.1 * R_WING
    assert np.degrees(r.attitude_deviation.max()) < 2.0
    ds = r.dataset()
    assert "u_amplitude_rad" in ds and "controller_du_amplitude_0_rad" in ds


def test_user_pi_law_through_the_api_damps_a_pitch_kick(lin):
    _, L = lin
    g = PIGains(pitch_kp_s=2e-3, pitch_ki=0.1, roll_kp_s=1e-3, roll_ki=0.1, yaw_kp_s=1e-3, yaw_ki=0.1)
    kick = parse_kick("pitch:5deg@cycle1")
    free = ClosedLoopFlight(CASE, None, kicks=[kick], steps_per_cycle=SPC).run(8, start=L.trim.start())
    pi = ClosedLoopFlight(CASE, PIController(g, L), latency_s=T, kicks=[kick], steps_per_cycle=SPC).run(
        8, start=L.trim.start()
    )
    pitch_free = np.degrees(free.body_rpy[::SPC, 1])
    pitch_pi = np.degrees(pi.body_rpy[::SPC, 1])
    assert abs(pitch_free[-1] - pitch_free[0]) > 3.0  # uncontrolled: the kick stays (slow mode)
    assert abs(pitch_pi[-1] - pitch_pi[0]) < 0.5 * abs(pitch_free[-1] - pitch_free[0])
    assert pi.control.memory["pitch_error"][1] == pytest.approx(np.radians(5), rel=0.05)


def test_cli_fly_control_and_refusals(tmp_path):
    res = CliRunner().invoke(
        app,
        [
            "fly",
            "fruitfly-earth",
            "--cycles",
            "2",
            "--steps-per-cycle",
            "24",
            "--aero",
            "quasi-steady-coupled",
            "--perturb",
            "roll:5deg@cycle1",
            "--no-plots",
            "--out",
            str(tmp_path / "a"),
        ],
    )
    assert res.exit_code == 0, res.output
    ds = xr.open_dataset(tmp_path / "a" / "trajectory.nc")
    assert "u_stroke_offset_rad" in ds and abs(ds["roll_deg"].values[24] - 5) < 0.5
    bad = CliRunner().invoke(
        app,
        ["fly", "fruitfly-earth", "--aero", "quasi-steady", "--control", "pi", "--out", str(tmp_path / "b")],
    )
    assert bad.exit_code == 2 and "quasi-steady-coupled" in bad.output
    bad = CliRunner().invoke(
        app,
        [
            "fly",
            "fruitfly-earth",
            "--aero",
            "quasi-steady-coupled",
            "--perturb",
            "pitch:4@c",
            "--out",
            str(tmp_path / "c"),
        ],
    )
    assert bad.exit_code == 2 and "perturb" in bad.output


def test_pi_design_papers_law_fails_laterally_sideslip_term_stabilises(lin):
    _, L = lin
    D = design_pi(L)
    # root-locus search of the attitude-only PI law (the papers' form): pitch + height stabilise the
    # longitudinal loop, roll + yaw cannot stabilise the lateral loop; sideslip feedback does
    assert D.attitude_only_radius["longitudinal"] < 1 and not D.velocity_added["longitudinal"]
    assert D.attitude_only_radius["lateral"] > 1 and D.velocity_added["lateral"]
    assert D.gains.pitch_kv_s_per_m == 0 and D.gains.roll_kv_s_per_m != 0
    assert np.abs(closed_loop_eigenvalues(L, pi_matrix(D.gains, L), drop=(0, 1))).max() < 1.0
    # nonlinear: a 10 deg roll kick is recovered (band 1 deg, kept for >= 3 wingbeats to the end);
    # the error falls to 1.5 deg by wingbeat 7, then the slow mode (radius about 0.91) brings it
    # into the band at about 17 wingbeats (numpy 2.4 / scipy: the designed gains move a little
    # with the library versions, and 18 wingbeats proved too short a run for this margin)
    kick = parse_kick("roll:10deg@cycle1")
    r = ClosedLoopFlight(CASE, PIController(D.gains, L), latency_s=T, kicks=[kick], steps_per_cycle=SPC).run(
        26, start=L.trim.start()
    )
    rec = recovery(r, kick)
    assert rec.recovery_s is not None and rec.recovery_s < 20 * T
    assert T <= rec.onset_s < 1.5 * T  # in the blend that starts after the latency we set
    err = np.abs(np.unwrap(r.body_rpy[:, 0]) - r.body_rpy[0, 0])
    i = int(np.searchsorted(r.t, T + rec.recovery_s - 1e-9 * T))
    assert err[i:].max() <= rec.band_rad < err[i - 1]  # the definition of the recovery time
    assert np.degrees(attitude_error(r, L.trim.body.attitude)[:SPC]).max() < 2.0  # before the kick


def test_cli_pi_gains_and_latency_refusals(tmp_path):
    base = ["fly", "fruitfly-earth", "--aero", "quasi-steady-coupled", "--out", str(tmp_path / "o")]
    for extra, word in (
        (["--control", "pi", "--pi-gains", "pitch=1e-3"], "--pi-gains"),
        (["--control", "pi", "--pi-gains", "twist=1,2"], "channel"),
        (["--control", "pi", "--pi-gains", "yaw=1,2,3"], "yaw"),
        (["--control", "pi", "--pi-gains", "roll=1,x"], "number"),
        (["--control", "pi", "--pi-gains", "roll=-1,2"], "roll_kp_s"),
        (["--control", "lqr", "--pi-gains", "roll=1,2"], "--control pi"),
        (["--control", "lqr", "--latency-ms", "-5"], "--latency-ms"),
        (["--control", "pi", "--lqr-integral", "5"], "--control lqr"),
        (["--control", "lqr", "--lqr-integral", "0"], "(0, 1e5]"),
        (["--tethered", "1"], "--control pi or lqr"),
        (["--control", "lqr", "--cycles", "3", "--tethered", "3"], "[0, 2]"),
        (["--control", "lqr", "--tethered", "2", "--perturb", "pitch:5deg@cycle1"], "release"),
    ):
        res = CliRunner().invoke(app, base + extra)
        assert res.exit_code == 2 and word in res.output and "Traceback" not in res.output, (
            extra,
            res.output,
        )


def test_attitude_first_lqr_recovers_the_40_deg_pitch_kick_that_the_hover_weighting_does_not(lin):
    # Whitehead et al. 2015 (J. Exp. Biol. 218): flies correct 40 deg pitch kicks in 29 +- 8 ms.
    # The attitude-first LQR (default) recovers (10 % band, held); the station keeper overshoots.
    _, L = lin
    kick = parse_kick("pitch:40deg@cycle3")
    rec = {}
    for w in LQRWeighting:
        r = ClosedLoopFlight(
            CASE,
            LQRController(design_lqr(L, R_WING, weighting=w), L),
            latency_s=T,
            kicks=[kick],
            steps_per_cycle=SPC,
        ).run(20, start=L.trim.start())
        rec[w] = recovery(r, kick).recovery_s
    assert rec[LQRWeighting.ATTITUDE] is not None and rec[LQRWeighting.ATTITUDE] < 12 * T
    assert rec[LQRWeighting.HOVER] is None
    # Beatus et al. 2015: 100 deg roll kicks corrected in 30 +- 7 ms (5 wingbeats here)
    kick = parse_kick("roll:100deg@cycle3")
    K = design_lqr(L, R_WING)
    r = ClosedLoopFlight(CASE, LQRController(K, L), latency_s=T, kicks=[kick], steps_per_cycle=SPC).run(
        16, start=L.trim.start()
    )
    roll = recovery(r, kick).recovery_s
    assert roll is not None and roll < 10 * T


def test_forward_differences_agree_with_central_ones(lin):
    smap, L = lin
    F = linearise(smap, L.trim, 1e-4, central=False)
    assert np.abs(F.A - L.A).max() < 1e-3 * np.abs(L.A).max()
    assert np.abs(F.B - L.B).max() < 1e-3 * np.abs(L.B).max()
    assert np.abs(F.offset / np.abs(L.A).max()).max() < 1e-8  # a trim of this map: no offset


def test_integral_action_leaves_no_steady_error_under_a_constant_disturbance(lin):
    """Linear loop: a constant disturbance (a load the design lacks: here the state change of a
    constant 1 mrad amplitude and stroke-offset error) leaves a steady height and fore-aft error
    without integral action, and none with it (x, y, z and yaw summed, one per input)."""
    from wingbeat.multibody.controllers import INTEGRATED, augmented_system

    _, L = lin
    d12 = L.B @ np.array([1e-3, 0.0, 0.0, 1e-3])
    steady = {}
    for integ in (None, 5.0):
        K = design_lqr(L, R_WING, weighting=LQRWeighting.HOVER, integral_wingbeats=integ)
        assert np.abs(closed_loop_eigenvalues(L, K)).max() < 1.0
        Aa, Ba = augmented_system(L, integ is not None)
        M = Aa - Ba @ K
        d = np.zeros(Aa.shape[0])
        d[:12] = d12
        steady[integ] = np.linalg.solve(np.eye(len(d)) - M, d)[:12]
    pos = list(INTEGRATED[:3])
    assert np.abs(steady[None][pos]).max() > 1e-3 * R_WING  # a steady offset without the sums
    assert np.abs(steady[5.0][list(INTEGRATED)]).max() < 1e-9 * np.abs(steady[None][pos]).max()


def test_integral_action_holds_position_on_a_plant_the_design_does_not_know(lin):
    """Nonlinear: designed on the plant without the added inertia in the mass matrix, flown on the
    plant with it (another trim: amplitude -3.4e-3 rad against -0.024, docs/flight_control.md).
    The hover-weighted LQR leaves the fly about 0.056 wing lengths low; with the sums of the
    errors (5 wingbeats) it returns to the trim point."""
    _, L = lin
    low = {}
    for integ in (None, 5.0):
        K = design_lqr(L, R_WING, weighting=LQRWeighting.HOVER, integral_wingbeats=integ)
        ctl = LQRController(K, L)
        r = ClosedLoopFlight(CASE, ctl, latency_s=T, steps_per_cycle=SPC, added_inertia=True).run(
            30, start=L.trim.start()
        )
        low[integ] = abs(r.body_position[-1, 2] - r.body_position[0, 2]) / R_WING
        if integ is not None:
            assert "controller_sum_z_m" in r.dataset()
    assert low[None] > 0.03
    assert low[5.0] < 0.1 * low[None]


def test_tethered_start_holds_the_trim_orbit_then_releases(lin):
    smap, L = lin
    fl = ClosedLoopFlight(CASE, LQRController(design_lqr(L, R_WING), L), latency_s=T, steps_per_cycle=SPC)
    path = fl.orbit(L.trim.start())
    r = fl.run(3, start=L.trim.start(), tethered_cycles=2)
    # held: on the orbit (an independent QS run of one wingbeat) at every step of the tether
    for i in range(2 * SPC + 1):
        b = path[i % SPC]
        assert np.abs(r.body_position[i] - b.position_m).max() < 1e-12
        assert np.abs(r.body_velocity[i] - b.velocity_m_s).max() < 1e-12
    assert r.control.sample_t[0] == pytest.approx(2 * T)  # the controller starts at the release
    assert r.info["tethered_cycles"] == 2
    with pytest.raises(InputError, match="tether"):
        ClosedLoopFlight(CASE, kicks=[parse_kick("pitch:5deg@cycle1")], steps_per_cycle=SPC).run(
            3, start=L.trim.start(), tethered_cycles=2
        )
    with pytest.raises(InputError, match="periodic hover"):  # a start that is not a trim
        kicked = (from_vector(to_vector(L.trim.body, L.trim.body) + 1e-3, L.trim.body), L.trim.inputs)
        fl.run(3, start=kicked, tethered_cycles=1)


def test_interrupted_closed_loop_continues_with_the_same_bits(lin, tmp_path):
    """A checkpointed closed loop (LQR with integral action: a register of issued inputs and
    error sums; one wingbeat of latency; a kick), killed in its fourth wingbeat and run again,
    gives the bits of the run never interrupted, its control record included."""
    smap, L = lin
    K = design_lqr(L, R_WING, integral_wingbeats=5)

    def flight():
        ctl = LQRController(K, L)
        kick = [parse_kick("pitch:10deg@cycle1")]
        return ClosedLoopFlight(CASE, ctl, latency_s=T, steps_per_cycle=SPC, kicks=kick)

    whole = flight().run(5, start=L.trim.start())

    class Stop(Exception):
        pass

    def stop(i, n):
        if i == 3 * SPC + 5:
            raise Stop

    ck = tmp_path / "loop.npz"
    with pytest.raises(Stop):
        flight().run(5, start=L.trim.start(), progress=stop, checkpoint=ck)
    steps: list[int] = []
    again = flight().run(5, start=L.trim.start(), progress=lambda i, n: steps.append(i), checkpoint=ck)
    assert steps[0] == 3 * SPC + 1  # went on from the end of wingbeat 3
    for name in ("t", "body_position", "body_quaternion", "body_omega", "joint_torque", "power_aero"):
        assert np.array_equal(getattr(whole, name), getattr(again, name)), name
    a, b = whole.control, again.control
    assert np.array_equal(a.inputs, b.inputs) and np.array_equal(a.sample_t, b.sample_t)
    assert a.memory.keys() == b.memory.keys() and "sum_z_m" in a.memory
    assert all(np.array_equal(a.memory[k], b.memory[k]) for k in a.memory)
    other = ClosedLoopFlight(CASE, LQRController(K, L), latency_s=0.5 * T, steps_per_cycle=SPC)
    with pytest.raises(InputError, match="different flight"):  # another loop's checkpoint
        other.run(5, start=L.trim.start(), checkpoint=ck)
    same = FreeFlight(CASE, aero="quasi-steady-coupled", steps_per_cycle=SPC, wing_interaction=False)
    with pytest.raises(InputError, match="different flight"):  # an open loop's run refuses it too
        same.run(5, checkpoint=ck)
    with pytest.raises(InputError, match=r"state\(\) and restore\(\)"):  # memory it cannot save
        ClosedLoopFlight(CASE, lambda s: np.zeros(4), steps_per_cycle=SPC).run(2, checkpoint=ck)


def test_trim_step_and_broyden_from_a_wrong_point_land_on_the_trim(lin):
    """From a linearisation about a point 0.6 deg of inputs off the trim (forward differences,
    as on the plates): one Newton step (trim_step) lands on the iterated trim to well under a
    hundredth of that (Newton's quadratic convergence), and Broyden's updates, each one run
    of the map, go on to below 1e-8 rad."""
    from wingbeat.multibody.fullmap import trim_jacobian, trim_point, trim_step
    from wingbeat.multibody.linearise import HoverTrim, scales
    from wingbeat.multibody.platestrim import broyden

    smap, L = lin
    off = np.array([0.01, 0.0, 0.0, 0.01])
    wrong = HoverTrim(L.trim.body, L.trim.inputs + off, float("nan"), 0)
    lw = linearise(smap, wrong, 1e-4, central=False)
    body, u = trim_step(lw)
    assert np.abs(u - L.trim.inputs).max() < 1e-2 * np.abs(off).max()
    dz = to_vector(body, L.trim.body) - to_vector(L.trim.body, L.trim.body)
    assert abs(dz[4]) < 1e-4  # pitch at phase 0 (rad)
    assert abs(dz[10]) * T < 1e-4  # pitch rate, per wingbeat
    sc, rows = scales(smap), list(LONGITUDINAL)

    def residual(p):
        b, uu = trim_point(wrong, p)
        return ((to_vector(smap(b, uu), b) - to_vector(b, b)) / sc)[rows]

    hist = broyden(residual, trim_jacobian(lw) / sc[rows, None], lw.offset[rows] / sc[rows], 4, 1e-12)
    assert np.abs(trim_point(wrong, hist[1][0])[1] - u).max() < 1e-14  # its first step is trim_step's
    _, u_end = trim_point(wrong, hist[-1][0])
    assert np.abs(u_end - L.trim.inputs).max() < 1e-8, np.abs(u_end - L.trim.inputs).max()


def test_newton_with_a_wrong_jacobian_lands_on_the_trim(lin):
    """platestrim.newton from a point 0.6 deg of inputs off the trim, its first Jacobian's input
    columns twice too large (the plates' wake memory makes such an error, docs/flight_control.md):
    the later steps' finite-difference Jacobians still take it to the iterated trim, below
    1e-7 rad, within 4 steps."""
    from wingbeat.multibody.fullmap import trim_jacobian, trim_point
    from wingbeat.multibody.linearise import HoverTrim, scales
    from wingbeat.multibody.platestrim import newton

    smap, L = lin
    wrong = HoverTrim(L.trim.body, L.trim.inputs + np.array([0.01, 0.0, 0.0, 0.01]), float("nan"), 0)
    lw = linearise(smap, wrong, 1e-4, central=False)
    sc, rows = scales(smap), list(LONGITUDINAL)

    def residual(p):
        b, uu = trim_point(wrong, p)
        return ((to_vector(smap(b, uu), b) - to_vector(b, b)) / sc)[rows]

    J = trim_jacobian(lw) / sc[rows, None]
    J[:, 4:] *= 2.0
    hist = newton(residual, J, lw.offset[rows] / sc[rows], 4, 1e-11, fd_step=1e-5)
    _, u_end = trim_point(wrong, min(hist, key=lambda h: np.abs(h[1]).max())[0])
    assert np.abs(u_end - L.trim.inputs).max() < 1e-7, np.abs(u_end - L.trim.inputs).max()


def test_newton_halves_a_step_that_does_not_reduce_the_residual():
    """r(p) = atan(p - 5) from 0 with the true slope 1/26: the full step (35.7) overshoots to a
    larger residual, so does its half; the quarter step reduces it, and Newton goes on to the
    root."""
    from wingbeat.multibody.platestrim import newton

    def residual(p):
        return np.arctan(p - 5.0)

    hist = newton(residual, np.array([[1 / 26]]), residual(np.zeros(1)), 8, 1e-12, fd_step=1e-7)
    tries = [float(h[0][0]) for h in hist[1:4]]
    assert tries == pytest.approx([35.7, 17.85, 8.93], abs=0.02)  # the step, its half, its quarter
    assert abs(float(hist[-1][0][0]) - 5.0) < 1e-9


def test_tether_orbit_releases_the_body_in_the_start_state(lin):
    """``tether_orbit``: held on that trim's orbit, released in ``start``'s state (here 3 deg
    pitched from it, with other inputs)."""
    smap, L = lin
    fl = ClosedLoopFlight(CASE, steps_per_cycle=SPC)
    path = fl.orbit(L.trim.start())
    pitched = from_vector(to_vector(L.trim.body, L.trim.body) + np.eye(12)[4] * np.radians(3), L.trim.body)
    u = L.trim.inputs + [0.01, 0, 0, 0]
    r = fl.run(2, start=(pitched, u), tethered_cycles=1, tether_orbit=L.trim.start())
    for i in range(SPC):
        assert np.abs(r.body_position[i] - path[i].position_m).max() < 1e-12
    assert np.abs(r.body_velocity[SPC] - pitched.velocity_m_s).max() < 1e-12
    q = r.body_quaternion[SPC]
    from wingbeat.liegroup import SO3

    assert np.abs(SO3.from_quaternion(q).matrix - pitched.attitude).max() < 1e-12
    assert np.abs(r.control.inputs[0] - u).max() == 0  # the wings flap with start's inputs


def test_newton_takes_the_residual_anew_at_each_accepted_point():
    """``on_step``: a residual that the step itself changes (a tether's path) is taken again at
    each accepted point; here the same function, so the root is the same and each accepted point
    appears twice in the history."""
    from wingbeat.multibody.platestrim import newton

    def residual(p):
        return np.arctan(p - 5.0)

    seen = []

    def again(p):
        seen.append(float(p[0]))
        return residual(p)

    hist = newton(
        residual, np.array([[1 / 26]]), residual(np.zeros(1)), 8, 1e-12, fd_step=1e-7, on_step=again
    )
    assert abs(seen[-1] - 5.0) < 1e-9
    assert all(any(float(h[0][0]) == v for h in hist) for v in seen)
    assert len([h for h in hist if float(h[0][0]) == seen[0]]) == 2
