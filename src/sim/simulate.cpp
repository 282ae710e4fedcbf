#include "smclab/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "run_guards.hpp"
#include "smclab/control/rbf_network.hpp"
#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/integrator.hpp"

namespace smclab::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Filippov: a sliding surface is entered where |u_eq| <= 1 and left only where |u_eq| reaches 1 +
/// this (ClosedLoop applies u_eq clamped to [−1, 1] in between). Near |u_eq| = 1 the computed u_eq
/// carries the state's integration noise: entry and exit at one value would enter and leave, or
/// cross back and forth, every few 10⁻⁸ s.
constexpr double kSlidingExitMargin = 1e-3;
/// Filippov: |s_j| within this counts as on surface j when surface c is entered [rad/s].
constexpr double kOnSurfaceTol = 1e-6;

double Tol(double t) { return TimeTolerance(t); }

class Runner final : public OdeSystem {
 public:
  Runner(const ClosedLoop& loop, const SimOptions& opt)
      : loop_(loop),
        opt_(opt),
        n_(loop.num_states()),
        z_(static_cast<std::size_t>(n_)),
        filippov_(loop.filippov()),
        limits_(loop),
        // Filippov only: there events are entries and exits, and a crowd of them is an
        // accumulation point; a relay's (hysteresis) rate is set by its band, which the user chose.
        guard_(opt.guard, loop.filippov()) {
    const int joints = loop.num_joints();
    for (int j = 0; j < joints; ++j) {
      if (loop.IsHeld(RobustOf(j))) root_channel_.push_back(RobustOf(j));
    }
    for (int j = 0; j < joints; ++j) {
      if (loop.IsHeld(CoulombOf(j))) root_channel_.push_back(CoulombOf(j));
    }
    unlock_at_.fill(kInf);
  }

  /// Sets the initial state and the integrator up; the run may end here (a failure at t = 0).
  void Begin() {
    IntegrationSummary& sum = result_.summary;
    T_ = opt_.t_final;
    N_ = static_cast<long>(std::floor(T_ / opt_.dt_out + 1e-9));
    const plant::Scenario& scenario = loop_.scenario();
    result_.trajectory.Reset(loop_.num_joints(), scenario.arm->uses_masses(), scenario.payload);
    if (opt_.record_trajectory) result_.trajectory.Reserve(static_cast<std::size_t>(N_ + 1));
    tracking_ = &result_.tracking;
    tracking_->sum_sq = VecN::Zero(loop_.num_joints());
    tracking_->at_limit = VecN::Zero(loop_.num_joints());
    tracking_->tv = VecN::Zero(loop_.num_joints());
    double* z = z_.data();
    loop_.SetInitialState(z);
    const plant::Scenario& sc = loop_.scenario();
    seg_.noise_k = 0;
    loop_.StoreDisturbance(&seg_);
    seg_.mass_piece = sc.masses->PieceAt(0.0);
    for (Channel c : root_channel_) {
      const double v = loop_.SwitchValue(c, 0.0, z);
      // A joint at rest starts stuck; SettleStick() frees it if the torques break it away.
      seg_.mode[c] = (c >= kCoulomb1 && v == 0.0) ? 0.0 : (v < 0.0 ? -1.0 : 1.0);
    }
    if (loop_.sampled()) TakeSample(0.0);
    if (!SettleStops(nullptr, 0.0, &sum) || !SettleStick(0.0, &sum) || !SettleSliding(0.0, &sum)) {
      done_ = true;
      return;
    }
    solver_ = MakeIntegrator(opt_.solver, this, n_, NumRoots(), 0.0, z);
    SetRootDirections();
  }

