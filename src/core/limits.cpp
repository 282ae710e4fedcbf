#include "smclab/core/limits.hpp"

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"

namespace smclab::core {

void CheckPlannedRuns(double planned, long cap, const std::string& option, const std::string& typed,
                      const std::string& what) {
  if (planned <= static_cast<double>(cap)) return;
  throw ConfigError(option, typed,
                    "plans " + FormatNumber("%.4g", planned) + " runs (" + what +
                        "), past --max-runs = " + std::to_string(cap) +
                        " (a plan is held in memory whole; raise --max-runs if you mean it)");
}

}  // namespace smclab::core
