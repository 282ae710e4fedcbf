"""Control laws written in Python (docs/laws.md): registered in the library's law registry, they
run through the same integrator, events and metrics as the built-in laws — simulated, tuned and
benchmarked — and a law that raises makes its call raise the law's own exception.
Run by ctest (Python.Tests) with PYTHONPATH=build/python."""

import os

import numpy as np
import pytest

import smclab

SOURCE = os.environ["SMCLAB_SOURCE_DIR"]


class PdGravityPy(smclab.Law):
    """PD plus gravity compensation with the true masses, written in Python"""
    params = {"Kp": smclab.Param(400.0, lo=10.0, hi=2000.0, log=True),
              "Kd": smclab.Param(40.0, lo=1.0, hi=200.0, log=True)}

    def __call__(self, t, q, qd, ref):
        return self.Kp * (ref.q - q) + self.Kd * (ref.qd - qd)


class PiPy(smclab.Law):
    """PD with an integral of the error as the law's own states"""
    params = {"Ki": smclab.Param(200.0, lo=0.0, hi=1000.0, per_joint=False)}

    def __init__(self, joints, **params):
        super().__init__(joints, **params)
        self.num_states = joints

    def initial_states(self):
        return np.full(self.joints, 1.0)

    def __call__(self, t, q, qd, ref, x):
        e = ref.q - q
        return 400.0 * e + 40.0 * (ref.qd - qd) + x, self.Ki * e


def test_a_python_pd_is_the_same_run_as_the_same_law_in_cpp_without_gravity():
    # The Python PD tracks; with the same gains and the same loop as pd-gravity it differs only
    # by the gravity term it lacks: worse, but the same order.
    r = smclab.simulate(PdGravityPy, {"sim.T": 4})
    assert r.ok and r.num_joints == 2
    assert r.metrics["joint1"]["rms_window"] < 0.2
    cpp = smclab.simulate("pd-gravity", {"sim.T": 4})
    assert cpp.metrics["joint1"]["rms_window"] < r.metrics["joint1"]["rms_window"]
    # its torque is what the law says at the grid points
    e, de = r.qd - r.q, r.dqd - r.dq
    np.testing.assert_allclose(r.tau, 400.0 * e + 40.0 * de, rtol=1e-9, atol=1e-9)


def test_a_law_with_states_integrates_them_with_the_loop():
    r = smclab.simulate(PiPy, {"sim.T": 2, "sim.dt_out": 1e-3})
    assert r.ok
    # tau = Kp e + Kd de + x, x(0) = 1, x' = Ki e: x recovered from tau matches the integral.
    e, de = r.qd - r.q, r.dqd - r.dq
    x = r.tau - 400.0 * e - 40.0 * de
    np.testing.assert_allclose(x[0], [1.0, 1.0], atol=1e-9)
    integral = 1.0 + 200.0 * np.concatenate(
        [[[0.0, 0.0]], np.cumsum(0.5 * (e[1:] + e[:-1]) * np.diff(r.t)[:, None], axis=0)])
    np.testing.assert_allclose(x, integral, atol=2e-3 * np.abs(integral).max())


def test_keys_genes_and_a_gains_file_under_the_laws_name():
    name = smclab.register_law(PdGravityPy, name="pd-py")
    assert smclab.register_law(PdGravityPy, name="pd-py") == "pd-py"  # once per name
    with pytest.raises(ValueError, match="already registered"):
        smclab.register_law(PiPy, name="pd-py")  # another law under a taken name
    assert "pd-py" in [p["name"] for p in smclab.presets()]
    keys = {k["key"]: k for k in smclab.keys()}
    assert keys["pd-py.Kp"]["default"] == "400"
    assert [g["name"] for g in smclab.genes(name)] == ["Kp_1", "Kp_2", "Kd_1", "Kd_2"]
    r = smclab.simulate(name, {"sim.T": 1, "pd-py.Kp": [300, 500]})
    e, de = r.qd - r.q, r.dqd - r.dq
    np.testing.assert_allclose(r.tau, np.array([300.0, 500.0]) * e + 40.0 * de, atol=1e-9)
    with pytest.raises(ValueError, match="pd-py.Kd"):
        smclab.simulate(name, {"pd-py.Kd": "1,2,3"})


