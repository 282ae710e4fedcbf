// smclab animate: a run folder drawn as the arm moving (docs/animate.md). A face over
// exp::Animate: the options are exp::AnimateRequestFields(); the run's folder may also be the
// first word (`smclab animate results/run --out arm.html`).
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "exit_for.hpp"
#include "request_args.hpp"
#include "signals.hpp"
#include "smclab/exp/animate.hpp"

namespace smclab::cli {

int AnimateCommand(int argc, char** argv) {
  const RequestArgs<exp::AnimateRequest> args(
      "animate", exp::AnimateRequestFields(),
      {{"help,h", "show this help"}, {"quiet,q", "print nothing on success"}});
  try {
    std::vector<std::string> words(argv + 1, argv + argc);
    if (!words.empty() && !words.front().empty() && words.front().front() != '-') {
      words.insert(words.begin(), "--run");  // the run's folder as the first word
    }
    const auto parsed = args.Parse(words);
    if (parsed.Has("help")) {
      std::cout << "usage: smclab animate RUN_FOLDER --out arm.html|arm.gif|arm.mp4 [--fps 25]\n\n"
                << args.Help()
                << "\nRUN_FOLDER is what smclab simulate --out wrote (timeseries.csv, "
                   "metrics.json).\n.html: one page, nothing fetched when it is opened (three.js "
                   "inside it); .gif, .mp4: matplotlib (.mp4 with ffmpeg).\n";
      return kExitOk;
    }
    core::StudyHooks hooks;
    hooks.stop = InstallStopHandlers();
    const exp::AnimateReport report = exp::Animate(parsed.request, hooks);
    if (!parsed.Has("quiet")) {
      std::printf("wrote %s: %d frames over %.6g s of the run\n", report.written.c_str(),
                  report.frames, report.duration);
    }
  } catch (...) {
    return ExitForCurrentException("animate", args.infos());
  }
  return kExitOk;
}

}  // namespace smclab::cli
