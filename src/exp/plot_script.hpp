#pragma once

#include <atomic>
#include <string>

namespace smclab::exp {

/// Runs the figure script <script> ARG (installed under <prefix>/share/smclab/plots, or the
/// source tree's experiments/: core::DataFile) with Debian's /usr/bin/python3 (matplotlib from
/// python3-matplotlib, never PyPI). The script runs in its own process group, so a Ctrl-C at
/// the terminal reaches smclab alone; when `stop` is set while it draws, it is ended and
/// core::Interrupted is thrown (the figures are drawn on a staged result: nothing of it is in
/// place yet, core::OutputSet). Throws core::WriteError naming the command when it fails: the
/// figures cannot be written, so the result is not (exit 4).
void RunPlotScript(const std::string& script, const std::string& arg,
                   const std::atomic<bool>* stop);

}  // namespace smclab::exp
