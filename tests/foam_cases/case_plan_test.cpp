// The case planned from a scene and a packing (foam_cases/case_plan.hpp): boxes, meshes, flow, refusals.
#include "foam_cases/case_plan.hpp"

#include "foam_cases/case_report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "packer/lattice.hpp"
#include <fmt/format.h>

namespace {
using namespace porepack;
using ::testing::HasSubstr;

// A column of 4 x 4 x 16 touching spheres (d = 0.5 mm) taken as a packing: its bulk window, with margin 2 D,
// is 12 D tall and its lateral period 4 D, so that one box, a stack of samples and the refusals are exact.
constexpr double kRadius = 2.5e-4;
packer::Packing column() { return packer::lattice_packing(packer::LatticeKind::sc, kRadius, 0.5235987755982988, {4, 4, 16}); }

scene::Scene scene_with(const std::vector<std::string>& sets = {}) {
  return scene::parse_scene("[domain]\nsize = [2e-3, 2e-3]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 2.5e-4\n"
                            "[packing]\ncount = 256\n[analysis]\nmargin = 2.0\n[flow]\naccuracy = \"draft\"\n",
                            "test.toml", sets);
}

TEST(CasePlan, ALatticeIsMeshedInItsPeriod) {
  const auto sc = scene::parse_scene("[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"sc\"\n"
                                     "solid_fraction = 0.343\n[flow]\naccuracy = \"draft\"\n", "sc.toml");
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 1e-4, 0.343, {1, 1, 1});
  const auto p = foam_cases::plan_case(sc, lat, "p/packing.csv");
  ASSERT_EQ(p.boxes.size(), 1u);
  EXPECT_NEAR(p.boxes[0].plan.box.size().x(), lat.domain.size_x, 1e-15);
  EXPECT_NEAR(p.boxes[0].plan.box.size().z(), lat.domain.height, 1e-15);
  EXPECT_EQ(p.bulk_porosity, -1);
  EXPECT_EQ(p.facts.lattice->kind, "sc");
  EXPECT_FALSE(p.boxes[0].coarse) << "draft does not extrapolate";
  EXPECT_TRUE(p.warnings.empty());
}

TEST(CasePlan, OneBoxOfAPackingIsACubeInTheBulkWindow) {
  const auto packing = column();
  const auto p = foam_cases::plan_case(scene_with(), packing, "p/packing.csv");
  ASSERT_EQ(p.boxes.size(), 1u);
  const auto& box = p.boxes[0].plan.box;
  const double D = 2 * kRadius, top = 32 * kRadius;
  EXPECT_NEAR(box.size().z(), 4 * D, 1e-12) << "as tall as the period";
  EXPECT_GE(box.lo.z(), 2 * D - 1e-12);
  EXPECT_LE(box.hi.z(), top - 2 * D + 1e-12);
  EXPECT_NEAR(box.lo.z() + box.hi.z(), top, 1e-9) << "centred in the bulk window";
  EXPECT_NEAR(p.bulk_porosity, 1 - 0.5235987755982988, 1e-6);
  EXPECT_EQ(p.facts.packing, "p/packing.csv");
  EXPECT_EQ(p.boxes[0].facts.scene["flow"]["accuracy"], "draft");
  EXPECT_EQ(p.boxes[0].plan.spec.cells_per_diameter, 16);
}

TEST(CasePlan, SamplesAreDisjointCubesStackedInTheBulkWindow) {
  const auto p = foam_cases::plan_case(scene_with({"flow.samples=2"}), column(), "p/packing.csv");
  ASSERT_EQ(p.boxes.size(), 2u);
  EXPECT_LE(p.boxes[0].plan.box.hi.z(), p.boxes[1].plan.box.lo.z() + 1e-12);
  for (const auto& b : p.boxes) EXPECT_NEAR(b.plan.box.size().z(), 4 * 2 * kRadius, 1e-12);
  EXPECT_EQ(p.boxes[1].facts.sample, (std::array<std::size_t, 2>{2, 2}));
}

