#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/radius_correlation.hpp"
#include "analysis/calibration.hpp"
#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
#include "io/packing_vtp.hpp"
#include "packer/initial_placement.hpp"
#include "packer/lattice.hpp"

namespace porepack::app {
namespace {

// A regular lattice: nothing to place or rearrange, nothing random to measure.
int write_lattice(const scene::Scene& sc, const PackOptions& opt, io::OutputDir& out) {
  const auto kind = packer::lattice_kind_from(sc.packing.lattice);
  const double a = *sc.sizes.median_radius;
  const auto packing = packer::lattice_packing(kind, a, sc.packing.solid_fraction, sc.packing.lattice_cells);
  fmt::print("porepack pack {} -> {}\n  {} lattice, solid fraction c = {}, radius {} m, {} x {} x {} unit cells of side {:.6g} m\n",
             opt.scene.string(), out.target().string(), sc.packing.lattice, sc.packing.solid_fraction, a, sc.packing.lattice_cells[0],
             sc.packing.lattice_cells[1], sc.packing.lattice_cells[2], packer::lattice_spacing(kind, a, sc.packing.solid_fraction));
  io::write_packing_csv(out.path() / "packing.csv", packing.spheres);
  io::write_packing_vtp(out.path() / "packing.vtp", packing.spheres);
  common::write_file(out.path() / "scene.toml", scene::to_toml(sc, {fmt::format("a {} lattice of {} spheres", sc.packing.lattice, packing.spheres.size())}));
  common::write_file(out.path() / "stats.json",
                     fmt::format("{{\n  \"stage\": \"lattice\",\n  \"lattice\": \"{}\",\n  \"count\": {},\n  \"solid_fraction\": {},\n"
                     "  \"porosity\": {},\n  \"period\": [{}, {}, {}],\n  \"scene\": {}\n}}\n",
                     sc.packing.lattice, packing.spheres.size(), sc.packing.solid_fraction, 1 - sc.packing.solid_fraction,
                     packing.domain.size_x, packing.domain.size_y, packing.domain.height, scene::to_json(sc)));
  out.commit();
  fmt::print("porosity {:.6f} (exact); wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json}}\n", 1 - sc.packing.solid_fraction,
             out.target().string());
  return 0;
}

// The bulk window is measured after the packing, but a packing whose spheres could not fill it even at a porosity
// of kLoosestPorosity is refused before the rearrangement, not after it (issue 15: margin = 1000 failed after 1.76 s
// of 1.9 s).
constexpr double kLoosestPorosity = 0.7;

// The porosity profile's slabs at most: 10^7 (issue 15: profile_bin = 1e-9 ended in bad_alloc after 72 s).
constexpr double kMaxProfileSlabs = 1e7;
// Peak memory of a packing per sphere (bytes), rounded up from docs/performance.md's 127 to 149 at 10^6.
constexpr double kPackBytesPerSphere = 150;

// What the packing will need in memory, from the scene, before anything is drawn: refused above this machine's
// memory, said above 8 GB.
void check_packing_memory(const scene::Scene& sc) {
  const auto dist = sc.size_distribution();
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * dist.moment(3);
  const double n = sc.packing.count ? static_cast<double>(*sc.packing.count)
                                    : sc.domain.size_x * sc.domain.size_y * sc.domain.height.value_or(0) *
                                          (1 - sc.packing.initial_porosity) / mean_volume;
  const double bytes = n * kPackBytesPerSphere;
  const double have = common::physical_memory_bytes();
  const std::string what = sc.packing.count ? "[packing] count" : "[domain] height (by Eq. 3.3)";
  if (have > 0 && bytes > have)
    throw common::InputError(fmt::format("{}: {} spheres ({}) need about {:.3g} GB to pack ({:g} bytes a sphere, docs/performance.md), "
                                         "more than this machine's {:.3g} GB; pack fewer",
                                         sc.source, n, what, bytes / 1e9, kPackBytesPerSphere, have / 1e9));
  if (bytes > common::kAnnouncedMemoryBytes)
    fmt::print(stderr, "warning: {:.3g} spheres ({}) need about {:.3g} GB to pack ({:g} bytes a sphere, docs/performance.md)\n", n, what,
               bytes / 1e9, kPackBytesPerSphere);
}

void refuse_a_packing_too_thin_for_its_window(const packer::Packing& placed, const scene::Scene& sc) {
  double solid = 0, sum_d = 0, d_max = 0;
  for (const auto& s : placed.spheres) {
    solid += 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
    sum_d += 2 * s.radius;
    d_max = std::max(d_max, 2 * s.radius);
  }
  if (placed.spheres.empty()) return;
  const double d = sum_d / static_cast<double>(placed.spheres.size());
  // The placement itself (rearrange = false) is as loose as phi_0.
  const double loosest = std::max(kLoosestPorosity, sc.packing.initial_porosity);
  const double thickest = solid / (placed.domain.size_x * placed.domain.size_y * (1 - loosest)) + d_max;
  const double slabs = thickest / (sc.analysis.profile_bin * d);
  if (slabs > kMaxProfileSlabs)
    throw common::InputError(fmt::format("{}: [analysis] profile_bin = {} mean diameters cuts a packing up to {:.3g} mean diameters thick "
                                         "into up to {:.3g} slabs, more than the {:g} a profile may have; give at least {:.3g}",
                                         sc.source, sc.analysis.profile_bin, thickest / d, slabs, kMaxProfileSlabs,
                                         thickest / d / kMaxProfileSlabs));
  if (thickest > 2 * sc.analysis.margin * d) return;
  throw common::InputError(fmt::format(
      "{}: {} spheres in a {} x {} m domain pack at most {:.3g} mean diameters thick (at a porosity of {}), too thin for a bulk window "
      "with [analysis] margin = {} (it needs more than {} mean diameters); lower [analysis] margin or pack more spheres "
      "([packing] count)",
      sc.source, placed.spheres.size(), placed.domain.size_x, placed.domain.size_y, thickest / d, loosest, sc.analysis.margin,
      2 * sc.analysis.margin));
}

}  // namespace

int run_pack(const PackOptions& opt) {
  auto sc = scene::load_scene(opt.scene, opt.overrides);
  if (can_reuse(opt.output, scene::to_toml(sc), opt.reuse, true)) return 0;
  io::OutputDir out(opt.output, opt.force, {opt.scene});  // refuses an existing folder before any work
  if (sc.is_lattice()) return write_lattice(sc, opt, out);

  // Say what this run is, MFEM-style, before it starts.
  fmt::print("porepack pack {} -> {}\n", opt.scene.string(), out.target().string());
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  const auto& p = sc.packing;
  fmt::print("  domain {} x {} m, {}, phi_0 = {}, seed {}\n", sc.domain.size_x, sc.domain.size_y,
             p.count ? fmt::format("N = {}", *p.count) : fmt::format("Z = {} m", *sc.domain.height), p.initial_porosity, p.seed);
  fmt::print("  sizes: {}", sc.sizes.distribution);
  if (sc.sizes.median_radius) fmt::print(", r_o = {} m", *sc.sizes.median_radius);
  if (sc.sizes.distribution == "lognormal") fmt::print(", sigma = {}, truncation = {}", sc.sizes.sigma, sc.sizes.truncation);
  fmt::print("\n");
  std::fflush(stdout);

  check_packing_memory(sc);
  io::RunInfo info;
  common::Stopwatch clock;
  if (sc.packing.target_porosity && sc.packing.rearrange) {
    fmt::print("  calibrating the porosity index for target porosity {} on {}-sphere pilots\n", *sc.packing.target_porosity,
               sc.packing.pilot_count);
    const analysis::PilotSpec pilots{*sc.packing.target_porosity, sc.packing.pilot_count, sc.packing.initial_porosity, sc.packing.seed,
                                     sc.rearrangement(), sc.analysis};
    analysis::Calibration cal;
    try {
      cal = analysis::calibrate_porosity_index(pilots, sc.size_distribution(), [](const analysis::Pilot& pilot) {
        fmt::print("  pilot: I = {:>4}  porosity {:.4f}\n", pilot.porosity_index, pilot.porosity);
      });
    } catch (const common::SettingError& e) {
      throw e.in(sc.source);
    }
    sc.packing.porosity_index = cal.porosity_index;
    io::RunInfo::Calibration c{cal.target, {}, cal.porosity_index};
    for (const auto& pilot : cal.pilots) c.pilots.emplace_back(pilot.porosity_index, pilot.porosity);
    info.calibration = c;
    info.timings["calibration"] = clock.seconds();
    fmt::print("  chose porosity_index = {} (pilot porosity {:.4f})\n", cal.porosity_index, cal.pilot_porosity);
    clock = {};
  }
  packer::Packing packing;
  const auto correlated = sc.correlated_radii();
  packer::CorrelationReport field_report;
  try {
    packing = packer::place_initial(sc.placement(), sc.size_distribution(), correlated ? &*correlated : nullptr, &field_report);
  } catch (const common::SettingError& e) {
    throw e.in(sc.source);
  }
  const auto analysis_spec = analysis_spec_for(sc);
  if (correlated) {
    const auto& f = correlated->field;
    info.correlation = io::RunInfo::Correlation{field_report, f.length_x, f.length_y, f.length_z, std::nullopt};
    // The correlation as placed, before gravity acts on it.
    const double d = 2 * sc.size_distribution().moment(1);  // expected mean diameter
    const analysis::Slab initial_window{sc.analysis.margin * d, packing.domain.height - sc.analysis.margin * d};
    if (initial_window.thickness() > 0)
      info.correlation->initial = analysis::radius_correlation(packing, initial_window, d, analysis_spec.correlation_max_lag,
                                                               analysis_spec.correlation_fit_x, analysis_spec.correlation_fit_z);
    fmt::print("  correlated radii: field {} x {} x {} nodes (embedded in {} along z), {:.2f} s\n", field_report.nodes_x,
               field_report.nodes_y, field_report.nodes_z, field_report.embedded_nz, field_report.seconds);
    if (std::abs(field_report.z_stretch - 1) > 0.1) {
      fmt::print(stderr,
                 "warning: the correlated radii drawn have a mean volume {:.3g} times the distribution's, as a domain only "
                 "{:.3g} correlation lengths wide allows; to keep [packing] count at phi_0 the initial depth, and l_cz with "
                 "it, were stretched by {:.3g}. Give [domain] height instead of [packing] count to keep l_cz exact.\n",
                 field_report.z_stretch, sc.domain.size_x / f.length_x, field_report.z_stretch);
    }
  }
  info.timings["placement"] = clock.seconds();
  info.stage = "initial_placement";
  refuse_a_packing_too_thin_for_its_window(packing, sc);
  info.initial_porosity_eq_3_3 = packer::initial_porosity_eq_3_3(packing);
  if (p.rearrange) {
    clock = {};
    try {
      info.rearrangement = packer::rearrange(packing, sc.rearrangement());
    } catch (const common::SettingError& e) {
      throw e.in(sc.source);
    }
    info.timings["rearrangement"] = clock.seconds();
    info.stage = "packed";
  }
  info.seed = p.seed;
  info.domain = packing.domain;
  info.scene_json = scene::to_json(sc);
  if (!p.rearrange)
    fmt::print(stderr, "note: [packing] rearrange = false: this is the initial, overlapping placement of Sec. III.A\n");

  const auto m = measure_for_scene(packing, sc);

  clock = {};
  io::write_packing_csv(out.path() / "packing.csv", packing.spheres);
  io::write_packing_vtp(out.path() / "packing.vtp", packing.spheres);
  std::vector<std::string> notes = {
      fmt::format("stage: {}; {} spheres; initial height Z = {} m{}", info.stage, packing.spheres.size(), packing.domain.height,
                  sc.domain.height ? "" : " (from [packing] count by Eq. 3.3)")};
  if (info.calibration) notes.push_back(fmt::format("target_porosity chose porosity_index = {}", sc.packing.porosity_index));
  common::write_file(out.path() / "scene.toml", scene::to_toml(sc, notes));
  info.timings["write"] = clock.seconds();
  io::write_measurement_files(out.path(), m, info);
  out.commit();

  print_summary(m, info);
  fmt::print("wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json, porosity_profile.csv, coordination_by_radius.csv{}}}\n",
             out.target().string(), m.rdf ? ", rdf.csv" : "");
  return 0;
}

}  // namespace porepack::app
