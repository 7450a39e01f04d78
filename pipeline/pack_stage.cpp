#include "pipeline/pack_stage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/calibration.hpp"
#include "analysis/radius_correlation.hpp"
#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
#include "io/packing_vtp.hpp"
#include "io/slices_png.hpp"
#include "packer/initial_placement.hpp"
#include "packer/lattice.hpp"

namespace porepack::pipeline {
namespace {

// The bulk window is measured after the packing, but a packing whose spheres could not fill it even at a porosity
// of kLoosestPorosity is refused before the rearrangement, not after it (issue 15: margin = 1000 failed after 1.76 s
// of 1.9 s).
constexpr double kLoosestPorosity = 0.7;

// The porosity profile's slabs at most: analysis::kMaxProfileSlabs (issue 15: profile_bin = 1e-9 ended in bad_alloc
// after 72 s), checked here from the placement, before the rearrangement.

// Solid volume lost to lock-up shrinks above which pack warns: a uniform packing at the rcp preset
// lost 0.01%, one at initial_porosity 0.35 5%, the correlated_flow tutorial 10% (docs/algorithm.md).
constexpr double kVolumeLostWarning = 0.01;

// The share of the field's correlation at one length below which the packing is said to have lost it (issue 17).
constexpr double kCorrelationKeptWarning = 0.5;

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
  if (slabs > analysis::kMaxProfileSlabs)
    throw common::InputError(fmt::format("{}: [analysis] profile_bin = {} mean diameters cuts a packing up to {:.3g} mean diameters thick "
                                         "into up to {:.3g} slabs, more than the {:g} a profile may have; give at least {:.3g}",
                                         sc.source, sc.analysis.profile_bin, thickest / d, slabs, analysis::kMaxProfileSlabs,
                                         thickest / d / analysis::kMaxProfileSlabs));
  if (thickest > 2 * sc.analysis.margin * d) return;
  throw common::InputError(fmt::format(
      "{}: {} spheres in a {} x {} m domain pack at most {:.3g} mean diameters thick (at a porosity of {}), too thin for a bulk window "
      "with [analysis] margin = {} (it needs more than {} mean diameters); lower [analysis] margin or pack more spheres "
      "([packing] count)",
      sc.source, placed.spheres.size(), placed.domain.size_x, placed.domain.size_y, thickest / d, loosest, sc.analysis.margin,
      2 * sc.analysis.margin));
}

// The porosity index for [packing] target_porosity, from pilots (analysis/calibration.hpp), recorded in `info`.
void calibrate(scene::Scene& sc, io::RunInfo& info, const common::Log& log) {
  log.say(fmt::format("  calibrating the porosity index for target porosity {} on {}-sphere pilots", *sc.packing.target_porosity,
                      sc.packing.pilot_count));
  const analysis::PilotSpec pilots{*sc.packing.target_porosity, sc.packing.pilot_count, sc.packing.initial_porosity, sc.packing.seed,
                                   sc.rearrangement(), sc.analysis};
  const auto cal = analysis::calibrate_porosity_index(pilots, sc.size_distribution(), [&log](const analysis::Pilot& pilot) {
    log.say(fmt::format("  pilot: I = {:>4}  porosity {:.4f}", pilot.porosity_index, pilot.porosity));
  });
  sc.packing.porosity_index = cal.porosity_index;
  io::RunInfo::Calibration c{cal.target, {}, cal.porosity_index};
  for (const auto& pilot : cal.pilots) c.pilots.emplace_back(pilot.porosity_index, pilot.porosity);
  info.calibration = c;
  log.say(fmt::format("  chose porosity_index = {} (pilot porosity {:.4f})", cal.porosity_index, cal.pilot_porosity));
}

}  // namespace

