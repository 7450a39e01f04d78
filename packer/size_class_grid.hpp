#pragma once
// The registered spheres of the rearrangement, found by position: one cell grid per class of radii.
//
// One grid with cells as wide as the largest diameter (Sec. III.A) serves equal spheres well. For a
// wide distribution it does not: a query about a small sphere must reach r + r_max, and the cells it
// walks hold dozens of small spheres beyond its reach (at sigma = 0.5 a descent scanned 120 spheres
// to keep 4). Each class here has cells as wide as its own largest diameter and is searched only
// as far as r + its own largest radius.
#include <cstdint>
#include <vector>

#include "packer/cell_grid.hpp"
#include "packer/packing.hpp"

namespace porepack::packer {

/// Spheres by class of radius, each class in its own CellGrid (cells as wide as the class's upper
/// bound, 2 r_max / 2^k), queried together. Every query
/// reports its candidates with a rank that orders them as a single grid of edge d_c = 2 r_max
/// (1 + 1e-6) would (cell by cell, the newest insertion first in each cell), so that an algorithm
/// whose result depends on the order of its neighbours gives the same result for any number of
/// classes. Ids index the caller's spheres; each is inserted at most once, in increasing order.
class SizeClassGrid {
 public:
  /// Domain [0,X) x [0,Y) x [z_lo, z_hi] (m) for the spheres of `radii` (m; the id is the index;
  /// none may later grow beyond its radius here), all at most r_max (m). `classes`: number of
  /// classes, class k holding the radii in (r_max / 2^(k+1), r_max / 2^k] and the last every
  /// smaller one; class 0 is always there, the others only if they have spheres.
  SizeClassGrid(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii, int classes);

  /// The number of classes to build for these radii: `wanted` (1 to 8), or for 0 the number worth
  /// having, 1 below r_max / r_min = 8, 2 below 32, else 3 (measured); in either case fewer if
  /// their cells would outnumber the spheres 16 to 1.
  static int classes_for(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii,
                         int wanted = 0);

  /// Adds sphere `id` at `centre` (wrapped into the period); ids must come in increasing order.
  void insert(std::uint32_t id, const Vec3& centre);

  /// Calls f(id, shift, rank) for held sphere images: every one whose centre lies within r + r_j of
  /// the box [lo, hi] (r_j its radius), and others beyond (the cells of each class that meet the box
  /// grown by r + that class's largest radius): test the distance. Sorting by ascending rank gives
  /// the single grid's order; when ranked() is false the calls already come in that order and every
  /// rank is 0.
  template <class F>
  void for_each_near(const Vec3& lo, const Vec3& hi, double r, F&& f) const;
  bool ranked() const { return grids_.size() > 1; }

  /// An upper bound (m) on the centre height at which a sphere of radius r falling at (x, y) can
  /// first touch a held sphere (its centre height plus the radii sum, with a hair of room for
  /// rounding); -infinity if none can.
  double highest_contact(double x, double y, double r) const;

  std::size_t classes() const { return grids_.size(); }
  double class_max_radius(std::size_t k) const { return r_max_[k]; }  ///< largest radius of the k-th class built (m)
  std::uint64_t version() const { return version_; }  ///< counts insertions
  double period_x() const { return size_x_; }
  double period_y() const { return size_y_; }

 private:
  double size_x_, size_y_;
  std::vector<CellGrid> grids_;            // one per class
  std::vector<double> r_max_;              // largest radius of each class (m)
  std::size_t count_;                      // ids 0..count_-1
  // With more than one class (else empty: the single grid's ids are the ids):
  std::vector<std::uint8_t> class_of_;     // class of each id
  std::vector<std::uint32_t> local_;       // id within its class's grid
  std::vector<std::vector<std::uint32_t>> global_;  // each class's ids, by local id
  std::int64_t last_ = -1;                 // last id inserted
  std::uint64_t version_ = 0;
};

template <class F>
void SizeClassGrid::for_each_near(const Vec3& lo, const Vec3& hi, double r, F&& f) const {
  if (!ranked()) {
    const Vec3 m = Vec3::Constant(r + r_max_[0]);
    // One class: its local ids are the ids.
    grids_[0].for_each_in_box(lo - m, hi + m, [&](std::uint32_t j, const Vec3& shift) { f(j, shift, std::uint64_t{0}); });
    return;
  }
  // The frame of the widest search (class 0) holds every other class's. Within a reference cell
  // the newest sphere, the highest id, comes first.
  const Vec3 m0 = Vec3::Constant(r + r_max_[0]);
  const auto frame = grids_[0].rank_frame(lo - m0, hi + m0);
  for (std::size_t k = 0; k < grids_.size(); ++k) {
    const Vec3 m = Vec3::Constant(r + r_max_[k]);
    const auto& ids = global_[k];
    grids_[k].for_each_in_box_ranked(lo - m, hi + m, frame, [&](std::uint32_t j, const Vec3& shift, std::uint64_t cell) {
      f(ids[j], shift, cell << 32 | static_cast<std::uint32_t>(~ids[j]));
    });
  }
}

}  // namespace porepack::packer
