#include "smclab/core/config.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "smclab/core/atomic_file.hpp"
#include "smclab/core/error.hpp"
#include "smclab/core/suggest.hpp"

namespace smclab::core {

void ParamRegistry::Add(ParamSpec spec) {
  if (index_.count(spec.key) != 0) throw std::logic_error("duplicate parameter " + spec.key);
  index_.emplace(spec.key, specs_.size());
  specs_.push_back(std::move(spec));
}

const ParamSpec* ParamRegistry::Find(std::string_view key) const {
  auto it = index_.find(key);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

bool Range::Contains(double x) const {
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  return lo_ok && hi_ok;
}

namespace {
std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}
/// Where every key is listed, in each face's words (the library names both).
constexpr const char* kEveryKey = " (every key: smclab simulate --help, smclab.keys())";

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}
}  // namespace

std::string Range::Describe() const {
  const bool has_lo = lo > -1e308;
  const bool has_hi = hi < 1e308;
  if (has_lo && has_hi) {
    return std::string("a number in ") + (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + Num(lo);
  if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + Num(hi);
  return "a finite number";
}

std::optional<double> ParseDouble(std::string_view text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  const char* first = t.data();
  if (*first == '+') ++first;
  double x = 0.0;
  auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), x);
  if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

Config::Config(const ParamRegistry& registry) : registry_(&registry) {
  for (const ParamSpec& spec : registry.specs()) {
    values_[spec.key] = spec.default_value;
    origins_[spec.key] = "default";
  }
}

namespace {
std::string KeySuggestion(const ParamRegistry& r, const std::string& key) {
  std::vector<std::string> keys;
  for (const ParamSpec& s : r.specs()) keys.push_back(s.key);
  return DidYouMean(key, keys);
}
}  // namespace

void Config::Set(const std::string& key, const std::string& value, const std::string& origin) {
  if (registry_->Find(key) == nullptr) {
    throw ConfigError(key, value, "unknown key" + KeySuggestion(*registry_, key) + kEveryKey);
  }
  values_[key] = Trim(value);
  origins_[key] = origin;
}

void Config::MergeIniFile(const std::string& path) {
  std::vector<std::string> chain;
  MergeIniFileImpl(path, &chain);
}

void Config::MergeIniFileImpl(const std::string& path, std::vector<std::string>* chain) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
  const std::string id = ec ? path : canonical.string();
  if (std::find(chain->begin(), chain->end(), id) != chain->end()) {
    std::string trail;
    for (const std::string& c : *chain) trail += c + " -> ";
    throw ConfigError("include", path, "includes itself: " + trail + id);
  }
  if (chain->size() >= kMaxIncludeDepth) {
    throw ConfigError("include", path,
                      "nested deeper than " + std::to_string(kMaxIncludeDepth) + " files");
  }
  const std::string text = ReadTextFile(path, "config file");
  chain->push_back(id);
  MergeIniTextImpl(text, path, fs::path(id).parent_path().string(), chain);
  chain->pop_back();
}

void Config::MergeIniText(const std::string& text, const std::string& source) {
  std::vector<std::string> chain;
  MergeIniTextImpl(text, source, std::filesystem::current_path().string(), &chain);
}

std::vector<std::pair<std::string, std::string>> ParseIniText(const std::string& text,
                                                              const std::string& source) {
  if (text.find('\0') != std::string::npos) {
    throw InputError("config file '" + source + "': binary data (a NUL byte), expected text");
  }
  // A UTF-8 byte-order mark (editors on some systems write one) is not part of the first line.
  const std::string body = text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text;
  // One pass: a line is a comment from its first '#', then trimmed; "[section]" prefixes the
  // keys after it with "section."; "name = value" is a key (the value may be empty). This is
  // the INI dialect of Boost.Program_options' config-file parser, which the committed files
  // were written for, read here without it (the library does not link Boost.Program_options).
  std::istringstream lines(body);
  std::string line, prefix;
  std::set<std::string> seen;
  std::vector<std::pair<std::string, std::string>> out;
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    const std::string t = Trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    if (t.front() == '[' && t.back() == ']' && t.size() > 2) {
      prefix = t.substr(1, t.size() - 2);
      if (prefix.back() != '.') prefix += '.';
      continue;
    }
    const auto eq = t.find('=');
    if (t.front() == '[' || eq == std::string::npos || eq == 0) {
      throw InputError("config file '" + source + "' line " + std::to_string(n) +
                       ": expected '[section]' or 'name = value', got '" + t + "'");
    }
    std::string key = prefix + Trim(t.substr(0, eq));
    std::string value = Trim(t.substr(eq + 1));
    if (!seen.insert(key).second) {
      throw ConfigError(key, value, "given twice in config file '" + source + "'");
    }
    out.emplace_back(std::move(key), std::move(value));
  }
  return out;
}

