// foam_cases without OpenFOAM: the files a case has, and k read back from a run's outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "common/error.hpp"
#include "foam_cases/case_info.hpp"
#include "foam_cases/case_writer.hpp"
#include "foam_cases/medium.hpp"
#include "foam_cases/permeability.hpp"
#include "packer/lattice.hpp"

namespace porepack::foam_cases {
namespace {
namespace fs = std::filesystem;
using meshing::Vec3;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / fs::path("porepack-case-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                               "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

meshing::MeshPlan sc_plan() {
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 1e-4, 0.343, {1, 1, 1});
  meshing::MeshSpec spec;
  spec.cells_per_diameter = 16;
  return meshing::plan_mesh(lat.spheres, {Vec3::Zero(), Vec3(lat.domain.size_x, lat.domain.size_y, lat.domain.height)}, spec);
}

TEST(CaseWriter, WritesACompleteCase) {
  TempDir dir;
  const auto plan = sc_plan();
  FlowSpec flow;
  CaseFacts facts;
  facts.lattice = LatticeFacts{"sc", 0.343, 1e-4, 2.3e-4, {1, 1, 1}};
  write_case(dir.path, plan, meshing::build_surface(plan), flow, false, "# scene\n", facts);
  for (const char* f : {"system/blockMeshDict", "system/snappyHexMeshDict", "system/controlDict", "system/fvSchemes", "system/fvSolution",
                        "system/decomposeParDict", "constant/transportProperties", "constant/turbulenceProperties", "constant/fvOptions",
                        "constant/triSurface/spheres.stl", "0.orig/U", "0.orig/p", "Allrun", "Allclean", "run_functions", "README.md",
                        "case.json", "scene.toml", "spheres.vtp"})
    EXPECT_TRUE(fs::exists(dir.path / f)) << f;
  EXPECT_NE(fs::status(dir.path / "Allrun").permissions() & fs::perms::owner_exec, fs::perms::none);
  EXPECT_THAT(slurp(dir.path / "system/blockMeshDict"), ::testing::HasSubstr(fmt::format("({} {} {})", plan.cells[0], plan.cells[1], plan.cells[2])));
  // Plain patches while snappyHexMesh meshes (on any number of ranks), coupled afterwards by createPatch.
  EXPECT_THAT(slurp(dir.path / "system/blockMeshDict"), ::testing::HasSubstr("z_max_open { type patch;"));
  const std::string create = slurp(dir.path / "system/createPatchDict");
  EXPECT_THAT(create, ::testing::HasSubstr("name z_min;"));
  EXPECT_THAT(create, ::testing::HasSubstr("type cyclicAMI;\n            neighbourPatch z_max;"));
  EXPECT_THAT(create, ::testing::HasSubstr(fmt::format("separationVector (0 0 {:.12g});", plan.box.size().z())));
  EXPECT_THAT(create, ::testing::HasSubstr("patches (z_max_open);"));
  EXPECT_THAT(slurp(dir.path / "Allrun"), ::testing::HasSubstr("\n  meshPore\n"));
  EXPECT_THAT(slurp(dir.path / "system/fvSchemes"), ::testing::HasSubstr("div(phi,U) bounded Gauss linear;"));  // creeping
  EXPECT_THAT(slurp(dir.path / "constant/transportProperties"), ::testing::HasSubstr("nu              1e-06;"));
  const auto info = nlohmann::json::parse(slurp(dir.path / "case.json"));
  EXPECT_EQ(info["lattice"]["kind"], "sc");
  EXPECT_EQ(info["regime"], "creeping");
  EXPECT_NEAR(info["reynolds"].get<double>(), 1e-3, 1e-15);
}

TEST(CaseWriter, MirrorFacesAreSymmetryPatchesAndTheSidesStayCyclic) {
  TempDir dir;
  // Two spheres of a "packing", one cut by the bottom face, one by the top.
  meshing::Box box{Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3)};
  box.z_periodic = false;
  meshing::MeshSpec spec;
  spec.cells_per_diameter = 8;
  const auto plan = meshing::plan_mesh({{Vec3(5e-4, 5e-4, 5e-4), 2e-4}, {Vec3(2e-4, 2e-4, -0.5e-4), 1.5e-4}, {Vec3(7e-4, 7e-4, 1.1e-3), 2e-4}}, box, spec);
  EXPECT_EQ(plan.tile.spheres.size(), 3u);
  EXPECT_EQ(plan.diameter, 4e-4);  // the one centred in the box
  CaseFacts facts;
  write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", facts);
  const std::string create = slurp(dir.path / "system/createPatchDict");
  EXPECT_THAT(create, ::testing::HasSubstr("name z_min;\n        patchInfo\n        {\n            type symmetry;"));
  EXPECT_THAT(create, ::testing::HasSubstr("name z_max;\n        patchInfo\n        {\n            type symmetry;"));
  EXPECT_THAT(create, ::testing::Not(::testing::HasSubstr("neighbourPatch z_")));
  EXPECT_THAT(create, ::testing::HasSubstr("neighbourPatch x_max;"));
  EXPECT_THAT(create, ::testing::HasSubstr("neighbourPatch y_min;"));
  EXPECT_THAT(slurp(dir.path / "README.md"), ::testing::HasSubstr("symmetry planes"));
  const auto info = nlohmann::json::parse(slurp(dir.path / "case.json"));
  EXPECT_EQ(info["box"]["z_faces"], "mirror");
  EXPECT_FALSE(case_info_from_json(info).z_periodic);
}

// checkPoreMesh (run_functions) with OpenFOAM replaced by stubs: the first checkMesh reports the
// line `broken` (none if empty) for a mesh of 100000 cells, of which topoSet finds `bad` to cut; the
// check after subsetMesh a clean mesh. Returns the exit code.
int check_pore_mesh_with_stubs(const fs::path& case_dir, const std::string& broken, int bad, bool broken_after = false) {
  const fs::path bin = case_dir / "stub-bin";
  fs::create_directories(bin);
  auto stub = [&](const std::string& name, const std::string& body) {
    std::ofstream(bin / name) << "#!/usr/bin/env bash\n" << body << "\n";
    fs::permissions(bin / name, fs::perms::owner_all);
  };
  // checkMesh writes nonOrthoFaces for any face beyond 70 degrees; the second check (after subsetMesh)
  // finds the mesh clean, or still broken if `broken_after`.
  stub("checkMesh", fmt::format("echo '    cells:            100000'\necho '    Number of regions: 1 (OK).'\n"
                                "if [[ -n '{0}' && ( ! -f log.subsetMesh || -n '{1}' ) ]]; then echo '{0}'; fi\n"
                                "mkdir -p constant/polyMesh/sets; echo written-by-checkMesh >constant/polyMesh/sets/nonOrthoFaces",
                                broken, broken_after ? "yes" : ""));
  // topoSet reads every set the dictionary names: checkPoreMesh writes the ones that do not apply,
  // empty. It cuts the cells of checkMesh's nonOrthoFaces only on a mesh with faces beyond 90 degrees.
  const bool folded = broken.find("non-orthogonality errors") != std::string::npos;
  stub("topoSet", fmt::format("[[ \"$*\" == '-constant -dict system/topoSetDict.cut' ]] || exit 3\n"
                              "for s in zeroVolumeCells wrongOrientedFaces nonOrthoFaces; do test -f constant/polyMesh/sets/$s || exit 4; done\n"
                              "grep -q written-by-checkMesh constant/polyMesh/sets/nonOrthoFaces; [[ $? -eq {1} ]] || exit 5\n"
                              "for n in 1 2 {0} 99999; do echo \"    cellSet keep now size $n\"; done",
                              bad, folded ? 0 : 1));
  stub("subsetMesh", "[[ \"$*\" == 'keep -patch spheres -overwrite' ]]");
  const std::string cmd = fmt::format("cd '{}' && PATH='{}':$PATH bash -c '. ./run_functions && checkPoreMesh' >stub.out 2>&1",
                                      case_dir.string(), bin.string());
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CaseWriter, AFewBrokenCellsAreCutOutAndManyStopAllrun) {
  const auto plan = sc_plan();
  const std::string inverted = " ***Zero or negative cell volume detected.  Minimum negative volume: -3.5e-16, Number of negative volume cells: 2";
  const std::string folded = " ***Number of non-orthogonality errors: 24.";
  const std::string wrong = " ***Error in face pyramids: 2 faces are incorrectly oriented.";
  const std::string skewed = " ***Max skewness = 8.1, 55 highly skew faces detected which may impair the quality of the results";
  struct Case {
    std::string broken;
    int bad;
    int rc;
  };
  for (const auto& c : {Case{"", 0, 0}, Case{skewed, 0, 0}, Case{inverted, 2, 0}, Case{folded, 10, 0}, Case{wrong, 1, 0}, Case{inverted, 11, 1}}) {
    TempDir dir;
    write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
    EXPECT_THAT(slurp(dir.path / "run_functions"), ::testing::HasSubstr("\n  checkPoreMesh\n"));
    const int rc = check_pore_mesh_with_stubs(dir.path, c.broken, c.bad);
    EXPECT_EQ(rc, c.rc) << c.broken << slurp(dir.path / "stub.out");
    const bool cut = c.rc == 0 && c.bad > 0;  // one in 10^4 of the stub's 100000 cells at most
    EXPECT_EQ(fs::exists(dir.path / "log.subsetMesh"), cut) << c.broken;
    EXPECT_EQ(fs::exists(dir.path / "log.checkMesh.cut"), cut) << c.broken;
    if (c.rc != 0) {
      EXPECT_THAT(slurp(dir.path / "stub.out"), ::testing::HasSubstr("11 broken cells of 100000"));
    }
  }
  // A cut that leaves the mesh broken stops Allrun.
  TempDir dir;
  write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
  EXPECT_EQ(check_pore_mesh_with_stubs(dir.path, wrong, 1, true), 1);
  EXPECT_THAT(slurp(dir.path / "stub.out"), ::testing::HasSubstr("broken cells are left after cutting"));
}

// runFlow (run_functions) with OpenFOAM replaced by stubs. simpleFoam converges, diverges (the guard's
// words in its log) unless system/fvSolution.retry exists, or always diverges. Returns the exit code.
enum class StubFlow { converges, converges_on_retry, diverges };
int run_flow_with_stubs(const fs::path& case_dir, int np, StubFlow mode) {
  const fs::path bin = case_dir / "stub-bin";
  fs::create_directories(bin);
  auto stub = [&](const std::string& name, const std::string& body) {
    std::ofstream(bin / name) << "#!/usr/bin/env bash\n" << body << "\n";
    fs::permissions(bin / name, fs::perms::owner_all);
  };
  const char* diverges = mode == StubFlow::converges ? "false" : mode == StubFlow::diverges ? "true" : "[[ ! -f system/fvSolution.retry ]]";
  stub("simpleFoam", fmt::format("if {}; then mkdir -p 500; echo '    equationInitialResidual: diverging condition satisfied'; "
                                 "else echo 'SIMPLE solution converged in 53 iterations'; fi",
                                 diverges));
  stub("mpirun", "[[ $1 == -np ]] && shift 2; exec \"$@\"");
  for (const char* app : {"decomposePar", "reconstructPar", "foamDictionary"}) stub(app, "true");
  const std::string cmd = fmt::format("cd '{}' && PATH='{}':$PATH NP={} bash -c '. ./run_functions && runFlow' >stub.out 2>&1",
                                      case_dir.string(), bin.string(), np);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CaseWriter, ADivergedSimplecRunIsRunAgainWithSimple) {
  const auto plan = sc_plan();
  for (const int np : {1, 2}) {
    TempDir dir;
    write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
    EXPECT_THAT(slurp(dir.path / "system/fvSolution"), ::testing::HasSubstr("#includeIfPresent \"fvSolution.retry\""));
    EXPECT_THAT(slurp(dir.path / "system/fvSolution.simple"), ::testing::HasSubstr("consistent no;"));
    EXPECT_THAT(slurp(dir.path / "Allclean"), ::testing::HasSubstr("system/fvSolution.retry"));
    EXPECT_EQ(run_flow_with_stubs(dir.path, np, StubFlow::converges_on_retry), 0) << np << slurp(dir.path / "stub.out");
    EXPECT_THAT(slurp(dir.path / "log.simpleFoam.simplec"), ::testing::HasSubstr("diverging condition satisfied"));
    EXPECT_THAT(slurp(dir.path / "log.simpleFoam"), ::testing::HasSubstr("converged in 53 iterations"));
    EXPECT_TRUE(fs::exists(dir.path / "system/fvSolution.retry"));
    EXPECT_EQ(fs::exists(dir.path / "log.decomposePar.simplec"), np > 1);
    // The diverged run's fields were removed before the second run: the stub makes 500/ only when it diverges.
    EXPECT_FALSE(fs::exists(dir.path / "500"));
    EXPECT_THAT(slurp(dir.path / "stub.out"), ::testing::HasSubstr("running it again with SIMPLE"));
  }
  {  // A run that converges at once keeps SIMPLEC, even where an earlier run left a retry file.
    TempDir dir;
    write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
    std::ofstream(dir.path / "system/fvSolution.retry") << "// stale\n";
    EXPECT_EQ(run_flow_with_stubs(dir.path, 1, StubFlow::converges), 0) << slurp(dir.path / "stub.out");
    EXPECT_FALSE(fs::exists(dir.path / "system/fvSolution.retry"));
    EXPECT_FALSE(fs::exists(dir.path / "log.simpleFoam.simplec"));
  }
  TempDir dir;
  write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
  EXPECT_EQ(run_flow_with_stubs(dir.path, 1, StubFlow::diverges), 1);
  EXPECT_THAT(slurp(dir.path / "stub.out"), ::testing::HasSubstr("diverged with SIMPLEC and again with under-relaxed SIMPLE"));
}

// Issue 15: `./Allrun -np` without a number looped forever (`shift 2` with one argument left).
TEST(CaseWriter, AllrunRefusesAMissingOrBadRankCount) {
  TempDir dir;
  const auto plan = sc_plan();
  write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {});
  for (const auto& [args, message] : {std::pair{"-np", "-np needs a number of MPI ranks"}, std::pair{"-np 0", "positive integer, got '0'"},
                                      std::pair{"-np two", "positive integer, got 'two'"}, std::pair{"-n 2", "unknown option '-n'"}}) {
    const std::string cmd = "cd " + dir.path.string() + " && timeout 20 ./Allrun " + args + " >out.txt 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 2) << args << ": " << slurp(dir.path / "out.txt");  // 124: timed out
    EXPECT_THAT(slurp(dir.path / "out.txt"), ::testing::HasSubstr(message)) << args;
    EXPECT_FALSE(fs::exists(dir.path / "log.blockMesh")) << args;
  }
}

