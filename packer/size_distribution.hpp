#pragma once
// Where a sphere's radius is drawn: the particle-size distributions of Sec. III.A.
//
// Every distribution is a number distribution of radii with a closed-form inverse CDF, so a radius is
// drawn by inverse-CDF sampling, r = F^-1(u), and a correlated p field (Sec. III.A) can map its value
// p straight to a radius with the same function.
#include <string>
#include <variant>
#include <vector>

namespace porepack::packer {

class RandomStream;

/// Truncated log-normal of Eq. 3.1: ln r ~ N(ln r_o, sigma^2), clipped to the central
/// 1 - 2*truncation probability interval (the paper: 0.5% per tail, the 99% interval).
struct LognormalSizes {
  double median_radius;  ///< r_o (m): exp of the mean of ln r
  double sigma;          ///< sigma: standard deviation of ln r (0 gives uniform spheres)
  double truncation;     ///< probability cut from each tail, 0 < truncation < 0.5
};

/// A tabulated cumulative curve, as a sieve analysis gives it: pairs (d_k, F_k) with diameters
/// strictly increasing and F_k non-decreasing from 0 to 1. Between points the curve is linear in
/// ln d (the usual semi-log grading curve). `mass_basis`: F is the mass (volume) fraction passing,
/// as sieves measure; otherwise F is the number fraction.
struct TabulatedSizes {
  std::vector<double> diameters;   ///< d_k (m)
  std::vector<double> cumulative;  ///< F_k, fraction finer than d_k
  bool mass_basis = true;
};

/// A number distribution of sphere radii.
class SizeDistribution {
 public:
  /// Truncated log-normal (Eq. 3.1). sigma = 0 gives spheres of radius r_o.
  explicit SizeDistribution(const LognormalSizes& spec);
  /// Tabulated curve; throws std::invalid_argument with a message when the table is malformed.
  explicit SizeDistribution(const TabulatedSizes& spec);

  /// Inverse CDF of the number distribution: the radius r (m) with P(R <= r) = p, p in [0, 1].
  double radius_at(double p) const;
  /// CDF of the number distribution at radius r (m).
  double cdf(double r) const;
  /// One radius drawn by inverse-CDF sampling.
  double draw(RandomStream& rng) const;

  /// E[r^k] of the (truncated) number distribution, in closed form; E[r^3] sets the solid volume
  /// per sphere in Eq. 3.3.
  double moment(int k) const;
  /// Smallest and largest radius the distribution can produce (m).
  double min_radius() const { return radius_at(0.0); }
  double max_radius() const { return radius_at(1.0); }
  /// Median radius (m), r_o for the log-normal.
  double median_radius() const { return radius_at(0.5); }

  /// The volume-weighted distribution: that of the radius of the sphere a random point of the solid
  /// lies in, density r^3 f(r) / E[r^3] (a sieve's mass fraction passing is its CDF). Same support.
  /// The truncated log-normal gives the log-normal of median r_o e^(3 sigma^2) truncated at the same radii;
  /// a table, its segments reweighted by their solid volume.
  SizeDistribution volume_weighted() const;

 private:
  struct Lognormal {
    double log_median, sigma, p_lo, p_hi;  // p_lo, p_hi: normal CDF at the truncation points
    double log_lo, log_hi;                 // ln r at the truncation points (radii are clamped to them)
  };
  struct Table {
    // Segment k spans [log_r[k], log_r[k+1]]; inside it the number density over ln r is ~ r^exponent
    // (0: number basis; -3: mass basis, number = mass / r^3), and cum[k] is P(R <= r_k).
    std::vector<double> log_r, cum;
    double exponent;
  };
  SizeDistribution() = default;
  std::variant<Lognormal, Table> kind_;
};

}  // namespace porepack::packer