  /// Integrates until the first output point at or after t_pause, the end, or a failure. A pause
  /// changes nothing of the run: it resumes where it stopped, with the same steps.
  void AdvanceTo(double t_pause) {
    IntegrationSummary& sum = result_.summary;
    double& t = t_;
    while (!done_) {
      while (k_ <= N_ && static_cast<double>(k_) * opt_.dt_out <= t + Tol(t)) {
        if (opt_.record_trajectory) {
          Record(static_cast<double>(k_) * opt_.dt_out, t, k_, &result_.trajectory);
        } else {
          RecordTracking(k_, loop_.scenario().reference->Eval(t).q);
        }
        ++k_;
      }
      if (opt_.progress && t >= next_report_) {
        opt_.progress({"time", t, T_, ""});
        next_report_ = t + 0.01 * T_;
      }
      if (t >= T_ - Tol(T_)) break;
      if (opt_.stop != nullptr && opt_.stop->load(std::memory_order_relaxed)) {
        sum.status = RunStatus::kInterrupted;
        sum.message = "interrupted" + AtTime(t) + " (a stop signal)";
        break;
      }
      if (t >= t_pause) return;
      if (!Step(&sum)) break;
    }
    done_ = true;
  }

  bool done() const { return done_; }
  double time() const { return t_; }
  long grid_points() const { return N_; }
  const TrackingSums& tracking() const { return result_.tracking; }

  /// The rest of the run, then its summary.
  SimulationResult Finish() {
    AdvanceTo(kInf);
    IntegrationSummary& sum = result_.summary;
    AccountSliding(t_);
    if (solver_) solver_->Collect(&stats_);
    sum.stats = stats_;
    sum.t_end = t_;
    if (sum.status == RunStatus::kNotRun) {
      sum.ok = true;
      sum.status = RunStatus::kOk;
    }
    return std::move(result_);
  }

 private:
  /// One advance of the integrator to the next grid point or stop time, and what happens
  /// there (roots, breakpoints). False when the run ends (a failure; the summary says why).
  bool Step(IntegrationSummary* sum) {
    double* z = z_.data();
    double& t = t_;
    const double tb = NextBreak(T_);
    const double tg = k_ <= N_ ? static_cast<double>(k_) * opt_.dt_out : T_;
    double tout = std::min(tg, tb);
    if (std::abs(tg - tb) <= Tol(tb)) tout = tb;
    solver_->SetStopTime(tb);
    const AdvanceResult res = solver_->Advance(tout, z, &t);
    if (res == AdvanceResult::kFailure) {
      const IntegratorFailure& f = solver_->failure();
      sum->flag = f.flag;
      sum->status = opt_.solver.is_cvode() ? RunStatus::kCvodeFailure : RunStatus::kSolverFailure;
      sum->message = f.head + AtTime(t) + ": " + f.detail;
      if (bad_rhs_index_ >= 0) {
        sum->message += " (the right-hand side was first not finite" + AtTime(bad_rhs_t_) +
                        ", derivative of " + StateName(loop_, bad_rhs_index_) + ")";
      }
      return false;
    }
    if (!CheckState(t, sum)) return false;
    if (res == AdvanceResult::kRoot) return HandleRoots(t, sum);
    if (t >= tb - Tol(tb)) return ApplyBreaks(t, T_, sum);
    return true;
  }

  bool Rhs(double t, const double* z, double* zdot) override {
    const bool ok = loop_.CalcRhs(t, z, seg_, zdot);
    if (!ok && bad_rhs_index_ < 0) {  // remembered for the failure message
      bad_rhs_t_ = t;
      bad_rhs_index_ = 0;
      while (bad_rhs_index_ < n_ - 1 && std::isfinite(zdot[bad_rhs_index_])) ++bad_rhs_index_;
    }
    return ok;
  }

