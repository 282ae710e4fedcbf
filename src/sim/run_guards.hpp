// What a run watches besides its switches (simulate.cpp's Runner): the Zeno and event-budget
// guards, the joint-limit roots and stops of plant.joint_limits = stop | enforce, and the words
// for a state.
#pragma once

#include <string>
#include <vector>

#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/options.hpp"
#include "smclab/sim/simulate.hpp"

namespace smclab::sim {

/// " at t = 1.234 s", for messages.
std::string AtTime(double t);

/// "state 11 (qd6: the velocity of joint 6 (wrist_3_joint))": a state by index and meaning.
std::string StateName(const ClosedLoop& loop, int i);

/// The guards on a run's events (docs/design.md §3, "Zeno points"): flips with no progress in
/// time, an accumulation of flips (Filippov only: there events are entries and exits), the
/// budget switch.max_events. Count() returns false with the summary set when one trips.
class EventGuard {
 public:
  EventGuard(const SwitchGuard& guard, bool watch_accumulation);
  bool Count(double t, long events, IntegrationSummary* sum);

 private:
  const SwitchGuard& guard_;
  double last_event_t_;
  int zeno_run_{0};
  std::vector<double> ring_;  ///< the last switch.zeno_events event times, cyclic
};

/// plant.joint_limits = stop | enforce: one root per joint with a limit (docs/design.md §3,
/// "Joint stops"). A moving joint's root is its distance inside its range, which falls through 0
/// where it reaches a limit. A joint held at a stop (enforce, seg.stop = side s = ±1) has
/// s·f + F_c, with f = ClosedLoop::StopTorque, which falls through 0 where the net torque pulls
/// it back off the stop by more than its Coulomb friction holds.
class JointStops {
 public:
  explicit JointStops(const ClosedLoop& loop);
  int size() const { return static_cast<int>(joint_.size()); }
  void Fill(double t, const double* z, const SegmentState& seg, double* g) const;
  /// stop, at a root: the run ends (status joint-limit, the message names joint, limit and
  /// time). `found` holds this object's roots only. False when none of them was found.
  bool Reached(const int* found, const double* z, double t, IntegrationSummary* sum) const;
  /// enforce, at a restart (`found`: this object's roots at a root, else null): every moving
  /// joint at a limit (within the root tolerance, or its root found) that is not moving back is
  /// put on its stop (q_i set to the limit) and the impact applied; then every held joint the
  /// net torque pulls off (or whose release root was found) is released, its Coulomb switch set
  /// to slide back. The other joints' Coulomb switches follow the velocities the impact gave
  /// them. Returns how many joints changed state.
  int Settle(const int* found, double t, double* z, SegmentState* seg) const;

 private:
  /// The release root s·f + F_c of held joint j.
  double Release(int j, double t, const double* z, const SegmentState& seg) const;
  const ClosedLoop& loop_;
  const plant::Scenario& sc_;
  bool enforce_{false};
  std::vector<int> joint_;
};

}  // namespace smclab::sim
