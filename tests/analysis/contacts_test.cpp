// Contacts and coordination numbers on configurations with known answers, and against brute force.
#include <gtest/gtest.h>

#include "analysis/contacts.hpp"
#include "packer/cell_grid.hpp"
#include "packer/random_stream.hpp"

namespace porepack::analysis {
namespace {

using packer::CellGrid;
using packer::Packing;
using packer::Vec3;

Packing make(double X, double Y, std::vector<packer::Sphere> s) {
  Packing p;
  p.domain = {X, Y, 10};
  p.spheres = std::move(s);
  return p;
}

Contacts contacts_of(const Packing& p, double tol = 1e-6) { return find_contacts(p, tol); }

TEST(Contacts, TwoTouchingSpheres) {
  const auto p = make(10, 10, {{Vec3(2, 2, 2), 1}, {Vec3(4, 2, 2), 1}});
  const auto c = contacts_of(p);
  EXPECT_EQ(c.pairs, 1u);
  EXPECT_EQ(c.count[0], 1u);
  EXPECT_EQ(c.count[1], 1u);
  EXPECT_EQ(c.overlapping_pairs, 0u);
  EXPECT_NEAR(c.max_overlap_relative, 0.0, 1e-15);
}

TEST(Contacts, ToleranceDecidesAGap) {
  const auto p = make(10, 10, {{Vec3(2, 2, 2), 1}, {Vec3(4.001, 2, 2), 1}});  // gap 5e-4 of the radii sum
  EXPECT_EQ(contacts_of(p, 1e-6).pairs, 0u);
  EXPECT_EQ(contacts_of(p, 1e-3).pairs, 1u);
}

TEST(Contacts, OverlapIsMeasuredRelativeToTheRadiiSum) {
  const auto p = make(10, 10, {{Vec3(2, 2, 2), 1}, {Vec3(3.8, 2, 2), 1}});
  const auto c = contacts_of(p);
  EXPECT_EQ(c.overlapping_pairs, 1u);
  EXPECT_NEAR(c.max_overlap_relative, 0.1, 1e-12);
}

TEST(Contacts, CoincidentCentresAreAFullOverlap) {
  const auto p = make(10, 10, {{Vec3(2, 2, 2), 1}, {Vec3(2, 2, 2), 0.5}});
  EXPECT_NEAR(contacts_of(p).max_overlap_relative, 1.0, 1e-15);
}

TEST(Contacts, TouchingAcrossThePeriodicCorner) {
  // Centres at (0.5, 0.5) and (X - 0.5, Y - 0.5): sqrt(2) apart across the corner, radii sum sqrt(2).
  const double r = std::sqrt(2.0) / 2;
  const auto p = make(5, 5, {{Vec3(0.5, 0.5, 3), r}, {Vec3(4.5, 4.5, 3), r}});
  const auto c = contacts_of(p);
  EXPECT_EQ(c.pairs, 1u);
  EXPECT_NEAR(c.max_overlap_relative, 0.0, 1e-12);
}

TEST(Contacts, SimpleCubicLatticeHasSixEach) {
  Packing p;
  p.domain = {4, 4, 4};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) p.spheres.push_back({Vec3(i + 0.5, j + 0.5, k + 0.5), 0.5});
  const auto c = contacts_of(p);
  for (std::size_t i = 0; i < p.spheres.size(); ++i) {
    const int k = static_cast<int>(p.spheres[i].centre.z());
    EXPECT_EQ(c.count[i], k == 1 ? 6u : 5u);  // the bottom and top layers lack one neighbour
    EXPECT_EQ(c.on_floor[i], k == 0 ? 1 : 0);
  }
  const auto coord = coordination(p, c, {1.0, 2.0}, {0.4, 0.6});
  EXPECT_EQ(coord.spheres, 16u);
  EXPECT_DOUBLE_EQ(coord.mean, 6.0);
  EXPECT_EQ(coord.histogram[6], 16u);
  ASSERT_EQ(coord.by_radius.size(), 1u);
  EXPECT_EQ(coord.by_radius[0].spheres, 16u);
}

TEST(Contacts, NarrowPeriodCountsEachImageContact) {
  // A row of spheres along x with period exactly one diameter: each touches its own images left and right.
  const auto p = make(2, 10, {{Vec3(1, 5, 5), 1}});
  const auto c = contacts_of(p);
  EXPECT_EQ(c.count[0], 2u);
  EXPECT_EQ(c.pairs, 1u);
}

TEST(Contacts, AgreesWithBruteForceOnRandomSpheres) {
  packer::RandomStream rng(3, packer::Stream::positions);
  Packing p;
  p.domain = {6, 5, 6};
  for (int i = 0; i < 400; ++i)
    p.spheres.push_back({Vec3(6 * rng.uniform(), 5 * rng.uniform(), 6 * rng.uniform()), 0.2 + 0.3 * rng.uniform()});
  const auto c = contacts_of(p, 0.0);
  std::vector<std::uint32_t> expected(p.spheres.size(), 0);
  for (std::size_t i = 0; i < p.spheres.size(); ++i)
    for (std::size_t j = i + 1; j < p.spheres.size(); ++j)
      for (int kx = -1; kx <= 1; ++kx)
        for (int ky = -1; ky <= 1; ++ky) {
          const Vec3 d = p.spheres[j].centre + Vec3(6.0 * kx, 5.0 * ky, 0) - p.spheres[i].centre;
          if (d.norm() <= p.spheres[i].radius + p.spheres[j].radius) ++expected[i], ++expected[j];
        }
  EXPECT_EQ(c.count, expected);
}

TEST(RadiusClasses, DefaultEdgesAreThePapersClasses) {
  const auto e = default_radius_class_edges(0.25, 0.12, 0.41);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_NEAR(e[0], 0.05, 1e-12);
  EXPECT_NEAR(e[1], 0.15, 1e-12);
  EXPECT_NEAR(e[2], 0.25, 1e-12);
  EXPECT_NEAR(e[4], 0.45, 1e-12);
}

}  // namespace
}  // namespace porepack::analysis
