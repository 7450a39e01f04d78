#include "packer/cell_grid.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

namespace porepack::packer {

CellGrid::CellGrid(double size_x, double size_y, double z_lo, double z_hi, double min_edge, std::size_t capacity, double order_edge)
    : size_x_(size_x), size_y_(size_y), z_lo_(z_lo) {
  if (!(size_x > 0 && size_y > 0 && min_edge > 0 && z_hi >= z_lo && order_edge >= 0))
    throw std::invalid_argument(fmt::format("cell grid needs X, Y, min_edge > 0, order_edge >= 0 and z_hi >= z_lo; got {}, {}, {}, {}, [{}, {}]",
                                            size_x, size_y, min_edge, order_edge, z_lo, z_hi));
  if (capacity >= kNone) throw std::invalid_argument("cell grid holds fewer than 2^32 - 1 spheres");
  const auto walked = cells_along(size_x, size_y, z_hi - z_lo, min_edge);
  const double cells = walked[0] * walked[1] * walked[2];
  if (cells > 1e9) throw std::invalid_argument(fmt::format("cell grid of {:.3g} cells is too large", cells));
  nx_ = static_cast<int>(walked[0]);
  ny_ = static_cast<int>(walked[1]);
  nz_ = static_cast<int>(walked[2]);
  ex_ = size_x / nx_;
  ey_ = size_y / ny_;
  ez_ = min_edge;
  // Ranks need each id's reference cell, 8 bytes a sphere: kept only for a grid that was given one.
  ranked_ = order_edge > 0;
  if (ranked_) ref_cell_.assign(capacity, 0);
  else order_edge = min_edge;
  const auto reference = cells_along(size_x, size_y, z_hi - z_lo, order_edge);
  if (std::max({reference[0], reference[1], reference[2]}) >= (1 << 21))
    throw std::invalid_argument("cell grid: the reference grid needs fewer than 2^21 cells along each axis");
  ncx_ = static_cast<int>(reference[0]);
  ncy_ = static_cast<int>(reference[1]);
  ncz_ = static_cast<int>(reference[2]);
  ecx_ = size_x / ncx_;
  ecy_ = size_y / ncy_;
  ecz_ = order_edge;
  head_.assign(static_cast<std::size_t>(cells), kNone);
  next_.assign(capacity, kNone);
  prev_.assign(capacity, kNone);
  cell_of_.assign(capacity, kNone);
  column_top_.assign(static_cast<std::size_t>(nx_) * ny_, -std::numeric_limits<double>::infinity());
}

std::array<double, 3> CellGrid::cells_along(double size_x, double size_y, double height, double edge) {
  return {std::max(1.0, std::floor(size_x / edge)), std::max(1.0, std::floor(size_y / edge)), std::max(1.0, std::ceil(height / edge))};
}

CellGrid::RankFrame CellGrid::rank_frame(const Vec3& lo, const Vec3& hi) const {
  if (!ranked_) throw std::logic_error("cell grid: ranked queries need a grid made with an order_edge");
  // Two cells of room each side: a walk reaches a hair beyond its box, and images sit at rounding
  // distance from their cell faces.
  RankFrame f;
  f.x0 = floor_index(lo.x() / ecx_) - 2;
  f.y0 = floor_index(lo.y() / ecy_) - 2;
  f.nx = floor_index(hi.x() / ecx_) + 3 - f.x0;
  f.ny = floor_index(hi.y() / ecy_) + 3 - f.y0;
  if (!(static_cast<double>(f.nx) * static_cast<double>(f.ny) * ncz_ < 4294967296.0))
    throw std::length_error(fmt::format("cell grid: a ranked query {} by {} cells wide is not supported", f.nx, f.ny));
  return f;
}

CellGrid CellGrid::for_packing(const Packing& packing, double min_edge) {
  double r_max = 0, z_lo = std::numeric_limits<double>::max(), z_hi = std::numeric_limits<double>::lowest();
  for (const auto& s : packing.spheres) {
    r_max = std::max(r_max, s.radius);
    z_lo = std::min(z_lo, s.centre.z());
    z_hi = std::max(z_hi, s.centre.z());
  }
  if (packing.spheres.empty()) z_lo = z_hi = 0;
  const double edge = std::max(contact_cell_edge(r_max), min_edge);
  const double safe_edge = edge > 0 ? edge : 1.0;
  CellGrid grid(packing.domain.size_x, packing.domain.size_y, z_lo, z_hi, safe_edge, packing.spheres.size());
  for (std::size_t i = 0; i < packing.spheres.size(); ++i) grid.insert(static_cast<std::uint32_t>(i), packing.spheres[i].centre);
  return grid;
}

void CellGrid::insert(std::uint32_t id, const Vec3& centre) {
  if (id >= cell_of_.size()) throw std::out_of_range(fmt::format("sphere id {} beyond grid capacity {}", id, cell_of_.size()));
  // Shifts are computed from cells, so held centres must already be wrapped into the period.
  POREPACK_ASSERT(centre.x() >= 0 && centre.x() < size_x_ && centre.y() >= 0 && centre.y() < size_y_);
  if (cell_of_[id] != kNone) remove(id);
  const std::uint32_t c = cell_index(cell_x(centre.x()), cell_y(centre.y()), cell_z(centre.z()));
  next_[id] = head_[c];
  prev_[id] = kNone;
  if (head_[c] != kNone) prev_[head_[c]] = id;
  head_[c] = id;
  cell_of_[id] = c;
  if (ranked_) set_reference_cell(id, centre);
  raise_column(c, centre.z());
  ++version_;
}

void CellGrid::set_reference_cell(std::uint32_t id, const Vec3& centre) {
  // The reference grid's cell, as that grid computes it (not from the cell here, which may round differently).
  const auto cx = static_cast<std::uint64_t>(clamp_index(floor_index(wrap_periodic(centre.x(), size_x_) / ecx_), ncx_));
  const auto cy = static_cast<std::uint64_t>(clamp_index(floor_index(wrap_periodic(centre.y(), size_y_) / ecy_), ncy_));
  const double tz = (centre.z() - z_lo_) / ecz_;
  const auto cz = static_cast<std::uint64_t>(!(tz > 0) ? 0 : (tz >= ncz_ ? ncz_ - 1 : static_cast<int>(tz)));
  ref_cell_[id] = cx | cy << 21 | cz << 42;
}

double CellGrid::highest_centre(double x0, double x1, double y0, double y1) const {
  // Raw column indices as in for_each_in_box; a range as wide as the period covers every column.
  const long i0 = floor_index(x0 / ex_ - 1e-9), i1 = floor_index(x1 / ex_ + 1e-9);
  const long j0 = floor_index(y0 / ey_ - 1e-9), j1 = floor_index(y1 / ey_ + 1e-9);
  const long ni = std::min<long>(i1 - i0 + 1, nx_), nj = std::min<long>(j1 - j0 + 1, ny_);
  double top = -std::numeric_limits<double>::infinity();
  for (long j = 0; j < nj; ++j) {
    const long wy = (((j0 + j) % ny_) + ny_) % ny_;
    for (long i = 0; i < ni; ++i) top = std::max(top, column_top_[static_cast<std::size_t>(wy * nx_ + (((i0 + i) % nx_) + nx_) % nx_)]);
  }
  return top;
}

void CellGrid::remove(std::uint32_t id) {
  if (!contains(id)) return;
  const std::uint32_t c = cell_of_[id];
  if (prev_[id] != kNone) next_[prev_[id]] = next_[id]; else head_[c] = next_[id];
  if (next_[id] != kNone) prev_[next_[id]] = prev_[id];
  next_[id] = prev_[id] = cell_of_[id] = kNone;
  ++version_;
}

void CellGrid::move(std::uint32_t id, const Vec3& centre) {
  const std::uint32_t c = cell_index(cell_x(centre.x()), cell_y(centre.y()), cell_z(centre.z()));
  if (contains(id) && cell_of_[id] == c) {
    raise_column(c, centre.z());  // it may have moved up within its cell
    ++version_;  // the centre moved even if the cell did not: caches of positions are stale
    return;
  }
  insert(id, centre);
}

}  // namespace porepack::packer
