"""The Python package against the command line: the same configuration gives the same bytes
(metrics.json, timeseries.csv, gains, history, bench and reproduction tables), bad input raises
ValueError naming the key, and a Ctrl-C stops a long call the way SIGINT stops the command.
Run by ctest (Python.Tests) with PYTHONPATH=build/python and SMCLAB_BINARY set."""

import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import smclab

BINARY = os.environ["SMCLAB_BINARY"]
SOURCE = os.environ["SMCLAB_SOURCE_DIR"]


def cli(*args, cwd=None):
    r = subprocess.run([BINARY, *args], cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def read(path, mode="rb"):
    with open(path, mode) as f:
        return f.read()


def test_presets_and_keys_are_the_commands():
    names = [p["name"] for p in smclab.presets()]
    assert names[:3] == ["nnbsmc", "nnbtsmc", "nnbbtsmc"]
    assert {"pd-gravity", "computed-torque"} <= set(names)
    keys = {k["key"]: k for k in smclab.keys()}
    assert keys["sim.T"]["default"] == "20" and keys["sim.T"]["unit"] == "s"
    assert "paper" in keys["sim.T"]["meaning"]
    # every key simulate --help documents
    help_text = cli("simulate", "--help").stdout
    python_laws = {name for made in smclab._laws._LAWS.values() for (_, name) in made}
    for k in keys:
        if k.split(".")[0] in python_laws:
            continue  # a law registered from Python (test_laws.py) is not the command's
        assert "  %s = " % k in help_text, k


def test_simulate_gives_the_bytes_of_the_command_line(tmp_path):
    cli("simulate", "--controller", "nnbtsmc", "--set", "sim.T=1", "--set", "controller.Kv=40,60",
        "--config", SOURCE + "/data/scenarios/practical.ini", "--quiet",
        "--out", str(tmp_path / "cli"))
    r = smclab.simulate("nnbtsmc", [SOURCE + "/data/scenarios/practical.ini",
                                    {"sim.T": 1, "controller.Kv": [40, 60]}])
    assert r.ok and r.status == "ok"
    assert r.metrics_json == read(tmp_path / "cli" / "metrics.json", "r")
    csv = np.loadtxt(tmp_path / "cli" / "timeseries.csv", delimiter=",", skiprows=1)
    header = read(tmp_path / "cli" / "timeseries.csv", "r").splitlines()[0].split(",")
    assert tuple(header) == smclab.COLUMNS
    assert len(r) == csv.shape[0]
    for j, name in enumerate(header):  # shortest round-trip text: the doubles themselves
        assert np.array_equal(getattr(r, name), csv[:, j]), name
    assert r.metrics["joint1"]["rms"] > 0 and r.solver["rhs_evals"] > 0
    # out= writes the command's files, byte for byte
    smclab.simulate("nnbtsmc", [SOURCE + "/data/scenarios/practical.ini",
                                {"sim.T": 1, "controller.Kv": [40, 60]}], out=tmp_path / "py")
    for f in ("metrics.json", "timeseries.csv"):
        assert read(tmp_path / "py" / f) == read(tmp_path / "cli" / f), f


def test_columns_are_read_only_views_without_a_copy():
    r = smclab.simulate("nnbsmc", sim_T=0.5)
    q1 = r.q1
    assert q1.strides == (16,) and not q1.flags.writeable and not q1.flags.owndata
    assert q1.base is not None
    with pytest.raises(ValueError):
        q1[0] = 1.0
    del r  # the view keeps the run alive
    assert np.isfinite(q1).all()
    r = smclab.simulate("nnbsmc", sim_T=0.5)
    assert np.array_equal(r.e1, r.qd1 - r.q1)
    with pytest.raises(AttributeError, match="columns: t, q1"):
        r.nope


def test_bad_input_raises_value_error_naming_the_key():
    with pytest.raises(ValueError, match=r"key 'sim.T' = '-1'"):
        smclab.simulate("nnbsmc", {"sim.T": -1})
    with pytest.raises(ValueError, match=r"key 'sim.TT' = '1': unknown key"):
        smclab.simulate("nnbsmc", sim_TT=1)
    with pytest.raises(ValueError, match=r"nnbsmcc"):
        smclab.simulate("nnbsmcc")
    with pytest.raises(ValueError, match=r"cannot be opened"):
        smclab.simulate("nnbsmc", "/nonexistent.ini")
    with pytest.raises(TypeError, match="controller.Kv"):
        smclab.simulate("nnbsmc", {"controller.Kv": object()})
    with pytest.raises(ValueError, match=r"'sim.dt_out' .*configuration 1"):
        smclab.simulate_many([{"controller": "nnbsmc"},
                              {"controller": "nnbsmc", "sim.dt_out": 0}])


def test_a_failed_run_is_a_result_not_an_exception():
    r = smclab.simulate("nnbtsmc", {"sim.blowup": 0.5, "sim.T": 1})
    assert not r.ok and r.status == "blow-up" and " at t = " in r.message


def test_warnings_name_gains_the_controller_does_not_use():
    r = smclab.simulate("pd-gravity", {"sim.T": 0.2, "metrics.window_start": 0.1,
                                       "controller.Kv": 9})
    assert r.warnings == ["controller.Kv = '9' (--set) is not used with "
                          "controller.kind = pd-gravity"]


def test_simulate_many_is_simulate_in_parallel_and_deterministic():
    configs = [{"controller": "nnbsmc", "sim.T": 0.5, "controller.Kv": kv, "noise.seed": s}
               for kv in (20, 50, 120) for s in (1, 2)]
    one = smclab.simulate_many(configs, threads=1)
    two = smclab.simulate_many(configs, threads=2)
    for c, a, b in zip(configs, one, two):
        c = dict(c)
        single = smclab.simulate(c.pop("controller"), c)
        assert a.metrics_json == b.metrics_json == single.metrics_json
        assert np.array_equal(a.tau1, single.tau1)
    assert len({r.metrics_json for r in one}) == len(configs)


def test_genes_are_tunes():
    names = [g["name"] for g in smclab.genes("nnbtsmc")]
    listed = cli("tune", "--controller", "nnbtsmc", "--list-genes").stdout.split()
    assert names == [w for w in listed if w in names]
    assert "phi1" in names and "Kp1" not in names


def test_tune_gives_the_files_of_the_command_line(tmp_path):
    opts = ["--set", "sim.T=0.3", "--population", "4", "--generations", "2", "--seed", "5",
            "--refine", "sbplx", "--refine-evals", "4", "--holdout-seeds", "1", "--threads", "2"]
    out = tmp_path / "g.ini"
    cli("tune", "--controller", "nnbsmc", *opts, "--quiet", "--out", str(out))
    expected = {f: read(tmp_path / f) for f in ("g.ini", "g.history.json", "g.checkpoint.json")}
    for f in expected:
        os.remove(tmp_path / f)
    events = []
    # the same options, in the same order, as keywords (the gains file records the command)
    res = smclab.tune("nnbsmc", out=out, progress=events.append, set="sim.T=0.3", population=4,
                      generations=2, seed=5, refine="sbplx", refine_evals=4, holdout_seeds=1,
                      threads=2)
    got = {f: read(tmp_path / f) for f in expected}
    # the same request: the same bytes, the header's command line included (it is made from the
    # request, not from what was typed)
    assert got["g.ini"] == expected["g.ini"]
    assert got["g.checkpoint.json"] == expected["g.checkpoint.json"]
    assert got["g.history.json"] == expected["g.history.json"]
    assert res["written"] and res["algorithm"] == "ga" and res["generations"] == 2
    assert res["verdict"]["outcome"] == "pass" and res["verdict"]["scenarios"] == 1
    assert set(res["gains"]) >= {"controller.Kv", "controller.Lambda"}
    assert [e["stage"] for e in events].count("generation") == 2
    # without out=: the gains come back, no file is left
    res = smclab.tune("nnbsmc", population=4, generations=1, sets={"sim.T": 0.2},
                      holdout_seeds=0, refine="none")
    assert "controller.Kv" in res["gains"] and "gains_path" not in res


def test_tune_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="population"):
        smclab.tune("nnbsmc", population=2, generations=1)
    with pytest.raises(ValueError, match="unknown field 'populaton'"):
        smclab.tune("nnbsmc", populaton=4)


