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

inline int Lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

struct BadCase {
  std::string args;
  std::string expect;  // a piece of the one-line message
};

inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.args; }

}  // namespace smclab::testing
