#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "smclab/control/controller.hpp"
#include "smclab/core/config.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::control {

/// A named controller configuration: the paper's controllers and the baselines. A preset is a
/// set of controller.* defaults; config files and --set override them.
struct Preset {
  std::string name;
  std::string description;
  std::vector<std::pair<std::string, std::string>> values;  ///< controller.* key, value
};

/// Every registered law's presets, in registration order: nnbsmc, nnbtsmc, nnbbtsmc, pd-gravity,
/// computed-torque, then those of laws registered later (law.hpp).
std::vector<Preset> Presets();
/// Throws core::ConfigError("--controller", name, "must be one of ...") for an unknown name.
Preset FindPreset(const std::string& name);
/// Sets the preset's values into config with origin "preset <name>".
void ApplyPreset(const Preset& preset, core::Config* config);

/// Registers controller.preset, controller.kind and every registered law's keys.
void RegisterControlParams(core::ParamRegistry* registry);
/// MakeController(ControllerSpecFromConfig(config), scenario) (controller_spec.hpp). Throws
/// ConfigError/InputError.
std::unique_ptr<Controller> ControllerFromConfig(const core::Config& config,
                                                 const plant::Scenario& scenario);

}  // namespace smclab::control
