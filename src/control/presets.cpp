#include "smclab/control/presets.hpp"

#include "smclab/control/baselines.hpp"
#include "smclab/control/nn_smc_controller.hpp"
#include "smclab/core/error.hpp"

namespace smclab::control {

using core::Range;

void RegisterControlParams(core::ParamRegistry* r) {
  r->Add({"controller.preset", "", "-", "name of the preset the run started from (record)"});
  r->Add({"controller.kind", "nn-smc", "-", "control law: nn-smc | pd-gravity | computed-torque"});
  r->Add({"controller.surface", "linear", "-",
          "sliding surface: linear | terminal (16) | backstepping ((27) as printed) | "
          "backstepping-odd (27) with sgn(e), erratum E2"});
  r->Add({"controller.switching", "tanh", "-",
          "robust term v = b*sw(s): none | sign (exact, event-located) | sat | tanh | sigmoid"});
  r->Add({"controller.eps", "0.05", "rad/s", "width of a smooth switch sat/tanh/sigmoid"});
  r->Add({"controller.Kv", "50", "N*m*s/rad", "K_v of (22), one value or two per joint"});
  r->Add({"controller.b", "2", "N*m", "b of (23), robust gain"});
  r->Add({"controller.Lambda", "5", "1/s (terminal: rad^(1-phi)/s)",
          "Lambda of (16)/(27); slope of the linear surface"});
  r->Add({"controller.lambda", "0", "1/s", "lambda of (27), backstepping surfaces only"});
  r->Add({"controller.phi", "0.5", "-", "phi of (16)/(27), in (0, 1)"});
  r->Add({"controller.Fw", "100", "N*m/rad", "adaptation gain F_w: What' = F_w phi s^T"});
  r->Add({"controller.leak", "0", "1/s",
          "sigma-modification leakage kappa: What' = F_w phi s^T - kappa What (0 = paper)"});
  r->Add({"controller.W0", "0", "N*m", "initial RBF weights, every entry (paper: 0)"});
  r->Add({"controller.neurons", "7", "-", "RBF neurons n (1..64), centres from spread"});
  r->Add({"controller.spread", "1.5", "-",
          "centre levels evenly on [-spread, spread], same level in all 10 inputs"});
  r->Add({"controller.width", "10", "-", "RBF width sigma (every neuron)"});
  r->Add({"controller.centres", "", "-",
          "per-neuron centre levels l_1..l_n (overrides neurons and spread)"});
  r->Add({"controller.widths", "", "-", "per-neuron widths sigma_1..sigma_n (overrides width)"});
  r->Add(
      {"controller.Kp", "100", "N*m/rad (computed-torque: 1/s^2)", "baselines: proportional gain"});
  r->Add({"controller.Kd", "20", "N*m*s/rad (computed-torque: 1/s)", "baselines: derivative gain"});
}

const std::vector<Preset>& Presets() {
  // Hand-chosen gains (the paper states none, erratum E5). The *WGA rows of the paper use tuned
  // gains from data/gains/, not these.
  static const std::vector<Preset> presets = {
      {"nnbsmc",
       "NNBSMC: RBF-NN sliding mode, linear surface, smooth robust term (tanh)",
       {{"controller.kind", "nn-smc"},
        {"controller.surface", "linear"},
        {"controller.switching", "tanh"},
        {"controller.eps", "0.05"},
        {"controller.Kv", "50"},
        {"controller.b", "2"},
        {"controller.Lambda", "5"},
        {"controller.Fw", "100"},
        {"controller.width", "10"}}},
      {"nnbtsmc",
       "NNBTSMC: RBF-NN terminal sliding mode (16), exact sign robust term (23)",
       {{"controller.kind", "nn-smc"},
        {"controller.surface", "terminal"},
        {"controller.switching", "sign"},
        {"controller.Kv", "50"},
        {"controller.b", "2"},
        {"controller.Lambda", "2"},
        {"controller.phi", "0.7"},
        {"controller.Fw", "100"},
        {"controller.width", "10"}}},
      {"nnbbtsmc",
       "NNBBTSMC: RBF-NN backstepping terminal sliding mode, (27) as printed, no robust term",
       {{"controller.kind", "nn-smc"},
        {"controller.surface", "backstepping"},
        {"controller.switching", "none"},
        {"controller.Kv", "50"},
        {"controller.b", "0"},
        {"controller.Lambda", "10"},
        {"controller.lambda", "1"},
        {"controller.phi", "0.5"},
        {"controller.Fw", "100"},
        {"controller.width", "10"}}},
      {"pd-gravity",
       "baseline: PD plus gravity compensation with the true masses",
       {{"controller.kind", "pd-gravity"}, {"controller.Kp", "400"}, {"controller.Kd", "40"}}},
      {"computed-torque",
       "oracle baseline: computed torque with the exact model (knows m(t) and F, not tau_d)",
       {{"controller.kind", "computed-torque"}, {"controller.Kp", "100"}, {"controller.Kd", "20"}}},
  };
  return presets;
}

const Preset& FindPreset(const std::string& name) {
  std::string names;
  for (const auto& p : Presets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw core::ConfigError("--controller", name, "must be one of " + names);
}

void ApplyPreset(const Preset& preset, core::Config* config) {
  config->Set("controller.preset", preset.name, "preset " + preset.name);
  for (const auto& [k, v] : preset.values) config->Set(k, v, "preset " + preset.name);
}

std::vector<core::GeneSpec> DeclareGenes(const core::Config& c) {
  std::vector<core::GeneSpec> genes;
  auto pair = [&](const std::string& base, const std::string& key, double lo, double hi, bool log,
                  Range domain) {
    for (int j = 0; j < 2; ++j) {
      genes.push_back({base + std::to_string(j + 1), key, j, lo, hi, log, domain});
    }
  };
  const std::string& kind = c.GetString("controller.kind");
  if (kind == "pd-gravity" || kind == "computed-torque") {
    pair("Kp", "controller.Kp", 1.0, 2000.0, true, Range::Positive());
    pair("Kd", "controller.Kd", 1.0, 500.0, true, Range::Positive());
    return genes;
  }
  const SurfaceKind surface =
      ParseSurfaceKind("controller.surface", c.GetString("controller.surface"));
  const core::SwitchKind sw =
      core::ParseSwitchKind("controller.switching", c.GetString("controller.switching"));
  pair("Kv", "controller.Kv", 1.0, 500.0, true, Range::Positive());
  if (sw != core::SwitchKind::kNone)
    pair("b", "controller.b", 0.0, 20.0, false, Range::NonNegative());
  pair("Lambda", "controller.Lambda", 0.1, 20.0, true, Range::Positive());
  if (surface == SurfaceKind::kBacksteppingLiteral || surface == SurfaceKind::kBacksteppingOdd) {
    pair("lambda", "controller.lambda", 0.0, 20.0, false, Range::NonNegative());
  }
  if (surface != SurfaceKind::kLinear) {
    pair("phi", "controller.phi", 0.05, 0.95, false, Range::OpenUnit());
  }
  pair("Fw", "controller.Fw", 1.0, 1000.0, true, Range::NonNegative());
  if (sw == core::SwitchKind::kSat || sw == core::SwitchKind::kTanh ||
      sw == core::SwitchKind::kSigmoid) {
    genes.push_back({"eps", "controller.eps", -1, 1e-3, 1.0, true, Range::Positive()});
  }
  genes.push_back({"width", "controller.width", -1, 0.5, 50.0, true, Range::Positive()});
  genes.push_back({"spread", "controller.spread", -1, 0.0, 3.0, false, Range::NonNegative()});
  return genes;
}

std::unique_ptr<Controller> ControllerFromConfig(const core::Config& c,
                                                 const plant::Scenario& scenario) {
  const std::string& kind = c.GetString("controller.kind");
  if (kind == "pd-gravity" || kind == "computed-torque") {
    PdParams p;
    p.Kp = c.GetVec2("controller.Kp", Range::Positive());
    p.Kd = c.GetVec2("controller.Kd", Range::Positive());
    if (kind == "pd-gravity") return std::make_unique<PdGravityController>(p, scenario.arm);
    return std::make_unique<ComputedTorqueController>(p, scenario.arm);
  }
  if (kind != "nn-smc") {
    throw core::ConfigError("controller.kind", kind,
                            "must be one of nn-smc, pd-gravity, computed-torque");
  }
  NnSmcParams p;
  p.surface.kind = ParseSurfaceKind("controller.surface", c.GetString("controller.surface"));
  p.surface.Lambda = c.GetVec2("controller.Lambda", Range::Positive());
  p.surface.lambda = c.GetVec2("controller.lambda", Range::NonNegative());
  if (p.surface.kind == SurfaceKind::kLinear) {
    p.surface.phi = c.GetVec2("controller.phi");
  } else {
    try {
      p.surface.phi = c.GetVec2("controller.phi", Range::OpenUnit());
    } catch (const core::ConfigError&) {
      throw core::ConfigError(
          "controller.phi", c.GetString("controller.phi"),
          std::string("must be in (0, 1) for the ") + ToString(p.surface.kind) + " surface");
    }
  }
  p.robust = core::ParseSwitchKind("controller.switching", c.GetString("controller.switching"));
  p.eps = c.GetDouble("controller.eps", Range::Positive());
  p.Kv = c.GetVec2("controller.Kv", Range::Positive());
  p.b = c.GetVec2("controller.b", Range::NonNegative());
  p.Fw = c.GetVec2("controller.Fw", Range::NonNegative());
  p.leak = c.GetDouble("controller.leak", Range::NonNegative());
  p.W0 = c.GetDouble("controller.W0");

  const auto levels = c.GetList("controller.centres");
  const auto widths = c.GetList("controller.widths", Range::Positive());
  const double width = c.GetDouble("controller.width", Range::Positive());
  RbfNetwork rbf = [&] {
    if (!levels.empty()) {
      return RbfNetwork::FromLevels(levels, widths.empty() ? std::vector<double>{width} : widths);
    }
    const int n = c.GetInt("controller.neurons", 1, kMaxNeurons);
    const double spread = c.GetDouble("controller.spread", Range::NonNegative());
    return RbfNetwork::FromLevels(RbfNetwork::UniformLevels(n, spread),
                                  widths.empty() ? std::vector<double>{width} : widths);
  }();
  std::string name = c.GetString("controller.preset");
  if (name.empty()) name = "nn-smc";
  return std::make_unique<NnSmcController>(name, p, std::move(rbf));
}

}  // namespace smclab::control
