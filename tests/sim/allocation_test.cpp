// No heap allocation in the right-hand side or per integration step (docs/design.md §6, issue "fast
// closed loop"). Every allocation of this binary is counted: the C++ operator new is replaced,
// and malloc/calloc/realloc are wrapped at link time (-Wl,--wrap, tests/CMakeLists.txt), which
// catches Eigen's aligned_malloc and SUNDIALS' own allocations in the statically linked code.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "sim_test_util.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/sim/closed_loop.hpp"
#include "smclab/sim/simulate.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
void* __wrap_malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, size);
}
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace smclab::sim {
namespace {

using smclab::testing::MakeSetup;

long Allocations() { return g_allocations.load(); }

TEST(Allocation, CountsWhatItShould) {  // the counter itself: a negative check
  const long before = Allocations();
  auto* v = new std::vector<double>(100);
  asm volatile("" : : "g"(v), "g"(v->data()) : "memory");  // escapes: the pair may not be elided
  delete v;
  void* volatile p = std::malloc(16);  // volatile: the pair may not be elided
  std::free(p);
  EXPECT_GE(Allocations() - before, 3);
}

TEST(Allocation, RightHandSideAllocatesNothing) {
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"controller.switching=tanh"},
        std::vector<std::string>{"controller.switching=sign"}}) {
    const exp::RunSetup s = MakeSetup("nnbtsmc", sets);
    const ClosedLoop loop(s.scenario, *s.controller, false, true);
    std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), zd(z.size());
    SegmentState free_seg, sliding, stuck;
    sliding.mode[kRobust1] = 0.0;  // Filippov: equivalent control on s_1
    sliding.mode[kRobust2] = 0.0;  // ... and on s_2
    stuck.mode[kCoulomb1] = 0.0;   // a joint held by Coulomb friction
    stuck.mode[kRobust2] = 0.0;
    loop.CalcRhs(0.0, z.data(), free_seg, zd.data());  // warm-up
    const long before = Allocations();
    for (int i = 0; i < 1000; ++i) {
      const double t = 1e-3 * i;
      loop.CalcRhs(t, z.data(), free_seg, zd.data());
      loop.CalcRhs(t, z.data(), sliding, zd.data());
      loop.CalcRhs(t, z.data(), stuck, zd.data());
      (void)loop.Solve(t, z.data(), sliding, nullptr);
      (void)loop.SwitchValue(kRobust1, t, z.data());
      (void)loop.StickTorque(0, t, z.data(), stuck);
    }
    EXPECT_EQ(Allocations() - before, 0) << sets[0];
  }
}

struct Counted {
  long allocations{0};
  long jac_evals{0};
};

/// Allocations of one score-only run over T seconds.
Counted RunAllocations(const std::vector<std::string>& sets, double T) {
  std::vector<std::string> all = sets;
  all.push_back("sim.T=" + std::to_string(T));
  exp::RunSetup s = MakeSetup("nnbtsmc", all);
  s.sim.record_trajectory = false;
  const long before = Allocations();
  const SimulationResult r = Simulate(s.scenario, *s.controller, s.sim);
  const Counted c{Allocations() - before, r.summary.stats.jac_evals};
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_GT(r.summary.stats.steps, 100);
  return c;
}

// Twice the simulated time (twice the steps, restarts and events) costs no more allocations:
// nothing is allocated per step, per restart or per event. (What a run allocates once, the
// integrator's memory and the driver's vectors, is the same for both.) The one exception is
// SUNDIALS' own: CVODE's difference-quotient Jacobian (cvLsDenseDQJac) creates and destroys an
// empty N_Vector (its header, ops table and content: three allocations) at every Jacobian
// evaluation; that is asserted exactly.
// An n-joint arm's dynamics (the 7-joint Panda) allocate nothing: fixed-maximum-size Eigen types.
TEST(Allocation, NJointDynamicsAllocateNothing) {
  const plant::RobotModel panda(plant::ReadRobotFile("data/robots/panda.ini"));
  const VecN q = VecN::Constant(7, 0.3), qd = VecN::Constant(7, -0.2), tau = VecN::Constant(7, 1.0);
  double sink = 0.0;
  const long before = Allocations();
  for (int k = 0; k < 100; ++k) {
    sink += panda.MassMatrix(q)(1, 2) + panda.Coriolis(q, qd)[3] + panda.Gravity(q)[1] +
            panda.ForwardDynamics(q, qd, tau)[6] + panda.InverseDynamics(q, qd, tau)[0] +
            panda.KineticEnergy(q, qd) + panda.PotentialEnergy(q);
    // The kinematics too (the task-space law and outputs call them per step).
    sink += panda.ToolPose(q).translation().x() + panda.LinkPose(q, 3)(0, 1) +
            panda.Jacobian(q)(2, 4) + panda.Jacobian(q, plant::RobotModel::Axes::kTool)(4, 1) +
            panda.JacobianDotTimesQd(q, qd)[5] + panda.Manipulability(q);
  }
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// The closed loop of a 7-joint arm (the Panda, NN-SMC with the exact sign held as a mode) allocates
// nothing per right-hand side either: switching, sliding on three surfaces (the general pivoted
// solve of the equivalent control), a stuck joint (the general stick-slip solve).
TEST(Allocation, SevenJointClosedLoopAllocatesNothing) {
  const exp::RunSetup s =
      MakeSetup("nnbtsmc", {"plant.model=data/robots/panda.ini", "ref.kind=sinusoid",
                            "plant.tau_max=model", "plant.q0=0,0,0,-1.5,0,1.5,0"});
  ASSERT_EQ(s.scenario.num_joints(), 7);
  const ClosedLoop loop(s.scenario, *s.controller, false, true);
  std::vector<double> z(static_cast<std::size_t>(loop.num_states()), 0.1), zd(z.size());
  SegmentState free_seg, sliding, stuck;
  for (int j : {0, 2, 5}) sliding.mode[RobustOf(j)] = 0.0;
  stuck.mode[CoulombOf(3)] = 0.0;
  stuck.mode[RobustOf(1)] = 0.0;
  loop.CalcRhs(0.0, z.data(), free_seg, zd.data());  // warm-up
  const long before = Allocations();
  for (int i = 0; i < 200; ++i) {
    const double t = 1e-3 * i;
    loop.CalcRhs(t, z.data(), free_seg, zd.data());
    loop.CalcRhs(t, z.data(), sliding, zd.data());
    loop.CalcRhs(t, z.data(), stuck, zd.data());
    (void)loop.SwitchValue(RobustOf(6), t, z.data());
  }
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(zd[13]));
}

TEST(Allocation, NothingPerStepRestartOrEvent) {
  for (const std::string m : {"auto", "erk", "bdf", "adams", "dopri5"}) {
    for (const std::string sw : {"tanh", "sign"}) {
      const std::vector<std::string> sets = {"solver.method=" + m, "controller.switching=" + sw};
      const Counted longer = RunAllocations(sets, 4.0);
      const Counted shorter = RunAllocations(sets, 2.0);
      EXPECT_EQ(longer.allocations - shorter.allocations,
                3 * (longer.jac_evals - shorter.jac_evals))
          << m << " " << sw;
      if (m == "bdf") {
        EXPECT_GT(longer.jac_evals, shorter.jac_evals);
      }
    }
  }
}

}  // namespace
}  // namespace smclab::sim
