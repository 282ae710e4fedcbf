"""Values to text and back: the helpers every part of the package shares."""

import numbers as _numbers
import os as _os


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
