#include "packer/size_class_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

namespace porepack::packer {
namespace {

double largest(const std::vector<double>& radii) {
  double r = 0;
  for (double x : radii) r = std::max(r, x);
  return r;
}

// Class of radius x among `classes`, class k holding (r_max / 2^(k+1), r_max / 2^k].
int class_of_radius(double x, double r_max, int classes) {
  int k = 0;
  while (k + 1 < classes && x <= r_max / std::ldexp(1.0, k + 1)) ++k;
  return k;
}

constexpr double kColumnsPerCell = 1;

}  // namespace

int SizeClassGrid::classes_for(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii,
                               int wanted) {
  if (wanted < 0 || wanted > 8) throw std::invalid_argument(fmt::format("size classes must be 0 (by the radii) to 8, got {}", wanted));
  double r_min = r_max;
  for (double x : radii) r_min = std::min(r_min, x);
  if (!(r_min > 0)) return 1;
  // Measured (docs/performance.md): 20 000 spheres, rcp, two classes took 1.30x the time of one grid
  // at sigma = 0.2 (r_max / r_min = 2.8), 1.18x at 0.3 (4.7), 1.03x at 0.4 (7.9) and 0.82x at 0.5
  // (13); three took 0.91x at 0.5 and 0.43x at 0.8 (61), where two took 0.46x. So two classes from a
  // ratio of 8, three from 32. Those were cell grids; with columns, one, two and three classes were
  // measured again at sigma = 0.5 and four at 0.8 (docs/performance.md), and the rule stood.
  int k = wanted > 0 ? wanted : std::clamp(static_cast<int>(std::floor((std::log2(r_max / r_min) + 1) / 2)), 1, 3);
  // Counted as cells of the classes' edges (the measure the rule was made with), not columns.
  for (; k > 1; --k) {
    double cells = 0;
    for (int c = 0; c < k; ++c) {
      const auto n = CellGrid::cells_along(size_x, size_y, z_hi - z_lo, contact_cell_edge(r_max / std::ldexp(1.0, c)));
      cells += n[0] * n[1] * n[2];
    }
    if (cells <= 16.0 * static_cast<double>(radii.size())) break;
  }
  return k;
}

SizeClassGrid::SizeClassGrid(double size_x, double size_y, double z_lo, double z_hi, double r_max, const std::vector<double>& radii,
                             int classes)
    : size_x_(size_x), size_y_(size_y), z_lo_(z_lo), count_(radii.size()) {
  if (classes < 1 || classes > 8) throw std::invalid_argument(fmt::format("size classes must be 1 to 8, got {}", classes));
  if (radii.size() >= std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("too many spheres for a cell grid");
  if (!(r_max > 0) || largest(radii) > r_max)
    throw std::invalid_argument(fmt::format("size class grid needs 0 < radius <= r_max = {}, got a radius of {}", r_max, largest(radii)));
  if (!(size_x > 0 && size_y > 0 && z_hi >= z_lo))
    throw std::invalid_argument(fmt::format("size class grid needs X, Y > 0 and z_hi >= z_lo; got {}, {}, [{}, {}]", size_x, size_y, z_lo, z_hi));
  // The reference grid: the single grid of edge d_c whose order the ranks give.
  const double order_edge = contact_cell_edge(r_max);
  const auto reference = CellGrid::cells_along(size_x, size_y, z_hi - z_lo, order_edge);
  if (std::max({reference[0], reference[1], reference[2]}) >= (1 << 21))
    throw std::invalid_argument("size class grid: the reference grid needs fewer than 2^21 cells along each axis");
  ncx_ = static_cast<int>(reference[0]);
  ncy_ = static_cast<int>(reference[1]);
  ncz_ = static_cast<int>(reference[2]);
  ecx_ = size_x / ncx_;
  ecy_ = size_y / ncy_;
  ecz_ = order_edge;
  inv_ecx_ = 1 / ecx_;
  inv_ecy_ = 1 / ecy_;

  std::vector<int> nominal(radii.size());
  std::vector<double> largest_in(static_cast<std::size_t>(classes), 0.0);
  std::vector<std::size_t> count(static_cast<std::size_t>(classes), 0);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    nominal[i] = class_of_radius(radii[i], r_max, classes);
    auto& m = largest_in[static_cast<std::size_t>(nominal[i])];
    m = std::max(m, radii[i]);
    ++count[static_cast<std::size_t>(nominal[i])];
  }
  // Class 0 is searched as far as r_max and always there; the others only if they have spheres, each
  // searched as far as its own largest radius. Columns are as wide as a class's upper bound r_max / 2^k,
  // not its largest radius: a last class of a few tiny spheres would otherwise ask for columns without end.
  largest_in[0] = r_max;
  std::vector<int> compact(static_cast<std::size_t>(classes), -1);
  for (int k = 0; k < classes; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (k > 0 && count[ku] == 0) continue;
    compact[ku] = static_cast<int>(classes_.size());
    const auto n = CellGrid::cells_along(size_x, size_y, 0, contact_cell_edge(r_max / std::ldexp(1.0, k)) / kColumnsPerCell);
    if (n[0] * n[1] > 1e9) throw std::invalid_argument(fmt::format("size class grid: {:.3g} columns are too many", n[0] * n[1]));
    Class c;
    c.r_max = largest_in[ku];
    c.nx = static_cast<int>(n[0]);
    c.ny = static_cast<int>(n[1]);
    c.ex = size_x / c.nx;
    c.ey = size_y / c.ny;
    c.inv_ex = 1 / c.ex;
    c.inv_ey = 1 / c.ey;
    c.columns.resize(static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny));
    classes_.push_back(std::move(c));
  }
  class_of_.resize(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i)
    class_of_[i] = static_cast<std::uint8_t>(compact[static_cast<std::size_t>(nominal[i])]);
}

