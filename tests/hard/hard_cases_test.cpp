// The hard cases (issue 15, `ctest -L hard`): wide sizes, extreme initial porosity, coincident centres, spheres on
// the periodic corner, touching and near-touching lattices, a domain narrower than a sphere, one and two spheres,
// huge and tiny correlation lengths, runaway move counts. Each ends, in bounded time, with a valid packing (no
// NaN, no overlap, every rule holding) or with a clear refusal that names the key; none hangs or crashes.
// The scene-level cases go through fuzz::pack_scene, the same path and checks as the fuzzer's.
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../packer/packing_checks.hpp"
#include "fuzz/targets.hpp"
#include "packer/initial_placement.hpp"
#include "packer/rearrangement.hpp"

namespace porepack::packer {
namespace {

using ::testing::HasSubstr;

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

// The sanitizers (the debug preset) make a move about 20 times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 20;
#else
constexpr double kSlowdown = 1;
#endif

// A scene packed through the libraries, within `seconds` (of a release build).
fuzz::PackOutcome pack_within(const std::string& toml, double seconds) {
  seconds *= kSlowdown;
  const auto start = std::chrono::steady_clock::now();
  fuzz::PackOutcome out;
  EXPECT_NO_THROW(out = fuzz::pack_scene(toml)) << toml;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), seconds) << toml;
  return out;
}

std::string random_scene(const std::string& sizes, const std::string& packing, const std::string& more = "") {
  return fmt::format("[domain]\nsize = [6e-3, 6e-3]\n[sizes]\nmedian_radius = 2.5e-4\n{}\n[packing]\n{}\n{}", sizes, packing, more);
}

// 1500 spheres at sigma = 1 (rcp) in a 12 mm period, with `more` sections.
std::string sigma_one_scene(const std::string& more = "") {
  return "[domain]\nsize = [1.2e-2, 1.2e-2]\n[sizes]\nmedian_radius = 2.5e-4\nsigma = 1.0\n[packing]\ncount = 1500\npreset = \"rcp\"\n" + more +
         "[analysis]\nmargin = 0.5\n";
}

TEST(HardScenes, WideSizesSigmaOne) {
  // The largest spheres (6.6 mm) are half the period and 170 times the smallest.
  const auto out = pack_within(sigma_one_scene(), 60);
  EXPECT_EQ(out.refusal, "");
  EXPECT_GT(out.spheres, 1490u);
}

TEST(HardScenes, InitialPorosityAtBothEndsOfItsRange) {
  for (const char* phi0 : {"0.01", "0.99"}) {
    const auto out = pack_within(random_scene("sigma = 0.3", fmt::format("count = 300\ninitial_porosity = {}", phi0), "[analysis]\nmargin = 1\n"), 60);
    EXPECT_EQ(out.refusal, "") << phi0;
    EXPECT_EQ(out.spheres, 300u) << phi0;
  }
}

TEST(HardScenes, OneAndTwoSpheres) {
  for (const char* count : {"1", "2"}) {
    const auto out = pack_within(random_scene("sigma = 0.3", fmt::format("count = {}", count), "[analysis]\nmargin = 0\n"), 5);
    EXPECT_EQ(out.refusal, "") << count;
    EXPECT_EQ(out.spheres, std::stoul(count));
  }
  // With the default margin their bulk window is empty: refused, with what would fit.
  EXPECT_THAT(pack_within(random_scene("sigma = 0.3", "count = 2"), 5).refusal, HasSubstr("lower [analysis] margin"));
}

TEST(HardScenes, ADomainNarrowerThanASphereIsRefused) {
  const auto out = pack_within("[domain]\nsize = [1e-4, 1e-4]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\ncount = 5\n", 5);
  EXPECT_THAT(out.refusal, HasSubstr("wider than the lateral period"));
  EXPECT_THAT(out.refusal, HasSubstr("[domain] size"));
}

TEST(HardScenes, ADomainExactlyOneSphereWide) {
  const auto out = pack_within(
      "[domain]\nsize = [2e-4, 2e-4]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\ncount = 20\n[analysis]\nmargin = 1\n", 10);
  EXPECT_EQ(out.refusal, "");
  EXPECT_EQ(out.spheres, 20u);
}

