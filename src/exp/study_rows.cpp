// The rows of a study (docs/reproduce.md, docs/bench.md): the reproduction's and the controller
// benchmark's tables of configurations, read and checked line by line.
#include "smclab/exp/study_rows.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <sstream>

#include "smclab/control/presets.hpp"
#include "smclab/core/atomic_file.hpp"
#include "smclab/core/config.hpp"
#include "smclab/core/csv.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/suggest.hpp"
#include "smclab/plant/scenario.hpp"

namespace smclab::exp {

std::vector<RowSpec> LoadRows(const std::string& rows_csv, const std::string& paper_csv) {
  std::map<std::string, std::pair<double, double>> paper;
  if (!paper_csv.empty()) {
    // First column is text, so not core::ReadNumericCsv.
    std::istringstream pin(core::ReadTextFile(paper_csv, "table"));
    std::string line;
    bool header = false;
    while (std::getline(pin, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        header = true;
        continue;
      }
      const auto cells = core::SplitFields(line, ',');
      const auto a1 = cells.size() == 3 ? core::ParseDouble(cells[1]) : std::nullopt;
      const auto a2 = cells.size() == 3 ? core::ParseDouble(cells[2]) : std::nullopt;
      if (!a1 || !a2) throw core::InputError("table '" + paper_csv + "': bad line '" + line + "'");
      paper[cells[0]] = {*a1, *a2};
    }
  }
  std::vector<RowSpec> rows = ParseRows(core::ReadTextFile(rows_csv, "table"), rows_csv);
  for (RowSpec& r : rows) {
    if (const auto it = paper.find(r.name); it != paper.end()) {
      r.paper1 = it->second.first;
      r.paper2 = it->second.second;
    }
  }
  return rows;
}

std::vector<RowSpec> ParseRows(const std::string& text, const std::string& name) {
  std::vector<RowSpec> rows;
  std::istringstream in(text);
  std::string line;
  bool header = false;
  int n = 0;
  const auto bad = [&](const std::string& what) {
    return core::InputError("table '" + name + "' line " + std::to_string(n) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a file saved with CRLF
    if (line.empty() || line[0] == '#') continue;
    // The cells go into CSV, Markdown and JSON outputs and into the report's prose: control
    // bytes (a NUL, a stray CR) would corrupt them.
    if (std::any_of(line.begin(), line.end(),
                    [](char ch) { return static_cast<unsigned char>(ch) < 0x20 && ch != '\t'; })) {
      throw bad("control character in the line");
    }
    if (!header) {
      header = true;
      if (line != "name,preset,gains,sets,what") {
        throw bad("the header must be name,preset,gains,sets,what, not '" + line + "'");
      }
      continue;
    }
    const auto c = core::SplitFields(line, ',');
    if (c.size() != 5) throw bad("expected 5 fields name,preset,gains,sets,what");
    RowSpec r;
    r.name = c[0];
    // A name is a CSV cell, a Markdown cell and a file name (figures, gains): letters, digits
    // and - _ . + only.
    if (r.name.empty() || !std::all_of(r.name.begin(), r.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' ||
                 ch == '.' || ch == '+';
        })) {
      throw bad("name '" + r.name + "' must be letters, digits and - _ . + only");
    }
    if (std::any_of(rows.begin(), rows.end(), [&](const RowSpec& o) { return o.name == r.name; })) {
      throw bad("name '" + r.name + "' appears twice");
    }
    r.preset = c[1];
    const std::vector<control::Preset> presets = control::Presets();
    if (std::none_of(presets.begin(), presets.end(),
                     [&](const control::Preset& p) { return p.name == r.preset; })) {
      std::string names;
      std::vector<std::string> list;
      for (const control::Preset& p : presets) {
        names += (names.empty() ? "" : ", ") + p.name;
        list.push_back(p.name);
      }
      throw bad("preset '" + r.preset + "' must be one of " + names +
                core::DidYouMean(r.preset, list));
    }
    if (c[2].empty()) throw bad("gains must be a file or '-'");
    r.gains = c[2] == "-" ? "" : c[2];
    if (c[3] != "-") {
      for (const auto& s : core::SplitFields(c[3], ' ')) {
        if (s.empty()) continue;
        if (s.find('=') == std::string::npos || s.front() == '=') {
          throw bad("setting '" + s + "' must be key=value");
        }
        r.sets.push_back(s);
      }
    }
    r.what = c[4];
    if (r.what.find('|') != std::string::npos) throw bad("what must not contain '|' (Markdown)");
    rows.push_back(std::move(r));
  }
  if (!header) throw core::InputError("table '" + name + "': no header line");
  return rows;
}

void RefuseRowDefiningSets(const std::vector<std::string>& sets, const std::string& command,
                           const std::string& rows_file) {
  for (const std::string& a : sets) {
    const std::string key = a.substr(0, a.find('='));
    if (key == "controller.kind" || key == "controller.surface" || key == "controller.switching") {
      throw core::FieldError("set", a,
                             command +
                                 " names its rows by controller, and this would make those names "
                                 "untrue; add a row to " +
                                 rows_file + " instead");
    }
  }
}

}  // namespace smclab::exp
