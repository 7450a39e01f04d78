#pragma once
// How correlated the radii of a packing are against separation (Sec. IV.C): the correlation of ln r
// between the spheres of pairs whose separation lies along x, y or z.
#include <array>
#include <cstdint>
#include <vector>

#include "analysis/porosity.hpp"
#include "packer/packing.hpp"

namespace porepack::analysis {

/// rho(h): the correlation of ln r between two points of the solid a lag h apart, estimated on the sphere pairs at
/// that lag, each pair weighted by the product of its spheres' volumes, with the weighted mean and variance of those
/// pairs' own spheres (the symmetric Pearson estimator), not the window's. Counted by number, pairs would
/// over-sample the patches of small spheres, which hold more spheres per volume of solid, and the estimate would
/// rest on those few patches. A pair is "along x" when its separation's y and z parts are both within half a mean
/// diameter of zero (likewise along y and z); both centres lie in the window; periodic images count. At most
/// 50 000 spheres, every k-th in the window, serve as the first of a pair, which bounds the cost for very large
/// packings.
struct RadiusCorrelation {
  double unit = 0;                      ///< length unit of `lag` (m): the mean diameter
  double bin = 0.5;                     ///< bin width, in units of `unit`
  std::vector<double> lag;              ///< bin centres, in units of `unit`
  std::array<std::vector<double>, 3> along;          ///< rho in each bin along x, y, z (NaN where no pair)
  std::array<std::vector<std::uint64_t>, 3> pairs;   ///< pairs in each bin
  /// rho ~ amplitude exp(-h / length) fitted over lags from 2.5 mean diameters to the axis's fit range, where rho > 0.02
  /// (least squares on ln rho, weighted by pairs). Shorter lags are left out: there the packing itself
  /// (which spheres fit beside which) decides rho, not the field. Zero where no fit was possible.
  struct Fit {
    double amplitude = 0, length = 0;  ///< length in metres
  };
  std::array<Fit, 3> fit;
  /// rho at a lag h (m) along axis 0 (x), 1 (y) or 2 (z), interpolated between bin centres; NaN outside.
  double at(int axis, double h) const;
};

/// What the estimator gives, in expectation, on the field itself, for comparison with what it measured: the
/// deviations are taken from the pairs' own mean, which is itself correlated with them, so in a window of few
/// correlation lengths even the field would measure (C(h) - C_bar) / (1 - C_bar), C_bar the field's covariance
/// averaged over all pairs of points of the window, rather than C(h).
struct FieldReference {
  double mean_covariance = 0;                ///< C_bar
  std::array<std::vector<double>, 3> along;  ///< (C(h) - C_bar) / (1 - C_bar) at the measured bins' lags
  std::array<RadiusCorrelation::Fit, 3> fit; ///< fitted as the measured curve is (same lags, same weights)
  std::array<double, 3> rho_at_l{};          ///< at one correlation length along each axis
  std::array<double, 3> retained{};          ///< the measured rho at one length over rho_at_l (NaN where not measured)
};

/// The reference for `measured` (its bins, pairs and window of thickness `window_thickness`, m) of the field of
/// Eq. 3.2 with lengths l_cx, l_cy, l_cz (m), periodic with the packing's period X, Y (m). C_bar in closed form:
/// the lateral integral of C over the torus is that over the plane, 2 pi l_cx l_cy (1 + |t|) e^-|t| at t = dz / l_cz,
/// and the vertical one over the window's pairs gives 4 pi l_cx l_cy l_cz^2 (2a - 3 + (a + 3) e^-a) / (X Y H^2),
/// a = H / l_cz, divided by the periodised zero-lag value as the field is.
FieldReference field_reference(const RadiusCorrelation& measured, std::array<double, 3> lengths, double size_x, double size_y,
                               double window_thickness, std::array<double, 3> fit_range);

/// Lags up to `max_lag` (m) in bins of half a mean diameter; the fits along x, y and z reach `fit_range` (m).
RadiusCorrelation radius_correlation(const packer::Packing& packing, Slab window, double mean_diameter, double max_lag,
                                     std::array<double, 3> fit_range);

}  // namespace porepack::analysis
