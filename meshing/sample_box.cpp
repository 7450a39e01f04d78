#include "meshing/sample_box.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

#include "packer/cell_grid.hpp"

namespace porepack::meshing {

std::vector<PlacedSphere> periodic_tile(const std::vector<packer::Sphere>& spheres, const Box& box) {
  const Vec3 size = box.size();
  if (!(size.minCoeff() > 0)) throw std::invalid_argument("periodic_tile: the box must have a positive size");
  // A sphere must not meet its own image across a periodic side.
  const double widest = box.z_periodic ? size.minCoeff() : std::min(size.x(), size.y());
  std::vector<PlacedSphere> tile;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& s = spheres[i];
    const double z = s.centre.z();
    if (box.z_periodic ? !in_box_height(z, box) : (z <= box.lo.z() - s.radius || z >= box.hi.z() + s.radius)) continue;
    if (2 * s.radius > widest * (1 + 1e-9))
      throw common::SettingError("mesh", "box_z", fmt::format("sphere {} (radius {} m) is wider than the sample box ({} x {} x {} m); "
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

std::vector<PlacedSphere> images_meeting_box(const std::vector<PlacedSphere>& tile, const Box& box, double margin) {
  const Vec3 size = box.size();
  const Vec3 lo = box.lo - Vec3::Constant(margin), hi = box.hi + Vec3::Constant(margin);
  std::vector<PlacedSphere> out;
  out.reserve(tile.size() * 2);
  const int kz = box.z_periodic ? 1 : 0;
  for (const auto& s : tile) {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -kz; k <= kz; ++k) {
          const Vec3 c = s.centre + Vec3(i * size.x(), j * size.y(), k * size.z());
          // Distance from the centre to the closed box; the image meets it if that is <= r.
          const Vec3 outside = (lo - c).cwiseMax(c - hi).cwiseMax(0.0);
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
  for (int k = 0; k < (box.z_periodic ? 3 : 2); ++k) d[k] -= size[k] * std::round(d[k] / size[k]);
  return d;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What a box's faces must keep clear of, for the tile of one box height: along each axis, the
// positions (relative to the box's lo, wrapped into the period where the axis is periodic) of the
// spheres' tangent planes and of the contact points; and the smallest |gap| between spheres that the
// z tiling made neighbours.
struct Obstacles {
  std::array<std::vector<double>, 3> at;
  double tiling_gap = kInf;
};

Obstacles obstacles(const std::vector<PlacedSphere>& tile, const Box& box, double near_gap) {
  const Vec3 size = box.size();
  Obstacles out;
  auto put = [&](int axis, double x) {
    out.at[axis].push_back(axis == 2 && !box.z_periodic ? x - box.lo.z() : packer::wrap_periodic(x - box.lo[axis], size[axis]));
  };
  double r_max = 0;
  for (const auto& s : tile) {
    r_max = std::max(r_max, s.radius);
    for (int a = 0; a < 3; ++a) put(a, s.centre[a] - s.radius), put(a, s.centre[a] + s.radius);
  }
  // Pairs from a cell grid over the tile: laterally periodic by the grid itself; along a periodic z the
  // tiling's neighbours are found by querying one box height up.
  const double reach = 2 * r_max * (1 + near_gap);
  const double pad = box.z_periodic ? 0 : r_max;  // centres beyond the faces
  packer::CellGrid grid(size.x(), size.y(), box.lo.z() - pad, box.hi.z() + pad, reach, tile.size());
  auto local = [&](const Vec3& c) {
    return Vec3(packer::wrap_periodic(c.x() - box.lo.x(), size.x()), packer::wrap_periodic(c.y() - box.lo.y(), size.y()), c.z());
  };
  for (std::uint32_t i = 0; i < tile.size(); ++i) grid.insert(i, local(tile[i].centre));
  for (std::uint32_t i = 0; i < tile.size(); ++i) {
    const Vec3 ci = local(tile[i].centre);
    for (int pass = 0; pass < (box.z_periodic ? 2 : 1); ++pass) {
      const double up = pass * size.z();
      grid.for_each_candidate(ci + Vec3(0, 0, up), reach, [&](std::uint32_t j, const Vec3& shift) {
        if (up == 0 && j <= i) return;  // each pair once; a pair across the z face is found from below only
        const Vec3 d = local(tile[j].centre) + shift - Vec3(0, 0, up) - ci;
        const double sum = tile[i].radius + tile[j].radius;
        const double gap = d.norm() - sum;
        if (up > 0) out.tiling_gap = std::min(out.tiling_gap, std::abs(gap));
        if (gap > near_gap * sum) return;
        const Vec3 point = tile[i].centre + d * (tile[i].radius / sum);
        for (int a = 0; a < 3; ++a) put(a, point[a]);
      });
    }
  }
  return out;
}

// Distance from the face at 0 (and at the period) to the nearest obstacle (positions from lo, wrapped or not).
double distance_to_face(const std::vector<double>& at, double period) {
  double d = kInf;
  for (const double x : at) d = std::min({d, std::abs(x), std::abs(period - x)});
  return d;
}

// The face position in [0, period) farthest from every obstacle, and that distance: the middle of
// the widest gap between neighbouring obstacles around the period.
std::pair<double, double> clearest_position(std::vector<double> at, double period) {
  if (at.empty()) return {0.0, kInf};
  std::sort(at.begin(), at.end());
  double best_gap = at.front() + period - at.back(), best_from = at.back();
  for (std::size_t k = 1; k < at.size(); ++k)
    if (at[k] - at[k - 1] > best_gap) best_gap = at[k] - at[k - 1], best_from = at[k - 1];
  return {packer::wrap_periodic(best_from + best_gap / 2, period), best_gap / 2};
}

}  // namespace

double FaceClearance::overall() const { return std::min({faces[0], faces[1], faces[2], tiling_gap}); }

FaceClearance face_clearance(const std::vector<packer::Sphere>& spheres, const Box& box, double near_gap) {
  const auto obs = obstacles(periodic_tile(spheres, box), box, near_gap);
  FaceClearance c;
  for (int a = 0; a < 3; ++a) c.faces[a] = distance_to_face(obs.at[a], box.size()[a]);
  c.tiling_gap = obs.tiling_gap;
  return c;
}

std::pair<Box, FaceClearance> clearest_box(const std::vector<packer::Sphere>& spheres, const Vec3& size,
                                           std::optional<std::array<double, 2>> xy, double z0, bool z_periodic, double near_gap) {
  if (!(size.minCoeff() > 0)) throw std::invalid_argument("clearest_box: the box must have a positive size");
  Box box;
  box.lo = {xy ? (*xy)[0] : 0.0, xy ? (*xy)[1] : 0.0, z0};
  box.hi = box.lo + size;
  box.z_periodic = z_periodic;
  const auto tile = periodic_tile(spheres, box);
  if (std::none_of(tile.begin(), tile.end(), [&](const PlacedSphere& s) { return centred_in(s, box); }))
    throw common::SettingError("mesh", "box_z", fmt::format("no sphere centre lies in the box of height {} m from z = {} m", size.z(), z0));
  // The obstacles are relative to lo, so the clearest lateral offsets are added to it.
  const auto obs = obstacles(tile, box, near_gap);
  FaceClearance c;
  c.tiling_gap = obs.tiling_gap;
  c.faces[2] = distance_to_face(obs.at[2], size.z());
  for (int axis = 0; axis < 2; ++axis) {
    if (xy) {
      c.faces[axis] = distance_to_face(obs.at[axis], size[axis]);
    } else {
      const auto [offset, clear] = clearest_position(obs.at[axis], size[axis]);
      box.lo[axis] = offset;
      c.faces[axis] = clear;
    }
  }
  box.hi = box.lo + size;
  return {box, c};
}

std::vector<double> stacked_floors(double z_lo, double z_hi, double height, int count) {
  if (count < 1 || !(height > 0) || !(count * height <= z_hi - z_lo)) return {};
  if (count == 1) return {0.5 * (z_lo + z_hi) - height / 2};  // as porepack centred its one box before samples
  const double gap = (z_hi - z_lo - count * height) / (count + 1);
  std::vector<double> floors;
  for (int i = 0; i < count; ++i) floors.push_back(z_lo + gap + i * (height + gap));
  return floors;
}

}  // namespace porepack::meshing