std::optional<packer::Correlation> correlation_for(const scene::Scene& sc, std::optional<analysis::DepthRatioPilot>* pilot,
                                                   const packer::FieldBudget& budget) {
  auto correlated = sc.correlated_radii();
  if (correlated) correlated->field.budget = budget;
  if (!correlated || correlated->placement != packer::CorrelatedPlacement::even_solid || sc.correlation->vertical_scale)
    return correlated;
  // Where the spheres will lie: a pilot column of the placement read where placed (scale 1) says how much it settles.
  const auto trial = packer::place_initial(sc.placement(), sc.size_distribution(), &*correlated);
  *pilot = analysis::depth_ratio_from_pilot(trial, sc.rearrangement(), sc.packing.pilot_count, sc.packing.initial_porosity, sc.analysis);
  correlated->vertical_scale = (*pilot)->scale;
  return correlated;
}

namespace {

PackedScene pack(scene::Scene sc, const common::Log& log) {
  PackedScene out;
  auto& info = out.info;
  common::Stopwatch clock;
  if (sc.packing.target_porosity && sc.packing.rearrange) {
    calibrate(sc, info, log);
    info.timings["calibration"] = clock.seconds();
    clock = {};
  }
  std::optional<analysis::DepthRatioPilot> depth_pilot;
  common::Stopwatch pilot_clock;
  const auto correlated = correlation_for(sc, &depth_pilot);
  if (depth_pilot) {
    info.timings["depth_pilot"] = pilot_clock.seconds();
    if (depth_pilot->measured)
      log.say(fmt::format("  correlated radii: a pilot of {} spheres settles to porosity {:.4f}: the field is read at {:.4f} of each "
                          "sphere's placed height",
                          depth_pilot->spheres, depth_pilot->porosity, depth_pilot->scale));
    else
      log.warn(fmt::format("note: the depth pilot ({} spheres) packs too thin to measure how much the packing settles: the correlated "
                           "field is read where each sphere is placed ([correlation] vertical_scale = 1)",
                           depth_pilot->spheres));
  }
  packer::CorrelationReport field_report;
  auto& packing = out.packing;
  packing = packer::place_initial(sc.placement(), sc.size_distribution(), correlated ? &*correlated : nullptr, &field_report);
  const auto analysis_spec = analysis_spec_for(sc);
  if (correlated) {
    const auto& f = correlated->field;
    info.correlation = io::RunInfo::Correlation{field_report, f.length_x, f.length_y, f.length_z, std::nullopt,
                                                scene::name_of(correlated->placement), correlated->vertical_scale, depth_pilot};
    // The correlation as placed, before gravity acts on it.
    const double d = 2 * sc.size_distribution().moment(1);  // expected mean diameter
    const analysis::Slab initial_window{sc.analysis.margin * d, packing.domain.height - sc.analysis.margin * d};
    if (initial_window.thickness() > 0)
      info.correlation->initial = analysis::radius_correlation(packing, initial_window, d, analysis_spec.correlation_max_lag,
                                                               analysis_spec.correlation_fit_range);
    log.say(fmt::format("  correlated radii: field {} x {} x {} nodes (embedded in {} along z), {:.2f} s", field_report.nodes_x,
                        field_report.nodes_y, field_report.nodes_z, field_report.embedded_nz, field_report.seconds));
    if (std::abs(field_report.z_stretch - 1) > 0.1)
      log.warn(fmt::format("warning: the correlated radii drawn have a mean volume {:.3g} times the distribution's, as a domain only "
                           "{:.3g} correlation lengths wide allows; to keep [packing] count at phi_0 the initial depth, and l_cz with "
                           "it, were stretched by {:.3g}. Give [domain] height instead of [packing] count to keep l_cz exact.",
                           field_report.z_stretch, sc.domain.size_x / f.length_x, field_report.z_stretch));
  }
  info.timings["placement"] = clock.seconds();
  info.stage = "initial_placement";
  refuse_a_packing_too_thin_for_its_window(packing, sc);
  info.initial_porosity_eq_3_3 = packer::initial_porosity_eq_3_3(packing);
  if (sc.packing.rearrange) {
    clock = {};
    info.rearrangement = packer::rearrange(packing, sc.rearrangement());
    info.timings["rearrangement"] = clock.seconds() - info.rearrangement->check_seconds;
    info.timings["stability_check"] = info.rearrangement->check_seconds;
    info.stage = "packed";
  }
  info.seed = sc.packing.seed;
  info.domain = packing.domain;
  info.scene_json = scene::to_json(sc);
  if (!sc.packing.rearrange) log.warn("note: [packing] rearrange = false: this is the initial, overlapping placement of Sec. III.A");
  out.measurements = analysis::measure(packing, analysis_spec, sc.size_distribution().median_radius());
  out.scene = std::move(sc);
  return out;
}

}  // namespace

