#include "packer/initial_placement.hpp"

#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "common/progress.hpp"
#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {
double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
}  // namespace

Packing place_initial(const PlacementSpec& spec, const SizeDistribution& sizes) {
  if (!(spec.size_x > 0 && spec.size_y > 0))
    throw std::invalid_argument(fmt::format("domain size must be > 0, got [{}, {}]", spec.size_x, spec.size_y));
  if (spec.height.has_value() == spec.count.has_value())
    throw std::invalid_argument("give exactly one of the initial height and the sphere count");
  if (!(spec.initial_porosity > 0 && spec.initial_porosity < 1))
    throw std::invalid_argument(fmt::format("initial porosity must be in (0, 1), got {}", spec.initial_porosity));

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
