// The size-class grid against brute force, and its order against the single cell grid's: the
// rearrangement's packings must not depend on how many classes hold the spheres.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "packer/cell_grid.hpp"
#include "packer/random_stream.hpp"
#include "packer/size_class_grid.hpp"

namespace porepack::packer {
namespace {

using Image = std::tuple<std::uint32_t, long, long>;  // id, image index along x, along y

struct Bed {
  double X, Y, Z;
  std::vector<Vec3> centres;
  std::vector<double> radii;
};

// n spheres with radii spread over a factor of `spread` (log-uniform), centres uniform in the box,
// and a tenth of its height beyond each end (the grid clamps those into its end cells).
Bed random_bed(std::uint64_t seed, std::size_t n, double X, double Y, double Z, double r_max, double spread) {
  RandomStream rng(seed, Stream::positions);
  Bed b{X, Y, Z, {}, {}};
  for (std::size_t i = 0; i < n; ++i) {
    b.centres.emplace_back(X * rng.uniform(), Y * rng.uniform(), Z * (1.2 * rng.uniform() - 0.1));
    b.radii.push_back(r_max * std::pow(spread, -rng.uniform()));
  }
  b.radii[0] = r_max;
  return b;
}

// Every image within r + r_j of the box [lo, hi] (per axis, as the descent's gather filters).
bool near_box(const Vec3& c, double reach, const Vec3& lo, const Vec3& hi) {
  return (c.array() >= lo.array() - reach).all() && (c.array() <= hi.array() + reach).all();
}

std::set<Image> brute_force(const Bed& b, const Vec3& lo, const Vec3& hi, double r) {
  std::set<Image> out;
  for (std::uint32_t j = 0; j < b.centres.size(); ++j)
    for (long kx = -4; kx <= 4; ++kx)
      for (long ky = -4; ky <= 4; ++ky)
        if (near_box(b.centres[j] + Vec3(kx * b.X, ky * b.Y, 0), r + b.radii[j], lo, hi)) out.emplace(j, kx, ky);
  return out;
}

// The images near the box, in the order the classes report them once sorted by rank.
std::vector<Image> from_classes(const SizeClassGrid& g, const Bed& b, const Vec3& lo, const Vec3& hi, double r) {
  std::vector<std::pair<std::uint64_t, Image>> hits;
  g.for_each_near(lo, hi, r, [&](std::uint32_t j, const Vec3& c, double radius, std::uint64_t rank) {
    EXPECT_EQ(radius, b.radii[j]);
    const Vec3 shift = c - b.centres[j];
    EXPECT_EQ(c.z(), b.centres[j].z());
    if (near_box(c, r + b.radii[j], lo, hi)) hits.emplace_back(rank, Image{j, std::lround(shift.x() / b.X), std::lround(shift.y() / b.Y)});
  });
  std::stable_sort(hits.begin(), hits.end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  std::vector<Image> out;
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

// The same from one cell grid of edge d_c, in its own order.
std::vector<Image> from_single(const CellGrid& g, const Bed& b, const Vec3& lo, const Vec3& hi, double r, double r_max) {
  std::vector<Image> out;
  const Vec3 m = Vec3::Constant(r + r_max);
  g.for_each_in_box(lo - m, hi + m, [&](std::uint32_t j, const Vec3& shift) {
    if (near_box(b.centres[j] + shift, r + b.radii[j], lo, hi)) out.emplace_back(j, std::lround(shift.x() / b.X), std::lround(shift.y() / b.Y));
  });
  return out;
}

struct ClassCase {
  double X, Y;      // period, in units of r_max
  double spread;    // r_max / r_min
  int classes;
};

class SizeClasses : public ::testing::TestWithParam<ClassCase> {};

TEST_P(SizeClasses, FindEveryImageInTheSingleGridsOrder) {
  const auto [X, Y, spread, classes] = GetParam();
  const double r_max = 1.0, Z = 12;
  const auto b = random_bed(7, 1500, X, Y, Z, r_max, spread);
  SizeClassGrid g(X, Y, 0, Z, r_max, b.radii, classes);
  CellGrid single(X, Y, 0, Z, contact_cell_edge(r_max), b.radii.size());
  for (std::uint32_t i = 0; i < b.centres.size(); ++i) {
    g.insert(i, b.centres[i], b.radii[i]);
    single.insert(i, b.centres[i]);
  }
  RandomStream rng(11, Stream::rearrangement);
  for (int q = 0; q < 300; ++q) {
    // Boxes from a point to a few diameters, some across the periodic faces and corners.
    const Vec3 lo(X * (1.4 * rng.uniform() - 0.2), Y * (1.4 * rng.uniform() - 0.2), Z * (1.2 * rng.uniform() - 0.15));
    const Vec3 hi = lo + Vec3(4 * rng.uniform() * rng.uniform(), 4 * rng.uniform() * rng.uniform(), 3 * rng.uniform());
    const double r = r_max * std::pow(spread, -rng.uniform());
    const auto found = from_classes(g, b, lo, hi, r);
    const std::set<Image> unique(found.begin(), found.end());
    ASSERT_EQ(unique.size(), found.size()) << "an image reported twice, query " << q;
    ASSERT_EQ(unique, brute_force(b, lo, hi, r)) << "query " << q;
    ASSERT_EQ(found, from_single(single, b, lo, hi, r, r_max)) << "order differs from the single grid, query " << q;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, SizeClasses,
                         ::testing::Values(ClassCase{30, 30, 13, 2}, ClassCase{30, 30, 13, 3}, ClassCase{30, 24, 60, 3},
                                           ClassCase{25, 30, 1.5, 3},  // every radius in class 0: one class made
                                           ClassCase{4.1, 4.1, 13, 3},  // two largest diameters wide: two cells, images of images
                                           ClassCase{2.5, 7, 13, 2}));  // a period of one cell of the single grid

TEST(SizeClasses, ChoosesClassesByTheRatioOfRadii) {
  auto classes = [](double spread) {
    std::vector<double> radii(10000, 1.0 / spread);
    radii[0] = 1.0;
    return SizeClassGrid::classes_for(20, 20, 0, 20, 1.0, radii);  // 73 000 cells for three classes
  };
  EXPECT_EQ(classes(1.0), 1);
  EXPECT_EQ(classes(7.9), 1);
  EXPECT_EQ(classes(8.1), 2);
  EXPECT_EQ(classes(31), 2);
  EXPECT_EQ(classes(33), 3);
  EXPECT_EQ(classes(1000), 3);
  // Two spheres cannot pay for the cells of three classes in a large domain, asked for or not.
  EXPECT_EQ(SizeClassGrid::classes_for(1e3, 1e3, 0, 1e3, 1.0, {1.0, 1e-3}), 1);
  EXPECT_EQ(SizeClassGrid::classes_for(1e3, 1e3, 0, 1e3, 1.0, {1.0, 1e-3}, 3), 1);
  std::vector<double> radii(10000, 1.0);
  EXPECT_EQ(SizeClassGrid::classes_for(20, 20, 0, 20, 1.0, radii, 3), 3);  // asked for: equal radii too
  EXPECT_EQ(SizeClassGrid::classes_for(20, 20, 0, 20, 1.0, radii, 8), 3);  // 8^3 times the cells: too many
  EXPECT_THROW(SizeClassGrid::classes_for(20, 20, 0, 20, 1.0, radii, 9), std::invalid_argument);
  EXPECT_THROW(SizeClassGrid::classes_for(20, 20, 0, 20, 1.0, radii, -1), std::invalid_argument);
}

// A few tiny spheres in the last class: its cells follow the class's bound, not its tiny radii, so
// the grid stays as small as classes_for counted (with cells as wide as the tiny diameters this
// domain would need 10^10 of them).
TEST(SizeClasses, TinySpheresInTheLastClassAskForNoMoreCells) {
  std::vector<double> radii(2000, 1.0);
  for (int i = 0; i < 5; ++i) radii[static_cast<std::size_t>(i)] = 1e-3;
  const int k = SizeClassGrid::classes_for(30, 30, 0, 30, 1.0, radii, 3);
  EXPECT_EQ(k, 2);  // 3 would be 73 times the single grid's cells: more than 16 a sphere
  SizeClassGrid g(30, 30, 0, 30, 1.0, radii, k);
  EXPECT_EQ(g.classes(), 2u);
  g.insert(0, Vec3(1, 1, 1), 1e-3);
  int found = 0;
  g.for_each_near(Vec3(1, 1, 1), Vec3(1, 1, 1), 1e-3, [&](std::uint32_t j, const Vec3&, double, std::uint64_t) { found += j == 0; });
  EXPECT_EQ(found, 1);
}

// A sphere shrunk on lock-up is held with the radius it was registered with, in the class of the
// radius the grid was made for.
TEST(SizeClasses, AShrunkSphereIsReportedWithItsOwnRadius) {
  SizeClassGrid g(10, 10, 0, 10, 1.0, {1.0, 0.2}, 2);
  g.insert(0, Vec3(2, 2, 1), 0.9);
  g.insert(1, Vec3(3, 2, 1), 0.2 * 0.9 * 0.9);
  std::vector<std::pair<std::uint32_t, double>> seen;
  g.for_each_near(Vec3(2.5, 2, 1), Vec3(2.5, 2, 1), 0.5, [&](std::uint32_t j, const Vec3& c, double radius, std::uint64_t) {
    EXPECT_EQ(c, j == 0 ? Vec3(2, 2, 1) : Vec3(3, 2, 1));
    seen.emplace_back(j, radius);
  });
  std::sort(seen.begin(), seen.end());
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].second, 0.9);
  EXPECT_EQ(seen[1].second, 0.2 * 0.9 * 0.9);
}

// Columns are kept sorted by height whatever the order the heights come in: a query low in a tall
// column finds what lies there and nothing far above it.
TEST(SizeClasses, ALowQueryInATallColumnFindsOnlyWhatIsNearIt) {
  const std::size_t n = 50;
  SizeClassGrid g(4.1, 4.1, 0, 100, 1.0, std::vector<double>(n, 1.0), 1);
  for (std::uint32_t i = 0; i < n; ++i) g.insert(i, Vec3(1, 1, 2.0 * static_cast<double>((i * 17) % n)), 1.0);  // heights out of order
  std::vector<double> heights;
  g.for_each_near(Vec3(1, 1, 40), Vec3(1, 1, 40), 1.0, [&](std::uint32_t, const Vec3& c, double, std::uint64_t) {
    if (c.x() == 1 && c.y() == 1) heights.push_back(c.z());
  });
  std::sort(heights.begin(), heights.end());
  EXPECT_EQ(heights, (std::vector<double>{38, 40, 42}));
}

TEST(SizeClasses, HighestContactBoundsEveryFallingContact) {
  const double X = 20, Y = 20, Z = 10;
  const auto b = random_bed(3, 400, X, Y, Z, 1.0, 20);
  SizeClassGrid g(X, Y, 0, Z, 1.0, b.radii, 3);
  for (std::uint32_t i = 0; i < b.centres.size(); ++i) g.insert(i, b.centres[i], b.radii[i]);
  RandomStream rng(5, Stream::rearrangement);
  for (int q = 0; q < 200; ++q) {
    const double x = X * rng.uniform(), y = Y * rng.uniform(), r = 0.05 + rng.uniform();
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < b.centres.size(); ++j)
      for (long kx = -1; kx <= 1; ++kx)
        for (long ky = -1; ky <= 1; ++ky) {
          const Vec3 c = b.centres[j] + Vec3(kx * X, ky * Y, 0);
          const double h2 = (c.head<2>() - Vec3(x, y, 0).head<2>()).squaredNorm(), reach = r + b.radii[j];
          if (h2 < reach * reach) top = std::max(top, c.z() + std::sqrt(reach * reach - h2));
        }
    EXPECT_GE(g.highest_contact(x, y, r), top) << "query " << q;
  }
}

TEST(SizeClasses, RejectsBadInput) {
  EXPECT_THROW(SizeClassGrid(10, 10, 0, 10, 1.0, {0.5, 1.5}, 2), std::invalid_argument);  // a radius above r_max
  EXPECT_THROW(SizeClassGrid(10, 10, 0, 10, 0.0, {}, 1), std::invalid_argument);
  EXPECT_THROW(SizeClassGrid(10, 10, 0, 10, 1.0, {1.0}, 0), std::invalid_argument);
  SizeClassGrid g(10, 10, 0, 10, 1.0, {1.0, 0.1, 0.1}, 3);
  g.insert(1, Vec3(1, 1, 1), 0.1);
  EXPECT_THROW(g.insert(0, Vec3(2, 2, 2), 1.0), std::logic_error);  // out of order: the order within a cell would break
  EXPECT_THROW(g.insert(1, Vec3(2, 2, 2), 0.1), std::logic_error);
  EXPECT_THROW(g.insert(3, Vec3(2, 2, 2), 0.1), std::out_of_range);
}

TEST(SizeClasses, AnEmptyGridFindsNothing) {
  SizeClassGrid g(10, 10, 0, 10, 1.0, {}, 3);
  EXPECT_EQ(g.classes(), 1u);
  int calls = 0;
  g.for_each_near(Vec3(0, 0, 0), Vec3(10, 10, 10), 1.0, [&](std::uint32_t, const Vec3&, double, std::uint64_t) { ++calls; });
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(g.highest_contact(5, 5, 1), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace porepack::packer