// Why plan_case refuses the column with these overrides, or "accepted".
std::string refusal(const std::vector<std::string>& sets) {
  try {
    foam_cases::plan_case(scene_with(sets), column(), "p/packing.csv");
  } catch (const common::InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CasePlan, MoreSamplesThanTheWindowHoldsAreRefusedWithWhatFits) {
  const auto why = refusal({"flow.samples=4"});
  EXPECT_THAT(why, HasSubstr("[flow] samples = 4"));
  EXPECT_THAT(why, HasSubstr("at most 2 samples")) << "three cubes fill the window with no gap between them";
}

TEST(CasePlan, ABoxAboveThePackingIsRefusedAndOneOutsideTheBulkWindowSaid) {
  EXPECT_THAT(refusal({"mesh.box_z=[0.0, 0.01]"}), HasSubstr("[mesh] box_z = [0, 0.01] reaches above the packing's top"));
  const auto p = foam_cases::plan_case(scene_with({"mesh.box_z=[0.0, 0.002]"}), column(), "p/packing.csv");
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_THAT(p.warnings[0], HasSubstr("leaves the bulk window"));
}

TEST(CasePlan, ExtrapolationAddsTheBoxHalfAsFineAndSaysWhenItIsBelow16) {
  const auto p = foam_cases::plan_case(scene_with({"flow.extrapolate=true"}), column(), "p/packing.csv");
  ASSERT_TRUE(p.boxes[0].coarse);
  EXPECT_EQ(p.boxes[0].coarse->spec.cells_per_diameter, 8);
  EXPECT_EQ(p.boxes[0].coarse->box.lo, p.boxes[0].plan.box.lo) << "the same box";
  ASSERT_EQ(p.warnings.size(), 1u);
  EXPECT_THAT(p.warnings[0], HasSubstr("the coarse mesh (8) is below the 16"));
  EXPECT_TRUE(foam_cases::plan_case(scene_with({"flow.extrapolate=true", "mesh.cells_per_diameter=32"}), column(), "p").warnings.empty());
}

TEST(CasePlan, FlowAndMeshFromTheScene) {
  EXPECT_EQ(foam_cases::flow_spec(scene_with({"flow.tensor=true"})).directions, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(foam_cases::flow_spec(scene_with({"flow.direction=z"})).directions, (std::vector<int>{2}));
  const auto creeping = foam_cases::flow_spec(scene_with());
  EXPECT_TRUE(creeping.creeping());
  EXPECT_DOUBLE_EQ(creeping.tolerance, 1e-3);
  const auto inertial = foam_cases::flow_spec(scene_with({"flow.reynolds=1"}));
  EXPECT_DOUBLE_EQ(inertial.tolerance, 1e-4) << "the nonlinear term converges slower";
  const auto m = foam_cases::mesh_spec(scene_with({"mesh.contacts=\"shrink\"", "mesh.facet_size=1", "analysis.contact_tolerance=1e-5"}));
  EXPECT_EQ(m.contacts, meshing::ContactTreatment::shrink);
  EXPECT_EQ(m.facet_size, 1);
  EXPECT_EQ(m.contact_tolerance, 1e-5);
  EXPECT_EQ(m.snap_iterations, scene::kPackingSnapIterations);
}

// What porepack says of a planned case (foam_cases/case_report.hpp), checked against the plan it reports.
TEST(CaseReport, ThreeDigitsIsAnEstimatesPrecision) {
  EXPECT_EQ(foam_cases::three_digits(987), "987");
  EXPECT_EQ(foam_cases::three_digits(104'567), "105000");
  EXPECT_EQ(foam_cases::three_digits(1'234'567), "1230000");
}

TEST(CaseReport, TheEstimateIsEachBoxsCellsWithCoarseAndTheCostOfAll) {
  const auto p = foam_cases::plan_case(scene_with({"flow.samples=2", "flow.extrapolate=true", "mesh.cells_per_diameter=32"}), column(), "p.csv");
  const auto e = foam_cases::estimate_case(p);
  ASSERT_EQ(e.box_cells.size(), 2u);
  ASSERT_TRUE(e.box_cells[0] && e.cost);
  EXPECT_DOUBLE_EQ(*e.box_cells[0], *p.boxes[0].plan.estimated_cells + *p.boxes[0].coarse->estimated_cells);
  EXPECT_DOUBLE_EQ(e.cost->cells, *e.box_cells[0] + *e.box_cells[1]);
  EXPECT_THAT(foam_cases::cost_lines(p).front(), HasSubstr("for the 2 boxes, meshed one after another"));
}

TEST(CaseReport, ACaseBeyondThisMachineIsRefusedUnlessForACluster) {
  const auto p = foam_cases::plan_case(scene_with(), column(), "p.csv");
  const double needs = foam_cases::case_run_cost(p)->snappy_bytes;
  EXPECT_NO_THROW(foam_cases::check_fits_machine(p, 2 * needs, false));
  EXPECT_NO_THROW(foam_cases::check_fits_machine(p, 0, false)) << "memory unknown";
  EXPECT_NO_THROW(foam_cases::check_fits_machine(p, needs / 2, true));
  try {
    foam_cases::check_fits_machine(p, needs / 2, false);
    FAIL() << "not refused";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::AllOf(HasSubstr("[mesh] cells_per_diameter (now 16"), HasSubstr("--cluster")));
  }
  EXPECT_THAT(foam_cases::cost_warnings(p, needs / 2), ::testing::ElementsAre(HasSubstr("more than this machine's")));
  EXPECT_TRUE(foam_cases::cost_warnings(p, 2 * needs).empty());
}

TEST(CaseReport, WarnsOfSpheresTheMeshBarelyResolvesWithTheResolutionThatWould) {
  // Half the column's spheres shrunk to a tenth: at 16 cells per D they are under 4 cells across.
  auto packing = column();
  for (std::size_t i = 0; i < packing.spheres.size(); i += 2) packing.spheres[i].radius *= 0.1;
  const auto p = foam_cases::plan_case(scene_with({"analysis.margin=1"}), packing, "p.csv");
  const auto w = foam_cases::plan_warnings(p);
  EXPECT_THAT(w, ::testing::Contains(::testing::AllOf(HasSubstr("under 4 surface cells across"), HasSubstr("[mesh] cells_per_diameter = "))));
  EXPECT_TRUE(foam_cases::plan_warnings(foam_cases::plan_case(scene_with(), column(), "p.csv")).empty());
}

TEST(CaseReport, TheBoxLinesSayWhatThePlanHolds) {
  const auto p = foam_cases::plan_case(scene_with(), column(), "p.csv");
  const auto lines = foam_cases::box_lines(p.boxes[0].plan, meshing::build_surface(p.boxes[0].plan));
  EXPECT_THAT(lines.front(), ::testing::StartsWith("  box 0.002 x 0.002 x 0.002 m from ("));
  EXPECT_THAT(lines, ::testing::Contains(HasSubstr(fmt::format("snappyHexMesh will make about {} cells",
                                                               foam_cases::three_digits(*p.boxes[0].plan.estimated_cells)))));
  EXPECT_THAT(foam_cases::flow_lines(p, 0).front(), HasSubstr("accuracy \"draft\""));
}

}  // namespace
