#include "io/packing_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/file_output.hpp"

namespace porepack::io {

void write_packing_csv(const std::filesystem::path& file, const std::vector<packer::Sphere>& spheres) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(file.c_str(), "wb"), &std::fclose);
  if (!f) throw common::InternalError(common::write_failure(file, errno));
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "x,y,z,r\n");
  for (const auto& s : spheres) {
    // fmt's "{}" is the shortest decimal that reads back to the same double.
    fmt::format_to(std::back_inserter(buf), "{},{},{},{}\n", s.centre.x(), s.centre.y(), s.centre.z(), s.radius);
    if (buf.size() > (1u << 20)) {
      std::fwrite(buf.data(), 1, buf.size(), f.get());
      buf.clear();
    }
  }
  std::fwrite(buf.data(), 1, buf.size(), f.get());
  if (std::ferror(f.get()) || std::fclose(f.release()) != 0) throw common::InternalError(common::write_failure(file, errno));
}

std::vector<packer::Sphere> read_packing_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw common::InputError(fmt::format("cannot open packing '{}': {}", file.string(), std::strerror(errno)));
  return parse_packing_csv(in, file.string());
}

std::vector<packer::Sphere> parse_packing_csv(std::istream& in, const std::string& source) {
  std::string line;
  std::size_t number = 1;
  if (!std::getline(in, line)) throw common::InputError(fmt::format("{}: empty file, expected header x,y,z,r", source));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "x,y,z,r") throw common::InputError(fmt::format("{}:1: expected header 'x,y,z,r', got '{}'", source, common::quoted(line)));
  std::vector<packer::Sphere> spheres;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    double v[4];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (int k = 0; k < 4; ++k) {
      auto [next, ec] = std::from_chars(p, end, v[k]);
      if (ec != std::errc() || !std::isfinite(v[k]) || (k < 3 && (next == end || *next != ',')) || (k == 3 && next != end))
        throw common::InputError(fmt::format("{}:{}: expected four numbers x,y,z,r, got '{}'", source, number, common::quoted(line)));
      p = next + 1;
    }
    if (!(v[3] > 0)) throw common::InputError(fmt::format("{}:{}: radius must be > 0, got {}", source, number, v[3]));
    spheres.push_back({packer::Vec3(v[0], v[1], v[2]), v[3]});
  }
  if (spheres.empty()) throw common::InputError(fmt::format("{}: no spheres after the header", source));
  return spheres;
}

}  // namespace porepack::io
