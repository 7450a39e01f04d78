#include <cstdio>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.hpp"
#include "common/machine.hpp"
#include "io/output_dir.hpp"
#include "packer/lattice.hpp"
#include "pipeline/pack_stage.hpp"

namespace porepack::app {

void print_lines(const std::vector<std::string>& lines, std::FILE* to) {
  if (to == stderr) std::fflush(stdout);  // after what stdout said, also when both go to one log
  for (const auto& line : lines) fmt::print(to, "{}\n", line);
  std::fflush(to);
}

int run_pack(const PackOptions& opt) {
  auto sc = scene::load_scene(opt.scene, opt.overrides);
  if (can_reuse(opt.output, scene::to_toml(sc), opt.reuse, true)) return 0;
  io::OutputDir out(opt.output, opt.force, {opt.scene});  // refuses an existing folder before any work
  fmt::print("porepack pack {} -> {}\n", opt.scene.string(), out.target().string());
  if (sc.is_lattice()) {
    const auto& p = sc.packing;
    pipeline::write_lattice(out.path(), sc);
    out.commit();
    fmt::print("  {} lattice, solid fraction c = {}, radius {} m, {} x {} x {} unit cells of side {:.6g} m\n", p.lattice, p.solid_fraction,
               *sc.sizes.median_radius, p.lattice_cells[0], p.lattice_cells[1], p.lattice_cells[2],
               packer::lattice_spacing(packer::lattice_kind_from(p.lattice), *sc.sizes.median_radius, p.solid_fraction));
    fmt::print("porosity {:.6f} (exact); wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json}}\n", 1 - p.solid_fraction,
               out.target().string());
    return 0;
  }
  // Say what this run is, MFEM-style, before it starts.
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  const auto& p = sc.packing;
  fmt::print("  domain {} x {} m, {}, phi_0 = {}, seed {}\n", sc.domain.size_x, sc.domain.size_y,
             p.count ? fmt::format("N = {}", *p.count) : fmt::format("Z = {} m", *sc.domain.height), p.initial_porosity, p.seed);
  fmt::print("  sizes: {}{}{}\n", sc.sizes.distribution, sc.sizes.median_radius ? fmt::format(", r_o = {} m", *sc.sizes.median_radius) : "",
             sc.sizes.distribution == "lognormal" ? fmt::format(", sigma = {}, truncation = {}", sc.sizes.sigma, sc.sizes.truncation) : "");
  std::fflush(stdout);
  if (const auto w = pipeline::check_packing_memory(sc, common::physical_memory_bytes())) print_lines({*w}, stderr);
  const pipeline::PackLog log{[](const std::string& line) { print_lines({line}, stdout); },
                              [](const std::string& line) { print_lines({line}, stderr); }};
  auto packed = pipeline::pack_scene(std::move(sc), log);
  pipeline::write_packed(out.path(), packed);
  out.commit();
  print_lines(pipeline::summary_lines(packed.measurements, packed.info), stdout);
  print_lines(pipeline::summary_warnings(packed.measurements, packed.info), stderr);
  fmt::print("wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json, porosity_profile.csv, coordination_by_radius.csv{}}}\n",
             out.target().string(), packed.measurements.rdf ? ", rdf.csv" : "");
  return 0;
}

}  // namespace porepack::app
