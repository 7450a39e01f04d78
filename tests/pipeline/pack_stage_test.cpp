// The pack stage as a library: the checks made before any work, the packing itself, what it writes and says.
#include "pipeline/pack_stage.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "tests/pipeline/test_support.hpp"
#include "io/packing_csv.hpp"

namespace {
namespace fs = std::filesystem;
using namespace porepack;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const char* const kScene = porepack::test_data::kSmallScene;

scene::Scene scene_with(const std::vector<std::string>& sets = {}, const char* text = kScene) {
  return scene::parse_scene(text, "test.toml", sets);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const common::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PackStage, MemoryIsCheckedFromTheSceneBeforeAnything) {
  const auto sc = scene_with({"packing.count=100000000"});  // 10^8 spheres: 15 GB at 150 bytes a sphere
  EXPECT_THAT(error_of([&] { pipeline::check_packing_memory(sc, 4e9); }),
              ::testing::AllOf(HasSubstr("test.toml"), HasSubstr("[packing] count"), HasSubstr("more than this machine's 4 GB")));
  const auto w = pipeline::check_packing_memory(sc, 0);  // memory unknown: only the warning above 8 GB
  ASSERT_TRUE(w);
  EXPECT_THAT(*w, HasSubstr("need about 15 GB"));
  EXPECT_FALSE(pipeline::check_packing_memory(scene_with(), 4e9));
  // target_porosity's pilots, packed before the packing, count where they are the larger.
  const auto pilots = scene_with({"packing.target_porosity=0.4", "packing.pilot_count=10000000"});
  EXPECT_THAT(error_of([&] { pipeline::check_packing_memory(pilots, 1e9); }),
              ::testing::AllOf(HasSubstr("[packing] pilot_count"), HasSubstr("more than this machine's 1 GB")));
  EXPECT_FALSE(pipeline::check_packing_memory(scene_with({"packing.target_porosity=0.4"}), 1e9));
}

TEST(PackStage, ASceneIsPackedTheSameBitForBit) {
  const auto a = pipeline::pack_scene(scene_with());
  const auto b = pipeline::pack_scene(scene_with());
  ASSERT_EQ(a.packing.spheres.size(), 300u);
  for (std::size_t i = 0; i < a.packing.spheres.size(); ++i) {
    EXPECT_EQ(a.packing.spheres[i].centre, b.packing.spheres[i].centre);
    EXPECT_EQ(a.packing.spheres[i].radius, b.packing.spheres[i].radius);
  }
  EXPECT_EQ(a.info.stage, "packed");
  EXPECT_EQ(a.measurements.contacts.overlapping_pairs, 0u);
  EXPECT_GT(a.measurements.porosity, 0.3);
  EXPECT_LT(a.measurements.porosity, 0.5);
}

// The window check runs on the placement, before the rearrangement: it names the key and what would fit.
TEST(PackStage, APackingTooThinForItsWindowIsRefusedNamingTheMargin) {
  EXPECT_THAT(error_of([] { pipeline::pack_scene(scene_with({"analysis.margin=1000"})); }),
              ::testing::AllOf(HasSubstr("test.toml"), HasSubstr("[analysis] margin = 1000"), HasSubstr("lower [analysis] margin")));
  EXPECT_THAT(error_of([] { pipeline::pack_scene(scene_with({"analysis.profile_bin=1e-9"})); }),
              ::testing::AllOf(HasSubstr("[analysis] profile_bin = 1e-09"), HasSubstr("give at least")));
}

TEST(PackStage, ThePlacementAloneSaysSo) {
  std::vector<std::string> warned;
  const common::Log log{[](const std::string&) {}, [&](const std::string& w) { warned.push_back(w); }};
  const auto p = pipeline::pack_scene(scene_with({"packing.rearrange=false"}), log);
  EXPECT_EQ(p.info.stage, "initial_placement");
  EXPECT_FALSE(p.info.rearrangement);
  EXPECT_THAT(warned, Contains(HasSubstr("[packing] rearrange = false")));
}

TEST(PackStage, ACorrelatedSceneMeasuresTheCorrelationOfLnR) {
  const auto sc = scene_with({"sizes.distribution=\"lognormal\"", "sizes.sigma=0.3", "correlation.lengths=[5e-4, 5e-4, 5e-4]"});
  const auto spec = pipeline::analysis_spec_for(sc);
  EXPECT_DOUBLE_EQ(spec.correlation_max_lag, 1e-3);  // half the period, under 4 lengths (2 mm)
  EXPECT_DOUBLE_EQ(spec.correlation_fit_range[0], 1e-3);
  EXPECT_DOUBLE_EQ(pipeline::analysis_spec_for(scene_with()).correlation_max_lag, scene_with().analysis.correlation_max_lag);
}

TEST(PackStage, SummaryAndWarningsComeFromTheMeasurements) {
  auto p = pipeline::pack_scene(scene_with());
  const auto lines = pipeline::summary_lines(p.measurements, p.info);
  EXPECT_THAT(lines.front(), StartsWith("spheres                 300"));
  EXPECT_THAT(lines, Contains(StartsWith("rearrangement ")));
  EXPECT_TRUE(pipeline::summary_warnings(p.measurements, p.info).empty());
  p.info.rearrangement->volume_lost_fraction = 0.05;
  p.info.rearrangement->shrunk_spheres = 12;
  EXPECT_THAT(pipeline::summary_warnings(p.measurements, p.info), Contains(HasSubstr("12 of the 300 spheres were shrunk on lock-up, 5%")));
  EXPECT_THAT(lines, Contains(StartsWith("top layer               ")));
  // The bulk window is the stationary interior (issue 18): a top layer looser than it is said with where it starts and
  // what the margins alone would have given.
  EXPECT_EQ(p.measurements.window().z_hi, p.measurements.interior.window.z_hi);
  EXPECT_EQ(p.measurements.porosity, p.measurements.interior.porosity);
  p.measurements.interior.window.z_hi = p.measurements.interior.margins.z_hi - 2.5 * p.measurements.mean_diameter;
  EXPECT_THAT(pipeline::summary_lines(p.measurements, p.info), Contains(HasSubstr("looser than the interior from z = ")));
}

using PackStageFiles = test_data::FolderTest;

TEST_F(PackStageFiles, WritesThePackingItsSceneAndItsMeasurements) {
  auto p = pipeline::pack_scene(scene_with());
  pipeline::write_packed(dir_, p);
  for (const char* f : {"packing.csv", "packing.vtp", "scene.toml", "stats.json", "porosity_profile.csv", "coordination_by_radius.csv"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  const auto back = io::read_packing_csv(dir_ / "packing.csv");
  ASSERT_EQ(back.size(), p.packing.spheres.size());
  EXPECT_EQ(back.back().centre, p.packing.spheres.back().centre);
  EXPECT_TRUE(p.info.timings.count("write"));
  // The scene echoed is the resolved one, and parses back to the same scene.
  std::ifstream in(dir_ / "scene.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(scene::to_toml(scene::parse_scene(text, p.scene.source, {})), scene::to_toml(p.scene));
}

TEST_F(PackStageFiles, ALatticeIsWrittenWithItsExactPorosity) {
  const auto sc = scene::parse_scene(R"(
[packing]
lattice = "sc"
solid_fraction = 0.343
[sizes]
distribution = "uniform"
median_radius = 1e-4
)",
                                     "sc.toml", {});
  const auto packing = pipeline::write_lattice(dir_, sc);
  EXPECT_EQ(packing.spheres.size(), 1u);
  std::ifstream in(dir_ / "stats.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("\"porosity\": 0.657"));
}

}  // namespace
