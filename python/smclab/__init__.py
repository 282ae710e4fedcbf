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

import configparser as _configparser
import json as _json
import numbers as _numbers
import os as _os
import tempfile as _tempfile

from . import _core

#: The version, as ``smclab --version`` prints it, and the commit the build was configured at.
__version__ = _core.VERSION
__commit__ = _core.COMMIT

__all__ = ["presets", "keys", "genes", "simulate", "simulate_many", "tune", "tune_fields", "fields",
           "bench", "reproduce", "robot", "Result", "COLUMNS", "Param", "Law", "register_law",
           "closed_loop", "Loop", "problem", "Problem", "table", "load",
           "data_path"]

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


def _value_text(key, value):
    """A Python value as the text ``--set key=value`` would carry (NumPy scalars and arrays as
    their Python values: a sweep over ``np.arange`` or ``np.geomspace`` works as is)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # numpy.int64, numpy.float64, numpy.ndarray, numpy.bool_
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, _numbers.Integral):
        return str(int(value))
    if isinstance(value, _numbers.Real):
        return repr(float(value))  # shortest round trip: the double the command line would parse
    if isinstance(value, (list, tuple)):
        return ",".join(_value_text(key, v) for v in value)
    if isinstance(value, str):
        return value
    raise TypeError("key %r: a %s is not a configuration value (give a number, a string, a bool "
                    "or a list of numbers)" % (key, type(value).__name__))


def _split_config(config, overrides):
    """(INI files, ["key=value", ...]) from config (a dict, an INI path, or a list of either)
    and keyword overrides (``sim_T=2`` is ``sim.T``: the first underscore is the dot)."""
    files, sets = [], []
    items = [] if config is None else (config if isinstance(config, (list, tuple)) else [config])
    for item in items:
        if isinstance(item, (str, _os.PathLike)):
            files.append(_os.fspath(item))
        elif isinstance(item, dict):
            for k, v in item.items():
                sets.append("%s=%s" % (k, _value_text(k, v)))
        else:
            raise TypeError("config: a %s is neither a dict of keys nor an INI path"
                            % type(item).__name__)
    for k, v in overrides.items():
        key = k.replace("_", ".", 1) if "." not in k else k
        sets.append("%s=%s" % (key, _value_text(key, v)))
    return files, sets


def _number(text):
    """A CSV cell as a float when it is a number ("" as NaN), else the text."""
    if text == "":
        return float("nan")
    try:
        return float(text)
    except ValueError:
        return text


def _records(csv_text):
    """A CSV table's rows as dicts, numbers as floats."""
    import csv
    import io
    return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(io.StringIO(csv_text))]


def _numeric_gains(gains):
    """``{"controller.Kv": "197.8,500"}`` as ``{"controller.Kv": [197.8, 500.0]}``."""
    out = {}
    for k, v in gains.items():
        try:
            out[k] = [float(x) for x in v.split(",")]
        except ValueError:
            out[k] = v  # a word (a surface's name): kept as text
    return out


def _pandas():
    try:
        import pandas
    except ImportError as e:
        raise ImportError("this needs pandas (Debian: apt-get install python3-pandas); the "
                          "records without it: result='records', Result.metrics_record()") from e
    return pandas


def table(results, pandas=False):
    """Many Results (simulate_many's) as one metrics table: a list of ``metrics_record()``
    dicts, or a DataFrame with ``pandas=True``."""
    rows = [r.metrics_record() for r in results]
    return _pandas().DataFrame(rows) if pandas else rows


def _sets_list(sets):
    """["key=value", ...] from a dict of keys or a list of "key=value"."""
    return _split_config(sets, {})[1] if isinstance(sets, dict) else [str(a) for a in sets]


