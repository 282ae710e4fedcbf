#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "smclab/core/fields.hpp"
#include "smclab/core/limits.hpp"
#include "smclab/core/names.hpp"
#include "smclab/core/progress.hpp"
#include "smclab/exp/study_rows.hpp"

namespace smclab::exp {

/// The reproduction as it is asked for (docs/reproduce.md): `smclab reproduce`'s options and
/// smclab.reproduce()'s keywords, its fields listed once in ReproduceRequestFields(); defaults
/// are the command's.
struct ReproduceRequest {
  std::string out{"results/paper"};
  bool retune{false};              ///< Rerun every tuning (commands recorded in the gains files).
  int seeds{20};                   ///< Robustness: noise seeds per row.
  std::uint64_t first_seed{2001};  ///< Held out from tuning (training 1, held-out 1001–1010).
  bool plots{true};
  std::vector<std::string> set;          ///< Applied to every row (e.g. sim.T=3 for a quick look).
  int threads{0};                        ///< 0 = every core.
  long max_runs{core::kDefaultMaxRuns};  ///< Refuse rows × seeds past it before any run.
};
/// Every field of ReproduceRequest, in the order --help lists them.
const core::FieldList<ReproduceRequest>& ReproduceRequestFields();

/// What a reproduction did.
struct ReproduceReport {
  std::string table;                 ///< table3.md: the short summary for the terminal.
  std::vector<std::string> written;  ///< The tables, the report and the series, in place.
  bool figures{false};               ///< fig3–fig10 drawn (PNG and PDF) beside them.
};

/// A claim of the paper as data: checks of the form
///   metric(row) relation factor × metric(other)   (or relation `bound` when other is empty),
/// with metric one of rms1, rms2, rms (their sum), tv (TV(τ1)/s + TV(τ2)/s), reach [s].
enum class Relation { kLess, kGreater };
inline constexpr core::NameTable<Relation, 2> kRelationNames{
    {{Relation::kLess, "<"}, {Relation::kGreater, ">"}}};
struct Check {
  std::string row, metric;
  Relation relation{Relation::kLess};
  double factor{1.0};
  std::string other;  ///< Empty: compare with `bound`.
  double bound{0.0};
};
struct Claim {
  std::string quote;     ///< The paper's words.
  std::string scope;     ///< How we read them, e.g. "lowest RMS in Table 3".
  std::string all_hold;  ///< Said after "confirmed" when every check holds.
  std::vector<Check> checks;
};
/// The four claims report.md checks.
const std::vector<Claim>& PaperClaims();

enum class ClaimOutcome { kConfirmed, kPartly, kNotConfirmed };
inline constexpr core::NameTable<ClaimOutcome, 3> kClaimOutcomeNames{
    {{ClaimOutcome::kConfirmed, "confirmed"},
     {ClaimOutcome::kPartly, "partly"},
     {ClaimOutcome::kNotConfirmed, "not confirmed"}}};
struct CheckResult {
  double lhs{0.0}, rhs{0.0};  ///< The two sides, rhs with its factor.
  bool holds{false};          ///< False when either side is NaN (a missing row).
};
struct ClaimVerdict {
  ClaimOutcome outcome{ClaimOutcome::kNotConfirmed};  ///< All checks hold / some / none.
  std::vector<CheckResult> checks;
};
using MetricLookup = std::function<double(const std::string& row, const std::string& metric)>;
/// The one function that judges a claim.
ClaimVerdict CheckClaim(const Claim& claim, const MetricLookup& value);

/// Runs the paper's study end to end (see docs/reproduce.md); writes table3.md,
/// table3.csv, robustness.csv, series/*.csv, report.md and, with plots, fig3–fig10 as PNG and
/// PDF, all atomically under request.out. Bad input (a bad field, a missing gains file, an
/// unwritable folder) throws before anything is written; a stop (hooks.stop) ends it after the
/// simulations in flight with core::Interrupted before any table, report or figure is written
/// (gains a retune finished stay under out/gains, an interrupted tuning leaves its checkpoint).
/// Progress: events "retune" (one per tuning) and "run" (one per simulation).
ReproduceReport Reproduce(const ReproduceRequest& request, const core::StudyHooks& hooks = {});

}  // namespace smclab::exp
