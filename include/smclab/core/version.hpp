#pragma once

#include <string>

namespace smclab::core {

/// smclab's version (CMake's project() VERSION), e.g. "0.1.0".
const char* Version();
/// The commit the build was configured at (12 hex digits; "unknown" outside a git checkout).
const char* Commit();
/// "smclab 0.1.0 (commit 0123456789ab)": what --version prints and the outputs record.
std::string VersionLine();

}  // namespace smclab::core
