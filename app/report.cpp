#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "common/error.hpp"

namespace porepack::app {
namespace {
// Solid volume lost to lock-up shrinks above which pack warns: a uniform packing at the rcp preset
// lost 0.01%, one at initial_porosity 0.35 5%, the correlated_flow tutorial 10% (docs/algorithm.md).
constexpr double kVolumeLostWarning = 0.01;
}  // namespace

analysis::AnalysisSpec analysis_spec_for(const scene::Scene& sc) {
  auto spec = sc.analysis;
  if (const auto& c = sc.correlation) {
    spec.correlation_max_lag =
        std::min({0.5 * sc.domain.size_x, 0.5 * sc.domain.size_y, 4 * std::max({c->length_x, c->length_y, c->length_z})});
    spec.correlation_fit_x = 2 * c->length_x;
    spec.correlation_fit_z = 2 * c->length_z;
  }
  return spec;
}

analysis::Measurements measure_for_scene(const packer::Packing& packing, const scene::Scene& scene) {
  return measure_for_scene(packing, scene, analysis_spec_for(scene));
}

analysis::Measurements measure_for_scene(const packer::Packing& packing, const scene::Scene& scene,
                                         const analysis::AnalysisSpec& spec) {
  try {
    return analysis::measure(packing, spec, scene.size_distribution().median_radius());
  } catch (const common::SettingError& e) {
    throw e.in(scene.source);
  }
}

void print_summary(const analysis::Measurements& m, const io::RunInfo& info) {
  const auto& c = m.coordination;
  fmt::print("spheres                 {}\n", m.count);
  fmt::print("mean diameter           {:.6g} m (Sauter d32 {:.6g} m)\n", m.mean_diameter, m.sauter_diameter);
  fmt::print("bulk window             z in [{:.6g}, {:.6g}] m ({:.3g} mean diameters)\n", m.window.z_lo, m.window.z_hi,
             m.window.thickness() / m.mean_diameter);
  fmt::print("porosity (bulk)         {:.5f}", m.porosity);
  if (info.calibration) fmt::print(" (target {}, porosity_index {})", info.calibration->target, info.calibration->porosity_index);
  fmt::print("\n");
  fmt::print("porosity (0 to top)     {:.5f}\n", m.porosity_whole);
  fmt::print("coordination (bulk)     {:.4f} over {} spheres, tolerance {:g}\n", c.mean, c.spheres, m.contacts.tolerance);
  fmt::print("max overlap             {:.4g} of the radii sum ({} overlapping pairs)\n", m.contacts.max_overlap_relative,
             m.contacts.overlapping_pairs);
  if (const auto& r = info.rearrangement) {
    std::string kinds;
    for (const auto& [k, v] : r->registered) kinds += fmt::format("{}{} {}", kinds.empty() ? "" : ", ", v, k);
    fmt::print("registered              {}\n", kinds);
    fmt::print("rearrangement           {} moves, {} kicks, {} spheres shrunk ({:.3g}% of the volume)\n", r->moves, r->kicks,
               r->shrunk_spheres, 100 * r->volume_lost_fraction);
    fmt::print("stability check         {} spheres break their rule{}\n", r->stability_violations,
               r->removed ? fmt::format(", {} spheres removed", r->removed) : std::string());
  }
  if (const auto& rc = m.radius_correlation) {
    // A fit is zero where none was possible (too few lags with rho > 0.02): say so, not "0 exp(-h / 0)".
    auto fit = [](const analysis::RadiusCorrelation::Fit& f, const char* axis) {
      return f.length > 0 ? fmt::format("{:.3g} exp(-h / {:.4g} m) along {}", f.amplitude, f.length, axis)
                          : fmt::format("no exponential fit along {} (radius_correlation.csv has rho)", axis);
    };
    fmt::print("ln r correlation        {}, {}", fit(rc->fit_x, "x"), fit(rc->fit_z, "z"));
    if (info.correlation && info.correlation->initial) {
      const auto& i = *info.correlation->initial;
      fmt::print("\n  as placed             {}, {}", fit(i.fit_x, "x"), fit(i.fit_z, "z"));
    }
    fmt::print("\n");
  }
  if (m.rdf) fmt::print("rdf                     {} bins to {:.3g} mean diameters\n", m.rdf->r.size(), m.rdf->max_used);
  double total = 0;
  for (const auto& [k, v] : info.timings) total += v;
  for (const auto& [k, v] : m.timings) total += v;
  fmt::print("time                    {:.3f} s\n", total);
  // Spheres shrunk on lock-up change the size distribution: the paper's runs lost under 0.9% of r_o
  // (Sec. III.B); here a tenth of the solid volume was seen to go (docs/algorithm.md, "Kicks and lock-up").
  if (const auto& r = info.rearrangement; r && r->volume_lost_fraction > kVolumeLostWarning) {
    std::fflush(stdout);
    fmt::print(stderr,
               "warning: {} of the {} spheres were shrunk on lock-up, {:.3g}% of the solid volume: the packing's sizes are no longer "
               "the scene's. A higher [packing] initial_porosity locks fewer (a preset fixes it at 0.5: give stable_sites and "
               "porosity_index instead; docs/algorithm.md, \"Kicks and lock-up\")\n",
               r->shrunk_spheres, m.count, 100 * r->volume_lost_fraction);
  }
}

}  // namespace porepack::app
