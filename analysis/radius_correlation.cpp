#include "analysis/radius_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "packer/cell_grid.hpp"

namespace porepack::analysis {
namespace {

RadiusCorrelation::Fit exponential_fit(const std::vector<double>& lag, const std::vector<double>& rho,
                                       const std::vector<std::uint64_t>& pairs, double unit, double fit_max) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < lag.size(); ++k) {
    if (lag[k] < 1.0 || lag[k] * unit > fit_max || !std::isfinite(rho[k]) || rho[k] <= 0.02) continue;
    const double w = static_cast<double>(pairs[k]), x = lag[k] * unit, y = std::log(rho[k]);
    sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
  }
  const double det = sw * sxx - sx * sx;
  if (!(sw > 0) || !(det > 1e-300)) return {};
  const double slope = (sw * sxy - sx * sy) / det, intercept = (sy - slope * sx) / sw;
  if (!(slope < 0)) return {};
  return {std::exp(intercept), -1.0 / slope};
}

}  // namespace

double RadiusCorrelation::at(int axis, double h) const {
  const auto& rho = axis == 0 ? along_x : along_z;
  const double x = h / unit;
  for (std::size_t k = 0; k + 1 < lag.size(); ++k)
    if (lag[k] <= x && x <= lag[k + 1]) return rho[k] + (x - lag[k]) / (lag[k + 1] - lag[k]) * (rho[k + 1] - rho[k]);
  return std::numeric_limits<double>::quiet_NaN();
}

RadiusCorrelation radius_correlation(const packer::Packing& packing, Slab window, double d, double max_lag, double fit_x,
                                     double fit_z) {
  RadiusCorrelation out;
  out.unit = d;
  const double width = out.bin * d;
  const std::size_t nbins = static_cast<std::size_t>(std::max(0.0, std::floor(max_lag / width)));
  out.lag.resize(nbins);
  for (std::size_t k = 0; k < nbins; ++k) out.lag[k] = (static_cast<double>(k) + 0.5) * out.bin;
  std::vector<double> sum_x(nbins, 0), sum_z(nbins, 0);
  out.pairs_x.assign(nbins, 0);
  out.pairs_z.assign(nbins, 0);

  packer::Packing inside;
  inside.domain = packing.domain;
  double mu = 0;
  for (const auto& s : packing.spheres) {
    if (s.centre.z() < window.z_lo || s.centre.z() > window.z_hi) continue;
    inside.spheres.push_back(s);
    mu += std::log(s.radius);
  }
  const double n = static_cast<double>(inside.spheres.size());
  if (n < 2 || nbins == 0) return out;
  mu /= n;
  double var = 0;  // two passes: nearly equal radii would cancel in m2 / n - mu^2
  for (const auto& s : inside.spheres) var += (std::log(s.radius) - mu) * (std::log(s.radius) - mu);
  var /= n;
  const auto grid = packer::CellGrid::for_packing(inside);
  const double half = 0.5 * d;  // half a mean diameter off the axis at most
  const std::size_t stride = std::max<std::size_t>(1, inside.spheres.size() / 50000);
  for (std::uint32_t i = 0; i < inside.spheres.size(); i += static_cast<std::uint32_t>(stride)) {
    const auto& a = inside.spheres[i];
    const double la = std::log(a.radius);
    // Pairs with the neighbour on the +x side (each unordered pair once), then on the +z side.
    for (int axis : {0, 2}) {
      packer::Vec3 lo = a.centre - packer::Vec3::Constant(half), hi = a.centre + packer::Vec3::Constant(half);
      lo[axis] = a.centre[axis];
      hi[axis] = a.centre[axis] + max_lag;
      grid.for_each_in_box(lo, hi, [&](std::uint32_t j, const packer::Vec3& shift) {
        const packer::Vec3 sep = inside.spheres[j].centre + shift - a.centre;
        const int o1 = axis == 0 ? 1 : 0, o2 = axis == 0 ? 2 : 1;
        if (!(sep[axis] > 0) || std::abs(sep[o1]) > half || std::abs(sep[o2]) > half) return;
        const auto k = static_cast<std::size_t>(sep[axis] / width);
        if (k >= nbins) return;
        const double product = (la - mu) * (std::log(inside.spheres[j].radius) - mu);
        if (axis == 0) sum_x[k] += product, ++out.pairs_x[k];
        else sum_z[k] += product, ++out.pairs_z[k];
      });
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  out.along_x.resize(nbins);
  out.along_z.resize(nbins);
  for (std::size_t k = 0; k < nbins; ++k) {
    out.along_x[k] = out.pairs_x[k] && var > 0 ? sum_x[k] / static_cast<double>(out.pairs_x[k]) / var : nan;
    out.along_z[k] = out.pairs_z[k] && var > 0 ? sum_z[k] / static_cast<double>(out.pairs_z[k]) / var : nan;
  }
  out.fit_x = exponential_fit(out.lag, out.along_x, out.pairs_x, d, fit_x);
  out.fit_z = exponential_fit(out.lag, out.along_z, out.pairs_z, d, fit_z);
  return out;
}

}  // namespace porepack::analysis
