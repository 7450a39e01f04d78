#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/progress.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
#include "io/packing_vtp.hpp"
#include "io/slices_png.hpp"
#include "pipeline/pack_stage.hpp"

namespace porepack::app {
namespace fs = std::filesystem;

int run_analyze(const AnalyzeOptions& opt) {
  common::Stopwatch clock;
  // The packing is made: only how it is measured may change here. Any other key would be recorded in
  // the scene echoed beside the measurements, as if it had made the packing.
  for (const auto& o : opt.overrides)
    if (o.rfind("analysis.", 0) != 0)
      throw common::UsageError(fmt::format("porepack analyze --set takes [analysis] keys only, got '{}'; pack again to change the "
                                           "packing (porepack pack SCENE --set ...)",
                                           o));
  const auto loaded = load_packing(opt.input, opt.scene, opt.overrides);
  const auto& sc = loaded.scene;
  const auto& packing = loaded.packing;
  const auto& csv = loaded.csv;
  const double volume = loaded.solid_volume;
  std::optional<io::OutputDir> out;
  if (!opt.output.empty()) out.emplace(opt.output, opt.force, std::vector<fs::path>{opt.input, opt.scene});

  io::RunInfo info;
  info.timings["read"] = clock.seconds();
  info.stage = "analyzed";
  info.seed = sc.packing.seed;
  info.domain = packing.domain;
  info.initial_porosity_eq_3_3 = 1.0 - volume / (sc.domain.size_x * sc.domain.size_y * packing.domain.height);
  info.scene_json = scene::to_json(sc);
  if (const auto& c = sc.correlation) info.correlation = io::RunInfo::Correlation{{}, c->length_x, c->length_y, c->length_z, std::nullopt};

  const auto m = pipeline::measure_for_scene(packing, sc);
  if (!out) {
    fmt::print("{}", io::stats_json(m, info));
    return 0;
  }
  common::write_file(out->path() / "scene.toml", scene::to_toml(sc, {fmt::format("analysis of {}", csv.string())}));
  io::write_measurement_files(out->path(), m, info);
  out->commit();
  print_lines(pipeline::summary_lines(m, info), stdout);
  print_lines(pipeline::summary_warnings(m, info), stderr);
  fmt::print("wrote {}/stats.json and its CSV files\n", out->target().string());
  return 0;
}

int run_slices(const SlicesOptions& opt) {
  const auto loaded = load_packing(opt.input, opt.scene, {});
  const auto& packing = loaded.packing;
  POREPACK_CHECK(opt.every > 0, common::UsageError, "--every must be > 0, got {}", opt.every);
  POREPACK_CHECK(opt.width >= 16 && opt.width <= 20000, common::UsageError, "--width must be in [16, 20000] pixels, got {}", opt.width);
  const fs::path target = opt.output.empty() ? fs::path(opt.input.string() + "-slices") : opt.output;
  io::OutputDir out(target, opt.force, {opt.input, opt.scene});
  const auto m = pipeline::measure_for_scene(packing, loaded.scene);
  double r_lo = packing.spheres[0].radius, r_hi = r_lo;
  for (const auto& s : packing.spheres) r_lo = std::min(r_lo, s.radius), r_hi = std::max(r_hi, s.radius);
  std::vector<double> heights;
  for (double z = m.window.z_lo; z <= m.window.z_hi; z += opt.every * 2 * r_hi) heights.push_back(z);
  io::write_slices_png(out.path(), packing, heights, opt.width, r_lo, r_hi);
  std::string index = "slice,z\n";
  for (std::size_t k = 0; k < heights.size(); ++k) index += fmt::format("slice_{:03d}.png,{}\n", k, heights[k]);
  common::write_file(out.path() / "slices.csv", index);
  out.commit();
  fmt::print("wrote {} slices {:.3g} m apart ({} largest diameters) into {}; colour: ln r from {:.4g} m (dark) to {:.4g} m (yellow)\n",
             heights.size(), opt.every * 2 * r_hi, opt.every, out.target().string(), r_lo, r_hi);
  return 0;
}

}  // namespace porepack::app