// porepack run meshes (./Allrun -mesh) and solves (./Allrun -solve) as two stages, and before solving again removes
// only the flow (./Allclean -flow). OpenFOAM replaced by stubs that leave what each step leaves.
TEST(CaseWriter, AllrunMeshesAndSolvesAsTwoPhasesAndAllcleanFlowKeepsTheMesh) {
  TempDir dir;
  const auto plan = sc_plan();
  write_case(dir.path, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {}, &plan);
  const fs::path bin = dir.path / "stub-bin";
  fs::create_directories(bin);
  auto stub = [&](const std::string& name, const std::string& body) {
    std::ofstream(bin / name) << "#!/usr/bin/env bash\n" << body << "\n";
    fs::permissions(bin / name, fs::perms::owner_all);
  };
  stub("blockMesh", "mkdir -p constant/polyMesh && touch constant/polyMesh/owner");
  stub("surfaceCheck", "echo 'Surface is closed.'; echo 'Surface has no illegal triangles.'");
  stub("checkMesh", "echo 'Number of regions: 1 (OK)'");
  stub("simpleFoam", "mkdir -p 53 && echo 'SIMPLE solution converged in 53 iterations'");
  for (const char* app : {"snappyHexMesh", "createPatch", "foamDictionary", "topoSet", "subsetMesh", "decomposePar"}) stub(app, "true");
  auto run = [&](const std::string& script) {
    const std::string cmd = fmt::format("cd '{}' && PATH='{}':$PATH {} >stub.out 2>&1", dir.path.string(), bin.string(), script);
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  const fs::path& c = dir.path;
  EXPECT_EQ(run("./Allrun -solve"), 1);
  EXPECT_THAT(slurp(c / "stub.out"), ::testing::HasSubstr("no mesh in"));
  EXPECT_EQ(run("./Allrun -mesh"), 0) << slurp(c / "stub.out");
  for (const auto* d : {"", "coarse/"}) {
    EXPECT_TRUE(fs::exists(c / d / "log.snappyHexMesh")) << d;
    EXPECT_TRUE(fs::exists(c / d / "constant/polyMesh/owner")) << d;
    EXPECT_FALSE(fs::exists(c / d / "log.simpleFoam")) << d;
  }
  EXPECT_EQ(run("./Allrun -solve"), 0) << slurp(c / "stub.out");
  for (const auto* d : {"", "coarse/"}) EXPECT_TRUE(fs::exists(c / d / "log.simpleFoam")) << d;
  EXPECT_EQ(run("./Allclean -flow"), 0) << slurp(c / "stub.out");
  for (const auto* d : {"", "coarse/"}) {
    EXPECT_FALSE(fs::exists(c / d / "log.simpleFoam")) << d;
    EXPECT_FALSE(fs::exists(c / d / "53")) << d;
    EXPECT_TRUE(fs::exists(c / d / "log.snappyHexMesh")) << d << ": the mesh's log stays";
    EXPECT_TRUE(fs::exists(c / d / "constant/polyMesh/owner")) << d;
  }
  EXPECT_EQ(run("./Allrun -solve"), 0) << slurp(c / "stub.out");
  EXPECT_EQ(run("./Allclean -all"), 2);
  EXPECT_EQ(run("./Allclean"), 0);
  EXPECT_FALSE(fs::exists(c / "constant/polyMesh"));
  EXPECT_FALSE(fs::exists(c / "coarse/log.snappyHexMesh"));
}

// porepack run keeps a mesh when it writes a case again for another flow: move_mesh takes every mesh product.
TEST(CaseWriter, MoveMeshTakesTheMeshAndItsLogsOnly) {
  TempDir dir;
  const struct {
    fs::path path;
  } from{dir.path / "old"}, to{dir.path / "new"};
  const auto plan = sc_plan();
  for (const auto* d : {&from.path, &to.path}) {
    fs::create_directories(*d);
    write_case(*d, plan, meshing::build_surface(plan), FlowSpec{}, false, "# scene\n", {}, &plan);
  }
  for (const char* f : {"constant/polyMesh/owner", "processor0/constant/polyMesh/owner", "log.snappyHexMesh", "log.checkMesh.cut",
                        "coarse/constant/polyMesh/owner", "coarse/log.blockMesh", "log.simpleFoam", "results.json"}) {
    fs::create_directories((from.path / f).parent_path());
    std::ofstream(from.path / f) << f;
  }
  move_mesh(from.path, to.path, true);
  for (const char* f : {"constant/polyMesh/owner", "processor0/constant/polyMesh/owner", "log.snappyHexMesh", "log.checkMesh.cut",
                        "coarse/constant/polyMesh/owner", "coarse/log.blockMesh"}) {
    EXPECT_EQ(slurp(to.path / f), f);
    EXPECT_FALSE(fs::exists(from.path / f)) << f;
  }
  for (const char* f : {"log.simpleFoam", "results.json"}) {
    EXPECT_FALSE(fs::exists(to.path / f)) << f << ": the flow is not the mesh";
    EXPECT_TRUE(fs::exists(from.path / f)) << f;
  }
  std::ofstream(from.path / "log.blockMesh") << "again";
  std::ofstream(to.path / "log.blockMesh") << "there";
  EXPECT_THROW(move_mesh(from.path, to.path, false), common::InternalError);
}

TEST(CaseWriter, InertiaOnlyWhenReynoldsMatters) {
  FlowSpec f;
  EXPECT_TRUE(f.creeping());
  f.reynolds = 0.005;
  EXPECT_TRUE(f.creeping());
  f.reynolds = 1.0;
  EXPECT_FALSE(f.creeping());
  TempDir dir;
  const auto plan = sc_plan();
  write_case(dir.path, plan, meshing::build_surface(plan), f, true, "", {});
  EXPECT_THAT(slurp(dir.path / "system/fvSchemes"), ::testing::HasSubstr("linearUpwind"));
  EXPECT_EQ(slurp(dir.path / "constant/triSurface/spheres.stl").rfind("solid spheres", 0), 0u);  // ASCII on request
}

TEST(CaseWriter, TensorHasThreeRuns) {
  TempDir dir;
  const auto plan = sc_plan();
  FlowSpec f;
  f.directions = {0, 1, 2};
  write_case(dir.path, plan, meshing::build_surface(plan), f, false, "", {});
  EXPECT_TRUE(fs::exists(dir.path / "flow_y/constant/fvOptions"));
  EXPECT_THAT(slurp(dir.path / "flow_z/constant/fvOptions"), ::testing::HasSubstr("Ubar            (0 0 "));
  EXPECT_THAT(slurp(dir.path / "Allrun"), ::testing::HasSubstr("cd flow_z"));
}

// A solved run as OpenFOAM v1912 writes it (formats checked against real runs: docs/flow.md).
void fake_run(const fs::path& d, double gradient, const std::string& integral, double fluid_volume, bool finished = true) {
  fs::create_directories(d / "postProcessing/flowRate/0");
  std::ofstream(d / "postProcessing/flowRate/0/volFieldValue.dat")
      << "# Region          : all region0\n# Cells           : 1000\n# Volume          : " << fluid_volume
      << "\n# Time            \tvolIntegrate(U)\n1                 \t(0 0 0)\n2                 \t" << integral << "\n";
  std::ofstream log(d / "log.simpleFoam");
  log << "Time = 1\n\nPressure gradient source: uncorrected Ubar = 1, pressure gradient = 0.5\n"
      << "Time = 2\n\nPressure gradient source: uncorrected Ubar = 1, pressure gradient = " << gradient
      << "\nExecutionTime = 1.5 s  ClockTime = 2 s\n\nSIMPLE solution converged in 2 iterations\n";
  if (finished) log << "\nEnd\n\n";
}

void write_info(const fs::path& d, const CaseInfo& info) { std::ofstream(d / "case.json") << to_json(info).dump(); }

// The case.json of a lattice box of 8 m^3 at porosity 0.4, D = 0.5 m, 12 cells per D.
CaseInfo fake_info() {
  CaseInfo c;
  c.facts.lattice = LatticeFacts{"sc", 0.343, 0.5, 2, {1, 1, 1}};
  c.box_hi = {2, 2, 2};
  c.box_volume = 8.0;
  c.diameter = 0.5;
  c.viscosity = 1e-3, c.density = 1000;
  c.regime = "creeping";
  c.runs = {{".", "x", 1.0}};
  c.mesh.cells_per_diameter = 12, c.mesh.surface_cell = 0.04;
  c.contacts = "exact";
  c.porosity_packed = c.porosity_treated = 0.4;
  return c;
}

// case.json changed by `edit`.
void edit_info(const fs::path& d, const std::function<void(CaseInfo&)>& edit) {
  auto info = case_info_from_json(nlohmann::json::parse(slurp(d / "case.json")));
  edit(info);
  write_info(d, info);
}

void fake_case(const fs::path& d) {
  fs::create_directories(d / "constant/polyMesh");
  std::ofstream(d / "constant/polyMesh/boundary") << "6\n(\n    x_min\n    {\n        type cyclic;\n        nFaces 12;\n        startFace 1;\n    }\n"
                                                     "    x_max\n    {\n        type cyclic;\n        nFaces 12;\n        startFace 13;\n    }\n)\n";
  std::ofstream(d / "log.checkMesh") << "    Number of regions: 1 (OK).\n\nFailed 1 mesh checks.\n";
  std::ofstream(d / "log.snappyHexMesh") << "Finished meshing with 3 illegal faces (concave, zero area or negative cell pyramid volume)\n";
  write_info(d, fake_info());
}

// case.json has one writer (to_json) and one reader (case_info_from_json): what a real plan writes reads back the
// same, and a case.json of an earlier porepack, without the keys added since, reads with their defaults.
TEST(CaseInfo, CaseJsonReadsBackAsWritten) {
  const auto plan = sc_plan();
  FlowSpec flow;
  flow.directions = {0, 1, 2};
  CaseFacts facts;
  facts.packing = "p/packing.csv", facts.packing_bulk_porosity = 0.41, facts.sauter_diameter = 5e-4;
  facts.sample = std::array<std::size_t, 2>{2, 3};
  facts.scene = {{"flow", {{"accuracy", "draft"}}}};
  const auto info = case_info(plan, meshing::build_surface(plan), flow, facts, &plan);
  ASSERT_EQ(info.runs.size(), 3u);
  ASSERT_TRUE(info.coarse && info.mesh.triangles);
  EXPECT_EQ(case_info_from_json(nlohmann::json::parse(to_json(info).dump(2))), info);
  const SampleSetInfo set{facts, {"sample_1", "sample_2"}, 3, 1e-4};
  EXPECT_EQ(sample_set_info_from_json(to_json(set)), set);

  auto old = to_json(info);
  old["extrapolation"].erase("order");
  old.erase("tolerance");
  old["mesh"].erase("small_spheres");
  const auto back = case_info_from_json(old);
  EXPECT_EQ(back.extrapolation_order, 2) << "cases written before the order was recorded used 2";
  EXPECT_FALSE(back.tolerance);
  EXPECT_EQ(back.mesh.small_spheres, 0);
}

TEST(Permeability, KFromTheLogAndTheFlowRate) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0.1 -0.2)", 3.0);
  const auto j = to_json(permeability_results(dir.path));
  // k = nu (integral / V_box) / G = 1e-6 * 0.4 / 2e-6
  EXPECT_DOUBLE_EQ(j["permeability"]["m2"].get<double>(), 1e-6 * (3.2 / 8.0) / 2.0e-6);
  EXPECT_DOUBLE_EQ(j["porosity"]["mesh"].get<double>(), 3.0 / 8.0);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["iterations"], 2);
  EXPECT_EQ(j["mesh"]["regions"], 1);
  EXPECT_EQ(j["mesh"]["checkMesh_failed_checks"], 1);
  EXPECT_EQ(j["mesh"]["snappy_illegal_faces"], 3);
  EXPECT_DOUBLE_EQ(j["runs"][0]["pressure_gradient"].get<double>(), 1000 * 2.0e-6);
  EXPECT_NEAR(j["references"]["zick_homsy_1982"]["k_over_a2"].get<double>(), 0.04207, 1e-12);
}

