// Every shell script porepack writes or ships passes shellcheck (warnings and errors; Debian 12's shellcheck,
// installed by scripts/setup.sh): the case's Allrun, Allclean and run_functions in every kind of case, the
// sample set's, the tutorials', scripts/ and CI's. A typo in a script is found here, not in the openfoam tests.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "foam_cases/case_info.hpp"
#include "foam_cases/case_writer.hpp"
#include <nlohmann/json.hpp>

#include "meshing/mesh_plan.hpp"
#include "packer/lattice.hpp"

namespace {
namespace fs = std::filesystem;
using namespace porepack;

const fs::path kRepository = fs::path(POREPACK_TEST_DATA).parent_path().parent_path();

// shellcheck's exit code in `dir` on `files` (-x follows `. ./run_functions`); what it said goes to `output`.
int shellcheck(const fs::path& dir, const std::string& files, std::string* output) {
  const fs::path log = fs::temp_directory_path() / ("porepack-shellcheck-" + std::to_string(::getpid()) + ".log");
  const std::string cmd = "cd '" + dir.string() + "' && shellcheck -S warning -s bash -x " + files + " >'" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (output) {
    FILE* f = std::fopen(log.c_str(), "r");
    char buf[4096];
    while (f && std::fgets(buf, sizeof buf, f)) *output += buf;
    if (f) std::fclose(f);
  }
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
}

class Shellcheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::system("command -v shellcheck >/dev/null 2>&1") != 0) {
      if (std::getenv("POREPACK_SKIP_SHELLCHECK")) GTEST_SKIP() << "shellcheck not installed";
      FAIL() << "shellcheck not found (scripts/setup.sh installs it; POREPACK_SKIP_SHELLCHECK=1 skips these tests)";
    }
    dir_ = fs::temp_directory_path() / ("porepack-shellcheck-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Shellcheck, TheScriptsOfEveryKindOfCase) {
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 1e-4, 0.343, {1, 1, 1});
  meshing::MeshSpec spec;
  spec.cells_per_diameter = 8;
  const auto plan = meshing::plan_mesh(lat.spheres, {meshing::Vec3::Zero(), meshing::Vec3(lat.domain.size_x, lat.domain.size_y, lat.domain.height)}, spec);
  const auto surface = meshing::build_surface(plan);
  foam_cases::FlowSpec tensor;
  tensor.directions = {0, 1, 2};
  struct Kind {
    const char* name;
    foam_cases::FlowSpec flow;
    bool coarse;
  };
  for (const auto& k : {Kind{"one", {}, false}, Kind{"coarse", {}, true}, Kind{"tensor", tensor, true}}) {
    const fs::path c = dir_ / k.name;
    fs::create_directories(c);
    foam_cases::write_case(c, plan, surface, k.flow, false, "# scene\n", {}, k.coarse ? &plan : nullptr);
    std::string out;
    EXPECT_EQ(shellcheck(c, "Allrun Allclean run_functions", &out), 0) << k.name << "\n" << out;
  }
  const fs::path set = dir_ / "set";
  for (const char* box : {"sample_1", "sample_2"}) {
    fs::create_directories(set / box);
    foam_cases::write_case(set / box, plan, surface, {}, false, "# scene\n", {});
  }
  foam_cases::write_sample_set(set, {"sample_1", "sample_2"}, {}, "# scene\n", {});
  std::string out;
  EXPECT_EQ(shellcheck(set, "Allrun Allclean", &out), 0) << out;
}

TEST_F(Shellcheck, TheRepositorysScripts) {
  std::string out;
  EXPECT_EQ(shellcheck(kRepository, "scripts/*.sh .ci/run tutorials/Allrun tutorials/tools/run_functions", &out), 0) << out;
  for (const auto& e : fs::directory_iterator(kRepository / "tutorials")) {
    if (!fs::exists(e.path() / "Allrun")) continue;
    std::string o;
    EXPECT_EQ(shellcheck(e.path(), "Allrun Allclean", &o), 0) << e.path() << "\n" << o;
  }
}

}  // namespace