def test_a_python_law_tunes_and_appears_in_a_bench_table(tmp_path):
    name = smclab.register_law(PdGravityPy, name="pd-py")
    res = smclab.tune(name, out=tmp_path / "g.ini", population=6, generations=2,
                      refine_evals=4, holdout_seeds=1, threads=2, sets={"sim.T": 1})
    assert res["written"] and res["verdict"]["outcome"] in ("pass", "fail")
    assert set(res["gains"]) == {"pd-py.Kp", "pd-py.Kd"}
    tuned = smclab.simulate(name, [str(tmp_path / "g.ini"), {"sim.T": 1}])
    assert tuned.ok
    suite = tmp_path / "suite.csv"
    suite.write_text("name,preset,gains,sets,what\nPDPY,pd-py,-,-,Python PD\n"
                     "PDPYGA,pd-py,%s,-,Python PD tuned\n" % (tmp_path / "g.ini"))
    table = smclab.bench(suite=suite, seeds=1, profiles=["constant"], switching=["smooth"],
                         sets={"sim.T": 1}, threads=2)
    assert "| PDPY |" in table and "| PDPYGA |" in table


def test_a_plain_callable_and_many_runs_on_threads():
    def zero_gravity_pd(t, q, qd, ref):
        return 100.0 * (ref.q - q) + 20.0 * (ref.qd - qd)

    one = smclab.simulate(zero_gravity_pd, {"sim.T": 1})
    many = smclab.simulate_many([{"controller": zero_gravity_pd, "sim.T": 1}] * 3, threads=2)
    for r in many:
        np.testing.assert_array_equal(r.tau, one.tau)  # the same run, whatever the thread


def test_a_law_that_raises_raises_its_own_exception():
    def broken(t, q, qd, ref):
        if t > 0.25:
            raise ZeroDivisionError("broken at t = %g" % t)
        return np.zeros(2)

    with pytest.raises(ZeroDivisionError, match="broken at t"):
        smclab.simulate(broken, {"sim.T": 1})
    # and the next call is not affected
    assert smclab.simulate("nnbsmc", {"sim.T": 0.2}).ok

    def wrong_size(t, q, qd, ref):
        return np.zeros(3)

    with pytest.raises(ValueError, match="sequence of 2 numbers"):
        smclab.simulate(wrong_size, {"sim.T": 0.2})


def test_a_python_law_drives_an_n_joint_arm():
    def pd(t, q, qd, ref):
        return 200.0 * (ref.q - q) + 30.0 * (ref.qd - qd)

    r = smclab.simulate(pd, os.path.join(SOURCE, "data/scenarios/puma560.ini"), sim_T=0.5)
    assert r.num_joints == 6 and r.tau.shape[1] == 6


def test_a_sweep_keeps_what_it_is_asked_to():
    configs = [{"controller": "nnbsmc", "sim.T": 0.5, "noise.seed": s} for s in (1, 2, 3)]
    full = smclab.simulate_many(configs, threads=2)
    lean = smclab.simulate_many(configs, threads=2, keep="metrics")
    cols = smclab.simulate_many(configs, threads=2, keep=["t", "e1", "tau2"])
    for f, m, c in zip(full, lean, cols):
        assert m.metrics == f.metrics and m.solver == f.solver and m.status == f.status
        assert len(m) == len(f) and m.num_joints == 2 and m.columns() == {}
        with pytest.raises(AttributeError, match="kept metrics only"):
            m.tau1
        with pytest.raises(AttributeError, match="kept metrics only"):
            m.config
        assert sorted(c.columns()) == ["e1", "t", "tau2"]
        np.testing.assert_array_equal(c.e1, f.e1)
        np.testing.assert_array_equal(c.tau2, f.tau2)
        assert c.metrics == f.metrics
    with pytest.raises(ValueError, match="keep: no column 'tau9'"):
        smclab.simulate_many(configs[:1], keep=["tau9"])
    with pytest.raises(ValueError, match="past max_runs = 2"):
        smclab.simulate_many(configs, max_runs=2)


def test_a_problem_for_any_optimiser_scores_what_simulate_scores():
    p = smclab.problem("nnbsmc", sets={"sim.T": 0.5}, train_seeds=1, threads=2)
    lo, hi = p.get_bounds()
    assert [g["lo"] for g in p.genes] == lo and [g["hi"] for g in p.genes] == hi
    assert p.get_nobj() == 1 and p.objective_names == ["RMS1+RMS2"]
    mid = [(a * b) ** 0.5 if g["log"] else 0.5 * (a + b) for a, b, g in zip(lo, hi, p.genes)]
    f = p.fitness(mid)
    # the cost is the training run's RMS1 + RMS2 (one training scenario: noise seed 1)
    r = smclab.simulate("nnbsmc", [p.gains(mid), {"sim.T": 0.5, "noise.seed": 1}])
    assert f == [r.metrics["joint1"]["rms"] + r.metrics["joint2"]["rms"]]
    batch = p.batch_fitness(np.array([mid, lo, hi]))
    assert batch[0] == f[0] and batch[1] == p.fitness(lo)[0] and batch[2] == p.fitness(hi)[0]
    with pytest.raises(ValueError, match=r"x\[0\] \(Kv1\)"):
        p.fitness([0.0] + mid[1:])
    # two objectives, as NSGA-II would see them
    q = smclab.problem("nnbsmc", sets={"sim.T": 0.5}, train_seeds=1,
                       algorithm="nsga2", objectives=["rms", "chatter"])
    assert q.get_nobj() == 2 and len(q.fitness(mid)) == 2


