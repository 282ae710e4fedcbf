// smclab animate from the command line: the run's folder as the first word or --run, the page
// or the film written whole, bad input one line naming the option, exit 2, nothing written.
#include "cli_util.hpp"

namespace smclab::testing {
namespace {

/// A 0.3 s run of the paper's arm in its own folder.
fs::path PaperRun(const std::string& name) {
  const fs::path run = FreshDir(name);
  const Outcome r = RunSmclab(
      "simulate --controller nnbsmc --set sim.T=0.3 "
      "--set metrics.window_start=0.1 --quiet --out " +
      run.string());
  EXPECT_EQ(r.code, 0) << r.err;
  return run;
}

TEST(AnimateCli, ARunBecomesOnePage) {
#ifndef SMCLAB_TEST_VIEWER
  GTEST_SKIP() << "the viewer was not bundled (npm ci --prefix viewer before cmake)";
#endif
  const fs::path run = PaperRun("animate_run");
  const fs::path out = FreshDir("animate_page");
  const Outcome r = RunSmclab("animate " + run.string() + " --out " + (out / "arm.html").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("9 frames over 0.3 s"), std::string::npos)
      << r.out;  // 0, 0.04, ..., 0.28 s and the last row
  const std::string page = Slurp(out / "arm.html");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("nnbsmc on paper"), std::string::npos);
  // --run is the same request.
  const Outcome again =
      RunSmclab("animate --run " + run.string() + " --quiet --out " + (out / "arm.html").string());
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(again.out.empty()) << again.out;
  EXPECT_EQ(Slurp(out / "arm.html"), page) << "the same run gives the same bytes";
  fs::remove_all(run);
  fs::remove_all(out);
}

TEST(AnimateCli, BadInputIsOneLineAndWritesNothing) {
  const fs::path run = PaperRun("animate_bad_run");
  const fs::path out = FreshDir("animate_bad");
  fs::create_directories(out / "arm.html");
  const std::string o = out.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"animate --out " + o + "/a.html", "--run: is required"},
      {"animate " + o + "/none --out " + o + "/a.html", "does not exist"},
      {"animate " + run.string() + " --out " + o + "/a.svg", "must end in .html, .gif or .mp4"},
      {"animate " + run.string() + " --fps 0 --out " + o + "/a.html", "--fps '0': must be from 1"},
      {"animate " + run.string() + " --fps x --out " + o + "/a.html", "--fps"},
      {"animate " + run.string() + " --out " + o + "/arm.html", "is a folder"},
      {"animate " + o + " --out " + o + "/b.html", "metrics.json"},
      {"animate " + run.string() + " extra --out " + o + "/a.html", "unexpected argument 'extra'"},
  };
  for (const auto& [args, says] : cases) {
    const Outcome r = RunSmclab(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << "\n" << r.err;
  }
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (!e.is_directory()) left.push_back(e.path().string());
  }
  EXPECT_TRUE(left.empty()) << left.front();
  fs::remove_all(run);
  fs::remove_all(out);
}

}  // namespace
}  // namespace smclab::testing