class Result:
    """One simulation: a NumPy array per column of timeseries.csv (``t``, ``q1``, ``e1``,
    ``tau1``, ``s1``, ``W1``, ... up to the arm's last joint; read-only views into the run's
    memory, no copy, except the errors ``e1`` ..., which are computed as the CSV computes them),
    the per-joint series as (N, n) arrays (``q``, ``qd`` = q_d, ``dq``, ``dqd``, ``tau``, ``s``,
    ``taud``, ``W``; ``e`` computed), ``num_joints``, ``metrics`` and ``solver`` as in
    metrics.json, ``ok``, ``status``, ``message`` and ``warnings``.

    ``metrics_json`` is the text ``smclab simulate`` writes to metrics.json for the same
    configuration, byte for byte.
    """

    _MATRICES = ("q", "qd", "dq", "dqd", "tau", "s", "taud", "W")

    def __init__(self, run):
        self._run = run
        self._json = None

    def __getattr__(self, name):
        if name in self._MATRICES and self._run.kept == "all":
            return self._run.matrix(name)
        if name == "e" and self._run.kept == "all":
            return self._run.matrix("qd") - self._run.matrix("q")
        if name.startswith("_"):
            raise AttributeError(name)
        cols = self._run.columns
        if name in cols:
            return self._run.column(name)
        if self._run.kept != "all":
            raise AttributeError("Result has no attribute %r: this sweep kept %s (simulate_many's "
                                 "keep)" % (name, "the columns " + ", ".join(cols) if cols
                                            else "metrics only"))
        raise AttributeError("Result has no attribute %r (columns: %s)"
                             % (name, ", ".join(cols)))

    def __dir__(self):
        return sorted(set(list(super().__dir__()) + list(self._run.columns)
                          + list(self._MATRICES) + ["e"]))

    @property
    def num_joints(self):
        """The arm's number of joints n (2 for the paper's arm)."""
        return self._run.num_joints

    def __len__(self):
        return self._run.size

    def __repr__(self):
        return "<smclab.Result %s: %s, %d rows>" % (self._run.controller, self.status, len(self))

    @property
    def ok(self):
        """True when the run reached sim.T (status "ok")."""
        return self._run.ok

    @property
    def status(self):
        """"ok", or why the run ended early ("solver-failure", "blow-up", "zeno", ...)."""
        return self._run.status

    @property
    def message(self):
        """The reason when the run failed, with the time; empty when ok."""
        return self._run.message

    @property
    def warnings(self):
        """Keys set that the controller does not use (as simulate prints them)."""
        return list(self._run.warnings)

    @property
    def metrics_json(self):
        return self._run.metrics_json

    def _parsed(self):
        if self._json is None:
            self._json = _json.loads(self._run.metrics_json)
        return self._json

    @property
    def metrics(self):
        """The metrics of metrics.json: per joint (``joint1``, ``joint2``: rms, rms_window,
        tv_per_s, hf_ratio, ...), the window, effort; None when the run has fewer than 2 rows."""
        return self._parsed()["metrics"]

    @property
    def solver(self):
        """The solver's method, mode and counters (steps, rhs_evals, events, restarts, ...)."""
        return self._parsed()["solver"]

    @property
    def config(self):
        """Every configuration key of the run: ``{key: {"value", "origin"}}``."""
        if self._run.kept != "all":
            raise AttributeError("this Result kept metrics only (simulate_many's keep): no "
                                 "configuration record")
        return self._parsed()["config"]

    def columns(self):
        """Every column as a dict of arrays, in timeseries.csv's order."""
        return {c: getattr(self, c) for c in self._run.columns}

    def to_pandas(self):
        """The columns as a pandas DataFrame (needs Debian's python3-pandas), indexed by row."""
        return _pandas().DataFrame(self.columns())

    def metrics_record(self):
        """One flat dict of the run: status, the per-joint metrics as ``rms1``, ``rms2``,
        ``tv_per_s1``, ... (bench_runs.csv's names), effort and the solver's counters."""
        rec = {"controller": self._run.controller, "ok": self.ok, "status": self.status}
        m = self.metrics or {}
        for j in range(1, self.num_joints + 1):
            for k, v in (m.get("joint%d" % j) or {}).items():
                rec["%s%d" % (k, j)] = v
        for k, v in m.items():
            if not k.startswith("joint") and isinstance(v, (int, float)):
                rec[k] = v
        for k, v in self.solver.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                rec["solver_" + k] = v
        return rec