std::optional<std::string> check_packing_memory(const scene::Scene& sc, double available_bytes) {
  const auto dist = sc.size_distribution();
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * dist.moment(3);
  double n = sc.packing.count ? static_cast<double>(*sc.packing.count)
                              : sc.domain.size_x * sc.domain.size_y * sc.domain.height.value_or(0) *
                                    (1 - sc.packing.initial_porosity) / mean_volume;
  std::string what = sc.packing.count ? "[packing] count" : "[domain] height (by Eq. 3.3)";
  // target_porosity's pilots are packed one at a time before the packing: the larger of the two is the peak.
  if (sc.packing.target_porosity && static_cast<double>(sc.packing.pilot_count) > n) {
    n = static_cast<double>(sc.packing.pilot_count);
    what = "[packing] pilot_count, each pilot of target_porosity";
  }
  const double bytes = n * kPackBytesPerSphere;
  if (available_bytes > 0 && bytes > available_bytes)
    throw common::InputError(fmt::format("{}: {} spheres ({}) need about {:.3g} GB to pack ({:g} bytes a sphere, docs/performance.md), "
                                         "more than this machine's {:.3g} GB; pack fewer",
                                         sc.source, n, what, bytes / 1e9, kPackBytesPerSphere, available_bytes / 1e9));
  if (bytes <= common::kAnnouncedMemoryBytes) return std::nullopt;
  return fmt::format("warning: {:.3g} spheres ({}) need about {:.3g} GB to pack ({:g} bytes a sphere, docs/performance.md)", n, what,
                     bytes / 1e9, kPackBytesPerSphere);
}

PackedScene pack_scene(scene::Scene sc, const common::Log& log) {
  const std::string source = sc.source;
  try {
    return pack(std::move(sc), log);
  } catch (const common::SettingError& e) {
    throw e.in(source);
  }
}

void write_packed(const std::filesystem::path& dir, PackedScene& p) {
  common::Stopwatch clock;
  io::write_packing_csv(dir / "packing.csv", p.packing.spheres);
  io::write_packing_vtp(dir / "packing.vtp", p.packing.spheres);
  std::vector<std::string> notes = {
      fmt::format("stage: {}; {} spheres; initial height Z = {} m{}", p.info.stage, p.packing.spheres.size(), p.packing.domain.height,
                  p.scene.domain.height ? "" : " (from [packing] count by Eq. 3.3)")};
  if (p.info.calibration) notes.push_back(fmt::format("target_porosity chose porosity_index = {}", p.scene.packing.porosity_index));
  common::write_file(dir / "scene.toml", scene::to_toml(p.scene, notes));
  p.info.timings["write"] = clock.seconds();
  io::write_measurement_files(dir, p.measurements, p.info);
}

packer::Packing write_lattice(const std::filesystem::path& dir, const scene::Scene& sc) {
  const auto kind = *sc.packing.lattice;
  auto packing = packer::lattice_packing(kind, *sc.sizes.median_radius, sc.packing.solid_fraction, sc.packing.lattice_cells);
  io::write_packing_csv(dir / "packing.csv", packing.spheres);
  io::write_packing_vtp(dir / "packing.vtp", packing.spheres);
  common::write_file(dir / "scene.toml", scene::to_toml(sc, {fmt::format("a {} lattice of {} spheres", scene::name_of(kind), packing.spheres.size())}));
  common::write_file(dir / "stats.json",
                     fmt::format("{{\n  \"stage\": \"lattice\",\n  \"lattice\": \"{}\",\n  \"count\": {},\n  \"solid_fraction\": {},\n"
                                 "  \"porosity\": {},\n  \"period\": [{}, {}, {}],\n  \"scene\": {}\n}}\n",
                                 scene::name_of(kind), packing.spheres.size(), sc.packing.solid_fraction, 1 - sc.packing.solid_fraction,
                                 packing.domain.size_x, packing.domain.size_y, packing.domain.height, scene::to_json(sc)));
  return packing;
}

