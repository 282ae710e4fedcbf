// Helpers shared by the command-line tests: run the smclab binary, read what it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace smclab::testing {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string out, err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `smclab ARGS` through the shell (ARGS may hold redirections and ulimit-free words).
inline Outcome RunSmclab(const std::string& args, const std::string& prefix = "") {
  static int counter = 0;
  const fs::path dir = fs::temp_directory_path() / ("smclab_cli_" + std::to_string(::getpid()));
  // The captured output's folder goes when the test process ends (ctest runs each case in its
  // own process), not left in the temporary folder by every case.
  static const struct Removed {
    fs::path path;
    ~Removed() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } removed{dir};
  fs::create_directories(dir);
  const fs::path o = dir / ("o" + std::to_string(counter)),
                 e = dir / ("e" + std::to_string(counter));
  ++counter;
  const std::string cmd = prefix + std::string(SMCLAB_BINARY) + " " + args + " >" + o.string() +
                          " 2>" + e.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(o), Slurp(e)};
}

/// A folder name of its own, removed if present. Per process: ctest -j runs the cases of one
/// suite in parallel processes.
inline fs::path FreshDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("smclab_clitest_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

/// Starts `smclab ARGS...` without a shell (stdout, and with quiet also stderr, to /dev/null);
/// returns its pid.
inline pid_t Spawn(const std::vector<std::string>& args, bool quiet_stderr = true) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<std::string> a = args;
    a.insert(a.begin(), SMCLAB_BINARY);
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    if (!::freopen("/dev/null", "w", stdout)) ::_exit(126);
    if (quiet_stderr && !::freopen("/dev/null", "w", stderr)) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Exit code, or minus the signal that ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/// A gains file without its comment lines (they name the output file and the command).
inline std::string GainsBody(const std::string& ini) {
  std::string out, line;
  std::istringstream is(ini);
  while (std::getline(is, line)) {
    if (line.empty() || line[0] != '#') out += line + "\n";
  }
  return out;
}

inline int Lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

struct BadCase {
  std::string args;
  std::string expect;  // a piece of the one-line message
};

inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.args; }

}  // namespace smclab::testing
