#include "smclab/core/limits.hpp"

#include <fstream>

#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"

namespace smclab::core {

double AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return -1.0;
}

void CheckFitsInMemory(double bytes, const std::string& key, const std::string& typed,
                       const std::string& what, const std::string& remedy) {
  const double available = AvailableMemoryBytes();
  if (available < 0.0 || bytes <= available) return;
  throw ConfigError(key, typed,
                    "needs about " + FormatNumber("%.3g", bytes / 1e9) + " GB for " + what +
                        ", more than the " + FormatNumber("%.3g", available / 1e9) +
                        " GB this machine has available; " + remedy);
}

void CheckPlannedRuns(double planned, long cap, const std::string& field, const std::string& typed,
                      const std::string& what) {
  if (planned > static_cast<double>(cap)) {
    throw FieldError(field, typed,
                     "plans " + FormatNumber("%.4g", planned) + " runs (" + what +
                         "), past {max_runs} = " + std::to_string(cap) +
                         " (a plan is held in memory whole; raise {max_runs} if you mean it)");
  }
  try {
    CheckFitsInMemory(planned * kBytesPerPlannedRun, field, typed,
                      "a plan of " + FormatNumber("%.4g", planned) + " runs (" + what + ")",
                      "plan fewer runs");
  } catch (const ConfigError& e) {
    throw FieldError(field, typed, e.allowed());
  }
}

}  // namespace smclab::core
