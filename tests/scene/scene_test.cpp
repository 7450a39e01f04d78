// Scene parsing: defaults, strictness (unknown keys, types, ranges, with file:line), overrides,
// and the resolved echo parsing back to the same scene.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "scene/scene.hpp"

namespace porepack::scene {
namespace {

using ::testing::HasSubstr;

// Line 2 is [domain]; line 9 is the count; an appended line is line 10.
const std::string kMinimal = R"(
[domain]
size = [1e-2, 2e-2]

[sizes]
median_radius = 2.5e-4

[packing]
count = 100
)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "s.toml", overrides);
  } catch (const common::InputError& e) {
    return e.what();
  } catch (const common::UsageError& e) {
    return std::string("usage: ") + e.what();
  }
  return "no error";
}

TEST(Scene, DefaultsAreFilledIn) {
  const auto s = parse_scene(kMinimal, "s.toml");
  EXPECT_EQ(s.domain.size_x, 1e-2);
  EXPECT_EQ(s.domain.size_y, 2e-2);
  EXPECT_FALSE(s.domain.height);
  EXPECT_EQ(s.sizes.distribution, Distribution::lognormal);
  EXPECT_EQ(s.sizes.sigma, 0.3);
  EXPECT_EQ(s.sizes.truncation, 0.005);
  EXPECT_EQ(*s.packing.count, 100u);
  EXPECT_EQ(s.packing.initial_porosity, 0.45);
  EXPECT_EQ(s.packing.porosity_index, 1);
  EXPECT_EQ(s.packing.stable_sites, 1);
  EXPECT_EQ(s.packing.seed, 1u);
  EXPECT_EQ(s.analysis.margin, 3.0);
  EXPECT_TRUE(s.analysis.rdf);
  EXPECT_EQ(s.analysis.contact_tolerance, 1e-6);
}

TEST(Scene, UnknownKeyNamesFileLineAndSuggests) {
  const auto e = error_of(kMinimal + "cout = 5\n");
  EXPECT_THAT(e, HasSubstr("s.toml:10:1: [packing] unknown key 'cout'"));
  EXPECT_THAT(e, HasSubstr("did you mean 'count'?"));
  EXPECT_THAT(e, HasSubstr("allowed: preset, target_porosity, pilot_count, count, initial_porosity"));
}

TEST(Scene, PresetsSetTheRearrangementControls) {
  const auto rcp = parse_scene(kMinimal + "preset = \"rcp\"\n", "s.toml");
  const auto rlp = parse_scene(kMinimal + "preset = \"rlp\"\n", "s.toml");
  EXPECT_GT(rcp.packing.stable_sites, 1);
  EXPECT_EQ(rcp.packing.porosity_index, rcp.packing.stable_sites);  // the lowest of the N_s sites
  EXPECT_EQ(rlp.packing.porosity_index, 1);  // the highest
  EXPECT_EQ(rlp.packing.stable_sites, rcp.packing.stable_sites);
  EXPECT_EQ(rlp.packing.initial_porosity, 0.5);
  EXPECT_THAT(error_of(kMinimal + "preset = \"rcp\"\nstable_sites = 3\n"), HasSubstr("is set by preset = \"rcp\""));
  EXPECT_THAT(error_of(kMinimal + "preset = \"dense\"\n"), HasSubstr("must be one of \"rcp\", \"rlp\""));
  // The echo keeps the preset and parses back to the same controls.
  const auto back = parse_scene(to_toml(rcp), "s.toml");
  EXPECT_EQ(back.packing.preset, Preset::rcp);
  EXPECT_EQ(back.packing.stable_sites, rcp.packing.stable_sites);
}

TEST(Scene, RearrangementLengthsAreInUnitsOfTheMedianRadius) {
  const auto s = parse_scene(kMinimal + "max_step = 0.5\nsmall_radius = 0.3\n", "s.toml");
  const auto r = s.rearrangement();
  EXPECT_NEAR(r.max_step, 0.5 * 2.5e-4, 1e-18);
  EXPECT_NEAR(r.small_radius, 0.3 * 2.5e-4, 1e-18);
}