// A run the residuals stopped while k still moved is said to be unconverged in k (a random packing at 32 cells
// per D and draft's 1e-3 stopped with k moving 1.9% over its last tenth).
TEST(Permeability, WarnsWhenKStillMovedAtTheEnd) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0.1 -0.2)", 3.0);
  std::ostringstream log;
  for (int i = 1; i <= 40; ++i)  // the gradient still falls by 0.1% an iteration at the end
    log << "Time = " << i << "\n\nPressure gradient source: uncorrected Ubar = 1, pressure gradient = " << 2.0e-6 * (1 + 0.001 * (40 - i))
        << "\n";
  std::ofstream(dir.path / "log.simpleFoam") << log.str() << "ExecutionTime = 1.5 s  ClockTime = 2 s\n\nSIMPLE solution converged in 40 "
                                                              "iterations\n\nEnd\n\n";
  const auto j = to_json(permeability_results(dir.path));
  EXPECT_NEAR(j["runs"][0]["k_change_last_tenth"].get<double>(), 0.004 / 1.004, 1e-9);
  bool warned = false;
  for (const auto& w : j["warnings"]) warned |= w.get<std::string>().find("still moved by 0.4%") != std::string::npos;
  EXPECT_FALSE(warned) << "0.4% is under the 0.5% the warning starts at";
  std::ostringstream log2;
  for (int i = 1; i <= 40; ++i)
    log2 << "Time = " << i << "\n\nPressure gradient source: uncorrected Ubar = 1, pressure gradient = " << 2.0e-6 * (1 + 0.005 * (40 - i))
         << "\n";
  std::ofstream(dir.path / "log.simpleFoam") << log2.str() << "ExecutionTime = 1.5 s  ClockTime = 2 s\n\nSIMPLE solution converged in 40 "
                                                               "iterations\n\nEnd\n\n";
  const auto j2 = to_json(permeability_results(dir.path));
  ASSERT_FALSE(j2["warnings"].empty());
  EXPECT_THAT(j2["warnings"][0].get<std::string>(), ::testing::HasSubstr("still moved by 2% over its last tenth"));
}