def test_ctrl_c_stops_a_tuning_like_sigint(tmp_path):
    out = tmp_path / "g.ini"
    timer = threading.Timer(2.0, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt, match="best so far is in"):
        smclab.tune("nnbsmc", out=out, population=8, generations=400, sets={"sim.T": 1},
                    holdout_seeds=0, refine="none", threads=2)
    timer.cancel()
    text = read(out, "r")
    assert "(INTERRUPTED: best so far)" in text  # marked as the command marks it
    assert not [p for p in os.listdir(tmp_path) if ".tmp." in p]


def test_bench_and_reproduce_are_the_commands(tmp_path):
    args = ["--configs", "pd-gravity,NNBSMC", "--seeds", "1", "--profiles", "constant",
            "--switching", "smooth,exact", "--set", "sim.T=0.2", "--threads", "2", "--no-plots"]
    cli("bench", *args, "--quiet", "--out", str(tmp_path / "cli"))
    md = smclab.bench(out=tmp_path / "py", configs=["pd-gravity", "NNBSMC"], seeds=1, plots=False,
                      profiles=["constant"], switching=["smooth", "exact"], sets={"sim.T": 0.2},
                      threads=2)
    for f in ("bench.csv", "bench_runs.csv", "bench.md"):
        assert read(tmp_path / "py" / f) == read(tmp_path / "cli" / f), f
    assert md == read(tmp_path / "py" / "bench.md", "r")
    with pytest.raises(ValueError, match="switching"):
        smclab.bench(switching=["bang"])
    cli("reproduce", "--seeds", "1", "--set", "sim.T=0.2", "--no-plots", "--quiet",
        "--out", str(tmp_path / "rcli"), cwd=SOURCE)
    table = smclab.reproduce(out=tmp_path / "rpy", seeds=1, sets={"sim.T": 0.2}, plots=False)
    for f in ("table3.csv", "table3.md", "practical.csv"):
        assert read(tmp_path / "rpy" / f) == read(tmp_path / "rcli" / f), f
    assert table == read(tmp_path / "rpy" / "table3.md", "r")


