"""The map with the wake's memory (wingbeat.multibody.wakememory, issue 16).

(a) the augmented system with a memory of two wingbeats is the recurrence written out by hand,
    latencies of 0 to 2 wingbeats; (b) on a plant with memory, the design that knows it holds
    the plant and the first-order design of the same plant's one-wingbeat response does not,
    and :class:`LQRController` flies the designed loop (through body states) as its linear
    model predicts; (c) :func:`identify_memory` on the coupled quasi-steady plant, which has no
    wake: its memory is zero within the differences' error and its A, P, Q are the central
    differences of :func:`linearise` (an independent path: the map, not released flights); (d)
    the controller's memory of its last samples survives a checkpoint. The plates' memory is measured by scripts/plates_markov.py and scripts/mars_plates_hover.py
    --memory (docs/flight_control.md), not here: their runs take minutes.
"""

import math

import numpy as np
import pytest

from wingbeat.cases import load_case
from wingbeat.errors import InputError
from wingbeat.multibody.closedloop import BodyState, ClosedLoopFlight
from wingbeat.multibody.controllers import (
    LQRController,
    augmented_system,
    closed_loop_eigenvalues,
    design_lqr,
)
from wingbeat.multibody.linearise import (
    HoverTrim,
    Linearisation,
    StroboscopicMap,
    from_vector,
    linearise,
    scales,
    trim_hover,
)
from wingbeat.multibody.wakememory import identify_memory

CASE = load_case("fruitfly-earth")
T = CASE.kinematics.period_s
SPC = 16
#: the flies' latencies (pitch 10 ms, roll 5 ms, yaw 10 ms; height 10 ms too, so that every
#: input acts within its wingbeat and the identification's runs are a wingbeat shorter)
FLIES = (10e-3, 5e-3, 10e-3, 10e-3)
_LEVEL = BodyState(0, 0.0, np.zeros(3), np.eye(3), np.zeros(3), np.zeros(3))


def _synthetic(rng, lat):
    A = 0.3 * rng.standard_normal((12, 12))
    P, Q = rng.standard_normal((12, 4)), rng.standard_normal((12, 4))
    M, N = 0.2 * rng.standard_normal((2, 12, 12)), rng.standard_normal((2, 12, 4))
    trim = HoverTrim(None, np.zeros(4), 0.0, 0)  # type: ignore[arg-type]
    return Linearisation(A, P, Q, T, lat, trim, 1e-4, M=M, N=N)


def test_augmented_system_with_memory_is_the_recurrence_written_out():
    """``z_{k+1} = A z_k + sum_l M_l z_{k-l} + sum_c Q_c du_{k-m_c} + P_c du_{k-m_c-1} +
    sum_l N_lc du_{k-m_c-1-l}`` by hand, memory of L = 2 wingbeats, delays 2, 0, 1, 1, against
    the augmented system."""
    rng = np.random.default_rng(17)
    lin = _synthetic(rng, (2.3 * T, 0.2 * T, 1.0 * T, 1.6 * T))
    m = [2, 0, 1, 1]
    assert lin.register_blocks == 5 and lin.memory_wingbeats == 2
    Aa, Ba = augmented_system(lin)
    assert Aa.shape == (36 + 20, 36 + 20)
    du = rng.standard_normal((12, 4))
    x = np.zeros(Aa.shape[0])
    zs = [np.zeros(12)] * 3  # z_k, z_{k-1}, z_{k-2}
    issued = lambda j: du[j] if j >= 0 else np.zeros(4)
    for k in range(len(du)):
        x = Aa @ x + Ba @ du[k]
        inputs = sum(
            lin.Q[:, c] * issued(k - m[c])[c]
            + lin.P[:, c] * issued(k - m[c] - 1)[c]
            + sum(lin.N[l - 1][:, c] * issued(k - m[c] - 1 - l)[c] for l in (1, 2))
            for c in range(4)
        )
        zs = [lin.A @ zs[0] + lin.M[0] @ zs[1] + lin.M[1] @ zs[2] + inputs, zs[0], zs[1]]
        np.testing.assert_allclose(x[:36], np.concatenate(zs), rtol=1e-12, atol=1e-12)


def _plant_with_memory():
    """A roll-like unstable mode whose wake takes back part of each wingbeat's growth:
    ``p_{k+1} = 4 p_k - 2.5 p_{k-1} + b du`` (the one-wingbeat response says 4; the plant's
    own multipliers are 3.27 and 0.77), the rest of the state damped."""
    A = np.diag(np.full(12, 0.5))
    A[9, 9] = 4.0
    A[3, 9] = T  # roll integrates the roll rate
    A[3, 3] = 1.0
    M = np.zeros((1, 12, 12))
    M[0, 9, 9] = -2.5
    P, Q = np.zeros((12, 4)), np.zeros((12, 4))
    Q[9, 1], P[9, 1] = 20.0, 30.0  # the roll input acts within its wingbeat and after
    for c in (0, 2, 3):  # the other inputs on their own damped components
        Q[(4, 5, 2)[(0, 2, 3).index(c)], c] = 0.1
    trim = HoverTrim(_LEVEL, np.zeros(4), 0.0, 0)
    lat = (0.25 * T,) * 4
    return Linearisation(A, P, Q, T, lat, trim, 1e-4, M=M, N=np.zeros((1, 12, 4)))


