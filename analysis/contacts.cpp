#include "analysis/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/progress.hpp"

namespace porepack::analysis {

Contacts find_contacts(const packer::Packing& packing, double tolerance) {
  // Over the spheres in height order, for locality: in packing order, 10^6 spheres at sigma = 0.5 took
  // 9 s, most of it waiting for memory.
  const auto order = packer::height_order(packing.spheres);
  const auto sorted = packer::reordered(packing, order);
  const auto grid = packer::CellGrid::for_packing(sorted);
  const auto& sp = sorted.spheres;
  Contacts c;
  c.tolerance = tolerance;
  c.count.assign(sp.size(), 0);
  c.on_floor.assign(sp.size(), 0);
  double r_max = 0;
  for (const auto& s : sp) r_max = std::max(r_max, s.radius);
  common::Progress progress("contacts", sp.size());
  for (std::uint32_t i = 0; i < sp.size(); ++i) {
    const auto& a = sp[i];
    if (a.centre.z() - a.radius <= tolerance * a.radius) c.on_floor[order[i]] = 1;
    c.max_floor_penetration_relative = std::max(c.max_floor_penetration_relative, (a.radius - a.centre.z()) / a.radius);
    // A partner j is within (r_i + r_j)(1 + tolerance) <= (r_i + r_max)(1 + tolerance).
    grid.for_each_candidate(a.centre, (a.radius + r_max) * (1.0 + tolerance), [&](std::uint32_t j, const packer::Vec3& shift) {
      // Each unordered pair once: j > i, or j == i for a sphere touching its own periodic image.
      if (j < i || (j == i && shift.isZero(0.0))) return;
      if (j == i && (shift.x() < 0 || (shift.x() == 0 && shift.y() < 0))) return;  // one of +-shift
      const auto& b = sp[j];
      const double sum = a.radius + b.radius;
      const double d = (b.centre + shift - a.centre).norm();
      if (d - sum > tolerance * sum) return;
      ++c.pairs;
      ++c.count[order[i]];
      ++c.count[order[j]];
      const double overlap = (sum - d) / sum;
      c.max_overlap_relative = std::max(c.max_overlap_relative, overlap);
      if (overlap > tolerance) ++c.overlapping_pairs;
    });
    progress.update(i + 1);
  }
  progress.finish();
  return c;
}

std::vector<double> default_radius_class_edges(double median_radius, double r_min, double r_max) {
  if (!(median_radius > 0) || !(r_max >= r_min)) throw std::invalid_argument("radius classes need r_o > 0 and r_max >= r_min");
  const double w = 0.4 * median_radius;
  const double offset = 0.2 * median_radius;
  long k = static_cast<long>(std::floor((r_min - offset) / w));
  std::vector<double> edges{offset + w * static_cast<double>(k)};
  while (edges.back() <= r_max) edges.push_back(offset + w * static_cast<double>(++k));
  if (edges.front() <= 0) edges.front() = 0;
  return edges;
}

Coordination coordination(const packer::Packing& packing, const Contacts& contacts, Slab window,
                          const std::vector<double>& edges) {
  const auto& sp = packing.spheres;
  Coordination out;
  std::uint32_t c_max = 0;
  for (std::size_t i = 0; i < sp.size(); ++i) c_max = std::max(c_max, contacts.count[i]);
  out.histogram.assign(c_max + 1, 0);
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    out.by_radius.push_back(RadiusClass{edges[k], edges[k + 1], 0, 0.0, std::vector<std::uint64_t>(c_max + 1, 0)});
  }
  double total = 0;
  for (std::size_t i = 0; i < sp.size(); ++i) {
    const double z = sp[i].centre.z();
    if (z < window.z_lo || z > window.z_hi) continue;
    const std::uint32_t n = contacts.count[i];
    ++out.spheres;
    ++out.histogram[n];
    total += n;
    const double r = sp[i].radius;
    if (edges.size() < 2 || r < edges.front() || r > edges.back()) continue;
    auto k = static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), r) - edges.begin());
    k = std::min(k, edges.size() - 1) - 1;  // r == last edge goes to the last class
    auto& rc = out.by_radius[k];
    ++rc.spheres;
    ++rc.histogram[n];
    rc.mean += n;
  }
  out.mean = out.spheres ? total / static_cast<double>(out.spheres) : 0.0;
  for (auto& rc : out.by_radius) rc.mean = rc.spheres ? rc.mean / static_cast<double>(rc.spheres) : 0.0;
  return out;
}

}  // namespace porepack::analysis