void Config::MergeIniTextImpl(const std::string& text, const std::string& source,
                              const std::string& base_dir, std::vector<std::string>* chain) {
  std::vector<std::pair<std::string, std::string>> own;
  for (const auto& [key, value] : ParseIniText(text, source)) {
    if (key == "include") {
      // Included files are merged first, in order; this file's own keys then override them.
      std::istringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) {
        const std::string inc = Trim(item);
        if (inc.empty()) {
          throw ConfigError("include", value,
                            "in config file '" + source + "': an empty file name");
        }
        const std::filesystem::path p(inc);
        MergeIniFileImpl(p.is_absolute() ? inc : (std::filesystem::path(base_dir) / p).string(),
                         chain);
      }
      continue;
    }
    if (registry_->Find(key) == nullptr) {
      throw ConfigError(key, value,
                        "unknown key in config file '" + source + "'" +
                            KeySuggestion(*registry_, key) + kEveryKey);
    }
    own.emplace_back(key, value);
  }
  for (const auto& [key, value] : own) Set(key, value, source);
}

void Config::MergeAssignment(const std::string& assignment, const std::string& origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw FieldError("set", assignment, "must be key=value, e.g. solver.rtol=1e-8");
  }
  Set(Trim(assignment.substr(0, eq)), assignment.substr(eq + 1), origin);
}

const std::string& Config::GetString(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::logic_error("unregistered key read: " + key);
  return it->second;
}

const std::string& Config::Origin(const std::string& key) const {
  auto it = origins_.find(key);
  if (it == origins_.end()) throw std::logic_error("unregistered key read: " + key);
  return it->second;
}

double Config::GetDouble(const std::string& key, const Range& range) const {
  const std::string& v = GetString(key);
  const auto x = ParseDouble(v);
  if (!x) throw ConfigError(key, v, "must be " + range.Describe());
  if (!range.Contains(*x)) throw ConfigError(key, v, "must be " + range.Describe());
  return *x;
}

int Config::GetInt(const std::string& key, int lo, int hi) const {
  const std::string& v = GetString(key);
  const std::string t = Trim(v);
  int x = 0;
  auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size() || x < lo || x > hi) {
    throw ConfigError(
        key, v, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return x;
}

bool Config::GetBool(const std::string& key) const {
  const std::string& v = GetString(key);
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  throw ConfigError(key, v, "must be true or false");
}

std::vector<double> Config::GetList(const std::string& key, const Range& range) const {
  const std::string& v = GetString(key);
  std::vector<double> out;
  if (Trim(v).empty()) return out;
  std::size_t start = 0;
  while (true) {
    const auto comma = v.find(',', start);
    const std::string item =
        v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto x = ParseDouble(item);
    if (!x || !range.Contains(*x)) {
      throw ConfigError(key, v,
                        "must be a comma-separated list, each " + range.Describe() + " ('" +
                            Trim(item) + "' is not)");
    }
    out.push_back(*x);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

VecN Config::GetJoints(const std::string& key, int n, const Range& range) const {
  const std::string& v = GetString(key);
  const std::string allowed = n == 2 ? "one value (both joints) or two comma-separated values"
                                     : "one value (every joint) or " + std::to_string(n) +
                                           " comma-separated values (one per joint)";
  std::vector<double> xs;
  try {
    xs = GetList(key, range);
  } catch (const ConfigError&) {
    throw ConfigError(key, v, "must be " + allowed + ", each " + range.Describe());
  }
  if (xs.size() == 1) return VecN::Constant(n, xs[0]);
  if (static_cast<int>(xs.size()) == n) return Eigen::Map<const VecN>(xs.data(), n);
  throw ConfigError(key, v, "must be " + allowed + ", each " + range.Describe());
}

}  // namespace smclab::core
