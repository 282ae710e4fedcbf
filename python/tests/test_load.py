"""smclab.load reads every command's output back into the objects the calls return: a
simulate folder as a Result, a gains file as tune's dict (GA and NSGA-II), a bench folder as
bench(result="records"), a workprec and a reproduce folder as their tables.
Run by ctest (Python.Tests) with PYTHONPATH=build/python and SMCLAB_BINARY set."""

import math
import os
import subprocess

import numpy as np
import pytest

import smclab

BINARY = os.environ["SMCLAB_BINARY"]
SOURCE = os.environ["SMCLAB_SOURCE_DIR"]


def same(a, b):
    """Records equal, NaN equal to NaN."""
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.keys() == y.keys()
        for k in x:
            if isinstance(x[k], float) and math.isnan(x[k]):
                assert isinstance(y[k], float) and math.isnan(y[k]), k
            else:
                assert x[k] == y[k], k


def test_a_simulate_folder_is_a_result(tmp_path):
    r = smclab.simulate("nnbtsmc", {"sim.T": 0.5}, out=tmp_path / "o")
    back = smclab.load(tmp_path / "o")
    assert isinstance(back, smclab.Result)
    assert back.metrics == r.metrics and back.solver == r.solver and back.ok == r.ok
    assert back.metrics_json == r.metrics_json and back.num_joints == 2 and len(back) == len(r)
    for c in ("t", "q1", "tau2", "W1", "e1"):
        np.testing.assert_allclose(getattr(back, c), getattr(r, c), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(back.q, r.q, rtol=1e-9, atol=1e-12)
    assert back.to_pandas().shape == r.to_pandas().shape


def test_a_gains_file_is_tunes_dict(tmp_path):
    kw = dict(population=4, generations=2, refine_evals=4, holdout_seeds=1, threads=2,
              sets={"sim.T": 0.3}, seed=5)
    res = smclab.tune("nnbsmc", out=tmp_path / "g.ini", **kw)
    back = smclab.load(tmp_path / "g.ini")
    for k in ("gains", "values", "comments", "history"):
        assert back[k] == res[k], k
    assert back["verdict"]["outcome"] == res["verdict"]["outcome"]
    assert all(isinstance(v, float) for vs in back["values"].values() for v in vs)
    front = smclab.tune("nnbsmc", out=tmp_path / "p.ini", algorithm="nsga2",
                        objectives=["rms", "chatter"], population=8, generations=2,
                        holdout_seeds=1, threads=2, sets={"sim.T": 0.3}, seed=5)
    assert front["front"] and "rms" in front["front"][0]
    same(smclab.load(tmp_path / "p.ini")["front"], front["front"])
    # the front is returned without a file too
    mem = smclab.tune("nnbsmc", algorithm="nsga2", objectives=["rms", "chatter"], population=8,
                      generations=2, holdout_seeds=1, threads=2, sets={"sim.T": 0.3}, seed=5)
    same(mem["front"], front["front"])


def test_a_bench_folder_is_its_records(tmp_path):
    kw = dict(configs=["NNBSMC", "pd-gravity"], seeds=1, profiles=["constant"], plots=False,
              switching=["smooth"], sets={"sim.T": 0.5}, threads=2)
    rec = smclab.bench(out=tmp_path / "b", result="records", **kw)
    back = smclab.load(tmp_path / "b")
    same(back["runs"], rec["runs"])
    same(back["summary"], rec["summary"])
    assert back["markdown"] == rec["markdown"] == smclab.bench(**kw)
    df = smclab.bench(result="pandas", **kw)
    assert list(df["summary"]["config"]) == [r["config"] for r in rec["summary"]]


def test_workprec_and_reproduce_folders_are_their_tables(tmp_path):
    out = tmp_path / "w"
    subprocess.run([BINARY, "workprec", "--cases", "smooth", "--methods", "erk", "--rtols",
                    "1e-3", "--ref-rtol", "1e-8", "--repeats", "1", "--set", "sim.T=0.5",
                    "--no-plots", "--quiet", "--out", str(out)], check=True, capture_output=True)
    w = smclab.load(out)
    assert w["points"][0]["method"] == "erk" and w["markdown"].startswith("# Work-precision")
    # the same study from Python: the command's rows (all but the wall time) and its folder
    py = smclab.workprec(out=tmp_path / "wpy", result="records", cases=["smooth"],
                         methods=["erk"], rtols=[1e-3], ref_rtol=1e-8, repeats=1,
                         sets={"sim.T": 0.5}, plots=False)
    strip = [{k: v for k, v in r.items() if k != "time_ms"} for r in py["points"]]
    assert strip == [{k: v for k, v in r.items() if k != "time_ms"} for r in w["points"]]
    assert (tmp_path / "wpy" / "workprec.md").is_file()
    assert [f["name"] for f in smclab.fields("workprec")][:2] == ["controller", "out"]
    with pytest.raises(ValueError, match="repeats='0': must be in"):
        smclab.workprec(repeats=0)
    rep = smclab.load(os.path.join(SOURCE, "data/reproduction"))
    assert [r["row"] for r in rep["table3"]][:2] == ["NNBSMC", "NNBSMCWGA"]
    assert rep["report"].startswith("#") and "practical" in rep
    with pytest.raises(ValueError, match="holds no smclab output"):
        smclab.load(tmp_path)


def test_data_files_are_found_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # not the source tree: a copied notebook's folder
    gains = smclab.data_path("data/gains/nnbtsmc.ini")
    assert os.path.isabs(gains) and os.path.isfile(gains)
    r = smclab.simulate("nnbtsmc", ["data/gains/nnbtsmc.ini", {"sim.T": 0.2}])
    assert r.ok and r.config["controller.Kv"]["origin"].endswith("nnbtsmc.ini")
    with pytest.raises(FileNotFoundError, match="data/nope.ini"):
        smclab.data_path("data/nope.ini")