def _python_words(fn):
    """Re-raises the library's ValueError in Python's words: a command-line option becomes the
    keyword it is here (``--w-effort 2e9:`` -> ``w_effort=2e9:``, ``'--controller'`` ->
    ``controller``), and a pointer to ``smclab ... --help`` the function that lists the same."""
    import functools
    import re

    hints = ((r" \(smclab simulate --help lists every key\)", " (smclab.keys() lists every key)"),
             (r" \(smclab tune --help\)", " (smclab.tune_fields() lists the keywords)"),
             (r" \(smclab list\)", " (smclab.presets())"),
             (r" \(smclab \w+ --help\)", ""),
             (r"key '--([a-z][a-z0-9-]*)' = ", lambda m: m.group(1).replace("-", "_") + "="),
             (r"--([a-z][a-z0-9-]*) ('[^']*'|\S+):",
              lambda m: "%s=%s:" % (m.group(1).replace("-", "_"), m.group(2))),
             (r"--([a-z][a-z0-9-]*)", lambda m: m.group(1).replace("-", "_")))

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except ValueError as e:
            text = str(e)
            for pattern, repl in hints:
                text = re.sub(pattern, repl, text)
            if text == str(e):
                raise
            raise ValueError(text) from None
    return wrapper


class Param:
    """A parameter of a Python law (docs/laws.md): its default, and — to let ``tune`` search
    it — gene bounds ``lo``, ``hi`` (on a log scale with ``log=True``). ``per_joint`` parameters
    take one value for every joint or one per joint (the law receives an array of n values);
    the others one number. Its key is ``<law name>.<parameter>`` (``my-pd.Kp``)."""

    def __init__(self, default, lo=None, hi=None, log=False, per_joint=True, unit="-", help=""):
        if (lo is None) != (hi is None):
            raise ValueError("Param: give both lo and hi (gene bounds) or neither")
        self.default, self.lo, self.hi, self.log = float(default), lo, hi, bool(log)
        self.per_joint, self.unit, self.help = bool(per_joint), str(unit), str(help)

    def __repr__(self):
        return "Param(%r, lo=%r, hi=%r, log=%r, per_joint=%r)" % (
            self.default, self.lo, self.hi, self.log, self.per_joint)


class Law:
    """Base class of a control law written in Python (optional: any class with the same
    attributes will do). ``smclab`` builds one per run as ``YourLaw(joints, **params)`` — each
    declared ``Param`` by name, an array of ``joints`` values for a per-joint one — and calls

        tau = law(t, q, qd, ref)                 # num_states == 0
        tau, xdot = law(t, q, qd, ref, x)        # num_states > 0: x integrated with the loop

    with ``q``, ``qd`` and ``ref.q``, ``ref.qd``, ``ref.qdd`` NumPy arrays of n values. Optional:
    ``initial_states()`` (x(0), zeros by default) and ``surface(t, q, qd, ref)`` (what the
    metrics call s; ``(ref.qd - qd) + (ref.q - q)`` by default). Each call takes the GIL."""

    params = {}
    num_states = 0

    def __init__(self, joints, **params):
        self.joints = joints
        for k, v in params.items():
            setattr(self, k, v)


_LAWS = {}  # id(law object) -> [(object, name), ...]: what register_law made of it, kept alive


def _law_name(obj):
    name = getattr(obj, "__name__", type(obj).__name__)
    base = "py-" + "".join(c if c.isalnum() else "-" for c in name.lower()).strip("-")
    taken = {p["name"] for p in _core.presets()}
    kind, k = base, 2
    while kind in taken:
        kind, k = "%s-%d" % (base, k), k + 1
    return kind


def register_law(law, name=None, summary=None):
    """Registers a control law written in Python: a ``Law`` class (or any class like it) or a
    plain callable ``tau = law(t, q, qd, ref)``. Afterwards ``name`` (default ``py-<its name>``)
    is a preset like ``"nnbsmc"``: ``simulate``, ``simulate_many``, ``tune`` (its ``Param``s with
    bounds are the genes) and ``bench`` suites take it, its keys are ``name.param``. Returns the
    name. Registering the same object again without a name returns its first name;
    ``simulate(controller=law)`` registers it on first use. A name is registered once per
    process: another law under a taken name raises ValueError."""
    known = [k for (obj, k) in _LAWS.get(id(law), []) if obj is law]
    if known and (name is None or name in known):
        return name or known[0]
    kind = name or _law_name(law)
    params = getattr(law, "params", {}) if isinstance(law, type) else {}
    rows = []
    for pname, p in params.items():
        if not isinstance(p, Param):
            p = Param(p)
        rows.append((pname, p.default, p.unit, p.help, p.per_joint,
                     None if p.lo is None else float(p.lo), None if p.hi is None else float(p.hi),
                     p.log))
    if isinstance(law, type):
        factory = lambda joints, **values: law(joints, **values)  # noqa: E731
    elif callable(law):
        factory = lambda joints: law  # noqa: E731
    else:
        raise TypeError("register_law: a %s is neither a law class nor a callable"
                        % type(law).__name__)
    doc = (summary or (law.__doc__ or "").strip().split("\n")[0] or "a control law from Python")
    _core.register_law(kind, doc, factory, rows, doc + " (Python)")
    _LAWS.setdefault(id(law), []).append((law, kind))
    return kind