TEST(Scene, CorrelationSection) {
  EXPECT_FALSE(parse_scene(kMinimal, "s.toml").correlation);  // no section: uncorrelated
  EXPECT_FALSE(parse_scene(kMinimal, "s.toml").correlated_radii());
  const auto s = parse_scene(kMinimal + "[correlation]\nlengths = [2e-3, 2e-3, 1e-3]\n", "s.toml");
  ASSERT_TRUE(s.correlation);
  const auto c = *s.correlated_radii();
  EXPECT_EQ(c.field.length_z, 1e-3);
  EXPECT_EQ(c.field.spacing, 5e-4);  // default: the median diameter
  EXPECT_EQ(c.field.seed, s.packing.seed);
  EXPECT_THAT(error_of(kMinimal + "[correlation]\nmodel = \"gaussian\"\nlengths = [1, 1, 1]\n"),
              HasSubstr("[correlation] model: must be one of \"exponential\""));
  EXPECT_THAT(error_of(kMinimal + "[correlation]\nlengths = [1e-3, 0, 1e-3]\n"), HasSubstr("all three must be > 0"));
  EXPECT_THAT(error_of(kMinimal + "[correlation]\nlengths = [1e-3, 1e-3]\n"), HasSubstr("expected an array of 3 numbers"));
  EXPECT_THAT(error_of(kMinimal + "[correlation]\nseed = 3\n"), HasSubstr("[correlation] lengths = [l_cx, l_cy, l_cz] (metres) is required"));
  // The echo keeps the section.
  const auto back = parse_scene(to_toml(parse_scene(kMinimal + "[correlation]\nlengths = [2e-3, 2e-3, 1e-3]\nseed = 9\n", "s.toml")), "s.toml");
  ASSERT_TRUE(back.correlation);
  EXPECT_EQ(*back.correlation->seed, 9u);
}

TEST(Scene, UnknownSectionIsRejected) {
  EXPECT_THAT(error_of(kMinimal + "[sises]\nsigma = 1\n"), HasSubstr("unknown section or key 'sises' (did you mean 'sizes'?)"));
}

TEST(Scene, WrongTypeQuotesTheValue) {
  const auto e = error_of(R"([domain]
size = [1e-2, 1e-2]
[sizes]
median_radius = "big"
[packing]
count = 10
)");
  EXPECT_THAT(e, HasSubstr("s.toml:4:17: [sizes] median_radius: expected a number, got a string \"big\""));
}

// Issue 15: "got a table a table", and numbers echoed with 17 digits ("got 2.1000000000000001").
TEST(Scene, BadValuesAreQuotedAsWritten) {
  EXPECT_THAT(error_of(kMinimal + "seed = 2.1\n"), HasSubstr("got a number 2.1"));
  EXPECT_THAT(error_of(kMinimal + "seed = 2.1\n"), ::testing::Not(HasSubstr("2.10000")));
  const auto e = error_of("[domain]\nsize = [1e-2, 1e-2]\n[sizes]\nmedian_radius = { a = 1 }\n[packing]\ncount = 10\n");
  EXPECT_THAT(e, HasSubstr("median_radius: expected a number, got a table"));
  EXPECT_THAT(e, ::testing::Not(HasSubstr("a table a table")));
}

// Issue 15 item 4: spheres wider than the lateral period overlapped their own images (porosity -1.24, -34.3).
TEST(Scene, SpheresWiderThanThePeriodAreRefused) {
  EXPECT_THAT(error_of(kMinimal, {"domain.size=[1e-4, 1e-4]"}), HasSubstr("wider than the lateral period 0.0001 m"));
  EXPECT_THAT(error_of(kMinimal, {"domain.size=[2e-3, 2e-3]", "sizes.sigma=2.0"}), HasSubstr("overlaps its own periodic image"));
  EXPECT_THAT(error_of(kMinimal, {"domain.size=[2e-3, 2e-3]", "sizes.sigma=1.0"}), HasSubstr("widen [domain] size to at least"));
  // A sphere exactly as wide as the period touches its image: allowed (uniform, d = 2 r_o = 5e-4).
  EXPECT_EQ(error_of(kMinimal, {"domain.size=[5e-4, 1e-3]", "sizes.distribution=\"uniform\""}), "no error");
}

TEST(Scene, IntegerWhereAnIntegerIsNeeded) {
  EXPECT_THAT(error_of(kMinimal + "seed = 1.5\n"), HasSubstr("[packing] seed: expected an integer, got a number 1.5"));
}

