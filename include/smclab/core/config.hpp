#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "smclab/core/types.hpp"

namespace smclab::core {

/// One documented parameter: every key the tool accepts has a default, a unit and a line of help.
struct ParamSpec {
  std::string key;            ///< "section.name", as written in an INI file under [section].
  std::string default_value;  ///< The value when nothing overrides it.
  std::string unit;           ///< SI unit, or "-" for dimensionless / a choice.
  std::string help;           ///< What it is and where it comes from.
};

/// The set of keys the tool knows. Modules register their own (plant, control, sim, metrics).
/// An INI text's `section.name` = value pairs in file order, its line syntax checked, a key given
/// twice refused (InputError / ConfigError naming the source and the line or key). What
/// Config::MergeIniFile and the robot model files read through.
std::vector<std::pair<std::string, std::string>> ParseIniText(const std::string& text,
                                                              const std::string& source);

class ParamRegistry {
 public:
  /// Throws std::logic_error on a duplicate key (a programming error, not a user error).
  void Add(ParamSpec spec);
  const ParamSpec* Find(std::string_view key) const;
  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::size_t, std::less<>> index_;
};

/// An interval a number must lie in, with the text the error message gives.
struct Range {
  double lo{-1e308};
  double hi{1e308};
  bool lo_open{false};
  bool hi_open{false};
  bool Contains(double x) const;
  std::string Describe() const;  ///< e.g. "a number in (0, 1)".
  static Range Any() { return {}; }
  static Range Positive() { return {0.0, 1e308, true, false}; }
  static Range NonNegative() { return {0.0, 1e308, false, false}; }
  static Range OpenUnit() { return {0.0, 1.0, true, true}; }
  static Range AtLeast(double lo) { return {lo, 1e308, false, false}; }
  static Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
};

/// Resolved configuration: every registered key with its value as a string and where it came
/// from. Order of precedence, last wins: registry default < preset < --config files in order <
/// --set. Typed getters parse strictly and throw ConfigError naming the key, value and what is
/// allowed.
class Config {
 public:
  explicit Config(const ParamRegistry& registry);

  /// Sets a known key. Throws ConfigError for an unknown key.
  void Set(const std::string& key, const std::string& value, const std::string& origin);
  /// Merges an INI file (Boost.Program_options syntax: [section] then key = value). A key that
  /// appears twice in one file, an unknown key or a syntax error throws (ConfigError/InputError).
  /// A top-level `include = a.ini, b.ini` merges those files first (paths relative to this
  /// file's folder), so this file's own keys override them; a file that includes itself,
  /// directly or through others, or includes nested deeper than kMaxIncludeDepth, throws
  /// ConfigError naming the chain. Only regular text files up to 16 MiB are read.
  void MergeIniFile(const std::string& path);
  /// The same on text in memory (includes relative to the working folder); `source` names it.
  void MergeIniText(const std::string& text, const std::string& source);
  static constexpr std::size_t kMaxIncludeDepth = 16;
  /// Merges one "key=value" (the CLI's --set), recorded with `origin`.
  void MergeAssignment(const std::string& assignment, const std::string& origin = "--set");

  const std::string& GetString(const std::string& key) const;
  const std::string& Origin(const std::string& key) const;
  double GetDouble(const std::string& key, const Range& range = Range::Any()) const;
  int GetInt(const std::string& key, int lo, int hi) const;
  bool GetBool(const std::string& key) const;
  /// A per-joint value of an n-joint arm: "a" (every joint) or n comma-separated values (joint 1
  /// to n); each component checked against range.
  VecN GetJoints(const std::string& key, int n, const Range& range = Range::Any()) const;
  /// GetJoints for the paper's arm: "a" (both joints) or "a,b" (joint 1, joint 2).
  Vec2 GetVec2(const std::string& key, const Range& range = Range::Any()) const {
    return GetJoints(key, 2, range);
  }
  /// Comma-separated list, possibly empty.
  std::vector<double> GetList(const std::string& key, const Range& range = Range::Any()) const;

  const std::map<std::string, std::string>& values() const { return values_; }
  const ParamRegistry& registry() const { return *registry_; }

 private:
  void MergeIniFileImpl(const std::string& path, std::vector<std::string>* chain);
  void MergeIniTextImpl(const std::string& text, const std::string& source,
                        const std::string& base_dir, std::vector<std::string>* chain);
  const ParamRegistry* registry_;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> origins_;
};

/// Strict parse of a whole string as a finite double; nullopt on any trailing text, NaN or inf.
std::optional<double> ParseDouble(std::string_view text);

}  // namespace smclab::core
