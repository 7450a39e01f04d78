// Carrying out a run's plan (pipeline/execute.hpp): run.json holds a stage's record only once it finished; a run
// stopped before a stage says so; one run at a time; a case written again keeps or restores what it must.
#include "pipeline/execute.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "io/output_dir.hpp"
#include "tests/pipeline/test_support.hpp"

namespace {
namespace fs = std::filesystem;
using namespace porepack;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class Execute : public test_data::FolderTest {
 protected:
  void SetUp() override {
    FolderTest::SetUp();
    const auto sc = scene::parse_scene(test_data::kSmallScene, "test.toml");
    plan_ = pipeline::plan_run(pipeline::stages_for(sc, true, 1, "0.1.0"), {}, [](const pipeline::Stage&) { return false; }, false);
  }
  std::vector<std::string> recorded() const {
    std::vector<std::string> out;
    for (const auto& s : pipeline::read_run_record(dir_ / "run.json").stages) out.push_back(s.name);
    return out;
  }
  std::vector<pipeline::StagePlan> plan_;
};

TEST_F(Execute, AStageIsRecordedOnlyOnceItFinished) {
  pipeline::RunRecord record;
  std::vector<std::string> ran;
  const auto n = pipeline::execute(
      dir_, plan_, record,
      [&](const pipeline::StagePlan& p) {
        ran.push_back(p.stage.name);
        EXPECT_EQ(recorded().size(), ran.size() - 1) << "no record of " << p.stage.name << " while it runs";
      },
      [](const pipeline::StagePlan&) { return false; }, {});
  EXPECT_EQ(n, plan_.size());
  EXPECT_THAT(ran, ElementsAre("pack", "case", "mesh", "solve", "permeability"));
  EXPECT_EQ(recorded(), ran);
  EXPECT_EQ(record.find("mesh")->fingerprint, plan_[2].stage.fingerprint());
}

TEST_F(Execute, AFailedStageLeavesTheOnesBeforeItRecordedAndItselfNot) {
  pipeline::RunRecord record;
  EXPECT_THROW(pipeline::execute(
                   dir_, plan_, record, [](const pipeline::StagePlan& p) { if (p.stage.name == "mesh") throw common::ProgramFailed("Allrun"); },
                   [](const pipeline::StagePlan&) { return false; }, {}),
               common::ProgramFailed);
  EXPECT_THAT(recorded(), ElementsAre("pack", "case"));
}

TEST_F(Execute, ARunStoppedBeforeAStageRecordsWhatRan) {
  pipeline::RunRecord record;
  const auto n = pipeline::execute(
      dir_, plan_, record, [](const pipeline::StagePlan&) {}, [](const pipeline::StagePlan& p) { return p.stage.kind == pipeline::StageKind::mesh; },
      {});
  EXPECT_EQ(n, 2u);
  EXPECT_THAT(recorded(), ElementsAre("pack", "case"));
}

TEST_F(Execute, OneRunAtATimeInARunFolder) {
  pipeline::RunLock first(dir_);
  try {
    pipeline::RunLock second(dir_);
    FAIL() << "a second lock was taken";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("another porepack run is writing into"));
  }
}

// The case is written again while a reused mesh stage keeps its mesh; if writing fails, the case is put back.
TEST_F(Execute, ACaseThatCannotBeWrittenAgainIsPutBack) {
  {
    io::OutputDir out(dir_ / "case", false);
    std::ofstream(out.path() / "Allrun") << "#!/bin/bash\n";
    out.commit();
  }
  auto plan = plan_;
  for (auto& p : plan) p.run = p.stage.kind != pipeline::StageKind::mesh;  // the mesh is reused
  EXPECT_THROW(pipeline::rewrite_case_keeping_meshes(dir_, plan, {}, [](const fs::path&) { throw common::InputError("bad [flow] key"); }, {}),
               common::InputError);
  EXPECT_TRUE(fs::exists(dir_ / "case/Allrun"));
  EXPECT_FALSE(fs::exists(dir_ / ".case.previous"));
  // A folder porepack did not write is never replaced.
  std::ofstream(dir_ / "case/mine.txt") << "a user's file\n";
  EXPECT_THROW(pipeline::rewrite_case_keeping_meshes(dir_, plan, {}, [](const fs::path&) {}, {}), common::InputError);
  EXPECT_TRUE(fs::exists(dir_ / "case/mine.txt"));
}

TEST_F(Execute, TheResultsAreReadBackAsTypes) {
  const auto none = pipeline::read_run_results(dir_, true);
  EXPECT_LT(none.porosity, 0);
  EXPECT_FALSE(none.permeability);
  fs::create_directories(dir_ / "packing");
  std::ofstream(dir_ / "packing/stats.json") << R"({"count": 300, "porosity": 0.4, "porosity_window": [0, 1], "coordination_mean": 5.9})";
  const auto r = pipeline::read_run_results(dir_, false);
  EXPECT_EQ(r.count, 300);
  EXPECT_TRUE(r.in_window);
  EXPECT_EQ(r.coordination, 5.9);
}

TEST_F(Execute, ThePlanLinesSayRunOrReuseAndWhy) {
  const auto lines = pipeline::plan_lines(plan_, std::nullopt);
  ASSERT_EQ(lines.size(), plan_.size());
  EXPECT_THAT(lines[2], ::testing::AllOf(HasSubstr("mesh"), HasSubstr("run (cells estimated once packed)")));
  foam_cases::CaseEstimate e{{123456.0}, std::nullopt};
  EXPECT_THAT(pipeline::plan_lines(plan_, e)[2], HasSubstr("(about 123000 cells)"));
}

}  // namespace
