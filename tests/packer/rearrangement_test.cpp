// The rearrangement as a whole: overlap-free, every sphere stable under its rule, reproducible, and
// the hard cases of the issue terminate with valid packings.
#include <cmath>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "analysis/contacts.hpp"
#include "analysis/porosity.hpp"
#include "packer/cell_grid.hpp"
#include "packer/initial_placement.hpp"
#include "packer/rearrangement.hpp"

namespace porepack::packer {
namespace {

RearrangementSpec spec_for(double r_o) {
  RearrangementSpec s;
  s.max_step = r_o;
  s.small_radius = 0.2 * r_o;
  return s;
}

// Overlap-free, finite, on or above the floor, every sphere's rule holds.
void expect_valid(const Packing& p, const std::vector<SupportKind>& kinds, const RearrangementSpec& spec,
                  const RearrangementStats& stats) {
  ASSERT_EQ(kinds.size(), p.spheres.size());
  for (const auto& s : p.spheres) {
    ASSERT_TRUE(std::isfinite(s.centre.x()) && std::isfinite(s.centre.y()) && std::isfinite(s.centre.z()) && std::isfinite(s.radius));
    ASSERT_GE(s.centre.x(), 0);
    ASSERT_LT(s.centre.x(), p.domain.size_x);
    ASSERT_GE(s.centre.y(), 0);
    ASSERT_LT(s.centre.y(), p.domain.size_y);
  }
  const auto contacts = analysis::find_contacts(p, 0.0);
  EXPECT_LE(contacts.max_overlap_relative, 1e-9);
  EXPECT_LE(contacts.max_floor_penetration_relative, 1e-9);
  EXPECT_TRUE(unstable_spheres(p, kinds, StabilityRules{spec.small_radius, spec.bridging}).empty());
  EXPECT_EQ(stats.stability_violations, 0u);
  EXPECT_EQ(stats.removed, 0u);
  for (auto k : kinds) ASSERT_NE(k, SupportKind::none);
}

struct Case {
  const char* name;
  double sigma, phi0, width;  // width in largest diameters (0: 12 mean diameters)
  std::uint64_t count;
};

class HardCases : public ::testing::TestWithParam<Case> {};

TEST_P(HardCases, TerminateWithValidPackings) {
  const auto c = GetParam();
  const SizeDistribution sizes(LognormalSizes{1.0, c.sigma, 0.005});
  const double width = c.width > 0 ? c.width * 2 * sizes.max_radius() : 12 * 2 * sizes.moment(1);
  auto p = place_initial({width, width, std::nullopt, c.count, c.phi0, 3}, sizes);
  auto spec = spec_for(1.0);
  std::vector<SupportKind> kinds;
  const auto stats = rearrange(p, spec, &kinds);
  expect_valid(p, kinds, spec, stats);
}

INSTANTIATE_TEST_SUITE_P(Issue, HardCases,
                         ::testing::Values(Case{"uniform", 0.0, 0.45, 0, 1500}, Case{"wide_sigma_1", 1.0, 0.45, 0, 1500},
                                           Case{"low_phi0_0_30", 0.3, 0.30, 0, 1500},
                                           Case{"two_diameters_wide", 0.3, 0.45, 2.0, 300},
                                           Case{"one_diameter_wide", 0.0, 0.45, 1.0, 100}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Rearrangement, AllSpheresStartingAtOnePoint) {
  const SizeDistribution sizes(LognormalSizes{1.0, 0.3, 0.005});
  auto p = place_initial({10, 10, std::nullopt, 300, 0.45, 1}, sizes);
  for (auto& s : p.spheres) s.centre = Vec3(5, 5, 4);  // coincident centres: no overlap direction
  auto spec = spec_for(1.0);
  std::vector<SupportKind> kinds;
  const auto stats = rearrange(p, spec, &kinds);
  expect_valid(p, kinds, spec, stats);
}

TEST(Rearrangement, SpheresExactlyOnThePeriodicCorner) {
  const SizeDistribution sizes(LognormalSizes{1.0, 0.0, 0.005});
  auto p = place_initial({8, 8, std::nullopt, 200, 0.45, 2}, sizes);
  for (std::size_t i = 0; i < 40; ++i) p.spheres[i].centre.head<2>() << (i % 2 ? 0.0 : 8.0), (i % 3 ? 0.0 : 8.0);
  auto spec = spec_for(1.0);
  std::vector<SupportKind> kinds;
  const auto stats = rearrange(p, spec, &kinds);
  expect_valid(p, kinds, spec, stats);
}

TEST(Rearrangement, SameSpecSamePackingBitForBit) {
  const SizeDistribution sizes(LognormalSizes{1.0, 0.5, 0.005});
  const PlacementSpec place{12, 12, std::nullopt, 800, 0.4, 9};
  auto spec = spec_for(1.0);
  spec.stable_sites = spec.porosity_index = 3;
  auto a = place_initial(place, sizes), b = place_initial(place, sizes);
  rearrange(a, spec);
  rearrange(b, spec);
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    ASSERT_EQ(a.spheres[i].centre, b.spheres[i].centre) << i;
    ASSERT_EQ(a.spheres[i].radius, b.spheres[i].radius) << i;
  }
}

// Stopping the descents that fall below the I-th highest site found is exact: the same packing as
// running every descent to its end, for the loosest setting and for an I inside the range.
TEST(Rearrangement, StoppingHopelessDescentsGivesTheSamePacking) {
  const SizeDistribution sizes(LognormalSizes{1.0, 0.5, 0.005});
  const PlacementSpec place{12, 12, std::nullopt, 600, 0.5, 13};
  for (const auto& [ns, index] : {std::pair{10, 1}, std::pair{10, 4}}) {
    auto spec = spec_for(1.0);
    spec.stable_sites = ns;
    spec.porosity_index = index;
    auto full = place_initial(place, sizes), stopped = full;
    spec.stop_early = false;
    const auto full_stats = rearrange(full, spec);
    spec.stop_early = true;
    const auto stopped_stats = rearrange(stopped, spec);
    EXPECT_EQ(full_stats.stopped_descents, 0u);
    EXPECT_GT(stopped_stats.stopped_descents, 0u) << "I = " << index;
    ASSERT_EQ(full.spheres.size(), stopped.spheres.size());
    for (std::size_t i = 0; i < full.spheres.size(); ++i) {
      ASSERT_EQ(full.spheres[i].centre, stopped.spheres[i].centre) << "I = " << index << ", sphere " << i;
      ASSERT_EQ(full.spheres[i].radius, stopped.spheres[i].radius) << i;
    }
  }
}

// The size classes change only where the neighbours are looked up, never the packing: a wide
// distribution, and one in a domain two largest diameters wide (images of images).
TEST(Rearrangement, SizeClassesGiveTheSamePacking) {
  for (const auto& [sigma, width] : {std::pair{0.8, 14.0}, std::pair{0.5, 2 * 2 * std::exp(2.576 * 0.5)}}) {
    const SizeDistribution sizes(LognormalSizes{1.0, sigma, 0.005});
    const PlacementSpec place{width, width, std::nullopt, 500, 0.5, 21};
    auto spec = spec_for(1.0);
    spec.stable_sites = 5;
    spec.porosity_index = 5;
    std::vector<Packing> packed;
    for (int classes : {1, 2, 3}) {
      spec.size_classes = classes;
      packed.push_back(place_initial(place, sizes));
      EXPECT_EQ(rearrange(packed.back(), spec).size_classes, static_cast<std::uint64_t>(classes)) << "sigma " << sigma;
    }
    for (std::size_t c = 1; c < packed.size(); ++c) {
      ASSERT_EQ(packed[c].spheres.size(), packed[0].spheres.size());
      for (std::size_t i = 0; i < packed[0].spheres.size(); ++i) {
        ASSERT_EQ(packed[c].spheres[i].centre, packed[0].spheres[i].centre) << "sigma " << sigma << ", " << c + 1 << " classes, sphere " << i;
        ASSERT_EQ(packed[c].spheres[i].radius, packed[0].spheres[i].radius);
      }
    }
  }
}

TEST(Rearrangement, HigherPorosityIndexPacksDenser) {
  const SizeDistribution sizes(LognormalSizes{1.0, 0.0, 0.005});
  auto porosity = [&](int ns, int index) {
    auto p = place_initial({16, 16, std::nullopt, 4000, 0.45, 4}, sizes);
    auto spec = spec_for(1.0);
    spec.stable_sites = ns;
    spec.porosity_index = index;
    spec.site_spread = 1.0;
    rearrange(p, spec);
    double top = 0;
    for (const auto& s : p.spheres) top = std::max(top, s.centre.z() + s.radius);
    return analysis::slab_porosity(p, {6.0, top - 6.0});
  };
  const double loose = porosity(5, 1), dense = porosity(5, 5);
  EXPECT_GT(loose - dense, 0.01) << "I = 1 (highest of 5 sites) " << loose << ", I = 5 (lowest) " << dense;
}

TEST(Rearrangement, SettlesLowerThanItStarted) {
  // phi_0 = 0.5 starts looser than any packing: the depth decreases (Sec. III.A) and nothing overlaps.
  const SizeDistribution sizes(LognormalSizes{1.0, 0.3, 0.005});
  auto p = place_initial({10, 10, std::nullopt, 1000, 0.5, 5}, sizes);
  const double z0 = p.domain.height;
  auto spec = spec_for(1.0);
  std::vector<SupportKind> kinds;
  const auto stats = rearrange(p, spec, &kinds);
  double top = 0;
  for (const auto& s : p.spheres) top = std::max(top, s.centre.z() + s.radius);
  EXPECT_LT(top, z0);
  EXPECT_EQ(stats.shrunk_spheres, 0u);
  expect_valid(p, kinds, spec, stats);
}

TEST(Rearrangement, RejectsBadControls) {
  Packing p;
  auto spec = spec_for(1.0);
  spec.porosity_index = 2;
  EXPECT_THROW(rearrange(p, spec), std::invalid_argument);
  spec = spec_for(1.0);
  spec.max_step = 0;
  EXPECT_THROW(rearrange(p, spec), std::invalid_argument);
  for (int classes : {-1, 9}) {
    spec = spec_for(1.0);
    spec.size_classes = classes;
    EXPECT_THROW(rearrange(p, spec), std::invalid_argument) << classes;
  }
}

}  // namespace
}  // namespace porepack::packer
