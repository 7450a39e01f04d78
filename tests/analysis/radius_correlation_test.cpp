// The correlation of ln r against lag: the cell-grid walk against brute force, and the field's reference against
// a Monte Carlo average of its covariance over the window.
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/radius_correlation.hpp"

namespace porepack::analysis {
namespace {

using packer::Packing;
using packer::Vec3;

// Random centres (overlaps do not matter to the estimator), ln r a smooth function of x plus noise.
Packing random_packing(std::size_t n, double size, double height, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Packing p;
  p.domain = {size, size, height};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c(size * u(rng), size * u(rng), height * u(rng));
    const double lnr = -3 + 0.3 * std::sin(2 * M_PI * c.x() / size) + 0.2 * std::cos(2 * M_PI * c.z() / height) + 0.2 * (u(rng) - 0.5);
    p.spheres.push_back({c, std::exp(lnr)});
  }
  return p;
}

TEST(RadiusCorrelation, TheGridWalkFindsThePairsBruteForceFinds) {
  const Packing p = random_packing(1500, 10, 10, 7);
  const double d = 0.5, max_lag = 3;
  const Slab window{1, 9};
  const auto rc = radius_correlation(p, window, d, max_lag, {2, 2, 2});
  // Brute force over every pair and every image, the same definition.
  const std::size_t nbins = rc.lag.size();
  std::array<std::vector<double>, 3> w, s1, s2, cross;
  std::array<std::vector<std::uint64_t>, 3> pairs;
  for (int a = 0; a < 3; ++a) w[a] = s1[a] = s2[a] = cross[a] = std::vector<double>(nbins, 0), pairs[a].assign(nbins, 0);
  double r_max = 0, mu = 0;
  std::size_t inside = 0;
  for (const auto& s : p.spheres)
    if (s.centre.z() >= window.z_lo && s.centre.z() <= window.z_hi) r_max = std::max(r_max, s.radius), mu += std::log(s.radius), ++inside;
  mu /= static_cast<double>(inside);
  for (const auto& a : p.spheres) {
    if (a.centre.z() < window.z_lo || a.centre.z() > window.z_hi) continue;
    for (const auto& b : p.spheres) {
      if (b.centre.z() < window.z_lo || b.centre.z() > window.z_hi) continue;
      for (int ix = -1; ix <= 1; ++ix)
        for (int iy = -1; iy <= 1; ++iy) {
          const Vec3 sep = b.centre + Vec3(ix * 10.0, iy * 10.0, 0) - a.centre;
          for (int axis = 0; axis < 3; ++axis) {
            const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
            if (!(sep[axis] > 0) || std::abs(sep[o1]) > 0.5 * d || std::abs(sep[o2]) > 0.5 * d) continue;
            const auto k = static_cast<std::size_t>(sep[axis] / (0.5 * d));
            if (k >= nbins) continue;
            const double va = std::log(a.radius) - mu, vb = std::log(b.radius) - mu;
            const double ww = std::pow(a.radius / r_max, 3) * std::pow(b.radius / r_max, 3);
            w[axis][k] += ww, s1[axis][k] += ww * (va + vb), s2[axis][k] += ww * (va * va + vb * vb), cross[axis][k] += ww * va * vb;
            ++pairs[axis][k];
          }
        }
    }
  }
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t k = 0; k < nbins; ++k) {
      ASSERT_EQ(rc.pairs[a][k], pairs[a][k]) << "axis " << a << " bin " << k;
      const double m = s1[a][k] / (2 * w[a][k]), var = s2[a][k] / (2 * w[a][k]) - m * m, cov = cross[a][k] / w[a][k] - m * m;
      EXPECT_NEAR(rc.along[a][k], cov / var, 1e-9) << "axis " << a << " bin " << k;
    }
  // ln r varies with x and z but not with y: pairs along y are more alike than pairs as far apart along x.
  EXPECT_GT(rc.at(1, 2.0), rc.at(0, 2.0) + 0.2);
}

TEST(RadiusCorrelation, UncorrelatedRadiiGiveNearZeroBeyondTheirNeighbours) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Packing p;
  p.domain = {20, 20, 20};
  for (int i = 0; i < 20000; ++i) p.spheres.push_back({Vec3(20 * u(rng), 20 * u(rng), 20 * u(rng)), std::exp(-2 + 0.4 * (u(rng) - 0.5))});
  const auto rc = radius_correlation(p, {0, 20}, 0.5, 5, {3, 3, 3});
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t k = 2; k < rc.lag.size(); ++k) EXPECT_LT(std::abs(rc.along[a][k]), 0.15) << "axis " << a << " bin " << k;
}

TEST(FieldReference, MeanCovarianceIsTheWindowsAverageOfTheFieldsCovariance) {
  // An anisotropic field in a window of a few lengths, where C_bar is large: Monte Carlo over pairs of points.
  const std::array<double, 3> l{2.0, 1.0, 1.5};
  const double X = 8, Y = 6, H = 5;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  auto c = [&](double hx, double hy, double hz) {  // periodised, over the zero-lag sum
    double s = 0, s0 = 0;
    for (int i = -40; i <= 40; ++i)
      for (int j = -40; j <= 40; ++j) {
        s += std::exp(-std::sqrt(std::pow((hx + i * X) / l[0], 2) + std::pow((hy + j * Y) / l[1], 2) + std::pow(hz / l[2], 2)));
        s0 += std::exp(-std::sqrt(std::pow(i * X / l[0], 2) + std::pow(j * Y / l[1], 2)));
      }
    return s / s0;
  };
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double v = c(X * u(rng), Y * u(rng), H * (u(rng) - u(rng)));
    sum += v, sum2 += v * v;
  }
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
  RadiusCorrelation measured;
  measured.unit = 0.5;
  measured.lag = {0.25, 0.75, 1.25};
  measured.pairs = {std::vector<std::uint64_t>(3, 1), std::vector<std::uint64_t>(3, 1), std::vector<std::uint64_t>(3, 1)};
  const auto ref = field_reference(measured, l, X, Y, H, {2, 2, 2});
  EXPECT_NEAR(ref.mean_covariance, mean, 4 * se) << "Monte Carlo " << mean << " +- " << se;
  EXPECT_GT(ref.mean_covariance, 0.05);
  // At one length along x: (C(l) - C_bar) / (1 - C_bar).
  EXPECT_NEAR(ref.rho_at_l[0], (c(l[0], 0, 0) - ref.mean_covariance) / (1 - ref.mean_covariance), 1e-9);
}

}  // namespace
}  // namespace porepack::analysis
