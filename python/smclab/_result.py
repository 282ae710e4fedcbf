"""One simulation's result: its columns as NumPy views, its metrics and solver record."""

import json as _json

from ._util import _pandas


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
        ``tv_per_s1``, ... (bench_runs.csv's names), effort, an arm's task-space metrics as
        ``task_position_rms``, ... and the solver's counters."""
        rec = {"controller": self._run.controller, "ok": self.ok, "status": self.status}
        m = self.metrics or {}
        for j in range(1, self.num_joints + 1):
            for k, v in (m.get("joint%d" % j) or {}).items():
                rec["%s%d" % (k, j)] = v
        for k, v in m.items():
            if not k.startswith("joint") and isinstance(v, (int, float)):
                rec[k] = v
        for k, v in (m.get("task") or {}).items():
            rec["task_" + k] = v
        for k, v in self.solver.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                rec["solver_" + k] = v
        return rec