// Issue 15 item 10: the console said the run did not converge while results.json had "warnings": [].
TEST(Permeability, ARunStoppedAtMaxIterationsIsAWarningInResults) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  std::ofstream(dir.path / "log.simpleFoam") << "Time = 1\n\nPressure gradient source: uncorrected Ubar = 1, pressure gradient = 2e-06\n"
                                                "ExecutionTime = 1.5 s  ClockTime = 2 s\n\nEnd\n\n";  // no "SIMPLE solution converged"
  const auto j = to_json(permeability_results(dir.path));
  EXPECT_FALSE(j["converged"].get<bool>());
  ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump();
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("stopped at [flow] max_iterations"));
}

TEST(Permeability, UnfinishedOrMissingRunsNameTheFile) {
  TempDir dir;
  fake_case(dir.path);
  try {
    permeability_results(dir.path);
    FAIL();
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("log.simpleFoam"));
  }
  fake_run(dir.path, 1.0, "(1 0 0)", 3.0, false);
  try {
    permeability_results(dir.path);
    FAIL();
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("did not finish"));
  }
}

TEST(Permeability, ADivergedRunIsAnError) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 1.0, "(1 0 0)", 3.0, false);
  // What the guard of controlDict writes when it stops a run (OpenFOAM v1912, a real diverging case).
  std::ofstream(dir.path / "log.simpleFoam", std::ios::app)
      << "runTimeControl divergence output:\nequationInitialResidual: diverging: satisfied using threshold value: 0.01\n"
         "    field: p, residual: 0.0527388437625\n\n    equationInitialResidual: diverging condition satisfied\n"
         "    Stopping calculation\n    Writing fields\n\n\nEnd\n";
  try {
    permeability_results(dir.path);
    FAIL();
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("diverged"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("log.simpleFoam"));
  }
  // The guard is in every case's controlDict, and runFlow fails the Allrun on it.
  const auto plan = sc_plan();
  write_case(dir.path / "c", plan, meshing::build_surface(plan), FlowSpec{}, false, "", {});
  EXPECT_THAT(slurp(dir.path / "c/system/controlDict"), ::testing::HasSubstr("type            equationInitialResidual;"));
  EXPECT_THAT(slurp(dir.path / "c/run_functions"), ::testing::HasSubstr("diverging condition satisfied"));
}