def _preset(controller):
    """A preset name, registering a Python law given in its place."""
    return controller if isinstance(controller, str) else register_law(controller)


@_python_words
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


@_python_words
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
        threads = _os.cpu_count() or 1
    limit = 1000000 if max_runs is None else int(max_runs)
    return [Result(r) for r in _core.simulate_many(requests, int(threads), keep, limit)]


@_python_words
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
    """The keywords ``tune`` or ``bench`` takes (``study``), as the command's options: each a
    dict of ``name``, ``kind`` ("value", "list", "flag"), ``help`` and ``default`` (JSON)."""
    return list(_core.fields(study))


def tune_fields():
    """The names ``tune`` takes as keywords: smclab tune's options, ``-`` as ``_``."""
    return list(_core.tune_fields())


def _read_gains(path):
    """The keys of a gains INI as ``{"controller.Kv": "50,60", ...}`` and its comment lines."""
    parser = _configparser.ConfigParser(interpolation=None, comment_prefixes=("#",))
    parser.optionxform = str
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    parser.read_string(text)
    gains = {}
    for section in parser.sections():
        for k, v in parser.items(section):
            gains["%s.%s" % (section, k)] = v
    comments = [line[1:].strip() for line in text.splitlines() if line.startswith("#")]
    return gains, comments


@_python_words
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
        if res["written"]:
            res["gains"], res["comments"] = _read_gains(res["gains_path"])
            res["values"] = _numeric_gains(res["gains"])
            with open(res["history_path"], encoding="utf-8") as f:
                res["history"] = _json.load(f)
            if res.get("front_csv"):
                with open(res["front_csv"], encoding="utf-8") as f:
                    res["front"] = _records(f.read())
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


@_python_words
def problem(controller, **options):
    """The tuning problem ``tune`` would solve for ``controller`` with these options (the same
    keywords: ``sets``, ``config``, ``bound``, ``train_seeds``, ``scenarios``, ``objectives``,
    ``w_chatter``, ``threads`` ...), as a ``Problem`` for scipy.optimize, pygmo or a loop of
    your own."""
    request = _request_json("tune", dict(options, controller=_preset(controller), out="problem.ini"))
    return Problem(_core.problem(request))


@_python_words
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


@_python_words
def reproduce(out="results/paper", seeds=20, retune=False, plots=True, sets=None, threads=None,
              max_runs=None, progress=None):
    """The paper's reproduction, as ``smclab reproduce`` (docs/reproduce.md):
    writes table3.md/.csv, report.md, the practical tables, series/ and the figures under
    ``out`` and returns table3.md's text."""
    opt = _core.ReproduceOptions()
    opt.out = _os.fspath(out)
    opt.seeds = int(seeds)
    opt.retune = bool(retune)
    opt.plots = bool(plots)
    if sets is not None:
        opt.sets = _sets_list(sets)
    opt.threads = int(threads) if threads else (_os.cpu_count() or 1)
    if max_runs is not None:
        opt.max_runs = int(max_runs)
    return _core.reproduce(opt, progress)


