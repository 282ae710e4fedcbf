"""Control laws written in Python: their parameters, their base class and their registration
in the library's law registry (docs/laws.md)."""

from . import _core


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
