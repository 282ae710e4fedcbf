// What a gains file says about where it came from (docs/formats.md, "Gains files"): its header
// lines, and the request it was tuned with — recorded as JSON in its history since requests
// are recorded, and before that only as the command line in its header.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/exp/tune.hpp"

namespace smclab::exp {

namespace {

/// The words of a recorded command line: split at spaces, single quotes grouping (as
/// TuneCommandLine writes them; older files have none).
std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> out;
  std::string word;
  bool in_word = false, quoted = false;
  for (char c : line) {
    if (c == '\'') {
      quoted = !quoted;
      in_word = true;
    } else if (c == ' ' && !quoted) {
      if (in_word) out.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (in_word) out.push_back(word);
  return out;
}

/// An older gains file's "command: smclab tune ..." read as the options it names (the
/// format's reader, not a command line parser: it takes the options smclab wrote, each
/// "--name value" or a flag, and "-c", "-o", "-q"). Options that do not change what is tuned
/// (--threads, --quiet, --out, --resume) are dropped: a retune sets its own.
TuneRequest RequestFromCommand(const std::string& gains_path, const std::string& command) {
  const std::vector<std::string> words = Words(command);
  TuneRequest r;
  const auto bad = [&](const std::string& why) {
    throw core::InputError("gains file '" + gains_path + "': its recorded command " + why);
  };
  for (std::size_t k = 0; k < words.size(); ++k) {
    std::string w = words[k];
    if (w == "-q" || w == "--quiet") continue;
    if (w == "-c") w = "--controller";
    if (w == "-o") w = "--out";
    if (w.rfind("--", 0) != 0) bad("holds '" + w + "' where an option was expected");
    const std::string cli = w.substr(2);
    const TuneField* field = nullptr;
    for (const TuneField& f : TuneRequestFields()) {
      if (f.option() == cli) field = &f;
    }
    if (field == nullptr) bad("holds an unknown option '" + w + "'");
    std::string value;
    if (field->kind != core::FieldKind::kFlag) {
      if (k + 1 >= words.size()) bad("ends before the value of '" + w + "'");
      value = words[++k];
    }
    if (!field->recorded) continue;
    try {
      field->parse(&r, value);
    } catch (const std::invalid_argument& e) {
      bad(std::string("is not a valid tuning: ") + e.what());
    }
  }
  return r;
}

}  // namespace

std::vector<std::string> GainsComments(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream is(core::ReadTextFile(path, "gains file"));
  std::string line;
  while (std::getline(is, line)) {
    if (line.rfind("# ", 0) == 0) out.push_back(line.substr(2));
  }
  return out;
}

TuneRequest RecordedRequest(const std::string& gains_path) {
  const std::string history = HistoryPathFor(gains_path);
  if (std::filesystem::is_regular_file(history)) {
    nlohmann::ordered_json h;
    try {
      h = nlohmann::ordered_json::parse(core::ReadTextFile(history, "history"));
    } catch (const nlohmann::json::exception& e) {
      throw core::InputError("history '" + history + "': not JSON (" + e.what() + ")");
    }
    if (h.is_object() && h.contains("request")) {
      return TuneRequestFromJson(h["request"].dump(), history);
    }
  }
  const std::string prefix = "command: smclab tune ";
  for (const std::string& c : GainsComments(gains_path)) {
    if (c.rfind(prefix, 0) == 0) return RequestFromCommand(gains_path, c.substr(prefix.size()));
  }
  throw core::InputError("gains file '" + gains_path + "' records no request (no 'request' in " +
                         history + ", no 'command: smclab tune' line)");
}

TuneReport Retune(const std::string& gains_path, const std::string& out, int threads, bool plots,
                  const TuneHooks& hooks) {
  TuneRequest request = RecordedRequest(gains_path);
  request.out = out;
  request.threads = threads;
  request.plots = plots;
  return Tune(request, hooks);
}

}  // namespace smclab::exp