TEST(Permeability, CountsTheCellsCutOut) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  EXPECT_EQ(to_json(permeability_results(dir.path))["mesh"]["cells_cut"], 0);
  std::ofstream(dir.path / "log.checkMesh") << "Mesh stats\n    points:           2000\n    cells:            1000\n"
                                               "    Number of regions: 1 (OK).\n ***Number of non-orthogonality errors: 3.\n";
  std::ofstream(dir.path / "log.checkMesh.cut") << "Mesh stats\n    cells:            993\n    Number of regions: 1 (OK).\n";
  const auto j = to_json(permeability_results(dir.path));
  EXPECT_EQ(j["mesh"]["cells_cut"], 7);
  EXPECT_EQ(j["mesh"]["checkMesh_failed_checks"], 0);  // of the mesh solved on
}

TEST(Permeability, SaysWhenSimpleRanAfterSimplecDiverged) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  auto j = to_json(permeability_results(dir.path));
  EXPECT_FALSE(j["simplec_diverged"].get<bool>());
  EXPECT_EQ(j["runs"][0]["algorithm"], "SIMPLEC");
  fs::create_directories(dir.path / "system");
  std::ofstream(dir.path / "system/fvSolution.retry") << "SIMPLE { consistent no; }\n";
  j = to_json(permeability_results(dir.path));
  EXPECT_TRUE(j["simplec_diverged"].get<bool>());
  EXPECT_THAT(j["runs"][0]["algorithm"].get<std::string>(), ::testing::StartsWith("SIMPLE (SIMPLEC diverged"));
  EXPECT_DOUBLE_EQ(j["permeability"]["m2"].get<double>(), 1e-6 * (3.2 / 8.0) / 2.0e-6);
}

