#pragma once

#include <string>

namespace smclab::exp {

/// Runs experiments/<script> OUT_DIR with Debian's /usr/bin/python3 (matplotlib from
/// python3-matplotlib, never PyPI). Throws std::runtime_error naming the command when it fails.
void RunPlotScript(const std::string& script, const std::string& out_dir);

}  // namespace smclab::exp
