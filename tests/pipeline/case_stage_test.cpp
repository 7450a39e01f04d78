// The case stages as a library (pipeline/case_stage.hpp): a packed scene's surfaces and case, what they say, and
// the refusals made before any work.
#include "pipeline/case_stage.hpp"

#include <filesystem>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "pipeline/pack_stage.hpp"
#include "tests/pipeline/test_support.hpp"

namespace {
namespace fs = std::filesystem;
using namespace porepack;
using ::testing::Contains;
using ::testing::HasSubstr;

class CaseStage : public test_data::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    common::write_file(dir_ / "scene.toml", test_data::kSmallScene);
    pipeline::pack({dir_ / "scene.toml", dir_ / "packing", {}, false, false}, {});
  }
  common::Log capture() {
    return {[this](const std::string& l) { said_.push_back(l); }, [this](const std::string& l) { warned_.push_back(l); }};
  }
  std::vector<std::string> said_, warned_;
};

TEST_F(CaseStage, SurfacesAndACaseOfThePacking) {
  const pipeline::MeshOptions surfaces{dir_ / "packing", {}, dir_ / "surfaces", {}, false, false, false};
  const auto log = capture();
  const auto planned = pipeline::plan_case_of(surfaces, log);
  ASSERT_EQ(planned.plan.boxes.size(), 1u);
  pipeline::write_surfaces(surfaces, planned, log);
  EXPECT_TRUE(fs::exists(dir_ / "surfaces/spheres.stl"));
  EXPECT_TRUE(fs::exists(dir_ / "surfaces/scene.toml"));
  auto c = surfaces;
  c.output = dir_ / "case";
  pipeline::write_case(c, planned, log);
  for (const char* f : {"Allrun", "Allclean", "case.json", "system/snappyHexMeshDict", "constant/triSurface/spheres.stl"})
    EXPECT_TRUE(fs::exists(dir_ / "case" / f)) << f;
  EXPECT_THAT(said_, Contains(HasSubstr("snappyHexMesh will make about")));
  EXPECT_THAT(said_, Contains(HasSubstr("wrote the OpenFOAM case")));
  // A second time without --force is refused before any work; with --reuse the same scene's case is kept.
  EXPECT_THROW(pipeline::write_case(c, planned, log), common::InputError);
  c.reuse = true;
  said_.clear();
  pipeline::write_case(c, planned, log);
  EXPECT_THAT(said_, ::testing::ElementsAre(HasSubstr("reused (--reuse)")));
}

TEST_F(CaseStage, AnotherPackingsSceneIsRefused) {
  const pipeline::MeshOptions o{dir_ / "packing", {}, dir_ / "case", {"packing.seed=2"}, false, false, false};
  EXPECT_THROW(pipeline::plan_case_of(o, {}), common::InputError);
  EXPECT_FALSE(fs::exists(dir_ / "case"));
}

TEST_F(CaseStage, APermeabilityOfACaseNotSolvedNamesTheFile) {
  const pipeline::MeshOptions c{dir_ / "packing", {}, dir_ / "case", {}, false, false, false};
  pipeline::make_case(c, {});
  try {
    pipeline::write_permeability({dir_ / "case", false}, {});
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run ./Allrun in the case first"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "case/results.json"));
}

}  // namespace
