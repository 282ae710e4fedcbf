// libFuzzer target: the bench suite file (exp::ParseRows, the reader of data/bench_suite.csv and
// the reproduction's row tables) and the plan bench makes of the rows it accepts (presets,
// settings validated by building every run's configuration). Bad input must end in
// core::InputError or core::ConfigError; an accepted suite has unique, well-formed names and
// known presets. A crash, another exception or undefined behaviour is a bug.
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "smclab/core/error.hpp"
#include "smclab/exp/bench.hpp"
#include "smclab/exp/reproduce.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace smclab;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<exp::RowSpec> rows;
  try {
    rows = exp::ParseRows(text, "fuzz.csv");
  } catch (const core::InputError&) {
    return 0;
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string& n = rows[i].name;
    if (n.empty()) std::abort();
    for (char ch : n) {
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' ||
            ch == '+')) {
        std::abort();
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (rows[j].name == n) std::abort();
    }
    // Gains files are read by the configuration parser (fuzz_config); the fuzzer's paths would
    // only probe this machine's file system.
    rows[i].gains.clear();
  }
  exp::BenchRequest spec;
  spec.seeds = 1;
  spec.profiles = {"constant"};
  spec.switching = {"smooth"};
  try {
    const std::vector<exp::BenchTask> tasks = exp::PlanBench(spec, rows);
    if (tasks.size() != rows.size()) std::abort();  // one run per row on a 1×1×1 matrix
  } catch (const core::InputError&) {
  } catch (const core::ConfigError&) {
  } catch (const core::FieldError&) {
  }
  return 0;
}