TEST(Permeability, NoPercolationIsAnError) {
  TempDir dir;
  fake_case(dir.path);
  std::ofstream(dir.path / "constant/polyMesh/boundary") << "x_min\n{\n type cyclic;\n nFaces 0;\n}\nx_max\n{\n nFaces 0;\n}\n";
  fake_run(dir.path, 1.0, "(1 0 0)", 3.0);
  EXPECT_THROW(permeability_results(dir.path), common::InputError);
}

TEST(Permeability, RichardsonFromTheCoarseMesh) {
  TempDir dir;
  fake_case(dir.path);
  auto info = fake_info();
  info.coarse = info.mesh;
  info.coarse->surface_cell = 0.08;  // cells twice as large
  write_info(dir.path, info);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  fake_run(dir.path / "coarse", 2.0e-6, "(4.0 0 0)", 3.0);
  const auto j = to_json(permeability_results(dir.path));
  const double kf = 1e-6 * 0.4 / 2e-6, kc = 1e-6 * 0.5 / 2e-6;
  EXPECT_DOUBLE_EQ(j["extrapolation"]["k_fine_m2"].get<double>(), kf);
  EXPECT_DOUBLE_EQ(j["extrapolation"]["k_coarse_m2"].get<double>(), kc);
  EXPECT_NEAR(j["permeability"]["m2"].get<double>(), (4 * kf - kc) / 3, 1e-15);
  EXPECT_EQ(j["extrapolation"]["order"], 2);
  // A random packing's error is linear in h: k0 = (r k_h - k_rh) / (r - 1).
  info.extrapolation_order = 1;
  write_info(dir.path, info);
  const auto linear = to_json(permeability_results(dir.path));
  EXPECT_NEAR(linear["permeability"]["m2"].get<double>(), 2 * kf - kc, 1e-15);
  EXPECT_EQ(linear["extrapolation"]["order"], 1);
}

// results.json has one writer (to_json) and one reader (permeability_result_from_json): the reader gives back
// what the writer wrote, with every optional part there (extrapolation, tensor, references, warnings) and without.
TEST(Permeability, ResultsJsonReadsBackAsWritten) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0.1 -0.2)", 3.0);
  const auto plain = permeability_results(dir.path);
  EXPECT_FALSE(plain.extrapolation);
  EXPECT_TRUE(plain.zick_homsy);
  EXPECT_EQ(permeability_result_from_json(nlohmann::json::parse(results_text(plain))), plain);

  auto info = fake_info();
  info.coarse = info.mesh;
  info.coarse->surface_cell = 0.08;
  info.extrapolation_order = 1;
  info.runs = {{".", "x", 1.0}, {"flow_y", "y", 1.0}, {"flow_z", "z", 1.0}};
  info.facts.lattice.reset();
  info.facts.sauter_diameter = 0.5;
  info.facts.packing_bulk_porosity = 0.3;  // far from the box's 0.4: a warning
  info.facts.scene = {{"packing", {{"count", 10}}}};
  info.facts.sample = std::array<std::size_t, 2>{1, 2};
  info.spheres = {7, 20, 0};
  write_info(dir.path, info);
  fake_run(dir.path / "coarse", 2.0e-6, "(4.0 0 0)", 3.0, true);
  fake_run(dir.path / "flow_y", 2.0e-6, "(0 3.0 0)", 3.0);
  fake_run(dir.path / "flow_z", 2.0e-6, "(0 0 2.8)", 3.0);
  std::ofstream(dir.path / "constant/polyMesh/boundary", std::ios::app)
      << "y_min { nFaces 4; }\ny_max { nFaces 4; }\nz_min { nFaces 4; }\nz_max { nFaces 4; }\n";
  const auto full = permeability_results(dir.path);
  ASSERT_TRUE(full.extrapolation && full.tensor_m2 && full.kozeny_carman && full.spheres_in_box);
  EXPECT_FALSE(full.warnings.empty());
  EXPECT_EQ(full.runs.size(), 4u);
  const auto back = permeability_result_from_json(nlohmann::json::parse(results_text(full)));
  EXPECT_EQ(back, full);
  EXPECT_EQ(results_text(back), results_text(full));
  // What porepack permeability prints comes from the result, and says what it holds.
  const auto lines = summary_lines(full);
  EXPECT_THAT(lines.front(), ::testing::StartsWith("permeability along x: k = "));
  EXPECT_THAT(lines, ::testing::Contains(::testing::StartsWith("tensor (m^2):")));
  EXPECT_THAT(notes(full), ::testing::Contains(::testing::StartsWith("warning: the sample box's porosity as packed")));
}