analysis::AnalysisSpec analysis_spec_for(const scene::Scene& sc) {
  auto spec = sc.analysis;
  spec.seed = sc.packing.seed;
  if (const auto& c = sc.correlation) {
    spec.correlation_max_lag =
        std::min({0.5 * sc.domain.size_x, 0.5 * sc.domain.size_y, 4 * std::max({c->length_x, c->length_y, c->length_z})});
    spec.correlation_fit_range = {2 * c->length_x, 2 * c->length_y, 2 * c->length_z};
    spec.correlation_lengths = {c->length_x, c->length_y, c->length_z};
  }
  return spec;
}

analysis::Measurements measure_for_scene(const packer::Packing& packing, const scene::Scene& scene) {
  try {
    return analysis::measure(packing, analysis_spec_for(scene), scene.size_distribution().median_radius());
  } catch (const common::SettingError& e) {
    throw e.in(scene.source);
  }
}

std::vector<std::string> summary_lines(const analysis::Measurements& m, const io::RunInfo& info) {
  std::vector<std::string> out;
  const auto& c = m.coordination;
  out.push_back(fmt::format("spheres                 {}", m.count));
  out.push_back(fmt::format("mean diameter           {:.6g} m (Sauter d32 {:.6g} m)", m.mean_diameter, m.sauter_diameter));
  const auto& in = m.interior;
  out.push_back(fmt::format("bulk window             z in [{:.6g}, {:.6g}] m ({:.3g} mean diameters), the stationary interior", m.window().z_lo,
                            m.window().z_hi, m.window().thickness() / m.mean_diameter));
  out.push_back(fmt::format("porosity (bulk)         {:.5f}{}", m.porosity,
                            info.calibration ? fmt::format(" (target {}, porosity_index {})", info.calibration->target,
                                                           info.calibration->porosity_index)
                                             : std::string()));
  out.push_back(fmt::format("porosity (0 to top)     {:.5f}", m.porosity_whole));
  out.push_back(fmt::format("top layer               {:.3g} mean diameters at porosity {:.4f}{}", in.top_layer_thickness() / m.mean_diameter,
                            in.top_layer_porosity,
                            in.window.z_hi < in.margins.z_hi
                                ? fmt::format(", looser than the interior from z = {:.6g} m (the margins alone would give {:.5f})",
                                              in.window.z_hi, in.margins_porosity)
                                : std::string()));
  out.push_back(fmt::format("coordination (bulk)     {:.4f} over {} spheres, tolerance {:g}", c.mean, c.spheres, m.contacts.tolerance));
  out.push_back(fmt::format("max overlap             {:.4g} of the radii sum ({} overlapping pairs)", m.contacts.max_overlap_relative,
                            m.contacts.overlapping_pairs));
  if (const auto& r = info.rearrangement) {
    std::string kinds;
    for (const auto& [k, v] : r->registered) kinds += fmt::format("{}{} {}", kinds.empty() ? "" : ", ", v, k);
    out.push_back(fmt::format("registered              {}", kinds));
    out.push_back(fmt::format("rearrangement           {} moves, {} kicks, {} spheres shrunk ({:.3g}% of the volume), on {}", r->moves,
                              r->kicks, r->shrunk_spheres, 100 * r->volume_lost_fraction,
                              r->threads == 1 ? std::string("1 thread")
                                              : fmt::format("{} threads ({} settlings ahead of their turn made again)", r->threads, r->settled_again)));
    out.push_back(fmt::format("stability check         {} spheres break their rule{}", r->stability_violations,
                              r->removed ? fmt::format(", {} spheres removed", r->removed) : std::string()));
  }
  if (const auto& rc = m.radius_correlation) {
    // A fit is zero where none was possible (too few lags with rho > 0.02): say so, not "0 exp(-h / 0)".
    auto fit = [](const analysis::RadiusCorrelation::Fit& f, const char* axis) {
      return f.length > 0 ? fmt::format("{:.3g} exp(-h / {:.4g} m) along {}", f.amplitude, f.length, axis)
                          : fmt::format("no exponential fit along {} (radius_correlation.csv has rho)", axis);
    };
    out.push_back(fmt::format("ln r correlation        {}, {}, {}", fit(rc->fit[0], "x"), fit(rc->fit[1], "y"), fit(rc->fit[2], "z")));
    if (info.correlation && info.correlation->initial) {
      const auto& i = *info.correlation->initial;
      out.push_back(fmt::format("  as placed             {}, {}, {}", fit(i.fit[0], "x"), fit(i.fit[1], "y"), fit(i.fit[2], "z")));
    }
  }
  if (const auto& g = m.rdf)
    out.push_back(fmt::format("rdf                     {} bins to {:.3g} mean diameters, {} of {} centres as references ({:.2g} relative error at 1 D)",
                              g->r.size(), g->max_used, g->reference_spheres, g->centres, g->relative_error));
  double total = 0;
  for (const auto& [k, v] : info.timings) total += v;
  for (const auto& [k, v] : m.timings) total += v;
  out.push_back(fmt::format("time                    {:.3f} s", total));
  return out;
}

