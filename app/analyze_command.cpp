#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
#include "io/packing_vtp.hpp"

namespace porepack::app {
namespace fs = std::filesystem;

int run_analyze(const AnalyzeOptions& opt) {
  std::error_code ec;
  const bool is_dir = fs::is_directory(opt.input, ec);
  const fs::path csv = is_dir ? opt.input / "packing.csv" : opt.input;
  if (!fs::exists(csv, ec))
    throw common::InputError(fmt::format("'{}' does not exist; give a `porepack pack` output folder or a packing.csv", csv.string()));
  const fs::path scene_file = !opt.scene.empty() ? opt.scene : csv.parent_path() / "scene.toml";
  if (!fs::exists(scene_file, ec))
    throw common::InputError(fmt::format("no scene for '{}': '{}' does not exist; give --scene FILE (it sets the lateral period)",
                                         csv.string(), scene_file.string()));
  const auto sc = scene::load_scene(scene_file, opt.overrides);
  std::optional<io::OutputDir> out;
  if (!opt.output.empty()) out.emplace(opt.output, opt.force);

  io::RunInfo info;
  common::Stopwatch clock;
  packer::Packing packing;
  packing.domain.size_x = sc.domain.size_x;
  packing.domain.size_y = sc.domain.size_y;
  packing.spheres = io::read_packing_csv(csv);
  // A periodic packing's centres are defined modulo the period; the cell grid wants them in [0, X).
  double volume = 0;
  for (auto& s : packing.spheres) {
    s.centre.x() = packer::wrap_periodic(s.centre.x(), packing.domain.size_x);
    s.centre.y() = packer::wrap_periodic(s.centre.y(), packing.domain.size_y);
    volume += 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
  }
  packing.domain.height = sc.domain.height.value_or(volume / (sc.domain.size_x * sc.domain.size_y * (1 - sc.packing.initial_porosity)));
  info.timings["read"] = clock.seconds();
  info.stage = "analyzed";
  info.seed = sc.packing.seed;
  info.domain = packing.domain;
  info.initial_porosity_eq_3_3 = 1.0 - volume / (sc.domain.size_x * sc.domain.size_y * packing.domain.height);
  info.scene_json = scene::to_json(sc);

  const auto m = measure_for_scene(packing, sc);
  if (!out) {
    fmt::print("{}", io::stats_json(m, info));
    return 0;
  }
  std::ofstream(out->path() / "scene.toml") << scene::to_toml(sc, {fmt::format("analysis of {}", csv.string())});
  io::write_measurement_files(out->path(), m, info);
  out->commit();
  print_summary(m, info);
  fmt::print("wrote {}/stats.json and its CSV files\n", out->target().string());
  return 0;
}

}  // namespace porepack::app