// A results.json that is not one porepack wrote is an InputError that names it; a missing one is none.
TEST(Permeability, ReadResultsNamesAFileItCannotRead) {
  TempDir dir;
  EXPECT_FALSE(read_results(dir.path / "results.json"));
  std::ofstream(dir.path / "results.json") << "{\"case\": 1}";
  try {
    read_results(dir.path / "results.json");
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr((dir.path / "results.json").string()));
  }
}

TEST(Permeability, WarnsOfAMeshThatDoesNotResolveTheSpheres) {
  TempDir dir;
  fake_case(dir.path);
  // The box of 8 m^3 at porosity 0.4 has 4.8 m^3 of solid; fluid of 3.0 leaves 5.0 (+4%): no warning.
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  auto j = to_json(permeability_results(dir.path));
  EXPECT_NEAR(j["mesh"]["solid_volume_vs_spheres"].get<double>(), 5.0 / 4.8 - 1, 1e-12);
  EXPECT_TRUE(j["warnings"].empty());
  // The sphere lost (fluid fills the box), and the case says it was 3 cells across.
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 8.0);
  auto info = fake_info();
  info.mesh.small_spheres = 1, info.mesh.smallest_diameter = 3 * info.mesh.surface_cell, info.mesh.small_spheres_volume_share = 1.0;
  write_info(dir.path, info);
  j = to_json(permeability_results(dir.path));
  EXPECT_DOUBLE_EQ(j["mesh"]["solid_volume_vs_spheres"].get<double>(), -1.0);
  ASSERT_EQ(j["warnings"].size(), 2u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("-100.0% off"));
  EXPECT_THAT(j["warnings"][1].get<std::string>(), ::testing::HasSubstr("1 of the box's spheres are under 4 surface cells across on the mesh"));
  // The coarse mesh of an extrapolation is checked too: 12 % more solid there.
  info.mesh.small_spheres = 0;
  info.coarse = info.mesh;
  info.coarse->surface_cell = 0.08;
  write_info(dir.path, info);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  fake_run(dir.path / "coarse", 2.0e-6, "(4.0 0 0)", 8.0 - 4.8 * 1.12);
  j = to_json(permeability_results(dir.path));
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("the coarse/ mesh of the extrapolation is +12.0% off"));
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("more than 10%"));
  EXPECT_NEAR(j["extrapolation"]["coarse_solid_volume_vs_spheres"].get<double>(), 0.12, 1e-12);
  // Small spheres on coarse/ only: named as coarse/'s.
  fake_run(dir.path / "coarse", 2.0e-6, "(4.0 0 0)", 3.0);
  info.coarse->small_spheres = 2, info.coarse->smallest_diameter = 2.5 * 0.08, info.coarse->small_spheres_volume_share = 0.001;
  write_info(dir.path, info);
  j = to_json(permeability_results(dir.path));
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("2 of the box's spheres are under 4 surface cells across on the coarse/"));
}

TEST(Permeability, WarnsOfABoxWhosePorosityIsFarFromThePackings) {
  TempDir dir;
  fake_case(dir.path);
  fake_run(dir.path, 2.0e-6, "(3.2 0 0)", 3.0);
  edit_info(dir.path, [](CaseInfo& c) { c.facts.packing_bulk_porosity = 0.39; });  // the box is 0.4: as the boxes measured, no warning
  EXPECT_TRUE(to_json(permeability_results(dir.path))["warnings"].empty());
  edit_info(dir.path, [](CaseInfo& c) { c.facts.packing_bulk_porosity = 0.31; });
  const auto j = to_json(permeability_results(dir.path));
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_THAT(j["warnings"][0].get<std::string>(), ::testing::HasSubstr("0.4000, is +0.0900 off the packing's bulk porosity 0.3100"));
}

// Issue 20 item 5: the medium's k from K boxes, checked against the textbook formulas by hand.
TEST(Medium, MeanStandardErrorAndStudentInterval) {
  const std::vector<BoxPermeability> boxes = {{"sample_1", 1e-10, 5e-4, 70, 0.40, std::nullopt, true},
                                              {"sample_2", 2e-10, 5e-4, 80, 0.41, std::nullopt, true},
                                              {"sample_3", 3e-10, 6e-4, 50, 0.42, std::nullopt, false}};
  const auto m = medium_permeability(boxes);
  EXPECT_EQ(m.samples, 3);
  EXPECT_NEAR(m.k, 2e-10, 1e-24);
  EXPECT_NEAR(*m.k_sd, 1e-10, 1e-24);                    // sqrt(((-1)^2 + 0 + 1^2) / 2) 1e-10
  EXPECT_NEAR(*m.k_standard_error, 1e-10 / std::sqrt(3.0), 1e-24);
  const double t = 4.302652729911275;                    // t(0.975, 2), from a table
  EXPECT_NEAR(student_t_quantile(0.975, 2), t, 1e-9);
  EXPECT_NEAR(m.k_interval_95->first, 2e-10 - t * 1e-10 / std::sqrt(3.0), 1e-19);  // GSL: t to about 1e-10
  EXPECT_NEAR(m.k_interval_95->second, 2e-10 + t * 1e-10 / std::sqrt(3.0), 1e-19);  // GSL: t to about 1e-10
  EXPECT_NEAR(m.diameter, (70 * 5e-4 + 80 * 5e-4 + 50 * 6e-4) / 200, 1e-15);  // of all the boxes' spheres
  EXPECT_NEAR(m.k_over_d2, m.k / (m.diameter * m.diameter), 1e-12);
  EXPECT_NEAR(m.porosity_box, 0.41, 1e-12);
  EXPECT_FALSE(m.converged);
  EXPECT_FALSE(m.fine_minus_extrapolated);
}

