#include "analysis/measurements.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

#include "common/progress.hpp"
#include "packer/cell_grid.hpp"

namespace porepack::analysis {

Measurements measure(const packer::Packing& packing, const AnalysisSpec& spec, double median_radius) {
  const auto& sp = packing.spheres;
  if (sp.empty()) throw std::invalid_argument("the packing has no spheres");
  Measurements m;
  m.count = sp.size();
  m.median_radius = median_radius;
  double sum_r = 0, sum_r2 = 0, sum_r3 = 0, r_min = sp[0].radius, r_max = sp[0].radius;
  m.top = sp[0].centre.z() + sp[0].radius;
  for (const auto& s : sp) {
    sum_r += s.radius;
    sum_r2 += s.radius * s.radius;
    sum_r3 += s.radius * s.radius * s.radius;
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
    m.top = std::max(m.top, s.centre.z() + s.radius);
  }
  m.mean_diameter = 2.0 * sum_r / static_cast<double>(sp.size());
  m.sauter_diameter = 2.0 * sum_r3 / sum_r2;
  const double d = m.mean_diameter;
  common::Stopwatch clock;
  m.interior = bulk_window(packing, spec.margin);
  if (!(m.window().thickness() > 0)) {
    throw common::SettingError("analysis", "margin", fmt::format(
        "the packing is {:.4g} mean diameters thick, too thin for a bulk window with margin {} (needs more than {}); "
        "lower [analysis] margin or pack more spheres",
        m.top / d, spec.margin, 2 * spec.margin));
  }

  m.porosity = m.interior.porosity;
  m.porosity_whole = slab_porosity(packing, {0.0, m.top});
  if (m.top / (spec.profile_bin * d) > kMaxProfileSlabs)
    throw common::SettingError("analysis", "profile_bin", fmt::format(
        "{} mean diameters cuts the packing, {:.4g} mean diameters thick, into {:.3g} slabs, more than the {:g} a profile may "
        "have; give at least {:.3g}",
        spec.profile_bin, m.top / d, m.top / (spec.profile_bin * d), kMaxProfileSlabs, m.top / d / kMaxProfileSlabs));
  m.profile = porosity_profile(packing, spec.profile_bin * d, m.top);
  m.timings["porosity"] = clock.seconds();

  clock = {};
  m.contacts = find_contacts(packing, spec.contact_tolerance);
  for (auto f : m.contacts.on_floor) m.floor_contacts += f;
  const auto edges = spec.radius_class_edges.empty() ? default_radius_class_edges(median_radius, r_min, r_max)
                                                     : spec.radius_class_edges;
  m.coordination = coordination(packing, m.contacts, m.window(), edges);
  m.timings["contacts"] = clock.seconds();

  if (spec.correlation_max_lag > 0) {
    clock = {};
    m.radius_correlation =
        radius_correlation(packing, m.window(), d, spec.correlation_max_lag, spec.correlation_fit_range);
    if (spec.correlation_lengths[0] > 0)
      m.radius_correlation_reference = field_reference(*m.radius_correlation, spec.correlation_lengths, packing.domain.size_x,
                                                       packing.domain.size_y, m.window().thickness(), spec.correlation_fit_range);
    m.timings["radius_correlation"] = clock.seconds();
  }
  if (spec.rdf) {
    clock = {};
    m.rdf = radial_distribution(packing, m.window(), d, spec.rdf_max, spec.rdf_bin, spec.rdf_error, spec.seed);
    m.timings["rdf"] = clock.seconds();
  }
  return m;
}

}  // namespace porepack::analysis
