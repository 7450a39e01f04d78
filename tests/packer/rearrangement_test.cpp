// The rearrangement as a whole: overlap-free, every sphere stable under its rule, reproducible. The hard
// cases (wide sizes, coincident centres, periodic corners) are in tests/hard.
#include <cmath>
#include <map>
#include <string>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "analysis/contacts.hpp"
#include "analysis/porosity.hpp"
#include "packer/cell_grid.hpp"
#include "packer/initial_placement.hpp"
#include "packer/rearrangement.hpp"
#include "packing_checks.hpp"

namespace porepack::packer {
namespace {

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

// Spheres settled on threads ahead of their turn give the one thread's packing bit for bit, with the same counts,
// on scenes whose spheres are kicked, shrink, bridge, rest in saddles and stop early (I = 1), in a domain wide
// enough that most settlings ahead stand and in one so narrow that many are made again. (Narrower still, the
// spheres are settled one at a time from the start.)
TEST(Rearrangement, AnyNumberOfThreadsGivesTheSamePacking) {
  struct Case {
    const char* name;
    double sigma, width, phi0;
    int count, ns, index;
  };
  const Case cases[] = {{"sigma 0.5, rcp-like", 0.5, 40, 0.45, 3000, 5, 5},
                        {"sigma 0.5, I = 1 of 5", 0.5, 40, 0.5, 3000, 5, 1},
                        {"uniform, phi_0 = 0.3, narrow", 0.0, 21, 0.3, 2000, 3, 2},  // just wide enough to settle ahead
                        {"sigma 0.8, saddles", 0.8, 30, 0.45, 2000, 3, 3}};
  std::map<std::string, std::uint64_t> rules;
  std::uint64_t kicks = 0, shrinks = 0, stopped = 0, again = 0;
  for (const auto& c : cases) {
    const SizeDistribution sizes(LognormalSizes{1.0, c.sigma, 0.005});
    const PlacementSpec place{c.width, c.width, std::nullopt, static_cast<std::uint64_t>(c.count), c.phi0, 17};
    auto spec = spec_for(1.0);
    spec.stable_sites = c.ns;
    spec.porosity_index = c.index;
    std::vector<Packing> packed;
    std::vector<RearrangementStats> stats;
    for (int threads : {1, 2, 3}) {
      spec.threads = threads;
      packed.push_back(place_initial(place, sizes));
      stats.push_back(rearrange(packed.back(), spec));
      EXPECT_EQ(stats.back().threads, static_cast<std::uint64_t>(threads));
    }
    for (std::size_t t = 1; t < packed.size(); ++t) {
      ASSERT_EQ(packed[t].spheres.size(), packed[0].spheres.size()) << c.name;
      for (std::size_t i = 0; i < packed[0].spheres.size(); ++i) {
        ASSERT_EQ(packed[t].spheres[i].centre, packed[0].spheres[i].centre) << c.name << ", " << t + 1 << " threads, sphere " << i;
        ASSERT_EQ(packed[t].spheres[i].radius, packed[0].spheres[i].radius) << c.name << ", sphere " << i;
      }
      EXPECT_EQ(stats[t].registered, stats[0].registered) << c.name;
      EXPECT_EQ(stats[t].moves, stats[0].moves) << c.name;
      EXPECT_EQ(stats[t].kicks, stats[0].kicks) << c.name;
      EXPECT_EQ(stats[t].shrinks, stats[0].shrinks) << c.name;
      EXPECT_EQ(stats[t].sites_found, stats[0].sites_found) << c.name;
      EXPECT_EQ(stats[t].stopped_descents, stats[0].stopped_descents) << c.name;
      EXPECT_EQ(stats[t].total.lateral_rms, stats[0].total.lateral_rms) << c.name;
      again += stats[t].settled_again;
      if (c.width < 30) {
        EXPECT_GT(stats[t].settled_again, static_cast<std::uint64_t>(c.count / 20)) << c.name;
      }
    }
    EXPECT_EQ(stats[0].settled_again, 0u);
    for (const auto& [rule, n] : stats[0].registered) rules[rule] += n;
    kicks += stats[0].kicks, shrinks += stats[0].shrinks, stopped += stats[0].stopped_descents;
  }
  // What the cases exercise.
  EXPECT_GT(kicks, 0u);
  EXPECT_GT(shrinks, 0u);
  EXPECT_GT(stopped, 0u);
  EXPECT_GT(rules["bridge"], 0u);
  EXPECT_GT(rules["saddle"], 0u);
  EXPECT_GT(again, 0u);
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
  spec = spec_for(1.0);
  spec.threads = -1;
  EXPECT_THROW(rearrange(p, spec), std::invalid_argument);
  for (int classes : {-1, 9}) {
    spec = spec_for(1.0);
    spec.size_classes = classes;
    EXPECT_THROW(rearrange(p, spec), std::invalid_argument) << classes;
  }
}

}  // namespace
}  // namespace porepack::packer
