#pragma once

// The command line's receiver of the library's progress events (core/progress.hpp): on a
// terminal one line redrawn in place, a bar with the stage's count and an ETA; in a log (stderr
// not a terminal) one plain line per event. Thread-safe. The ETA of a stage is the time since its
// first event over the units done since, times the units left. A log gets at most a line a
// second, besides each stage's first and last.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "smclab/core/progress.hpp"

namespace smclab::cli {

class ProgressPrinter {
 public:
  /// `quiet_for`: print nothing until this many seconds have passed (for runs that are usually
  /// short, e.g. simulate); 0 prints from the first event.
  explicit ProgressPrinter(double quiet_for = 0.0)
      : tty_(::isatty(STDERR_FILENO) != 0), quiet_for_(quiet_for), t0_(Clock::now()) {}
  ~ProgressPrinter() { Finish(); }
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  /// The callback to hand to the library; valid while this printer lives.
  core::ProgressCallback Callback() {
    return [this](const core::ProgressEvent& e) { Print(e); };
  }

  /// Ends a redrawn line (before other output).
  void Finish() {
    std::lock_guard<std::mutex> lock(mu_);
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  double Since(Clock::time_point t) const {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }

  void Print(const core::ProgressEvent& e) {
    std::lock_guard<std::mutex> lock(mu_);
    if (e.stage != stage_) {  // a new stage restarts the ETA
      if (open_line_) std::fputc('\n', stderr);
      open_line_ = false;
      stage_ = e.stage;
      stage_t0_ = Clock::now();
      stage_done0_ = e.done;
    }
    if (Since(t0_) < quiet_for_) return;
    std::string count;
    char buf[160];
    if (e.total > 0) {
      std::snprintf(buf, sizeof buf, "%s %g/%g", e.stage.c_str(), e.done, e.total);
      count = buf;
      const double rate = (e.done - stage_done0_) / std::max(Since(stage_t0_), 1e-9);
      if (e.done > stage_done0_ && e.done < e.total) {
        std::snprintf(buf, sizeof buf, "  ETA %.0f s", (e.total - e.done) / rate);
        count += buf;
      }
    } else {
      count = e.stage;
    }
    if (!tty_) {
      // A log gets a stage's first and last event and at most one line a second between.
      const bool edge = e.done == stage_done0_ || (e.total > 0 && e.done >= e.total);
      if (!edge && Since(last_line_) < 1.0) return;
      last_line_ = Clock::now();
      std::fprintf(stderr, "%s%s%s\n", count.c_str(), e.detail.empty() ? "" : "  ",
                   e.detail.c_str());
      std::fflush(stderr);
      return;
    }
    std::string bar;
    if (e.total > 0) {
      constexpr int kWidth = 24;
      const int filled = static_cast<int>(kWidth * std::min(1.0, e.done / e.total));
      bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kWidth - filled), '.') + "] ";
    }
    std::string line = bar + count + (e.detail.empty() ? "" : "  " + e.detail);
    if (line.size() < width_) line += std::string(width_ - line.size(), ' ');
    width_ = line.size();
    std::fprintf(stderr, "\r%s", line.c_str());
    std::fflush(stderr);
    open_line_ = true;
  }

  const bool tty_;
  const double quiet_for_;
  const Clock::time_point t0_;
  std::mutex mu_;
  std::string stage_;
  Clock::time_point stage_t0_;
  Clock::time_point last_line_{};
  double stage_done0_{0.0};
  bool open_line_{false};
  std::size_t width_{0};
};

}  // namespace smclab::cli
