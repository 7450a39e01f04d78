// Porosity on hand-built configurations with known answers.
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "analysis/measurements.hpp"
#include "analysis/porosity.hpp"
#include "common/error.hpp"

namespace porepack::analysis {
namespace {

using packer::Packing;
using packer::Sphere;
using packer::Vec3;
constexpr double pi = std::numbers::pi;

// n x n x m simple cubic lattice of touching spheres of radius r, centres at (i + 1/2) 2r.
Packing cubic_lattice(int n, int m, double r) {
  Packing p;
  p.domain = {n * 2 * r, n * 2 * r, m * 2 * r};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < m; ++k) p.spheres.push_back({Vec3((i + 0.5) * 2 * r, (j + 0.5) * 2 * r, (k + 0.5) * 2 * r), r});
  return p;
}

TEST(SlabVolume, WholeSphereHalfSphereAndCap) {
  const Sphere s{Vec3(0, 0, 5), 2};
  EXPECT_NEAR(slab_solid_volume(s, {0, 10}), 4.0 / 3.0 * pi * 8, 1e-12);
  EXPECT_NEAR(slab_solid_volume(s, {5, 10}), 2.0 / 3.0 * pi * 8, 1e-12);
  // Cap of height h = 1: pi h^2 (3r - h) / 3.
  EXPECT_NEAR(slab_solid_volume(s, {6, 10}), pi * 1 * (6 - 1) / 3, 1e-12);
  EXPECT_EQ(slab_solid_volume(s, {7, 10}), 0.0);   // tangent to the window edge
  EXPECT_EQ(slab_solid_volume(s, {8, 10}), 0.0);   // disjoint
}

TEST(SlabVolume, AdditiveOverAdjacentSlabs) {
  const Sphere s{Vec3(1, 2, 0.3), 0.9};
  const double whole = slab_solid_volume(s, {-1, 2});
  double parts = 0;
  for (double z = -1; z < 2; z += 0.1) parts += slab_solid_volume(s, {z, z + 0.1});
  EXPECT_NEAR(parts, whole, 1e-12);
}

TEST(SlabPorosity, CubicLatticeIsOneMinusPiOverSix) {
  const auto p = cubic_lattice(4, 6, 0.5);
  // Windows on lattice planes, on centre planes, and cutting spheres off-centre: all pi/6.
  for (auto w : {Slab{0, 6}, Slab{1, 5}, Slab{0.5, 4.5}, Slab{1.0, 3.0}}) EXPECT_NEAR(slab_porosity(p, w), 1 - pi / 6, 1e-12);
}

TEST(SlabPorosity, SphereCutByTheWindowEdge) {
  Packing p;
  p.domain = {2, 2, 2};
  p.spheres = {{Vec3(1, 1, 1), 0.5}};
  // Window [1.25, 2]: cap of height 0.25.
  const double cap = pi * 0.25 * 0.25 * (3 * 0.5 - 0.25) / 3;
  EXPECT_NEAR(slab_porosity(p, {1.25, 2}), 1 - cap / (2 * 2 * 0.75), 1e-12);
}

TEST(SlabPorosity, SphereAcrossThePeriodicBoundaryCountsWhole) {
  Packing a, b;
  a.domain = b.domain = {2, 2, 2};
  a.spheres = {{Vec3(1, 1, 1), 0.5}};
  b.spheres = {{Vec3(0, 1.9, 1), 0.5}};  // sticks out across x = 0 and y = 2: its images fill it in
  EXPECT_NEAR(slab_porosity(a, {0, 2}), slab_porosity(b, {0, 2}), 1e-15);
}

TEST(PorosityProfile, CubicLatticeProfileAndSum) {
  const auto p = cubic_lattice(3, 4, 0.5);
  const auto profile = porosity_profile(p, 0.25, 4.0);
  ASSERT_EQ(profile.size(), 16u);
  // A slab [0, 0.25] of a layer of radius-0.5 spheres: cap of height 0.25 per sphere, 9 spheres in 3 x 3.
  const double cap = pi * 0.25 * 0.25 * (1.5 - 0.25) / 3;
  EXPECT_NEAR(profile[0].porosity, 1 - 9 * cap / (9 * 0.25), 1e-12);
  double mean = 0;
  for (const auto& b : profile) mean += (1 - b.porosity) * (b.z_hi - b.z_lo);
  EXPECT_NEAR(mean / 4.0, pi / 6, 1e-12);
  // Symmetric about the centre plane of each layer.
  EXPECT_NEAR(profile[0].porosity, profile[1 * 4 - 1].porosity, 1e-12);
}

TEST(PorosityProfile, NoEmptySlabWhenTheTopIsAMultipleOfTheBin) {
  // 1.1 / 0.1 is 11.000000000000002 in doubles: ceil would add a slab of zero thickness.
  const auto p = cubic_lattice(2, 1, 0.5);
  const auto profile = porosity_profile(p, 0.1, 1.1);
  ASSERT_EQ(profile.size(), 11u);
  for (const auto& b : profile) {
    EXPECT_GT(b.z_hi, b.z_lo);
    EXPECT_TRUE(std::isfinite(b.porosity));
  }
}

TEST(PorosityProfile, LastSlabIsCutAtTheTop) {
  const auto p = cubic_lattice(2, 1, 0.5);
  const auto profile = porosity_profile(p, 0.3, 1.0);
  ASSERT_EQ(profile.size(), 4u);
  EXPECT_NEAR(profile.back().z_hi, 1.0, 1e-15);
  EXPECT_NEAR(profile.back().z_lo, 0.9, 1e-12);
}

// The stationary interior: a lattice is the same everywhere, so its interior is the bulk window; the same lattice
// with every other sphere gone above 10 D has a loose top layer, and the interior ends at the first slab it reaches.
TEST(Interior, ALooseTopLayerEndsTheInterior) {
  const double r = 0.5, d = 1;
  const auto lattice = cubic_lattice(4, 20, r);
  const Slab bulk{3 * d, 20 * d - 3 * d};
  const auto same = stationary_interior(lattice, d, bulk, 20 * d);
  EXPECT_DOUBLE_EQ(same.window.z_lo, bulk.z_lo);
  EXPECT_DOUBLE_EQ(same.window.z_hi, bulk.z_hi);
  EXPECT_NEAR(same.porosity, 1 - pi / 6, 1e-12);
  EXPECT_NEAR(same.reference, 1 - pi / 6, 1e-12);

  Packing loose = lattice;
  std::erase_if(loose.spheres, [&, k = 0](const Sphere& s) mutable { return s.centre.z() > 10 * d && (k++ % 2 == 0); });
  const auto in = stationary_interior(loose, d, bulk, 20 * d);
  EXPECT_DOUBLE_EQ(in.window.z_lo, 3 * d);
  EXPECT_DOUBLE_EQ(in.window.z_hi, 9 * d) << "slabs of 2 D from 3 D: [9, 11] is the first to reach above 10 D";
  EXPECT_NEAR(in.porosity, 1 - pi / 6, 1e-12);
  EXPECT_NEAR(in.top_layer_thickness(), 11 * d, 1e-12);
  EXPECT_GT(in.top_layer_porosity, 1 - pi / 6 + 0.15);
  EXPECT_GT(slab_porosity(loose, bulk), in.porosity + 0.1) << "the bulk window takes in half of the loose layer";
}

// The bulk measures' window: the margins from the spheres' own mean diameter and top, then the interior within them;
// no spheres, or a margin that leaves nothing, give the empty margins themselves.
TEST(Interior, BulkWindowIsTheInteriorWithinTheMargins) {
  const double d = 1;
  auto loose = cubic_lattice(4, 20, 0.5);
  std::erase_if(loose.spheres, [&, k = 0](const Sphere& s) mutable { return s.centre.z() > 10 * d && (k++ % 2 == 0); });
  const auto w = bulk_window(loose, 3);
  EXPECT_DOUBLE_EQ(w.margins.z_lo, 3 * d);
  EXPECT_DOUBLE_EQ(w.margins.z_hi, 17 * d);
  EXPECT_DOUBLE_EQ(w.window.z_hi, 9 * d);
  EXPECT_NEAR(w.porosity, 1 - pi / 6, 1e-12);
  EXPECT_NEAR(w.margins_porosity, slab_porosity(loose, w.margins), 1e-15);
  EXPECT_GT(w.margins_porosity, w.porosity + 0.1);
  const auto thin = bulk_window(loose, 10);
  EXPECT_FALSE(thin.window.thickness() > 0);
  EXPECT_EQ(bulk_window(Packing{}, 3).window.thickness(), 0.0);
}

// measure() refuses a profile of more than kMaxProfileSlabs slabs before it allocates them, naming the key (the pack
// fuzzer's input that ran out of memory: fuzz/corpus/pack/regression-profile-slabs), and takes one at the limit.
TEST(PorosityProfile, MoreSlabsThanAProfileMayHaveNameTheKey) {
  const auto lattice = cubic_lattice(2, 10, 0.5);  // 10 D thick
  AnalysisSpec spec;
  spec.rdf = false;
  spec.margin = 1;
  spec.profile_bin = 10 / kMaxProfileSlabs / 2;
  try {
    measure(lattice, spec, 0.5);
    FAIL() << "accepted";
  } catch (const common::SettingError& e) {
    EXPECT_EQ(e.key(), "profile_bin");
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("more than the 1e+07 a profile may have; give at least 1e-06"));
  }
  spec.profile_bin = 0.01;
  EXPECT_EQ(measure(lattice, spec, 0.5).profile.size(), 1000u);
}

// A packing with no slab in its lower half keeps the bulk window.
TEST(Interior, AThinPackingKeepsTheBulkWindow) {
  const auto lattice = cubic_lattice(4, 6, 0.5);  // one slab, [2.5, 4.5], above the lower half's top 4.25
  const Slab bulk{2.5, 3.5};
  const auto in = stationary_interior(lattice, 1, bulk, 6);
  EXPECT_DOUBLE_EQ(in.window.z_hi, 3.5);
  EXPECT_DOUBLE_EQ(in.reference, in.porosity);
}

}  // namespace
}  // namespace porepack::analysis
