// smclab animate (exp::Animate): the stick figure is the model's kinematics, the frames are the
// run's rows, the page holds everything it shows, and bad input is refused before any work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/animate.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/plant/robot_file.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/plant/scenario.hpp"
#include "smclab/plant/two_link_arm.hpp"
#include "test_files.hpp"

namespace smclab::exp {
namespace {

namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("smclab_animate_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// Each joint point and axis is what the geometric Jacobian is made of: column j is
// [a_j × (p_tool − p_j); a_j] (base at the world's origin), and the last point is the tool.
TEST(Animation, TheSkeletonIsTheModelsKinematics) {
  for (const char* file :
       {"data/robots/puma560.ini", "data/robots/panda.ini", "data/robots/gen3.urdf"}) {
    core::Config c(AllParams());
    c.Set("plant.model", file, "test");
    c.Set("plant.tool", "0.01,0.02,0.1,0.1,0.2,0.3", "test");
    std::vector<std::string> notes;
    const auto arm = plant::ArmFromConfig(c, &notes);
    const plant::RobotModel& m = *arm->model();
    const int n = m.num_joints();
    const VecN q = VecN::LinSpaced(n, -0.7, 1.1);
    const ArmSkeleton s = Skeleton(*arm, q);
    ASSERT_EQ(static_cast<int>(s.points.size()), 2 * n + 2) << file;
    ASSERT_EQ(static_cast<int>(s.axes.size()), n) << file;
    const Eigen::Vector3d tool = m.ToolPose(q).translation();
    EXPECT_LT((s.points.back() - tool).norm(), 1e-12) << file;
    const plant::Jacobian6 J = m.Jacobian(q, plant::RobotModel::Axes::kBase);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d a = s.axes[static_cast<std::size_t>(j)];
      const Eigen::Vector3d p = s.points[static_cast<std::size_t>(ArmSkeleton::JointPoint(j))];
      EXPECT_LT((J.col(j).tail<3>() - a).norm(), 1e-12) << file << " joint " << j + 1;
      EXPECT_LT((J.col(j).head<3>() - a.cross(tool - p)).norm(), 1e-12)
          << file << " joint " << j + 1;
    }
    // Each body's frame is the next joint's `before` away from it: the flange is body n.
    EXPECT_LT(
        (s.points[2 * static_cast<std::size_t>(n)] - m.LinkPose(q, n - 1).translation()).norm(),
        1e-12)
        << file;
  }
}

// The paper's arm in the x–z plane: the heights are those of its potential energy (a1 sin q1,
// a1 sin q1 + a2 sin(q1 + q2)), z up.
TEST(Animation, ThePapersArmIsPlanarWithItsOwnLengths) {
  plant::ArmParams p;
  p.a1 = 1.3;
  p.a2 = 0.7;
  const plant::TwoLinkArm arm(p);
  VecN q(2);
  q << 0.4, -1.1;
  const ArmSkeleton s = Skeleton(arm, q);
  ASSERT_EQ(s.points.size(), 6u);
  const Eigen::Vector3d tip(1.3 * std::cos(0.4) + 0.7 * std::cos(-0.7), 0.0,
                            1.3 * std::sin(0.4) + 0.7 * std::sin(-0.7));
  EXPECT_LT((s.points.back() - tip).norm(), 1e-15);
  EXPECT_LT((s.points[ArmSkeleton::JointPoint(1)] -
             Eigen::Vector3d(1.3 * std::cos(0.4), 0.0, 1.3 * std::sin(0.4)))
                .norm(),
            1e-15);
}

/// A short run of `controller` on `configs`, written to its own folder.
fs::path SimulateInto(const std::string& name, const std::string& controller,
                      const std::vector<std::string>& configs,
                      const std::vector<std::string>& sets) {
  SimulateRequest r;
  r.controller = controller;
  r.config = configs;
  r.set = sets;
  r.out = Fresh(name).string();
  r.plot = false;
  Simulation(r).Run();
  return r.out;
}

nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script id=\"smclab-animation\" type=\"application/json\">";
  const std::size_t at = page.find(open);
  EXPECT_NE(at, std::string::npos);
  const std::size_t from = at + open.size();
  return nlohmann::json::parse(page.substr(from, page.find("</script>", from) - from));
}

// The page: one file holding the viewer, three.js and the frames; every 1/fps of the run's time
// a frame at that row's q, q_d and τ; the tool's path the run's own task-space columns.
TEST(Animation, ThePageHoldsTheRunsFrames) {
#ifndef SMCLAB_TEST_VIEWER
  GTEST_SKIP() << "the viewer was not bundled (npm ci --prefix viewer before cmake)";
#endif
  const fs::path run = SimulateInto("puma", "nnbsmc", {"data/scenarios/puma560.ini"},
                                    {"sim.T=1.2", "metrics.window_start=0.5"});
  const fs::path out = Fresh("puma_page") / "arm.html";
  AnimateRequest request;
  request.run = run.string();
  request.out = out.string();
  request.fps = 10;
  const AnimateReport report = Animate(request);
  EXPECT_EQ(report.frames, 13);  // t = 0, 0.1, ..., 1.2
  EXPECT_DOUBLE_EQ(report.duration, 1.2);
  const std::string page = testing::Slurp(out);
  EXPECT_EQ(page.find("@SMCLAB_"), std::string::npos) << "a placeholder is left";
  EXPECT_NE(page.find("Three.js Authors"), std::string::npos) << "three.js is not inside";
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  const nlohmann::json d = PageData(page);
  const std::string csv = testing::Slurp(run / "timeseries.csv");
  const core::NumericTable ts = core::ParseNumericCsv(
      csv, "timeseries.csv", core::SplitFields(csv.substr(0, csv.find('\n'))));
  ASSERT_EQ(d["t"].size(), 13u);
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(ts.header.begin(), ts.header.end(), name) -
                                    ts.header.begin());
  };
  for (std::size_t f = 0; f < d["t"].size(); ++f) {
    const double t = d["t"][f];
    EXPECT_NEAR(t, 0.1 * static_cast<double>(f), 1e-9);
    const auto row = std::find_if(ts.rows.begin(), ts.rows.end(),
                                  [&](const auto& r) { return std::abs(r[0] - t) < 1e-12; });
    ASSERT_NE(row, ts.rows.end()) << "frame " << f << " is no row's time";
    for (int j = 0; j < 6; ++j) {
      const std::string i = std::to_string(j + 1);
      EXPECT_NEAR(d["q"][f][j].get<double>(), (*row)[col("q" + i)], 6e-8);
      EXPECT_NEAR(d["q_ref"][f][j].get<double>(), (*row)[col("qd" + i)], 6e-8);
      EXPECT_NEAR(d["tau"][f][j].get<double>(), (*row)[col("tau" + i)], 6e-5);
    }
    // The tool is the last of the frame's 14 points, and the run's px, py, pz.
    const auto& p = d["points"][f];
    ASSERT_EQ(p.size(), 3u * 14u);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(p[39 + c].get<double>(), (*row)[col(std::string("p") + "xyz"[c])], 6e-6);
    }
  }
  EXPECT_EQ(d["tool_path"].size(), 3 * d["path_t"].size());
  fs::remove_all(run);
  fs::remove_all(out.parent_path());
}

