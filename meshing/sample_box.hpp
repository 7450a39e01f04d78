#pragma once
// The sample box cut from a packing, and the spheres that meet it with their periodic images.
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "meshing/triangle_surface.hpp"
#include "packer/packing.hpp"

namespace porepack::meshing {

/// An axis-aligned box [lo, hi] (m). The flow case is periodic with the box's size along x and y, and
/// along z too unless `z_periodic` is false: then its top and bottom are mirror planes ([mesh] z_faces).
struct Box {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  bool z_periodic = true;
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

/// The periodic tile of the box, each sphere once, x and y wrapped into the box's period (which must be
/// the packing's lateral period). With z_periodic: the spheres whose centre lies in it (z in
/// [lo.z, hi.z)); along z the sample is made periodic with the box's height: the spheres cut by the top
/// and bottom faces are replaced by the images of those across the other face (docs/meshing.md says
/// what this costs). Without: every sphere that meets the open slab lo.z < z < hi.z, as packed; the
/// faces cut them. A sphere wider than a periodic side of the box is a common::SettingError naming [mesh] box_z.
std::vector<PlacedSphere> periodic_tile(const std::vector<packer::Sphere>& spheres, const Box& box);

/// Whether height z (m) lies in the box's [lo.z, hi.z): the rule for which spheres a periodic z tiles.
inline bool in_box_height(double z, const Box& box) { return z >= box.lo.z() && z < box.hi.z(); }

/// Whether a tile sphere's centre lies in the box (z in [lo.z, hi.z)): the spheres that D, the box's
/// mean diameter, counts; with a periodic z every tile sphere.
inline bool centred_in(const PlacedSphere& s, const Box& box) { return in_box_height(s.centre.z(), box); }

/// Every image (shifts -1..1 along each periodic axis, periods the box's size) of the tile's spheres that meets
/// the closed box, or the box grown by `margin` (m, below the box's size) on every side.
std::vector<PlacedSphere> images_meeting_box(const std::vector<PlacedSphere>& tile, const Box& box, double margin = 0);

/// How far (absolute) the box's porosity as packed may lie from the packing's bulk porosity before the
/// box is called unrepresentative: the boxes measured lay +0.009 to +0.012 above the bulk (the quick
/// start's packing with two seeds, the log-normal tutorial's), and a box of 52 spheres up to 2 mm
/// across from a sigma = 1.0 packing +0.154 (docs/meshing.md, "A box too small for its spheres").
inline constexpr double kBoxPorosityWarning = 0.05;

/// Whether a box of porosity `box` (as packed) stands for a packing of bulk porosity `bulk` (negative:
/// none measured, as for a lattice, whose box is its period).
inline bool stands_for_packing(double box, double bulk) { return bulk < 0 || std::abs(box - bulk) <= kBoxPorosityWarning; }

/// The floors (lo.z, m) of `count` boxes of `height` (m) stacked in the slab [z_lo, z_hi] with equal gaps
/// below, between and above them: disjoint boxes, each as far from its neighbours and from the slab's
/// ends as the slab allows, so that they sample the medium as independently as one packing can. One
/// box is centred. Empty if they do not fit (count * height > z_hi - z_lo) or count < 1.
std::vector<double> stacked_floors(double z_lo, double z_hi, double height, int count);

/// The vector from a to b, each periodic component wrapped to the nearest image (periods = box size).
Vec3 minimum_image(const Vec3& a, const Vec3& b, const Box& box);

/// How clear of trouble the faces of a box are. Where a face grazes a sphere (cuts off a cap thinner
/// than a cell, or passes less than a cell above it) or passes through a contact, snappyHexMesh pulls
/// points of the cyclic face towards the sphere, off the face, and can leave inverted cells there
/// (docs/meshing.md, "Where the box is cut"). Along z the tiling adds gaps between spheres that were
/// not neighbours in the packing; a gap much thinner than a cell is as hard to mesh.
struct FaceClearance {
  std::array<double, 3> faces{0, 0, 0};  ///< per axis (m): the smallest distance from the face to a sphere's tangent plane or a contact point
  double tiling_gap = 0;  ///< (m) the smallest |gap| between two spheres that the z tiling made neighbours (+inf if none)
  /// The smallest of them all (m).
  double overall() const;
};

/// The clearance of `box`'s faces for the periodic tile of `spheres` in it. Contacts are pairs closer
/// than `near_gap` times their radii sum.
FaceClearance face_clearance(const std::vector<packer::Sphere>& spheres, const Box& box, double near_gap = 0.05);

/// The box of `size` from height `z0` (periodic along z or not, `z_periodic`) whose lateral faces are
/// clearest (the largest FaceClearance::faces along x and y): lo.x and lo.y over the lateral period
/// (whose size they must be) unless `xy` fixes them. The packing is periodic laterally, so every lateral origin samples it
/// equally; the choice uses no mesh size, so every resolution of a scene meshes the same box. The
/// height is the caller's: the clearest heights are loose seams (docs/meshing.md). No sphere centre in the box is a
/// common::SettingError naming [mesh] box_z.
std::pair<Box, FaceClearance> clearest_box(const std::vector<packer::Sphere>& spheres, const Vec3& size,
                                           std::optional<std::array<double, 2>> xy, double z0, bool z_periodic = true,
                                           double near_gap = 0.05);

}  // namespace porepack::meshing
