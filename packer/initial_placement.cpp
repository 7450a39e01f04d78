#include "packer/initial_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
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

// Radii from their own stream, as Eq. 3.3 allows them: N of them with the depth that follows, or as many as
// fill the given depth. Returns the depth.
double draw_radii(const PlacementSpec& spec, const SizeDistribution& sizes, std::vector<double>& radii) {
  const double area = spec.size_x * spec.size_y;
  const double solid_share = 1.0 - spec.initial_porosity;
  RandomStream radii_rng(spec.seed, Stream::radii);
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
    return volume / (area * solid_share);
  }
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
  return height;
}

GaussianField simulate_for(const PlacementSpec& spec, const Correlation& corr, double depth, CorrelationReport* report) {
  FieldSpec fs = corr.field;
  fs.size_x = spec.size_x;
  fs.size_y = spec.size_y;
  fs.size_z = depth * (corr.placement == CorrelatedPlacement::even_solid ? corr.vertical_scale : 1.0);
  common::Stopwatch clock;
  GaussianField field = simulate_gaussian_field(fs);
  if (report) {
    report->nodes_x = field.nx, report->nodes_y = field.ny, report->nodes_z = field.nz;
    report->embedded_nz = field.embedded_nz, report->embeddings_tried = field.embeddings_tried;
    report->min_eigenvalue = field.min_eigenvalue;
    report->seconds = clock.seconds();
  }
  return field;
}

// Sec. III.A as the paper writes it: centres uniform, each radius F^-1(Phi(Y)) at the node nearest it.
Packing place_paper(const PlacementSpec& spec, const SizeDistribution& sizes, const Correlation& corr, CorrelationReport* report) {
  const double area = spec.size_x * spec.size_y;
  const double solid_share = 1.0 - spec.initial_porosity;
  const double mean_volume = 4.0 / 3.0 * std::numbers::pi * sizes.moment(3);
  // With a given N the depth follows from the radii, and the radii from the field over that depth: the field is
  // simulated over the depth E[r^3] gives, and the centres' z stretched afterwards.
  const double depth = spec.count ? static_cast<double>(*spec.count) * mean_volume / (area * solid_share) : *spec.height;
  const GaussianField field = simulate_for(spec, corr, depth, report);
  RandomStream position_rng(spec.seed, Stream::positions);
  auto draw_sphere = [&] {
    const double x = spec.size_x * position_rng.uniform();
    const double y = spec.size_y * position_rng.uniform();
    const double z = depth * position_rng.uniform();
    const Vec3 c(x, y, z);
    return Sphere{c, sizes.radius_at(gsl_cdf_ugaussian_P(field.nearest(c)))};
  };
  Packing packing;
  packing.domain = {spec.size_x, spec.size_y, depth};
  double volume = 0;
  if (spec.count) {
    if (*spec.count == 0) throw std::invalid_argument("sphere count must be >= 1");
    packing.spheres.resize(*spec.count);
    for (auto& s : packing.spheres) {
      s = draw_sphere();
      volume += sphere_volume(s.radius);
    }
    // Eq. 3.3 with equality for the radii drawn: stretch the depth (and the centres with it).
    const double height = volume / (area * solid_share);
    const double stretch = height / depth;
    for (auto& s : packing.spheres) s.centre.z() *= stretch;
    packing.domain.height = height;
    if (report) report->z_stretch = stretch;
  } else {
    const double max_solid = solid_share * area * depth;
    for (;;) {
      const Sphere sphere = draw_sphere();
      if (volume + sphere_volume(sphere.radius) > max_solid) break;
      volume += sphere_volume(sphere.radius);
      packing.spheres.push_back(sphere);
    }
  }
  return packing;
}

