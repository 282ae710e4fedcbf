// The built-in control laws, registered as any law is (law.hpp, docs/laws.md): the RBF-NN
// sliding-mode law of the paper (nn-smc, with its presets nnbsmc, nnbtsmc and nnbbtsmc) and the
// model-based baselines (pd-gravity, computed-torque), and the task-space sliding-mode law of an
// arm from a model file (task-smc). A law added to the library is one file
// and one line in BuiltinLaws() below.
#include <string>
#include <vector>

#include "smclab/control/controller_spec.hpp"
#include "smclab/control/law.hpp"
#include "smclab/core/error.hpp"

namespace smclab::control {

void AddGene(std::vector<Gene>* genes, const std::string& name, const std::string& key,
             int component, double lo, double hi, bool log, core::Range domain, GeneField field);

LawDefinition TaskSpaceSmcLaw();  // src/control/task_space_law.cpp

namespace {

using core::Range;

// One gene per joint and gain: the spec's per-joint values have the arm's size.
void PerJoint(std::vector<Gene>* genes, int joints, const std::string& base, const std::string& key,
              double lo, double hi, bool log, Range domain, GeneField field) {
  for (int j = 0; j < joints; ++j) {
    AddGene(genes, base + std::to_string(j + 1), key, j, lo, hi, log, domain, field);
  }
}

void ReadNnSmc(const core::Config& c, int joints, ControllerSpec* spec) {
  const auto per_joint = [&](const char* key, const Range& range = Range::Any()) {
    return c.GetJoints(key, joints, range);
  };
  NnSmcParams& p = spec->nn;
  p.surface.kind = ParseSurfaceKind("controller.surface", c.GetString("controller.surface"));
  p.surface.Lambda = per_joint("controller.Lambda", Range::Positive());
  p.surface.lambda = per_joint("controller.lambda", Range::NonNegative());
  p.surface.beta = per_joint("controller.beta", Range::Positive());
  p.surface.gamma = per_joint("controller.gamma");
  if (p.surface.kind == SurfaceKind::kNonsingularTerminal) {
    p.surface.gamma = per_joint("controller.gamma", {1.0, 2.0, true, true});
  }
  if (p.surface.kind == SurfaceKind::kLinear ||
      p.surface.kind == SurfaceKind::kNonsingularTerminal) {
    p.surface.phi = per_joint("controller.phi");
  } else {
    try {
      p.surface.phi = per_joint("controller.phi", Range::OpenUnit());
    } catch (const core::ConfigError&) {
      throw core::ConfigError(
          "controller.phi", c.GetString("controller.phi"),
          std::string("must be in (0, 1) for the ") + ToString(p.surface.kind) + " surface");
    }
  }
  p.robust = core::ParseSwitchKind("controller.switching", c.GetString("controller.switching"));
  p.eps = c.GetDouble("controller.eps", Range::Positive());
  p.Kv = per_joint("controller.Kv", Range::Positive());
  p.b = per_joint("controller.b", Range::NonNegative());
  p.Fw = per_joint("controller.Fw", Range::NonNegative());
  p.leak = c.GetDouble("controller.leak", Range::NonNegative());
  p.W0 = c.GetDouble("controller.W0");
  p.freeze_when_saturated =
      core::ParseName(kSaturatedAdaptationNames, "controller.saturated_adaptation",
                      c.GetString("controller.saturated_adaptation")) ==
      SaturatedAdaptation::kFreeze;
  RbfSpec& r = spec->rbf;
  r.levels = c.GetList("controller.centres");
  r.widths = c.GetList("controller.widths", Range::Positive());
  r.width = c.GetDouble("controller.width", Range::Positive());
  if (r.levels.empty()) {
    r.neurons = c.GetInt("controller.neurons", 1, kMaxNeurons);
    r.spread = c.GetDouble("controller.spread", Range::NonNegative());
  }
}

std::vector<Gene> NnSmcGenes(const ControllerSpec& spec) {
  std::vector<Gene> genes;
  const int joints = static_cast<int>(spec.nn.Kv.size());
  const auto pair = [&](const std::string& base, const std::string& key, double lo, double hi,
                        bool log, Range domain, GeneField field) {
    PerJoint(&genes, joints, base, key, lo, hi, log, domain, field);
  };
  const auto one = [&](const std::string& name, const std::string& key, int component, double lo,
                       double hi, bool log, Range domain, GeneField field) {
    AddGene(&genes, name, key, component, lo, hi, log, domain, field);
  };
  const SurfaceKind surface = spec.nn.surface.kind;
  const core::SwitchKind sw = spec.nn.robust;
  // K_v multiplies s: in rad/s for the paper's surfaces, in rad for the non-singular terminal
  // one, whose useful gains are an order of magnitude larger.
  const bool nonsingular = surface == SurfaceKind::kNonsingularTerminal;
  pair("Kv", "controller.Kv", 1.0, nonsingular ? 5000.0 : 500.0, true, Range::Positive(),
       GeneField::kKv);
  if (sw == core::SwitchKind::kSign) {
    // The exact sign holds a sliding surface only while b dominates the disturbance and the
    // network's error (Theorem 1): below 5 N·m (five times the paper's disturbance bound) tuned
    // gains lost their surfaces on held-out noise near e = 0, in bursts of crossings that end
    // the run as Zeno (docs/tune.md). Smooth switches have no such edge.
    pair("b", "controller.b", 5.0, 20.0, false, Range::NonNegative(), GeneField::kB);
  } else if (sw != core::SwitchKind::kNone) {
    pair("b", "controller.b", 0.0, 20.0, false, Range::NonNegative(), GeneField::kB);
  }
  if (nonsingular) {
    pair("beta", "controller.beta", 0.1, 100.0, true, Range::Positive(), GeneField::kBeta);
    pair("gamma", "controller.gamma", 1.05, 1.95, false, {1.0, 2.0, true, true}, GeneField::kGamma);
  } else {
    pair("Lambda", "controller.Lambda", 0.1, 20.0, true, Range::Positive(), GeneField::kLambda);
  }
  if (surface == SurfaceKind::kBacksteppingLiteral || surface == SurfaceKind::kBacksteppingOdd) {
    pair("lambda", "controller.lambda", 0.0, 20.0, false, Range::NonNegative(),
         GeneField::kLambdaBackstepping);
  }
  if (surface != SurfaceKind::kLinear && surface != SurfaceKind::kNonsingularTerminal) {
    // φ >= 1/2: on s = 0 the error's acceleration holds |e|^(2φ−1), unbounded at e = 0 for
    // φ < 1/2, where no bounded torque keeps the solution on the surface (docs/design.md §3,
    // "Zeno points"). The terminal surface (16) needs more: its slope Λφ|e|^(φ−1) at the
    // integrator's resolution (|e| ~ solver.atol) decides whether its switching can be resolved,
    // and tuned gains (Λ ≈ 20) with φ below 3/4 reached the surface near e = 0 on held-out
    // noise in bursts of crossings that end as Zeno (docs/tune.md). The paper allows (0, 1);
    // --bound phi=0.05:0.95 restores it.
    const double lo = surface == SurfaceKind::kTerminal ? kTerminalPhiMin : kBacksteppingPhiMin;
    pair("phi", "controller.phi", lo, 0.95, false, Range::OpenUnit(), GeneField::kPhi);
  }
  pair("Fw", "controller.Fw", 1.0, 1000.0, true, Range::NonNegative(), GeneField::kFw);
  if (sw == core::SwitchKind::kSat || sw == core::SwitchKind::kTanh ||
      sw == core::SwitchKind::kSigmoid) {
    one("eps", "controller.eps", -1, 1e-3, 1.0, true, Range::Positive(), GeneField::kEps);
  }
  one("width", "controller.width", -1, 0.5, 50.0, true, Range::Positive(), GeneField::kWidth);
  one("spread", "controller.spread", -1, 0.0, 3.0, false, Range::NonNegative(), GeneField::kSpread);
  return genes;
}

std::string NnSmcUnused(const std::string& key, const ControllerSpec& spec) {
  const bool baseline_key =
      key == "controller.Kp" || key == "controller.Kd" || key == "controller.model_error";
  if (baseline_key) return std::string("controller.kind = ") + kNnSmcKind;
  const SurfaceKind surface = spec.nn.surface.kind;
  const std::string surf = std::string("controller.surface = ") + ToString(surface);
  const bool backstepping =
      surface == SurfaceKind::kBacksteppingLiteral || surface == SurfaceKind::kBacksteppingOdd;
  const bool nonsingular = surface == SurfaceKind::kNonsingularTerminal;
  if (key == "controller.phi" && (surface == SurfaceKind::kLinear || nonsingular)) return surf;
  if (key == "controller.lambda" && !backstepping) return surf;
  if (key == "controller.Lambda" && nonsingular) return surf;
  if ((key == "controller.beta" || key == "controller.gamma") && !nonsingular) return surf;
  const core::SwitchKind sw = spec.nn.robust;
  const std::string swt = std::string("controller.switching = ") + core::ToString(sw);
  const bool smooth = sw == core::SwitchKind::kSat || sw == core::SwitchKind::kTanh ||
                      sw == core::SwitchKind::kSigmoid;
  if (key == "controller.eps" && !smooth) return swt + " (no smoothing width)";
  if (key == "controller.b" && sw == core::SwitchKind::kNone) return swt + " (no robust term)";
  if ((key == "controller.neurons" || key == "controller.spread") && !spec.rbf.levels.empty()) {
    return "controller.centres (explicit centres)";
  }
  if (key == "controller.width" && !spec.rbf.widths.empty()) {
    return "controller.widths (one width per neuron)";
  }
  return "";
}

LawDefinition NnSmcLaw() {
  LawDefinition law;
  law.kind = kNnSmcKind;
  law.summary = "RBF-neural-network sliding-mode control (the paper's (22)-(23)), any surface";
  std::vector<core::ParamSpec>& k = law.keys;
  k.push_back({"controller.surface", "linear", "-",
               "sliding surface: linear | terminal (16) | backstepping ((27) as printed) | "
               "backstepping-odd (27) with sgn(e), erratum E2 | nonsingular-terminal "
               "(s = e + |e'|^gamma sgn(e')/beta, Feng, Yu & Man 2002)"});
  k.push_back(
      {"controller.switching", "tanh", "-",
       "robust term v = b*sw(s): none | sign (exact, event-located) | sat | tanh | sigmoid"});
  k.push_back({"controller.eps", "0.05", "rad/s", "width of a smooth switch sat/tanh/sigmoid"});
  k.push_back({"controller.Kv", "50", "N*m*s/rad", "K_v of (22), one value or two per joint"});
  k.push_back({"controller.b", "2", "N*m", "b of (23), robust gain"});
  k.push_back({"controller.Lambda", "5", "1/s (terminal: rad^(1-phi)/s)",
               "Lambda of (16)/(27); slope of the linear surface"});
  k.push_back({"controller.lambda", "0", "1/s", "lambda of (27), backstepping surfaces only"});
  k.push_back({"controller.phi", "0.5", "-", "phi of (16)/(27), in (0, 1)"});
  k.push_back({"controller.beta", "5", "rad^(gamma-1)/s^gamma",
               "beta of the nonsingular-terminal surface, > 0"});
  k.push_back({"controller.gamma", "1.5", "-",
               "gamma = p/q of the nonsingular-terminal surface, in (1, 2)"});
  k.push_back({"controller.Fw", "100", "N*m/rad", "adaptation gain F_w: What' = F_w phi s^T"});
  k.push_back({"controller.leak", "0", "1/s",
               "sigma-modification leakage kappa: What' = F_w phi s^T - kappa What (0 = paper)"});
  k.push_back({"controller.W0", "0", "N*m", "initial RBF weights, every entry (paper: 0)"});
  k.push_back({"controller.saturated_adaptation", "freeze", "-",
               "while a joint's actuator saturates (plant.tau_max): freeze its RBF weights | "
               "integrate (the law as if unlimited)"});
  k.push_back({"controller.neurons", "7", "-", "RBF neurons n (1..64), centres from spread"});
  k.push_back({"controller.spread", "1.5", "-",
               "centre levels evenly on [-spread, spread], same level in all 10 inputs"});
  k.push_back({"controller.width", "10", "-", "RBF width sigma (every neuron)"});
  k.push_back({"controller.centres", "", "-",
               "per-neuron centre levels l_1..l_n (overrides neurons and spread)"});
  k.push_back(
      {"controller.widths", "", "-", "per-neuron widths sigma_1..sigma_n (overrides width)"});
  // Hand-chosen gains (the paper states none, erratum E5). The *WGA rows of the paper use tuned
  // gains from data/gains/, not these.
  law.presets = {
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
  };
  law.read = ReadNnSmc;
  law.genes = NnSmcGenes;
  law.unused = NnSmcUnused;
  law.build = [](const ControllerSpec& spec, const plant::Scenario& scenario) {
    return std::unique_ptr<Controller>(std::make_unique<NnSmcController>(
        spec.name, spec.nn, spec.rbf.Build(scenario.num_joints())));
  };
  return law;
}

void ReadPd(const core::Config& c, int joints, ControllerSpec* spec) {
  spec->pd.Kp = c.GetJoints("controller.Kp", joints, Range::Positive());
  spec->pd.Kd = c.GetJoints("controller.Kd", joints, Range::Positive());
  spec->pd.model_error = c.GetDouble("controller.model_error", {-1.0, 1e308, true, false});
}

std::vector<Gene> PdGenes(const ControllerSpec& spec) {
  std::vector<Gene> genes;
  const int joints = static_cast<int>(spec.pd.Kp.size());
  PerJoint(&genes, joints, "Kp", "controller.Kp", 1.0, 2000.0, true, Range::Positive(),
           GeneField::kKp);
  PerJoint(&genes, joints, "Kd", "controller.Kd", 1.0, 500.0, true, Range::Positive(),
           GeneField::kKd);
  return genes;
}

std::string PdUnused(const std::string& key, const ControllerSpec& spec) {
  const bool baseline_key =
      key == "controller.Kp" || key == "controller.Kd" || key == "controller.model_error";
  return baseline_key ? "" : "controller.kind = " + spec.kind;
}

/// A baseline: its keys (controller.Kp, Kd, model_error, registered with the first), its preset
/// and its controller class.
template <typename C>
LawDefinition Baseline(const char* kind, const char* summary, bool with_keys, Preset preset) {
  LawDefinition law;
  law.kind = kind;
  law.summary = summary;
  if (with_keys) {
    std::vector<core::ParamSpec>& k = law.keys;
    k.push_back({"controller.Kp", "100", "N*m/rad (computed-torque: 1/s^2)",
                 "baselines: proportional gain"});
    k.push_back(
        {"controller.Kd", "20", "N*m*s/rad (computed-torque: 1/s)", "baselines: derivative gain"});
    k.push_back(
        {"controller.model_error", "0", "-",
         "baselines: the nominal model's inertial parameters are 1 + this times the true ones "
         "(> -1; 0 = exact)"});
  }
  law.presets = {std::move(preset)};
  law.read = ReadPd;
  law.genes = PdGenes;
  law.unused = PdUnused;
  law.build = [](const ControllerSpec& spec, const plant::Scenario& scenario) {
    return std::unique_ptr<Controller>(std::make_unique<C>(spec.pd, scenario.arm));
  };
  return law;
}

}  // namespace

std::vector<LawDefinition> BuiltinLaws() {
  std::vector<LawDefinition> laws;
  laws.push_back(NnSmcLaw());
  laws.push_back(Baseline<PdGravityController>(
      kPdGravityKind, "PD plus gravity compensation with the true masses (a baseline)", true,
      {"pd-gravity",
       "baseline: PD plus gravity compensation with the true masses",
       {{"controller.kind", "pd-gravity"}, {"controller.Kp", "400"}, {"controller.Kd", "40"}}}));
  laws.push_back(Baseline<ComputedTorqueController>(
      kComputedTorqueKind, "computed torque with the exact model (an oracle baseline)", false,
      {"computed-torque",
       "oracle baseline: computed torque with the exact model (knows m(t) and F, not tau_d)",
       {{"controller.kind", "computed-torque"},
        {"controller.Kp", "100"},
        {"controller.Kd", "20"}}}));
  laws.push_back(TaskSpaceSmcLaw());
  return laws;
}

}  // namespace smclab::control
