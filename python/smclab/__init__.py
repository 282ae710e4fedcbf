"""smclab from Python: sliding-mode control of a two-link arm, simulated, tuned and benchmarked.

The same library as the ``smclab`` command line, called in-process: the same configuration keys
(``smclab.keys()``), validated by the same code (a bad one raises ``ValueError`` naming the key,
the value and what is allowed), and the same numbers, bit for bit.

    import smclab
    r = smclab.simulate("nnbtsmc", {"sim.T": 5})
    r.t, r.e1, r.tau1            # NumPy arrays, one per column of timeseries.csv
    r.metrics["joint1"]["rms"]   # the metrics of metrics.json
    runs = smclab.simulate_many([{"controller": "nnbsmc", "controller.Kv": k}
                                 for k in (20, 50, 100)], threads=2)

Long calls (``tune``, ``bench``, ``reproduce``, ``simulate_many``) release the GIL; Ctrl-C (a
notebook's "interrupt kernel") stops them the way SIGINT stops the command — at the next safe
point, with what the command writes then — and raises ``KeyboardInterrupt`` saying what is on
disk.
"""

import json as _json
import os as _os
import tempfile as _tempfile

from . import _core
from ._laws import Law, Param, _preset, register_law
from ._load import load
from ._loop import Loop, closed_loop
from ._result import Result
from ._util import (_numeric_gains, _pandas, _records, _sets_list, _split_config, _value_text,
                    table)

#: The version, as ``smclab --version`` prints it, and the commit the build was configured at.
__version__ = _core.VERSION
__commit__ = _core.COMMIT

__all__ = ["presets", "keys", "genes", "simulate", "simulate_many", "tune", "tune_fields",
           "fields", "bench", "workprec", "reproduce", "robot", "Result", "COLUMNS", "Param", "Law",
           "register_law", "closed_loop", "Loop", "problem", "Problem", "table", "load",
           "data_path", "animate"]

#: The columns of timeseries.csv, in its order; each is an attribute of a Result.
COLUMNS = tuple(_core.COLUMNS)


def presets():
    """The controller presets: a list of ``{"name", "description"}`` (``smclab list``)."""
    return _core.presets()


def keys():
    """Every configuration key: a list of ``{"key", "default", "unit", "meaning"}``.

    The keys are those of ``smclab simulate --help`` and of INI files (``[section]`` then
    ``name = value``); ``simulate`` takes them as ``"section.name"``.
    """
    return _core.keys()


def simulate(controller, config=None, out=None, reference=None, **overrides):
    """Runs one closed-loop simulation, as ``smclab simulate`` does.

    controller: a preset name (``presets()``), or a control law written in Python (a ``Law``
        class or a callable ``tau = law(t, q, qd, ref)``; ``register_law``).
    config: a dict of keys (``{"sim.T": 5, "controller.Kv": [40, 60]}``), an INI path (a gains
        file), or a list of these, merged in order (INI files before keys, as --config before
        --set).
    out: a folder to write timeseries.csv and metrics.json to, as the command would; None
        writes nothing.
    reference: None (the configured ref.*), or a callable ``(q, qd, qdd) = reference(t)``
        (arrays of n values; docs/laws.md) — or a table: ``{"ref.kind": "table", "ref.table":
        path}`` in config.
    overrides: more keys, ``sim_T=5`` for ``sim.T`` (the first underscore is the dot).

    Returns a Result. Bad input raises ValueError naming the key; a run that fails numerically
    is a Result with ``ok`` False and the reason in ``message``, not an exception.
    """
    files, sets = _split_config(config, overrides)
    return Result(_core.simulate(_preset(controller), files, sets,
                                 "" if out is None else _os.fspath(out), reference))


