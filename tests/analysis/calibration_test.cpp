// [packing] target_porosity: the porosity index chosen on pilot packings (analysis/calibration.hpp).
#include "analysis/calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"

namespace porepack::analysis {
namespace {
using ::testing::HasSubstr;

// 500 uniform spheres (r = 0.25 mm) a pilot, N_s = 5: pilots at I = 1, 2, 3, 5, each a fraction of a second.
PilotSpec pilots(double target) {
  PilotSpec s;
  s.target_porosity = target;
  s.pilot_count = 500;
  s.rearrangement.stable_sites = 5;
  s.rearrangement.max_step = 2.5e-4;
  s.rearrangement.small_radius = 0.2 * 2.5e-4;
  s.analysis.margin = 2;
  return s;
}
const packer::SizeDistribution kUniform(packer::LognormalSizes{2.5e-4, 0.0, 0.005});

TEST(Calibration, TakesTheIndexWhosePilotIsNearestTheTarget) {
  std::vector<Pilot> heard;
  const auto first = calibrate_porosity_index(pilots(0.42), kUniform, [&](const Pilot& p) { heard.push_back(p); });
  ASSERT_GE(first.pilots.size(), 4u);
  EXPECT_EQ(heard.size(), first.pilots.size());
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(first.pilots[k].porosity_index, (std::vector<int>{1, 2, 3, 5})[k]);
  // Aim at each pilot's own porosity: that pilot is chosen, and the pilots are the same (one seed for all).
  for (const auto& p : first.pilots) {
    const auto c = calibrate_porosity_index(pilots(p.porosity), kUniform);
    EXPECT_DOUBLE_EQ(c.pilot_porosity, p.porosity) << "I = " << p.porosity_index;
  }
}

// Between the rungs 3 and 5 of the ladder, a target there is bisected to neighbouring indices: I = 4 is tried.
TEST(Calibration, BisectsBetweenTheRungsThatBracketTheTarget) {
  const auto ladder = calibrate_porosity_index(pilots(0.42), kUniform).pilots;
  const double p3 = ladder[2].porosity, p5 = ladder[3].porosity;
  ASSERT_NE(p3, p5);
  const auto c = calibrate_porosity_index(pilots(0.5 * (p3 + p5)), kUniform);
  ASSERT_EQ(c.pilots.size(), 5u);
  EXPECT_EQ(c.pilots.back().porosity_index, 4);
  for (const auto& p : c.pilots) EXPECT_LE(std::abs(c.pilot_porosity - c.target), std::abs(p.porosity - c.target)) << "I = " << p.porosity_index;
}

TEST(Calibration, ATargetThePilotsDoNotReachNamesTheKeyAndTheRange) {
  try {
    calibrate_porosity_index(pilots(0.1), kUniform);
    FAIL() << "accepted";
  } catch (const common::SettingError& e) {
    EXPECT_EQ(e.key(), "target_porosity");
    EXPECT_THAT(e.what(), HasSubstr("[packing] target_porosity: 0.1 is outside what the porosity index reaches"));
  }
  auto small = pilots(0.4);
  small.analysis.margin = 1000;
  try {
    calibrate_porosity_index(small, kUniform);
    FAIL() << "accepted";
  } catch (const common::SettingError& e) {
    EXPECT_EQ(e.key(), "pilot_count");
    EXPECT_THAT(e.what(), HasSubstr("500 is too small for a bulk window"));
  }
}

}  // namespace
}  // namespace porepack::analysis
