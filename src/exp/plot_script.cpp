#include "smclab/exp/plot_script.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <stdexcept>

namespace smclab::exp {

void RunPlotScript(const std::string& script, const std::string& out_dir) {
  const std::string path = std::string(SMCLAB_SOURCE_DIR) + "/experiments/" + script;
  const std::string cmd = "/usr/bin/python3 '" + path + "' '" + out_dir + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error("plotting failed: " + cmd +
                             " (needs python3-matplotlib; --no-plots skips the figures)");
  }
}

}  // namespace smclab::exp
