#include "packer/initial_placement.hpp"

#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "common/progress.hpp"
#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {
double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
}  // namespace

namespace {

Packing place_correlated(const PlacementSpec& spec, const SizeDistribution& sizes, const Correlation& corr,
                         CorrelationReport* report) {
  const double area = spec.size_x * spec.size_y;
  const double solid_share = 1.0 - spec.initial_porosity;
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * sizes.moment(3);
  FieldSpec fs = corr.field;
  fs.size_x = spec.size_x;
  fs.size_y = spec.size_y;
  fs.size_z = spec.count ? static_cast<double>(*spec.count) * mean_volume / (area * solid_share) : *spec.height;
  common::Stopwatch clock;
  const GaussianField field = simulate_gaussian_field(fs);
  if (report) {
    report->nodes_x = field.nx, report->nodes_y = field.ny, report->nodes_z = field.nz;
    report->embedded_nz = field.embedded_nz, report->embeddings_tried = field.embeddings_tried;
    report->min_eigenvalue = field.min_eigenvalue;
    report->seconds = clock.seconds();
  }
  auto radius_at = [&](const Vec3& p) { return sizes.radius_at(gsl_cdf_ugaussian_P(field.nearest(p))); };

  RandomStream position_rng(spec.seed, Stream::positions);
  auto draw_position = [&] {
    const double x = spec.size_x * position_rng.uniform();
    const double y = spec.size_y * position_rng.uniform();
    const double z = fs.size_z * position_rng.uniform();
    return Vec3(x, y, z);
  };
  Packing packing;
  packing.domain = {spec.size_x, spec.size_y, fs.size_z};
  double volume = 0;
  if (spec.count) {
    if (*spec.count == 0) throw std::invalid_argument("sphere count must be >= 1");
    packing.spheres.resize(*spec.count);
    for (auto& s : packing.spheres) {
      s.centre = draw_position();
      s.radius = radius_at(s.centre);
      volume += sphere_volume(s.radius);
    }
    // Eq. 3.3 with equality for the radii drawn: stretch the depth (and the centres with it).
    const double height = volume / (area * solid_share);
    const double stretch = height / fs.size_z;
    for (auto& s : packing.spheres) s.centre.z() *= stretch;
    packing.domain.height = height;
    if (report) report->z_stretch = stretch;
  } else {
    const double max_solid = solid_share * area * fs.size_z;
    for (;;) {
      const Vec3 c = draw_position();
      const double r = radius_at(c);
      if (volume + sphere_volume(r) > max_solid) break;
      volume += sphere_volume(r);
      packing.spheres.push_back({c, r});
    }
  }
  return packing;
}

}  // namespace

Packing place_initial(const PlacementSpec& spec, const SizeDistribution& sizes, const Correlation* correlation,
                      CorrelationReport* report) {
  if (!(spec.size_x > 0 && spec.size_y > 0))
    throw std::invalid_argument(fmt::format("domain size must be > 0, got [{}, {}]", spec.size_x, spec.size_y));
  if (spec.height.has_value() == spec.count.has_value())
    throw std::invalid_argument("give exactly one of the initial height and the sphere count");
  if (!(spec.initial_porosity > 0 && spec.initial_porosity < 1))
    throw std::invalid_argument(fmt::format("initial porosity must be in (0, 1), got {}", spec.initial_porosity));

  if (correlation) return place_correlated(spec, sizes, *correlation, report);

  const double area = spec.size_x * spec.size_y;
  const double solid_share = 1.0 - spec.initial_porosity;
  RandomStream radii_rng(spec.seed, Stream::radii);
  Packing packing;
  packing.domain.size_x = spec.size_x;
  packing.domain.size_y = spec.size_y;

  // Radii first, from their own stream; then positions, so that both modes draw the same numbers.
  std::vector<double> radii;
  if (spec.count) {
    if (*spec.count == 0) throw std::invalid_argument("sphere count must be >= 1");
    radii.resize(*spec.count);
    double volume = 0;
    common::Progress progress("radii", radii.size());
    for (std::size_t i = 0; i < radii.size(); ++i) {
      radii[i] = sizes.draw(radii_rng);
      volume += sphere_volume(radii[i]);
      progress.update(i + 1);
    }
    progress.finish();
    packing.domain.height = volume / (area * solid_share);
  } else {
    const double height = *spec.height;
    if (!(height > 0)) throw std::invalid_argument(fmt::format("initial height must be > 0, got {}", height));
    const double max_solid = solid_share * area * height;
    double volume = 0;
    common::Progress progress("radii", 0);
    for (;;) {
      const double r = sizes.draw(radii_rng);
      if (volume + sphere_volume(r) > max_solid) break;  // the next sphere would break Eq. 3.3
      volume += sphere_volume(r);
      radii.push_back(r);
      progress.update(radii.size());
    }
    progress.finish();
    packing.domain.height = height;
  }

  RandomStream position_rng(spec.seed, Stream::positions);
  const double z_max = packing.domain.height;
  packing.spheres.resize(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) {
    // 0 <= x < X etc. (Sec. III.A); gsl_rng_uniform is in [0, 1).
    const double x = spec.size_x * position_rng.uniform();
    const double y = spec.size_y * position_rng.uniform();
    const double z = z_max * position_rng.uniform();
    packing.spheres[i] = Sphere{Vec3(x, y, z), radii[i]};
  }
  return packing;
}

double initial_porosity_eq_3_3(const Packing& packing) {
  double volume = 0;
  for (const auto& s : packing.spheres) volume += sphere_volume(s.radius);
  const auto& d = packing.domain;
  return 1.0 - volume / (d.size_x * d.size_y * d.height);
}

}  // namespace porepack::packer