// even_solid: the uncorrelated placement's radii (the same draws, so the same histogram), centres placed with
// a density proportional to 1 / r^3 of the solid's radius G^-1(Phi(Y)) at their node (each node's cell, the
// points nearer it than any other, chosen with a chance proportional to its volume over r^3, the centre
// uniform inside it), and the radii handed out by the rank of Y at the centres: the smallest radius to the
// lowest Y.
Packing place_even_solid(const PlacementSpec& spec, const SizeDistribution& sizes, const Correlation& corr,
                         CorrelationReport* report) {
  std::vector<double> radii;
  const double depth = draw_radii(spec, sizes, radii);
  const GaussianField field = simulate_for(spec, corr, depth, report);
  const double scale = corr.vertical_scale;
  const SizeDistribution solid_sizes = sizes.volume_weighted();
  std::vector<double> cumulative_weight(field.values.size());
  double total = 0;
  for (int k = 0; k < field.nz; ++k) {
    const double cell_height = (k == 0 || k == field.nz - 1) ? 0.5 * field.dz : field.dz;
    for (int j = 0; j < field.ny; ++j)
      for (int i = 0; i < field.nx; ++i) {
        const std::size_t n = (static_cast<std::size_t>(k) * field.ny + j) * field.nx + i;
        const double r = solid_sizes.radius_at(gsl_cdf_ugaussian_P(field.values[n])) / solid_sizes.median_radius();
        total += cell_height / (r * r * r);
        cumulative_weight[n] = total;
      }
  }
  RandomStream position_rng(spec.seed, Stream::positions);
  Packing packing;
  packing.domain = {spec.size_x, spec.size_y, depth};
  packing.spheres.resize(radii.size());
  std::vector<double> value(radii.size());
  const auto nodes = static_cast<std::ptrdiff_t>(cumulative_weight.size());
  for (std::size_t s = 0; s < radii.size(); ++s) {
    const double u = total * position_rng.uniform();
    const auto n = static_cast<std::size_t>(
        std::min(std::upper_bound(cumulative_weight.begin(), cumulative_weight.end(), u) - cumulative_weight.begin(), nodes - 1));
    const auto nx = static_cast<std::size_t>(field.nx), ny = static_cast<std::size_t>(field.ny);
    const int i = static_cast<int>(n % nx), j = static_cast<int>(n / nx % ny), k = static_cast<int>(n / (nx * ny));
    // The cell in the field's z (s times the placement's), mapped back.
    const double z_lo = k == 0 ? 0.0 : (k - 0.5) * field.dz, z_hi = k == field.nz - 1 ? depth * scale : (k + 0.5) * field.dz;
    const double x = wrap_periodic((i - 0.5 + position_rng.uniform()) * field.dx, spec.size_x);
    const double y = wrap_periodic((j - 0.5 + position_rng.uniform()) * field.dy, spec.size_y);
    const double z = std::min((z_lo + (z_hi - z_lo) * position_rng.uniform()) / scale, std::nextafter(depth, 0.0));
    packing.spheres[s].centre = Vec3(x, y, z);
    value[s] = field.values[n];
  }
  std::vector<std::size_t> by_value(radii.size());
  std::iota(by_value.begin(), by_value.end(), std::size_t{0});
  std::stable_sort(by_value.begin(), by_value.end(), [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
  std::sort(radii.begin(), radii.end());
  for (std::size_t k = 0; k < radii.size(); ++k) packing.spheres[by_value[k]].radius = radii[k];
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
  if (correlation && !(correlation->vertical_scale > 0 && correlation->vertical_scale <= 1))
    throw std::invalid_argument(fmt::format("vertical scale must be in (0, 1], got {}", correlation->vertical_scale));

  if (correlation)
    return correlation->placement == CorrelatedPlacement::paper ? place_paper(spec, sizes, *correlation, report)
                                                                : place_even_solid(spec, sizes, *correlation, report);

  std::vector<double> radii;
  Packing packing;
  packing.domain.size_x = spec.size_x;
  packing.domain.size_y = spec.size_y;
  packing.domain.height = draw_radii(spec, sizes, radii);  // radii first, then positions: both modes draw the same numbers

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