TEST(Scene, OutOfRangeSaysWhatIsAllowed) {
  EXPECT_THAT(error_of(kMinimal + "initial_porosity = 1.2\n"), HasSubstr("[packing] initial_porosity: must be in (0, 1), got 1.2"));
  EXPECT_THAT(error_of(kMinimal + "porosity_index = 3\n"), HasSubstr("porosity_index I = 3 must be <= stable_sites N_s = 1"));
  EXPECT_THAT(error_of(R"([domain]
size = [1e-2, -1]
[sizes]
median_radius = 1e-3
[packing]
count = 10
)"), HasSubstr("s.toml:2:8: [domain] size: both lengths must be > 0"));
}

TEST(Scene, HeightAndCountAreExclusive) {
  EXPECT_THAT(error_of(R"([domain]
size = [1e-2, 1e-2]
height = 1e-2
[sizes]
median_radius = 1e-3
[packing]
count = 10
)"), HasSubstr("give exactly one of [domain] height"));
  EXPECT_THAT(error_of("[domain]\nsize = [1, 1]\n[sizes]\nmedian_radius = 0.1\n"), HasSubstr("neither is given"));
}

TEST(Scene, KeysOfAnotherDistributionAreRejected) {
  EXPECT_THAT(error_of(kMinimal, {"sizes.distribution=uniform", "sizes.sigma=0.5"}),
              HasSubstr("--set sizes.sigma=0.5: [sizes] sigma: applies to distribution = \"lognormal\" only"));
}

TEST(Scene, TableIsCheckedRowByRow) {
  const std::string head = "[domain]\nsize = [1e-2, 1e-2]\n[packing]\ncount = 10\n[sizes]\ndistribution = \"table\"\n";
  EXPECT_THAT(error_of(head + "table = [[1e-3, 0.0], [2e-3]]\n"), HasSubstr("row 2 must be [diameter (m), cumulative fraction]"));
  EXPECT_THAT(error_of(head + "table = [[1e-3, 0.0], [2e-3, 0.5]]\n"), HasSubstr("must run from 0 to 1"));
  const auto s = parse_scene(head + "table = [[1e-3, 0.0], [2e-3, 0.3], [4e-3, 1.0]]\ntable_basis = \"number\"\n", "s.toml");
  EXPECT_NEAR(s.size_distribution().cdf(1e-3), 0.3, 1e-12);
}

TEST(Scene, OverridesApplyBeforeValidation) {
  const auto s = parse_scene(kMinimal, "s.toml", {"packing.count=2500", "sizes.sigma=0.5", "analysis.rdf=false", "packing.seed=7"});
  EXPECT_EQ(*s.packing.count, 2500u);
  EXPECT_EQ(s.sizes.sigma, 0.5);
  EXPECT_FALSE(s.analysis.rdf);
  EXPECT_EQ(s.packing.seed, 7u);
  // A bare word is a string.
  EXPECT_EQ(parse_scene(kMinimal, "s.toml", {"sizes.distribution=uniform"}).sizes.distribution, Distribution::uniform);
}

TEST(Scene, BadOverridesNameTheOverride) {
  EXPECT_THAT(error_of(kMinimal, {"packing.count=-4"}), HasSubstr("--set packing.count=-4: [packing] count: must be an integer"));
  EXPECT_THAT(error_of(kMinimal, {"packing.cont=4"}), HasSubstr("--set packing.cont=4: [packing] unknown key 'cont'"));
  EXPECT_THAT(error_of(kMinimal, {"pack.count=4"}), HasSubstr("unknown section [pack] (did you mean 'packing'?)"));
  EXPECT_THAT(error_of(kMinimal, {"count=4"}), HasSubstr("usage: --set 'count=4': expected section.key=value"));
}

TEST(Scene, InvalidTomlGivesLineAndColumn) {
  EXPECT_THAT(error_of("[domain]\nsize = [1, \n"), HasSubstr("s.toml:2:13"));
  EXPECT_THAT(error_of("[domain]\nsize = [1, \n"), HasSubstr("not valid TOML"));
}

TEST(Scene, ResolvedEchoParsesToTheSameScene) {
  const auto a = parse_scene(kMinimal, "s.toml", {"analysis.radius_class_edges=[1e-4, 2e-4, 3.5e-4]", "packing.initial_porosity=0.4"});
  const auto text = to_toml(a, {"a note"});
  const auto b = parse_scene(text, "s.toml");
  EXPECT_EQ(to_toml(b), to_toml(parse_scene(to_toml(b), "s.toml")));
  EXPECT_EQ(b.domain.size_x, a.domain.size_x);
  EXPECT_EQ(b.sizes.median_radius, a.sizes.median_radius);
  EXPECT_EQ(b.sizes.sigma, a.sizes.sigma);
  EXPECT_EQ(b.packing.count, a.packing.count);
  EXPECT_EQ(b.packing.initial_porosity, a.packing.initial_porosity);
  EXPECT_EQ(b.analysis.radius_class_edges, a.analysis.radius_class_edges);
  EXPECT_EQ(b.analysis.contact_tolerance, a.analysis.contact_tolerance);
  EXPECT_THAT(text, HasSubstr("# a note"));
  EXPECT_THAT(text, HasSubstr("with --set analysis.radius_class_edges"));
}

TEST(Scene, ResolvedEchoKeepsFloatsFloats) {
  // size = [1, 1] written back as integers would still parse, but margin = 3 must stay 3.0 for TOML readers.
  const auto a = parse_scene("[domain]\nsize = [1, 1]\n[sizes]\nmedian_radius = 0.1\n[packing]\ncount = 10\n", "s.toml");
  EXPECT_THAT(to_toml(a), HasSubstr("size = [1.0, 1.0]"));
  EXPECT_THAT(to_toml(a), HasSubstr("margin = 3.0"));
}

TEST(Scene, JsonEchoIsTheResolvedScene) {
  const auto j = to_json(parse_scene(kMinimal, "s.toml"));
  EXPECT_THAT(j, HasSubstr("\"median_radius\""));
  EXPECT_THAT(j, HasSubstr("\"stable_sites\""));
}

const std::string kLattice = R"(
[sizes]
distribution = "uniform"
median_radius = 1e-4

[packing]
lattice = "sc"
solid_fraction = 0.343
)";

TEST(Scene, LatticeSetsThePeriodAndRejectsRandomKeys) {
  const auto s = parse_scene(kLattice, "s.toml");
  EXPECT_TRUE(s.is_lattice());
  EXPECT_NEAR(s.domain.size_x, std::cbrt(4.0 / 3.0 * 3.14159265358979 * 1e-12 / 0.343), 1e-15);
  EXPECT_FALSE(s.packing.rearrange);
  EXPECT_EQ(*s.packing.count, 1u);
  EXPECT_THAT(error_of(kLattice + "count = 5\n"), HasSubstr("applies to random packings only"));
  EXPECT_THAT(error_of(kLattice + "solid_fraction_ = 1\n"), HasSubstr("unknown key"));
  EXPECT_THAT(error_of(kLattice, {"packing.solid_fraction=0.6"}), HasSubstr("(0, 0.5235987755982988] (touching spheres)"));
  // Issue 15: the range was printed rounded, (0, 0.523599], and refused the value it showed (it is above pi / 6).
  EXPECT_THAT(error_of(kLattice, {"packing.solid_fraction=0.523599"}), HasSubstr("got 0.523599"));
  EXPECT_EQ(parse_scene(kLattice, "s.toml", {"packing.solid_fraction=0.5235987755982988"}).packing.solid_fraction, 0.5235987755982988);
  EXPECT_THAT(error_of(kLattice + "[domain]\nsize = [1, 1]\n"), HasSubstr("[domain] does not apply to a lattice"));
  EXPECT_THAT(error_of(kMinimal + "solid_fraction = 0.3\n"), HasSubstr("applies only with lattice"));
  std::string ln = kLattice;
  ln.replace(ln.find("\"uniform\""), 9, "\"lognormal\"");
  EXPECT_THAT(error_of(ln), HasSubstr("a lattice has one radius"));
  // The echo parses back to the same lattice.
  const auto again = parse_scene(to_toml(s), "echo");
  EXPECT_EQ(again.domain.size_x, s.domain.size_x);
  EXPECT_EQ(again.packing.lattice, packer::LatticeKind::sc);
}

TEST(Scene, FlowAccuracyPresetsSetMeshAndSolver) {
  const auto d = parse_scene(kMinimal, "s.toml");
  EXPECT_FALSE(d.has_flow);  // a packing-only scene asks for no flow
  EXPECT_EQ(d.mesh.cells_per_diameter, 32);
  EXPECT_EQ(d.flow.tolerance, 1e-4);
  const auto f = parse_scene(kMinimal + "[flow]\naccuracy = \"fine\"\n", "s.toml");
  EXPECT_TRUE(f.has_flow);
  EXPECT_EQ(f.mesh.cells_per_diameter, 64);
  EXPECT_EQ(f.flow.tolerance, 1e-5);
  const auto m = parse_scene(kMinimal + "[flow]\naccuracy = \"draft\"\n[mesh]\ncells_per_diameter = 20\n", "s.toml");
  EXPECT_EQ(m.mesh.cells_per_diameter, 20);  // an explicit key wins over the preset
  EXPECT_EQ(m.flow.tolerance, 1e-3);
  const auto again = parse_scene(to_toml(m), "echo");
  EXPECT_EQ(again.mesh.cells_per_diameter, 20);
  EXPECT_EQ(again.flow.accuracy, Accuracy::draft);
}

TEST(Scene, ExtrapolatedFrom32CellsPerDiameter) {
  EXPECT_TRUE(parse_scene(kLattice, "s.toml").flow.extrapolate);
  EXPECT_FALSE(parse_scene(kLattice + "[flow]\naccuracy = \"draft\"\n", "s.toml").flow.extrapolate);
  EXPECT_FALSE(parse_scene(kLattice + "[flow]\ntensor = true\n", "s.toml").flow.extrapolate);
  EXPECT_TRUE(parse_scene(kMinimal, "s.toml").flow.extrapolate);  // a random packing at standard
  EXPECT_FALSE(parse_scene(kMinimal + "[flow]\naccuracy = \"draft\"\n", "s.toml").flow.extrapolate);
  EXPECT_FALSE(parse_scene(kMinimal + "[flow]\nextrapolate = false\n", "s.toml").flow.extrapolate);
  EXPECT_TRUE(parse_scene(kMinimal + "[flow]\naccuracy = \"draft\"\nextrapolate = true\n", "s.toml").flow.extrapolate);
  EXPECT_THAT(error_of(kMinimal + "[flow]\nextrapolate = true\ntensor = true\n"), HasSubstr("one flow direction"));
  // The echo leaves the preset's keys to the preset, so that another accuracy changes them.
  const auto s = parse_scene(kMinimal + "[flow]\naccuracy = \"draft\"\n", "s.toml");
  const auto fine = parse_scene(to_toml(s), "echo", {"flow.accuracy=fine"});
  EXPECT_EQ(fine.mesh.cells_per_diameter, 64);
  EXPECT_EQ(fine.flow.tolerance, 1e-5);
}

TEST(Scene, ExtrapolationOrderFollowsTheMedium) {
  EXPECT_EQ(parse_scene(kLattice, "s.toml").flow.extrapolation_order, 2);  // h^2, the simple cubic array
  const auto random = parse_scene(kMinimal, "s.toml");
  EXPECT_EQ(random.flow.extrapolation_order, 1);  // linear in h, the quick start's packing
  const auto asked = parse_scene(kMinimal + "[flow]\nextrapolation_order = 2\n", "s.toml");
  EXPECT_EQ(asked.flow.extrapolation_order, 2);
  EXPECT_EQ(parse_scene(to_toml(asked), "echo").flow.extrapolation_order, 2);
  EXPECT_EQ(parse_scene(to_toml(random), "echo").flow.extrapolation_order, 1);
  // A lattice at standard extrapolates by default; its echo with another order still parses at draft,
  // whose default is not to extrapolate.
  const auto lattice = parse_scene(kLattice + "[flow]\nextrapolation_order = 1\n", "s.toml");
  const auto draft = parse_scene(to_toml(lattice), "echo", {"flow.accuracy=draft"});
  EXPECT_TRUE(draft.flow.extrapolate);
  EXPECT_EQ(draft.flow.extrapolation_order, 1);
  EXPECT_THAT(error_of(kMinimal + "[flow]\nextrapolate = false\nextrapolation_order = 1\n"), HasSubstr("only with extrapolate = true"));
  EXPECT_THAT(error_of(kMinimal + "[flow]\nextrapolate = true\nextrapolation_order = 3\n"), HasSubstr("extrapolation_order"));
}

TEST(Scene, MeshingDefaultsFollowTheMedium) {
  // docs/accuracy-cost.md, "snappyHexMesh's settings": a packing with 3 snapping iterations, a lattice with
  // 10; refinement level 1 and triangles of two surface cells for both.
  const auto packing = parse_scene(kMinimal, "s.toml");
  EXPECT_EQ(packing.mesh.refinement, 1);
  EXPECT_EQ(packing.mesh.snap_iterations, 3);
  EXPECT_EQ(packing.mesh.facet_size, 2.0);
  const auto lattice = parse_scene(kLattice, "s.toml");
  EXPECT_EQ(lattice.mesh.refinement, 1);
  EXPECT_EQ(lattice.mesh.snap_iterations, 10);
  EXPECT_EQ(lattice.mesh.facet_size, 2.0);
  const auto asked = parse_scene(kMinimal + "[mesh]\nrefinement = 0\nsnap_iterations = 10\nfacet_size = 1\n", "s.toml");
  const auto echo = parse_scene(to_toml(asked), "echo");
  EXPECT_EQ(echo.mesh.refinement, 0);
  EXPECT_EQ(echo.mesh.snap_iterations, 10);
  EXPECT_EQ(echo.mesh.facet_size, 1.0);
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nsnap_iterations = 0\n"), HasSubstr("snap_iterations"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nsnap_iterations = 2.5\n"), HasSubstr("snap_iterations"));
}

