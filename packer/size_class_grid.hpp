#pragma once
// The registered spheres of the rearrangement, found by position: columns of spheres sorted by
// height, one set of columns per class of radii.
//
// The cells of Sec. III.A (edge d_c >= D_m) serve the paper's overlap search. A descent asks other
// questions: the spheres within r + r_j of a point, an arc or a drop, near the top of the packing.
// Cells answer them by walking 27 of them, most above the packing or far from the query in z; sorted
// columns answer with exactly the z range asked for. For a wide distribution a query about a small
// sphere must reach r + r_max, and the columns it walks would hold dozens of small spheres beyond
// its reach (at sigma = 0.5, with a single grid of cells, a query scanned 117 spheres to keep 4), so
// each class of radii has columns as wide as its upper bound's diameter and is searched only as far
// as r + its own largest radius.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "packer/cell_grid.hpp"
#include "packer/packing.hpp"

namespace porepack::packer {

/// Spheres by class of radius, each class in columns (x, y cells as wide as the class's upper bound,
/// 2 r_max / 2^k, each sorted by centre height), queried together. Every query reports its
/// candidates with a rank that orders them as the cells of a single grid of edge d_c = 2 r_max
/// (1 + 1e-6) would (CellGrid::for_each_in_box: cell by cell, by z, then y, then x, and the newest
/// insertion first in each cell), so that an algorithm whose result depends on the order of its
/// neighbours gives the same result however the spheres are stored. Ids index the caller's spheres;
/// each is inserted at most once, in increasing order. Storage: 48 bytes a sphere (and the slack of
/// its column's vector) and 1 byte for its class, 24 bytes a column.
class SizeClassGrid {
 public:
  /// Domain [0,X) x [0,Y) x [z_lo, z_hi] (m) for the spheres of `radii` (m; the id is the index;
  /// none may later grow beyond its radius here), all at most r_max (m). `classes`: number of
  /// classes, class k holding the radii in (r_max / 2^(k+1), r_max / 2^k] and the last every
  /// smaller one; class 0 is always there, the others only if they have spheres. Centres may lie
  /// outside [z_lo, z_hi]: the reference cells clamp them into the end cells, as CellGrid does.
  SizeClassGrid(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii, int classes);

  /// The number of classes to build for these radii: `wanted` (1 to 8), or for 0 the number worth
  /// having, 1 below r_max / r_min = 8, 2 below 32, else 3 (measured); in either case fewer if
  /// the cells of classes of that edge would outnumber the spheres 16 to 1.
  static int classes_for(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii,
                         int wanted = 0);

  /// Adds sphere `id` at `centre` (which must be wrapped into the period) with `radius` (m), at most its radius
  /// given to the constructor (a sphere shrunk on lock-up is smaller); ids must come in increasing order.
  void insert(std::uint32_t id, const Vec3& centre, double radius);

  /// Calls f(id, centre, radius, rank) for held sphere images, `centre` being the image's (m): every
  /// one whose centre lies within r + r_j of the box [lo, hi] (r_j its radius), and others beyond
  /// (those in the columns of each class that meet the box grown by r + that class's largest
  /// radius, within that height): test the distance. Sorting by ascending rank gives the single
  /// grid's order; the calls themselves come in no particular order.
  template <class F>
  void for_each_near(const Vec3& lo, const Vec3& hi, double r, F&& f) const;

  /// An upper bound (m) on the centre height at which a sphere of radius r falling at (x, y) can
  /// first touch a held sphere (its centre height plus the radii sum, with a hair of room for
  /// rounding); -infinity if none can.
  double highest_contact(double x, double y, double r) const;

  std::size_t classes() const { return classes_.size(); }
  double class_max_radius(std::size_t k) const { return classes_[k].r_max; }  ///< largest radius of the k-th class built (m)
  std::uint64_t version() const { return version_; }  ///< counts insertions
  double period_x() const { return size_x_; }
  double period_y() const { return size_y_; }

