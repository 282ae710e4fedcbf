// `smclab animate` (include/smclab/exp/animate.hpp, docs/animate.md): a run folder drawn as the
// arm moving. The kinematics are computed here, once, from the run's own arm; the page
// (viewer/src/arm.html with the bundled viewer/src/arm_viewer.js) and the matplotlib script
// (experiments/animate_arm.py) only draw the frames they are given.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "plot_script.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/data_path.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/format.hpp"
#include "smclab/core/json_text.hpp"
#include "smclab/core/output_set.hpp"
#include "smclab/exp/animate.hpp"
#include "smclab/exp/run.hpp"
#include "smclab/plant/robot_model.hpp"
#include "smclab/plant/scenario.hpp"
#include "smclab/plant/two_link_arm.hpp"

namespace smclab::exp {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

const core::FieldList<AnimateRequest>& AnimateRequestFields() {
  using R = AnimateRequest;
  static const core::FieldList<R> fields({
      core::ValueField("run", "run",
                       "the run's folder (smclab simulate --out; also accepted as the first word)",
                       &R::run),
      core::ValueField("out", "out,o",
                       "arm.html (one self-contained page: three.js and the frames inside it), "
                       "arm.gif or arm.mp4 (matplotlib; .mp4 needs ffmpeg)",
                       &R::out),
      core::ValueField("fps", "fps", "frames per second of the run's time, 1 to 120", &R::fps),
  });
  return fields;
}

ArmSkeleton Skeleton(const plant::Manipulator& arm, const VecN& q) {
  ArmSkeleton s;
  if (const plant::RobotModel* model = arm.model()) {
    const plant::RobotDescription& d = model->description();
    Eigen::Isometry3d T = d.base;
    s.points.push_back(T.translation());
    for (int i = 0; i < model->num_joints(); ++i) {
      const plant::RobotBody& b = d.bodies[static_cast<std::size_t>(i)];
      const Eigen::Isometry3d at_joint = T * b.before;
      s.points.push_back(at_joint.translation());
      s.axes.push_back((at_joint.linear() * b.axis).normalized());
      T = at_joint * Eigen::AngleAxisd(q[i], b.axis) * b.after;
      s.points.push_back(T.translation());
    }
    s.points.push_back((T * d.tool).translation());
    return s;
  }
  const auto* paper = dynamic_cast<const plant::TwoLinkArm*>(&arm);
  if (paper == nullptr) {
    throw core::InputError("the arm '" + arm.name() + "' has no kinematics to draw");
  }
  // The paper's arm in the x–z plane: link i at angle q1 + ... + qi from the x axis, turning
  // about −y (so that a positive angle lifts the link, z up, as G(q) of (11) has it).
  const plant::ArmParams& p = paper->params();
  const Eigen::Vector3d elbow(p.a1 * std::cos(q[0]), 0.0, p.a1 * std::sin(q[0]));
  const Eigen::Vector3d tip =
      elbow + Eigen::Vector3d(p.a2 * std::cos(q[0] + q[1]), 0.0, p.a2 * std::sin(q[0] + q[1]));
  s.points = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), elbow, elbow, tip, tip};
  s.axes = {-Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitY()};
  return s;
}

