// libFuzzer target: the INI configuration parser (core::Config::MergeIniText) and every typed
// getter on what it stored. Bad input must end in ConfigError or InputError (the one-line
// messages of the commands); any other exception, a crash or undefined behaviour is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "smclab/core/config.hpp"
#include "smclab/core/error.hpp"

namespace {

const smclab::core::ParamRegistry& Registry() {
  static const smclab::core::ParamRegistry r = [] {
    smclab::core::ParamRegistry reg;
    reg.Add({"solver.rtol", "1e-6", "-", "a double in (0, 1)"});
    reg.Add({"solver.max_steps", "5000", "-", "an int"});
    reg.Add({"controller.Kv", "50", "-", "a pair"});
    reg.Add({"mass.step_times", "5,12.5", "s", "a list"});
    reg.Add({"sim.mode", "continuous", "-", "a string"});
    reg.Add({"noise.enabled", "true", "-", "a bool"});
    return reg;
  }();
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace smclab::core;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Config c(Registry());
  try {
    c.MergeIniText(text, "fuzz.ini");
  } catch (const ConfigError&) {
    return 0;
  } catch (const InputError&) {
    return 0;
  }
  auto quietly = [](auto&& f) {
    try {
      f();
    } catch (const ConfigError&) {
    }
  };
  quietly([&] { (void)c.GetDouble("solver.rtol", Range{0.0, 1.0, true, true}); });
  quietly([&] { (void)c.GetInt("solver.max_steps", 1, 100000000); });
  quietly([&] { (void)c.GetVec2("controller.Kv", Range::Positive()); });
  quietly([&] { (void)c.GetList("mass.step_times", Range::NonNegative()); });
  quietly([&] { (void)c.GetBool("noise.enabled"); });
  (void)c.GetString("sim.mode");
  return 0;
}
