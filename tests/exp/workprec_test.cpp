// The work-precision study: every method's error against the reference falls as its tolerance
// (or step) tightens, in the smooth case and with located events; bad input is refused first.
#include "smclab/exp/workprec.hpp"

#include <gtest/gtest.h>

#include <map>

#include "smclab/core/error.hpp"

namespace smclab::exp {
namespace {

TEST(WorkPrecision, ErrorFallsAsTheToleranceTightensForEveryMethod) {
  WorkPrecRequest spec;
  spec.set = {"sim.T=1"};
  spec.cases = {"smooth", "events"};  // the stiff cases: WorkPrecision.StiffCasesRunAndAutoFollows
  spec.rtols = {1e-3, 1e-5, 1e-7};
  spec.steps = {1e-3, 2.5e-4, 6.25e-5};
  spec.repeats = 1;
  const WorkPrecResult r = RunWorkPrecision(spec);
  ASSERT_EQ(r.cases.size(), 2u);
  ASSERT_EQ(r.rows.size(), 2u * 7u * 3u);
  for (std::size_t c = 0; c < r.cases.size(); ++c) {
    EXPECT_LT(r.floor[c], 1e-8) << r.cases[c];  // two independent references agree
  }
  std::map<std::pair<std::string, std::string>, std::vector<const WorkPrecRow*>> by;
  for (const WorkPrecRow& row : r.rows) by[{row.case_name, row.method}].push_back(&row);
  ASSERT_EQ(by.size(), 14u);
  for (const auto& [key, rows] : by) {
    ASSERT_EQ(rows.size(), 3u);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      ASSERT_TRUE(rows[k]->ok) << key.first << " " << key.second << " " << rows[k]->status;
      EXPECT_GT(rows[k]->rhs, 0);
      if (k > 0) {
        EXPECT_LT(rows[k]->err_q, rows[k - 1]->err_q)
            << key.first << " " << key.second << " at " << rows[k]->tol;
        EXPECT_GT(rows[k]->rhs, rows[k - 1]->rhs) << "tighter tolerance, more work";
      }
    }
    EXPECT_LT(rows.back()->err_q, 1e-6) << key.first << " " << key.second;
    if (key.first == "events") {
      EXPECT_GT(rows.back()->events, 10) << key.second;
    }
    if (key.first == "smooth") {
      EXPECT_EQ(rows.back()->events, 0) << key.second;
    }
  }
  const std::string md = WorkPrecisionMarkdown(spec, r);
  EXPECT_NE(md.find("Fastest setting per accuracy target"), std::string::npos);
}

// Where events decide, a loose setting can land close to the reference by luck while a tighter
// one of the same method does not: the tables pick only settings whose tighter ones hold too.
TEST(WorkPrecision, ALuckyLoosePointIsNotTheOneRecommended) {
  auto row = [](const std::string& m, double tol, double err, double ms) {
    WorkPrecRow w;
    w.case_name = "events";
    w.method = m;
    w.tol = tol;
    w.ok = true;
    w.status = "ok";
    w.err_q = err;
    w.time_ms = ms;
    w.rhs = static_cast<long>(ms * 1000);
    return w;
  };
  WorkPrecResult r;
  r.cases = {"events"};
  r.floor = {1e-10};
  // dopri5: 3e-5 at rtol 1e-4 (lucky), 1e-3 at 1e-6, 5e-7 at 1e-7.
  r.rows = {row("dopri5", 1e-4, 3e-5, 16.0), row("dopri5", 1e-6, 1e-3, 26.0),
            row("dopri5", 1e-7, 5e-7, 36.0), row("auto", 1e-6, 8e-5, 30.0),
            row("auto", 1e-7, 9e-6, 39.0)};
  EXPECT_FALSE(ReachesReliably(r, r.rows[0], 1e-4));  // its tighter 1e-6 misses
  EXPECT_TRUE(ReachesReliably(r, r.rows[0], 1e-2));
  EXPECT_TRUE(ReachesReliably(r, r.rows[2], 1e-6));
  EXPECT_TRUE(ReachesReliably(r, r.rows[3], 1e-4));
  WorkPrecRequest spec;
  spec.cases = {"events"};
  const std::string md = WorkPrecisionMarkdown(spec, r);
  // Target 1e-4: dopri5 reaches it reliably only at 1e-7 (36 ms); auto at 1e-6 (30 ms).
  EXPECT_NE(md.find("| 0.0001 | auto | 1e-06 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.0001 | dopri5 1e-07 | 0.833 |"), std::string::npos) << md;
  EXPECT_EQ(md.find("| 0.0001 | dopri5 | 0.0001 |"), std::string::npos) << md;
}

// The stiff cases build and run to the accuracy asked, and where the explicit method is
// stability-limited auto needs far fewer RHS evaluations than erk alone at the same tolerance.
TEST(WorkPrecision, StiffCasesRunAndAutoFollows) {
  WorkPrecRequest spec;
  spec.set = {"sim.T=2"};
  spec.cases = {"tanh-eps1e-4", "coulomb-eps1e-5"};
  spec.methods = {"auto", "erk", "bdf"};
  spec.rtols = {1e-6};
  spec.repeats = 1;
  const WorkPrecResult r = RunWorkPrecision(spec);
  ASSERT_EQ(r.rows.size(), 2u * 3u);
  std::map<std::pair<std::string, std::string>, const WorkPrecRow*> by;
  for (const WorkPrecRow& row : r.rows) {
    EXPECT_TRUE(row.ok) << row.case_name << " " << row.method << " " << row.status;
    EXPECT_LT(row.err_q, 1e-3) << row.case_name << " " << row.method;
    by[{row.case_name, row.method}] = &row;
  }
  // Coulomb tanh with ε = 1e-5 rad/s is stiff wherever a joint is near rest (∂F/∂q̇ = F_c/ε):
  // the explicit method crawls there, auto does not. (The steep robust tanh is stiff only inside
  // its 1e-4 rad/s layer, which a 2 s run barely visits.)
  for (const std::string c : {"coulomb-eps1e-5"}) {
    const WorkPrecRow* a = by[std::make_pair(c, std::string("auto"))];
    const WorkPrecRow* e = by[std::make_pair(c, std::string("erk"))];
    ASSERT_TRUE(a != nullptr && e != nullptr) << c;
    EXPECT_LT(a->rhs, e->rhs / 2) << c;
  }
}

TEST(WorkPrecision, BadInputIsRefusedNamingTheField) {
  WorkPrecRequest spec;
  spec.methods = {"bdf", "euler"};
  try {
    ValidateWorkPrecision(spec);
    FAIL() << "accepted method euler";
  } catch (const core::FieldError& e) {
    EXPECT_EQ(e.field(), "methods");
    EXPECT_EQ(e.value(), "euler");
  }
  spec = WorkPrecRequest{};
  spec.cases = {"stiff"};
  EXPECT_THROW(ValidateWorkPrecision(spec), core::FieldError);
  spec = WorkPrecRequest{};
  spec.rtols = {0.0};
  EXPECT_THROW(ValidateWorkPrecision(spec), core::FieldError);
  spec = WorkPrecRequest{};
  spec.repeats = 0;
  EXPECT_THROW(ValidateWorkPrecision(spec), core::FieldError);
  spec = WorkPrecRequest{};
  spec.set = {"solver.nope=1"};
  EXPECT_THROW(ValidateWorkPrecision(spec), core::ConfigError);
}

// The PUMA case: the six-joint arm's scenario and tuned gains through the same study; its error
// falls as the tolerance tightens; a controller without committed PUMA gains is refused.
TEST(WorkPrecision, ThePumaCaseRunsTheSixJointArm) {
  WorkPrecRequest spec;
  spec.controller = "nnbsmc";
  spec.set = {"sim.T=0.5"};
  spec.cases = {"puma560"};
  spec.methods = {"bdf", "erk"};
  spec.rtols = {1e-4, 1e-7};
  spec.repeats = 1;
  const WorkPrecResult r = RunWorkPrecision(spec);
  ASSERT_EQ(r.rows.size(), 4u);
  for (std::size_t k = 0; k < r.rows.size(); k += 2) {
    ASSERT_TRUE(r.rows[k].ok && r.rows[k + 1].ok) << r.rows[k].status;
    EXPECT_LT(r.rows[k + 1].err_q, r.rows[k].err_q) << r.rows[k].method;
  }
  spec.controller = "nnbbtsmc";
  EXPECT_THROW(RunWorkPrecision(spec), core::FieldError);
}

}  // namespace
}  // namespace smclab::exp
