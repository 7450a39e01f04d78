// porepack run's stages: which keys each depends on, and which a rerun redoes and why.
#include "pipeline/stages.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "tests/pipeline/test_support.hpp"

namespace {
namespace fs = std::filesystem;
using namespace porepack;
using pipeline::Stage;
using pipeline::StageKind;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const char* const kScene = porepack::test_data::kSmallScene;

std::vector<Stage> stages(const std::vector<std::string>& sets = {}, int np = 1, const char* text = kScene) {
  const auto sc = scene::parse_scene(text, "test.toml", sets);
  return pipeline::stages_for(sc, sc.flow_section, np, "0.1.0");
}

std::vector<std::string> names(const std::vector<Stage>& s) {
  std::vector<std::string> out;
  for (const auto& x : s) out.push_back(x.name);
  return out;
}

// The record of a run that finished every stage.
pipeline::RunRecord finished(const std::vector<Stage>& s) {
  pipeline::RunRecord r;
  for (const auto& x : s) r.set({x.name, x.fingerprint(), x.inputs, 1.0, "2026-12-17T00:00:00Z"});
  return r;
}

const pipeline::OutputCheck kAllThere = [](const Stage&) { return true; };

// The stages a plan runs.
std::vector<std::string> running(const std::vector<pipeline::StagePlan>& plan) {
  std::vector<std::string> out;
  for (const auto& p : plan)
    if (p.run) out.push_back(p.stage.name);
  return out;
}

const pipeline::StagePlan& find(const std::vector<pipeline::StagePlan>& plan, const std::string& name) {
  for (const auto& p : plan)
    if (p.stage.name == name) return p;
  throw std::runtime_error("no stage " + name);
}

TEST(Stages, AScenePacksOnlyWithoutMeshOrFlow) {
  EXPECT_THAT(names(stages({}, 1, "[domain]\nsize = [2e-3, 2e-3]\n[sizes]\nmedian_radius = 2.5e-4\n[packing]\ncount = 50\n")),
              ElementsAre("pack"));
}

TEST(Stages, MeshWithoutFlowMakesSurfaces) {
  const auto s = stages({}, 1, "[domain]\nsize = [2e-3, 2e-3]\n[sizes]\nmedian_radius = 2.5e-4\n[packing]\ncount = 50\n[mesh]\n");
  EXPECT_THAT(names(s), ElementsAre("pack", "surfaces"));
  EXPECT_EQ(s[1].folder, "surfaces");
}

TEST(Stages, FlowMeshesAndSolvesEachSampleBox) {
  EXPECT_THAT(names(stages()), ElementsAre("pack", "case", "mesh", "solve", "permeability"));
  const auto s = stages({"flow.samples=2"});
  EXPECT_THAT(names(s), ElementsAre("pack", "case", "mesh sample_1", "mesh sample_2", "solve sample_1", "solve sample_2", "permeability"));
  EXPECT_EQ(s[3].folder, fs::path("case") / "sample_2");
  EXPECT_THAT(s.back().after, ElementsAre("case", "solve sample_1", "solve sample_2"));
}

TEST(Stages, EachStageDependsOnItsOwnKeysOnly) {
  const auto s = stages();
  auto has = [](const Stage& x, const std::string& k) { return x.inputs.count(k) == 1; };
  EXPECT_TRUE(has(s[0], "packing.seed"));
  EXPECT_FALSE(has(s[0], "mesh.cells_per_diameter"));
  EXPECT_FALSE(has(s[0], "flow.tolerance"));
  EXPECT_TRUE(has(s[2], "mesh.cells_per_diameter"));
  EXPECT_TRUE(has(s[2], "flow.extrapolate"));
  EXPECT_TRUE(has(s[2], "np"));
  EXPECT_FALSE(has(s[2], "flow.tolerance"));
  EXPECT_FALSE(has(s[2], "packing.seed")) << "through the pack stage's fingerprint";
  EXPECT_TRUE(has(s[2], "stage pack"));
  EXPECT_TRUE(has(s[3], "flow.tolerance"));
  EXPECT_TRUE(has(s[3], "stage mesh"));
  EXPECT_FALSE(has(s[3], "mesh.cells_per_diameter")) << "through the mesh stage's fingerprint";
  for (const auto& x : s) EXPECT_EQ(x.inputs.at("porepack"), "0.1.0") << x.name;
}

// Any number of threads gives the same packing, so none is a reason to pack again.
TEST(Stages, ThreadsDoNotChangeThePackStage) {
  const auto one = stages({"packing.threads=1"}), two = stages({"packing.threads=2"});
  EXPECT_EQ(one[0].inputs.count("packing.threads"), 0u);
  for (std::size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i].fingerprint(), two[i].fingerprint()) << one[i].name;
}

