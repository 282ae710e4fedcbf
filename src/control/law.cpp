// The law registry (include/smclab/control/law.hpp, docs/laws.md): the built-in laws of
// src/control/laws.cpp first, then those registered by RegisterLaw, under one mutex.
#include "smclab/control/law.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "smclab/control/controller_spec.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/suggest.hpp"

namespace smclab::control {

std::vector<LawDefinition> BuiltinLaws();  // laws.cpp

namespace {

struct Registry {
  std::mutex mu;
  std::vector<std::shared_ptr<const LawDefinition>> laws;
  std::size_t generation{0};
};

Registry& TheRegistry() {
  static Registry* r = [] {
    auto* reg = new Registry;  // never destroyed: laws may be looked up during static teardown
    for (LawDefinition& law : BuiltinLaws()) {
      reg->laws.push_back(std::make_shared<const LawDefinition>(std::move(law)));
    }
    return reg;
  }();
  return *r;
}

bool ValidName(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

void Check(const LawDefinition& law,
           const std::vector<std::shared_ptr<const LawDefinition>>& known) {
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("law '" + law.kind + "': " + why);
  };
  if (!ValidName(law.kind)) bad("its kind must be lower-case letters, digits, '-' and '_'");
  const auto& reserved = ReservedSections();
  if (std::find(reserved.begin(), reserved.end(), law.kind) != reserved.end()) {
    bad("'" + law.kind + "' is a section of smclab's own keys");
  }
  if (!law.make && !law.build) bad("it has no factory (make)");
  for (const auto& other : known) {
    if (other->kind == law.kind) bad("a law of that kind is already registered");
    for (const Preset& p : other->presets) {
      for (const Preset& q : law.presets) {
        if (p.name == q.name) bad("preset '" + q.name + "' is already registered");
      }
    }
  }
  for (std::size_t i = 0; i < law.params.size(); ++i) {
    const LawParam& p = law.params[i];
    if (p.name.empty() || p.name.find_first_of(".= ,") != std::string::npos) {
      bad("parameter " + std::to_string(i + 1) + " needs a name without '.', '=', ',' or spaces");
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (law.params[k].name == p.name) bad("parameter '" + p.name + "' is declared twice");
    }
    const std::optional<double> d = core::ParseDouble(p.default_value);
    if (!d || !p.range.Contains(*d)) {
      bad("the default of '" + p.name + "', '" + p.default_value + "', must be " +
          p.range.Describe());
    }
    if (p.gene) {
      const GeneBounds& g = *p.gene;
      if (!(g.lo < g.hi) || !p.range.Contains(g.lo) || !p.range.Contains(g.hi) ||
          (g.log && !(g.lo > 0.0))) {
        bad("the gene bounds of '" + p.name + "' must satisfy lo < hi inside " +
            p.range.Describe() + (g.log ? ", lo > 0 on a log scale" : ""));
      }
    }
  }
}

}  // namespace

const std::vector<std::string>& ReservedSections() {
  // Every section smclab's own keys use (a test keeps this list equal to the registry's).
  static const std::vector<std::string> sections = {"controller", "mass",  "metrics", "noise",
                                                    "payload",    "plant", "ref",     "sim",
                                                    "solver",     "switch"};
  return sections;
}

const VecN& LawValues::Get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("law parameter '" + name + "' is not declared");
  return it->second;
}

VecN& LawValues::Mutable(const std::string& name) {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("law parameter '" + name + "' is not declared");
  return it->second;
}

void RegisterLaw(LawDefinition law) {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mu);
  Check(law, r.laws);
  for (Preset& p : law.presets) {
    const bool has_kind = std::any_of(p.values.begin(), p.values.end(),
                                      [](const auto& kv) { return kv.first == "controller.kind"; });
    if (!has_kind) p.values.insert(p.values.begin(), {"controller.kind", law.kind});
  }
  r.laws.push_back(std::make_shared<const LawDefinition>(std::move(law)));
  ++r.generation;
}

std::vector<std::shared_ptr<const LawDefinition>> Laws() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mu);
  return r.laws;
}

std::size_t LawGeneration() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mu);
  return r.generation;
}

std::shared_ptr<const LawDefinition> FindLaw(const std::string& kind) {
  std::string names;
  std::vector<std::string> kinds;
  for (const auto& law : Laws()) {
    if (law->kind == kind) return law;
    names += (names.empty() ? "" : ", ") + law->kind;
    kinds.push_back(law->kind);
  }
  throw core::ConfigError("controller.kind", kind,
                          "must be one of " + names + core::DidYouMean(kind, kinds));
}

bool PresetNeedsModel(const std::string& name) {
  for (const auto& [key, value] : FindPreset(name).values) {
    if (key == "controller.kind") return FindLaw(value)->needs_model;
  }
  return false;
}

bool IsAnotherLawsKey(const std::string& key, const std::string& kind) {
  const std::string section = key.substr(0, key.find('.'));
  if (section == kind || section == "controller") return false;
  const auto laws = Laws();
  return std::any_of(laws.begin(), laws.end(), [&](const auto& l) { return l->kind == section; });
}

}  // namespace smclab::control