TEST(Scene, SamplesAreCheckedAndEchoed) {
  EXPECT_EQ(parse_scene(kMinimal, "s.toml").flow.samples, 1);
  const auto four = parse_scene(kMinimal + "[flow]\nsamples = 4\n", "s.toml");
  EXPECT_EQ(four.flow.samples, 4);
  EXPECT_EQ(parse_scene(to_toml(four), "echo").flow.samples, 4);
  EXPECT_THAT(to_toml(parse_scene(kMinimal + "[flow]\n", "s.toml")), ::testing::Not(HasSubstr("samples")));  // the default: not echoed
  EXPECT_THAT(error_of(kMinimal + "[flow]\nsamples = 0\n"), HasSubstr("[flow] samples: must be an integer in [1, 100], got 0"));
  EXPECT_THAT(error_of(kMinimal + "[flow]\nsamples = 2.5\n"), HasSubstr("expected an integer"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nbox_z = [1e-3, 2e-3]\n[flow]\nsamples = 2\n"), HasSubstr("give one or the other"));
  EXPECT_EQ(error_of(kMinimal + "[mesh]\nbox_z = [1e-3, 2e-3]\n[flow]\nsamples = 1\n"), "no error");
  EXPECT_THAT(error_of(kLattice + "[flow]\nsamples = 2\n"), HasSubstr("does not apply to a lattice"));
}

TEST(Scene, MeshAndFlowKeysAreChecked) {
  EXPECT_THAT(error_of(kMinimal + "[mesh]\ncontacts = \"glue\"\n"), HasSubstr("\"exact\", \"shrink\", \"enlarge\", \"bridge\""));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\ncontact_change = 0.02\n"), HasSubstr("applies to contacts"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nbox_z = [2, 1]\n"), HasSubstr("0 <= z0 < z1"));
  EXPECT_THAT(error_of(kMinimal + "[flow]\ntensor = true\ndirection = \"y\"\n"), HasSubstr("give one or the other"));
  EXPECT_THAT(error_of(kMinimal + "[flow]\nreynolds = 500\n"), HasSubstr("(0, 100]"));
  EXPECT_THAT(error_of(kMinimal + "[flow]\nviscosty = 1\n"), HasSubstr("did you mean 'viscosity'"));
  EXPECT_THAT(error_of(kLattice + "[mesh]\nbox_z = [0, 1]\n"), HasSubstr("does not apply to a lattice"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nbox_xy = [0.01, 0]\n"), HasSubstr("0 <= x0 < 0.01 and 0 <= y0 < 0.02"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nbox_xy = [0]\n"), HasSubstr("box_xy"));
  EXPECT_THAT(error_of(kLattice + "[mesh]\nbox_xy = [0, 0]\n"), HasSubstr("does not apply to a lattice"));
  // A fixed lateral origin is echoed, and read back the same.
  auto s = parse_scene(kMinimal + "[mesh]\nbox_xy = [0.001, 0.0125]\n", "s.toml");
  s.has_flow = true;
  const auto echo = parse_scene(to_toml(s), "echo");
  ASSERT_TRUE(echo.mesh.box_xy);
  EXPECT_EQ((*echo.mesh.box_xy)[0], 0.001);
  EXPECT_EQ((*echo.mesh.box_xy)[1], 0.0125);
  EXPECT_FALSE(parse_scene(kMinimal, "s.toml").mesh.box_xy);
}

