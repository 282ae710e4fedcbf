#pragma once

#include <string>

namespace smclab::core {

/// Where smclab's shipped files are: the data (gains, scenarios, robots, tables, suites) under
/// data/ and the figure scripts under plots/. In order: $SMCLAB_DATA_DIR when it is set (and
/// only there: an installed tree moved elsewhere, or a test that must not see the source tree);
/// else the installed <prefix>/share/smclab; else, for a build run from its source tree, the
/// tree itself (`source_relative` in it). Returns "" when none holds it.
std::string DataFile(const std::string& relative, const std::string& source_relative);

/// The directory DataFile looks in first ($SMCLAB_DATA_DIR, else <prefix>/share/smclab).
std::string DataDirectory();

}  // namespace smclab::core