class Loop:
    """The closed loop of a configuration as functions (docs/python.md, "The loop as a
    function"): ``z' = rhs(t, z)`` with ``z = [q, qd, x]`` (``state_names``; x the controller's
    own states), ``z0``, ``jacobian(t, z)`` (central differences), ``linearize(t, z)`` and the
    arm's ``model(t, q, qd)`` (M, C(q, qd) qd, g at the masses of time t).

    ``rhs`` is the simulator's right-hand side, with its discrete state taken from (t, z): the
    disturbance interval and mass piece holding t, every exact sign the sign of its switch value
    at z. It jumps at ``breakpoints`` (in t) and where a switch value crosses zero (``events``:
    solve_ivp event functions, one per exact sign). smclab's own integration never steps across
    either; integrate between breakpoints and stop at events to do the same."""

    def __init__(self, core):
        self._core = core
        self.num_states, self.num_joints = core.num_states, core.num_joints
        self.state_names = list(core.state_names)
        self.switch_names = list(core.switch_names)
        self.t_final, self.dt_out = core.t_final, core.dt_out
        self.rtol, self.atol = core.tolerances
        self.breakpoints = list(core.breakpoints)
        self.events = []
        for i, name in enumerate(self.switch_names):
            def event(t, z, _i=i):
                return core.switch_values(t, z)[_i]
            event.__name__ = name
            self.events.append(event)

    @property
    def z0(self):
        """The initial state [q(0), qd(0), x(0)]."""
        return self._core.z0

    def rhs(self, t, z):
        """dz/dt at (t, z), a NumPy array (NaN when not finite)."""
        return self._core.rhs(float(t), z)

    def __call__(self, t, z):
        return self.rhs(t, z)

    def jacobian(self, t, z):
        """d rhs / dz at (t, z) by central differences (an (N, N) array)."""
        return self._core.jacobian(float(t), z)

    def switch_values(self, t, z):
        """The values whose signs the exact switches take (``switch_names``: s_j, dq_j)."""
        return self._core.switch_values(float(t), z)

    def linearize(self, t, z):
        """(A, B, C, D) of the loop linearised at (t, z): A = d rhs/dz, B = d rhs/d tau_ext for a
        joint torque added to the plant's, C picks q, D = 0 — python-control's ``ss(A, B, C, D)``
        or scipy.signal's ``StateSpace``."""
        import numpy as np
        A = self.jacobian(t, z)
        B = self._core.input_matrix(float(t), z)
        C = np.zeros((self.num_joints, self.num_states))
        C[:, :self.num_joints] = np.eye(self.num_joints)
        return A, B, C, np.zeros((self.num_joints, self.num_joints))

    def model(self, t, q, qd):
        """The arm at (q, qd) with the masses of time t: ``{"M", "Cqd", "g"}``."""
        return self._core.model(float(t), q, qd)

    def segments(self, t_end=None):
        """[(t0, t1), ...]: the intervals between breakpoints up to t_end (default sim.T)."""
        t_end = self.t_final if t_end is None else float(t_end)
        edges = [0.0] + [b for b in self.breakpoints if b < t_end] + [t_end]
        return list(zip(edges[:-1], edges[1:]))


@_python_words
def closed_loop(controller, config=None, **overrides):
    """The closed loop of ``controller`` with ``config`` (as ``simulate`` takes them) as
    functions: a ``Loop``. Refused (ValueError) for sim.mode = sampled."""
    files, sets = _split_config(config, overrides)
    return Loop(_core.closed_loop(_preset(controller), files, sets))


class _LoadedRun:
    """A simulate output folder (timeseries.csv, metrics.json) behind Result's interface."""

    def __init__(self, folder):
        import numpy as np
        with open(_os.path.join(folder, "metrics.json"), encoding="utf-8") as f:
            self.metrics_json = f.read()
        meta = _json.loads(self.metrics_json)
        path = _os.path.join(folder, "timeseries.csv")
        with open(path, encoding="utf-8") as f:
            header = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        self._cols = {name: np.ascontiguousarray(data[:, i]) for i, name in enumerate(header)}
        for a in self._cols.values():
            a.setflags(write=False)
        self.columns = header
        self.size = data.shape[0]
        self.num_joints = sum(1 for c in header if c[:1] == "q" and c[1:].isdigit())
        self.ok, self.status, self.message = meta["ok"], meta["status"], meta["message"]
        self.warnings = meta.get("warnings", [])
        self.controller = meta.get("config", {}).get("controller.preset", {}).get("value", "")
        self.kept = "all"

    def column(self, name):
        if name not in self._cols:
            raise KeyError("no column '%s' (columns: %s)" % (name, ", ".join(self.columns)))
        return self._cols[name]

    def matrix(self, name):
        import numpy as np
        cols = ["%s%d" % (name, j) for j in range(1, self.num_joints + 1)]
        if not all(c in self._cols for c in cols):
            return None
        return np.column_stack([self._cols[c] for c in cols])