def test_a_raising_progress_callback_stops_the_work_and_is_raised(tmp_path):
    out = tmp_path / "g.ini"

    def progress(e):
        if e["stage"] == "generation" and e["done"] >= 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        smclab.tune("nnbsmc", out=out, population=4, generations=50, sets={"sim.T": 0.3},
                    holdout_seeds=0, refine="none", progress=progress)
    # stopped after the generation in flight, as a Ctrl-C: the best so far is written
    assert "(INTERRUPTED: best so far)" in read(out, "r")


def test_ctrl_c_stops_a_sweep_and_a_benchmark():
    configs = [{"controller": "nnbtsmc", "controller.switching": "sign", "sim.T": 20,
                "noise.seed": s} for s in range(200)]
    for call in (lambda: smclab.simulate_many(configs, threads=2),
                 lambda: smclab.bench(seeds=50, threads=2)):
        timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
        timer.start()
        with pytest.raises(KeyboardInterrupt, match="stopped"):
            call()
        timer.cancel()


def test_numpy_values_are_configuration_values():
    kvs = np.geomspace(10, 200, 3)
    a = smclab.simulate_many([{"controller": "nnbsmc", "sim.T": 0.3, "controller.Kv": kv,
                               "noise.seed": s} for kv, s in zip(kvs, np.arange(1, 4))])
    b = smclab.simulate_many([{"controller": "nnbsmc", "sim.T": 0.3, "controller.Kv": float(kv),
                               "noise.seed": int(s)} for kv, s in zip(kvs, range(1, 4))])
    assert [r.metrics_json for r in a] == [r.metrics_json for r in b]
    r = smclab.simulate("nnbsmc", {"sim.T": 0.3, "controller.Kv": np.array([40.0, 60.0])})
    assert r.config["controller.Kv"]["value"] == "40.0,60.0"