def simulate_many(configs, threads=None, keep="all", max_runs=None):
    """Runs many simulations in parallel, the GIL released: a sweep.

    configs: a list of dicts, each with ``"controller"`` (a preset or a Python law) and any
        configuration keys (and optionally ``"config"``: INI paths), e.g.
        ``{"controller": "nnbsmc", "controller.Kv": 80}``.
    threads: worker threads (default: every core).
    keep: what each Result holds — ``"all"`` (every column and metrics.json, as ``simulate``),
        ``"metrics"`` (metrics, solver and status; no columns and no configuration record: a
        sweep of 10^4 runs in a few MB, docs/python.md) or a list of column names
        (``["t", "e1", "e2"]``: those columns, copied, and the metrics).
    max_runs: refuse more configurations than this before any run (default 10^6).

    Returns the Results in the order of ``configs``; each is bit-identical to ``simulate`` of
    the same configuration, whatever the thread count. Every configuration is validated before
    the first run: a bad one raises ValueError naming the key and its index.
    """
    if isinstance(keep, str):
        keep = [keep]
    keep = [str(k) for k in keep]
    if len(keep) > 1 and ("all" in keep or "metrics" in keep) or not keep:
        raise ValueError("keep: 'all', 'metrics' or a list of column names, not %r" % (keep,))
    requests = []
    for i, c in enumerate(configs):
        if not isinstance(c, dict) or "controller" not in c:
            raise ValueError("configuration %d: a dict with a 'controller' key is needed" % i)
        c = dict(c)
        controller = _preset(c.pop("controller"))
        reference = c.pop("reference", None)
        inis = c.pop("config", None)
        files, sets = _split_config(([] if inis is None else
                                     (inis if isinstance(inis, (list, tuple)) else [inis])) + [c],
                                    {})
        requests.append(_core.SimRequest(controller, files, sets, reference))
    if threads is None:
        threads = 0  # every core, resolved by the library as for every study
    limit = 1000000 if max_runs is None else int(max_runs)
    return [Result(r) for r in _core.simulate_many(requests, int(threads), keep, limit)]


def genes(controller, config=None, **overrides):
    """The genes ``tune`` searches for a controller with its configuration: a list of
    ``{"name", "key", "lo", "hi", "log"}`` with the default bounds (``smclab tune --list-genes``;
    ``bound=["Kv=1:400"]`` narrows them in ``tune``)."""
    files, sets = _split_config(config, overrides)
    return _core.genes(_preset(controller), files, sets)


def _request_json(study, options):
    """A study's request as JSON from keywords named as its fields (``fields(study)``, the
    command's options with ``-`` as ``_``): ``set``/``sets`` a dict or "key=value" strings; a
    list field (``config``, ``bound``, ...) or a field of items (``profiles``, ``objectives``,
    ...) a list or one value; paths as paths; None leaves a field at its default. The library
    checks every value, as the command does."""
    kinds = {f["name"]: f["kind"] for f in _core.fields(study)}
    request = {}

    def item(name, v):
        if isinstance(v, _os.PathLike):
            return _os.fspath(v)
        return v if isinstance(v, str) else _value_text(name, v)

    for name, value in options.items():
        if name in ("set", "sets"):
            items = _sets_list(value if isinstance(value, (dict, list, tuple)) else [value])
            request["set"] = request.get("set", []) + items
        elif isinstance(value, bool) or value is None:
            request[name] = value
        elif kinds.get(name) == "list" or isinstance(value, (list, tuple)):
            items = value if isinstance(value, (list, tuple)) else [value]
            request[name] = [item(name, v) for v in items]
        else:
            request[name] = item(name, value)
    return _json.dumps(request)


def fields(study):
    """The keywords ``tune``, ``bench``, ``workprec`` or ``reproduce`` takes (``study``), as the command's
    options: each a dict of ``name``, ``kind`` ("value", "list", "flag"), ``help`` and
    ``default`` (JSON)."""
    return list(_core.fields(study))


def tune_fields():
    """The names ``tune`` takes as keywords: smclab tune's options, ``-`` as ``_``."""
    return list(_core.tune_fields())


def tune(controller, out=None, progress=None, **options):
    """Tunes a controller's gains, as ``smclab tune`` does (the paper's GA, then NLopt; or
    ``algorithm="nsga2"`` for a Pareto front).

    out: the gains INI to write (its .history.json and .checkpoint.json beside it); None uses
        a temporary folder, removed afterwards (the gains are returned).
    progress: called with ``{"stage", "done", "total", "detail"}`` after each generation (and
        at the refinement and the held-out scores), on the calling thread.
    options: the command's options by name, ``-`` as ``_``: ``population=40, generations=10,
        seed=7, threads=2, refine="bobyqa", holdout_seeds=5, sets={"sim.T": 5},
        config=["data/scenarios/practical.ini"], bound=["Kv=1:400"], resume=True, ...``
        (``smclab tune --help``).

    Returns a dict: ``gains`` (the gains file's keys, as text), ``values`` (the same as numbers:
    ``{"controller.Kv": [197.8, 500.0], ...}``), ``verdict``, ``comments`` (its header: scores,
    the command), ``history`` (the history JSON), the paths, the GA's or NSGA-II's figures and,
    for NSGA-II, ``front`` (the Pareto front's rows as records, kept with ``out=None`` too).
    Ctrl-C stops after the generation in flight, writes the best so far as the command does,
    and raises KeyboardInterrupt.
    """
    tmp = None
    if out is None:
        tmp = _tempfile.TemporaryDirectory(prefix="smclab-tune-")
        out = _os.path.join(tmp.name, "gains.ini")
    options = dict(options)
    options.pop("quiet", None)  # the library prints nothing; progress goes to the callback
    try:
        options.update(controller=_preset(controller), out=out)
        res = _core.tune(_request_json("tune", options), progress)
        # What was written comes back as values: nothing is read back from the files.
        history, front = res.pop("history_json"), res.pop("front_csv_text")
        if res["written"]:
            res["values"] = _numeric_gains(res["gains"])
            res["history"] = _json.loads(history)
            if front:
                res["front"] = _records(front)
        if tmp is not None:
            for k in ("gains_path", "history_path", "checkpoint_path", "front_csv"):
                res.pop(k, None)
        return res
    finally:
        if tmp is not None:
            tmp.cleanup()


