#pragma once
// How correlated the radii of a packing are against separation (Sec. IV.C): the correlation of ln r
// between sphere pairs whose separation lies along x, or along z.
#include <cstdint>
#include <vector>

#include "analysis/porosity.hpp"
#include "packer/packing.hpp"

namespace porepack::analysis {

/// rho(h) = mean over pairs at lag h of (ln r_i - mu)(ln r_j - mu), over sigma^2, with mu and sigma^2
/// the mean and variance of ln r over the spheres in the window. A pair is "along x" when its separation's
/// y and z parts are both within half a mean diameter of zero (likewise along z); both centres lie in
/// the window; periodic images count. At most 50 000 spheres, every k-th in the window, serve as the
/// first of a pair, which bounds the cost for very large packings.
struct RadiusCorrelation {
  double unit = 0;                      ///< length unit of `lag` (m): the mean diameter
  double bin = 0.5;                     ///< bin width, in units of `unit`
  std::vector<double> lag;              ///< bin centres, in units of `unit`
  std::vector<double> along_x, along_z; ///< rho in each bin (NaN where no pair)
  std::vector<std::uint64_t> pairs_x, pairs_z;
  /// rho ~ amplitude exp(-h / length) fitted over lags from one mean diameter to the axis's fit range, where rho > 0.02
  /// (least squares on ln rho, weighted by pairs). Shorter lags are left out: there the packing itself
  /// (only small spheres fit that close) decides rho, not the field. Zero where no fit was possible.
  struct Fit {
    double amplitude = 0, length = 0;  ///< length in metres
  } fit_x, fit_z;
  /// rho at a lag h (m) along x (axis 0) or z (axis 2), interpolated between bin centres; NaN outside.
  double at(int axis, double h) const;
};

/// Lags up to `max_lag` (m) in bins of half a mean diameter; the fits reach `fit_x` and `fit_z` (m).
RadiusCorrelation radius_correlation(const packer::Packing& packing, Slab window, double mean_diameter, double max_lag,
                                     double fit_x, double fit_z);

}  // namespace porepack::analysis
