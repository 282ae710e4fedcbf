#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace smclab::exp {

/// One row of the reproduction's table (data/reproduce_rows.csv).
struct RowSpec {
  std::string name;    ///< "NNBTSMCWGA"
  std::string preset;  ///< "nnbtsmc"
  std::string gains;   ///< Gains INI, empty for the preset's hand gains.
  std::vector<std::string> sets;
  std::string what;                                         ///< One line on what the row is.
  double paper1{std::numeric_limits<double>::quiet_NaN()};  ///< Paper's Table 3 RMS, link 1.
  double paper2{std::numeric_limits<double>::quiet_NaN()};
};

/// Reads the rows (name,preset,gains,sets,what) and, unless paper_csv is empty, the paper's
/// Table 3 values. Throws core::InputError naming file and line.
std::vector<RowSpec> LoadRows(const std::string& rows_csv, const std::string& paper_csv);

struct ReproduceOptions {
  std::string out{"results/paper"};
  bool retune{false};              ///< Rerun every tuning (commands recorded in the gains files).
  int seeds{20};                   ///< Robustness: noise seeds per row.
  std::uint64_t first_seed{2001};  ///< Held out from tuning (training 1, held-out 1001–1010).
  bool plots{true};
  std::vector<std::string> sets;  ///< Applied to every row (e.g. sim.T=3 for a quick look).
  int threads{1};
  std::string self_exe;  ///< The smclab binary, for --retune.
  bool progress{true};
};

/// Runs the paper's study end to end (see README "Reproducing the paper"); writes table3.md,
/// table3.csv, robustness.csv, series/*.csv, report.md and, with plots, fig3–fig10 as PNG and
/// PDF, all atomically under options.out. Bad input (a missing gains file, an unwritable
/// folder) throws std::invalid_argument before anything is written. Returns a short summary
/// (the markdown table) for the terminal.
std::string Reproduce(const ReproduceOptions& options);

}  // namespace smclab::exp
