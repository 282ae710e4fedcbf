#include "smclab/control/controller_spec.hpp"

#include <algorithm>

#include "smclab/core/error.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::control {

using core::Range;

RbfNetwork RbfSpec::Build(int joints) const {
  const std::vector<double> w = widths.empty() ? std::vector<double>{width} : widths;
  if (!levels.empty()) return RbfNetwork::FromLevels(levels, w, joints);
  if (neurons < 1 || neurons > kMaxNeurons) {
    throw core::ConfigError("controller.neurons", std::to_string(neurons),
                            "must be an integer in [1, " + std::to_string(kMaxNeurons) + "]");
  }
  return RbfNetwork::FromLevels(RbfNetwork::UniformLevels(neurons, spread), w, joints);
}

namespace {
/// The spec's registered law (a spec built by hand may name only its kind).
std::shared_ptr<const LawDefinition> LawOf(const ControllerSpec& spec) {
  return spec.law ? spec.law : FindLaw(spec.kind);
}
}  // namespace

ControllerSpec ControllerSpecFromConfig(const core::Config& c, int joints) {
  if (joints < 0) joints = plant::JointsFromConfig(c);
  ControllerSpec spec;
  spec.kind = c.GetString("controller.kind");
  spec.law = FindLaw(spec.kind);
  spec.joints = joints;
  spec.name = c.GetString("controller.preset");
  if (spec.name.empty()) spec.name = spec.kind;
  if (spec.law->read) {
    spec.law->read(c, joints, &spec);
    return spec;
  }
  for (const LawParam& p : spec.law->params) {
    const std::string key = spec.law->KeyOf(p.name);
    spec.values.Set(p.name, p.per_joint ? c.GetJoints(key, joints, p.range)
                                        : VecN::Constant(1, c.GetDouble(key, p.range)));
  }
  return spec;
}

std::vector<std::string> UnusedControllerKeys(const core::Config& c, const ControllerSpec& spec) {
  // A controller.* key this law does not read, or a key of another law's section: read (and
  // range-checked) but it changes nothing.
  const std::shared_ptr<const LawDefinition> law = LawOf(spec);
  const std::string kind = "controller.kind = " + spec.kind;
  std::vector<std::string> out;
  for (const auto& [key, value] : c.values()) {
    std::string why;
    if (key.rfind("controller.", 0) == 0) {
      if (key == "controller.preset" || key == "controller.kind") continue;
      why = law->unused ? law->unused(key, spec) : kind;
    } else if (IsAnotherLawsKey(key, spec.kind)) {
      why = kind;
    }
    if (why.empty()) continue;
    const std::string& origin = c.Origin(key);
    if (origin == "default" || origin.rfind("preset ", 0) == 0) continue;  // not the user's
    out.push_back(key + " = '" + value + "' (" + origin + ") is not used with " + why);
  }
  return out;
}

std::unique_ptr<Controller> MakeController(const ControllerSpec& spec,
                                           const plant::Scenario& scenario) {
  const std::shared_ptr<const LawDefinition> law = LawOf(spec);
  if (law->build) return law->build(spec, scenario);
  std::unique_ptr<Controller> c = law->make(spec.name, spec.values, scenario);
  if (c == nullptr || c->num_joints() != scenario.num_joints()) {
    throw std::invalid_argument("law '" + law->kind +
                                "': its factory must return a controller for " +
                                std::to_string(scenario.num_joints()) + " joints");
  }
  return c;
}

namespace {
/// The double a gene's field names in a spec (one component of a per-joint gain); Spec is
/// ControllerSpec or const ControllerSpec.
template <typename Spec>
auto* Slot(GeneField f, int component, Spec* s) {
  const int j = component < 0 ? 0 : component;
  switch (f) {
    case GeneField::kKv:
      return &s->nn.Kv[j];
    case GeneField::kB:
      return &s->nn.b[j];
    case GeneField::kLambda:
      return &s->nn.surface.Lambda[j];
    case GeneField::kLambdaBackstepping:
      return &s->nn.surface.lambda[j];
    case GeneField::kPhi:
      return &s->nn.surface.phi[j];
    case GeneField::kBeta:
      return &s->nn.surface.beta[j];
    case GeneField::kGamma:
      return &s->nn.surface.gamma[j];
    case GeneField::kFw:
      return &s->nn.Fw[j];
    case GeneField::kEps:
      return &s->nn.eps;
    case GeneField::kWidth:
      return &s->rbf.width;
    case GeneField::kSpread:
      return &s->rbf.spread;
    case GeneField::kKp:
      return &s->pd.Kp[j];
    case GeneField::kKd:
      return &s->pd.Kd[j];
    case GeneField::kParam:
      break;  // a registered law's parameter: Gene::Write and Read handle it by name
  }
  return &s->nn.Kv[j];  // not reached: every typed field is listed
}
}  // namespace

void Gene::Write(double x, ControllerSpec* spec) const {
  if (field == GeneField::kParam) {
    spec->values.Mutable(param)[component < 0 ? 0 : component] = x;
    return;
  }
  *Slot(field, component, spec) = x;
}

double Gene::Read(const ControllerSpec& spec) const {
  if (field == GeneField::kParam) return spec.values.Get(param)[component < 0 ? 0 : component];
  return *Slot(field, component, &spec);
}

void AddGene(std::vector<Gene>* genes, const std::string& name, const std::string& key,
             int component, double lo, double hi, bool log, Range domain, GeneField field) {
  Gene g;
  static_cast<core::GeneSpec&>(g) = {name, key, component, lo, hi, log, domain};
  g.field = field;
  genes->push_back(g);
}

std::vector<Gene> DeclareGenes(const ControllerSpec& spec) {
  const std::shared_ptr<const LawDefinition> law = LawOf(spec);
  if (law->genes) return law->genes(spec);
  std::vector<Gene> genes;
  for (const LawParam& p : law->params) {
    if (!p.gene) continue;
    const int n = p.per_joint ? static_cast<int>(spec.values.Get(p.name).size()) : 1;
    for (int j = 0; j < n; ++j) {
      // Per-joint genes are name_1 ... name_n; a scalar one is the parameter's name.
      AddGene(&genes, p.per_joint ? p.name + "_" + std::to_string(j + 1) : p.name,
              law->KeyOf(p.name), p.per_joint ? j : -1, p.gene->lo, p.gene->hi, p.gene->log,
              p.range, GeneField::kParam);
      genes.back().param = p.name;
    }
  }
  return genes;
}

}  // namespace smclab::control