std::vector<std::string> summary_warnings(const analysis::Measurements& m, const io::RunInfo& info) {
  std::vector<std::string> out;
  // Spheres shrunk on lock-up change the size distribution: the paper's runs lost under 0.9% of r_o
  // (Sec. III.B); here a tenth of the solid volume was seen to go (docs/algorithm.md, "Kicks and lock-up").
  if (const auto& r = info.rearrangement; r && r->volume_lost_fraction > kVolumeLostWarning)
    out.push_back(fmt::format("warning: {} of the {} spheres were shrunk on lock-up, {:.3g}% of the solid volume: the packing's sizes are no "
                        "longer the scene's. A higher [packing] initial_porosity locks fewer (a preset fixes it at 0.5: give stable_sites "
                        "and porosity_index instead; docs/algorithm.md, \"Kicks and lock-up\")",
                        r->shrunk_spheres, m.count, 100 * r->volume_lost_fraction));
  // Issue 17: a packing that keeps less than half of the field's correlation at one length is, along that axis,
  // closer to an uncorrelated sand than to the one asked for.
  if (const auto& rc = m.radius_correlation; rc && m.radius_correlation_reference && info.correlation) {
    const auto& ref = *m.radius_correlation_reference;
    const std::array<double, 3> l{info.correlation->length_x, info.correlation->length_y, info.correlation->length_z};
    std::string weak;
    for (std::size_t a = 0; a < 3; ++a) {
      if (std::isfinite(ref.retained[a]) && ref.retained[a] < kCorrelationKeptWarning)
        weak += fmt::format("{}{} {:.2f} of the field's {:.3f}", weak.empty() ? "" : ", ", "xyz"[a], rc->at(static_cast<int>(a), l[a]),
                            ref.rho_at_l[a]);
    }
    if (!weak.empty())
      out.push_back(fmt::format("warning: the packing keeps less than half of the field's correlation of ln r at one correlation length "
                                "along {} (stats.json correlation.retained_at_l){} (docs/validation.md, \"Keeping the correlation\")",
                                weak, info.correlation->placement == "paper" ? "; [correlation] placement = \"even_solid\" keeps more" : ""));
  }
  return out;
}

