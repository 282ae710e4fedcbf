// The floor of an exact tuning (docs/tune.md, "How long a tuning takes"). A tuning that gives
// the default's files byte for byte must know the exact cost of every GA member that ranks (the
// history records their best, mean and worst; selection reads them), of every refinement point
// and of the held-out runs: those runs go to the end whatever prunes or schedules the rest. This
// program runs the default tuning through exp::Tune, as `smclab tune` does (its files to a
// temporary folder), takes those points as the GA strategy reports them
// (TuneHooks::on_required), simulates each of their runs once more with its solver statistics
// and reports
//   - the runs' own time (thread CPU), and
//   - their RHS evaluations (Jacobian difference quotients included) × the measured cost of one
//     RHS evaluation: the floor no exact tuning with today's integrator and model goes under.
// Every rerun must give the cost the tuning recorded, to the bit (else it exits 1).
//
//   ./build/bench/smclab_tune_floor --controller nnbsmc [--threads 2]
#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include "rhs_cost.hpp"
#include "smclab/core/parallel.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/exp/tune.hpp"
#include "smclab/tune/ga.hpp"
#include "smclab/tune/refine.hpp"

namespace {

using namespace smclab;

double CpuSeconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The tuning as `smclab tune` runs it (exp::Tune, its files written to a temporary folder),
/// with the points whose cost the result needs as the tuning reports them (TuneHooks::on_required:
/// the GA strategy itself says which runs it needed; nothing here copies its sequence).
std::vector<exp::RequiredRun> RunAndCollect(const exp::TuneRequest& request, double* cpu,
                                            double* wall) {
  std::vector<exp::RequiredRun> out;
  exp::TuneHooks hooks;
  hooks.on_required = [&out](const exp::RequiredRun& r) { out.push_back(r); };
  const double c0 = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
  const auto t0 = std::chrono::steady_clock::now();
  const exp::TuneReport report = exp::Tune(request, hooks);
  *cpu = CpuSeconds(CLOCK_PROCESS_CPUTIME_ID) - c0;
  *wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "tuned: GA best %.9g after %d generations (%ld evaluations), refined %.9g; "
      "held-out %.9g\n",
      report.state.best_cost, report.state.generation + 1, report.state.evaluations,
      report.refine.cost, report.holdout.mean);
  return out;
}

/// The run of `u` on `sc` as the tuning scores it (score only), through the configuration text.
exp::RunSetup SetupFor(const exp::Tuning& tuning, const std::vector<double>& u,
                       const exp::ScenarioSpec& sc) {
  const exp::TuneSpec& spec = tuning.problem().spec();
  std::vector<std::string> files = spec.config_files, sets = spec.sets;
  files.insert(files.end(), sc.files.begin(), sc.files.end());
  sets.push_back("noise.seed=" + std::to_string(sc.seed));
  if (!sc.profile.empty()) sets.push_back("mass.profile=" + sc.profile);
  for (const std::string& a : tuning.problem().Assignments(u)) sets.push_back(a);
  exp::RunSetup s = exp::BuildRun(exp::ResolveConfig(spec.preset, files, sets));
  s.sim.record_trajectory = false;
  return s;
}

