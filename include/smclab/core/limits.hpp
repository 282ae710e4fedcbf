#pragma once

#include <string>

namespace smclab::core {

/// The default cap on the simulations a command plans before its first run (docs/design.md
/// §8): bench's matrix, reproduce's rows × --seeds, tune's training and held-out
/// scenarios (each). A plan is held in memory whole — a run's task and result take about 1 KB,
/// so 10⁶ of them about 1 GB — and 10⁶ runs of even a one-second scenario are hours of work on
/// one machine. Past it the command refuses before any work (exit 2) instead of allocating for
/// minutes; --max-runs raises it for a user who means it.
inline constexpr long kDefaultMaxRuns = 1'000'000;

/// What one planned run holds while its plan is in memory (its task and its result, no
/// trajectory): measured at about 1 KB; 4 KB keeps the estimate on the safe side.
inline constexpr double kBytesPerPlannedRun = 4096.0;

/// MemAvailable of /proc/meminfo in bytes (what can be allocated without swapping), or a
/// negative number where it cannot be read.
double AvailableMemoryBytes();

/// Throws ConfigError(option, typed, ...) when `planned` (what `typed` makes the command plan,
/// described by `what`, e.g. "rows × seeds") exceeds `cap`, or when the plan would not fit in
/// the memory this machine has available (a raised --max-runs is then still refused, exit 2,
/// instead of ending in bad_alloc).
/// Throws core::FieldError naming `field` (the request's field that sets the count).
void CheckPlannedRuns(double planned, long cap, const std::string& field, const std::string& typed,
                      const std::string& what);

/// Throws ConfigError(key, typed, ...) when `bytes` of `what` would not fit in the memory this
/// machine has available.
void CheckFitsInMemory(double bytes, const std::string& key, const std::string& typed,
                       const std::string& what, const std::string& remedy);

}  // namespace smclab::core