bool reuse_output(const std::filesystem::path& dir, const std::string& resolved_toml, bool reuse, const std::vector<std::string>& leave_out,
                  const common::Log& log) {
  if (!reuse || !io::made_from_scene(dir, resolved_toml, leave_out)) return false;
  log.say(fmt::format("porepack: {} was made from the same scene: reused (--reuse)", dir.string()));
  return true;
}

void pack(const PackOptions& opt, const common::Log& log) {
  auto sc = scene::load_scene(opt.scene, opt.overrides);
  if (reuse_output(opt.output, scene::to_toml(sc), opt.reuse, {"mesh", "flow"}, log)) return;
  io::OutputDir out(opt.output, opt.force, {opt.scene});  // refuses an existing folder before any work
  log.say(fmt::format("porepack pack {} -> {}", opt.scene.string(), out.target().string()));
  const auto& p = sc.packing;
  if (sc.is_lattice()) {
    write_lattice(out.path(), sc);
    out.commit();
    log.say(fmt::format("  {} lattice, solid fraction c = {}, radius {} m, {} x {} x {} unit cells of side {:.6g} m", scene::name_of(*p.lattice),
                        p.solid_fraction,
                        *sc.sizes.median_radius, p.lattice_cells[0], p.lattice_cells[1], p.lattice_cells[2],
                        packer::lattice_spacing(*p.lattice, *sc.sizes.median_radius, p.solid_fraction)));
    log.say(fmt::format("porosity {:.6f} (exact); wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json}}", 1 - p.solid_fraction,
                        out.target().string()));
    return;
  }
  // Say what this run is, MFEM-style, before it starts.
  if (!opt.overrides.empty()) log.say(fmt::format("  overrides: --set {}", fmt::join(opt.overrides, " --set ")));
  log.say(fmt::format("  domain {} x {} m, {}, phi_0 = {}, seed {}", sc.domain.size_x, sc.domain.size_y,
                      p.count ? fmt::format("N = {}", *p.count) : fmt::format("Z = {} m", *sc.domain.height), p.initial_porosity, p.seed));
  log.say(fmt::format("  sizes: {}{}{}", scene::name_of(sc.sizes.distribution), sc.sizes.median_radius ? fmt::format(", r_o = {} m", *sc.sizes.median_radius) : "",
                      sc.sizes.distribution == scene::Distribution::lognormal ? fmt::format(", sigma = {}, truncation = {}", sc.sizes.sigma, sc.sizes.truncation)
                                                           : ""));
  if (const auto w = check_packing_memory(sc, common::physical_memory_bytes())) log.warn(*w);
  auto packed = pack_scene(std::move(sc), log);
  write_packed(out.path(), packed);
  out.commit();
  log.say_lines(summary_lines(packed.measurements, packed.info));
  log.warn_lines(summary_warnings(packed.measurements, packed.info));
  log.say(fmt::format("wrote {}/{{packing.csv, packing.vtp, scene.toml, stats.json, porosity_profile.csv, coordination_by_radius.csv{}}}",
                      out.target().string(), packed.measurements.rdf ? ", rdf.csv" : ""));
}

