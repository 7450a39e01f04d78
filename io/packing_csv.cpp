#include "io/packing_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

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

LoadedPacking load_packing(const std::filesystem::path& input, const std::filesystem::path& scene_file_given,
                           const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool is_dir = fs::is_directory(input, ec);
  LoadedPacking out{scene::Scene{}, packer::Packing{}, is_dir ? input / "packing.csv" : input, 0};
  if (!fs::exists(out.csv, ec))
    throw common::InputError(fmt::format("'{}' does not exist; give a `porepack pack` output folder or a packing.csv", out.csv.string()));
  const fs::path scene_file = !scene_file_given.empty() ? scene_file_given : out.csv.parent_path() / "scene.toml";
  if (!fs::exists(scene_file, ec))
    throw common::InputError(fmt::format("no scene for '{}': '{}' does not exist; give --scene FILE (it sets the lateral period)",
                                         out.csv.string(), scene_file.string()));
  out.scene = scene::load_scene(scene_file, overrides);
  const auto& sc = out.scene;
  auto& packing = out.packing;
  packing.domain.size_x = sc.domain.size_x;
  packing.domain.size_y = sc.domain.size_y;
  packing.spheres = io::read_packing_csv(out.csv);
  // A periodic packing's centres are defined modulo the period; the cell grid wants them in [0, X).
  for (auto& s : packing.spheres) {
    s.centre.x() = packer::wrap_periodic(s.centre.x(), packing.domain.size_x);
    s.centre.y() = packer::wrap_periodic(s.centre.y(), packing.domain.size_y);
    out.solid_volume += 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
  }
  packing.domain.height =
      sc.domain.height.value_or(out.solid_volume / (sc.domain.size_x * sc.domain.size_y * (1 - sc.packing.initial_porosity)));
  return out;
}

LoadedPacking load_packing_to_mesh(const std::filesystem::path& input, const std::filesystem::path& scene_file,
                                   const std::vector<std::string>& overrides) {
  auto loaded = load_packing(input, scene_file, overrides);
  const auto made_with = loaded.csv.parent_path() / "scene.toml";
  if (const auto text = common::read_text_file(made_with);
      text && !scene::same_scene_text(*text, scene::to_toml(loaded.scene), {"mesh", "flow", "analysis"}))  // how it is meshed, solved, cut
    throw common::InputError(fmt::format(
        "{}{}{} describes another packing than the one in '{}' (made with {}): only [mesh], [flow] and [analysis] may differ here; pack "
        "again to change the rest",
        scene_file.empty() ? made_with.string() : scene_file.string(), overrides.empty() ? "" : " with --set ",
        fmt::join(overrides, " --set "), loaded.csv.parent_path().string(), made_with.string()));
  return loaded;
}

}  // namespace porepack::io