TEST(Scene, MirrorFacesNeedALateralFlowAndAPacking) {
  // The default follows the flow: mirror for a lateral one, periodic where the flow crosses z, and for a lattice.
  EXPECT_EQ(parse_scene(kMinimal, "s.toml").mesh.z_faces, ZFaces::mirror);
  EXPECT_EQ(parse_scene(kMinimal + "[flow]\ndirection = \"z\"\n", "s.toml").mesh.z_faces, ZFaces::periodic);
  EXPECT_EQ(parse_scene(kMinimal + "[flow]\ntensor = true\n", "s.toml").mesh.z_faces, ZFaces::periodic);
  EXPECT_EQ(parse_scene(kLattice, "s.toml").mesh.z_faces, ZFaces::periodic);
  // Echoed only where it is not the default, so that the echo with another flow takes that flow's default.
  auto s = parse_scene(kMinimal + "[mesh]\nz_faces = \"periodic\"\n", "s.toml");
  EXPECT_EQ(s.mesh.z_faces, ZFaces::periodic);
  s.has_flow = true;
  EXPECT_THAT(to_toml(s), HasSubstr("z_faces = 'periodic'"));
  EXPECT_EQ(parse_scene(to_toml(s), "echo").mesh.z_faces, ZFaces::periodic);
  auto d = parse_scene(kMinimal, "s.toml");
  d.has_flow = true;
  EXPECT_THAT(to_toml(d), HasSubstr("# z_faces = 'mirror'  (the default for this flow)"));
  EXPECT_EQ(parse_scene(to_toml(d), "echo", {"flow.direction=\"z\""}).mesh.z_faces, ZFaces::periodic);
  EXPECT_EQ(parse_scene(kMinimal + "[mesh]\nz_faces = \"mirror\"\n[flow]\ndirection = \"y\"\n", "s.toml").mesh.z_faces, ZFaces::mirror);
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nz_faces = \"mirror\"\n[flow]\ndirection = \"z\"\n"),
              ::testing::AllOf(HasSubstr("[mesh] z_faces"), HasSubstr("no flow crosses them")));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nz_faces = \"mirror\"\n[flow]\ntensor = true\n"), HasSubstr("(and no tensor)"));
  EXPECT_THAT(error_of(kLattice + "[mesh]\nz_faces = \"mirror\"\n"), HasSubstr("does not apply to a lattice"));
  EXPECT_THAT(error_of(kMinimal + "[mesh]\nz_faces = \"mirrored\"\n"), HasSubstr("\"periodic\", \"mirror\""));
}

