#include "meshing/sample_box.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace porepack::meshing {

std::vector<PlacedSphere> periodic_tile(const std::vector<packer::Sphere>& spheres, const Box& box) {
  const Vec3 size = box.size();
  if (!(size.minCoeff() > 0)) throw std::invalid_argument("periodic_tile: the box must have a positive size");
  std::vector<PlacedSphere> tile;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    const double z = s.centre.z();
    if (z < box.lo.z() || z >= box.hi.z()) continue;
    if (2 * s.radius > size.minCoeff() * (1 + 1e-9))
      throw std::invalid_argument(fmt::format("sphere {} (radius {} m) is wider than the sample box ({} x {} x {} m); "
                                              "make the box larger",
                                              i + 1, s.radius, size.x(), size.y(), size.z()));
    PlacedSphere p;
    p.centre = {box.lo.x() + packer::wrap_periodic(s.centre.x() - box.lo.x(), size.x()),
                box.lo.y() + packer::wrap_periodic(s.centre.y() - box.lo.y(), size.y()), z};
    p.radius = s.radius;
    p.source = static_cast<std::uint32_t>(i);
    tile.push_back(p);
  }
  return tile;
}

std::vector<PlacedSphere> images_meeting_box(const std::vector<PlacedSphere>& tile, const Box& box) {
  const Vec3 size = box.size();
  std::vector<PlacedSphere> out;
  out.reserve(tile.size() * 2);
  for (const auto& s : tile) {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          const Vec3 c = s.centre + Vec3(i * size.x(), j * size.y(), k * size.z());
          // Distance from the centre to the closed box; the image meets it if that is <= r.
          const Vec3 outside = (box.lo - c).cwiseMax(c - box.hi).cwiseMax(0.0);
          if (outside.squaredNorm() > s.radius * s.radius) continue;
          PlacedSphere p = s;
          p.centre = c;
          p.shift = {s.shift[0] + i, s.shift[1] + j, s.shift[2] + k};
          out.push_back(p);
        }
      }
    }
  }
  return out;
}

Vec3 minimum_image(const Vec3& a, const Vec3& b, const Box& box) {
  Vec3 d = b - a;
  const Vec3 size = box.size();
  for (int k = 0; k < 3; ++k) d[k] -= size[k] * std::round(d[k] / size[k]);
  return d;
}

}  // namespace porepack::meshing
