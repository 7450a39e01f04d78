// The whole pipeline through the real OpenFOAM v1912: a simple cubic array against Zick & Homsy
// (1982). Label "openfoam"; about a minute on this machine. POREPACK_KEEP_OPENFOAM_TESTS=1 keeps the cases.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

namespace {
namespace fs = std::filesystem;

int sh(const std::string& cmd) { return std::system(("bash -c '" + cmd + "' >/dev/null 2>&1").c_str()); }

class OpenFoam : public ::testing::Test {
 protected:
  void SetUp() override {
    if (sh("command -v simpleFoam && command -v snappyHexMesh") != 0) {
      if (std::getenv("POREPACK_SKIP_OPENFOAM")) GTEST_SKIP() << "OpenFOAM not installed";
      FAIL() << "OpenFOAM v1912 not found (scripts/setup.sh installs it; POREPACK_SKIP_OPENFOAM=1 skips these tests)";
    }
    dir_ = fs::temp_directory_path() / ("porepack-openfoam-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "sc.toml") << "[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n"
                                       "[packing]\nlattice = \"sc\"\nsolid_fraction = 0.343\n";
    pack("pk", "");
  }
  void pack(const std::string& name, const std::string& sets) {
    ASSERT_EQ(sh(std::string(POREPACK_BINARY) + " -q pack " + (dir_ / "sc.toml").string() + " -o " + (dir_ / name).string() + " " + sets), 0);
  }
  void TearDown() override {
    const char* keep = std::getenv("POREPACK_KEEP_OPENFOAM_TESTS");
    if (!keep || std::string(keep) != "1") fs::remove_all(dir_);
  }

  // porepack case + Allrun + porepack permeability; returns results.json.
  // `path` is put before PATH for the Allrun.
  nlohmann::json solve(const std::string& name, const std::string& sets, int np, const std::string& packing = "pk",
                       const std::string& path = "") {
    const fs::path c = dir_ / name;
    const std::string b = POREPACK_BINARY;
    EXPECT_EQ(sh(b + " -q case " + (dir_ / packing).string() + " -o " + c.string() + " " + sets), 0);
    const std::string env = path.empty() ? "" : "PATH=" + path + ":$PATH ";
    EXPECT_EQ(sh("cd " + c.string() + " && " + env + "./Allrun -np " + std::to_string(np)), 0) << "see the logs in " << c;
    EXPECT_EQ(sh(b + " -q permeability " + c.string()), 0);
    std::ifstream in(c / "results.json");
    std::stringstream s;
    s << in.rdbuf();
    return nlohmann::json::parse(s.str());
  }
  // 120 uniform spheres in a 3-diameter period: a bulk window (margin 1 D) about 9 D tall.
  void pack_random(const std::string& name) {
    std::ofstream(dir_ / "random.toml") << "[domain]\nsize = [1.5e-3, 1.5e-3]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 2.5e-4\n"
                                           "[packing]\ncount = 120\nseed = 3\n[analysis]\nmargin = 1.0\n";
    ASSERT_EQ(sh(std::string(POREPACK_BINARY) + " -q pack " + (dir_ / "random.toml").string() + " -o " + (dir_ / name).string()), 0);
  }
  fs::path dir_;
};

TEST_F(OpenFoam, SimpleCubicWithin2PercentOfZickHomsyAtTheDefaultPreset) {
  // accuracy = "standard": 32 cells per diameter, extrapolated with a 16-cell mesh (a lattice).
  const auto r = solve("standard", "", 1);
  const double err = r["references"]["zick_homsy_1982"]["relative_error"];
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_EQ(r["mesh"]["regions"], 1);
  EXPECT_LT(std::abs(err), 0.02) << "k/a^2 = " << r["permeability"]["m2"].get<double>() / 1e-8;
  // The fine mesh alone over-predicts, as the h^2 error says; the extrapolation removes most of it.
  const double fine = r["references"]["zick_homsy_1982"]["fine_mesh_relative_error"];
  EXPECT_GT(fine, 0.0);
  EXPECT_LT(std::abs(err), fine);
  EXPECT_NEAR(r["porosity"]["mesh"].get<double>(), 0.657, 0.005);
}

TEST_F(OpenFoam, TwoRanksGiveTheSerialPermeability) {
  const auto serial = solve("serial", "--set mesh.cells_per_diameter=16", 1);
  const auto parallel = solve("parallel", "--set mesh.cells_per_diameter=16", 2);
  const double ks = serial["permeability"]["m2"], kp = parallel["permeability"]["m2"];
  EXPECT_NEAR(kp / ks, 1.0, 1e-3);
  // Coarse: over-predicted by several per cent, as the h^2 error says (docs/accuracy-cost.md).
  const double err = serial["references"]["zick_homsy_1982"]["relative_error"];
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 0.15);
}

// A random packing meshed on 2 ranks: the decomposition moves where snappyHexMesh refines and snaps, so the
// mesh is another mesh of the same triangles, and k moves by that mesh's own noise. On the quick start's packing
// at 24 cells per D the two k differed by 0.003% (docs/accuracy-cost.md, "Two MPI ranks"); on this small box at
// 10 cells per D by 1.3% with 10 snapping iterations and 2.06% with 3 at refinement level 0 (2026-12-17), as much
// as two lateral origins of one medium differ at 12 to 16 cells per D (docs/accuracy-cost.md, "What the tables
// say"). Allowed: 3%.
TEST_F(OpenFoam, ARandomPackingMeshedOnTwoRanksGivesTheSerialPermeability) {
  pack_random("rk");
  const std::string sets = "--set mesh.cells_per_diameter=10 --set flow.extrapolate=false";
  const auto serial = solve("random_serial", sets, 1, "rk");
  const auto parallel = solve("random_parallel", sets, 2, "rk");
  EXPECT_TRUE(fs::exists(dir_ / "random_parallel/processor1/constant/polyMesh/boundary")) << "the mesh was not made on 2 ranks";
  EXPECT_FALSE(fs::exists(dir_ / "random_parallel/constant/polyMesh")) << "the background mesh was left where the pore mesh belongs";
  EXPECT_EQ(parallel["mesh"]["regions"], 1);
  EXPECT_TRUE(parallel["converged"].get<bool>());
  const double ks = serial["permeability"]["m2"], kp = parallel["permeability"]["m2"];
  EXPECT_NEAR(kp / ks, 1.0, 0.03);
  EXPECT_NEAR(parallel["mesh"]["cells"].get<double>() / serial["mesh"]["cells"].get<double>(), 1.0, 0.01);
}

TEST_F(OpenFoam, TensorOfTheCubicArrayIsIsotropicAndAllcleanUndoesAllrun) {
  const auto r = solve("tensor", "--set flow.tensor=true --set mesh.cells_per_diameter=16", 1);
  const auto& K = r["tensor_m2"];
  const double kxx = K[0][0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (i == j) EXPECT_NEAR(K[i][j].get<double>() / kxx, 1.0, 1e-3) << i;
      else EXPECT_LT(std::abs(K[i][j].get<double>()) / kxx, 1e-3) << i << j;
    }
  const fs::path c = dir_ / "tensor";
  ASSERT_EQ(sh("cd " + c.string() + " && ./Allclean"), 0);
  for (const char* gone : {"log.simpleFoam", "constant/polyMesh", "results.json", "0", "flow_y/log.simpleFoam", "postProcessing"})
    EXPECT_FALSE(fs::exists(c / gone)) << gone;
  for (const char* kept : {"0.orig/U", "constant/triSurface/spheres.stl", "system/blockMeshDict", "case.json", "flow_z/constant/fvOptions"})
    EXPECT_TRUE(fs::exists(c / kept)) << kept;
}

TEST_F(OpenFoam, InertiaOnlyWhenAReynoldsNumberIsAskedFor) {
  const auto stokes = solve("stokes", "--set mesh.cells_per_diameter=16", 1);
  const auto inertial = solve("inertial", "--set mesh.cells_per_diameter=16 --set flow.reynolds=20", 1);
  EXPECT_EQ(stokes["regime"], "creeping");
  EXPECT_EQ(inertial["regime"], "inertial");
  EXPECT_NEAR(inertial["runs"][0]["reynolds"].get<double>(), 20, 1.0);
  // Inertia lowers the apparent permeability; at Re = 1e-3 it does not show.
  const double ratio = inertial["permeability"]["m2"].get<double>() / stokes["permeability"]["m2"].get<double>();
  EXPECT_LT(ratio, 0.97);
  EXPECT_GT(ratio, 0.5);
  EXPECT_FALSE(inertial["references"].contains("zick_homsy_1982"));
}

TEST_F(OpenFoam, SphereOnThePeriodicCornerGivesTheCentredPermeability) {
  // The same periodic medium, the sphere moved from the cell's centre to its corner: eight images,
  // each cut by three cyclic faces.
  fs::copy(dir_ / "pk", dir_ / "pk_corner", fs::copy_options::recursive);
  std::ofstream(dir_ / "pk_corner/packing.csv") << "x,y,z,r\n0,0,0,0.0001\n";
  const auto centred = solve("centred", "--set mesh.cells_per_diameter=32 --set flow.extrapolate=false", 1);
  const auto corner = solve("corner", "--set mesh.cells_per_diameter=32 --set flow.extrapolate=false", 1, "pk_corner");
  EXPECT_EQ(corner["mesh"]["regions"], 1);
  EXPECT_TRUE(corner["converged"].get<bool>());
  EXPECT_NEAR(corner["permeability"]["m2"].get<double>() / centred["permeability"]["m2"].get<double>(), 1.0, 0.005);
}

TEST_F(OpenFoam, MirrorFacesOfAMirrorSymmetricColumnGiveThePeriodicPermeability) {
  // A column of spheres one lattice period apart, the box cut through the gaps with a sphere centred in
  // it: the mirror image of the box about its faces is the periodic array again, so mirror faces
  // ([mesh] z_faces = "mirror", symmetry patches) and periodic ones must give the same k.
  std::ofstream(dir_ / "column.toml") << "[domain]\nsize = [2.3e-4, 2.3e-4]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n"
                                         "[packing]\ncount = 12\n";
  ASSERT_EQ(sh(std::string(POREPACK_BINARY) + " -q pack " + (dir_ / "column.toml").string() + " -o " + (dir_ / "column").string()), 0);
  {
    std::ofstream csv(dir_ / "column/packing.csv");
    csv << std::setprecision(17) << "x,y,z,r\n";
    for (int n = 0; n < 12; ++n) csv << 1.15e-4 << "," << 1.15e-4 << "," << (n + 0.5) * 2.3e-4 << ",0.0001\n";
  }
  const std::string sets = "--set mesh.box_z=[9.2e-4,1.15e-3] --set mesh.cells_per_diameter=16 --set flow.extrapolate=false";
  const auto periodic = solve("column_periodic", sets, 1, "column");
  const auto mirror = solve("column_mirror", sets + " --set mesh.z_faces=\\\"mirror\\\"", 2, "column");
  EXPECT_EQ(mirror["box"]["z_faces"], "mirror");
  EXPECT_TRUE(mirror["converged"].get<bool>());
  EXPECT_EQ(mirror["mesh"]["regions"], 1);
  EXPECT_EQ(sh("grep -q \"type *symmetry;\" " + (dir_ / "column_mirror/processor0/constant/polyMesh/boundary").string()), 0);
  EXPECT_NEAR(mirror["porosity"]["box_packed"].get<double>(), periodic["porosity"]["box_packed"].get<double>(), 1e-12);
  EXPECT_NEAR(mirror["permeability"]["m2"].get<double>() / periodic["permeability"]["m2"].get<double>(), 1.0, 0.005);
}

TEST_F(OpenFoam, TouchingSpheresMeshAndConverge) {
  // Exact contacts with the sphere's own images, on every cyclic face: snappy fills each over a cell.
  pack("pk_touching", "--set packing.solid_fraction=0.5235987755982988");
  const auto r = solve("touching", "--set mesh.cells_per_diameter=16", 1, "pk_touching");
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_EQ(r["mesh"]["regions"], 1);
  const double err = r["references"]["zick_homsy_1982"]["relative_error"];
  EXPECT_LT(std::abs(err), 0.25);
}

TEST_F(OpenFoam, BrokenCellOnThreePeriodicFacesIsCutAndTheFlowConverges) {
  // snappyHexMesh's broken cells can sit on the periodic faces (docs/meshing.md). This checkMesh runs
  // the real one and then, the first time, reports the cell in the corner at the origin (on x_min,
  // y_min and z_min, far from the sphere) as inverted, so that checkPoreMesh cuts it for real.
  std::string real(4096, '\0');
  FILE* p = popen("bash -c \"command -v checkMesh\"", "r");
  ASSERT_NE(p, nullptr);
  real.resize(std::fread(real.data(), 1, real.size(), p));
  pclose(p);
  while (!real.empty() && real.back() == '\n') real.pop_back();
  ASSERT_FALSE(real.empty()) << "checkMesh not found on PATH";
  const fs::path fake = dir_ / "fake";
  fs::create_directories(fake);
  std::ofstream(fake / "checkMesh")
      << "#!/usr/bin/env bash\n" << real << " \"$@\" || exit $?\n"
      << "[[ -f fake.done ]] && exit 0\ntouch fake.done\n"
      << "cat >system/topoSetDict.fake <<EOF\nFoamFile { version 2.0; format ascii; class dictionary; object topoSetDict; }\n"
         "actions ( { name zeroVolumeCells; type cellSet; action new; source boxToCell; box (0 0 0) (2e-5 2e-5 2e-5); } );\nEOF\n"
      << "topoSet -constant -dict system/topoSetDict.fake >log.topoSet.fake 2>&1 || exit 4\n"
      << "echo \" ***Zero or negative cell volume detected.  Minimum negative volume: -1e-20, Number of negative volume cells: 1\"\n";
  fs::permissions(fake / "checkMesh", fs::perms::owner_all);
  const auto r = solve("cut", "--set mesh.cells_per_diameter=16 --set flow.extrapolate=false", 1, "pk", fake.string());
  const fs::path c = dir_ / "cut";
  EXPECT_EQ(r["mesh"]["cells_cut"], 1);
  EXPECT_TRUE(r["converged"].get<bool>());
  EXPECT_EQ(r["mesh"]["regions"], 1);
  // The cell's faces on x_min, y_min and z_min went with it; their partners across the box stay, and
  // cyclicAMI's low-weight correction gives them the cell's value (docs/meshing.md).
  std::ifstream in(c / "constant/polyMesh/boundary");
  std::stringstream s;
  s << in.rdbuf();
  const auto faces = [&](const std::string& patch) {
    const std::regex re("\\n\\s*" + patch + R"(\s*\{[^}]*?nFaces\s+(\d+);)");
    std::smatch m;
    const std::string text = s.str();
    return std::regex_search(text, m, re) ? std::stol(m[1]) : -1L;
  };
  for (const std::string a : {"x", "y", "z"}) {
    EXPECT_GT(faces(a + "_min"), 0) << a;
    EXPECT_LT(faces(a + "_min"), faces(a + "_max")) << a << ": the corner cell's face is still on " << a << "_min";
  }
  // One cell of 3075 in the open corner: k as without it, within the coarse mesh's error.
  const double err = r["references"]["zick_homsy_1982"]["relative_error"];
  EXPECT_GT(err, 0.0);
  EXPECT_LT(err, 0.15);
}

// Issue 20 item 5: samples = 2 meshes and solves two disjoint boxes of one packing, and results.json has both
// boxes' k and their mean; a second Allrun keeps the boxes it solved.
TEST_F(OpenFoam, TwoSamplesGiveBothBoxesAndTheirMean) {
  pack_random("rk");
  const auto r = solve("samples", "--set mesh.cells_per_diameter=10 --set flow.extrapolate=false --set flow.samples=2", 2, "rk");
  ASSERT_EQ(r["samples"].size(), 2u);
  const double k1 = r["samples"][0]["k_m2"], k2 = r["samples"][1]["k_m2"];
  EXPECT_GT(k1, 0);
  EXPECT_GT(k2, 0);
  EXPECT_NE(k1, k2) << "two boxes of a random packing are two media";
  EXPECT_NEAR(r["medium"]["k"].get<double>(), (k1 + k2) / 2, 1e-12 * k1);
  EXPECT_NEAR(r["medium"]["k_standard_error"].get<double>(), std::abs(k1 - k2) / 2, 1e-12 * k1);
  EXPECT_EQ(r["medium"]["samples"], 2);
  EXPECT_TRUE(r["converged"].get<bool>());
  for (const char* box : {"sample_1", "sample_2"}) {
    EXPECT_TRUE(fs::exists(dir_ / "samples" / box / "results.json")) << box;
    EXPECT_TRUE(fs::exists(dir_ / "samples" / box / "log.Allrun")) << box;
  }
  EXPECT_EQ(sh("cd " + (dir_ / "samples").string() + " && ./Allrun -np 2 | grep -c \"solved before\" | grep -qx 2"), 0);
}

// Issue 16: porepack run takes a scene to k; a second run reuses every stage, and a change of the solver's
// tolerance solves again on the mesh it made (snappyHexMesh does not run again).
TEST_F(OpenFoam, RunSolvesAgainWithoutMeshingWhenOnlyTheFlowChanges) {
  std::ofstream(dir_ / "run.toml") << "[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n"
                                      "[packing]\nlattice = \"sc\"\nsolid_fraction = 0.343\n[flow]\naccuracy = \"draft\"\n";
  const std::string run = std::string(POREPACK_BINARY) + " -q run " + (dir_ / "run.toml").string() + " -o " + (dir_ / "r").string();
  auto seconds = [](const std::string& cmd) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(sh(cmd), 0) << cmd;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  auto k = [&] {
    std::ifstream in(dir_ / "r/case/results.json");
    return nlohmann::json::parse(in)["permeability"]["m2"].get<double>();
  };
  auto slurp = [](const fs::path& f) {
    std::ifstream in(f);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const double first = seconds(run);
  const double k_first = k();
  EXPECT_GT(k_first, 0);
  const std::string snappy_log = slurp(dir_ / "r/case/log.snappyHexMesh");
  const std::string results = slurp(dir_ / "r/case/results.json");
  const double again = seconds(run);
  EXPECT_LT(again, first / 5) << "an unchanged scene is reused";
  EXPECT_EQ(slurp(dir_ / "r/case/results.json"), results);
  EXPECT_EQ(sh(run + " --set flow.tolerance=1e-5 >" + (dir_ / "log.run").string()), 0);
  EXPECT_NE(slurp(dir_ / "log.run").find("kept the mesh of"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "r/case/log.snappyHexMesh"), snappy_log) << "meshed again";
  EXPECT_NE(slurp(dir_ / "r/case/results.json"), results) << "not solved again";
  EXPECT_NEAR(k(), k_first, 0.01 * k_first);
  EXPECT_NE(slurp(dir_ / "r/case/system/fvSolution").find("1e-05"), std::string::npos);
}

// Issue 16 item 6: every dictionary porepack writes, in every kind of case, parses with OpenFOAM's own
// foamDictionary (includes expanded): a dictionary typo is found here without meshing.
TEST_F(OpenFoam, FoamDictionaryReadsEveryDictionaryPorepackWrites) {
  pack_random("rk");
  const std::string b = POREPACK_BINARY;
  int files = 0;
  for (const auto& [name, packing, sets] :
       {std::tuple{"plain", "pk", ""}, std::tuple{"tensor", "pk", "--set flow.tensor=true"}, std::tuple{"coarse", "pk", "--set flow.extrapolate=true"},
        std::tuple{"inertial", "pk", "--set flow.reynolds=1"}, std::tuple{"shrunk", "rk", "--set mesh.contacts=shrink --set mesh.refinement=0"},
        std::tuple{"samples", "rk", "--set flow.samples=2 --set mesh.cells_per_diameter=10"}}) {
    const fs::path c = dir_ / name;
    ASSERT_EQ(sh(b + " -q case " + (dir_ / packing).string() + " -o " + c.string() + " " + sets), 0) << name;
    for (const auto& e : fs::recursive_directory_iterator(c)) {
      if (!e.is_regular_file()) continue;
      const std::string folder = e.path().parent_path().filename().string();
      if (folder != "system" && folder != "constant" && folder != "0.orig") continue;
      ++files;
      EXPECT_EQ(sh("WM_PROJECT_DIR=/usr/share/openfoam foamDictionary -expand " + e.path().string()), 0) << e.path();
    }
  }
  EXPECT_GE(files, 60);
}

}  // namespace