class Problem:
    """A tuning problem for an optimiser of your own (docs/python.md, "Bring your own
    optimiser"), in the pygmo problem protocol: ``fitness(x)`` (a list: the training cost the GA
    minimises — RMS1 + RMS2 + ... over the training scenarios, with the request's weights — or
    the request's ``objectives``), ``get_bounds()``, ``get_nobj()``, ``batch_fitness(dvs)``
    (decision vectors concatenated; evaluated on smclab's threads, the same numbers as one at a
    time). x is in the genes' own units (``genes``: name, key, lo, hi, log). ``gains(x)`` is
    what a gains file of x would set."""

    def __init__(self, core):
        self._core = core
        self.genes = list(core.genes)
        self.objective_names = list(core.objective_names)

    def fitness(self, x):
        return list(self._core.fitness([float(v) for v in x]))

    def __call__(self, x):
        """The scalar cost (scipy.optimize's objective); the first objective with several."""
        return self.fitness(x)[0]

    def batch_fitness(self, dvs):
        import numpy as np
        return np.asarray(self._core.batch_fitness(np.asarray(dvs, dtype=float).ravel().tolist()))

    def get_bounds(self):
        return tuple(list(b) for b in self._core.get_bounds())

    def get_nobj(self):
        return self._core.get_nobj()

    def get_name(self):
        return "smclab tuning of " + ", ".join(g["name"] for g in self.genes)

    @property
    def bounds(self):
        """[(lo, hi), ...] per gene: scipy.optimize's bounds."""
        lo, hi = self.get_bounds()
        return list(zip(lo, hi))

    def gains(self, x):
        """``{key: "v1,v2"}``: the configuration keys x sets (for simulate's config)."""
        return dict(a.split("=", 1) for a in self._core.assignments([float(v) for v in x]))


def problem(controller, **options):
    """The tuning problem ``tune`` would solve for ``controller`` with these options (the same
    keywords: ``sets``, ``config``, ``bound``, ``train_seeds``, ``scenarios``, ``objectives``,
    ``w_chatter``, ``threads`` ...), as a ``Problem`` for scipy.optimize, pygmo or a loop of
    your own."""
    request = _request_json("tune", dict(options, controller=_preset(controller), out="problem.ini"))
    return Problem(_core.problem(request))


def bench(out=None, progress=None, result="markdown", **options):
    """The controller benchmark, as ``smclab bench`` (docs/bench.md).

    options: the command's options by name, ``-`` as ``_`` (``fields("bench")``; the defaults
    are the command's): ``configs=["NNBSMC", "pd-gravity"], seeds=1, profiles=["constant"],
    switching=["smooth", "exact"], tau_max=["-", "150,65"], ts=[1e-3, 2e-3], sets={"sim.T": 5},
    config=["data/scenarios/puma560.ini"], threads=2, plots=False, ...``. out: the folder for
    bench_runs.csv, bench.csv, bench.md (and pareto.png unless plots=False); None writes
    nothing. result: "markdown" (bench.md's text), "records" (``{"runs": [...], "summary":
    [...], "markdown": ...}``: bench_runs.csv's and bench.csv's rows as dicts, numbers as
    floats) or "pandas" (the same as DataFrames).
    """
    if result not in ("markdown", "records", "pandas"):
        raise ValueError("result: 'markdown', 'records' or 'pandas', not %r" % (result,))
    options = dict(options, out="" if out is None else _os.fspath(out))
    report = _core.bench(_request_json("bench", options), progress)
    md = report["markdown"]
    if result == "markdown":
        return md
    tables = {"runs": _records(report["runs_csv"]), "summary": _records(report["summary_csv"]),
              "markdown": md}
    if result == "records":
        return tables
    pd = _pandas()
    return {"runs": pd.DataFrame(tables["runs"]), "summary": pd.DataFrame(tables["summary"]),
            "markdown": md}


