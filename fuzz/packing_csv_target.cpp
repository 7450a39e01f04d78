#include <cmath>
#include <sstream>
#include <string>

#include "common/error.hpp"
#include "fuzz/targets.hpp"
#include "io/packing_csv.hpp"

namespace porepack::fuzz {

int packing_csv_input(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    for (const auto& s : io::parse_packing_csv(in, "fuzz.csv"))
      if (!s.centre.allFinite() || !std::isfinite(s.radius) || !(s.radius > 0)) throw Finding("a sphere read is not finite or has r <= 0");
  } catch (const common::Error&) {
  }
  return 0;
}

}  // namespace porepack::fuzz