  void Roots(double t, const double* z, double* g) override {
    // Filippov: a sliding surface is left where the equivalent control reaches ±1.
    VecN u = VecN::Ones(loop_.num_joints());
    if (filippov_ && AnySliding()) u = loop_.Solve(t, z, seg_, nullptr).u;
    for (std::size_t i = 0; i < root_channel_.size(); ++i) {
      const Channel c = root_channel_[i];
      const double mode = seg_.mode[c];
      if (filippov_ && c < kCoulomb1) {
        g[i] = mode != 0.0
                   ? loop_.SwitchValue(c, t, z)
                   : (std::isfinite(u[c]) ? 1.0 + kSlidingExitMargin - std::abs(u[c]) : -1.0);
        continue;
      }
      // Mode +1 flips when the value falls below −δ, mode −1 when it rises above +δ. A switch
      // within its dwell returns a constant: it cannot flip until the dwell ends (a stop time).
      if (c >= kCoulomb1) {
        // Coulomb stick-slip: a sliding joint stops where q̇_i = 0; a stuck one breaks away where
        // the torque needed to hold it reaches F_c. No band is needed: sticking is a state.
        const int joint = JointOf(c);
        if (seg_.stop[static_cast<std::size_t>(joint)] != 0) {  // held at a stop: its roots there
          g[i] = 1.0;
          continue;
        }
        const double f = mode == 0.0 ? loop_.StickTorque(joint, t, z, seg_) : 0.0;
        g[i] = mode == 0.0 ? loop_.CoulombLimit(joint, f) - std::abs(f)
                           : z[loop_.num_joints() + joint];
        continue;
      }
      g[i] = seg_.locked[c] ? mode : loop_.SwitchValue(c, t, z) + mode * opt_.guard.hysteresis;
    }
    limits_.Fill(t, z, seg_, g + root_channel_.size());
  }

  int NumRoots() const { return static_cast<int>(root_channel_.size()) + limits_.size(); }

  /// Is the solution on a sliding surface (a robust mode 0)?
  bool AnySliding() const {
    const auto first = seg_.mode.begin();
    return std::find(first, first + loop_.num_joints(), 0.0) != first + loop_.num_joints();
  }

  void SetRootDirections() {
    if (NumRoots() == 0) return;
    std::array<int, kNumChannels + kMaxJoints> dir{};
    for (std::size_t i = 0; i < root_channel_.size(); ++i) {
      const double mode = seg_.mode[root_channel_[i]];
      dir[i] = mode == 0.0 ? -1 : (mode > 0.0 ? -1 : 1);
    }
    for (int k = 0; k < limits_.size(); ++k) dir[root_channel_.size() + k] = -1;
    solver_->SetRootDirection(dir.data());
  }

  double NextBreak(double T) const {
    double tb = T;
    const plant::Scenario& sc = loop_.scenario();
    if (sc.disturbance.has_breakpoints())
      tb = std::min(tb, sc.disturbance.BreakTime(seg_.noise_k + 1));
    const auto& bps = sc.masses->breakpoints();
    if (mass_idx_ < bps.size()) tb = std::min(tb, bps[mass_idx_]);
    for (double u : unlock_at_) tb = std::min(tb, u);
    if (loop_.sampled()) tb = std::min(tb, static_cast<double>(sample_next_) * opt_.Ts);
    return tb;
  }

  bool CheckState(double t, IntegrationSummary* sum) {
    const double* z = z_.data();
    for (int i = 0; i < n_; ++i) {
      if (!std::isfinite(z[i])) {
        sum->status = RunStatus::kNonFinite;
        sum->message = StateName(loop_, i) + " is not finite" + AtTime(t);
        return false;
      }
      if (std::abs(z[i]) > opt_.blowup) {
        sum->status = RunStatus::kBlowUp;
        std::ostringstream os;
        os << StateName(loop_, i) << " = " << z[i] << " beyond sim.blowup = " << opt_.blowup
           << AtTime(t);
        sum->message = os.str();
        return false;
      }
    }
    return true;
  }

  /// Sets a switch's mode and accounts the event (dwell lock, Zeno and budget guards).
  bool SetMode(Channel c, double mode, double t, IntegrationSummary* sum) {
    AccountSliding(t);
    seg_.mode[c] = mode;
    stats_.events += 1;
    (c >= kCoulomb1 ? stats_.events_coulomb : stats_.events_robust) += 1;
    if (c < kCoulomb1 && !filippov_ && opt_.guard.dwell > 0.0) {
      seg_.locked[c] = true;
      unlock_at_[c] = t + opt_.guard.dwell;
    }
    return guard_.Count(t, stats_.events, sum);
  }

