#include "tune_args.hpp"

#include <boost/program_options.hpp>
#include <sstream>

#include "smclab/core/program_options.hpp"

namespace smclab::cli {

namespace po = boost::program_options;

namespace {

/// One Boost option per request field (its text default shown), and the command's own.
po::options_description Options() {
  po::options_description opts("smclab tune options");
  opts.add_options()("help,h", "show this help");
  const exp::TuneRequest defaults;
  for (const exp::TuneField& f : exp::TuneRequestFields()) {
    using Kind = exp::TuneField::Kind;
    if (f.kind == Kind::kFlag) {
      opts.add_options()(f.cli.c_str(), f.help.c_str());
    } else if (f.kind == Kind::kList) {
      opts.add_options()(f.cli.c_str(), po::value<std::vector<std::string>>()->composing(),
                         f.help.c_str());
    } else {
      const std::vector<std::string> shown = f.text(defaults);
      auto* value = po::value<std::string>();
      if (!shown.empty()) value->default_value(shown.front());
      opts.add_options()(f.cli.c_str(), value, f.help.c_str());
    }
  }
  opts.add_options()("list-genes", "print the controller's genes and default bounds, then exit")(
      "quiet,q", "no progress lines");
  return opts;
}

}  // namespace

TuneArgs ParseTuneArgs(const std::vector<std::string>& argv) {
  const po::options_description opts = Options();
  po::variables_map vm;
  try {
    // A stray word is bad input, named in the message (collected under a hidden name).
    po::options_description all;
    all.add(opts).add_options()("smclab-stray-argument", po::value<std::vector<std::string>>());
    po::positional_options_description stray;
    stray.add("smclab-stray-argument", -1);
    po::store(po::command_line_parser(argv).options(all).positional(stray).run(), vm);
    if (vm.count("smclab-stray-argument")) {
      throw std::invalid_argument(
          "unexpected argument '" +
          vm["smclab-stray-argument"].as<std::vector<std::string>>().front() +
          "' (options start with --; smclab tune --help)");
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw std::invalid_argument(std::string(e.what()) + core::OptionSuggestion(e, opts) +
                                " (smclab tune --help)");
  }
  TuneArgs a;
  a.help = vm.count("help") != 0;
  a.list_genes = vm.count("list-genes") != 0;
  a.quiet = vm.count("quiet") != 0;
  if (a.help) return a;
  for (const exp::TuneField& f : exp::TuneRequestFields()) {
    const std::string name = f.cli.substr(0, f.cli.find(','));
    if (!vm.count(name) || vm[name].defaulted()) continue;
    if (f.kind == exp::TuneField::Kind::kFlag) {
      f.parse(&a.request, "");
    } else if (f.kind == exp::TuneField::Kind::kList) {
      for (const std::string& v : vm[name].as<std::vector<std::string>>()) f.parse(&a.request, v);
    } else {
      f.parse(&a.request, vm[name].as<std::string>());
    }
  }
  return a;
}

std::string TuneArgsHelp() {
  std::ostringstream os;
  os << Options();
  return os.str();
}

}  // namespace smclab::cli