def test_the_own_optimiser_example_runs():
    import subprocess
    import sys
    env = dict(os.environ)
    out = subprocess.run([sys.executable, os.path.join(SOURCE, "examples/own_optimiser.py"),
                          "--maxiter", "1", "--popsize", "2", "--T", "0.5"],
                         capture_output=True, text=True, env=env, check=True).stdout
    assert "differential evolution: cost" in out and "held out" in out


def test_the_version_is_the_commands():
    import subprocess
    out = subprocess.run([os.environ["SMCLAB_BINARY"], "--version"], capture_output=True,
                         text=True, check=True).stdout
    assert out == "smclab %s (commit %s)\n" % (smclab.__version__, smclab.__commit__)
    line = out.strip()
    import json
    assert json.loads(smclab.simulate("nnbsmc", {"sim.T": 0.1}).metrics_json)["version"] == line
    res = smclab.tune("nnbsmc", population=4, generations=1, refine="none", holdout_seeds=1,
                      sets={"sim.T": 0.2})
    assert res["comments"][0] == "written by " + line and res["history"]["version"] == line


def test_a_reference_from_python_is_the_configured_one():
    def paper(t):  # the paper's Table 2, as data/design.md writes it
        q = np.array([np.pi / 2 - np.pi / 4 * np.cos(0.5 * t), np.pi / 3 * np.sin(0.5 * t)])
        qd = np.array([np.pi / 8 * np.sin(0.5 * t), np.pi / 6 * np.cos(0.5 * t)])
        qdd = np.array([np.pi / 16 * np.cos(0.5 * t), -np.pi / 12 * np.sin(0.5 * t)])
        return q, qd, qdd

    built_in = smclab.simulate("nnbsmc", {"sim.T": 1})
    mine = smclab.simulate("nnbsmc", {"sim.T": 1}, reference=paper)
    np.testing.assert_allclose(mine.qd, built_in.qd, rtol=0, atol=1e-12)
    np.testing.assert_allclose(mine.q, built_in.q, rtol=0, atol=1e-8)
    assert any("the reference is a Python callable" in w for w in mine.warnings)
    many = smclab.simulate_many([{"controller": "nnbsmc", "sim.T": 1, "reference": paper}])
    np.testing.assert_array_equal(many[0].q, mine.q)

    def broken(t):
        raise RuntimeError("no reference at t = %g" % t)

    with pytest.raises(RuntimeError, match="no reference at t"):
        smclab.simulate("nnbsmc", {"sim.T": 1}, reference=broken)


def test_messages_are_in_pythons_words():
    with pytest.raises(ValueError, match=r"^controller='nnbsm': must be one of .*\(did you mean 'nnbsmc'\?\)"):
        smclab.simulate("nnbsm")
    with pytest.raises(ValueError, match=r"^w_effort='1e\+308': must be a number in \[0, 1e\+06\]"):
        smclab.tune("nnbsmc", w_effort=1e308, population=4, generations=1, sets={"sim.T": 0.1})
    with pytest.raises(ValueError, match=r"every key: smclab simulate --help, smclab.keys\(\)"):
        smclab.simulate("nnbsmc", {"sim.t": 1})
    # A field is named as the keyword it is here, by the library's FieldError, not by rewriting
    # the command's message: one field, several together, and the lower floors' checks alike.
    with pytest.raises(ValueError, match=r"^threads='-1': must be >= 0 \(0 = every core\)$"):
        smclab.bench(threads=-1)
    with pytest.raises(ValueError, match=r"^threads='-2': must be >= 0 \(0 = every core\)$"):
        smclab.simulate_many([{"controller": "nnbsmc"}], threads=-2)
    with pytest.raises(ValueError, match=r"^objectives and constraint need algorithm nsga2"):
        smclab.tune("nnbsmc", objectives="rms")
    with pytest.raises(ValueError, match=r"^population='3': must be in \[4, 100000\]"):
        smclab.tune("nnbsmc", population=3)
    with pytest.raises(ValueError, match=r"^seeds='0': must be >= 1$"):
        smclab.reproduce(seeds=0)