  bool HandleRoots(double t, IntegrationSummary* sum) {
    std::array<int, kNumChannels + kMaxJoints> found{};
    solver_->GetRootInfo(found.data());
    if (limits_.Reached(found.data() + root_channel_.size(), z_.data(), t, sum)) return false;
    // An impact first: it moves the other joints.
    if (!SettleStops(found.data() + root_channel_.size(), t, sum)) return false;
    for (std::size_t i = 0; i < root_channel_.size(); ++i) {
      if (found[i] == 0) continue;
      const Channel c = root_channel_[i];
      if (c >= kCoulomb1 && seg_.stop[static_cast<std::size_t>(JointOf(c))] != 0) continue;
      if (c < kCoulomb1) {
        if (!(filippov_ ? ResolveSliding(c, t, sum) : SetMode(c, -seg_.mode[c], t, sum))) {
          return false;
        }
      } else if (!ResolveCoulomb(c, t, sum)) {
        return false;
      }
    }
    if (!SettleStick(t, sum) || !SettleSliding(t, sum) || !SettleStick(t, sum)) return false;
    if (!SettleStops(nullptr, t, sum)) return false;
    solver_->ReInit(t, z_.data(), &stats_);
    SetRootDirections();
    return true;
  }

  /// Joints onto and off their stops (JointStops::Settle); each change is an event.
  bool SettleStops(const int* found, double t, IntegrationSummary* sum) {
    const int changes = limits_.Settle(found, t, z_.data(), &seg_);
    for (int k = 0; k < changes; ++k) {
      stats_.events += 1;
      if (!guard_.Count(t, stats_.events, sum)) return false;
    }
    return true;
  }

  /// At q̇_i = 0 (sliding joint) or at breakaway (stuck joint): stick if F_c can hold the joint,
  /// else slide the way the net torque pushes.
  bool ResolveCoulomb(Channel c, double t, IntegrationSummary* sum) {
    const int joint = JointOf(c);
    const double f = loop_.StickTorque(joint, t, z_.data(), seg_);
    if (seg_.mode[c] != 0.0 && std::abs(f) <= loop_.CoulombLimit(joint, f)) {
      z_.data()[loop_.num_joints() + joint] = 0.0;  // |q̇_i| is within the root tolerance; exact
      return SetMode(c, 0.0, t, sum);
    }
    return SetMode(c, f < 0.0 ? -1.0 : 1.0, t, sum);
  }

  /// Filippov, at a root of robust channel c. Sliding (mode 0): the equivalent control reached ±1,
  /// leave to that side. Switching (±1): s_c crossed 0; slide if the equivalent control that
  /// holds s_c = 0 (with the other surface as it is) lies in [−1, 1], i.e. both sides' fields
  /// point into the surface, else cross to the other sign.
  bool ResolveSliding(Channel c, double t, IntegrationSummary* sum) {
    if (seg_.mode[c] == 0.0) {
      const double u = loop_.Solve(t, z_.data(), seg_, nullptr).u[c];
      return SetMode(c, u >= 0.0 ? 1.0 : -1.0, t, sum);
    }
    SegmentState trial = seg_;
    trial.mode[c] = 0.0;
    // At the intersection of surfaces (others switching but on theirs too), try sliding on all
    // of them first: deciding one surface at a time there can cycle, each entry forcing
    // another surface's exit and back, with no progress in time.
    const int joints = loop_.num_joints();
    SegmentState all = trial;  // c and the surfaces it crosses, sliding
    const auto held = [&](int k) { return loop_.IsHeld(RobustOf(k)); };
    bool crossing = false;
    for (int k = 0; k < joints; ++k) {
      if (k == c || !held(k) || trial.mode[k] == 0.0) continue;
      if (std::abs(loop_.SwitchValue(k, t, z_.data())) <= kOnSurfaceTol) all.mode[k] = 0.0;
      crossing = crossing || all.mode[k] == 0.0;
    }
    if (crossing) {
      const VecN ub = loop_.Solve(t, z_.data(), all, nullptr).u;
      bool inside = true;
      for (int k = 0; k < joints; ++k)
        inside &= !held(k) || all.mode[k] != 0.0 || std::abs(ub[k]) <= 1.0;
      const auto entering = [&](int k) {
        return k != c && all.mode[k] == 0.0 && seg_.mode[k] != 0.0;
      };
      if (inside) {  // c first, then the others it crosses, in joint order
        ProjectOnSurface(c, t);
        for (int k = 0; k < joints; ++k)
          if (entering(k)) ProjectOnSurface(k, t);
        bool ok = SetMode(c, 0.0, t, sum);
        for (int k = 0; k < joints && ok; ++k)
          if (entering(k)) ok = SetMode(k, 0.0, t, sum);
        return ok;
      }
    }
    const VecN u = loop_.Solve(t, z_.data(), trial, nullptr).u;
    // The surfaces that slide must still hold with c on its surface too.
    bool holds = std::abs(u[c]) <= 1.0;
    for (int k = 0; k < joints; ++k) {
      if (k != c && held(k) && trial.mode[k] == 0.0)
        holds &= std::abs(u[k]) <= 1.0 + kSlidingExitMargin;
    }
    if (!holds) return SetMode(c, -seg_.mode[c], t, sum);
    ProjectOnSurface(c, t);
    return SetMode(c, 0.0, t, sum);
  }