#: Bryson's maxima of the synthetic plant's designs
WEIGHTS = {
    "position_m": 1.0,
    "attitude_rad": 0.05,
    "velocity_m_s": 1.0,
    "rate_rad_s": 1.0 / T,
    "input_rad": 0.3,
}


def test_a_design_that_knows_the_memory_holds_the_plant_and_the_first_order_one_does_not():
    plant = _plant_with_memory()
    K = design_lqr(plant, 1.0, weights=WEIGHTS)
    assert np.abs(closed_loop_eigenvalues(plant, K)).max() < 1.0
    first = Linearisation(plant.A, plant.P, plant.Q, T, plant.latency_s, plant.trim, 1e-4)
    K1 = design_lqr(first, 1.0, weights=WEIGHTS)
    assert np.abs(closed_loop_eigenvalues(first, K1)).max() < 1.0  # (it holds its own model)
    Aa, Ba = augmented_system(plant)
    on_plant = np.zeros((4, Aa.shape[0]))
    on_plant[:, :12], on_plant[:, 24:28] = K1[:, :12], K1[:, 12:]  # (no z_{k-1} feedback)
    assert np.abs(np.linalg.eigvals(Aa - Ba @ on_plant)).max() > 1.0
    # the controller flies the designed loop: through body states, against the linear loop
    ctl = LQRController(K, plant, limit_rad=math.inf)
    x = np.zeros(Aa.shape[0])
    x[9] = 1e-3 / T
    z, zp, du_prev = x[:12].copy(), np.zeros(12), np.zeros(4)
    for _ in range(30):
        du = ctl(from_vector(z, _LEVEL)) - plant.trim.inputs
        x = (Aa - Ba @ K) @ x
        z, zp, du_prev = plant.A @ z + plant.M[0] @ zp + plant.Q @ du + plant.P @ du_prev, z, du
        np.testing.assert_allclose(z, x[:12], rtol=1e-9, atol=1e-15)
    assert abs(z[9]) < 1e-3 * 1e-3 / T


@pytest.fixture(scope="module")
def qs():
    smap = StroboscopicMap(CASE, steps_per_cycle=SPC, latency_s=FLIES, blend_fraction=0.15)
    trim = trim_hover(smap)
    return smap, trim, linearise(smap, trim, 1e-4)


def test_identified_memory_of_the_quasi_steady_plant_is_zero(qs):
    """The QS loads have no memory: M and N (two wingbeats back) vanish against A and P, and A,
    P, Q are the map's central differences (all within 2e-3 of the largest entry; measured 2e-6
    to 3e-5 with a memory of one wingbeat: the third-order rest of central differences). On the
    Mars plates the memory's rate columns are several times A's (docs)."""
    smap, trim, lin = qs
    loop = ClosedLoopFlight(CASE, None, latency_s=FLIES, blend_fraction=0.15, steps_per_cycle=SPC)
    path = loop.orbit(trim.start())
    mem = identify_memory(loop, lin, 1, path, wingbeats=2, lateral_step_scale=3e-4)
    assert mem.M.shape == (2, 12, 12) and mem.N.shape == (2, 12, 4)
    d = scales(smap)
    As, Ms = (X * d[None, :] / d[:, None] for X in (mem.A, mem.M[0]))
    assert np.abs(Ms).max() < 2e-3 * np.abs(As).max()
    assert np.abs(mem.M[1] * d[None, :] / d[:, None]).max() < 2e-3 * np.abs(As).max()
    assert np.abs(mem.N / d[None, :, None]).max() < 2e-3 * np.abs(mem.P / d[:, None]).max()
    np.testing.assert_allclose(As, lin.A * d[None, :] / d[:, None], atol=2e-3 * np.abs(As).max())
    for X, Y in ((mem.P, lin.P), (mem.Q, lin.Q)):
        np.testing.assert_allclose(X / d[:, None], Y / d[:, None], atol=2e-3 * np.abs(Y / d[:, None]).max())
    assert loop.controller is None
    with pytest.raises(InputError, match="loop.latency_s"):
        identify_memory(ClosedLoopFlight(CASE, None, latency_s=T, steps_per_cycle=SPC), lin, 1, path)


def test_controller_state_carries_the_last_sample_across_a_checkpoint():
    """state() then restore() into a fresh controller: the same inputs after, bit for bit (the
    last sample's z is part of the memory a checkpoint keeps)."""
    plant = _plant_with_memory()
    K = design_lqr(plant, 1.0, weights=WEIGHTS)
    rng = np.random.default_rng(3)
    zs = [1e-3 * rng.standard_normal(12) for _ in range(6)]
    a = LQRController(K, plant)
    for z in zs[:3]:
        a(from_vector(z, _LEVEL))
    b = LQRController(K, plant)
    b.restore(a.state())
    assert set(a.state()) == {"register", "last"}
    for z in zs[3:]:
        assert np.array_equal(a(from_vector(z, _LEVEL)), b(from_vector(z, _LEVEL)))
