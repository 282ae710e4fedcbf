#pragma once

// The law registry: everything smclab knows about a control law — its name (controller.kind),
// its keys with defaults, units and help, its presets, its tunable genes and its factory — in
// one definition, registered once. The built-in laws (nn-smc, pd-gravity, computed-torque) are
// registered through it like any other; docs/laws.md walks through adding one.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "smclab/control/controller.hpp"
#include "smclab/control/presets.hpp"
#include "smclab/core/config.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::control {

struct ControllerSpec;
struct Gene;

/// A tuning range for a law parameter: the GA searches [lo, hi], on a log scale when `log`.
struct GeneBounds {
  double lo{0.0};
  double hi{1.0};
  bool log{false};
};

/// One numeric parameter of a law, read from the key `<kind>.<name>` (e.g. `super-twisting.k1`):
/// one value for every joint or (per_joint) n comma-separated values, checked against `range`.
/// A parameter with `gene` bounds is tunable (one gene per joint when per_joint).
struct LawParam {
  std::string name;           ///< "k1": the key is <kind>.k1, the genes k1_1 ... (or k1).
  std::string default_value;  ///< Text, as a key's default.
  std::string unit;           ///< SI unit or "-".
  std::string help;           ///< One line.
  bool per_joint{true};
  core::Range range{core::Range::Any()};
  std::optional<GeneBounds> gene;
};

/// The values of a law's parameters as the run reads them, by parameter name: n values for a
/// per-joint parameter, one for a scalar.
class LawValues {
 public:
  /// Throws std::out_of_range naming the parameter when the law did not declare it.
  const VecN& Get(const std::string& name) const;
  double Scalar(const std::string& name) const { return Get(name)[0]; }
  VecN& Mutable(const std::string& name);
  void Set(const std::string& name, VecN v) { values_[name] = std::move(v); }
  const std::map<std::string, VecN>& all() const { return values_; }

 private:
  std::map<std::string, VecN> values_;
};

/// What a law's factory is given: the values of its parameters and the scenario (the arm, for
/// the joint count and any model a law uses).
using LawFactory = std::function<std::unique_ptr<Controller>(
    const std::string& name, const LawValues& values, const plant::Scenario& scenario)>;

/// A control law, whole. A law with `params` and `make` needs nothing else: its keys, its genes,
/// reading its keys and the "not used" warnings follow from the parameter list. The built-in laws
/// keep their typed parameter structs (ControllerSpec::nn, ::pd) and supply `read`, `genes`,
/// `unused` and `build` themselves.
struct LawDefinition {
  std::string kind;     ///< controller.kind; lower-case letters, digits, '-' and '_'.
  std::string summary;  ///< One line, for `smclab list` and the docs.
  std::vector<LawParam> params;
  std::vector<Preset> presets;  ///< Named starting points (controller.kind set in each).
  /// The law reads a model file's kinematics or dynamics (plant::Manipulator::model()): it
  /// refuses the paper's arm, and the contract tests run it on the PUMA 560.
  bool needs_model{false};
  LawFactory make;

  // The built-in laws' own hooks (empty for a law defined by params and make):
  std::vector<core::ParamSpec> keys;  ///< Keys beyond params (the built-ins': controller.*).
  std::function<void(const core::Config&, int joints, ControllerSpec*)> read;
  std::function<std::vector<Gene>(const ControllerSpec&)> genes;
  /// Why a controller.* key the user set changes nothing for this spec; "" when it is used.
  std::function<std::string(const std::string& key, const ControllerSpec&)> unused;
  std::function<std::unique_ptr<Controller>(const ControllerSpec&, const plant::Scenario&)> build;

  /// The key of parameter `name`: "<kind>.<name>".
  std::string KeyOf(const std::string& name) const { return kind + "." + name; }
};

/// Adds a law. Throws std::invalid_argument on a malformed or clashing definition (a kind or a
/// preset already known, a reserved section name, a parameter without a name or with a default
/// outside its range, a gene's bounds outside the range). Register before configurations are
/// resolved: a configuration resolved earlier does not know the new keys.
void RegisterLaw(LawDefinition law);
/// Every law, the built-ins first, in registration order.
std::vector<std::shared_ptr<const LawDefinition>> Laws();
/// The law of controller.kind `kind`; ConfigError("controller.kind", kind, "must be one of ...").
std::shared_ptr<const LawDefinition> FindLaw(const std::string& kind);
/// Whether preset `name`'s law needs an arm from a model file (LawDefinition::needs_model).
bool PresetNeedsModel(const std::string& name);
/// Changes every time a law is registered (the parameter registry is rebuilt from it).
std::size_t LawGeneration();

/// Registers a law at static initialisation, in the file that defines it:
///   const control::LawRegistrar kRegistrar{MakeMyLaw()};
/// (in an executable's own sources; a static library drops unreferenced objects, so the library's
/// built-in laws are listed in src/control/laws.cpp instead).
struct LawRegistrar {
  explicit LawRegistrar(LawDefinition law) { RegisterLaw(std::move(law)); }
};

/// True for a key of a registered law's own section other than `kind`'s: another law's
/// parameter, which changes nothing of a run of `kind` and is in none of its outputs (its
/// metrics.json, its tuning's fingerprint), so that registering a law changes no other output.
bool IsAnotherLawsKey(const std::string& key, const std::string& kind);

/// The first sections of smclab's own keys, which a law's kind may not take.
const std::vector<std::string>& ReservedSections();

}  // namespace smclab::control