TEST(Scene, MissingFileIsAnInputError) {
  EXPECT_THROW(load_scene("/nonexistent/scene.toml"), common::InputError);
}

// One list of keys (known_keys) for the parser, the echo and the reference: docs/scene-reference.md lists every
// key of every section, in that order, and no other; the resolved echo writes no other.
TEST(Scene, TwoScenesAreTheSameByTheirKeysNotTheirText) {
  const std::string a = "# a comment\n[domain]\nsize = [2e-3, 2e-3]\n[mesh]\ncells_per_diameter = 16\n";
  EXPECT_TRUE(same_scene_text(a, "[domain]\nsize = [0.002, 0.002]  # the same numbers\n[mesh]\ncells_per_diameter = 16\n"));
  EXPECT_FALSE(same_scene_text(a, "[domain]\nsize = [2e-3, 2e-3]\n[mesh]\ncells_per_diameter = 24\n"));
  EXPECT_TRUE(same_scene_text(a, "[domain]\nsize = [2e-3, 2e-3]\n[mesh]\ncells_per_diameter = 24\n", {"mesh"}));
  EXPECT_FALSE(same_scene_text(a, "[domain\nsize = ")) << "not TOML";
}

// docs/scene-reference.md's key tables are the key table printed (scripts/update_scene_reference.py writes them).
// An enum's values are its key's choices in order, and a scene gives each by its name.
TEST(SceneKeys, EachChoiceIsItsEnumsValue) {
  EXPECT_EQ(name_of(Distribution::table), "table");
  EXPECT_EQ(name_of(TableBasis::number), "number");
  EXPECT_EQ(name_of(Preset::rlp), "rlp");
  EXPECT_EQ(name_of(packer::LatticeKind::fcc), packer::to_string(packer::LatticeKind::fcc));
  EXPECT_EQ(name_of(CorrelationModel::exponential), "exponential");
  EXPECT_EQ(name_of(Contacts::bridge), "bridge");
  EXPECT_EQ(name_of(StlFormat::ascii), "ascii");
  EXPECT_EQ(name_of(Accuracy::fine), "fine");
  EXPECT_EQ(name_of(Axis::z), "z");
  const auto sc = parse_scene(kMinimal, "s.toml", {"flow.direction=\"z\"", "mesh.contacts=\"bridge\"", "mesh.stl=\"ascii\"", "flow.accuracy=\"fine\""});
  EXPECT_EQ(sc.flow.direction, Axis::z);
  EXPECT_EQ(sc.mesh.contacts, Contacts::bridge);
  EXPECT_EQ(sc.mesh.stl, StlFormat::ascii);
  EXPECT_EQ(sc.flow.accuracy, Accuracy::fine);
  EXPECT_EQ(parse_scene(to_toml(sc), "echo").flow.direction, Axis::z);
}

