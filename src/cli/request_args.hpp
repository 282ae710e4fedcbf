#pragma once
// A study's command line made from its request's field list (core/fields.hpp): the options and
// --help, argv → the request, and a bad field worded as the option it is here. Every study
// command goes through this one builder, so --help, the parser, the JSON record and Python's
// keywords cannot drift apart; a command adds only its own switches (--help, --quiet, ...).

#include <boost/program_options.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "program_options.hpp"
#include "smclab/core/fields.hpp"

namespace smclab::cli {

/// A switch of the command itself, not of the request ("quiet,q", "no progress lines").
struct CommandSwitch {
  std::string cli, help;
};

/// "--threads '-1': must be >= 0 (0 = every core)": a FieldError in the command line's words,
/// the field found by name in `fields` (its name with '-' for '_' when it is not there).
inline std::string OptionWords(const core::FieldError& e,
                               const std::vector<core::FieldInfo>& fields) {
  return e.Words(
      [&fields](const std::string& name) {
        for (const core::FieldInfo& f : fields) {
          if (f.name == name) return "--" + f.option();
        }
        std::string option = name;
        for (char& c : option) c = c == '_' ? '-' : c;
        return "--" + option;
      },
      " ");
}

/// The options of one command: the request's fields (each with its default shown), then the
/// command's switches.
template <typename R>
class RequestArgs {
 public:
  RequestArgs(std::string command, const core::FieldList<R>& fields,
              std::vector<CommandSwitch> switches)
      : command_(std::move(command)),
        fields_(fields),
        infos_(core::FieldInfos(fields)),
        switches_(std::move(switches)) {}

  struct Parsed {
    R request;
    std::set<std::string> switches;  ///< The command's switches given, by long name.
    bool Has(const std::string& name) const { return switches.count(name) != 0; }
  };

  /// The arguments after the command's word. Throws std::invalid_argument with one line naming
  /// the option and what it allows (an unknown option, a stray word, a value that does not
  /// parse). With --help only the switches are read.
  Parsed Parse(const std::vector<std::string>& args) const {
    namespace po = boost::program_options;
    const po::options_description opts = Options();
    po::variables_map vm;
    try {
      // A stray word is bad input, named in the message (collected under a hidden name).
      po::options_description all;
      all.add(opts).add_options()("smclab-stray-argument", po::value<std::vector<std::string>>());
      po::positional_options_description stray;
      stray.add("smclab-stray-argument", -1);
      po::store(po::command_line_parser(args).options(all).positional(stray).run(), vm);
      if (vm.count("smclab-stray-argument")) {
        throw std::invalid_argument(
            "unexpected argument '" +
            vm["smclab-stray-argument"].as<std::vector<std::string>>().front() +
            "' (options start with --; smclab " + command_ + " --help)");
      }
      po::notify(vm);
    } catch (const po::error& e) {
      throw std::invalid_argument(std::string(e.what()) + OptionSuggestion(e, opts) + " (smclab " +
                                  command_ + " --help)");
    }
    Parsed p;
    for (const CommandSwitch& s : switches_) {
      const std::string name = s.cli.substr(0, s.cli.find(','));
      if (vm.count(name)) p.switches.insert(name);
    }
    if (p.Has("help")) return p;
    try {
      for (const core::Field<R>& f : fields_) {
        const std::string name = f.option();
        if (!vm.count(name) || vm[name].defaulted()) continue;
        if (f.kind == core::FieldKind::kFlag) {
          f.parse(&p.request, "");
        } else if (f.kind == core::FieldKind::kList) {
          for (const std::string& v : vm[name].as<std::vector<std::string>>()) {
            f.parse(&p.request, v);
          }
        } else {
          f.parse(&p.request, vm[name].as<std::string>());
        }
      }
    } catch (const core::FieldError& e) {
      throw std::invalid_argument(Words(e));
    }
    return p;
  }

  /// The option table --help prints.
  std::string Help() const {
    std::ostringstream os;
    os << Options();
    return os.str();
  }

  std::string Words(const core::FieldError& e) const { return OptionWords(e, infos_); }
  const std::vector<core::FieldInfo>& infos() const { return infos_; }

 private:
  boost::program_options::options_description Options() const {
    namespace po = boost::program_options;
    po::options_description opts("smclab " + command_ + " options");
    for (const CommandSwitch& s : switches_) {
      if (s.cli.rfind("help", 0) == 0) opts.add_options()(s.cli.c_str(), s.help.c_str());
    }
    const R defaults;
    for (const core::Field<R>& f : fields_) {
      if (f.kind == core::FieldKind::kFlag) {
        opts.add_options()(f.cli.c_str(), f.help.c_str());
      } else if (f.kind == core::FieldKind::kList) {
        opts.add_options()(f.cli.c_str(), po::value<std::vector<std::string>>()->composing(),
                           f.help.c_str());
      } else {
        const std::vector<std::string> shown = f.text(defaults);
        auto* value = po::value<std::string>();
        if (!shown.empty()) value->default_value(shown.front());
        opts.add_options()(f.cli.c_str(), value, f.help.c_str());
      }
    }
    for (const CommandSwitch& s : switches_) {
      if (s.cli.rfind("help", 0) != 0) opts.add_options()(s.cli.c_str(), s.help.c_str());
    }
    return opts;
  }

  std::string command_;
  const core::FieldList<R>& fields_;
  std::vector<core::FieldInfo> infos_;
  std::vector<CommandSwitch> switches_;
};

}  // namespace smclab::cli
