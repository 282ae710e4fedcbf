#include "run_guards.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace smclab::sim {

namespace {
/// Consecutive events this close in time (relative) with no progress count towards Zeno.
constexpr double kZenoTol = 1e-12;
constexpr int kZenoCount = 100;
/// plant.joint_limits = enforce: a joint this close to its limit (relative to max(1, |limit|))
/// is at it [rad]: the limit's root is located to within the integrator's time tolerance.
constexpr double kAtStopTol = 1e-8;
}  // namespace

std::string AtTime(double t) {
  std::ostringstream os;
  os.precision(10);
  os << " at t = " << t << " s";
  return os.str();
}

std::string StateName(const ClosedLoop& loop, int i) {
  const int n = loop.num_joints();
  const std::string k = "state " + std::to_string(i);
  if (i < n) return k + " (q" + std::to_string(i + 1) + ": " + loop.scenario().JointLabel(i) + ")";
  if (i < 2 * n) {
    return k + " (qd" + std::to_string(i - n + 1) + ": the velocity of " +
           loop.scenario().JointLabel(i - n) + ")";
  }
  return k + " (the controller's state " + std::to_string(i - 2 * n + 1) + ")";
}

EventGuard::EventGuard(const SwitchGuard& guard, bool watch_accumulation)
    : guard_(guard), last_event_t_(-std::numeric_limits<double>::infinity()) {
  if (watch_accumulation && guard.zeno_events > 0) {
    ring_.assign(static_cast<std::size_t>(guard.zeno_events),
                 -std::numeric_limits<double>::infinity());
  }
}

bool EventGuard::Count(double t, long events, IntegrationSummary* sum) {
  if (t - last_event_t_ <= kZenoTol * std::max(1.0, std::abs(t))) {
    if (++zeno_run_ > kZenoCount) {
      sum->status = RunStatus::kZeno;
      sum->message = "Zeno: " + std::to_string(zeno_run_) + " sign flips with no progress in time" +
                     AtTime(t) + " (set switch.hysteresis > 0 or switch.dwell > 0)";
      return false;
    }
  } else {
    zeno_run_ = 0;
  }
  last_event_t_ = t;
  if (!ring_.empty()) {
    // Accumulation: the flips of a Zeno point (e.g. the terminal surface at e = 0 with φ < 1/2,
    // whose sliding motion needs unbounded torque) crowd into ever shorter intervals.
    const std::size_t k = static_cast<std::size_t>(events - 1) % ring_.size();
    const double oldest = ring_[k];
    ring_[k] = t;
    if (events > static_cast<long>(ring_.size()) && t - oldest <= guard_.zeno_window) {
      sum->status = RunStatus::kZeno;
      std::ostringstream os;
      os << "Zeno: more than switch.zeno_events = " << guard_.zeno_events
         << " sign flips within switch.zeno_window = " << guard_.zeno_window << " s" << AtTime(t)
         << " (an accumulation point: the switching law cannot be resolved in continuous time)";
      sum->message = os.str();
      return false;
    }
  }
  if (guard_.max_events > 0 && events > guard_.max_events) {
    sum->status = RunStatus::kEventBudget;
    sum->message = "more than switch.max_events = " + std::to_string(guard_.max_events) +
                   " sign flips" + AtTime(t) + " (chattering; widen switch.hysteresis or dwell)";
    return false;
  }
  return true;
}

JointStops::JointStops(const ClosedLoop& loop)
    : loop_(loop),
      sc_(loop.scenario()),
      enforce_(sc_.joint_limits == plant::JointLimitMode::kEnforce) {
  if (sc_.joint_limits == plant::JointLimitMode::kWarn) return;
  for (int j = 0; j < loop.num_joints() && j < sc_.q_min.size() && j < sc_.q_max.size(); ++j) {
    if (std::isfinite(sc_.q_min[j]) || std::isfinite(sc_.q_max[j])) joint_.push_back(j);
  }
}

double JointStops::Release(int j, double t, const double* z, const SegmentState& seg) const {
  const double f = loop_.StopTorque(j, t, z, seg);
  const double s = seg.stop[static_cast<std::size_t>(j)];
  return s * f + (loop_.IsHeld(CoulombOf(j)) ? loop_.CoulombLimit(j, f) : 0.0);
}