TEST(Stages, WhatAccuracySetsIsWrittenOut) {
  const auto s = stages();
  EXPECT_EQ(s[2].inputs.at("mesh.cells_per_diameter"), "16");
  EXPECT_EQ(s[3].inputs.at("flow.tolerance"), "0.001");
  EXPECT_EQ(s[3].inputs.at("flow.direction"), "'x'");
  // The same mesh asked for in two ways is one mesh.
  EXPECT_EQ(stages({"mesh.cells_per_diameter=16"})[2].fingerprint(), s[2].fingerprint());
}

TEST(Stages, TheZFacesTheFlowDirectionImpliesAreTheMeshStages) {
  // A flow along z closes no face: the default z_faces turns periodic, which is another mesh.
  const auto x = stages(), z = stages({"flow.direction=\"z\""});
  EXPECT_EQ(x[2].inputs.at("mesh.z_faces"), "'mirror'");
  EXPECT_EQ(z[2].inputs.at("mesh.z_faces"), "'periodic'");
  EXPECT_NE(x[2].fingerprint(), z[2].fingerprint());
  EXPECT_EQ(stages({"mesh.z_faces=\"mirror\""})[2].fingerprint(), x[2].fingerprint()) << "the default asked for is the default";
}

TEST(Stages, FingerprintsAreStableAndFollowTheInputs) {
  const auto a = stages(), b = stages();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].fingerprint(), b[i].fingerprint());
  EXPECT_EQ(a[0].fingerprint().size(), 16u);
  EXPECT_NE(stages({"packing.seed=2"})[0].fingerprint(), a[0].fingerprint());
  EXPECT_NE(stages({}, 2)[2].fingerprint(), a[2].fingerprint()) << "a mesh made on 2 ranks is another mesh";
  EXPECT_EQ(stages({}, 2)[0].fingerprint(), a[0].fingerprint()) << "the packing does not depend on the ranks";
}

TEST(Plan, AFirstRunRunsEverything) {
  const auto plan = pipeline::plan_run(stages(), {}, kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("pack", "case", "mesh", "solve", "permeability"));
  EXPECT_THAT(plan[0].reasons, ElementsAre(HasSubstr("not run yet")));
}

TEST(Plan, AnUnchangedSceneReusesEverything) {
  const auto s = stages();
  const auto plan = pipeline::plan_run(s, finished(s), kAllThere, false);
  EXPECT_TRUE(running(plan).empty());
  EXPECT_THAT(plan[2].reasons, ElementsAre(HasSubstr("unchanged since 2026-12-17")));
}

TEST(Plan, TheToleranceResolvesWithoutMeshingOrPacking) {
  const auto plan = pipeline::plan_run(stages({"flow.tolerance=1e-4"}), finished(stages()), kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("case", "solve", "permeability"));
  EXPECT_THAT(find(plan, "solve").reasons, ::testing::Contains("flow.tolerance: 0.001 -> 0.0001"));
}

TEST(Plan, TheDirectionResolvesWithoutMeshing) {
  const auto plan = pipeline::plan_run(stages({"flow.direction=\"y\""}), finished(stages()), kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("case", "solve", "permeability"));
  EXPECT_THAT(find(plan, "case").reasons, ElementsAre("flow.direction: 'x' -> 'y'"));
}

TEST(Plan, TheResolutionMeshesAgainWithoutPacking) {
  const auto plan = pipeline::plan_run(stages({"mesh.cells_per_diameter=20"}), finished(stages()), kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("case", "mesh", "solve", "permeability"));
  EXPECT_THAT(find(plan, "mesh").reasons, ElementsAre("mesh.cells_per_diameter: 16 -> 20"));
  EXPECT_THAT(find(plan, "solve").reasons, ElementsAre("the mesh stage runs", "the case stage runs"));
}

TEST(Plan, AnotherSeedRunsEverything) {
  const auto plan = pipeline::plan_run(stages({"packing.seed=2"}), finished(stages()), kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("pack", "case", "mesh", "solve", "permeability"));
  EXPECT_THAT(find(plan, "pack").reasons, ElementsAre("packing.seed: 1 -> 2"));
  EXPECT_THAT(find(plan, "mesh").reasons, ElementsAre("the pack stage runs"));
}

TEST(Plan, MoreRanksMeshAgainButKeepThePacking) {
  const auto plan = pipeline::plan_run(stages({}, 2), finished(stages()), kAllThere, false);
  EXPECT_THAT(running(plan), ElementsAre("mesh", "solve", "permeability"));
  EXPECT_THAT(find(plan, "mesh").reasons, ElementsAre("np: 1 -> 2"));
}

TEST(Plan, AStageStoppedHalfWayResumesThere) {
  const auto s = stages();
  auto record = finished(s);
  record.erase("mesh");  // porepack run removes a stage's record before it starts it
  EXPECT_THAT(running(pipeline::plan_run(s, record, kAllThere, false)), ElementsAre("mesh", "solve", "permeability"));
}