TEST(HardScenes, TouchingAndNearlyTouchingLattices) {
  const std::pair<const char*, double> kinds[] = {{"sc", std::numbers::pi / 6},
                                                  {"bcc", std::sqrt(3.0) * std::numbers::pi / 8},
                                                  {"fcc", std::sqrt(2.0) * std::numbers::pi / 6}};
  for (const auto& [kind, touching] : kinds) {
    for (const double c : {touching, touching * (1 - 1e-12), touching * (1 - 1e-9)}) {
      const auto out = pack_within(fmt::format("[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"{}\"\n"
                                               "solid_fraction = {}\nlattice_cells = [2, 2, 2]\n",
                                               kind, c),
                                   5);
      EXPECT_EQ(out.refusal, "") << kind << " " << c;
    }
    // Beyond touching the spheres would overlap: refused with the limit.
    EXPECT_THAT(pack_within(fmt::format("[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"{}\"\n"
                                        "solid_fraction = {}\n",
                                        kind, touching * (1 + 1e-9)),
                            5)
                    .refusal,
                HasSubstr("solid_fraction"))
        << kind;
  }
}

TEST(HardScenes, HugeCorrelationLengthsAreRefusedBeforeTheWork) {
  const auto out = pack_within(random_scene("sigma = 0.3", "count = 300", "[correlation]\nlengths = [10.0, 10.0, 1e-3]\n"), 2);
  EXPECT_THAT(out.refusal, HasSubstr("[correlation] lengths"));
  EXPECT_THAT(out.refusal, HasSubstr("minutes on one core"));
  const auto deep = pack_within(random_scene("sigma = 0.3", "count = 300", "[correlation]\nlengths = [1e-3, 1e-3, 0.2]\n"), 10);
  EXPECT_THAT(deep.refusal, HasSubstr("l_cz = 0.2 m"));
}

TEST(HardScenes, TinyCorrelationLengths) {
  const auto out = pack_within(random_scene("sigma = 0.3", "count = 300", "[correlation]\nlengths = [1e-9, 1e-9, 1e-9]\n[analysis]\nmargin = 1\n"), 20);
  EXPECT_EQ(out.refusal, "");
  EXPECT_EQ(out.spheres, 300u);
}

// Issue 17's even_solid placement (the default) at its extremes: sigma = 1 puts centres 10^4 times denser in the
// smallest spheres' patches than in the largest's; one or two spheres leave its depth pilot nothing to measure.
TEST(HardScenes, EvenSolidPlacementAtWideSizesAndTinyCounts) {
  const auto wide = pack_within(sigma_one_scene("[correlation]\nlengths = [3e-3, 3e-3, 3e-3]\n"), 60);
  EXPECT_EQ(wide.refusal, "");
  EXPECT_GT(wide.spheres, 1490u);
  for (const char* count : {"1", "2"}) {
    const auto out = pack_within(random_scene("sigma = 0.5", fmt::format("count = {}", count), "[correlation]\nlengths = [1e-3, 1e-3, 1e-3]\n"
                                              "[analysis]\nmargin = 0\n"), 5);
    EXPECT_EQ(out.refusal, "") << count;
    EXPECT_EQ(out.spheres, std::stoul(count));
  }
}

TEST(HardScenes, RunawayMoveCountsEndWithTheSphereAndTheKeys) {
  // The packing's budget: 10^6 moves and 10^4 a sphere and site.
  const auto out = pack_within(random_scene("sigma = 0.3", "count = 300\nmax_moves = 100000000\nmax_step = 1e-9"), 20);
  EXPECT_THAT(out.refusal, HasSubstr("the packing has taken 4000001 overlap-removal moves"));
  EXPECT_THAT(out.refusal, HasSubstr("lower max_moves or raise max_step"));
  // One sphere's budget, 10^7, where the packing's is larger: a wide domain of 2000 spheres locked in by max_step.
  const auto one = pack_within(
      "[domain]\nsize = [2e-2, 2e-2]\n[sizes]\nmedian_radius = 2.5e-4\n[packing]\ncount = 2000\nmax_moves = 100000000\nmax_step = 1e-9\n", 30);
  EXPECT_THAT(one.refusal, HasSubstr("still overlaps its neighbours after 10000000 overlap-removal moves"));
}

}  // namespace
}  // namespace porepack::packer
