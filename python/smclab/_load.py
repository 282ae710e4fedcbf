"""A command's output folder, or a gains file, read back as the records Python's calls return."""

import configparser as _configparser
import json as _json
import os as _os

from ._result import Result
from ._util import _numeric_gains, _records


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
