#pragma once
// The state every stage passes on: spheres in a box periodic in x and y, resting on the floor z = 0.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace porepack::packer {

using Vec3 = Eigen::Vector3d;

/// The simulation domain of Sec. III.A: lateral period X by Y (m), periodic in x and y; the floor is
/// the plane z = 0. `height` is the initial depth Z (m) of Eq. 3.3; it shrinks as the packing settles.
struct Domain {
  double size_x = 0;  ///< X (m), lateral period along x
  double size_y = 0;  ///< Y (m), lateral period along y
  double height = 0;  ///< Z (m), initial depth
};

/// One sphere: centre S_i = (x_i, y_i, z_i) (m) and radius r_i (m).
struct Sphere {
  Vec3 centre;
  double radius = 0;
};

/// A set of spheres in a domain.
struct Packing {
  Domain domain;
  std::vector<Sphere> spheres;
};

/// `x` wrapped into [0, period). Robust at the boundary: a value that rounds to `period` maps to 0,
/// so a sphere placed exactly on a periodic corner has one well-defined cell.
inline double wrap_periodic(double x, double period) {
  double w = std::fmod(x, period);
  if (w < 0) w += period;
  if (w >= period) w = 0;  // -tiny + period rounds up to period
  return w;
}

/// The indices of `spheres` ordered by centre height, ties by index: the rearrangement's order
/// (Fig. 1), and an order in which neighbours in space are near in memory, which keeps pair searches
/// over 10^6 spheres in cache.
inline std::vector<std::uint32_t> height_order(const std::vector<Sphere>& spheres) {
  // The heights beside the indices, so that a comparison does not read a sphere: 10^6 spheres do not
  // fit in the cache.
  std::vector<std::pair<double, std::uint32_t>> keyed(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) keyed[i] = {spheres[i].centre.z(), static_cast<std::uint32_t>(i)};
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::uint32_t> order(spheres.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

/// `packing` with its spheres in `order` (see height_order).
inline Packing reordered(const Packing& packing, const std::vector<std::uint32_t>& order) {
  Packing out{packing.domain, {}};
  out.spheres.reserve(order.size());
  for (const auto i : order) out.spheres.push_back(packing.spheres[i]);
  return out;
}

}  // namespace porepack::packer