void analyze(const AnalyzeOptions& opt, const common::Log& log) {
  common::Stopwatch clock;
  // The packing is made: only how it is measured may change here. Any other key would be recorded in
  // the scene echoed beside the measurements, as if it had made the packing.
  for (const auto& o : opt.overrides)
    if (!o.starts_with("analysis."))
      throw common::UsageError(fmt::format("porepack analyze --set takes [analysis] keys only, got '{}'; pack again to change the "
                                           "packing (porepack pack SCENE --set ...)",
                                           o));
  const auto loaded = io::load_packing(opt.input, opt.scene, opt.overrides);
  const auto& sc = loaded.scene;
  std::optional<io::OutputDir> out;
  if (!opt.output.empty()) out.emplace(opt.output, opt.force, std::vector<std::filesystem::path>{opt.input, opt.scene});
  io::RunInfo info;
  info.timings["read"] = clock.seconds();
  info.stage = "analyzed";
  info.seed = sc.packing.seed;
  info.domain = loaded.packing.domain;
  info.initial_porosity_eq_3_3 = 1.0 - loaded.solid_volume / (sc.domain.size_x * sc.domain.size_y * loaded.packing.domain.height);
  info.scene_json = scene::to_json(sc);
  if (const auto& c = sc.correlation)
    info.correlation = io::RunInfo::Correlation{{}, c->length_x, c->length_y, c->length_z, std::nullopt, scene::name_of(c->placement),
                                                c->vertical_scale, std::nullopt};
  const auto m = measure_for_scene(loaded.packing, sc);
  if (!out) {
    std::string text = io::stats_json(m, info);
    if (text.ends_with('\n')) text.pop_back();
    log.say(text);
    return;
  }
  common::write_file(out->path() / "scene.toml", scene::to_toml(sc, {fmt::format("analysis of {}", loaded.csv.string())}));
  io::write_measurement_files(out->path(), m, info);
  out->commit();
  log.say_lines(summary_lines(m, info));
  log.warn_lines(summary_warnings(m, info));
  log.say(fmt::format("wrote {}/stats.json and its CSV files", out->target().string()));
}

void draw_slices(const SlicesOptions& opt, const common::Log& log) {
  const auto loaded = io::load_packing(opt.input, opt.scene, {});
  const auto& packing = loaded.packing;
  POREPACK_CHECK(opt.every > 0, common::UsageError, "--every must be > 0, got {}", opt.every);
  POREPACK_CHECK(opt.width >= 16 && opt.width <= 20000, common::UsageError, "--width must be in [16, 20000] pixels, got {}", opt.width);
  const std::filesystem::path target = opt.output.empty() ? std::filesystem::path(opt.input.string() + "-slices") : opt.output;
  io::OutputDir out(target, opt.force, {opt.input, opt.scene});
  const auto m = measure_for_scene(packing, loaded.scene);
  double r_lo = packing.spheres[0].radius, r_hi = r_lo;
  for (const auto& s : packing.spheres) r_lo = std::min(r_lo, s.radius), r_hi = std::max(r_hi, s.radius);
  std::vector<double> heights;
  const double spacing = opt.every * 2 * r_hi;
  for (double z = m.window().z_lo; z <= m.window().z_hi; z += spacing) heights.push_back(z);
  // A correlated packing is drawn beside its placement (made again from the scene, bit for bit), each slice
  // beside the placed height its spheres came from: the structure asked for beside the structure kept.
  std::optional<io::PlacedSlices> placed;
  if (const auto& sc = loaded.scene; sc.correlation && sc.packing.rearrange) {
    std::optional<analysis::DepthRatioPilot> pilot;
    const auto corr = correlation_for(sc, &pilot);
    placed = io::PlacedSlices{packer::place_initial(sc.placement(), sc.size_distribution(), &*corr), {}};
    const double ratio = placed->packing.domain.height / m.top;
    for (double z : heights) placed->heights.push_back(z * ratio);
    for (const auto& s : placed->packing.spheres) r_lo = std::min(r_lo, s.radius), r_hi = std::max(r_hi, s.radius);
  }
  io::write_slices_png(out.path(), packing, heights, opt.width, r_lo, r_hi, placed ? &*placed : nullptr);
  std::string index = "slice,z\n";
  if (placed) index = "slice,z,placed_z\n";
  for (std::size_t k = 0; k < heights.size(); ++k)
    index += placed ? fmt::format("slice_{:03d}.png,{},{}\n", k, heights[k], placed->heights[k]) : fmt::format("slice_{:03d}.png,{}\n", k, heights[k]);
  common::write_file(out.path() / "slices.csv", index);
  out.commit();
  log.say(fmt::format("wrote {} slices {:.3g} m apart ({} largest diameters) into {}; colour: ln r from {:.4g} m (dark) to {:.4g} m (yellow){}",
                      heights.size(), spacing, opt.every, out.target().string(), r_lo, r_hi,
                      placed ? "; each beside the placement's slice its spheres came from (left)" : ""));
}

}  // namespace porepack::pipeline
