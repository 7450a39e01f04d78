// Initial placement (Sec. III.A, Eq. 3.3).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "packer/initial_placement.hpp"

namespace porepack::packer {
namespace {

const SizeDistribution kSand(LognormalSizes{1.0, 0.3, 0.005});

TEST(InitialPlacement, CountModeMeetsEquation33WithEquality) {
  PlacementSpec s{10, 12, std::nullopt, 5000, 0.4, 9};
  const auto p = place_initial(s, kSand);
  ASSERT_EQ(p.spheres.size(), 5000u);
  EXPECT_NEAR(initial_porosity_eq_3_3(p), 0.4, 1e-12);
  EXPECT_EQ(p.domain.size_x, 10);
  EXPECT_EQ(p.domain.size_y, 12);
}

TEST(InitialPlacement, HeightModeAddsSpheresWhileEquation33Holds) {
  PlacementSpec s{10, 10, 30.0, std::nullopt, 0.45, 3};
  const auto p = place_initial(s, kSand);
  const double phi = initial_porosity_eq_3_3(p);
  EXPECT_GE(phi, 0.45);  // Eq. 3.3 holds ...
  // ... and one more sphere of the largest radius would break it: the count is the largest that fits.
  const double r = kSand.max_radius();
  EXPECT_LT(phi - 4.0 / 3.0 * std::numbers::pi * r * r * r / (10 * 10 * 30), 0.45);
  EXPECT_EQ(p.domain.height, 30.0);
}

TEST(InitialPlacement, CentresLieInTheDomain) {
  const auto p = place_initial({3, 4, std::nullopt, 2000, 0.5, 1}, kSand);
  for (const auto& s : p.spheres) {
    ASSERT_GE(s.centre.x(), 0);
    ASSERT_LT(s.centre.x(), 3);
    ASSERT_GE(s.centre.y(), 0);
    ASSERT_LT(s.centre.y(), 4);
    ASSERT_GE(s.centre.z(), 0);
    ASSERT_LT(s.centre.z(), p.domain.height);
  }
}

TEST(InitialPlacement, SameSeedSamePackingOtherSeedOtherPacking) {
  const PlacementSpec s{5, 5, std::nullopt, 500, 0.45, 17};
  const auto a = place_initial(s, kSand), b = place_initial(s, kSand);
  auto s2 = s;
  s2.seed = 18;
  const auto c = place_initial(s2, kSand);
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    ASSERT_EQ(a.spheres[i].centre, b.spheres[i].centre);
    ASSERT_EQ(a.spheres[i].radius, b.spheres[i].radius);
  }
  EXPECT_NE(a.spheres[0].centre, c.spheres[0].centre);
}

TEST(InitialPlacement, RadiiDoNotDependOnHowTheCountIsGiven) {
  // The radii stream is separate from the positions stream: the first spheres have the same radii
  // whether N or Z fixes the count.
  const auto by_count = place_initial({5, 5, std::nullopt, 300, 0.45, 2}, kSand);
  const auto by_height = place_initial({5, 5, by_count.domain.height, std::nullopt, 0.45, 2}, kSand);
  ASSERT_GE(by_height.spheres.size(), 290u);
  for (std::size_t i = 0; i < 290; ++i) EXPECT_EQ(by_count.spheres[i].radius, by_height.spheres[i].radius);
}

Correlation correlation(double lx, double lz, double spacing) {
  Correlation c;
  c.field.length_x = c.field.length_y = lx;
  c.field.length_z = lz;
  c.field.spacing = spacing;
  c.field.seed = 3;
  return c;
}

TEST(CorrelatedPlacement, EquationThreeThreeStillHolds) {
  const auto corr = correlation(3, 1.5, 1);
  CorrelationReport report;
  const auto p = place_initial({30, 30, std::nullopt, 6000, 0.45, 2}, kSand, &corr, &report);
  ASSERT_EQ(p.spheres.size(), 6000u);
  EXPECT_NEAR(initial_porosity_eq_3_3(p), 0.45, 1e-12);
  // The stretch is the field's own fluctuation of the domain mean of r^3: over seeds 1-8 of this setting
  // it was 0.83 to 1.11 (mean 1.03, sd 0.09); 0.3 is over three standard deviations.
  EXPECT_NEAR(report.z_stretch, 1.0, 0.3);
  EXPECT_EQ(report.nodes_x, 30);
  EXPECT_GE(report.min_eigenvalue, -1e-12);
  for (const auto& s : p.spheres) {
    ASSERT_GE(s.radius, kSand.min_radius());
    ASSERT_LE(s.radius, kSand.max_radius());
    ASSERT_LE(s.centre.z(), p.domain.height);
  }
}

// Correlation of ln r over pairs closer than 1 and pairs farther than 15 apart (nearest lateral image, period 40).
struct NearAndFar {
  double near = 0, far = 0;
  std::size_t near_pairs = 0;
};
NearAndFar near_and_far(const Packing& p) {
  double near = 0, far = 0, mean = 0, var = 0;
  std::size_t n_near = 0, n_far = 0;
  for (const auto& s : p.spheres) mean += std::log(s.radius);
  mean /= p.spheres.size();
  for (const auto& s : p.spheres) var += std::pow(std::log(s.radius) - mean, 2);
  var /= p.spheres.size();
  for (std::size_t i = 0; i < p.spheres.size(); ++i)
    for (std::size_t j = i + 1; j < p.spheres.size(); ++j) {
      Vec3 sep = p.spheres[i].centre - p.spheres[j].centre;
      for (int k = 0; k < 2; ++k) sep[k] = std::min(std::abs(sep[k]), 40 - std::abs(sep[k]));  // nearest image
      const double d = sep.norm();
      const double prod = (std::log(p.spheres[i].radius) - mean) * (std::log(p.spheres[j].radius) - mean);
      if (d < 1.0) near += prod, ++n_near;
      if (d > 15) far += prod, ++n_far;
    }
  return {near / n_near / var, far / n_far / var, n_near};
}

TEST(CorrelatedPlacement, NeighboursShareTheirSizeStrangersDoNot) {
  // Pairs closer than half a correlation length have correlated ln r; pairs 7 lengths apart do not.
  const auto corr = correlation(2, 2, 0.5);
  const auto c = near_and_far(place_initial({40, 40, 10.0, std::nullopt, 0.5, 4}, kSand, &corr));
  // Within half a correlation length exp(-h/l) >= 0.61; the radii's correlation is a little lower
  // (nearest-node sampling, the truncated inverse CDF).
  ASSERT_GT(c.near_pairs, 100u);
  EXPECT_GT(c.near, 0.4);
  EXPECT_LT(std::abs(c.far), 0.05);
}

TEST(CorrelatedPlacement, SameSeedSameRadii) {
  const auto corr = correlation(2, 1, 1);
  const auto a = place_initial({10, 10, std::nullopt, 500, 0.45, 2}, kSand, &corr);
  const auto b = place_initial({10, 10, std::nullopt, 500, 0.45, 2}, kSand, &corr);
  for (std::size_t i = 0; i < a.spheres.size(); ++i) ASSERT_EQ(a.spheres[i].radius, b.spheres[i].radius);
}

Correlation even_solid(double lx, double lz, double spacing) {
  Correlation c = correlation(lx, lz, spacing);
  c.placement = CorrelatedPlacement::even_solid;
  return c;
}

std::vector<double> sorted_radii(const Packing& p) {
  std::vector<double> r;
  for (const auto& s : p.spheres) r.push_back(s.radius);
  std::sort(r.begin(), r.end());
  return r;
}

TEST(EvenSolidPlacement, HasTheUncorrelatedPlacementsRadiiExactly) {
  const auto corr = even_solid(3, 1.5, 1);
  for (const PlacementSpec& spec : {PlacementSpec{30, 30, std::nullopt, 6000, 0.45, 2}, PlacementSpec{20, 20, 12.0, std::nullopt, 0.5, 5}}) {
    CorrelationReport report;
    const auto p = place_initial(spec, kSand, &corr, &report);
    const auto plain = place_initial(spec, kSand);
    EXPECT_EQ(sorted_radii(p), sorted_radii(plain));  // the same draws of the radii stream
    EXPECT_EQ(p.domain.height, plain.domain.height);
    EXPECT_NEAR(initial_porosity_eq_3_3(p), initial_porosity_eq_3_3(plain), 1e-12);  // summed in another order
    EXPECT_EQ(report.z_stretch, 1.0);  // the depth follows from the radii before the field is simulated
    for (const auto& s : p.spheres) {
      ASSERT_GE(s.centre.x(), 0);
      ASSERT_LT(s.centre.x(), spec.size_x);
      ASSERT_GE(s.centre.y(), 0);
      ASSERT_LT(s.centre.y(), spec.size_y);
      ASSERT_GE(s.centre.z(), 0);
      ASSERT_LT(s.centre.z(), p.domain.height);
    }
  }
}

// Coefficient of variation of the solid volume in blocks of edge `edge` (the domain divided evenly).
double block_solid_cv(const Packing& p, double edge) {
  const int nx = static_cast<int>(p.domain.size_x / edge), ny = static_cast<int>(p.domain.size_y / edge),
            nz = static_cast<int>(p.domain.height / edge);
  std::vector<double> v(static_cast<std::size_t>(nx * ny * nz), 0.0);
  for (const auto& s : p.spheres) {
    const int i = std::min(nx - 1, static_cast<int>(s.centre.x() / p.domain.size_x * nx));
    const int j = std::min(ny - 1, static_cast<int>(s.centre.y() / p.domain.size_y * ny));
    const int k = std::min(nz - 1, static_cast<int>(s.centre.z() / p.domain.height * nz));
    v[static_cast<std::size_t>((k * ny + j) * nx + i)] += std::pow(s.radius, 3);
  }
  double m = 0, m2 = 0;
  for (double x : v) m += x, m2 += x * x;
  m /= v.size(), m2 /= v.size();
  return std::sqrt(m2 - m * m) / m;
}

TEST(EvenSolidPlacement, SpreadsTheSolidEvenlyWhereThePaperPilesItInLargeSpheresPatches) {
  const PlacementSpec spec{40, 40, 40.0, std::nullopt, 0.5, 3};
  const auto paper = correlation(8, 8, 1);
  const auto even = even_solid(8, 8, 1);
  const double cv_paper = block_solid_cv(place_initial(spec, kSand, &paper), 10);
  const double cv_even = block_solid_cv(place_initial(spec, kSand, &even), 10);
  EXPECT_LT(cv_even, 0.5 * cv_paper) << cv_even << " against " << cv_paper;
}

TEST(EvenSolidPlacement, NeighboursShareTheirSizeStrangersDoNot) {
  const auto corr = even_solid(2, 2, 0.5);
  const auto c = near_and_far(place_initial({40, 40, 10.0, std::nullopt, 0.5, 4}, kSand, &corr));
  ASSERT_GT(c.near_pairs, 100u);
  EXPECT_GT(c.near, 0.4);
  EXPECT_LT(std::abs(c.far), 0.05);
}

TEST(EvenSolidPlacement, SameSeedSamePlacement) {
  const auto corr = even_solid(2, 1, 1);
  const auto a = place_initial({10, 10, std::nullopt, 500, 0.45, 2}, kSand, &corr);
  const auto b = place_initial({10, 10, std::nullopt, 500, 0.45, 2}, kSand, &corr);
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    ASSERT_EQ(a.spheres[i].radius, b.spheres[i].radius);
    ASSERT_EQ(a.spheres[i].centre, b.spheres[i].centre);
  }
}

TEST(InitialPlacement, RejectsInconsistentSpecs) {
  EXPECT_THROW(place_initial({5, 5, 3.0, 10, 0.45, 1}, kSand), std::invalid_argument);
  EXPECT_THROW(place_initial({5, 5, std::nullopt, std::nullopt, 0.45, 1}, kSand), std::invalid_argument);
  EXPECT_THROW(place_initial({5, 5, std::nullopt, 10, 1.0, 1}, kSand), std::invalid_argument);
  EXPECT_THROW(place_initial({0, 5, std::nullopt, 10, 0.45, 1}, kSand), std::invalid_argument);
}

}  // namespace
}  // namespace porepack::packer