def workprec(out=None, progress=None, result="markdown", **options):
    """The work–precision study, as ``smclab workprec`` (docs/solvers.md).

    options: the command's options by name, ``-`` as ``_`` (``fields("workprec")``; the
    defaults are the command's): ``controller="nnbtsmc", cases=["smooth", "events"],
    methods=["bdf", "erk"], rtols=[1e-4, 1e-6], steps=[1e-3], repeats=1, sets={"sim.T": 2},
    plots=False, ...``. out: the folder for workprec.csv and workprec.md (and workprec.png unless
    plots=False); None writes nothing. result: "markdown" (workprec.md's text), "records"
    (``{"points": [...], "markdown": ...}``: workprec.csv's rows as dicts, as ``load`` reads a
    workprec folder) or "pandas".
    """
    if result not in ("markdown", "records", "pandas"):
        raise ValueError("result: 'markdown', 'records' or 'pandas', not %r" % (result,))
    options = dict(options, out="" if out is None else _os.fspath(out))
    report = _core.workprec(_request_json("workprec", options), progress)
    if result == "markdown":
        return report["markdown"]
    rows = _records(report["csv"])
    if result == "records":
        return {"points": rows, "markdown": report["markdown"]}
    return {"points": _pandas().DataFrame(rows), "markdown": report["markdown"]}


def reproduce(out="results/paper", progress=None, **options):
    """The paper's reproduction, as ``smclab reproduce`` (docs/reproduce.md):
    writes table3.md/.csv, report.md, the practical tables, series/ and the figures under
    ``out`` and returns table3.md's text. options: the command's options by name, ``-`` as
    ``_`` (``fields("reproduce")``; the defaults are the command's): ``seeds=1,
    sets={"sim.T": 2}, retune=False, plots=False, threads=2, ...``."""
    options = dict(options, out=_os.fspath(out))
    return _core.reproduce(_request_json("reproduce", options), progress)["table"]


def animate(run, out, fps=25):
    """A run drawn as the arm moving, as ``smclab animate`` (docs/animate.md): ``run`` is the
    folder ``simulate(..., out=run)`` wrote; ``out`` an ``.html`` page (three.js and the frames
    inside it, nothing fetched when it is opened), a ``.gif`` or an ``.mp4`` (matplotlib; ffmpeg
    for .mp4). Returns ``{"written": out, "frames": ..., "duration": ...}``."""
    options = {"run": _os.fspath(run), "out": _os.fspath(out), "fps": fps}
    return _core.animate(_request_json("animate", options), None)


def data_path(path):
    """A file of smclab's data folder ("data/gains/nnbtsmc.ini") wherever it is: as given from
    the working folder, else in the source tree this build came from, else in an installed
    smclab (<prefix>/share/smclab) — what the commands do with such paths."""
    found = _core.data_path(_os.fspath(path))
    if not _os.path.exists(found):
        raise FileNotFoundError("data_path: '%s' is not in the working folder, the source tree or "
                                "the installed data" % path)
    return found


def robot(path, sets=None):
    """An n-joint arm's model from a DH table (.ini, docs/robots.md) or a URDF (.urdf).

    sets: the model's keys as a run reads them, ``{"plant.tip": "tool0", "plant.lock":
    "finger=0.04", "plant.armature": 0.1, ...}`` (plant.tip, plant.lock, plant.gravity,
    plant.base, plant.tool, plant.armature, payload.com). The result has ``num_joints``,
    ``name``, ``joint_names`` and, each returning NumPy arrays, ``mass_matrix(q)`` (M, the
    rotors' reflected inertia included), ``coriolis(q, qd)`` (the vector C(q, qd) qd),
    ``gravity(q)`` (the torque that holds the arm still, as the Robotics Toolbox's gravload),
    ``friction(qd)``, ``forward_dynamics(q, qd, tau)``, ``inverse_dynamics(q, qd, qdd)`` (M
    qdd + C qd + g) and ``coriolis_matrix(q, qd)`` (the Christoffel C: C qd = coriolis, dM/dt
    − 2C skew) — the same recursions as the C++ library. A bad file or key raises
    ValueError naming it.
    """
    assignments = ["%s=%s" % (k, _value_text(k, v)) for k, v in (sets or {}).items()]
    return _core.robot(_os.fspath(path), assignments)
