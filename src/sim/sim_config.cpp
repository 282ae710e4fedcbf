#include <cmath>
#include <sstream>

#include "smclab/core/error.hpp"
#include "smclab/sim/options.hpp"

namespace smclab::sim {

using core::ConfigError;
using core::Range;

namespace {
template <typename T>
std::string Str(T x) {
  std::ostringstream os;
  os << x;
  return os.str();
}
bool Fail(std::string* why, OptionViolation* violation, const std::string& key,
          const std::string& value, const std::string& allowed) {
  if (why) *why = "key '" + key + "' = '" + value + "': " + allowed;
  if (violation) *violation = {key, value, allowed};
  return false;
}
}  // namespace

bool SolverOptions::IsValid(std::string* why, OptionViolation* violation) const {
  if (!(rtol >= kMinRtol && rtol < 1.0)) {  // below: unmeetable in double precision
    return Fail(why, violation, "solver.rtol", Str(rtol),
                "must be in [1e-14, 1) (below 1e-14 no method can meet it in double precision)");
  }
  if (!(atol > 0.0) || !std::isfinite(atol)) {
    return Fail(why, violation, "solver.atol", Str(atol), "must be a finite number > 0");
  }
  if (!(max_step >= 0.0) || !std::isfinite(max_step)) {
    return Fail(why, violation, "solver.max_step", Str(max_step), "must be >= 0 (0 = no limit)");
  }
  if (max_steps < 1)
    return Fail(why, violation, "solver.max_steps", Str(max_steps), "must be >= 1");
  if (!(fixed_step > 0.0) || !std::isfinite(fixed_step)) {
    return Fail(why, violation, "solver.h", Str(fixed_step), "must be a finite number > 0");
  }
  // auto hands max_order to its BDF side.
  const int cap =
      (method == Method::kBdf || method == Method::kAuto) ? 5 : (method == Method::kAdams ? 12 : 0);
  if (max_order < 0 || max_order > cap) {
    if (!is_cvode() && method != Method::kAuto) {
      return Fail(why, violation, "solver.max_order", Str(max_order),
                  std::string("is a CVODE option; must be 0 for ") + ToString(method));
    }
    return Fail(why, violation, "solver.max_order", Str(max_order),
                "must be in [0, " + Str(cap) + "] for " + ToString(method) + " (0 = default)");
  }
  return true;
}

bool SimOptions::IsValid(std::string* why, OptionViolation* violation) const {
  if (!(t_final > 0.0) || !(t_final <= 1e6)) {
    return Fail(why, violation, "sim.T", Str(t_final), "must be in (0, 1e6]");
  }
  if (!(dt_out > 0.0) || !(dt_out <= t_final)) {
    return Fail(why, violation, "sim.dt_out", Str(dt_out), "must be in (0, sim.T]");
  }
  if (t_final / dt_out > max_rows) {
    return Fail(why, violation, "sim.dt_out", Str(dt_out),
                "gives " + Str(t_final / dt_out) + " output rows (about " +
                    Str(t_final / dt_out * 152.0 / 1e9) + " GB in memory), past sim.max_rows = " +
                    Str(max_rows) + "; use a coarser grid or raise sim.max_rows");
  }
  if (mode == Mode::kSampled && (!(Ts > 0.0) || !(Ts <= t_final))) {
    return Fail(why, violation, "sim.Ts", Str(Ts), "must be in (0, sim.T]");
  }
  if (mode == Mode::kSampled && t_final / Ts > max_restarts) {
    return Fail(why, violation, "sim.Ts", Str(Ts),
                "gives " + Str(t_final / Ts) +
                    " controller samples (each a solver restart), past sim.max_restarts = " +
                    Str(max_restarts) + "; use a longer sample time or raise sim.max_restarts");
  }
  if (!(blowup > 0.0) || !std::isfinite(blowup)) {
    return Fail(why, violation, "sim.blowup", Str(blowup), "must be a finite number > 0");
  }
  if (!(guard.hysteresis >= 0.0) || !std::isfinite(guard.hysteresis)) {
    return Fail(why, violation, "switch.hysteresis", Str(guard.hysteresis),
                "must be a finite number >= 0");
  }
  if (!(guard.dwell >= 0.0) || !std::isfinite(guard.dwell)) {
    return Fail(why, violation, "switch.dwell", Str(guard.dwell), "must be a finite number >= 0");
  }
  if (guard.max_events < 0) {
    return Fail(why, violation, "switch.max_events", Str(guard.max_events), "must be >= 0");
  }
  if (guard.zeno_events < 0 || guard.zeno_events > 10000000) {
    return Fail(why, violation, "switch.zeno_events", Str(guard.zeno_events),
                "must be in [0, 10000000]");
  }
  if (!(guard.zeno_window > 0.0) || !std::isfinite(guard.zeno_window)) {
    return Fail(why, violation, "switch.zeno_window", Str(guard.zeno_window),
                "must be a finite number > 0");
  }
  return solver.IsValid(why, violation);
}

void RegisterSimParams(core::ParamRegistry* r) {
  r->Add({"sim.T", "20", "s", "simulated time (paper: 20 s)"});
  r->Add({"sim.dt_out", "1e-3", "s", "output grid spacing; metrics are computed on this grid"});
  r->Add({"sim.mode", "continuous", "-",
          "continuous (controller inside the ODE) | sampled (controller at sim.Ts, zero-order "
          "hold, discrete adaptation)"});
  r->Add({"sim.Ts", "1e-3", "s", "controller sample time for sim.mode=sampled"});
  r->Add({"sim.blowup", "1e6", "-", "a state entry beyond +-blowup ends the run as failed"});
  r->Add({"sim.max_rows", "2e7", "-",
          "largest sim.T/sim.dt_out (a row is 152 B in memory: about 3 GB); refused before work"});
  r->Add({"sim.max_restarts", "2e7", "-",
          "largest number of scheduled solver restarts, sim.T/sim.Ts and sim.T*noise.rate"});
  r->Add({"solver.method", "auto", "-",
          "auto (ARKODE explicit Dormand-Prince 5(4), CVODE BDF while stiff, switched within a "
          "run) | CVODE: bdf (stiff: Newton, dense LU) | adams (non-stiff) | ARKODE: erk "
          "(Dormand-Prince 5(4)); Boost.Odeint peers for comparison: dopri5 | rosenbrock4 "
          "(stiff) | rk4 (fixed step solver.h)"});
  r->Add({"solver.rtol", "1e-6", "-", "relative tolerance (not used by rk4)"});
  r->Add({"solver.atol", "1e-8", "-", "absolute tolerance, every state (not used by rk4)"});
  r->Add({"solver.h", "1e-4", "s", "fixed step of solver.method=rk4"});
  r->Add({"solver.erk_table", "dormand-prince", "-",
          "explicit table of erk and of auto's explicit side: dormand-prince (5(4)) | "
          "bogacki-shampine (3(2): cheaper for a 1 kHz sampled-data loop)"});
  r->Add({"solver.linear", "eigen-lu", "-",
          "BDF's Newton solve: eigen-lu (Eigen's blocked LU) | dense (SUNDIALS' SUNLinSol_Dense, "
          "unblocked, in place: the cheaper, docs/speed.md)"});
  r->Add({"solver.max_step", "0", "s", "largest internal step (0 = no limit)"});
  r->Add({"solver.max_steps", "5000", "-", "largest number of steps between two outputs"});
  r->Add({"solver.max_order", "0", "-", "largest method order (0 = CVODE default)"});
  r->Add({"switch.mode", "filippov", "-",
          "exact robust sign: filippov (slides on s_i = 0 with the equivalent control; events at "
          "entry and exit only) | hysteresis (a relay with band switch.hysteresis and "
          "switch.dwell; chatters at a rate the band sets)"});
  r->Add({"switch.hysteresis", "1e-3", "rad/s",
          "switch.mode=hysteresis: band delta of the exact robust sign"});
  r->Add({"switch.dwell", "0", "s",
          "switch.mode=hysteresis: minimum time between two flips of the exact robust sign"});
  r->Add({"switch.max_events", "200000", "-",
          "event budget; past it the run fails (Zeno guard); 0 = no budget"});
  r->Add({"switch.zeno_events", "1000", "-",
          "switch.mode=filippov: the run fails (zeno) when more events than this fall within "
          "switch.zeno_window, an accumulation point (0 = off)"});
  r->Add({"switch.zeno_window", "1e-2", "s", "window of switch.zeno_events"});
}

SimOptions SimOptionsFromConfig(const core::Config& c) {
  SimOptions o;
  o.t_final = c.GetDouble("sim.T", Range{0.0, 1e6, true, false});
  o.dt_out = c.GetDouble("sim.dt_out", Range::Positive());
  o.mode = core::ParseName(kSimModeNames, "sim.mode", c.GetString("sim.mode"));
  o.Ts = c.GetDouble("sim.Ts", Range::Positive());
  o.blowup = c.GetDouble("sim.blowup", Range::Positive());
  o.max_rows = c.GetDouble("sim.max_rows", Range{1.0, 1e12, false, false});
  o.max_restarts = c.GetDouble("sim.max_restarts", Range{1.0, 1e12, false, false});
  o.solver.method = core::ParseName(kMethodNames, "solver.method", c.GetString("solver.method"));
  o.solver.fixed_step = c.GetDouble("solver.h", Range::Positive());
  o.solver.erk_table =
      core::ParseName(kErkTableNames, "solver.erk_table", c.GetString("solver.erk_table"));
  o.solver.linear =
      core::ParseName(kLinearSolverNames, "solver.linear", c.GetString("solver.linear"));
  o.solver.rtol = c.GetDouble("solver.rtol", Range{kMinRtol, 1.0, false, true});
  o.solver.atol = c.GetDouble("solver.atol", Range::Positive());
  o.solver.max_step = c.GetDouble("solver.max_step", Range::NonNegative());
  o.solver.max_steps = c.GetInt("solver.max_steps", 1, 100000000);
  o.solver.max_order = c.GetInt("solver.max_order", 0, 12);
  o.guard.mode = core::ParseName(kSwitchModeNames, "switch.mode", c.GetString("switch.mode"));
  o.guard.hysteresis = c.GetDouble("switch.hysteresis", Range::NonNegative());
  o.guard.dwell = c.GetDouble("switch.dwell", Range::NonNegative());
  o.guard.max_events = c.GetInt("switch.max_events", 0, 2000000000);
  o.guard.zeno_events = c.GetInt("switch.zeno_events", 0, 10000000);
  o.guard.zeno_window = c.GetDouble("switch.zeno_window", Range{0.0, 1e6, true, false});
  std::string why;
  OptionViolation v;
  if (!o.IsValid(&why, &v)) {
    // Echo what was typed (1e-6), not the parsed number as it prints (1e-06).
    throw core::ConfigError(v.key, c.values().count(v.key) ? c.GetString(v.key) : v.value,
                            v.allowed);
  }
  return o;
}

}  // namespace smclab::sim