TEST(Plan, AnOutputThatIsNotAllThereRunsAgain) {
  const auto s = stages();
  const auto plan = pipeline::plan_run(s, finished(s), [](const Stage& x) { return x.kind != StageKind::solve; }, false);
  EXPECT_THAT(running(plan), ElementsAre("solve", "permeability"));
  EXPECT_THAT(find(plan, "solve").reasons, ElementsAre(HasSubstr("not all there")));
}

TEST(Plan, ForceRunsEverything) {
  const auto s = stages();
  const auto plan = pipeline::plan_run(s, finished(s), kAllThere, true);
  EXPECT_EQ(running(plan).size(), s.size());
  EXPECT_THAT(plan[0].reasons, ElementsAre("--force"));
}

TEST(Plan, OneSampleBoxMeshedAgainLeavesTheOtherAlone) {
  const auto s = stages({"flow.samples=2"});
  auto record = finished(s);
  record.erase("mesh sample_2");
  EXPECT_THAT(running(pipeline::plan_run(s, record, kAllThere, false)), ElementsAre("mesh sample_2", "solve sample_2", "permeability"));
}

TEST(Plan, ANewerPorepackRunsEverything) {
  const auto s = stages();
  const auto sc = scene::parse_scene(kScene, "test.toml");
  const auto plan = pipeline::plan_run(pipeline::stages_for(sc, true, 1, "0.2.0"), finished(s), kAllThere, false);
  EXPECT_EQ(running(plan).size(), s.size());
  EXPECT_THAT(plan[0].reasons, ElementsAre("porepack: 0.1.0 -> 0.2.0"));
}

using RunRecordFile = test_data::FolderTest;

TEST_F(RunRecordFile, RoundTrips) {
  const auto s = stages();
  const auto r = finished(s);
  pipeline::write_run_record(dir_ / "run.json", r);
  const auto back = pipeline::read_run_record(dir_ / "run.json");
  ASSERT_EQ(back.stages.size(), r.stages.size());
  for (std::size_t i = 0; i < r.stages.size(); ++i) {
    EXPECT_EQ(back.stages[i].name, r.stages[i].name);
    EXPECT_EQ(back.stages[i].fingerprint, r.stages[i].fingerprint);
    EXPECT_EQ(back.stages[i].inputs, r.stages[i].inputs);
    EXPECT_EQ(back.stages[i].finished, r.stages[i].finished);
  }
  EXPECT_TRUE(running(pipeline::plan_run(s, back, kAllThere, false)).empty());
  EXPECT_FALSE(fs::exists(dir_ / ".run.json.tmp"));
}

TEST_F(RunRecordFile, MissingIsEmptyAndGarbageIsRefusedByName) {
  EXPECT_TRUE(pipeline::read_run_record(dir_ / "none.json").stages.empty());
  std::ofstream(dir_ / "run.json") << "{\"stages\": [{\"name\": 3}]}";
  try {
    pipeline::read_run_record(dir_ / "run.json");
    FAIL() << "accepted";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run.json"));
    EXPECT_THAT(e.what(), HasSubstr("remove it"));
  }
}

TEST_F(RunRecordFile, CompleteOnlyWhenTheOutputIsThere) {
  const auto s = stages();
  for (const auto& x : s) EXPECT_FALSE(pipeline::stage_complete_on_disk(dir_, x)) << x.name;
  fs::create_directories(dir_ / "case/constant/polyMesh");
  std::ofstream(dir_ / "case/constant/polyMesh/owner") << "";
  EXPECT_FALSE(pipeline::stage_complete_on_disk(dir_, s[2])) << "a mesh checkMesh has not passed";
  std::ofstream(dir_ / "case/log.checkMesh") << "";
  EXPECT_TRUE(pipeline::stage_complete_on_disk(dir_, s[2]));
  fs::remove_all(dir_ / "case/constant/polyMesh");
  fs::create_directories(dir_ / "case/processor0/constant/polyMesh");
  std::ofstream(dir_ / "case/processor0/constant/polyMesh/owner") << "";
  EXPECT_TRUE(pipeline::stage_complete_on_disk(dir_, s[2])) << "decomposed";
  // A folder porepack wrote is complete while every file its marker lists is there.
  fs::create_directories(dir_ / "packing");
  std::ofstream(dir_ / "packing/.porepack-output.json") << R"({"written_by": "porepack", "files": ["packing.csv", "stats.json"]})";
  std::ofstream(dir_ / "packing/packing.csv") << "x,y,z,r\n";
  EXPECT_FALSE(pipeline::stage_complete_on_disk(dir_, s[0])) << "stats.json is missing";
  std::ofstream(dir_ / "packing/stats.json") << "{}";
  EXPECT_TRUE(pipeline::stage_complete_on_disk(dir_, s[0]));
}

}  // namespace
