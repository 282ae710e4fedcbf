// report.md: what was run, where our numbers and the paper's differ and why, the practical part.
#include <algorithm>
#include <cmath>

#include "internal.hpp"
#include "smclab/control/controller.hpp"
#include "smclab/control/controller_spec.hpp"
#include "smclab/core/format.hpp"
#include "smclab/exp/tune.hpp"

namespace smclab::exp::repro {

std::string ReportRun(const Plan& plan, const Results& r, const ReproduceOptions& opt,
                      double retune_seconds, const std::string& table_md) {
  const int S = opt.seeds;
  std::string rep;
  rep += "# smclab reproduction of the paper's Table 3 and Figures 3–9\n\n";
  rep +=
      "*Terminal and Backstepping Sliding Mode Control with Genetic Algorithms for Robot "
      "Manipulators*: two-link arm, time-varying link masses, friction and bounded random "
      "disturbance; RBF-network sliding-mode controllers tuned by a genetic algorithm.\n\n";
  rep += "## What was run\n\n";
  const core::Config base = RowConfig(plan, 0, opt, {});
  rep += "- Scenario: T = " + base.GetString("sim.T") + " s, output grid " +
         base.GetString("sim.dt_out") + " s, masses `" + base.GetString("mass.profile") + "` (" +
         base.GetString("mass.table") +
         "; **our assumption**, the paper's Figure 3 is "
         "lost), disturbance `" +
         base.GetString("noise.kind") + "` uniform |τ_d,i| <= " + base.GetString("noise.bound") +
         " N·m at " + base.GetString("noise.rate") +
         " Hz (**our assumption**: the paper gives only the bound), friction F_v = " +
         base.GetString("plant.Fv") + ", F_c = " + base.GetString("plant.Fc") +
         " with stick–slip Coulomb (`plant.coulomb = " + base.GetString("plant.coulomb") +
         "`), q(0) = q̇(0) = 0.\n";
  rep += "- Main runs use noise seed " + base.GetString("noise.seed") +
         " with the configured mass profile, one of the scenarios the gains were trained on "
         "(each gains file's header, below, says which); robustness uses seeds " +
         std::to_string(opt.first_seed) + "–" + std::to_string(opt.first_seed + S - 1) +
         ", which no tuning saw.\n";
  rep += "- Solver: `solver.method = " + base.GetString("solver.method") +
         "` (auto: ARKODE's explicit Dormand–Prince 5(4), CVODE BDF where the run is stiff), "
         "rtol " +
         base.GetString("solver.rtol") + ", atol " + base.GetString("solver.atol") +
         "; exact signs held as modes with located roots. The robust sgn(s) is, per row, either "
         "ideal Filippov sliding (`switch.mode = filippov`: the equivalent control holds s_i = "
         "0, events at entry and exit only) or a relay with hysteresis band " +
         base.GetString("switch.hysteresis") +
         " rad/s (`switch.mode = hysteresis`, the rows that model the paper's chattering); "
         "disturbance samples and mass breakpoints are stop times.\n";
  if (!opt.set.empty()) {
    rep += "- Settings given on the command line for every row:";
    for (const auto& s : opt.set) rep += " `" + s + "`";
    rep += "\n";
  }
  if (opt.retune) {
    rep +=
        "- Gains were **retuned** for this run (the commands recorded in data/gains/, output "
        "in gains/), which took " +
        core::FormatOrDash("%.0f", retune_seconds) + " s.\n";
  }
  rep +=
      "\nGains of each row:\n\n| row | preset | gains | what | solver (steps, RHS, events, "
      "status) |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const auto& st = r.res[i].summary.stats;
    rep += "| " + plan.rows[i].name + " | " + plan.rows[i].preset + " | " +
           (plan.rows[i].gains.empty() ? std::string("hand (smclab list)")
                                       : "`" + plan.rows[i].gains + "`") +
           " | " + plan.rows[i].what + " | " + std::to_string(st.steps) + ", " +
           std::to_string(st.rhs_evals + st.jac_rhs_evals) + ", " + std::to_string(st.events) +
           ", " + std::string(sim::ToString(r.res[i].summary.status)) + " |\n";
  }
  rep += "\nWhere the tuned gains came from (from each file's header):\n\n";
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    if (plan.gains_path[i].empty()) continue;
    rep += "- `" + plan.rows[i].gains + "`:";
    for (const auto& c : GainsComments(plan.gains_path[i])) {
      if (c.rfind("use:", 0) == 0) continue;
      rep += "\n  - " + c;
    }
    rep += "\n";
  }
  rep += "\n" + table_md + "\n";
  rep += "## Figures\n\n";
  const std::vector<std::pair<std::string, std::string>> figs = {
      {"fig3_masses", "Fig. 3 — link masses m1(t), m2(t) (our assumed profile)"},
      {"fig4_tracking", "Fig. 4 — joint-angle tracking per link"},
      {"fig5_transient", "Fig. 5 — the transient, first 3 s"},
      {"fig6_velocity", "Fig. 6 — angular-velocity tracking"},
      {"fig7_errors", "Fig. 7 — tracking errors"},
      {"fig8_torques", "Fig. 8 — control torques of the smooth controllers"},
      {"fig9_nnbtsmcwga_torques", "Fig. 9 — NNBTSMCWGA's torques (exact sign)"},
      {"fig10_rms_vs_chattering",
       "Fig. 10 (not in the paper) — RMS against chattering, every row"}};
  if (opt.plots) {
    for (const auto& [f, cap] : figs) {
      rep += "![" + cap + "](" + f + ".png)\n\n*" + cap + "* (" + f + ".pdf)\n\n";
    }
  } else {
    rep += "(figures not drawn: --no-plots)\n\n";
  }

  return rep;
}

