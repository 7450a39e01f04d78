#include "packer/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

namespace porepack::packer {

CellGrid::CellGrid(double size_x, double size_y, double z_lo, double z_hi, double min_edge, std::size_t capacity)
    : size_x_(size_x), size_y_(size_y), z_lo_(z_lo) {
  if (!(size_x > 0 && size_y > 0 && min_edge > 0 && z_hi >= z_lo))
    throw std::invalid_argument(fmt::format("cell grid needs X, Y, min_edge > 0 and z_hi >= z_lo; got {}, {}, {}, [{}, {}]",
                                            size_x, size_y, min_edge, z_lo, z_hi));
  if (capacity >= kNone) throw std::invalid_argument("cell grid holds fewer than 2^32 - 1 spheres");
  // A sparse packing (a lattice far below touching, a few spheres in a wide period) would get cells by the million
  // for each sphere: its cells grow until there are about 8 a sphere, which every query by range allows.
  double edge = min_edge;
  auto walked = cells_along(size_x, size_y, z_hi - z_lo, edge);
  const double sparse = std::max(1e6, 8.0 * static_cast<double>(capacity));
  if (walked[0] * walked[1] * walked[2] > sparse) {
    edge = std::max(min_edge, std::cbrt(size_x * size_y * std::max(z_hi - z_lo, min_edge) / sparse));
    walked = cells_along(size_x, size_y, z_hi - z_lo, edge);
  }
  const double cells = walked[0] * walked[1] * walked[2];
  if (cells > 1e9) throw std::invalid_argument(fmt::format("cell grid of {:.3g} cells is too large", cells));
  nx_ = static_cast<int>(walked[0]);
  ny_ = static_cast<int>(walked[1]);
  nz_ = static_cast<int>(walked[2]);
  ex_ = size_x / nx_;
  ey_ = size_y / ny_;
  ez_ = edge;
  head_.assign(static_cast<std::size_t>(cells), kNone);
  next_.assign(capacity, kNone);
  prev_.assign(capacity, kNone);
  cell_of_.assign(capacity, kNone);
}

std::array<double, 3> CellGrid::cells_along(double size_x, double size_y, double height, double edge) {
  return {std::max(1.0, std::floor(size_x / edge)), std::max(1.0, std::floor(size_y / edge)), std::max(1.0, std::ceil(height / edge))};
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
  ++version_;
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
    ++version_;  // the centre moved even if the cell did not: caches of positions are stale
    return;
  }
  insert(id, centre);
}

}  // namespace porepack::packer