def test_robot_gives_the_models_dynamics_as_numpy_arrays(tmp_path):
    puma = smclab.robot(os.path.join(SOURCE, "data", "robots", "puma560.ini"))
    assert puma.num_joints == 6 and puma.name == "PUMA 560"
    # the Robotics Toolbox's p560.gravload(qn)
    qn = np.array([0, np.pi / 4, np.pi, 0, np.pi / 4, 0])
    np.testing.assert_allclose(puma.gravity(qn), [0, 31.6399, 6.0351, 0, 0.0283, 0], atol=5e-5)
    M = puma.mass_matrix(qn)
    assert M.shape == (6, 6) and np.allclose(M, M.T) and np.all(np.linalg.eigvalsh(M) > 0)
    qd, tau = np.linspace(-1, 1, 6), np.linspace(5, -5, 6)
    qdd = puma.forward_dynamics(qn, qd, tau)
    np.testing.assert_allclose(M @ qdd + puma.coriolis(qn, qd) + puma.gravity(qn)
                               + puma.friction(qd), tau, atol=1e-9)
    panda = smclab.robot(os.path.join(SOURCE, "data", "robots", "panda.ini"))
    assert panda.num_joints == 7 and panda.gravity(np.zeros(7)).shape == (7,)
    with pytest.raises(ValueError, match="q: 3 values, the model has 6 joints"):
        puma.gravity(np.zeros(3))
    bad = tmp_path / "bad.ini"
    bad.write_text("[robot]\nconvention = standard\n[joint1]\nalpha = 0\nd = 0\n")
    with pytest.raises(ValueError, match="'joint1.a'"):
        smclab.robot(bad)


def test_robot_takes_the_models_keys_and_gives_the_inverse_dynamics():
    path = os.path.join(SOURCE, "data", "robots", "puma560.ini")
    puma = smclab.robot(path)
    q, qd, qdd = np.linspace(-1, 1, 6), np.linspace(0.5, -0.5, 6), np.linspace(2, -1, 6)
    tau = puma.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(tau, puma.mass_matrix(q) @ qdd + puma.coriolis(q, qd)
                               + puma.gravity(q), atol=1e-9)
    # The Christoffel C: C qd = the Coriolis vector, and dM/dt - 2C is skew (dM/dt = dM/dq qd
    # by central differences).
    C = puma.coriolis_matrix(q, qd)
    np.testing.assert_allclose(C @ qd, puma.coriolis(q, qd), atol=1e-10)
    h = 1e-6
    Mdot = (puma.mass_matrix(q + h * qd) - puma.mass_matrix(q - h * qd)) / (2 * h)
    S = Mdot - 2 * C
    np.testing.assert_allclose(S + S.T, np.zeros((6, 6)), atol=1e-6)
    # A locked joint: the rest of the arm, M the full arm's rows and columns of the others.
    locked = smclab.robot(path, sets={"plant.lock": "joint6=0.4", "plant.armature": 0.1})
    assert locked.num_joints == 5
    q6 = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.4])
    full = puma.mass_matrix(q6)[:5, :5] + 0.1 * np.eye(5)
    np.testing.assert_allclose(locked.mass_matrix(q6[:5]), full, atol=1e-12)
    with pytest.raises(ValueError, match="'plant.tip' = 'x'"):
        smclab.robot(path, sets={"plant.tip": "x"})
    with pytest.raises(ValueError, match="not a key of the model"):
        smclab.robot(path, sets={"sim.T": 1})


