#pragma once

namespace smclab::cli {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;
/// An output could not be written (disk full, I/O error): what was staged is removed, earlier
/// outputs are left as they were.
constexpr int kExitWriteFailed = 4;
constexpr int kExitInterrupted = 130;

/// smclab simulate: one run, timeseries.csv and metrics.json.
int SimulateCommand(int argc, char** argv);

/// smclab tune: GA + NLopt refinement, gains INI, history and checkpoint.
int TuneCommand(int argc, char** argv);

/// smclab reproduce: Table 3, Figures 3-9 and the report.
int ReproduceCommand(int argc, char** argv);

/// smclab workprec: work-precision diagram of the integrators.
int WorkPrecCommand(int argc, char** argv);

/// smclab bench: the controller benchmark over a scenario matrix.
int BenchCommand(int argc, char** argv);
/// smclab robot: what a robot model file describes (docs/robots.md).
int RobotCommand(int argc, char** argv);
/// smclab animate: a run folder drawn as the arm moving (docs/animate.md).
int AnimateCommand(int argc, char** argv);

}  // namespace smclab::cli