std::string ReportDifferences(const Results& r, int S, double T) {
  std::string rep;
  rep += "## Where our numbers and the paper's differ, and why\n\n";
  rep +=
      "- **The mass profile is lost** (Figure 3): ours is an assumption (Lewis's masses plus "
      "a carried payload). The payload's timing and size change the error the network must "
      "absorb, so no RMS of ours can be expected to match the paper's digits.\n";
  rep +=
      "- **The GA settings, neuron count, centres, widths and gain bounds are unstated** "
      "(E5). Ours: population 40, 50 generations, tournament selection, BLX-0.5 crossover, "
      "Gaussian mutation, elitism 2, then 200 BOBYQA evaluations; 7 neurons. The paper tunes "
      "on one run; ours trains on four scenarios (noise seeds 1–2 × the table and sinusoid "
      "mass profiles, `data/scenarios/tuning_default.csv`) and judges the gains on ten others "
      "(seeds 1001–1005 × the constant and steps profiles): trained on one seed, the terminal "
      "law's gains failed 9 of 10 held-out seeds. Our default bounds keep the terminal exponent "
      "φ >= 0.75 (the backstepping ones' >= 0.5) and the exact sign's b >= 5 N·m, where the "
      "sliding motion stays bounded and tuned surfaces held on held-out noise (docs/design.md "
      "§3). Every committed gains file passes its held-out verdict (its header). A tuned gain "
      "set is the optimum of *our* objective on *our* scenarios.\n";
  rep +=
      "- **E1** — (20)'s V_m term: irrelevant to the control law (22), which never evaluates "
      "f(X); the network learns the true f.\n";
  rep +=
      "- **E2** — (27) as printed lacks sgn(e); the literal surface has a second stable "
      "equilibrium e* = −[(1+λ)Λ]^{−1/(1−φ)}. NNBBTSMCWGA (literal) against "
      "NNBBTSMCWGA-odd: RMS link 1 " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 0)) + " vs " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA-odd", 0)) + ", link 2 " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA", 1)) + " vs " +
      core::FormatOrDash("%.4g", r.Rms("NNBBTSMCWGA-odd", 1)) +
      ". With tuned gains (large (1+λ)Λ) "
      "the offset |e*| is small, so the two surfaces perform alike; the offset is real and "
      "shown by the tests with smaller gains.\n";
  {
    // Ideal sliding on (16) from e(0) = e0 with s = 0 from t = 0: e(t) = (e0^{1−φ} −
    // Λ(1−φ)t)^{1/(1−φ)} until it reaches 0, so ∫e² dt = e0^{3−φ}/(Λ(3−φ)) and
    // RMS = sqrt(e0^{3−φ} / (T Λ (3−φ))), smallest for Λ → 1 and φ → 0 under the paper's bounds.
    const double e0 = M_PI / 4.0;
    const double Tn = T > 0 ? T : 20.0;
    const double floor0 = std::sqrt(std::pow(e0, 3.0) / (Tn * 3.0));
    const double floor1 = std::sqrt(std::pow(e0, 2.0) / (Tn * 2.0));
    const double pm = control::kTerminalPhiMin;
    const double floor_pm = std::sqrt(std::pow(e0, 3.0 - pm) / (Tn * (3.0 - pm)));
    rep +=
        "- **E3** — with the paper's bounds Λ, φ ∈ (0, 1), ideal sliding on (16) from "
        "e1(0) = π/4 gives RMS_1 = sqrt(e0^{3−φ}/(TΛ(3−φ))) >= " +
        core::FormatOrDash("%.4f", floor0) + " rad (Λ → 1, φ → 0; " +
        core::FormatOrDash("%.4f", floor1) +
        " rad for φ → 1) over T = " + core::FormatOrDash("%g", Tn) +
        " s, before any reaching phase: the paper's 0.0133 rad is out of reach "
        "under its own bounds. With our default φ >= " +
        core::FormatOrDash("%g", pm) + " the floor under Λ < 1 is " +
        core::FormatOrDash("%.4f", floor_pm) +
        " rad. Our GA within the paper's Λ bound (row NNBTSMCWGA-paper-bounds) "
        "reaches RMS_1 = " +
        core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA-paper-bounds", 0)) +
        " rad; with our wider bounds (Λ up to 20) NNBTSMCWGA reaches " +
        core::FormatOrDash("%.4g", r.Rms("NNBTSMCWGA", 0)) +
        " rad. Neither reaches 0.0133: the transient from "
        "π/4 alone costs more than that.\n";
  }
  {
    auto peak = [&](const std::string& name) {
      const int i = r.Index(name);
      return i < 0 ? kNaN : std::max(r.res[i].m.joint[0].peak_tau, r.res[i].m.joint[1].peak_tau);
    };
    const int pb = r.Index("NNBTSMCWGA-paper-bounds");
    rep +=
        "- **The paper's objective is RMS alone, and the GA exploits it**: the tuned gains sit "
        "at the edges of their bounds (K_v at or near its upper bound of 500 for NNBSMCWGA, "
        "NNBTSMCWGA, NNBBTSMCWGA and NNBBTSMCWGA-odd) "
        "and buy their RMS with peak torques of " +
        core::FormatOrDash("%.3g", peak("NNBSMCWGA")) + " (NNBSMCWGA), " +
        core::FormatOrDash("%.3g", peak("NNBTSMCWGA")) + " (NNBTSMCWGA) and " +
        core::FormatOrDash("%.3g", peak("NNBBTSMCWGA")) +
        " N·m (NNBBTSMCWGA) in the first tenth of a second, "
        "against " +
        core::FormatOrDash("%.3g", peak("NNBSMC")) +
        " N·m with hand gains. The paper reports no "
        "torque magnitudes; `smclab tune --w-effort` and `--w-chatter` put a price on them.\n";
    if (pb >= 0 && r.res[pb].robust_failures > 0) {
      rep += "- NNBTSMCWGA-paper-bounds failed on " + std::to_string(r.res[pb].robust_failures) +
             " of " + std::to_string(S) +
             " held-out seeds: its gains chatter so fast that the "
             "run exceeds the event budget (switch.max_events) before the end; a tuned gain "
             "that only works on its training noise shows up here, as it should.\n";
    }
  }
  rep +=
      "- **E4** — the singular term φΛ|e|^{φ−1}ė is never evaluated by the control law; the "
      "surfaces are finite at e = 0, and the Filippov mode's equivalent control, which needs "
      "it, floors |e| at " +
      core::FormatOrDash("%g", control::Controller::kReferenceAccelerationDeltaE) +
      " rad. The non-singular terminal surface (Feng, Yu & Man 2002; "
      "`controller.surface = nonsingular-terminal`, in the controller benchmark) has no such "
      "term.\n";
  rep +=
      "- The paper's link-2 RMS for NNBTSMCWGA (5.7·10⁻⁴ rad) is far below what the 10 Hz "
      "±1 N·m disturbance lets any of our controllers reach, including the exact-model oracle "
      "(computed-torque: " +
      core::FormatOrDash("%.3g", r.Rms("computed-torque", 1)) +
      " rad); with another "
      "disturbance spectrum the numbers would differ.\n";
  return rep;
}

