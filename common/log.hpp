#pragma once
// Where a library says what it does while it does it, so that the libraries never print: a command gives the
// console, a test gives nothing or a list.
#include <functional>
#include <string>
#include <vector>

namespace porepack::common {

struct Log {
  std::function<void(const std::string&)> say = [](const std::string&) {};   ///< a line of what happens (stdout)
  std::function<void(const std::string&)> warn = [](const std::string&) {};  ///< a warning or note (stderr)
  void say_lines(const std::vector<std::string>& lines) const {
    for (const auto& l : lines) say(l);
  }
  void warn_lines(const std::vector<std::string>& lines) const {
    for (const auto& l : lines) warn(l);
  }
};

/// The console: say on stdout, warn on stderr, each line flushed, stdout before stderr, so that both keep their
/// order in one log file.
Log console_log();

}  // namespace porepack::common
