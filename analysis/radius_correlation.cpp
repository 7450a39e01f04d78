#include "analysis/radius_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "packer/cell_grid.hpp"
#include "packer/correlated_field.hpp"

namespace porepack::analysis {
namespace {

// Lags below this many mean diameters are left out of the fits: the first two shells of neighbours, where which
// spheres fit beside which (a large one beside a large one does not) sets rho, negative at 1.25 D in the packings
// of docs/validation.md ("Keeping the correlation"), rather than the field.
constexpr double kFitFrom = 2.5;

RadiusCorrelation::Fit exponential_fit(const std::vector<double>& lag, const std::vector<double>& rho,
                                       const std::vector<std::uint64_t>& pairs, double unit, double fit_max) {
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < lag.size(); ++k) {
    if (lag[k] < kFitFrom || lag[k] * unit > fit_max || !std::isfinite(rho[k]) || rho[k] <= 0.02) continue;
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
  const auto& rho = along[static_cast<std::size_t>(axis)];
  const double x = h / unit;
  for (std::size_t k = 0; k + 1 < lag.size(); ++k)
    if (lag[k] <= x && x <= lag[k + 1]) return rho[k] + (x - lag[k]) / (lag[k + 1] - lag[k]) * (rho[k + 1] - rho[k]);
  return std::numeric_limits<double>::quiet_NaN();
}

RadiusCorrelation radius_correlation(const packer::Packing& packing, Slab window, double d, double max_lag,
                                     std::array<double, 3> fit_range) {
  RadiusCorrelation out;
  out.unit = d;
  const double width = out.bin * d;
  const std::size_t nbins = static_cast<std::size_t>(std::max(0.0, std::floor(max_lag / width)));
  out.lag.resize(nbins);
  for (std::size_t k = 0; k < nbins; ++k) out.lag[k] = (static_cast<double>(k) + 0.5) * out.bin;
  // Per axis and bin: sums of a + b, a^2 + b^2 and a b over the pairs (a, b) of ln r, shifted by the window's
  // mean so that the sums do not cancel.
  struct Sums {
    double w = 0, s1 = 0, s2 = 0, cross = 0;
  };
  std::array<std::vector<Sums>, 3> sums;
  for (std::size_t a = 0; a < 3; ++a) {
    sums[a].assign(nbins, {});
    out.pairs[a].assign(nbins, 0);
  }

  packer::Packing inside;
  inside.domain = packing.domain;
  for (const auto& s : packing.spheres)
    if (s.centre.z() >= window.z_lo && s.centre.z() <= window.z_hi) inside.spheres.push_back(s);
  if (inside.spheres.size() < 2 || nbins == 0) return out;
  // Each sphere weighs its volume, relative to the largest's so that products stay far from underflow.
  std::vector<double> value(inside.spheres.size()), weight(inside.spheres.size());
  double r_max = 0, mu = 0;
  for (const auto& s : inside.spheres) r_max = std::max(r_max, s.radius);
  for (std::size_t i = 0; i < value.size(); ++i) {
    const double q = inside.spheres[i].radius / r_max;
    weight[i] = q * q * q;
    mu += value[i] = std::log(inside.spheres[i].radius);
  }
  mu /= static_cast<double>(value.size());
  for (double& v : value) v -= mu;
  const auto grid = packer::CellGrid::for_packing(inside);
  const double half = 0.5 * d;  // half a mean diameter off the axis at most
  const std::size_t stride = std::max<std::size_t>(1, inside.spheres.size() / 50000);
  for (std::uint32_t i = 0; i < inside.spheres.size(); i += static_cast<std::uint32_t>(stride)) {
    const auto& a = inside.spheres[i];
    // Pairs with the neighbour on the + side of each axis (each unordered pair once).
    for (int axis = 0; axis < 3; ++axis) {
      packer::Vec3 lo = a.centre - packer::Vec3::Constant(half), hi = a.centre + packer::Vec3::Constant(half);
      lo[axis] = a.centre[axis];
      hi[axis] = a.centre[axis] + max_lag;
      const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
      const auto ax = static_cast<std::size_t>(axis);
      grid.for_each_in_box(lo, hi, [&](std::uint32_t j, const packer::Vec3& shift) {
        const packer::Vec3 sep = inside.spheres[j].centre + shift - a.centre;
        if (!(sep[axis] > 0) || std::abs(sep[o1]) > half || std::abs(sep[o2]) > half) return;
        const auto k = static_cast<std::size_t>(sep[axis] / width);
        if (k >= nbins) return;
        auto& b = sums[ax][k];
        const double w = weight[i] * weight[j];
        b.w += w;
        b.s1 += w * (value[i] + value[j]);
        b.s2 += w * (value[i] * value[i] + value[j] * value[j]);
        b.cross += w * value[i] * value[j];
        ++out.pairs[ax][k];
      });
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t a = 0; a < 3; ++a) {
    out.along[a].resize(nbins);
    for (std::size_t k = 0; k < nbins; ++k) {
      const auto& b = sums[a][k];
      const double m = b.s1 / (2 * b.w), var = b.s2 / (2 * b.w) - m * m, cov = b.cross / b.w - m * m;
      out.along[a][k] = out.pairs[a][k] > 1 && b.w > 0 && var > 1e-12 ? cov / var : nan;
    }
    out.fit[a] = exponential_fit(out.lag, out.along[a], out.pairs[a], d, fit_range[a]);
  }
  return out;
}

FieldReference field_reference(const RadiusCorrelation& measured, std::array<double, 3> l, double size_x, double size_y,
                               double window_thickness, std::array<double, 3> fit_range) {
  FieldReference ref;
  packer::FieldSpec field;  // the field of packer/correlated_field.hpp, for its periodised covariance
  field.size_x = size_x, field.size_y = size_y, field.length_x = l[0], field.length_y = l[1], field.length_z = l[2];
  const double zero_lag = packer::periodised_zero_lag(field);
  auto covariance = [&](int axis, double h) {
    return packer::periodised_covariance(field, axis == 0 ? h : 0, axis == 1 ? h : 0, axis == 2 ? h : 0);
  };
  const double H = window_thickness, a = H / l[2];
  if (!(H > 0)) return ref;
  ref.mean_covariance =
      4 * std::numbers::pi * l[0] * l[1] * l[2] * l[2] * (2 * a - 3 + (a + 3) * std::exp(-a)) / (size_x * size_y * H * H) / zero_lag;
  const double cbar = std::min(ref.mean_covariance, 0.999);
  for (int axis = 0; axis < 3; ++axis) {
    const auto ax = static_cast<std::size_t>(axis);
    ref.along[ax].resize(measured.lag.size());
    for (std::size_t k = 0; k < measured.lag.size(); ++k)
      ref.along[ax][k] = (covariance(axis, measured.lag[k] * measured.unit) - cbar) / (1 - cbar);
    ref.fit[ax] = exponential_fit(measured.lag, ref.along[ax], measured.pairs[ax], measured.unit, fit_range[ax]);
    ref.rho_at_l[ax] = (covariance(axis, l[ax]) - cbar) / (1 - cbar);
    ref.retained[ax] = measured.at(axis, l[ax]) / ref.rho_at_l[ax];
  }
  return ref;
}

}  // namespace porepack::analysis