TEST(Medium, OneBoxHasNoStandardErrorAndTheMeshErrorNeedsEveryBox) {
  auto one = medium_permeability({{"", 3e-10, 5e-4, 75, 0.4, 0.05, true}});
  EXPECT_EQ(one.samples, 1);
  EXPECT_DOUBLE_EQ(one.k, 3e-10);
  EXPECT_FALSE(one.k_standard_error);
  EXPECT_FALSE(one.k_interval_95);
  EXPECT_DOUBLE_EQ(*one.fine_minus_extrapolated, 0.05);
  const auto two = medium_permeability({{"a", 3e-10, 5e-4, 75, 0.4, 0.04, true}, {"b", 3e-10, 5e-4, 75, 0.4, 0.06, true}});
  EXPECT_NEAR(*two.fine_minus_extrapolated, 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(*two.k_standard_error, 0.0);  // equal boxes: no spread, and no NaN
  EXPECT_FALSE(medium_permeability({{"a", 3e-10, 5e-4, 75, 0.4, 0.04, true}, {"b", 3e-10, 5e-4, 75, 0.4, std::nullopt, true}})
                   .fine_minus_extrapolated);
  EXPECT_THROW(medium_permeability({}), std::invalid_argument);
}

TEST(Permeability, ASampleSetGivesEachBoxAndTheMedium) {
  TempDir dir;
  for (const auto& [box, flow] : {std::pair{"sample_1", "(3.2 0 0)"}, std::pair{"sample_2", "(4.8 0 0)"}}) {
    fake_case(dir.path / box);
    fake_run(dir.path / box, 2.0e-6, flow, 3.0);
  }
  std::ofstream(dir.path / "case.json") << R"({"samples": ["sample_1", "sample_2"], "packing_bulk_porosity": 0.4})";
  const auto folders = sample_folders(dir.path);
  ASSERT_EQ(folders, (std::vector<std::string>{"sample_1", "sample_2"}));
  EXPECT_TRUE(sample_folders(dir.path / "sample_1").empty());  // a box alone is a case of one box
  std::vector<PermeabilityResult> boxes;
  for (const auto& f : folders) boxes.push_back(permeability_results(dir.path / f));
  const auto set = sample_set_results(dir.path, folders, boxes);
  const auto j = to_json(set);
  // results.json's one reader gives back what its one writer wrote.
  EXPECT_EQ(sample_set_result_from_json(nlohmann::json::parse(results_text(set))), set);
  const auto again = sample_set_result_from_json(j);
  EXPECT_EQ(to_json(again), j);
  const double k1 = 1e-6 * 0.4 / 2e-6, k2 = 1e-6 * 0.6 / 2e-6;  // nu U_s / grad, U_s = integral / volume 8
  EXPECT_NEAR(j["samples"][0]["k_m2"].get<double>(), k1, 1e-15);
  EXPECT_NEAR(j["samples"][1]["k_m2"].get<double>(), k2, 1e-15);
  EXPECT_NEAR(j["medium"]["k"].get<double>(), (k1 + k2) / 2, 1e-15);
  EXPECT_NEAR(j["medium"]["k_standard_error"].get<double>(), std::abs(k2 - k1) / 2, 1e-15);  // sd / sqrt 2 with K = 2
  EXPECT_EQ(j["medium"]["samples"], 2);
  EXPECT_TRUE(j["medium"]["mesh_error"]["fine_minus_extrapolated"].is_null());
  // A case of one box has its medium too, without a standard error.
  const auto single = to_json(boxes[0]);
  EXPECT_EQ(single["medium"]["samples"], 1);
  EXPECT_TRUE(single["medium"]["k_standard_error"].is_null());
}

// The set's Allrun with stand-ins for the boxes' Allruns: each box once with the ranks asked for, a finished box
// kept, an unfinished one cleaned and run again, only the boxes named, and a bad name refused.
TEST(CaseWriter, SampleSetAllrunRunsEachBoxOnceAndResumes) {
  TempDir dir;
  const std::vector<std::string> boxes = {"sample_1", "sample_2"};
  for (const auto& b : boxes) {
    fs::create_directories(dir.path / b);
    std::ofstream(dir.path / b / "Allrun") << "#!/bin/bash\ncd \"${0%/*}\"\necho \"$*\" >>runs.txt\nif [[ -f fail ]]; then exit 1; fi\n";
    std::ofstream(dir.path / b / "Allclean") << "#!/bin/bash\ncd \"${0%/*}\"\necho cleaned >>cleans.txt\nrm -f log.*\n";
    fs::permissions(dir.path / b / "Allrun", fs::perms::owner_all);
    fs::permissions(dir.path / b / "Allclean", fs::perms::owner_all);
  }
  FlowSpec flow;
  write_sample_set(dir.path, boxes, flow, "# scene\n", {});
  const auto run = [&](const std::string& args) {
    const int status = std::system(("cd " + dir.path.string() + " && timeout 20 ./Allrun " + args + " >out.txt 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("-np 2"), 0) << slurp(dir.path / "out.txt");
  EXPECT_EQ(slurp(dir.path / "sample_1/runs.txt"), "-np 2\n");
  EXPECT_EQ(slurp(dir.path / "sample_2/runs.txt"), "-np 2\n");
  EXPECT_TRUE(fs::exists(dir.path / "sample_2/log.Allrun"));
  EXPECT_EQ(run(""), 0);
  EXPECT_THAT(slurp(dir.path / "out.txt"), ::testing::HasSubstr("sample_1: solved before"));
  EXPECT_EQ(slurp(dir.path / "sample_1/runs.txt"), "-np 2\n");  // not run again
  // Box 2 run again, and failing: the set stops, and the box is marked unfinished.
  fs::remove(dir.path / "sample_2/log.Allrun");
  std::ofstream(dir.path / "sample_2/fail") << "";
  EXPECT_EQ(run("sample_2"), 1);
  EXPECT_TRUE(fs::exists(dir.path / "sample_2/log.Allrun.running"));
  fs::remove(dir.path / "sample_2/fail");
  EXPECT_EQ(run("sample_2/"), 0) << slurp(dir.path / "out.txt");
  EXPECT_THAT(slurp(dir.path / "out.txt"), ::testing::HasSubstr("did not finish: cleaned and run again"));
  EXPECT_EQ(slurp(dir.path / "sample_2/cleans.txt"), "cleaned\n");
  EXPECT_EQ(slurp(dir.path / "sample_1/runs.txt"), "-np 2\n");
  EXPECT_EQ(run("sample_3"), 2);
  EXPECT_THAT(slurp(dir.path / "out.txt"), ::testing::HasSubstr("no box 'sample_3' here"));
  EXPECT_EQ(run("-np"), 2);
  EXPECT_EQ(run("--fast"), 2);
  const auto info = nlohmann::json::parse(slurp(dir.path / "case.json"));
  EXPECT_EQ(info["samples"], nlohmann::json(boxes));
}

TEST(ZickHomsy, TableValues) {
  EXPECT_DOUBLE_EQ(zick_homsy_k_over_a2(0.125), 0.4142);
  EXPECT_LT(zick_homsy_k_over_a2(0.2), 0);
}

}  // namespace
}  // namespace porepack::foam_cases
