#pragma once
// A throttled progress line for long stages, on stderr: count done, rate, ETA.
#include <chrono>
#include <cstddef>
#include <string>

namespace porepack::common {

/// Reports progress of one stage. `update` is cheap enough to call once per item: it reads the clock
/// only every 1024 calls, prints at most twice a second on a terminal (overwriting the line) and every
/// 10 s otherwise (one line each, no control codes, so logs stay clean). It also polls for Ctrl-C.
class Progress {
 public:
  /// `stage`: short name printed in brackets; `total`: items expected (0 if unknown).
  Progress(std::string stage, std::size_t total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `done` items are finished. Throws common::Interrupted after SIGINT/SIGTERM.
  void update(std::size_t done);
  /// Ends the stage; returns its wall time in seconds. Prints a final line when it printed any.
  double finish();

  /// Turns progress output off process-wide (for --quiet and for tests).
  static void set_globally_enabled(bool enabled);
  /// Whether progress output is on (no --quiet).
  static bool globally_enabled();

 private:
  void print(std::size_t done, bool final_line);
  using Clock = std::chrono::steady_clock;
  std::string stage_;
  std::size_t total_;
  bool enabled_;
  bool tty_;
  bool printed_ = false;
  bool finished_ = false;
  std::size_t calls_ = 0;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

/// Wall-clock stopwatch for stage timings (seconds).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace porepack::common