void JointStops::Fill(double t, const double* z, const SegmentState& seg, double* g) const {
  for (std::size_t k = 0; k < joint_.size(); ++k) {
    const int j = joint_[k];
    g[k] = seg.stop[static_cast<std::size_t>(j)] != 0
               ? Release(j, t, z, seg)
               : std::min(z[j] - sc_.q_min[j], sc_.q_max[j] - z[j]);
  }
}

int JointStops::Settle(const int* found, double t, double* z, SegmentState* seg) const {
  if (!enforce_) return 0;
  const int n = loop_.num_joints();
  int changes = 0;
  bool impact = false;
  plant::JointFlags arrived{};  // put on a stop at rest here: no event unless it stays
  std::vector<bool> moved(joint_.size(), false);  // put on a stop with an impact here
  const auto root = [&](std::size_t k) { return found != nullptr && found[k] != 0; };
  for (std::size_t k = 0; k < joint_.size(); ++k) {
    const int j = joint_[k];
    auto& side = seg->stop[static_cast<std::size_t>(j)];
    if (side != 0) continue;
    // A root is located to within the integrator's time tolerance: the joint is at most this
    // far from its limit on either side.
    const auto near = [](double lim) { return kAtStopTol * std::max(1.0, std::abs(lim)); };
    const double lo = sc_.q_min[j], hi = sc_.q_max[j];
    signed char s = (std::isfinite(hi) && z[j] >= hi - near(hi))   ? 1
                    : (std::isfinite(lo) && z[j] <= lo + near(lo)) ? -1
                                                                   : 0;
    if (s == 0 && root(k)) s = std::abs(z[j] - hi) < std::abs(z[j] - lo) ? 1 : -1;
    if (s == 0 || s * z[n + j] < 0.0) continue;  // inside, or moving back already
    z[j] = s > 0 ? sc_.q_max[j] : sc_.q_min[j];
    side = s;
    if (z[n + j] != 0.0) {
      impact = true;
      moved[k] = true;
      ++changes;
    } else {
      arrived[static_cast<std::size_t>(j)] = true;
    }
  }
  if (impact) loop_.ApplyStopImpact(t, z, *seg);
  for (std::size_t k = 0; k < joint_.size(); ++k) {
    const int j = joint_[k];
    auto& side = seg->stop[static_cast<std::size_t>(j)];
    const Channel c = CoulombOf(j);
    // Held before this restart and its release root found: released whichever side of 0 the
    // root's location left the value on.
    const bool pulled = side != 0 && !arrived[static_cast<std::size_t>(j)] && !moved[k] && root(k);
    if (side == 0 || (!pulled && Release(j, t, z, *seg) >= 0.0)) {
      if (side != 0 && loop_.IsHeld(c)) seg->mode[static_cast<std::size_t>(c)] = 0.0;
      changes += arrived[static_cast<std::size_t>(j)] ? 1 : 0;
      continue;
    }
    if (loop_.IsHeld(c)) seg->mode[static_cast<std::size_t>(c)] = -side;  // slides back
    side = 0;
    changes += arrived[static_cast<std::size_t>(j)] ? 0 : 1;
  }
  if (!impact) return changes;
  for (int j = 0; j < n; ++j) {  // Coulomb switches of the joints the impact moved
    const Channel c = CoulombOf(j);
    const double v = z[n + j];
    if (!loop_.IsHeld(c) || seg->stop[static_cast<std::size_t>(j)] != 0 || v == 0.0) continue;
    seg->mode[static_cast<std::size_t>(c)] = v > 0.0 ? 1.0 : -1.0;
  }
  return changes;
}

bool JointStops::Reached(const int* found, const double* z, double t,
                         IntegrationSummary* sum) const {
  if (enforce_) return false;
  for (std::size_t k = 0; k < joint_.size(); ++k) {
    if (found[k] == 0) continue;
    const int j = joint_[k];
    const bool upper = std::abs(z[j] - sc_.q_max[j]) < std::abs(z[j] - sc_.q_min[j]);
    sum->status = RunStatus::kJointLimit;
    std::ostringstream os;
    os.precision(6);
    os << sc_.JointLabel(j) << " reached its " << (upper ? "upper" : "lower") << " limit "
       << (upper ? sc_.q_max[j] : sc_.q_min[j]) << " rad" << AtTime(t)
       << " (plant.joint_limits = stop)";
    sum->message = os.str();
    return true;
  }
  return false;
}

}  // namespace smclab::sim
