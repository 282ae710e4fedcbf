// The one place the version and the commit are compiled in (CMakeLists.txt defines them for this
// file only, so a new commit rebuilds this file alone after cmake is re-run).
#include "smclab/core/version.hpp"

namespace smclab::core {

const char* Version() { return SMCLAB_VERSION; }
const char* Commit() { return SMCLAB_COMMIT; }
std::string VersionLine() {
  return std::string("smclab ") + Version() + " (commit " + Commit() + ")";
}

}  // namespace smclab::core
