// The Gaussian field of Eq. 3.2: empirical covariance at lags of 0.5, 1 and 2 correlation lengths along
// each axis against exp(-h/l) (periodised along x and y), mean 0, variance 1, anisotropy, seeds.
// Tolerances are 4 standard errors of the mean over the realisations.
#include <cmath>
#include <numeric>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"

#include "packer/correlated_field.hpp"

namespace porepack::packer {
namespace {

constexpr int kRealisations = 12;

FieldSpec anisotropic(std::uint64_t seed) {
  FieldSpec s;
  s.size_x = 64, s.size_y = 48, s.size_z = 40;
  s.length_x = 8, s.length_y = 4, s.length_z = 2;  // lengths in node spacings
  s.spacing = 1;
  s.seed = seed;
  return s;
}

// Mean over node pairs of Y(node) Y(node + lag) along one axis (periodic in x, y; inside the grid in z).
double empirical_covariance(const GaussianField& f, int axis, int lag) {
  double sum = 0;
  std::size_t n = 0;
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        int a = i, b = j, c = k;
        if (axis == 0) a = (i + lag) % f.nx;
        if (axis == 1) b = (j + lag) % f.ny;
        if (axis == 2) {
          c = k + lag;
          if (c >= f.nz) continue;
        }
        sum += f.at(i, j, k) * f.at(a, b, c);
        ++n;
      }
  return sum / static_cast<double>(n);
}

struct MeanAndError {
  double mean, error;
};
MeanAndError over_realisations(const std::vector<double>& v) {
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return {m, std::sqrt(ss / (v.size() - 1) / v.size())};
}

class Field : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int r = 0; r < kRealisations; ++r) fields_.push_back(simulate_gaussian_field(anisotropic(100 + r)));
  }
  static std::vector<GaussianField> fields_;
};
std::vector<GaussianField> Field::fields_;

TEST_F(Field, GridAndEmbedding) {
  const auto& f = fields_[0];
  EXPECT_EQ(f.nx, 64);
  EXPECT_EQ(f.ny, 48);
  EXPECT_EQ(f.nz, 41);  // nodes on z = 0 and z = Z
  EXPECT_GE(f.embedded_nz, 2 * (f.nz - 1));
  EXPECT_GE(f.min_eigenvalue, -1e-12);
}

TEST_F(Field, MeanZeroVarianceOne) {
  std::vector<double> means, variances;
  for (const auto& f : fields_) {
    double s = 0, s2 = 0;
    for (double v : f.values) s += v, s2 += v * v;
    means.push_back(s / f.values.size());
    variances.push_back(s2 / f.values.size());
  }
  const auto m = over_realisations(means), v = over_realisations(variances);
  EXPECT_NEAR(m.mean, 0.0, 4 * m.error);
  EXPECT_NEAR(v.mean, 1.0, 4 * v.error);
}

TEST_F(Field, CovarianceIsExponentialAlongEachAxis) {
  const auto spec = anisotropic(0);
  const double lengths[3] = {spec.length_x, spec.length_y, spec.length_z};
  for (int axis = 0; axis < 3; ++axis) {
    for (double multiple : {0.5, 1.0, 2.0}) {
      const int lag = static_cast<int>(std::lround(multiple * lengths[axis]));
      std::vector<double> est;
      for (const auto& f : fields_) est.push_back(empirical_covariance(f, axis, lag));
      const auto e = over_realisations(est);
      const double h[3] = {axis == 0 ? lag * 1.0 : 0, axis == 1 ? lag * 1.0 : 0, axis == 2 ? lag * 1.0 : 0};
      const double target = periodised_covariance(spec, h[0], h[1], h[2]);
      EXPECT_NEAR(e.mean, target, 4 * e.error) << "axis " << axis << ", lag " << lag << " = " << multiple << " l";
      // Eq. 3.2 is exp(-h/l): at h = l the correlation is 1/e = 0.37, not GSLIB's exp(-3) = 0.05.
      if (multiple == 1.0 && axis == 2) {
        EXPECT_NEAR(target, std::exp(-1.0), 1e-3);  // the lateral images add 2 exp(-X / l_x) = 6e-4
        EXPECT_GT(target, 5 * std::exp(-3.0));
      }
    }
  }
}

TEST_F(Field, AnisotropyIsRespected) {
  // At the same lag of 4 nodes: x (l = 8) stays more correlated than y (l = 4), than z (l = 2).
  std::vector<double> cx, cy, cz;
  for (const auto& f : fields_) {
    cx.push_back(empirical_covariance(f, 0, 4));
    cy.push_back(empirical_covariance(f, 1, 4));
    cz.push_back(empirical_covariance(f, 2, 4));
  }
  const auto x = over_realisations(cx), y = over_realisations(cy), z = over_realisations(cz);
  EXPECT_GT(x.mean - y.mean, 4 * std::hypot(x.error, y.error));
  EXPECT_GT(y.mean - z.mean, 4 * std::hypot(y.error, z.error));
}