int Main(const std::string& controller, int threads) {
  exp::TuneRequest request;
  request.controller = controller;
  request.threads = threads;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "smclab_tune_floor";
  std::filesystem::remove_all(dir);
  request.out = (dir / "g.ini").string();
  double tune_cpu = 0, tune_wall = 0;
  const std::vector<exp::RequiredRun> req = RunAndCollect(request, &tune_cpu, &tune_wall);
  std::filesystem::remove_all(dir);
  const exp::Tuning tuning(request);

  struct Item {
    std::size_t point, scenario;
  };
  std::vector<Item> items;
  for (std::size_t p = 0; p < req.size(); ++p) {
    for (std::size_t k = 0; k < req[p].scenarios.size(); ++k) items.push_back({p, k});
  }
  std::vector<double> cost(items.size()), cpu(items.size());
  std::vector<long> rhs(items.size());
  std::vector<char> ok(items.size());
  core::ParallelFor(static_cast<int>(items.size()), threads, [&](int i) {
    const Item& it = items[static_cast<std::size_t>(i)];
    const double c0 = CpuSeconds(CLOCK_THREAD_CPUTIME_ID);
    const exp::RunSetup setup =
        SetupFor(tuning, req[it.point].u, req[it.point].scenarios[it.scenario]);
    const sim::SimulationResult r = sim::Simulate(setup.scenario, *setup.controller, setup.sim);
    cpu[i] = CpuSeconds(CLOCK_THREAD_CPUTIME_ID) - c0;
    rhs[i] = r.summary.stats.rhs_evals + r.summary.stats.jac_rhs_evals;
    ok[i] = r.summary.ok && r.tracking.n >= 1;
    double c = 0.0;
    const VecN rms = r.tracking.Rms();
    for (Eigen::Index j = 0; j < rms.size(); ++j) c += rms[j];
    cost[i] = c;
  });

  // The reruns against what the tuning recorded: the mean over a point's scenarios, in order.
  long mismatched = 0, failed_points = 0;
  std::size_t i = 0;
  for (const exp::RequiredRun& p : req) {
    double mean = 0.0;
    bool all_ok = true;
    for (std::size_t k = 0; k < p.scenarios.size(); ++k, ++i) {
      mean += cost[i];
      all_ok = all_ok && ok[i];
    }
    mean /= static_cast<double>(p.scenarios.size());
    if (!all_ok) {
      ++failed_points;  // a penalised point: its cost is the penalty's, not compared
    } else if (!std::isnan(p.cost) && mean != p.cost) {
      ++mismatched;
    }
  }
  double run_cpu = 0.0, total_rhs = 0.0;
  for (std::size_t k = 0; k < items.size(); ++k) {
    run_cpu += cpu[k];
    total_rhs += static_cast<double>(rhs[k]);
  }
  // The RHS cost at the tuned point, on the first training scenario.
  const double rhs_ns = bench::MeasureRhsNs(
      SetupFor(tuning, req.back().u, tuning.problem().spec().Training().front()));
  long ga = 0, refine = 0;
  for (const exp::RequiredRun& p : req) {
    ga += p.from == exp::RequiredRun::From::kGa;
    refine += p.from == exp::RequiredRun::From::kRefinement;
  }
  const double floor_cpu = total_rhs * rhs_ns * 1e-9;
  std::printf(
      "this tuning (smclab tune's, files to a temporary folder): %.1f s wall, %.1f s CPU on %d "
      "threads\n",
      tune_wall, tune_cpu, threads);
  std::printf(
      "runs it must finish: %zu (%ld ranked GA members and %ld refinement points x %zu "
      "training scenarios, %zu held-out); %ld penalised, %ld reruns off the recorded "
      "cost\n",
      items.size(), ga, refine, tuning.problem().spec().Training().size(),
      tuning.problem().spec().HeldOut().size(), failed_points, mismatched);
  std::printf("  simulated: %.1f s CPU (%.2f ms a run) = %.1f s on %d threads\n", run_cpu,
              1e3 * run_cpu / static_cast<double>(items.size()), run_cpu / threads, threads);
  std::printf(
      "  their RHS evaluations: %.4g (%.0f a run) x %.0f ns = %.1f s CPU = %.1f s on %d "
      "threads (the floor)\n",
      total_rhs, total_rhs / static_cast<double>(items.size()), rhs_ns, floor_cpu,
      floor_cpu / threads, threads);
  return mismatched == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string controller = "nnbsmc";
  int threads = 2;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if ((arg == "--controller" || arg == "--threads") && a + 1 < argc) {
      const std::string v = argv[++a];
      if (arg == "--controller") {
        controller = v;
      } else {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (end == v.c_str() || *end != '\0' || n < 1 || n > 1024) {
          std::cerr << "smclab_tune_floor: --threads '" << v
                    << "': must be an integer in [1, 1024]\n";
          return 2;
        }
        threads = static_cast<int>(n);
      }
    } else {
      std::cerr << "smclab_tune_floor: unknown argument '" << arg
                << "' (usage: --controller NAME --threads N)\n";
      return 2;
    }
  }
  try {
    return Main(controller, threads);
  } catch (const std::exception& e) {
    std::cerr << "smclab_tune_floor: " << e.what() << "\n";
    return 2;
  }
}