  /// s_c = 0 exactly: q̇_c set where the surface is (for s = q̇_d − q̇ + σ(e), q̇_c + s_c).
  /// Removes the root tolerance at entry and the integration drift at every restart.
  void ProjectOnSurface(Channel c, double t) {
    double* z = z_.data();
    const Channel coulomb = CoulombOf(JointOf(c));
    if (loop_.IsHeld(coulomb) && seg_.mode[coulomb] == 0.0) return;    // stuck
    if (seg_.stop[static_cast<std::size_t>(JointOf(c))] != 0) return;  // at its stop
    z[loop_.num_joints() + JointOf(c)] = loop_.SurfaceVelocity(c, t, z);
  }

  /// At a restart: a sliding surface whose equivalent control is outside [−1, 1] now (a jump of
  /// τ_d, a mass breakpoint, a Coulomb mode change) is left at once; the others are projected.
  bool SettleSliding(double t, IntegrationSummary* sum) {
    if (!filippov_) return true;
    for (int j = 0; j < loop_.num_joints(); ++j) {
      const Channel c = RobustOf(j);
      if (!loop_.IsHeld(c) || seg_.mode[c] != 0.0) continue;
      const double u = loop_.Solve(t, z_.data(), seg_, nullptr).u[c];
      if (std::abs(u) <= 1.0 + kSlidingExitMargin) {
        ProjectOnSurface(c, t);
      } else if (!SetMode(c, u >= 0.0 ? 1.0 : -1.0, t, sum)) {
        return false;
      }
    }
    return true;
  }

  /// Time on each sliding surface, and on both at once, up to t.
  void AccountSliding(double t) {
    const double dt = t - t_sliding_from_;
    t_sliding_from_ = t;
    if (!filippov_ || dt <= 0.0) return;
    bool all = loop_.IsHeld(kRobust1);
    for (int j = 0; j < loop_.num_joints(); ++j) {
      const bool on = loop_.IsHeld(RobustOf(j)) && seg_.mode[RobustOf(j)] == 0.0;
      if (j == 0 && on) stats_.t_sliding1 += dt;
      if (j == 1 && on) stats_.t_sliding2 += dt;
      all = all && on;
    }
    if (all) stats_.t_sliding_both += dt;
  }

