#include "packer/size_class_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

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
  // ratio of 8, three from 32.
  int k = wanted > 0 ? wanted : std::clamp(static_cast<int>(std::floor((std::log2(r_max / r_min) + 1) / 2)), 1, 3);
  // The grids are built with these edges (the constructor), so this is their cell count.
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
    : size_x_(size_x), size_y_(size_y), count_(radii.size()) {
  if (classes < 1 || classes > 8) throw std::invalid_argument(fmt::format("size classes must be 1 to 8, got {}", classes));
  if (radii.size() >= std::numeric_limits<std::uint32_t>::max()) throw std::invalid_argument("too many spheres for a cell grid");
  if (!(r_max > 0) || largest(radii) > r_max)
    throw std::invalid_argument(fmt::format("size class grid needs 0 < radius <= r_max = {}, got a radius of {}", r_max, largest(radii)));
  std::vector<int> nominal(radii.size());
  std::vector<double> largest_in(static_cast<std::size_t>(classes), 0.0);
  std::vector<std::size_t> count(static_cast<std::size_t>(classes), 0);
  for (std::size_t i = 0; i < radii.size(); ++i) {
    nominal[i] = class_of_radius(radii[i], r_max, classes);
    auto& m = largest_in[static_cast<std::size_t>(nominal[i])];
    m = std::max(m, radii[i]);
    ++count[static_cast<std::size_t>(nominal[i])];
  }
  // Class 0 is the single grid itself (same edge, searched as far as r_max), and always there; the
  // others only if they have spheres, each searched as far as its own largest radius. Cells are as
  // wide as a class's upper bound r_max / 2^k, not its largest radius: a last class of a few tiny
  // spheres would otherwise ask for cells without end (classes_for counts these).
  largest_in[0] = r_max;
  const double order_edge = contact_cell_edge(r_max);
  if (std::count_if(count.begin() + 1, count.end(), [](std::size_t n) { return n > 0; }) == 0) {
    // The single grid: ids are its own, and it needs no ranks.
    grids_.emplace_back(size_x, size_y, z_lo, z_hi, order_edge, radii.size());
    r_max_.push_back(r_max);
    return;
  }
  std::vector<int> compact(static_cast<std::size_t>(classes), -1);
  for (int k = 0; k < classes; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (k > 0 && count[ku] == 0) continue;
    compact[ku] = static_cast<int>(grids_.size());
    r_max_.push_back(largest_in[ku]);
    grids_.emplace_back(size_x, size_y, z_lo, z_hi, contact_cell_edge(r_max / std::ldexp(1.0, k)), count[ku], order_edge);
    global_.emplace_back();
    global_.back().reserve(count[ku]);
  }
  class_of_.resize(radii.size());
  local_.resize(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const auto k = static_cast<std::size_t>(compact[static_cast<std::size_t>(nominal[i])]);
    class_of_[i] = static_cast<std::uint8_t>(k);
    local_[i] = static_cast<std::uint32_t>(global_[k].size());
    global_[k].push_back(static_cast<std::uint32_t>(i));
  }
}

void SizeClassGrid::insert(std::uint32_t id, const Vec3& centre) {
  if (id >= count_) throw std::out_of_range(fmt::format("sphere id {} beyond the {} spheres of the grid", id, count_));
  // Order within a reference cell is by id: an id inserted twice, or out of order, would break it.
  if (static_cast<std::int64_t>(id) <= last_) throw std::logic_error(fmt::format("size class grid: id {} inserted after id {}", id, last_));
  last_ = id;
  if (grids_.size() == 1) grids_[0].insert(id, centre);
  else grids_[class_of_[id]].insert(local_[id], centre);
  ++version_;
}

double SizeClassGrid::highest_contact(double x, double y, double r) const {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < grids_.size(); ++k) {
    const double reach = r + r_max_[k];
    top = std::max(top, grids_[k].highest_centre(x - reach, x + reach, y - reach, y + reach) + reach * (1 + 1e-9));
  }
  return top;
}

}  // namespace porepack::packer
