"""The closed loop as a function (docs/python.md): its right-hand side, Jacobian and
linearisation for scipy."""

from . import _core
from ._laws import _preset
from ._util import _split_config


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


def closed_loop(controller, config=None, **overrides):
    """The closed loop of ``controller`` with ``config`` (as ``simulate`` takes them) as
    functions: a ``Loop``. Refused (ValueError) for sim.mode = sampled."""
    files, sets = _split_config(config, overrides)
    return Loop(_core.closed_loop(_preset(controller), files, sets))
