#pragma once
// Contacts and overlaps between spheres, and the coordination number C_n of Sec. IV.
#include <cstdint>
#include <vector>

#include "analysis/porosity.hpp"
#include "packer/cell_grid.hpp"
#include "packer/packing.hpp"

namespace porepack::analysis {

/// Pairwise contacts of a whole packing, periodic images included.
///
/// Spheres i and j touch when their gap d_ij - (r_i + r_j) is at most tolerance * (r_i + r_j); an
/// overlap (negative gap) is a contact too. A pair that touches through several periodic images (a
/// period under two diameters) counts once per image, as the contacts are physically distinct.
struct Contacts {
  double tolerance = 0;                 ///< relative contact tolerance used
  std::vector<std::uint32_t> count;     ///< contacts of each sphere with other spheres
  std::vector<std::uint8_t> on_floor;   ///< 1 where z_i - r_i <= tolerance * r_i (not counted in `count`)
  std::uint64_t pairs = 0;              ///< contacting pairs (images counted separately)
  std::uint64_t overlapping_pairs = 0;  ///< pairs with gap < -tolerance * (r_i + r_j)
  double max_overlap_relative = 0;      ///< max over pairs of (r_i + r_j - d_ij) / (r_i + r_j), >= 0
  double max_floor_penetration_relative = 0;  ///< max over spheres of (r_i - z_i) / r_i, >= 0
};

/// Finds all contacts with a cell grid over the spheres (cells >= largest diameter). Coincident
/// centres count as an overlap of 1 (100%).
Contacts find_contacts(const packer::Packing& packing, double tolerance);

/// Coordination numbers of the spheres whose centres lie in `window` (contacts with spheres outside it
/// count): the bulk sample, away from the floor and the loose top. Rattlers (0 contacts) included.
struct RadiusClass {
  double r_lo = 0, r_hi = 0;            ///< class bounds (m), r_lo <= r < r_hi (the last class includes r_hi)
  std::uint64_t spheres = 0;
  double mean = 0;                      ///< mean C_n in the class
  std::vector<std::uint64_t> histogram; ///< histogram[c]: spheres of the class with c contacts
};
struct Coordination {
  std::uint64_t spheres = 0;             ///< spheres in the window
  double mean = 0;                       ///< mean C_n over them
  std::vector<std::uint64_t> histogram;  ///< histogram[c]: spheres with c contacts
  std::vector<RadiusClass> by_radius;    ///< the same, split by radius class (the paper's Fig. 7)
};

/// `class_edges`: increasing radii (m) bounding the classes; spheres outside them are not classed.
Coordination coordination(const packer::Packing& packing, const Contacts& contacts, Slab window,
                          const std::vector<double>& class_edges);

/// Default class edges: r_o (0.2 + 0.4 k), k = 0, 1, ..., as many as cover [r_min, r_max] of the
/// packing; for r_o = 0.25 these are the paper's Fig. 7 classes 0.05-0.15, 0.15-0.25, 0.25-0.35, ...
std::vector<double> default_radius_class_edges(double median_radius, double r_min, double r_max);

}  // namespace porepack::analysis