TEST(SceneKeys, TheReferencePrintsTheKeyTable) {
  std::ifstream in(std::string(POREPACK_TEST_DATA) + "/../../docs/scene-reference.md");
  ASSERT_TRUE(in) << "docs/scene-reference.md";
  std::map<std::string, std::string> tables;  // section ("" for the top level) -> its table on the page
  std::string line, section = "-";
  while (std::getline(in, line)) {
    if (line.rfind("## `[", 0) == 0) section = line.substr(5, line.find(']') - 5);
    else if (line.rfind("## Top level", 0) == 0) section = "";
    else if (line.rfind("## ", 0) == 0) section = "-";
    else if (line.rfind("|", 0) == 0 && section != "-") tables[section] += line + "\n";
  }
  EXPECT_EQ(tables[""], reference_table(""));
  for (const auto& s : known_keys())
    EXPECT_EQ(tables[s.section], reference_table(s.section)) << "[" << s.section << "]: run scripts/update_scene_reference.py";
  EXPECT_EQ(tables.size(), known_keys().size() + 1);
}

// Every range of the key table is the parser's: a value on a closed end is taken, on an open end or outside refused.
TEST(SceneKeys, TheTablesRangesAreWhatTheParserTakes) {
  int probed = 0;
  for (const auto& k : key_specs()) {
    if (!k.range || k.section == "domain" || k.section == "correlation" || k.key == "porosity_index" || k.key == "count") continue;
    const auto& r = *k.range;
    std::vector<std::string> context;  // what makes the key apply
    if (k.section == "sizes") context = {"sizes.distribution=\"lognormal\"", "sizes.median_radius=1e-4"};
    if (k.key == "pilot_count") context = {"packing.target_porosity=0.4"};
    if (k.key == "contact_change") context = {"mesh.contacts=\"shrink\""};
    if (k.key == "extrapolation_order") context = {"flow.extrapolate=true"};
    if (k.key == "stable_sites") context = {"packing.porosity_index=1"};
    auto with = [&](double v) {
      auto sets = context;
      sets.push_back(fmt::format("{}.{}={}", k.section, k.key, k.type == "integer" ? fmt::format("{:.0f}", v) : fmt::format("{:.17g}", v)));
      return sets;
    };
    auto refused = [&](double v) { return error_of(kMinimal, with(v)).find(fmt::format("[{}] {}: must be", k.section, k.key)) != std::string::npos; };
    for (const auto& [end, open] : {std::pair{r.lo, r.lo_open}, std::pair{r.hi, r.hi_open}}) {
      if (!std::isfinite(end) || std::abs(end) > 1e15) continue;
      EXPECT_EQ(refused(end), open) << k.section << "." << k.key << " = " << end;
      ++probed;
    }
    EXPECT_TRUE(refused(r.lo - 1)) << k.section << "." << k.key;
  }
  EXPECT_GE(probed, 30);
}