 private:
  struct Entry {
    double x, y, z, radius;  // the centre as inserted (m) and the radius (m)
    std::uint64_t cell;      // the reference grid's cell: x | y << 21 | z << 42
    std::uint32_t id;
  };
  struct Class {
    double r_max;  // largest radius of the class (m): how far beyond a box it is searched
    int nx, ny;     // columns along x and y
    double ex, ey;  // their widths (m)
    double inv_ex, inv_ey;  // 1 / ex, 1 / ey: a query's range of columns needs no division (its slack covers the rounding)
    std::vector<std::vector<Entry>> columns;  // each sorted by z
  };
  // Where the ranks of one query start: reference cells about its widest box.
  struct Frame {
    long x0, y0, nx, ny;
  };
  static constexpr std::uint64_t kField = (1u << 21) - 1;
  std::uint64_t reference_cell(const Vec3& centre) const;
  // Two cells of room each side: a query reaches a hair beyond its box, images sit at rounding
  // distance from their cell faces, and the inverse edges round.
  Frame frame(const Vec3& lo, const Vec3& hi) const {
    Frame f;
    f.x0 = floor_index(lo.x() * inv_ecx_) - 2;
    f.y0 = floor_index(lo.y() * inv_ecy_) - 2;
    f.nx = floor_index(hi.x() * inv_ecx_) + 3 - f.x0;
    f.ny = floor_index(hi.y() * inv_ecy_) + 3 - f.y0;
    if (!(static_cast<double>(f.nx) * static_cast<double>(f.ny) * ncz_ < 4294967296.0)) too_wide(f);
    return f;
  }
  [[noreturn]] static void too_wide(const Frame& f);

  double size_x_, size_y_, z_lo_;
  int ncx_, ncy_, ncz_;     // cells of the reference grid (edge d_c)
  double ecx_, ecy_, ecz_;  // and their edges (m)
  double inv_ecx_, inv_ecy_;
  std::vector<Class> classes_;
  std::vector<std::uint8_t> class_of_;  // class of each id
  std::size_t count_;                   // ids 0..count_-1
  std::int64_t last_ = -1;              // last id inserted
  std::uint64_t version_ = 0;
};

template <class F>
void SizeClassGrid::for_each_near(const Vec3& lo, const Vec3& hi, double r, F&& f) const {
  // The frame of the widest search (class 0) holds every other class's.
  const Vec3 m0 = Vec3::Constant(r + classes_[0].r_max);
  const Frame fr = frame(lo - m0, hi + m0);
  for (const auto& c : classes_) {
    const double m = r + c.r_max;
    // Raw (unwrapped) column indices: raw column k is stored column k mod n, shifted by floor(k / n)
    // periods. A hair of slack covers rounding at the faces and in the heights.
    const double sx = 1e-9 * c.ex, sy = 1e-9 * c.ey, sz = 1e-9 * m;
    const long x0 = floor_index((lo.x() - m - sx) * c.inv_ex), x1 = floor_index((hi.x() + m + sx) * c.inv_ex);
    const long y0 = floor_index((lo.y() - m - sy) * c.inv_ey), y1 = floor_index((hi.y() + m + sy) * c.inv_ey);
    const double z_lo = lo.z() - m - sz, z_hi = hi.z() + m + sz;
    const long py0 = floor_div(y0, c.ny), px0 = floor_div(x0, c.nx);
    long wy = y0 - py0 * c.ny, py = py0;
    for (long ry = y0; ry <= y1; ++ry) {
      const double shift_y = size_y_ * static_cast<double>(py);
      const long off_y = py * ncy_ - fr.y0;
      const auto* row = c.columns.data() + wy * c.nx;
      long wx = x0 - px0 * c.nx, px = px0;
      for (long rx = x0; rx <= x1; ++rx) {
        const auto& col = row[wx];
        if (!col.empty()) {
          const Entry* b = col.data();
          const Entry* e = b + col.size();
          // Queries come near the top of the packing: most columns end below z_hi.
          if (e[-1].z > z_hi) e = std::upper_bound(b, e, z_hi, [](double z, const Entry& x) { return z < x.z; });
          const double shift_x = size_x_ * static_cast<double>(px);
          const long off_x = px * ncx_ - fr.x0;
          for (; e != b && e[-1].z >= z_lo; --e) {
            const Entry& q = e[-1];
            const long cell = (static_cast<long>(q.cell >> 42) * fr.ny + static_cast<long>((q.cell >> 21) & kField) + off_y) * fr.nx +
                              static_cast<long>(q.cell & kField) + off_x;
            f(q.id, Vec3(q.x + shift_x, q.y + shift_y, q.z), q.radius, static_cast<std::uint64_t>(cell) << 32 | static_cast<std::uint32_t>(~q.id));
          }
        }
        if (++wx == c.nx) wx = 0, ++px;
      }
      if (++wy == c.ny) wy = 0, ++py;
    }
  }
}

}  // namespace porepack::packer