  /// A stuck joint whose holding torque exceeds F_c right now (after a jump of τ_d, of τ at a
  /// robust-sign event, or of the other joint's mode) breaks away at once.
  bool SettleStick(double t, IntegrationSummary* sum) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < loop_.num_joints(); ++j) {
        const Channel c = CoulombOf(j);
        if (!loop_.IsHeld(c) || seg_.mode[c] != 0.0) continue;
        if (seg_.stop[static_cast<std::size_t>(j)] != 0) continue;  // JointStops decides
        const double f = loop_.StickTorque(j, t, z_.data(), seg_);
        if (std::abs(f) > loop_.CoulombLimit(j, f) && !SetMode(c, f < 0.0 ? -1.0 : 1.0, t, sum)) {
          return false;
        }
      }
    }
    return true;
  }

  bool ApplyBreaks(double t, double T, IntegrationSummary* sum) {
    const plant::Scenario& sc = loop_.scenario();
    if (sc.disturbance.has_breakpoints()) {
      while (sc.disturbance.BreakTime(seg_.noise_k + 1) <= t + Tol(t)) ++seg_.noise_k;
      loop_.StoreDisturbance(&seg_);
    }
    const auto& bps = sc.masses->breakpoints();
    while (mass_idx_ < bps.size() && bps[mass_idx_] <= t + Tol(t)) {
      ++mass_idx_;
      ++seg_.mass_piece;
    }
    for (Channel c : root_channel_) {
      if (c >= kCoulomb1 || !seg_.locked[c] || unlock_at_[c] > t + Tol(t)) continue;
      seg_.locked[c] = false;
      unlock_at_[c] = kInf;
      // The value may have left the band while the switch was held: flip now.
      const double v = loop_.SwitchValue(c, t, z_.data());
      const double d = opt_.guard.hysteresis;
      if ((seg_.mode[c] > 0.0 && v < -d) || (seg_.mode[c] < 0.0 && v > d)) {
        if (!SetMode(c, -seg_.mode[c], t, sum)) return false;
      }
    }
    if (loop_.sampled() && static_cast<double>(sample_next_) * opt_.Ts <= t + Tol(t)) {
      TakeSample(t);
    }
    if (!SettleStops(nullptr, t, sum) || !SettleStick(t, sum) || !SettleSliding(t, sum) ||
        !SettleStick(t, sum)) {
      return false;
    }
    if (t < T - Tol(T)) {
      solver_->ReInit(t, z_.data(), &stats_);
      SetRootDirections();
    }
    return true;
  }

  /// Sampled-data controller: τ held until the next sample, Ŵ ← Ŵ + T_s·Ŵ̇ (forward Euler).
  void TakeSample(double t);

  /// The tracking sums at grid point k (k = 0 is not in the paper's RMS; ComputeMetrics skips it
  /// too), e = q_d − q as Trajectory::e computes it.
  void RecordTracking(long k, const VecN& q_ref) {
    if (k < 1) return;
    for (int i = 0; i < loop_.num_joints(); ++i) {
      const double e = q_ref[i] - z_[static_cast<std::size_t>(i)];
      tracking_->sum_sq[i] += e * e;
    }
    tracking_->n += 1;
  }

  void Record(double t_grid, double t, long k, Trajectory* traj) {
    const double* z = z_.data();
    LoopSample smp = loop_.CalcSample(t, z, seg_, nullptr);
    RecordTracking(k, smp.ref.q);
    if (loop_.sampled()) smp.control.tau = loop_.scenario().Saturate(seg_.tau_held);
    traj->t.push_back(t_grid);
    const int joints = loop_.num_joints();
    traj->q.push_back(Eigen::Map<const Eigen::VectorXd>(z, joints));
    traj->qd.push_back(Eigen::Map<const Eigen::VectorXd>(z + joints, joints));
    traj->q_ref.push_back(smp.ref.q);
    traj->qd_ref.push_back(smp.ref.qd);
    traj->tau.push_back(smp.control.tau);
    traj->s.push_back(smp.control.s);
    traj->tau_d.push_back(smp.tau_d);
    if (traj->has_masses() || traj->has_payload()) traj->m.push_back(smp.masses);
    traj->w_norm.push_back(loop_.controller().CalcStateNorm(
        {z + 2 * joints, static_cast<std::size_t>(loop_.controller().num_states())}));
  }

  const ClosedLoop& loop_;
  const SimOptions& opt_;
  SimulationResult result_;
  double t_{0.0}, T_{0.0};
  long k_{0}, N_{0};
  bool done_{false};
  int n_;
  std::vector<double> z_;
  std::unique_ptr<Integrator> solver_;
  SegmentState seg_;
  std::vector<Channel> root_channel_;
  std::array<double, kNumChannels> unlock_at_{};
  std::size_t mass_idx_{0};
  long sample_next_{0};
  SolverStats stats_;
  TrackingSums* tracking_{nullptr};
  bool filippov_;
  double t_sliding_from_{0.0};
  double next_report_{0.0};  ///< simulated time of the next progress event
  double bad_rhs_t_{0.0};
  int bad_rhs_index_{-1};
  JointStops limits_;
  EventGuard guard_;
  VecN last_applied_{ZeroJoints()};  ///< The last sample's torque as the plant received it.
};