namespace {

/// x rounded to `digits` decimals: the page's numbers are for the eye (0.01 mm, 1e-7 rad).
double Rounded(double x, int digits) {
  const double scale = std::pow(10.0, digits);
  return std::round(x * scale) / scale;
}

/// The run's configuration as metrics.json records it (each key's value and where it came
/// from), so the arm is rebuilt as the run built it.
struct RunFiles {
  core::Config config{AllParams()};
  std::string controller, status;
  std::vector<double> tau_max;  ///< Each joint's actuator limit, 0 for none.
  core::NumericTable series;
  std::string series_path;
};

RunFiles ReadRun(const std::string& run) {
  RunFiles r;
  const std::string metrics = (fs::path(run) / "metrics.json").string();
  const std::string text = core::ReadTextFile(metrics, "the run's metrics.json");
  ordered_json j;
  try {
    j = ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(metrics + ": not JSON (" + e.what() + ")");
  }
  if (!j.is_object() || j.value("smclab", "") != "simulate" || !j.contains("config") ||
      !j["config"].is_object()) {
    throw core::InputError(metrics +
                           ": not the metrics.json of a run (smclab simulate --out writes it)");
  }
  try {
    for (const auto& [key, entry] : j["config"].items()) {
      r.config.Set(key, entry.at("value").get<std::string>(),
                   entry.at("origin").get<std::string>());
    }
    r.controller = j.value("controller", "");
    r.status = j.value("status", "");
    if (j.contains("joints") && j["joints"].is_object()) {
      for (const auto& limit : j["joints"].value("tau_max", ordered_json::array()))
        r.tau_max.push_back(limit.is_number() ? limit.get<double>() : 0.0);
    }
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError(metrics + ": its config is not smclab's (" + e.what() + ")");
  }
  r.series_path = (fs::path(run) / "timeseries.csv").string();
  // A 20 s run of a 7-joint arm at 1 ms is ~32 MB.
  const std::string csv =
      core::ReadTextFile(r.series_path, "the run's timeseries.csv", std::size_t{1} << 30);
  const std::string first = csv.substr(0, csv.find('\n'));
  std::vector<std::string> header = core::SplitFields(first);
  if (!header.empty() && !header.back().empty() && header.back().back() == '\r') {
    header.back().pop_back();
  }
  r.series = core::ParseNumericCsv(csv, r.series_path, header);
  if (r.series.rows.empty()) throw core::InputError(r.series_path + ": holds no row");
  return r;
}

/// Column `name` of the series, or an InputError naming the file and the column.
std::size_t Column(const RunFiles& r, const std::string& name) {
  const auto& h = r.series.header;
  const auto it = std::find(h.begin(), h.end(), name);
  if (it == h.end()) {
    throw core::InputError(r.series_path + " has no column '" + name +
                           "' (is it the run of this metrics.json?)");
  }
  return static_cast<std::size_t>(it - h.begin());
}

void Append(const ArmSkeleton& s, ordered_json* points, ordered_json* axes) {
  ordered_json p = ordered_json::array(), a = ordered_json::array();
  for (const Eigen::Vector3d& x : s.points)
    for (int k = 0; k < 3; ++k) p.push_back(Rounded(x[k], 5));
  for (const Eigen::Vector3d& x : s.axes)
    for (int k = 0; k < 3; ++k) a.push_back(Rounded(x[k], 5));
  points->push_back(std::move(p));
  if (axes != nullptr) axes->push_back(std::move(a));
}

/// The frames: every 1/fps of the run's time (the row nearest to it) and the last row; the
/// paths at up to 2000 rows.
ordered_json Frames(const RunFiles& r, const plant::Manipulator& arm, double fps,
                    AnimateReport* report) {
  const int n = arm.num_joints();
  const auto& rows = r.series.rows;
  const std::size_t ct = Column(r, "t");
  std::vector<std::size_t> cq, cqd, ctau;
  for (int i = 1; i <= n; ++i) {
    cq.push_back(Column(r, "q" + std::to_string(i)));
    cqd.push_back(Column(r, "qd" + std::to_string(i)));
    ctau.push_back(Column(r, "tau" + std::to_string(i)));
  }
  const auto pose = [&](std::size_t k, const std::vector<std::size_t>& cols) {
    VecN q(n);
    for (int i = 0; i < n; ++i) q[i] = rows[k][cols[static_cast<std::size_t>(i)]];
    return q;
  };
  std::vector<std::size_t> shown;  // the rows the frames show
  const double t0 = rows.front()[ct], t_end = rows.back()[ct];
  for (long f = 0;; ++f) {
    const double t = t0 + static_cast<double>(f) / fps;
    if (t > t_end) break;
    std::size_t k = shown.empty() ? 0 : shown.back();  // the row nearest to t
    while (k + 1 < rows.size() && std::abs(rows[k + 1][ct] - t) <= std::abs(rows[k][ct] - t)) ++k;
    if (shown.empty() || k != shown.back()) shown.push_back(k);
  }
  if (shown.back() != rows.size() - 1) shown.push_back(rows.size() - 1);

  ordered_json j;
  ordered_json t = ordered_json::array(), points = ordered_json::array(),
               axes = ordered_json::array(), ref_points = ordered_json::array(),
               q = ordered_json::array(), q_ref = ordered_json::array(),
               tau = ordered_json::array();
  double reach = 0.0;
  const Eigen::Vector3d base = Skeleton(arm, pose(0, cq)).points.front();
  for (std::size_t k : shown) {
    const ArmSkeleton s = Skeleton(arm, pose(k, cq));
    for (const Eigen::Vector3d& x : s.points) reach = std::max(reach, (x - base).norm());
    t.push_back(rows[k][ct]);
    Append(s, &points, &axes);
    Append(Skeleton(arm, pose(k, cqd)), &ref_points, nullptr);
    ordered_json qk = ordered_json::array(), qdk = ordered_json::array(),
                 tk = ordered_json::array();
    for (int i = 0; i < n; ++i) {
      qk.push_back(Rounded(rows[k][cq[static_cast<std::size_t>(i)]], 7));
      qdk.push_back(Rounded(rows[k][cqd[static_cast<std::size_t>(i)]], 7));
      tk.push_back(Rounded(rows[k][ctau[static_cast<std::size_t>(i)]], 4));
    }
    q.push_back(std::move(qk));
    q_ref.push_back(std::move(qdk));
    tau.push_back(std::move(tk));
  }
  ordered_json path_t = ordered_json::array(), tool = ordered_json::array(),
               ref = ordered_json::array();
  const std::size_t stride = (rows.size() + 1999) / 2000;
  for (std::size_t k = 0; k < rows.size(); k += stride) {
    path_t.push_back(rows[k][ct]);
    for (const auto* cols : {&cq, &cqd}) {
      const Eigen::Vector3d x = Skeleton(arm, pose(k, *cols)).points.back();
      for (int c = 0; c < 3; ++c) (cols == &cq ? tool : ref).push_back(Rounded(x[c], 5));
    }
  }
  reach = std::max(reach, 0.1);
  j["reach"] = Rounded(reach, 4);
  j["centre"] = {Rounded(base.x(), 4), Rounded(base.y(), 4), Rounded(base.z() + 0.35 * reach, 4)};
  j["points_per_frame"] = Skeleton(arm, pose(0, cq)).points.size();
  ordered_json joint_point = ordered_json::array();
  for (int i = 0; i < n; ++i) joint_point.push_back(ArmSkeleton::JointPoint(i));
  j["joint_point"] = joint_point;
  for (auto& [key, value] :
       std::vector<std::pair<const char*, ordered_json*>>{{"t", &t},
                                                          {"points", &points},
                                                          {"axes", &axes},
                                                          {"ref_points", &ref_points},
                                                          {"q", &q},
                                                          {"q_ref", &q_ref},
                                                          {"tau", &tau},
                                                          {"path_t", &path_t},
                                                          {"tool_path", &tool},
                                                          {"ref_path", &ref}}) {
    j[key] = std::move(*value);
  }
  report->frames = static_cast<int>(shown.size());
  report->duration = t_end - t0;
  return j;
}

/// `text` with < > & " as HTML entities.
std::string HtmlText(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// `text` with every "</" made "<\/", so that it cannot end the <script> it is put in (the same
/// characters in JSON and in a JavaScript string or regular expression).
std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

/// The template with each @SMCLAB_NAME@ replaced by its value (one pass over the template: a
/// value is never searched for placeholders).
std::string Fill(const std::string& page,
                 const std::vector<std::pair<std::string, std::string>>& v) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page.find("@SMCLAB_", at);
    if (open == std::string::npos) break;
    const std::size_t close = page.find('@', open + 1);
    if (close == std::string::npos) break;
    const std::string name = page.substr(open + 1, close - open - 1);
    const auto it =
        std::find_if(v.begin(), v.end(), [&](const auto& p) { return p.first == name; });
    out.append(page, at, open - at);
    if (it == v.end()) {
      out.append(page, open, close + 1 - open);  // not ours: kept as it is
    } else {
      out += it->second;
    }
    at = close + 1;
  }
  out.append(page, at, std::string::npos);
  return out;
}

