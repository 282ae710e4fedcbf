#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace smclab::core {

/// A bad input: a configuration key, its value and what is allowed. The message is one line,
/// "key 'controller.phi' = '1.5': must be in (0, 1) for the terminal surface", ready to print.
class ConfigError : public std::invalid_argument {
 public:
  ConfigError(std::string key, std::string value, std::string allowed);
  const std::string& key() const { return key_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string key_;
  std::string value_;
  std::string allowed_;
};

/// A bad value of a study request's field (core/fields.hpp), named by the field's snake_case name:
/// "refine_evals 'x': must be an integer". The faces word it in their own spelling — the command
/// line as "--refine-evals 'x': ...", Python as "refine_evals='x': ..." — from field() and
/// allowed(), never by rewriting the message. `allowed` may name other fields as {name}
/// ("needs {objectives}"), which each face spells as it spells fields; with an empty `field` the
/// error is about several fields together and `allowed` is the whole message ("{objectives} and
/// {constraint} need {algorithm} nsga2").
class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string value, std::string allowed);
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }
  /// The message with every field spelled by `spell` (the field's name → the face's word).
  std::string Words(const std::function<std::string(const std::string&)>& spell,
                    const std::string& assign) const;

 private:
  std::string field_;
  std::string value_;
  std::string allowed_;
};

/// A bad input that is not a key (an unreadable file, a malformed table): one line of text.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A run stopped by a stop signal (SIGINT, SIGTERM, SIGHUP) between two of its steps; `what`
/// says how far it got and what is on disk. Not a failure of the run, not bad input.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace smclab::core
