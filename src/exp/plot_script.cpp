#include "plot_script.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/data_path.hpp"
#include "smclab/core/error.hpp"

extern char** environ;

namespace smclab::exp {

void RunPlotScript(const std::string& script, const std::string& arg,
                   const std::atomic<bool>* stop) {
  const std::string python = "/usr/bin/python3";
  // The installed script (<prefix>/share/smclab/plots), else the source tree's experiments/.
  const std::string path = core::DataFile("plots/" + script, "experiments/" + script);
  if (path.empty()) {
    throw core::WriteError("plotting failed: no " + script + " under " + core::DataDirectory() +
                           "/plots (is smclab installed? --no-plots skips the figures)");
  }
  const std::string shown = python + " " + path + " " + arg;
  // Spawned directly, no shell: a quote or a space in a path is just a character.
  std::vector<std::string> args = {python, path, arg};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);  // stdout quiet
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);  // its own group: no terminal signals
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, python.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    throw core::WriteError("plotting failed: " + shown + ": " + std::strerror(rc) +
                           " (needs python3-matplotlib; --no-plots skips the figures)");
  }
  int status = 0;
  bool stopped = false;
  while (true) {  // waited for, polling the stop flag every 20 ms
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) throw core::WriteError("plotting failed: " + shown);
    if (!stopped && stop != nullptr && stop->load()) {
      ::kill(pid, SIGTERM);
      stopped = true;
    }
    const timespec nap{0, 20'000'000};
    ::nanosleep(&nap, nullptr);
  }
  if (stopped) {
    throw core::Interrupted(
        "stopped while the figures were drawn; nothing of the new result "
        "was written, the earlier one is as it was");
  }
  if (WIFSIGNALED(status)) {
    throw core::WriteError("plotting failed: " + shown + " was ended by signal " +
                           std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) +
                           ")");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw core::WriteError("plotting failed: " + shown +
                           " (needs python3-matplotlib; --no-plots skips the figures)");
  }
}

}  // namespace smclab::exp
