// packing.csv round trip and strictness; atomic output folders.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
#include "io/packing_vtp.hpp"
#include "packer/random_stream.hpp"

namespace porepack::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TempFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / fs::path("porepack-io-test-" + std::to_string(::getpid()) + "-" +
                                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void write(const fs::path& f, const std::string& text) { std::ofstream(f) << text; }
  std::string read_error(const std::string& text) {
    write(root_ / "p.csv", text);
    try {
      read_packing_csv(root_ / "p.csv");
    } catch (const common::InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path root_;
};

using PackingCsv = TempFolder;
using OutputFolder = TempFolder;

TEST_F(PackingCsv, RoundTripIsBitExact) {
  packer::RandomStream rng(1, packer::Stream::positions);
  std::vector<packer::Sphere> s(1000);
  for (auto& x : s) x = {packer::Vec3(rng.uniform() * 1e-3, rng.uniform(), -rng.uniform() * 1e10), rng.uniform_open() * 1e-4};
  s[0] = {packer::Vec3(0.1, 1.0 / 3.0, 5e-324), std::nextafter(1.0, 2.0)};
  write_packing_csv(root_ / "a.csv", s);
  const auto back = read_packing_csv(root_ / "a.csv");
  ASSERT_EQ(back.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(back[i].centre, s[i].centre);
    ASSERT_EQ(back[i].radius, s[i].radius);
  }
  std::ifstream in(root_ / "a.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x,y,z,r");
}

TEST_F(PackingCsv, MalformedInputNamesTheLine) {
  EXPECT_THAT(read_error("x,y,r\n1,2,3\n"), HasSubstr("p.csv:1: expected header 'x,y,z,r'"));
  EXPECT_THAT(read_error("x,y,z,r\n1,2,3,0.1\n1,2,3\n"), HasSubstr("p.csv:3: expected four numbers"));
  EXPECT_THAT(read_error("x,y,z,r\n1,2,3,0.1,5\n"), HasSubstr("p.csv:2: expected four numbers"));
  EXPECT_THAT(read_error("x,y,z,r\n1,2,nan,0.1\n"), HasSubstr("p.csv:2"));
  EXPECT_THAT(read_error("x,y,z,r\n1,2,3,-0.1\n"), HasSubstr("p.csv:2: radius must be > 0"));
  EXPECT_THAT(read_error("x,y,z,r\n"), HasSubstr("no spheres"));
}

// A full disk is an error that names the file and the reason (/dev/full: every write fails with ENOSPC), never a
// truncated file taken for whole.
// load_packing, which mesh, case, analyze, slices and run read a packing with: its scene, the period, the height.
TEST_F(PackingCsv, LoadsAPackingWithItsSceneWrappedIntoThePeriod) {
  fs::create_directories(root_ / "p");
  write(root_ / "p/packing.csv", "x,y,z,r\n-0.0005,0.0025,0.001,0.0005\n0.001,0.001,0.002,0.0005\n");
  write(root_ / "p/scene.toml", "[domain]\nsize = [2e-3, 2e-3]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 5e-4\n[packing]\ncount = 2\n");
  for (const fs::path& input : {root_ / "p", root_ / "p/packing.csv"}) {
    const auto l = load_packing(input, "", {});
    EXPECT_EQ(l.csv, root_ / "p/packing.csv");
    ASSERT_EQ(l.packing.spheres.size(), 2u);
    EXPECT_DOUBLE_EQ(l.packing.spheres[0].centre.x(), 0.0015) << "wrapped into [0, X)";
    EXPECT_DOUBLE_EQ(l.packing.spheres[0].centre.y(), 0.0005);
    const double v = 2 * 4.0 / 3.0 * std::numbers::pi * 1.25e-10;
    EXPECT_DOUBLE_EQ(l.solid_volume, v);
    EXPECT_DOUBLE_EQ(l.packing.domain.height, v / (4e-6 * (1 - l.scene.packing.initial_porosity))) << "Z of Eq. 3.3";
  }
  write(root_ / "tall.toml", "[domain]\nsize = [2e-3, 2e-3]\nheight = 0.01\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 5e-4\n");
  const auto other = load_packing(root_ / "p", root_ / "tall.toml", {});
  EXPECT_DOUBLE_EQ(other.packing.domain.height, 0.01) << "the height of the scene given";
}

TEST_F(PackingCsv, LoadingSaysWhatToGiveWhenAFileIsMissing) {
  auto error = [&](const fs::path& input, const fs::path& scene) {
    try {
      load_packing(input, scene, {});
    } catch (const common::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(root_ / "none", ""), HasSubstr("give a `porepack pack` output folder or a packing.csv"));
  write(root_ / "p.csv", "x,y,z,r\n0,0,0,1\n");
  EXPECT_THAT(error(root_ / "p.csv", ""), HasSubstr("give --scene FILE"));
}

// porepack mesh and case take a packing with a scene that may change how it is meshed, solved and cut, not the packing.
TEST_F(PackingCsv, ASceneToMeshWithMayChangeMeshFlowAndAnalysisOnly) {
  fs::create_directories(root_ / "p");
  write(root_ / "p/packing.csv", "x,y,z,r\n0.001,0.001,0.0005,0.0005\n");
  const std::string made = "[domain]\nsize = [2e-3, 2e-3]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 5e-4\n[packing]\ncount = 1\n";
  write(root_ / "p/scene.toml", scene::to_toml(scene::parse_scene(made, "made.toml")));
  EXPECT_NO_THROW(load_packing_to_mesh(root_ / "p", "", {"mesh.cells_per_diameter=24", "flow.tolerance=1e-4", "analysis.margin=0.5"}));
  try {
    load_packing_to_mesh(root_ / "p", "", {"packing.seed=2"});
    FAIL() << "another packing's scene was taken";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), ::testing::AllOf(HasSubstr("--set packing.seed=2"), HasSubstr("describes another packing"), HasSubstr("pack again")));
  }
  // An output is made from a scene when its scene.toml gives the same keys, comments aside.
  EXPECT_TRUE(made_from_scene(root_ / "p", "# another comment\n" + scene::to_toml(scene::parse_scene(made, "x.toml"))));
  EXPECT_FALSE(made_from_scene(root_ / "p", scene::to_toml(scene::parse_scene(made, "x.toml", {"packing.seed=9"}))));
  EXPECT_FALSE(made_from_scene(root_ / "none", made));
  EXPECT_EQ(common::read_text_file(root_ / "p/packing.csv"), "x,y,z,r\n0.001,0.001,0.0005,0.0005\n");
  EXPECT_FALSE(common::read_text_file(root_ / "none"));
}

TEST(WriteFile, AFullDiskNamesTheFileAndTheReason) {
  try {
    porepack::common::write_file("/dev/full", std::string(100, 'x'));
    FAIL() << "no error";
  } catch (const porepack::common::InternalError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot write '/dev/full': No space left on device; free some space"));
  }
  EXPECT_THROW(porepack::common::write_file("/nonexistent-folder/f.txt", "x"), porepack::common::InternalError);
}

// VTK writes packing.vtp through a stream whose writes porepack checks (io/vtk_output.cpp): a full disk is the same
// error as for any other file, and VTK, which crashes when it sees its stream fail, never does.
TEST(WriteFile, AFullDiskUnderVtkNamesTheFileAndTheReason) {
  std::vector<packer::Sphere> spheres;
  for (int i = 0; i < 5000; ++i) spheres.push_back({packer::Vec3(i, 0, 0), 0.5});
  try {
    io::write_packing_vtp("/dev/full", spheres);
    FAIL() << "no error";
  } catch (const porepack::common::InternalError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot write '/dev/full': No space left on device"));
  }
}

TEST_F(OutputFolder, AppearsOnlyOnCommit) {
  const fs::path target = root_ / "out";
  {
    OutputDir out(target, false);
    write(out.path() / "a.txt", "x");
    EXPECT_FALSE(fs::exists(target));
  }  // destroyed without commit, as on an error
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(root_)) << "temporary folder left behind";
  {
    OutputDir out(target, false);
    write(out.path() / "a.txt", "x");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(target / "a.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 1);
}

// Names like porepack's temporary folders that are not one it can tell dead are kept: another host's, a pid that
// does not fit, a wrong suffix. (The removal of a killed run's folder is Cli.TheNextRunRemovesWhatAKilledRunLeft.)
TEST_F(OutputFolder, KeepsWhatIsNotAStaleTemporaryOfThisHost) {
  char host[256] = {};
  ASSERT_EQ(gethostname(host, sizeof host - 1), 0);
  std::string h(host);
  std::replace(h.begin(), h.end(), '-', '_');
  for (const std::string& name : {std::string(".out.tmp-otherhost-1-abcdef"), ".out.tmp-" + h + "-99999999999999999999-abcdef",
                                 ".out.tmp-" + h + "-1-abc", ".out.tmp-" + h + "-x1-abcdef"})
    fs::create_directories(root_ / name);
  {
    OutputDir out(root_ / "out", false);
    out.commit();
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 5);
}

TEST_F(OutputFolder, ReplacesItsOwnFolderOnlyWhenForced) {
  const fs::path target = root_ / "out";
  {
    OutputDir out(target, false);
    write(out.path() / "old.txt", "porepack's");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(target / kOutputMarker));
  try {
    OutputDir again(target, false);
    ADD_FAILURE() << "an existing folder was accepted without --force";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("give --force to replace it (porepack wrote it)"));
  }
  EXPECT_TRUE(fs::exists(target / "old.txt"));
  {
    OutputDir out(target, true);
    write(out.path() / "new.txt", "y");
    out.commit();
  }
  EXPECT_FALSE(fs::exists(target / "old.txt"));
  EXPECT_TRUE(fs::exists(target / "new.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 1);
}

// The data loss of issue 15: --force replaced any folder, the user's own and the command's input.
TEST_F(OutputFolder, ForceNeverReplacesAFolderPorepackDidNotWrite) {
  const fs::path target = root_ / "mine";
  fs::create_directories(target);
  write(target / "notes.txt", "keep me");
  try {
    OutputDir out(target, true);
    ADD_FAILURE() << "a folder without porepack's marker was replaced";
  } catch (const common::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("porepack will not replace it, --force or not: porepack did not write it"));
  }
  EXPECT_TRUE(fs::exists(target / "notes.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root_), fs::directory_iterator()), 1) << "temporary folder left";
}

TEST_F(OutputFolder, ForceNeverReplacesAFile) {
  write(root_ / "scene.toml", "[domain]\n");
  EXPECT_THROW(OutputDir(root_ / "scene.toml", true), common::InputError);
  EXPECT_TRUE(fs::is_regular_file(root_ / "scene.toml"));
  fs::create_directories(root_ / "real");
  fs::create_directory_symlink(root_ / "real", root_ / "link");
  EXPECT_THROW(OutputDir(root_ / "link", true), common::InputError);
  EXPECT_TRUE(fs::is_symlink(root_ / "link"));
}

TEST_F(OutputFolder, ForceKeepsAFolderThatHoldsFilesPorepackDidNotWrite) {
  const fs::path target = root_ / "out";
  {
    OutputDir out(target, false);
    write(out.path() / "a.txt", "x");
    fs::create_directories(out.path() / "sub");
    write(out.path() / "sub/b.txt", "x");
    out.declare_derived({"log.*", "#", "sub/processor*"});
    out.commit();
  }
  // What the folder's scripts make may go with it...
  write(target / "log.simpleFoam", "x");
  fs::create_directories(target / "62" / "uniform");
  write(target / "62/uniform/time", "x");
  fs::create_directories(target / "sub/processor1/constant");
  write(target / "sub/processor1/constant/f", "x");
  EXPECT_EQ(why_not_replaceable(target, {}), "");
  // ...but not the user's own files, nor names the patterns do not cover ("#" is a positive integer).
  write(target / "sub/mine.txt", "keep");
  fs::create_directories(target / "062");
  write(target / "062/f", "keep");
  EXPECT_THAT(why_not_replaceable(target, {}), HasSubstr("holds 2 files porepack did not write (062/f, sub/mine.txt)"));
  EXPECT_THROW(OutputDir(target, true), common::InputError);
  EXPECT_TRUE(fs::exists(target / "sub/mine.txt"));
}

TEST_F(OutputFolder, ForceNeverReplacesTheCommandsInput) {
  const fs::path target = root_ / "out";
  {
    OutputDir out(target, false);
    write(out.path() / "packing.csv", "x,y,z,r\n");
    out.commit();
  }
  EXPECT_THAT(why_not_replaceable(target, {target / "packing.csv"}), HasSubstr("holds this command's input"));
  EXPECT_THAT(why_not_replaceable(target, {root_ / "out/"}), HasSubstr("holds this command's input"));
  EXPECT_THAT(why_not_replaceable(root_, {root_ / "out" / ".." / "out" / "packing.csv"}), HasSubstr("holds this command's input"));
  EXPECT_EQ(why_not_replaceable(target, {root_ / "elsewhere.toml", root_ / "outside"}), "");
  EXPECT_THROW(OutputDir(target, true, {target}), common::InputError);
  EXPECT_TRUE(fs::exists(target / "packing.csv"));
}

TEST_F(OutputFolder, AcceptsAnEmptyFolderAndATrailingSlash) {
  fs::create_directories(root_ / "empty");
  OutputDir out(root_ / "empty/", false);
  write(out.path() / "a.txt", "x");
  out.commit();
  EXPECT_TRUE(fs::exists(root_ / "empty" / "a.txt"));
}

TEST_F(OutputFolder, DotPathsAreNormalised) {
  fs::create_directories(root_ / "empty");
  {
    OutputDir out(root_ / "empty" / ".", false);  // "empty/." is the folder "empty"
    write(out.path() / "a.txt", "x");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(root_ / "empty" / "a.txt"));
  EXPECT_THROW(OutputDir(root_ / "empty" / "..", false), common::InputError);  // the parent: not empty
  EXPECT_THROW(OutputDir(".", false), common::UsageError);
  EXPECT_THROW(OutputDir("..", false), common::UsageError);
}

TEST_F(OutputFolder, MissingParentIsAnInputError) {
  EXPECT_THROW(OutputDir(root_ / "no" / "such" / "out", false), common::InputError);
}

}  // namespace
}  // namespace porepack::io
