// Size distributions: sample moments against the closed-form moments of the truncated distribution,
// and the inverse CDF against the CDF.
#include <cmath>
#include <vector>

#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include "packer/random_stream.hpp"
#include "packer/size_distribution.hpp"

namespace porepack::packer {
namespace {

// Checks E[r^k], k = 1..3, of `n` draws against moment(k) within 5 standard errors.
void expect_sample_moments(const SizeDistribution& dist, std::size_t n, std::uint64_t seed) {
  RandomStream rng(seed, Stream::radii);
  std::vector<double> r(n);
  for (auto& x : r) x = dist.draw(rng);
  for (int k = 1; k <= 3; ++k) {
    double sum = 0, sum2 = 0;
    for (double x : r) {
      const double v = std::pow(x, k);
      sum += v;
      sum2 += v * v;
    }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    const double se = std::sqrt(var / n);
    EXPECT_NEAR(mean, dist.moment(k), 5 * se + 1e-15 * mean) << "moment " << k;
  }
  for (double x : r) {
    ASSERT_GE(x, dist.min_radius());
    ASSERT_LE(x, dist.max_radius());
  }
}

TEST(Lognormal, SampleMomentsMatchTruncatedMoments) {
  for (double sigma : {0.1, 0.3, 0.5, 1.0}) {
    SCOPED_TRACE(sigma);
    expect_sample_moments(SizeDistribution(LognormalSizes{2.5e-4, sigma, 0.005}), 200000, 7);
  }
}

TEST(Lognormal, TruncationIsTheNinetyNinePercentInterval) {
  const SizeDistribution d(LognormalSizes{1.0, 0.3, 0.005});
  const double z = gsl_cdf_ugaussian_Pinv(0.995);  // 2.5758
  EXPECT_NEAR(d.max_radius(), std::exp(0.3 * z), 1e-12);
  EXPECT_NEAR(d.min_radius(), std::exp(-0.3 * z), 1e-12);
  EXPECT_NEAR(d.median_radius(), 1.0, 1e-12);
}

TEST(Lognormal, MomentsAgreeWithNumericalIntegration) {
  // Midpoint rule over the truncated interval in ln r: an independent check of the closed form.
  const double r_o = 0.3, sigma = 0.7, t = 0.005;
  const SizeDistribution d(LognormalSizes{r_o, sigma, t});
  const double a = gsl_cdf_ugaussian_Pinv(t), b = gsl_cdf_ugaussian_Pinv(1 - t);
  for (int k : {1, 2, 3}) {
    const int n = 200000;
    double num = 0, den = 0;
    for (int i = 0; i < n; ++i) {
      const double z = a + (b - a) * (i + 0.5) / n;
      const double w = std::exp(-0.5 * z * z);
      num += w * std::pow(r_o * std::exp(sigma * z), k);
      den += w;
    }
    EXPECT_NEAR(d.moment(k) / (num / den), 1.0, 1e-9) << k;
  }
}

TEST(Lognormal, SigmaZeroIsUniform) {
  const SizeDistribution d(LognormalSizes{0.5, 0.0, 0.005});
  EXPECT_EQ(d.radius_at(0.0), 0.5);
  EXPECT_EQ(d.radius_at(1.0), 0.5);
  EXPECT_EQ(d.moment(3), 0.125);
}

TEST(Lognormal, CdfInvertsRadiusAt) {
  const SizeDistribution d(LognormalSizes{1.0, 0.5, 0.005});
  for (double p : {0.0, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0}) EXPECT_NEAR(d.cdf(d.radius_at(p)), p, 1e-10) << p;
}

TEST(Lognormal, RejectsBadParameters) {
  EXPECT_THROW(SizeDistribution(LognormalSizes{0.0, 0.3, 0.005}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(LognormalSizes{1.0, -0.1, 0.005}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(LognormalSizes{1.0, 0.3, 0.0}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(LognormalSizes{1.0, 0.3, 0.5}), std::invalid_argument);
}

TEST(Table, NumberBasisIsUniformInLogDiameterPerSegment) {
  // Two segments holding 40% and 60% of the spheres.
  const SizeDistribution d(TabulatedSizes{{1e-3, 2e-3, 8e-3}, {0.0, 0.4, 1.0}, false});
  EXPECT_NEAR(d.cdf(1e-3), 0.4, 1e-12);                  // r = d/2 = 1 mm is the first break
  EXPECT_NEAR(d.cdf(std::sqrt(0.5e-3 * 1e-3)), 0.2, 1e-12);  // geometric midpoint of segment 1
  EXPECT_NEAR(d.min_radius(), 0.5e-3, 1e-15);
  EXPECT_NEAR(d.max_radius(), 4e-3, 1e-15);
  // E[r] by hand: 0.4 (1e-3 - 0.5e-3) / ln 2 + 0.6 (4e-3 - 1e-3) / ln 4.
  EXPECT_NEAR(d.moment(1), 0.4 * 0.5e-3 / std::log(2.0) + 0.6 * 3e-3 / std::log(4.0), 1e-15);
  expect_sample_moments(d, 200000, 3);
}

TEST(Table, MassBasisTurnsMassIntoNumberFractions) {
  // Equal mass in [1, 2] mm and [2, 4] mm diameters: the finer segment holds 8x the number.
  const SizeDistribution d(TabulatedSizes{{1e-3, 2e-3, 4e-3}, {0.0, 0.5, 1.0}, true});
  EXPECT_NEAR(d.cdf(1e-3), 8.0 / 9.0, 1e-12);
  // Mass fraction in the coarse segment from the number distribution: E[r^3; coarse] / E[r^3] = 0.5.
  const SizeDistribution coarse(TabulatedSizes{{2e-3, 4e-3}, {0.0, 1.0}, true});
  EXPECT_NEAR(coarse.moment(3) * (1.0 / 9.0) / d.moment(3), 0.5, 1e-12);
  expect_sample_moments(d, 200000, 5);
}

TEST(Table, EmptyEndSegmentsAreTrimmed) {
  const SizeDistribution d(TabulatedSizes{{1e-3, 2e-3, 3e-3, 5e-3}, {0.0, 0.0, 1.0, 1.0}, false});
  EXPECT_NEAR(d.min_radius(), 1e-3, 1e-15);
  EXPECT_NEAR(d.max_radius(), 1.5e-3, 1e-15);
}

TEST(Table, RejectsMalformedTables) {
  EXPECT_THROW(SizeDistribution(TabulatedSizes{{1e-3}, {0.0}, true}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(TabulatedSizes{{2e-3, 1e-3}, {0.0, 1.0}, true}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(TabulatedSizes{{1e-3, 2e-3}, {0.0, 0.9}, true}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(TabulatedSizes{{1e-3, 2e-3, 3e-3}, {0.0, 0.6, 0.5}, true}), std::invalid_argument);
  EXPECT_THROW(SizeDistribution(TabulatedSizes{{0.0, 2e-3}, {0.0, 1.0}, true}), std::invalid_argument);
}

// The volume-weighted distribution's moments are the number distribution's shifted by three: E_v[r^k] = E[r^(k+3)] / E[r^3].
void expect_volume_weighted_moments(const SizeDistribution& d) {
  const SizeDistribution v = d.volume_weighted();
  for (int k = 0; k <= 3; ++k) EXPECT_NEAR(v.moment(k) / (d.moment(k + 3) / d.moment(3)), 1.0, 1e-9) << "moment " << k;
  EXPECT_NEAR(v.min_radius(), d.min_radius(), 1e-12 * d.max_radius());
  EXPECT_NEAR(v.max_radius(), d.max_radius(), 1e-12 * d.max_radius());
  expect_sample_moments(v, 100000, 11);
}

TEST(VolumeWeighted, LognormalIsTheLognormalOfMedianROTimesExpThreeSigmaSquared) {
  const SizeDistribution d(LognormalSizes{1e-3, 0.5, 0.005});
  expect_volume_weighted_moments(d);
  // Untruncated it would be r_o e^(3 sigma^2); truncated at the number distribution's radii (z = +-2.576 from
  // ln r_o, in units of sigma), it is the median of a normal of mean 3 sigma cut there.
  const double a = gsl_cdf_ugaussian_Pinv(0.005) - 1.5, b = -gsl_cdf_ugaussian_Pinv(0.005) - 1.5;
  const double median_z = 1.5 + gsl_cdf_ugaussian_Pinv(0.5 * (gsl_cdf_ugaussian_P(a) + gsl_cdf_ugaussian_P(b)));
  EXPECT_NEAR(std::log(d.volume_weighted().median_radius() / 1e-3), 0.5 * median_z, 1e-9);
}

TEST(VolumeWeighted, TablesOfEitherBasis) {
  // A mass-basis table's volume-weighted CDF is the table itself.
  const SizeDistribution mass(TabulatedSizes{{1e-3, 2e-3, 4e-3}, {0.0, 0.5, 1.0}, true});
  EXPECT_NEAR(mass.volume_weighted().cdf(1e-3), 0.5, 1e-12);
  expect_volume_weighted_moments(mass);
  expect_volume_weighted_moments(SizeDistribution(TabulatedSizes{{1e-3, 2e-3, 8e-3}, {0.0, 0.4, 1.0}, false}));
}

TEST(VolumeWeighted, UniformSpheresAndExtremeTailsStayFinite) {
  const SizeDistribution uniform(LognormalSizes{1e-3, 0.0, 0.005});
  EXPECT_DOUBLE_EQ(uniform.volume_weighted().radius_at(0.3), 1e-3);
  // sigma = 2 with a truncation of 1e-300: 1 - truncation rounds to 1 (the largest radius was infinite), and the
  // volume-weighted CDF underflows at the small end; both are held to the finite support.
  const SizeDistribution wide(LognormalSizes{1e-3, 2.0, 1e-300});
  EXPECT_TRUE(std::isfinite(wide.max_radius()));
  EXPECT_NEAR(std::log(wide.max_radius() / 1e-3), -std::log(wide.min_radius() / 1e-3), 1e-9);
  const SizeDistribution v = wide.volume_weighted();
  for (double p : {0.0, 1e-300, 1e-20, 0.5, 1.0}) {
    const double r = v.radius_at(p);
    EXPECT_TRUE(std::isfinite(r) && r >= wide.min_radius() && r <= wide.max_radius()) << p << " -> " << r;
  }
}

TEST(RandomStream, SameSeedSameNumbersOtherStreamOtherNumbers) {
  RandomStream a(42, Stream::radii), b(42, Stream::radii), c(42, Stream::positions), d(43, Stream::radii);
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    EXPECT_NE(x, c.uniform());
    EXPECT_NE(x, d.uniform());
  }
}

}  // namespace
}  // namespace porepack::packer