std::uint64_t SizeClassGrid::reference_cell(const Vec3& centre) const {
  // The cell a CellGrid of edge d_c gives this centre (centres outside [z_lo, z_hi] in the end cells).
  const auto cx = static_cast<std::uint64_t>(periodic_cell(centre.x(), size_x_, ecx_, ncx_));
  const auto cy = static_cast<std::uint64_t>(periodic_cell(centre.y(), size_y_, ecy_, ncy_));
  const auto cz = static_cast<std::uint64_t>(bounded_cell(centre.z(), z_lo_, ecz_, ncz_));
  return cx | cy << 21 | cz << 42;
}

void SizeClassGrid::too_wide(const Frame& f) {
  throw std::length_error(fmt::format("size class grid: a query {} by {} cells wide is not supported", f.nx, f.ny));
}

void SizeClassGrid::insert(std::uint32_t id, const Vec3& centre, double radius) {
  if (id >= count_) throw std::out_of_range(fmt::format("sphere id {} beyond the {} spheres of the grid", id, count_));
  // Ranks order the spheres of a reference cell by id, newest first, as the single grid's cells hold
  // them when ids come in increasing order: an id inserted twice, or out of order, would break that.
  if (static_cast<std::int64_t>(id) <= last_) throw std::logic_error(fmt::format("size class grid: id {} inserted after id {}", id, last_));
  // Shifts are computed from columns, so held centres must already be wrapped into the period.
  POREPACK_ASSERT(centre.x() >= 0 && centre.x() < size_x_ && centre.y() >= 0 && centre.y() < size_y_);
  last_ = id;
  auto& c = classes_[class_of_[id]];
  POREPACK_ASSERT(radius <= c.r_max);
  const long ix = periodic_cell(centre.x(), size_x_, c.ex, c.nx), iy = periodic_cell(centre.y(), size_y_, c.ey, c.ny);
  auto& col = c.columns[static_cast<std::size_t>(iy) * static_cast<std::size_t>(c.nx) + static_cast<std::size_t>(ix)];
  // Spheres settle about in the order they are inserted: the place is near the end.
  auto at = col.end();
  while (at != col.begin() && (at - 1)->z > centre.z()) --at;
  col.insert(at, Entry{centre.x(), centre.y(), centre.z(), radius, reference_cell(centre), id});
  ++version_;
}

double SizeClassGrid::highest_contact(double x, double y, double r) const {
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& c : classes_) {
    const double reach = r + c.r_max;
    // Raw column indices as in for_each_near; a range as wide as the period covers every column.
    const long i0 = floor_index((x - reach) / c.ex - 1e-9), i1 = floor_index((x + reach) / c.ex + 1e-9);
    const long j0 = floor_index((y - reach) / c.ey - 1e-9), j1 = floor_index((y + reach) / c.ey + 1e-9);
    const long ni = std::min<long>(i1 - i0 + 1, c.nx), nj = std::min<long>(j1 - j0 + 1, c.ny);
    double h = -std::numeric_limits<double>::infinity();
    const long wx0 = i0 - floor_div(i0, c.nx) * c.nx;
    long wy = j0 - floor_div(j0, c.ny) * c.ny;
    for (long j = 0; j < nj; ++j) {
      const auto* row = c.columns.data() + wy * c.nx;
      long wx = wx0;
      for (long i = 0; i < ni; ++i) {
        if (!row[wx].empty()) h = std::max(h, row[wx].back().z);
        if (++wx == c.nx) wx = 0;
      }
      if (++wy == c.ny) wy = 0;
    }
    top = std::max(top, h + reach * (1 + 1e-9));
  }
  return top;
}

}  // namespace porepack::packer
