#include "tune_args.hpp"

#include "request_args.hpp"

namespace smclab::cli {

namespace {

const RequestArgs<exp::TuneRequest>& Args() {
  static const RequestArgs<exp::TuneRequest> args(
      "tune", exp::TuneRequestFields(),
      {{"help,h", "show this help"},
       {"list-genes", "print the controller's genes and default bounds, then exit"},
       {"quiet,q", "no progress lines"}});
  return args;
}

}  // namespace

TuneArgs ParseTuneArgs(const std::vector<std::string>& argv) {
  const auto parsed = Args().Parse(argv);
  TuneArgs a;
  a.request = parsed.request;
  a.help = parsed.Has("help");
  a.list_genes = parsed.Has("list-genes");
  a.quiet = parsed.Has("quiet");
  return a;
}

std::string TuneArgsHelp() { return Args().Help(); }

std::string TuneWords(const core::FieldError& e) { return Args().Words(e); }

}  // namespace smclab::cli