def test_robot_gives_the_tool_pose_and_the_jacobian():
    path = os.path.join(SOURCE, "data", "robots", "puma560.ini")
    puma = smclab.robot(path)
    # the Robotics Toolbox's p560.fkine(qr): the arm straight up
    qr = np.array([0, np.pi / 2, -np.pi / 2, 0, 0, 0])
    T = puma.fkine(qr)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, 3], [0.0203, -0.15005, 0.8636], atol=1e-12)
    # a body's pose: the flange's is the tool's without a tool; by index or by joint name
    np.testing.assert_allclose(puma.fkine(qr, frame=5), T, atol=1e-15)
    np.testing.assert_allclose(puma.fkine(qr, frame="joint2"), puma.fkine(qr, 1), atol=0)
    q, qd = np.linspace(-1, 1, 6), np.linspace(0.5, -0.5, 6)
    J, h = puma.jacobian(q), 1e-6
    assert J.shape == (6, 6)
    v = (puma.fkine(q + h * qd)[:3, 3] - puma.fkine(q - h * qd)[:3, 3]) / (2 * h)
    np.testing.assert_allclose(J[:3] @ qd, v, atol=1e-8)
    R = puma.fkine(q)[:3, :3]
    np.testing.assert_allclose(R @ puma.jacobian(q, axes="tool")[3:], J[3:], atol=1e-13)
    Jdot = (puma.jacobian(q + h * qd) - puma.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(puma.jacobian_dot_qd(q, qd), Jdot @ qd, atol=1e-7)
    assert abs(puma.manipulability(q) - np.prod(np.linalg.svd(J, compute_uv=False))) < 1e-12
    assert puma.manipulability(qr) < 1e-12
    # inverse kinematics back to a pose near the start
    q1 = q + 0.05
    sol, residual = puma.ik(puma.fkine(q1), q)
    assert residual < 1e-12
    np.testing.assert_allclose(puma.fkine(sol), puma.fkine(q1), atol=1e-11)
    far = puma.fkine(q1)
    far[0, 3] = 3.0
    assert puma.ik(far, q)[1] > 1.0  # out of reach: what is left says so
    with pytest.raises(ValueError, match="frame: 'x' is not one of the arm's joints"):
        puma.fkine(qr, frame="x")
    with pytest.raises(ValueError, match="frame: 6 is not a body index 0 to 5"):
        puma.fkine(qr, frame=6)
    with pytest.raises(ValueError, match="axes: 'world' is not one of base, tool"):
        puma.jacobian(qr, axes="world")


def test_an_arm_from_a_model_file_in_the_closed_loop():
    r = smclab.simulate("nnbsmc", [SOURCE + "/data/scenarios/puma560.ini",
                                   SOURCE + "/data/gains/puma560/nnbsmc.ini"], sim_T=6)
    assert r.ok, r.message
    assert r.num_joints == 6
    assert r.q.shape == (len(r), 6) and r.tau.shape == (len(r), 6)
    assert not r.q.flags.writeable
    assert np.array_equal(r.q[:, 5], r.q6) and np.array_equal(r.e[:, 2], r.e3)
    assert "m1" not in dir(r) and "W6" in dir(r)
    assert r.mp[0] == 0.5 and r.mp[-1] == 2.5  # the scenario's payload steps: 2.5 kg from 5 s
    assert sorted(r.metrics) == sorted(["window", "hf_cutoff_hz", "settle_tol_rad", "grid_dt",
                                        "duration", "effort", "task"] +
                                       ["joint%d" % j for j in range(1, 7)])
    # the tool's pose at q and at q_d, and its tracking in metres and radians
    puma = smclab.robot(SOURCE + "/data/robots/puma560.ini")
    k = len(r) // 2
    q = np.array([r.q[k, j] for j in range(6)])
    np.testing.assert_allclose([r.px[k], r.py[k], r.pz[k]], puma.fkine(q)[:3, 3], atol=1e-15)
    ep = np.sqrt((r.pxd - r.px) ** 2 + (r.pyd - r.py) ** 2 + (r.pzd - r.pz) ** 2)
    window = r.t >= r.metrics["window"]["start"] - 1e-12
    assert abs(r.metrics["task"]["position_max"] - ep[window].max()) < 1e-15
    assert r.metrics_record()["task_position_rms"] == r.metrics["task"]["position_rms"]
    assert r.columns()["oz"] is not None and "ozd" in dir(r)
    assert max(r.metrics["joint%d" % j]["rms_window"] for j in range(1, 7)) < 0.01
    paper = smclab.simulate("nnbsmc", sim_T=0.5)
    assert paper.num_joints == 2 and paper.q.shape == (len(paper), 2)
    assert "task" not in paper.metrics and "px" not in dir(paper)
    assert np.array_equal(paper.q[:, 0], paper.q1)


def test_animate_gives_the_bytes_of_the_command_line(tmp_path):
    run = tmp_path / "run"
    smclab.simulate("nnbsmc", {"sim.T": 0.3, "metrics.window_start": 0.1}, out=run)
    page = tmp_path / "py.html"
    viewer = os.path.exists(os.path.join(os.path.dirname(BINARY), "viewer", "arm_viewer.js"))
    if viewer:
        report = smclab.animate(run, page, fps=10)
        assert report == {"written": str(page), "frames": 4, "duration": 0.3}
        cli("animate", str(run), "--fps", "10", "--out", str(tmp_path / "cli.html"))
        assert read(page) == read(tmp_path / "cli.html")
    gif = smclab.animate(run, tmp_path / "arm.gif", fps=4)
    assert gif["frames"] == 3 and read(tmp_path / "arm.gif")[:6] == b"GIF89a"
    with pytest.raises(ValueError, match="fps"):
        smclab.animate(run, tmp_path / "x.html", fps=0)
    with pytest.raises(ValueError, match="must end in .html, .gif or .mp4"):
        smclab.animate(run, tmp_path / "x.png")
    assert not os.path.exists(tmp_path / "x.html")
