#pragma once
// Cell lists of Sec. III.A: the domain is cut into cells of edge d_c >= D_m + delta, so that every
// sphere that can overlap a given one lies in the 27 cells around it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::packer {

/// A uniform grid of cells, periodic in x and y, bounded (clamped) in z, holding sphere ids.
///
/// Cells along x number n_x = max(1, floor(X / min_edge)), so each cell edge is X / n_x, at least
/// min_edge unless X itself is smaller (likewise y; z uses min_edge over [z_lo, z_hi]); queries are
/// boxes, so a short edge costs time, not correctness. A query visits the cells that meet a box about
/// the query point and reports each periodic image of a candidate once, with the shift that brings it
/// next to the query point. That stays right for periods of only
/// one or two cells, where the same cell is visited with different shifts. Centres outside
/// [z_lo, z_hi] go to the end cells; clamping never separates two points closer than an edge.
/// Ids are dense indices 0..capacity-1; storage is 12 bytes a sphere and 4 bytes a cell.
/// d_c = D_m + delta with delta = 1e-6 D_m (m): the cell edge of Sec. III.A for spheres of radius at
/// most r_max (m), strictly larger than any contact distance.
inline double contact_cell_edge(double r_max) { return 2 * r_max * (1 + 1e-6); }

/// floor(t) as an integer, for |t| < 2^63: the same value as std::floor, which is a library call on
/// baseline x86-64 and cost a tenth of a query.
inline long floor_index(double t) {
  const auto i = static_cast<long>(t);
  return i - static_cast<long>(t < static_cast<double>(i));
}
/// floor(k / n) for n > 0; a query lies mostly within one period, where no division is needed.
inline long floor_div(long k, long n) {
  if (k >= 0 && k < n) return 0;
  return k >= 0 ? k / n : -((-k + n - 1) / n);
}
inline int clamp_index(long i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : static_cast<int>(i)); }
/// The cell of x along a periodic axis of period X (m) cut into n cells of edge X / n (m). Every grid
/// takes its cells from here and from bounded_cell, so that SizeClassGrid's reference cells are
/// CellGrid's, cell for cell.
inline int periodic_cell(double x, double period, double edge, int n) { return clamp_index(floor_index(wrap_periodic(x, period) / edge), n); }
/// The cell of z along the bounded axis from z_lo (m), n cells of edge (m); heights beyond either end
/// go to the end cells (NaN to the first).
inline int bounded_cell(double z, double z_lo, double edge, int n) {
  const double t = (z - z_lo) / edge;
  if (!(t > 0)) return 0;
  return t >= n ? n - 1 : static_cast<int>(t);
}

class CellGrid {
 public:
  /// Grid over [0,X) x [0,Y) x [z_lo, z_hi] with cell edges >= min_edge (m).
  CellGrid(double size_x, double size_y, double z_lo, double z_hi, double min_edge, std::size_t capacity);

  /// Builds a grid holding every sphere of `packing` (id = index), with min_edge = largest diameter
  /// + delta, or `min_edge` if larger (for queries wider than a contact, such as the RDF).
  static CellGrid for_packing(const Packing& packing, double min_edge = 0);

  /// Cells along x, y and z of a grid with cell edges >= edge (m) over [0,X) x [0,Y) and a height
  /// (m): max(1, floor(X / edge)), likewise y, and max(1, ceil(height / edge)). As doubles, so that a
  /// count too large for the grid can be told before it is made.
  static std::array<double, 3> cells_along(double size_x, double size_y, double height, double edge);

  /// Adds (or re-adds) an id; its centre must lie in [0,X) x [0,Y) (wrap_periodic it first).
  void insert(std::uint32_t id, const Vec3& centre);
  void remove(std::uint32_t id);
  /// Moves a held id to the cell of its new centre.
  void move(std::uint32_t id, const Vec3& centre);
  bool contains(std::uint32_t id) const { return id < cell_of_.size() && cell_of_[id] != kNone; }

  /// Calls f(id, shift) for every held sphere id and every periodic image of it whose cell meets the
  /// cube of half-width `cutoff` (m) about p. The image's centre is centre[id] + shift, shift being a
  /// multiple of X along x and of Y along y. Candidates may be farther than the cutoff: test the
  /// distance. Every image within the cutoff is reported exactly once.
  template <class F>
  void for_each_candidate(const Vec3& p, double cutoff, F&& f) const;