TEST(FieldImages, VarianceStaysOneWhenTheImagesMatter) {
  // A period of only two correlation lengths: the lateral images add about 0.6 to the unnormalised
  // covariance at zero lag. The field must still have variance 1, or p = Phi(Y) is not uniform.
  FieldSpec s;
  s.size_x = s.size_y = 16, s.size_z = 15;
  s.length_x = s.length_y = 8, s.length_z = 2;
  s.spacing = 1;
  std::vector<double> variances;
  for (int r = 0; r < kRealisations; ++r) {
    s.seed = 500 + r;
    const auto f = simulate_gaussian_field(s);
    double s2 = 0;
    for (double v : f.values) s2 += v * v;
    variances.push_back(s2 / f.values.size());
  }
  const auto v = over_realisations(variances);
  EXPECT_NEAR(v.mean, 1.0, 4 * v.error);
  EXPECT_DOUBLE_EQ(periodised_covariance(s, 0, 0, 0), 1.0);
}

TEST(FieldSeeds, SameSeedSameFieldOtherSeedOtherField) {
  auto s = anisotropic(7);
  s.size_x = s.size_y = 16, s.size_z = 15;
  const auto a = simulate_gaussian_field(s), b = simulate_gaussian_field(s);
  s.seed = 8;
  const auto c = simulate_gaussian_field(s);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
}

TEST(FieldSeeds, PeriodisedCovarianceAddsTheImages) {
  FieldSpec s;
  s.size_x = s.size_y = 10, s.size_z = 10, s.length_x = s.length_y = s.length_z = 5, s.spacing = 1;
  // At h_x = X/2 both images are equally near: the covariance is symmetric about it.
  EXPECT_NEAR(periodised_covariance(s, 4, 0, 0), periodised_covariance(s, 6, 0, 0), 1e-12);
  EXPECT_GT(periodised_covariance(s, 5, 0, 0), 2 * std::exp(-1.0) / periodised_covariance(s, 0, 0, 0) * 0.99);
  EXPECT_LT(periodised_covariance(s, 5, 0, 0), 1.0);
}

TEST(FieldSeeds, NearestNodeWrapsAndClamps) {
  auto s = anisotropic(1);
  s.size_x = s.size_y = 8, s.size_z = 7;
  const auto f = simulate_gaussian_field(s);
  EXPECT_EQ(f.nearest(Vec3(7.9, 0, 0)), f.at(0, 0, 0));   // x wraps across the period
  EXPECT_EQ(f.nearest(Vec3(-0.2, 3, 0)), f.at(0, 3, 0));
  EXPECT_EQ(f.nearest(Vec3(2, 2, 99)), f.at(2, 2, f.nz - 1));  // z clamps to the grid
  EXPECT_EQ(f.nearest(Vec3(2, 2, -5)), f.at(2, 2, 0));
}

// The budget is checked from the spec before anything is held: a length of 10^6 periods along x would hold 6e8
// images (4.8 GB) and is refused naming the lengths when 100 MB is allowed; a time budget of 0.1 s refuses what ten
// minutes allow.
TEST(FieldBudget, RefusedBeforeTheImagesAreHeld) {
  FieldSpec s;
  s.size_x = s.size_y = 10, s.size_z = 10, s.spacing = 1;
  s.length_x = 1e7, s.length_y = s.length_z = 1;
  s.budget = {.seconds = 1e12, .bytes = 1e8};
  try {
    simulate_gaussian_field(s);
    ADD_FAILURE() << "not refused";
  } catch (const common::SettingError& e) {
    EXPECT_EQ(e.key(), "lengths");
    EXPECT_THAT(e.what(), testing::HasSubstr("GB for the periodic images"));
  }
  s.length_x = 30, s.length_y = 30;  // 2.5e4 terms a node pair, 10^8 in all: about 0.6 s
  s.budget = {.seconds = 0.1, .bytes = 0};
  EXPECT_THROW(simulate_gaussian_field(s), common::SettingError);
  s.budget = {};
  EXPECT_NO_THROW(simulate_gaussian_field(s));
}

TEST(FieldSeeds, RejectsBadLengths) {
  auto s = anisotropic(1);
  s.length_z = 0;
  EXPECT_THROW(simulate_gaussian_field(s), std::invalid_argument);
}

}  // namespace
}  // namespace porepack::packer