def load(path):
    """Reads a command's output back into the objects the Python calls return:

    - a ``simulate`` folder (timeseries.csv + metrics.json): a ``Result``;
    - a gains file of ``tune`` (``g.ini``, its ``.history.json`` and, for NSGA-II, its
      ``.pareto.csv`` beside it): tune's dict (``gains``, ``values``, ``comments``, ``history``,
      ``verdict``, ``front``);
    - a ``bench`` folder: ``{"runs", "summary", "markdown"}`` (bench(result="records"));
    - a ``workprec`` folder: ``{"points", "markdown"}``;
    - a ``reproduce`` folder: ``{"table3", "practical", "practical_comparison",
      "practical_fronts", "table3_md", "report"}`` (the tables as records).
    """
    path = _os.fspath(path)
    join = _os.path.join

    def text(p):
        with open(p, encoding="utf-8") as f:
            return f.read()

    if _os.path.isfile(path):
        gains, comments = _read_gains(path)
        out = {"gains": gains, "values": _numeric_gains(gains), "comments": comments,
               "gains_path": path}
        stem = path[:-4] if path.endswith(".ini") else path
        hist = stem + ".history.json"
        if _os.path.exists(hist):
            out["history"] = _json.loads(text(hist))
            h = out["history"]
            verdict = h.get("result", {}).get("verdict", h.get("verdict"))
            if verdict is not None:
                out["verdict"] = verdict
        if _os.path.exists(stem + ".pareto.csv"):
            out["front"] = _records(text(stem + ".pareto.csv"))
        return out
    if not _os.path.isdir(path):
        raise FileNotFoundError("load: '%s' is neither a gains file nor an output folder" % path)
    if _os.path.exists(join(path, "metrics.json")):
        return Result(_LoadedRun(path))
    if _os.path.exists(join(path, "bench_runs.csv")):
        return {"runs": _records(text(join(path, "bench_runs.csv"))),
                "summary": _records(text(join(path, "bench.csv"))),
                "markdown": text(join(path, "bench.md"))}
    if _os.path.exists(join(path, "workprec.csv")):
        return {"points": _records(text(join(path, "workprec.csv"))),
                "markdown": text(join(path, "workprec.md"))}
    if _os.path.exists(join(path, "table3.csv")):
        out = {"table3": _records(text(join(path, "table3.csv"))),
               "table3_md": text(join(path, "table3.md")), "report": text(join(path, "report.md"))}
        for name in ("practical", "practical_comparison", "practical_fronts"):
            if _os.path.exists(join(path, name + ".csv")):
                out[name] = _records(text(join(path, name + ".csv")))
        return out
    raise ValueError("load: '%s' holds no smclab output (metrics.json, bench_runs.csv, "
                     "workprec.csv or table3.csv)" % path)


def data_path(path):
    """A file of smclab's data folder ("data/gains/nnbtsmc.ini") wherever it is: as given from
    the working folder, else in the source tree this build came from, else in an installed
    smclab (<prefix>/share/smclab) — what the commands do with such paths."""
    found = _core.data_path(_os.fspath(path))
    if not _os.path.exists(found):
        raise FileNotFoundError("data_path: '%s' is not in the working folder, the source tree or "
                                "the installed data" % path)
    return found


def robot(path):
    """An n-joint arm's model from a DH table (.ini, docs/robots.md) or a URDF (.urdf).

    The result has ``num_joints``, ``name``, ``joint_names`` and, each returning NumPy arrays,
    ``mass_matrix(q)`` (M, the rotors' reflected inertia included), ``coriolis(q, qd)`` (the
    vector C(q, qd) qd), ``gravity(q)`` (the torque that holds the arm still, as the Robotics
    Toolbox's gravload), ``friction(qd)`` and ``forward_dynamics(q, qd, tau)`` — the same
    recursions as the C++ library. A bad file raises ValueError naming the key.
    """
    return _core.robot(_os.fspath(path))