  /// Calls f(id, shift) for every held sphere image whose cell meets the box [lo, hi] (m). The box
  /// may extend beyond [0, X) x [0, Y) or be wider than a period: each image is reported once.
  template <class F>
  void for_each_in_box(const Vec3& lo, const Vec3& hi, F&& f) const;

  /// Counts insertions, removals and moves: a cache of the grid's contents is stale when it changed.
  std::uint64_t version() const { return version_; }
  double period_x() const { return size_x_; }  ///< X (m)
  double period_y() const { return size_y_; }  ///< Y (m)
  int cells_x() const { return nx_; }
  int cells_y() const { return ny_; }
  int cells_z() const { return nz_; }
  double edge_x() const { return ex_; }
  double edge_y() const { return ey_; }
  double edge_z() const { return ez_; }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  int cell_x(double x) const { return periodic_cell(x, size_x_, ex_, nx_); }
  int cell_y(double y) const { return periodic_cell(y, size_y_, ey_, ny_); }
  int cell_z(double z) const { return bounded_cell(z, z_lo_, ez_, nz_); }
  std::uint32_t cell_index(int ix, int iy, int iz) const {
    return static_cast<std::uint32_t>((static_cast<long>(iz) * ny_ + iy) * nx_ + ix);
  }

  // Walks the cells meeting [lo, hi]; g(first id of the cell, shift).
  template <class G>
  void walk(const Vec3& lo, const Vec3& hi, G&& g) const;

  double size_x_, size_y_, z_lo_;
  int nx_, ny_, nz_;
  double ex_, ey_, ez_;
  std::vector<std::uint32_t> head_;     // first id in each cell
  std::vector<std::uint32_t> next_;     // next id in the same cell
  std::vector<std::uint32_t> prev_;     // previous id in the same cell (kNone for the head)
  std::vector<std::uint32_t> cell_of_;  // cell of each id (kNone if not held)
  std::uint64_t version_ = 0;
};

template <class F>
void CellGrid::for_each_candidate(const Vec3& p, double cutoff, F&& f) const {
  for_each_in_box(p - Vec3::Constant(cutoff), p + Vec3::Constant(cutoff), std::forward<F>(f));
}

template <class G>
void CellGrid::walk(const Vec3& lo, const Vec3& hi, G&& g) const {
  // Raw (unwrapped) cell indices along x and y: cell k covers [k e, (k+1) e); a raw index maps to the
  // stored cell k mod n with the image shift floor(k / n) * period. A hair of slack covers rounding
  // at cell faces.
  const double slack_x = 1e-9 * ex_, slack_y = 1e-9 * ey_;
  const long x0 = floor_index((lo.x() - slack_x) / ex_), x1 = floor_index((hi.x() + slack_x) / ex_);
  const long y0 = floor_index((lo.y() - slack_y) / ey_), y1 = floor_index((hi.y() + slack_y) / ey_);
  const int z0 = cell_z(lo.z() - 1e-9 * ez_), z1 = cell_z(hi.z() + 1e-9 * ez_);
  // The wrapped index and the period count advance with the raw index, so the loops divide once per
  // query, not per cell (integer division was a third of the rearrangement's time).
  const long py0 = floor_div(y0, ny_), px0 = floor_div(x0, nx_);
  for (int iz = z0; iz <= z1; ++iz) {
    long wy = y0 - py0 * ny_, py = py0;
    for (long ry = y0; ry <= y1; ++ry) {
      const double shift_y = size_y_ * static_cast<double>(py);
      const std::uint32_t row = cell_index(0, static_cast<int>(wy), iz);
      long wx = x0 - px0 * nx_, px = px0;
      for (long rx = x0; rx <= x1; ++rx) {
        const std::uint32_t first = head_[row + static_cast<std::uint32_t>(wx)];
        if (first != kNone) g(first, Vec3(size_x_ * static_cast<double>(px), shift_y, 0.0));
        if (++wx == nx_) wx = 0, ++px;
      }
      if (++wy == ny_) wy = 0, ++py;
    }
  }
}

template <class F>
void CellGrid::for_each_in_box(const Vec3& lo, const Vec3& hi, F&& f) const {
  walk(lo, hi, [&](std::uint32_t first, const Vec3& shift) {
    for (std::uint32_t id = first; id != kNone; id = next_[id]) f(id, shift);
  });
}

}  // namespace porepack::packer