std::string ReportPractical(const Practical& p, const std::vector<FrontComparison>& fronts,
                            const ReproduceOptions& opt) {
  const int S = opt.seeds;
  const Results r{p.plan.rows, p.res};
  const double w0 = p.res[0].has_metrics ? p.res[0].m.window_start : 0.0;
  std::string rep =
      "## Practical part: the rows on a digital controller driving limited motors\n\n";
  rep += "The same rows in the practical scenario (`" + std::string(kPracticalScenario) +
         "`: a 1 kHz sampled controller with zero-order hold, actuator limits of 150 and 65 N·m — "
         "twice each joint's largest static gravity load — and the RBF weights frozen while a "
         "joint saturates), noise seed 1; *continuous* is the same gains in the paper scenario. "
         "The paper has no such experiment. The *WGA rows' gains were tuned for these conditions "
         "(`data/gains/practical/`, each file records its command): NSGA-II — a genetic algorithm, "
         "not the paper's weighted one — over the paper and the practical scenario, two noise "
         "seeds each, worst case, RMS against chattering, constrained to RMS₁+RMS₂ <= 0.15, window "
         "RMS <= 0.009 per link and a spread <= 1.2 between scenarios; the gains are the front's "
         "knee. The *-paper-gains rows are the paper-scenario GA gains of data/gains/ moved here. "
         "**Tracks** = RMS over t >= " +
         core::FormatOrDash("%g", w0) + " s <= " + core::FormatOrDash("%g", kPracticalWindowRms) +
         " rad on each link and whole-run RMS₁+RMS₂ within " +
         core::FormatOrDash("%g", kPracticalRatio) + "× the continuous value.\n\n";
  rep += "| row | RMS 1 | RMS 2 | RMS 1, t >= " + core::FormatOrDash("%g", w0) +
         " s | RMS 2, t >= " + core::FormatOrDash("%g", w0) +
         " s | continuous RMS 1+2 | ratio | TV(τ1)/s | TV(τ2)/s | peak τ1 | peak τ2 | worst of " +
         std::to_string(S) + " seeds, t >= " + core::FormatOrDash("%g", w0) + " s | tracks |\n";
  rep += "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < p.plan.rows.size(); ++i) {
    const auto& m = p.res[i].m;
    const auto& c = p.cont[i].m;
    const RowResult& res = p.res[i];
    double worst = kNaN;
    if (res.robust_max.count("rms_window1") && res.robust_max.count("rms_window2")) {
      worst = std::max(res.robust_max.at("rms_window1"), res.robust_max.at("rms_window2"));
    }
    const bool failed = !res.summary.ok || !res.has_metrics;
    rep += "| " + p.plan.rows[i].name + " | " + core::FormatOrDash("%.4g", m.joint[0].rms) + " | " +
           core::FormatOrDash("%.4g", m.joint[1].rms) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].rms_window) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].rms_window) + " | " +
           core::FormatOrDash("%.4g", c.joint[0].rms + c.joint[1].rms) + " | " +
           core::FormatOrDash("%.2f", PracticalRatio(p, i)) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].tv_per_s) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].tv_per_s) + " | " +
           core::FormatOrDash("%.3g", m.joint[0].peak_tau) + " | " +
           core::FormatOrDash("%.3g", m.joint[1].peak_tau) + " | " +
           core::FormatOrDash("%.3g", worst) +
           (res.robust_failures ? " (" + std::to_string(res.robust_failures) + " failed)" : "") +
           " | " +
           (failed ? std::string("no (") + sim::ToString(res.summary.status) + ")"
                   : (PracticalTracks(p, i) ? "yes" : "no")) +
           " |\n";
  }
  rep += "\nAll rows in practical.csv; RMS in rad, TV in N·m/s, torques in N·m.\n\n";

  rep += "### Fronts of the three surfaces, and the weighted-sum GA\n\n";
  if (opt.plots) {
    rep +=
        "![Fig. 11 — RMS against chattering: the NSGA-II fronts of the three surfaces and the "
        "GA's results in the same objectives](fig11_practical_fronts.png)\n\n";
  }
  rep +=
      "Each surface's front (training objectives: worst over the four tuning scenarios) against "
      "the RMS-only GA tuned over the same scenarios (`" +
      std::string(kPracticalGaDir) +
      "/`): its last population and its refined best, scored in the front's objectives and "
      "constraints. Hypervolume against the front's reference point (1.1 × the worst feasible "
      "value of each objective in the front's first generation that had a feasible member); GA "
      "points that fail a constraint add nothing, as infeasible candidates do in the front's. "
      "*Lowest RMS* is each set's smallest worst-case RMS₁+RMS₂ with the chattering (TV/s) it "
      "comes with, feasible or not.\n\n";
  rep +=
      "| row | front members | front hypervolume | front: lowest RMS (TV/s) | GA points | "
      "feasible | feasible and dominated by the front | GA hypervolume | GA: lowest RMS (TV/s) "
      "|\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  auto lowest = [](double rms, double tv) {
    return core::FormatOrDash("%.4g", rms) + " (" + core::FormatOrDash("%.3g", tv) + ")";
  };
  for (const FrontComparison& f : fronts) {
    rep += "| " + f.row + " | " + std::to_string(f.members) + " | " +
           core::FormatOrDash("%.4g", f.hv_front) + " | " + lowest(f.front_rms, f.front_chatter) +
           " | " +
           (f.skipped.empty()
                ? std::to_string(f.ga_points) + " | " + std::to_string(f.ga_feasible) + " | " +
                      std::to_string(f.ga_dominated) + " | " + core::FormatOrDash("%.4g", f.hv_ga) +
                      " | " + lowest(f.ga_rms, f.ga_chatter)
                : "– | – | – | – | not compared: " + f.skipped) +
           " |\n";
  }
  rep += "\n";

  rep += "### The paper's claims, under these conditions\n\n";
  const MetricLookup value = [&](const std::string& row, const std::string& metric) {
    return r.Metric(row, metric);
  };
  const std::vector<Claim>& claims = PaperClaims();
  for (std::size_t i = 0; i < claims.size(); ++i) {
    const ClaimVerdict v = CheckClaim(claims[i], value);
    rep += std::to_string(i + 1) + ". \"" + claims[i].quote + "\": **" +
           core::NameOf(kClaimOutcomeNames, v.outcome) +
           "** in the practical scenario. Checked: " + ChecksText(claims[i], v) + ".\n";
  }
  rep += "\n";
  return rep;
}

}  // namespace smclab::exp::repro
