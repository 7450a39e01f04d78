#include "common/progress.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>

#include <fmt/format.h>

#include "common/interrupt.hpp"

namespace porepack::common {
namespace {
std::atomic<bool> g_enabled{true};

std::string format_duration(double s) {
  if (s < 60) return fmt::format("{:.1f} s", s);
  if (s < 3600) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}
}  // namespace

void Progress::set_globally_enabled(bool enabled) { g_enabled = enabled; }
bool Progress::globally_enabled() { return g_enabled; }

Progress::Progress(std::string stage, std::size_t total, bool enabled)
    : stage_(std::move(stage)),
      total_(total),
      enabled_(enabled && g_enabled),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (printed_ && !finished_ && tty_) std::fputs("\n", stderr);
}

void Progress::update(std::size_t done) {
  throw_if_interrupted();  // every call: a loop of few, slow items (the field's rows) must stop too
  // The clock every 1024 calls, and every call for the first 1024 items, each of which may be slow.
  if ((++calls_ & 1023u) != 0 && done >= 1024) return;
  if (!enabled_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Quiet for the first second: short stages print nothing but the summary.
  if (elapsed < 1.0 || since < (tty_ ? 0.5 : 10.0)) return;
  last_print_ = now;
  print(done, false);
}

double Progress::finish() {
  finished_ = true;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (enabled_ && printed_) print(total_, true);
  return elapsed;
}

void Progress::print(std::size_t done, bool final_line) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  std::string line = fmt::format("[{}] {}", stage_, done);
  if (total_ > 0) {
    line += fmt::format("/{} ({:.0f}%)", total_, 100.0 * static_cast<double>(done) / static_cast<double>(total_));
  }
  line += fmt::format(", {:.3g}/s", rate);
  if (final_line) {
    line += fmt::format(", done in {}", format_duration(elapsed));
  } else if (total_ > 0 && rate > 0 && done <= total_) {
    line += fmt::format(", ETA {}", format_duration(static_cast<double>(total_ - done) / rate));
  }
  if (tty_) {
    fmt::print(stderr, "\r{:<72}{}", line, final_line ? "\n" : "");
  } else {
    fmt::print(stderr, "{}\n", line);
  }
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace porepack::common