TEST(SceneKeys, TheEchoWritesKnownKeysOnlyAndTheParserTakesThemAll) {
  auto known = [](const std::string& section, const std::string& key) {
    for (const auto& s : known_keys())
      if (s.section == section) return std::find(s.keys.begin(), s.keys.end(), key) != s.keys.end();
    return false;
  };
  for (const std::string& text :
       {kMinimal + "[flow]\naccuracy = \"standard\"\ntolerance = 1e-6\n[mesh]\nbox_z = [1e-3, 3e-3]\ncontacts = \"shrink\"\n",
        std::string("[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"fcc\"\nsolid_fraction = 0.5\n[flow]\n"),
        kMinimal + "[correlation]\nlengths = [2e-3, 2e-3, 1e-3]\nseed = 4\n[analysis]\nradius_class_edges = [0, 1e-4, 1e-3]\n"}) {
    const std::string echo = to_toml(parse_scene(text, "s.toml"));
    std::istringstream lines(echo);
    std::string line, section;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == '#' || line[0] == ' ' || line[0] == ']') continue;
      if (line[0] == '[') {
        section = line.substr(1, line.find(']') - 1);
        continue;
      }
      const std::string key = line.substr(0, line.find(' '));
      if (section.empty()) EXPECT_EQ(key, "description");
      else EXPECT_TRUE(known(section, key)) << "[" << section << "] " << key << " in\n" << echo;
    }
  }
  for (const auto& s : known_keys())
    for (const auto& k : s.keys) EXPECT_THAT(error_of(kMinimal, {s.section + "." + k + "=0"}), ::testing::Not(HasSubstr("unknown key")))
        << s.section << "." << k;
}

// The defaults the key table states are the ones the parser fills in: each key whose default is a plain value (a
// number, a quoted string, a boolean, an array) against the resolved echo of a scene that leaves it out.
TEST(SceneKeys, TheReferencesDefaultsAreTheParsers) {
  // The echoes of scenes that give as few keys as they can: a random packing with [mesh] and [flow], and a lattice.
  std::map<std::string, std::string> echoed;
  for (const std::string& text :
       {kMinimal + "[mesh]\n[flow]\n[correlation]\nlengths = [2e-3, 2e-3, 1e-3]\n",
        std::string("[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"sc\"\nsolid_fraction = 0.3\n")}) {
    std::istringstream lines(to_toml(parse_scene(text, "s.toml")));
    std::string line, section;
    while (std::getline(lines, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (line[0] == '[') {
        section = line.substr(1, line.find(']') - 1);
        continue;
      }
      const auto eq = line.find(" = ");
      std::string value = line.substr(eq + 3);
      value = value.substr(0, value.find("  #"));
      echoed.emplace(section + "." + line.substr(0, eq), value);
    }
  }
  auto same = [](std::string doc, std::string echo) {
    auto strip = [](std::string v) {
      v.erase(std::remove(v.begin(), v.end(), ' '), v.end());
      std::replace(v.begin(), v.end(), '\'', '"');
      return v;
    };
    doc = strip(doc), echo = strip(echo);
    char* end = nullptr;
    const double d = std::strtod(doc.c_str(), &end);
    if (end && *end == '\0' && !doc.empty()) return std::abs(d - std::strtod(echo.c_str(), nullptr)) <= 1e-12 * std::abs(d);
    return doc == echo;
  };
  int checked = 0;
  for (const auto& k : key_specs()) {
    if (k.section.empty()) continue;
    std::string def = k.default_text;
    if (def.size() > 2 && def.front() == '`' && def.back() == '`') def = def.substr(1, def.size() - 2);
    const bool plain = def.find_first_of("(),;:") == std::string::npos && def.find(" or ") == std::string::npos &&
                       def.find("from") == std::string::npos && def.rfind("required", 0) != 0 && def != "—" && def != "none";
    const auto e = echoed.find(k.section + "." + k.key);
    if (!plain || e == echoed.end()) continue;
    ++checked;
    EXPECT_TRUE(same(def, e->second)) << "[" << k.section << "] " << k.key << ": the table says " << def << ", the parser " << e->second;
    // The value the parser fills in is the one the row shows.
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string>) {
            EXPECT_EQ("\"" + v + "\"", def) << k.key;
          } else if constexpr (std::is_same_v<V, bool>) {
            EXPECT_EQ(v ? "true" : "false", def) << k.key;
          } else if constexpr (!std::is_same_v<V, std::monostate>) {
            EXPECT_TRUE(same(def, fmt::format("{}", v))) << k.key;
          }
        },
        k.plain_default);
  }
  EXPECT_GE(checked, 25) << "too few defaults compared: has the reference's table changed shape?";
  RecordProperty("defaults_compared", checked);
}

}  // namespace
}  // namespace porepack::scene
