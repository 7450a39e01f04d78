#include "analysis/rdf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <gsl/gsl_randist.h>

#include "common/progress.hpp"
#include "packer/cell_grid.hpp"
#include "packer/random_stream.hpp"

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

Rdf radial_distribution(const packer::Packing& packing, Slab window, double unit, double max, double bin, double relative_error,
                        std::uint64_t seed) {
  if (!(unit > 0 && max > 0 && bin > 0)) throw std::invalid_argument("RDF needs unit, max and bin > 0");
  if (!(window.thickness() > 0)) throw std::invalid_argument("RDF window must have z_hi > z_lo");
  if (!(relative_error >= 0 && relative_error < 1)) throw std::invalid_argument("RDF relative error must be in [0, 1)");
  const auto& dom = packing.domain;
  Rdf out;
  out.unit = unit;
  out.bin = bin;
  out.max_used = std::min(max, 0.5 * std::min(dom.size_x, dom.size_y) / unit);
  const std::size_t nbins = static_cast<std::size_t>(std::floor(out.max_used / bin + 1e-9));
  if (nbins == 0) return out;
  const double s_max = static_cast<double>(nbins) * bin * unit;

  // The centres in the window form their own packing for the grid, sorted by cells of s_max / 3 so that the
  // spheres a query visits lie together in memory (in the packing's order 2 10^5 spheres took as long as packing them).
  packer::Packing inside;
  inside.domain = dom;
  {
    const double e = s_max / 3;
    const auto cells = [&](double extent) { return std::max(1.0, std::floor(extent / e)); };
    const double cx = cells(dom.size_x), cy = cells(dom.size_y);
    std::vector<std::pair<double, std::uint32_t>> keyed;
    for (std::uint32_t i = 0; i < packing.spheres.size(); ++i) {
      const auto& c = packing.spheres[i].centre;
      if (c.z() < window.z_lo || c.z() > window.z_hi) continue;
      const double ix = std::min(cx - 1, std::floor(packer::wrap_periodic(c.x(), dom.size_x) / dom.size_x * cx));
      const double iy = std::min(cy - 1, std::floor(packer::wrap_periodic(c.y(), dom.size_y) / dom.size_y * cy));
      const double iz = std::floor((c.z() - window.z_lo) / e);
      keyed.push_back({(iz * cy + iy) * cx + ix, i});
    }
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    inside.spheres.reserve(keyed.size());
    for (const auto& [key, i] : keyed) inside.spheres.push_back(packing.spheres[i]);
  }
  const std::size_t n = inside.spheres.size();
  out.centres = n;
  out.r.resize(nbins);
  out.g.assign(nbins, 0.0);
  out.pairs.assign(nbins, 0);
  for (std::size_t k = 0; k < nbins; ++k) out.r[k] = (static_cast<double>(k) + 0.5) * bin;
  if (n < 2) {
    out.reference_spheres = n;
    return out;
  }
  const double volume = dom.size_x * dom.size_y * window.thickness();
  const double density = static_cast<double>(n - 1) / volume;  // of the other centres

  // The references: all, or the subset whose bin at s = 1 expects 1 / e^2 pairs (a fifth more for the shells the
  // window's faces cut).
  std::vector<std::uint32_t> references(n);
  std::iota(references.begin(), references.end(), 0u);
  if (relative_error > 0) {
    const double ideal_pairs = density * 4 * std::numbers::pi * unit * unit * bin * unit;  // per reference, s = 1
    const double wanted = std::ceil(1.2 / (relative_error * relative_error * ideal_pairs));
    if (wanted < static_cast<double>(n)) {
      std::vector<std::uint32_t> chosen(static_cast<std::size_t>(wanted));
      packer::RandomStream rng(seed, packer::Stream::analysis);
      gsl_ran_choose(rng.get(), chosen.data(), chosen.size(), references.data(), n, sizeof(std::uint32_t));  // keeps the order
      references = std::move(chosen);
    }
  }
  out.reference_spheres = references.size();
  std::vector<double> below, above;
  below.reserve(references.size()), above.reserve(references.size());
  for (const auto i : references) {
    below.push_back(inside.spheres[i].centre.z() - window.z_lo);
    above.push_back(window.z_hi - inside.spheres[i].centre.z());
  }

  const auto grid = packer::CellGrid::for_packing(inside, s_max / 3);
  const double inv_width = 1.0 / (bin * unit), s_max2 = s_max * s_max;
  common::Progress progress("rdf", references.size());
  for (std::size_t q = 0; q < references.size(); ++q) {
    const std::uint32_t i = references[q];
    const packer::Vec3& p = inside.spheres[i].centre;
    grid.for_each_candidate(p, s_max, [&](std::uint32_t j, const packer::Vec3& shift) {
      if (j == i && shift.isZero(0.0)) return;
      const double d2 = (inside.spheres[j].centre + shift - p).squaredNorm();
      if (d2 >= s_max2) return;
      ++out.pairs[std::min(nbins - 1, static_cast<std::size_t>(std::sqrt(d2) * inv_width))];  // d < s_max, but d / w may round up
    });
    progress.update(q + 1);
  }
  progress.finish();

  const ShellVolumeSum vol_below(std::move(below)), vol_above(std::move(above));
  double previous = 0;
  for (std::size_t k = 0; k < nbins; ++k) {
    const double s = static_cast<double>(k + 1) * bin * unit;
    const double cumulative = vol_below(s) + vol_above(s);
    const double shell = cumulative - previous;
    previous = cumulative;
    out.g[k] = shell > 0 ? static_cast<double>(out.pairs[k]) / (density * shell) : 0.0;
    if (out.relative_error == 0 && s > unit && shell > 0) out.relative_error = 1 / std::sqrt(density * shell);
  }
  return out;
}

}  // namespace porepack::analysis