/// The viewer's bundled script: installed (<prefix>/share/smclab/viewer), else this build's.
std::string ViewerScript() {
  std::error_code ec;
  std::string path = (fs::path(core::DataDirectory()) / "viewer" / "arm_viewer.js").string();
  if (!fs::is_regular_file(path, ec)) path = SMCLAB_VIEWER_BUNDLE;
  if (!fs::is_regular_file(path, ec)) {
    throw core::InputError(
        "the arm viewer's script (viewer/arm_viewer.js, three.js bundled) was not built: it needs "
        "Node.js and `npm ci --prefix viewer` before cmake (.ci/install-deps does both); --out "
        "arm.gif draws without it");
  }
  return core::ReadTextFile(path, "the arm viewer's script", std::size_t{16} << 20);
}

std::string Page(const ordered_json& data, const std::string& title, const std::string& sub) {
  const std::string page_path = core::DataFile("viewer/arm.html", "viewer/src/arm.html");
  if (page_path.empty())
    throw core::InputError("the arm viewer's page (viewer/arm.html) is missing");
  const std::string page = core::ReadTextFile(page_path, "the arm viewer's page");
  return Fill(page, {{"SMCLAB_TITLE", HtmlText(title)},
                     {"SMCLAB_SUBTITLE", HtmlText(sub)},
                     {"SMCLAB_DATA", ScriptSafe(core::JsonText(data, -1))},
                     {"SMCLAB_SCRIPT", ScriptSafe(ViewerScript())}});
}

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::error_code ec;
  for (const std::string& dir : core::SplitFields(path == nullptr ? "" : path, ':')) {
    if (!dir.empty() && fs::exists(fs::path(dir) / program, ec)) return true;
  }
  return false;
}

