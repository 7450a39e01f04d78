#include "analysis/rdf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "common/progress.hpp"
#include "packer/cell_grid.hpp"

namespace porepack::analysis {
namespace {

// Integral over s' in [0, s] of 2 pi s' min(s', a) ds', summed over all a in a sorted list, using prefix
// sums of a and a^3: terms with a >= s give 2 pi s^3 / 3, those with a < s give
// 2 pi a^3 / 3 + pi a (s^2 - a^2) = pi a s^2 - pi a^3 / 3.
class ShellVolumeSum {
 public:
  explicit ShellVolumeSum(std::vector<double> a) : a_(std::move(a)) {
    std::sort(a_.begin(), a_.end());
    sum1_.assign(a_.size() + 1, 0.0);
    sum3_.assign(a_.size() + 1, 0.0);
    for (std::size_t k = 0; k < a_.size(); ++k) {
      sum1_[k + 1] = sum1_[k] + a_[k];
      sum3_[k + 1] = sum3_[k] + a_[k] * a_[k] * a_[k];
    }
  }
  double operator()(double s) const {
    const auto below = static_cast<std::size_t>(std::lower_bound(a_.begin(), a_.end(), s) - a_.begin());
    const double above = static_cast<double>(a_.size() - below);
    constexpr double pi = std::numbers::pi;
    return above * 2.0 * pi * s * s * s / 3.0 + pi * s * s * sum1_[below] - pi * sum3_[below] / 3.0;
  }

 private:
  std::vector<double> a_, sum1_, sum3_;
};

}  // namespace

Rdf radial_distribution(const packer::Packing& packing, Slab window, double unit, double max, double bin) {
  if (!(unit > 0 && max > 0 && bin > 0)) throw std::invalid_argument("RDF needs unit, max and bin > 0");
  if (!(window.thickness() > 0)) throw std::invalid_argument("RDF window must have z_hi > z_lo");
  const auto& dom = packing.domain;
  Rdf out;
  out.unit = unit;
  out.bin = bin;
  out.max_used = std::min(max, 0.5 * std::min(dom.size_x, dom.size_y) / unit);
  const std::size_t nbins = static_cast<std::size_t>(std::floor(out.max_used / bin + 1e-9));
  if (nbins == 0) return out;
  const double s_max = static_cast<double>(nbins) * bin * unit;

  // The centres in the window form their own packing for the grid.
  packer::Packing inside;
  inside.domain = dom;
  std::vector<double> below, above;
  for (const auto& s : packing.spheres) {
    const double z = s.centre.z();
    if (z < window.z_lo || z > window.z_hi) continue;
    inside.spheres.push_back(s);
    below.push_back(z - window.z_lo);
    above.push_back(window.z_hi - z);
  }
  const std::size_t n = inside.spheres.size();
  out.reference_spheres = n;
  out.r.resize(nbins);
  out.g.assign(nbins, 0.0);
  out.pairs.assign(nbins, 0);
  for (std::size_t k = 0; k < nbins; ++k) out.r[k] = (static_cast<double>(k) + 0.5) * bin;
  if (n < 2) return out;

  const auto grid = packer::CellGrid::for_packing(inside, s_max);
  const double inv_width = 1.0 / (bin * unit);
  common::Progress progress("rdf", n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const packer::Vec3& p = inside.spheres[i].centre;
    grid.for_each_candidate(p, s_max, [&](std::uint32_t j, const packer::Vec3& shift) {
      if (j == i && shift.isZero(0.0)) return;
      const double d = (inside.spheres[j].centre + shift - p).norm();
      if (d >= s_max) return;
      ++out.pairs[std::min(nbins - 1, static_cast<std::size_t>(d * inv_width))];  // d < s_max, but d / w may round up
    });
    progress.update(i + 1);
  }
  progress.finish();

  const double density = static_cast<double>(n - 1) / (dom.size_x * dom.size_y * window.thickness());
  const ShellVolumeSum vol_below(std::move(below)), vol_above(std::move(above));
  double previous = 0;
  for (std::size_t k = 0; k < nbins; ++k) {
    const double s = static_cast<double>(k + 1) * bin * unit;
    const double cumulative = vol_below(s) + vol_above(s);
    const double shell = cumulative - previous;
    previous = cumulative;
    out.g[k] = shell > 0 ? static_cast<double>(out.pairs[k]) / (density * shell) : 0.0;
  }
  return out;
}

}  // namespace porepack::analysis
