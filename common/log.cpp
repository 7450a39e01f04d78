#include "common/log.hpp"

#include <cstdio>

#include <fmt/format.h>

namespace porepack::common {

Log console_log() {
  return {[](const std::string& line) {
            fmt::print("{}\n", line);
            std::fflush(stdout);
          },
          [](const std::string& line) {
            std::fflush(stdout);
            fmt::print(stderr, "{}\n", line);
            std::fflush(stderr);
          }};
}

}  // namespace porepack::common
