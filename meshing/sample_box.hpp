#pragma once
// The sample box cut from a packing, and the spheres that meet it with their periodic images.
#include <array>
#include <cstdint>
#include <vector>

#include "meshing/triangle_surface.hpp"
#include "packer/packing.hpp"

namespace porepack::meshing {

/// An axis-aligned box [lo, hi] (m). The flow case is periodic with the box's size along every axis.
struct Box {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 size() const { return hi - lo; }
  double volume() const { return size().prod(); }
};

/// A sphere as it goes into the surface: a packing sphere `source`, moved by `shift` periods.
struct PlacedSphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0;
  std::uint32_t source = 0;       ///< index in the packing
  std::array<int, 3> shift{0, 0, 0};  ///< periods added along x, y, z (0, 0, 0: the sphere itself)
};

/// The periodic tile of the box: the spheres whose centre lies in it (x and y wrapped into the
/// box's period, which must be the packing's lateral period; z in [lo.z, hi.z)), each once.
/// Along z the sample is made periodic with the box's height: the spheres cut by the top and bottom
/// faces are replaced by the images of those across the other face (docs/meshing.md says what this
/// costs). Throws std::invalid_argument if a sphere is wider than the box.
std::vector<PlacedSphere> periodic_tile(const std::vector<packer::Sphere>& spheres, const Box& box);

/// Every image (shifts -1..1 along each axis) of the tile's spheres that meets the closed box.
std::vector<PlacedSphere> images_meeting_box(const std::vector<PlacedSphere>& tile, const Box& box);

/// The vector from a to b, each component wrapped to the nearest periodic image (periods = box size).
Vec3 minimum_image(const Vec3& a, const Vec3& b, const Box& box);

}  // namespace porepack::meshing