std::string Extension(const std::string& out) {
  std::string e = fs::path(out).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void Validate(const AnimateRequest& r) {
  if (r.run.empty()) {
    throw core::FieldError("run", "", "is required: the folder of a run (smclab simulate --out)");
  }
  std::error_code ec;
  if (!fs::is_directory(r.run, ec)) {
    throw core::FieldError("run", r.run,
                           fs::exists(r.run, ec) ? "is not a folder (a run's folder holds "
                                                   "timeseries.csv and metrics.json)"
                                                 : "does not exist");
  }
  if (r.out.empty()) throw core::FieldError("out", "", "is required: arm.html, arm.gif or arm.mp4");
  const std::string e = Extension(r.out);
  if (e != ".html" && e != ".gif" && e != ".mp4") {
    throw core::FieldError("out", r.out, "must end in .html, .gif or .mp4");
  }
  if (e == ".mp4" && !OnPath("ffmpeg")) {
    throw core::FieldError("out", r.out,
                           "needs ffmpeg on the PATH (apt-get install ffmpeg); .html and .gif "
                           "need nothing more");
  }
  if (!(r.fps >= 1.0 && r.fps <= 120.0)) {
    throw core::FieldError("fps", core::ShortestNumber(r.fps), "must be from 1 to 120");
  }
}

}  // namespace

AnimateReport Animate(const AnimateRequest& request, const core::StudyHooks& hooks) {
  Validate(request);
  const std::string dir = fs::path(request.out).parent_path().string();
  core::OutputSet outputs =
      core::OutputSet::Beside(dir.empty() ? "." : dir, request.out + ".lock", request.out);
  outputs.Declare(request.out);
  const RunFiles run = ReadRun(request.run);
  std::vector<std::string> notes;
  const std::shared_ptr<const plant::Manipulator> arm = plant::ArmFromConfig(run.config, &notes);
  AnimateReport report;
  ordered_json data;
  const std::string arm_name = arm->model() != nullptr && !arm->model()->description().name.empty()
                                   ? arm->model()->description().name
                                   : arm->name();
  const std::string title = run.controller + " on " + arm_name;
  data["title"] = title;
  ordered_json names = ordered_json::array(), tau_max = ordered_json::array();
  for (int i = 0; i < arm->num_joints(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const plant::RobotModel* model = arm->model();
    names.push_back(model != nullptr ? model->description().bodies[k].name : "");
    tau_max.push_back(k < run.tau_max.size() ? run.tau_max[k] : 0.0);
  }
  data["joints"] = names;
  data["tau_max"] = tau_max;
  data.update(Frames(run, *arm, request.fps, &report));
  const std::string sub = "run " + fs::path(request.run).lexically_normal().string() + ", " +
                          core::ShortestNumber(report.duration) + " s, status " + run.status;
  report.written = request.out;
  if (Extension(request.out) == ".html") {
    outputs.Commit({{request.out, Page(data, title, sub)}});
    return report;
  }
  // The staged target holds the frames as JSON until the script replaces it with the film.
  data["subtitle"] = sub;
  data["fps"] = request.fps;
  outputs.Commit({{request.out, core::JsonText(data, -1)}}, [&](const auto& staged) {
    RunPlotScript("animate_arm.py", staged(request.out), hooks.stop);
  });
  return report;
}

}  // namespace smclab::exp