/// A 0.5 s run of the paper's arm, and the request to film it at 4 fps into `file` in a folder
/// of its own.
struct Film {
  fs::path run, dir;
  AnimateRequest request;
};
Film PaperFilm(const std::string& name, const std::string& file) {
  Film f;
  f.run = SimulateInto("paper_" + name, "nnbsmc", {}, {"sim.T=0.5", "metrics.window_start=0.1"});
  f.dir = Fresh("paper_" + name + "_out");
  f.request.run = f.run.string();
  f.request.out = (f.dir / file).string();
  f.request.fps = 4;
  return f;
}

// A film through matplotlib: a GIF with a frame per 1/fps, drawn on the staged copy, nothing
// left beside it.
TEST(Animation, AGifIsDrawnByMatplotlib) {
  const auto [run, dir, request] = PaperFilm("gif", "arm.gif");
  EXPECT_EQ(Animate(request).frames, 3);  // t = 0, 0.25, 0.5
  const std::string gif = testing::Slurp(dir / "arm.gif");
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1);
  fs::remove_all(run);
  fs::remove_all(dir);
}

// An MP4 through ffmpeg where it is on the PATH; where it is not, refused before any work
// naming --out (CI has no ffmpeg: the refusal is what runs there).
TEST(Animation, AnMp4NeedsFfmpegAndSaysSo) {
  const auto [run, dir, request] = PaperFilm("mp4", "arm.mp4");
  const bool ffmpeg = std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  if (ffmpeg) {
    EXPECT_EQ(Animate(request).frames, 3);
    EXPECT_EQ(testing::Slurp(dir / "arm.mp4").substr(4, 4), "ftyp");  // an MP4's first box
  } else {
    try {
      Animate(request);
      ADD_FAILURE() << "an .mp4 without ffmpeg was accepted";
    } catch (const core::FieldError& e) {
      EXPECT_EQ(e.field(), "out");
      EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "arm.mp4"));
  }
  fs::remove_all(run);
  fs::remove_all(dir);
}

// Refused before any work, naming the field: no run folder, a run folder without a run, an
// output that is neither a page nor a film, a rate outside 1–120, a folder at the output.
TEST(Animation, BadInputIsRefusedNamingTheField) {
  const fs::path dir = Fresh("bad");
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "arm.html");
  const auto refused = [&](AnimateRequest r, const std::string& field) {
    try {
      Animate(r);
      ADD_FAILURE() << "accepted run=" << r.run << " out=" << r.out;
    } catch (const core::FieldError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    } catch (const std::exception& e) {
      EXPECT_EQ(field, "") << e.what();
    }
  };
  refused({"", (dir / "a.html").string(), 25}, "run");
  refused({(dir / "nowhere").string(), (dir / "a.html").string(), 25}, "run");
  refused({(dir / "empty").string(), (dir / "a.png").string(), 25}, "out");
  refused({(dir / "empty").string(), (dir / "a.html").string(), 0.5}, "fps");
  refused({(dir / "empty").string(), (dir / "a.html").string(), 25}, "");    // no metrics.json
  refused({(dir / "empty").string(), (dir / "arm.html").string(), 25}, "");  // a folder there
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_directory()) left.push_back(e.path().string());
  }
  EXPECT_TRUE(left.empty()) << left.front();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace smclab::exp
