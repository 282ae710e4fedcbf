"""The closed loop as functions (smclab.closed_loop): scipy's solve_ivp over its rhs, segment by
segment between its breakpoints, gives smclab's own trajectory on a smooth case; its Jacobian is
the rhs's derivative; its exact signs are event functions; its model is the arm's.
Run by ctest (Python.Tests) with PYTHONPATH=build/python."""

import os

import numpy as np
import pytest

import smclab

SOURCE = os.environ["SMCLAB_SOURCE_DIR"]
solve_ivp = pytest.importorskip("scipy.integrate").solve_ivp

SMOOTH = {"sim.T": 2, "plant.coulomb": "tanh", "solver.rtol": 1e-10, "solver.atol": 1e-12}


def integrate(loop, grid, **kw):
    z, rows = loop.z0, []
    for a, b in loop.segments():
        inside = grid[(grid >= a) & (grid < b)]
        sol = solve_ivp(loop.rhs, (a, b), z, t_eval=inside, **kw)
        assert sol.success, sol.message
        rows.append(sol.y.T)
        z = solve_ivp(loop.rhs, (a, b), z, **kw).y[:, -1]
    return np.concatenate(rows)


def test_solve_ivp_over_the_rhs_matches_simulate_on_a_smooth_case():
    loop = smclab.closed_loop("nnbsmc", SMOOTH)
    assert loop.num_states == 2 * 2 + 14 and loop.state_names[:4] == ["q1", "q2", "dq1", "dq2"]
    assert loop.switch_names == []  # tanh everywhere: no sign to hold
    assert loop.breakpoints[:2] == [0.1, 0.2]  # the held disturbance's samples, 10 Hz
    r = smclab.simulate("nnbsmc", SMOOTH)
    Z = integrate(loop, r.t[:-1], method="DOP853", rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(Z[:, :2], r.q[:-1], rtol=0, atol=1e-8)
    np.testing.assert_allclose(Z[:, 2:4], r.dq[:-1], rtol=0, atol=1e-6)
    # and the rhs at a recorded point is what the run's columns say: q' = dq
    k = 500
    f = loop.rhs(r.t[k], Z[k])
    np.testing.assert_allclose(f[:2], Z[k, 2:4], rtol=0, atol=0)


def test_the_jacobian_is_the_derivative_and_linearize_gives_a_state_space():
    loop = smclab.closed_loop("nnbsmc", SMOOTH)
    rng = np.random.default_rng(3)
    z = loop.z0 + 0.1 * rng.standard_normal(loop.num_states)
    J = loop.jacobian(0.55, z)
    v = rng.standard_normal(loop.num_states)
    h = 1e-6
    fd = (loop.rhs(0.55, z + h * v) - loop.rhs(0.55, z - h * v)) / (2 * h)
    np.testing.assert_allclose(J @ v, fd, rtol=1e-5, atol=1e-5)
    A, B, C, D = loop.linearize(0.55, z)
    assert A.shape == (18, 18) and B.shape == (18, 2) and C.shape == (2, 18) and D.shape == (2, 2)
    M = loop.model(0.55, z[:2], z[2:4])["M"]
    np.testing.assert_allclose(B[2:4], np.linalg.inv(M), rtol=1e-12)
    assert not B[:2].any() and not B[4:].any()


def test_the_model_is_the_arms():
    loop = smclab.closed_loop("pd-gravity", [os.path.join(SOURCE, "data/scenarios/puma560.ini"),
                                             {"sim.mode": "continuous", "payload.profile": "none"}])
    puma = smclab.robot(os.path.join(SOURCE, "data/robots/puma560.ini"))
    q = np.array([0, np.pi / 4, np.pi, 0, np.pi / 4, 0])
    m = loop.model(0.0, q, np.zeros(6))
    np.testing.assert_allclose(m["g"], puma.gravity(q), rtol=1e-12)
    np.testing.assert_allclose(m["M"], puma.mass_matrix(q), rtol=1e-12)


def test_exact_signs_are_event_functions_and_sampled_is_refused():
    loop = smclab.closed_loop("nnbtsmc", {"sim.T": 1})
    assert loop.switch_names == ["s1", "s2", "dq1", "dq2"]
    z = loop.z0.copy()
    z[2] = 0.3  # dq1
    assert loop.events[2](0.0, z) == pytest.approx(0.3)
    # the robust sign taken at z: its two sides differ by the robust gain's torque
    with pytest.raises(ValueError, match="sim.mode = sampled"):
        smclab.closed_loop("nnbsmc", {"sim.mode": "sampled"})
    with pytest.raises(ValueError, match="z must have 18 values"):
        loop.rhs(0.0, np.zeros(3))
