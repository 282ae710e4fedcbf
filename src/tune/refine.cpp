#include "smclab/tune/refine.hpp"

#include <nlopt.h>

#include <stdexcept>

namespace smclab::tune {

RefineMethod ParseRefineMethod(const std::string& n) {
  try {
    return core::ParseName(kRefineMethodNames, "refine", n);
  } catch (const core::ConfigError& e) {
    throw core::FieldError("refine", n, e.allowed());
  }
}

const char* ToString(RefineMethod m) { return core::NameOf(kRefineMethodNames, m); }

namespace {

struct Context {
  const Objective* objective;
  const std::atomic<bool>* stop;
  nlopt_opt opt;
  RefineResult* result;
};

double Trampoline(unsigned n, const double* x, double* grad, void* data) {
  (void)grad;  // derivative-free methods only
  auto* c = static_cast<Context*>(data);
  if (c->stop && c->stop->load()) nlopt_force_stop(c->opt);
  std::vector<double> xv(x, x + n);
  const Evaluation e = (*c->objective)(xv);
  ++c->result->evaluations;
  if (e.cost < c->result->cost) {
    c->result->cost = e.cost;
    c->result->x = std::move(xv);
    c->result->improved = true;
  }
  return e.cost;
}

const char* ResultName(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    case NLOPT_FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case NLOPT_ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    default:
      return "NLOPT_FAILURE";
  }
}

}  // namespace

RefineResult Refine(const Objective& objective, const std::vector<double>& x0, double cost0,
                    RefineMethod method, int max_evals, const std::atomic<bool>* stop) {
  RefineResult result;
  result.x = x0;
  result.cost = cost0;
  result.status = "none";
  if (method == RefineMethod::kNone || max_evals <= 0) return result;
  const unsigned n = static_cast<unsigned>(x0.size());
  nlopt_algorithm alg = NLOPT_LN_BOBYQA;
  if (method == RefineMethod::kSbplx) alg = NLOPT_LN_SBPLX;
  if (method == RefineMethod::kNelderMead) alg = NLOPT_LN_NELDERMEAD;
  if (method == RefineMethod::kCobyla) alg = NLOPT_LN_COBYLA;
  nlopt_opt opt = nlopt_create(alg, n);
  if (opt == nullptr) throw std::runtime_error("nlopt_create failed");
  Context ctx{&objective, stop, opt, &result};
  const std::vector<double> lo(n, 0.0), hi(n, 1.0), step(n, 0.05);
  nlopt_set_lower_bounds(opt, lo.data());
  nlopt_set_upper_bounds(opt, hi.data());
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_min_objective(opt, &Trampoline, &ctx);
  nlopt_set_maxeval(opt, max_evals);
  nlopt_set_xtol_rel(opt, 1e-10);
  std::vector<double> x = x0;
  for (double& u : x) u = std::min(1.0, std::max(0.0, u));
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt, x.data(), &f);
  result.status = ResultName(r);
  nlopt_destroy(opt);
  return result;
}

}  // namespace smclab::tune