void Runner::TakeSample(double t) {
  std::array<double, kMaxJoints * control::kMaxNeurons> xdot{};
  const LoopSample smp = loop_.CalcSample(t, z_.data(), seg_, xdot.data());
  seg_.tau_held = smp.control.tau;
  {  // saturation and chattering as the plant sees them, for a tuning's score
    const plant::Scenario& sc = loop_.scenario();
    const VecN applied = sc.Saturate(seg_.tau_held);
    if (tracking_->samples > 0) tracking_->tv += (applied - last_applied_).cwiseAbs();
    for (int i = 0; i < loop_.num_joints(); ++i) {
      if (sc.tau_max[i] > 0.0 && std::abs(seg_.tau_held[i]) >= sc.tau_max[i]) {
        tracking_->at_limit[i] += 1.0;
      }
    }
    last_applied_ = applied;
    ++tracking_->samples;
  }
  const int q_and_qd = 2 * loop_.num_joints();
  double* x = z_.data() + q_and_qd;
  for (int i = 0; i < n_ - q_and_qd; ++i) x[i] += opt_.Ts * xdot[i];
  while (static_cast<double>(sample_next_) * opt_.Ts <= t + Tol(t)) ++sample_next_;
}

}  // namespace

VecN TrackingSums::Rms() const {
  const auto joints = sum_sq.size();
  if (n == 0) return VecN::Constant(joints, std::numeric_limits<double>::quiet_NaN());
  VecN rms(joints);
  for (Eigen::Index i = 0; i < joints; ++i) rms[i] = std::sqrt(sum_sq[i] / static_cast<double>(n));
  return rms;
}

SimulationResult Simulate(const plant::Scenario& scenario, const control::Controller& controller,
                          const SimOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const ClosedLoop loop(scenario, controller, options.mode == SimOptions::Mode::kSampled,
                        options.guard.mode == SwitchGuard::Mode::kFilippov);
  Runner runner(loop, options);
  runner.Begin();
  return runner.Finish();
}

/// Simulation's state: the loop and the runner that integrates it, alive between steps.
struct Simulation::State {
  State(const plant::Scenario& scenario, const control::Controller& controller,
        const SimOptions& options)
      : opt(options),
        loop(scenario, controller, options.mode == SimOptions::Mode::kSampled,
             options.guard.mode == SwitchGuard::Mode::kFilippov),
        runner(loop, opt) {}
  SimOptions opt;
  ClosedLoop loop;
  Runner runner;
};

Simulation::Simulation(const plant::Scenario& scenario, const control::Controller& controller,
                       const SimOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  state_ = std::make_unique<State>(scenario, controller, options);
  state_->runner.Begin();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::AdvanceTo(double t) { state_->runner.AdvanceTo(t); }
bool Simulation::done() const { return state_->runner.done(); }
double Simulation::time() const { return state_->runner.time(); }
const TrackingSums& Simulation::tracking() const { return state_->runner.tracking(); }
long Simulation::grid_points() const { return state_->runner.grid_points(); }
SimulationResult Simulation::Finish() { return state_->runner.Finish(); }

}  // namespace smclab::sim
