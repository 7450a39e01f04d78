// The `porepack` command as a user runs it: outputs, exit codes, messages, reproducibility,
// refusal to overwrite, nothing half written on failure or Ctrl-C.
#include <sys/wait.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

// `env`: variable assignments put before the command (PATH=...).
Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + std::string(POREPACK_BINARY) + " --quiet " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("porepack-cli-" + std::to_string(::getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string scene() const { return std::string(POREPACK_TEST_DATA) + "/small.toml"; }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  std::size_t entries() const { return std::distance(fs::directory_iterator(dir_), fs::directory_iterator()); }
  fs::path dir_;
};

TEST_F(Cli, PackWritesEveryOutput) {
  const auto r = run("pack " + scene() + " -o " + out("p"));
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"packing.csv", "packing.vtp", "scene.toml", "stats.json", "porosity_profile.csv",
                        "coordination_by_radius.csv", "rdf.csv"})
    EXPECT_TRUE(fs::exists(dir_ / "p" / f)) << f;
  const auto stats = nlohmann::json::parse(slurp(dir_ / "p" / "stats.json"));
  EXPECT_EQ(stats["count"], 600);
  EXPECT_EQ(stats["seed"], 5);
  for (const char* k : {"porosity", "porosity_window", "coordination_mean", "coordination_histogram", "max_overlap_relative",
                        "timings", "scene"})
    EXPECT_TRUE(stats.contains(k)) << k;
  EXPECT_NEAR(stats["initial_porosity_eq_3_3"].get<double>(), 0.45, 1e-12);
  EXPECT_EQ(stats["stage"], "packed");
  EXPECT_LT(stats["max_overlap_relative"].get<double>(), 1e-9);
  EXPECT_EQ(stats["rearrangement"]["stability_violations"], 0);
  EXPECT_GT(stats["coordination_mean"].get<double>(), 4.0);
  EXPECT_THAT(r.output, HasSubstr("porosity (bulk)"));
  EXPECT_EQ(entries(), 1u) << "temporary folder left behind";
}

TEST_F(Cli, RearrangeFalseStopsAtThePlacement) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p") + " --set packing.rearrange=false").code, 0);
  const auto stats = nlohmann::json::parse(slurp(dir_ / "p" / "stats.json"));
  EXPECT_EQ(stats["stage"], "initial_placement");
  EXPECT_FALSE(stats.contains("rearrangement"));
  EXPECT_GT(stats["max_overlap_relative"].get<double>(), 0.1);  // placed spheres overlap
}

TEST_F(Cli, TargetPorosityIsCalibratedAndReported) {
  const std::string sets = " --set packing.count=3000 --set packing.pilot_count=1500 --set domain.size=[6e-3,6e-3]";
  const auto r = run("pack " + scene() + " -o " + out("p") + sets + " --set packing.target_porosity=0.43");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto stats = nlohmann::json::parse(slurp(dir_ / "p" / "stats.json"));
  const auto& cal = stats["calibration"];
  EXPECT_EQ(cal["target_porosity"], 0.43);
  EXPECT_GE(cal["pilots"].size(), 5u);
  EXPECT_NEAR(cal["achieved_porosity"].get<double>(), 0.43, 0.012);
  EXPECT_EQ(cal["achieved_porosity"], stats["porosity"]);
  // Out of reach: refused with the range the index spans.
  const auto far = run("pack " + scene() + " -o " + out("q") + sets + " --set packing.target_porosity=0.30");
  EXPECT_EQ(far.code, 3);
  EXPECT_THAT(far.output, HasSubstr("[packing] target_porosity: 0.3 is outside what the porosity index reaches"));
  EXPECT_FALSE(fs::exists(dir_ / "q"));
}

TEST_F(Cli, CorrelatedSceneMeasuresItsCorrelation) {
  const auto r = run("pack " + scene() + " -o " + out("c") + " --set correlation.lengths=[1e-3,1e-3,5e-4]");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto stats = nlohmann::json::parse(slurp(dir_ / "c" / "stats.json"));
  ASSERT_TRUE(stats.contains("correlation"));
  EXPECT_GE(stats["correlation"]["field"]["min_eigenvalue_ratio"].get<double>(), -1e-12);
  EXPECT_TRUE(fs::exists(dir_ / "c" / "radius_correlation.csv"));
  EXPECT_EQ(stats["scene"]["correlation"]["lengths"][2], 5e-4);
  for (const char* axis : {"x", "y", "z"}) {  // along each axis, beside what the field itself would give there
    EXPECT_TRUE(stats["correlation"]["packed_fit"].contains(axis)) << axis;
    EXPECT_GT(stats["correlation"]["field_fit"][axis]["rho_at_l"].get<double>(), 0) << axis;
    EXPECT_TRUE(stats["correlation"]["retained_at_l"].contains(axis)) << axis;
  }
  EXPECT_TRUE(stats["rearrangement"]["travel"]["total"]["lateral_rms"].get<double>() > 0);
  // Without the section no field is simulated and no correlation is measured.
  ASSERT_EQ(run("pack " + scene() + " -o " + out("u")).code, 0);
  const auto plain = nlohmann::json::parse(slurp(dir_ / "u" / "stats.json"));
  EXPECT_FALSE(plain.contains("correlation"));
  EXPECT_FALSE(fs::exists(dir_ / "u" / "radius_correlation.csv"));
}

TEST_F(Cli, SlicesArePictures) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto r = run("slices " + out("p") + " -o " + out("s") + " --width 200");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "s" / "slice_000.png"));
  EXPECT_TRUE(fs::exists(dir_ / "s" / "slices.csv"));
  EXPECT_EQ(run("slices " + out("p") + " -o " + out("s")).code, 3);  // exists: refused
  EXPECT_EQ(run("slices " + out("p") + " -o " + out("t") + " --every 0").code, 2);
}

// Issue 17: a correlated packing's slices show the placement it came from on the left (made again from the scene,
// with the same depth pilot), and the pilot is recorded.
TEST_F(Cli, CorrelatedSlicesShowThePlacementBesideThePacking) {
  const std::string corr = " --set correlation.lengths=[1e-3,1e-3,1e-3]";  // even_solid: the default
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p") + corr).code, 0);
  const auto stats = nlohmann::json::parse(slurp(dir_ / "p" / "stats.json"));
  EXPECT_EQ(stats["correlation"]["placement"], "even_solid");
  EXPECT_EQ(stats["correlation"]["vertical_scale"]["from"], "pilot");
  const double s = stats["correlation"]["vertical_scale"]["value"].get<double>();
  EXPECT_TRUE(s > 0.5 && s <= 1) << s;
  // Given, it is used as it is.
  ASSERT_EQ(run("pack " + scene() + " -o " + out("q") + corr + " --set correlation.vertical_scale=0.8").code, 0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "q" / "stats.json"))["correlation"]["vertical_scale"]["value"], 0.8);
  const auto r = run("slices " + out("p") + " -o " + out("s") + " --width 200");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(slurp(dir_ / "s" / "slices.csv"), StartsWith("slice,z,placed_z\n"));
  // PNG: the width is the big-endian word at byte 16 of the IHDR chunk: two panels of 200 and the bar between.
  const std::string png = slurp(dir_ / "s" / "slice_000.png");
  ASSERT_GT(png.size(), 24u);
  const auto b = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(png[i])); };
  EXPECT_EQ((b(16) << 24) | (b(17) << 16) | (b(18) << 8) | b(19), 2 * 200u + 5u);
  // The placement is made again bit for bit: the same scene draws the same pictures.
  ASSERT_EQ(run("slices " + out("p") + " -o " + out("t") + " --width 200").code, 0);
  EXPECT_EQ(slurp(dir_ / "t" / "slice_000.png"), png);
}

TEST_F(Cli, SameSceneSamePackingByteForByte) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("a")).code, 0);
  ASSERT_EQ(run("pack " + scene() + " -o " + out("b")).code, 0);
  EXPECT_EQ(slurp(dir_ / "a" / "packing.csv"), slurp(dir_ / "b" / "packing.csv"));
  ASSERT_EQ(run("pack " + scene() + " -o " + out("c") + " --set packing.seed=6").code, 0);
  EXPECT_NE(slurp(dir_ / "a" / "packing.csv"), slurp(dir_ / "c" / "packing.csv"));
}

// The packing of a wide distribution in a domain 1.6 largest diameters wide, byte for byte as revision
// 1841ed4 made it: the size classes, the gathers shared between the overlap test and the descent and
// the early rejections of first_entry change where and how fast the engine looks, never the packing.
TEST_F(Cli, WideSizesPackAsBeforeTheSizeClasses) {
  const std::string data = POREPACK_TEST_DATA;
  ASSERT_EQ(run("pack " + data + "/wide_sizes.toml -o " + out("w")).code, 0);
  EXPECT_NE(slurp(dir_ / "w" / "stats.json").find("\"size_classes\": 3"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "w" / "packing.csv"), slurp(std::filesystem::path(data) / "wide_sizes.packing.csv"));
}

TEST_F(Cli, ResolvedSceneReproducesThePacking) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("a") + " --set packing.initial_porosity=0.5").code, 0);
  ASSERT_EQ(run("pack " + out("a") + "/scene.toml -o " + out("b")).code, 0);
  EXPECT_EQ(slurp(dir_ / "a" / "packing.csv"), slurp(dir_ / "b" / "packing.csv"));
}

TEST_F(Cli, RefusesToOverwriteUnlessForced) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto r = run("pack " + scene() + " -o " + out("p") + " --set packing.seed=6");
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("exists and is not empty; give --force"));
  const std::string before = slurp(dir_ / "p" / "packing.csv");
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p") + " --force --set packing.seed=6").code, 0);
  EXPECT_NE(slurp(dir_ / "p" / "packing.csv"), before);
  EXPECT_EQ(entries(), 1u);
}

// Issue 15's data loss, each as the user ran it: --force replaced whatever -o named.
TEST_F(Cli, ForceNeverDeletesWhatPorepackDidNotWrite) {
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "keep";
  auto r = run("pack " + scene() + " -o " + out("mine") + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("porepack will not replace it, --force or not: porepack did not write it"));
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "notes.txt"));

  // The scene given as its own output.
  fs::copy_file(scene(), dir_ / "scene.toml");
  r = run("pack " + out("scene.toml") + " -o " + out("scene.toml") + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("it is a file"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "scene.toml"));

  // The project folder that holds the scene.
  fs::create_directories(dir_ / "proj");
  fs::copy_file(scene(), dir_ / "proj" / "scene.toml");
  r = run("pack " + out("proj/scene.toml") + " -o " + out("proj") + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "proj" / "scene.toml"));

  // A packing analysed or meshed into its own folder.
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  for (const std::string cmd : {"analyze", "mesh", "case"}) {
    r = run(cmd + " " + out("p") + " -o " + out("p") + " --force");
    EXPECT_EQ(r.code, 3) << cmd << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("holds this command's input")) << cmd;
    EXPECT_TRUE(fs::exists(dir_ / "p" / "packing.csv")) << cmd;
  }
  r = run("analyze " + out("p/packing.csv") + " -o " + out("p") + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "p" / "packing.csv"));

  // A file the user added to porepack's own output folder.
  std::ofstream(dir_ / "p" / "my_plot.py") << "keep";
  r = run("pack " + scene() + " -o " + out("p") + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("my_plot.py"));
  EXPECT_TRUE(fs::exists(dir_ / "p" / "my_plot.py"));
  EXPECT_EQ(entries(), 4u) << "temporary folder left behind";
}

TEST_F(Cli, BadSceneIsExitThreeWithFileAndLine) {
  std::ofstream(dir_ / "bad.toml") << "[domain]\nsize = [1e-3, 1e-3]\n[sizes]\nmedian_radius = 1e-4\nsigmma = 0.2\n[packing]\ncount = 10\n";
  const auto r = run("pack " + out("bad.toml") + " -o " + out("p"));
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("bad.toml:5:1: [sizes] unknown key 'sigmma' (did you mean 'sigma'?)"));
  EXPECT_FALSE(fs::exists(dir_ / "p"));
}

TEST_F(Cli, FailureLeavesNothingBehind) {
  // A margin too wide for the packing as packed (about 12 diameters thick), though not for the loosest it could
  // have been, fails after the packing, inside the output stage.
  const auto r = run("pack " + scene() + " -o " + out("p") + " --set analysis.margin=8");
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("small.toml: [analysis] margin: the packing is"));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(Cli, UsageErrorsAreExitTwo) {
  EXPECT_EQ(run("pack " + scene()).code, 2);  // no -o
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("pack " + scene() + " -o " + out("p") + " --set nodot").code, 2);
  EXPECT_EQ(run("--help").code, 0);
}

// Issue 15 item 10: a folder as the scene, a binary file as the packing, --quiet after the subcommand.
TEST_F(Cli, MessagesForAFolderSceneABinaryPackingAndQuietAfterTheCommand) {
  auto r = run("pack " + dir_.string() + " -o " + out("p"));
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("is a folder, not a scene file"));
  fs::create_directories(dir_ / "bin");
  std::ofstream(dir_ / "bin/packing.csv", std::ios::binary) << std::string("x,y,z,r\n\x01\x1b[2J\xff\xfe,1,2\n");
  r = run("analyze " + out("bin/packing.csv") + " --scene " + scene());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("packing.csv:2: expected four numbers x,y,z,r, got '\\x01\\x1b[2J\\xff\\xfe,1,2'"));
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << "an escape sequence reached the terminal";
  r = run("pack " + scene() + " -o " + out("q") + " --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(run("permeability " + out("q") + " -q").code, 3);  // accepted there too; no case in it
}

TEST_F(Cli, AnalyzeReproducesTheMeasurements) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto r = run("analyze " + out("p"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto again = nlohmann::json::parse(r.output);
  const auto first = nlohmann::json::parse(slurp(dir_ / "p" / "stats.json"));
  for (const char* k : {"porosity", "coordination_mean", "coordination_histogram", "max_overlap_relative", "porosity_window"})
    EXPECT_EQ(again[k], first[k]) << k;
  // With an override and an output folder.
  ASSERT_EQ(run("analyze " + out("p") + "/packing.csv --set analysis.margin=1 -o " + out("a")).code, 0);
  const auto wider = nlohmann::json::parse(slurp(dir_ / "a" / "stats.json"));
  EXPECT_GT(wider["coordination_spheres"].get<int>(), first["coordination_spheres"].get<int>());
}

TEST_F(Cli, AnalyzeNeedsAScene) {
  fs::create_directories(dir_ / "bare");
  std::ofstream(dir_ / "bare" / "packing.csv") << "x,y,z,r\n0,0,1,0.5\n";
  const auto r = run("analyze " + out("bare") + "/packing.csv");
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("give --scene FILE"));
}

// Issue 15: `analyze --set packing.seed=9` was recorded in the echoed scene, as if it had made the packing.
TEST_F(Cli, AnalyzeTakesOnlyAnalysisKeys) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  for (const char* bad : {"packing.seed=9", "sizes.median_radius=1", "mesh.cells_per_diameter=8"}) {
    const auto r = run("analyze " + out("p") + " -o " + out("a") + " --set " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr(std::string("takes [analysis] keys only, got '") + bad + "'"));
  }
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  const auto ok = run("analyze " + out("p") + " -o " + out("a") + " --set analysis.margin=2");
  EXPECT_EQ(ok.code, 0) << ok.output;
}

// Issue 15: a corrupt case.json was an internal error without its name.
TEST_F(Cli, ACorruptCaseJsonIsNamed) {
  fs::create_directories(dir_ / "c");
  std::ofstream(dir_ / "c" / "case.json") << "{\"fluid\": ";
  auto r = run("permeability " + out("c"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr(out("c") + "/case.json': "));
  EXPECT_THAT(r.output, HasSubstr("is it a case.json that `porepack case` wrote?"));
  std::ofstream(dir_ / "c" / "case.json") << "{\"fluid\": {}}";
  r = run("permeability " + out("c"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("case.json': "));
}

// Issue 15: mesh, case and slices ran to the end and exited 0 after Ctrl-C or SIGTERM, and the correlated
// field of lengths far beyond the domain ignored both. Each of these runs for several seconds (a fine mesh of
// the box, many slices, a field of 10^8 images a node) and must stop within a second of the signal.
TEST_F(Cli, CtrlCStopsMeshCaseAndSlices) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  std::ofstream(dir_ / "long.toml") << slurp(scene()) << "\n[correlation]\nlengths = [0.1, 0.1, 0.1]\n";  // 25 times the domain: 17 s
  for (const auto& [what, signal] : {std::pair{"pack " + out("long.toml") + " -o " + out("m"), "INT"},
                                     std::pair{"mesh " + out("p") + " -o " + out("m") + " --set mesh.cells_per_diameter=160 --cluster", "INT"},
                                     std::pair{"case " + out("p") + " -o " + out("m") + " --set mesh.cells_per_diameter=160 --cluster", "TERM"},
                                     std::pair{"slices " + out("p") + " -o " + out("m") + " --every 1 --width 4000", "INT"}}) {
    const std::string cmd = std::string(POREPACK_BINARY) + " --quiet " + what + " >/dev/null 2>&1 & pid=$!; sleep 1; kill -" + signal +
                            " $pid; s=$(date +%s%N); wait $pid; rc=$?; echo $(( ($(date +%s%N) - s) / 1000000 )) >" + out("ms") + "; exit $rc";
    const int status = std::system(("bash -c '" + cmd + "'").c_str());
    EXPECT_EQ(WEXITSTATUS(status), 130) << what;
    EXPECT_LT(std::stol(slurp(dir_ / "ms")), 1000) << what << ": milliseconds from the signal to the exit";
    fs::remove(dir_ / "ms");
    EXPECT_EQ(entries(), 2u) << what << ": output or temporary folder left behind";  // p and long.toml
  }
}

// A full disk (issue 15, faults): every command either finishes with all of its output or fails with exit 1 and
// a message naming the file and the reason, leaving neither its output nor a temporary folder. A per-file size
// limit (ulimit -f, SIGXFSZ ignored so that write() returns EFBIG) needs no privileges; a small tmpfs, where the
// machine allows a mount namespace, gives the real ENOSPC.
struct Limited {
  int code;
  std::string output, left;  // what the command printed; what it left in the disk's folder
};

Limited run_on_small_disk(const fs::path& disk, const std::string& limit, const std::string& args, bool tmpfs) {
  const std::string porepack = std::string(POREPACK_BINARY) + " --quiet " + args;
  const std::string body = tmpfs ? "mount -t tmpfs -o size=" + limit + " tmpfs " + disk.string() + " || exit 99; " + porepack +
                                       "; echo \"rc=$?\"; ls -A " + disk.string()
                                 : "trap \"\" XFSZ; ulimit -f " + limit + "; " + porepack + "; echo \"rc=$?\"; ls -A " +
                                       disk.string();
  const std::string cmd = (tmpfs ? "unshare -m bash -c '" : "bash -c '") + body + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  if (WEXITSTATUS(status) == 99) return {99, out, ""};
  const auto at = out.rfind("rc=");
  if (at == std::string::npos) return {-1, out, ""};
  const auto eol = out.find('\n', at);
  return {std::stoi(out.substr(at + 3, eol - at - 3)), out.substr(0, at), eol == std::string::npos ? "" : out.substr(eol + 1)};
}

TEST_F(Cli, AFullDiskLeavesNothingHalfWritten) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  fs::create_directories(dir_ / "disk");
  const std::string to = (dir_ / "disk" / "o").string();
  const std::vector<std::string> commands = {"pack " + scene() + " -o " + to, "analyze " + out("p") + " -o " + to,
                                             "mesh " + out("p") + " -o " + to + " --set mesh.cells_per_diameter=8",
                                             "case " + out("p") + " -o " + to + " --set flow.accuracy=draft --set mesh.cells_per_diameter=8",
                                             "slices " + out("p") + " -o " + to + " --width 200"};
  bool tmpfs = true;
  for (const bool on_tmpfs : {false, true}) {
    for (const auto& command : commands) {
      int failed = 0, finished = 0;
      // Per-file limits in KiB (ulimit -f) or tmpfs sizes: from nothing fits to everything does.
      for (const std::string& limit : on_tmpfs ? std::vector<std::string>{"8k", "64k", "512k", "16m", "64m"}
                                              : std::vector<std::string>{"1", "16", "64", "65536"}) {
        const auto r = run_on_small_disk(dir_ / "disk", limit, command, on_tmpfs);
        if (r.code == 99) {
          tmpfs = false;
          break;
        }
        if (r.code == 0) {
          ++finished;
          EXPECT_THAT(r.left, HasSubstr("o")) << command << " at " << limit;
          if (!on_tmpfs) fs::remove_all(to);
          continue;
        }
        ++failed;
        EXPECT_EQ(r.code, 1) << command << " at " << limit << ": " << r.output;
        EXPECT_THAT(r.output, ::testing::ContainsRegex("cannot write '[^']+': (File too large|No space left on device)"))
            << command << " at " << limit;
        EXPECT_EQ(r.left, "") << command << " at " << limit << ": left behind after a failed write";
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir_ / "disk", ec)) fs::remove_all(e.path());
      }
      if (!tmpfs && on_tmpfs) break;
      EXPECT_GE(failed, 1) << command << (on_tmpfs ? " on tmpfs" : " under ulimit -f") << ": no limit made a write fail";
      EXPECT_GE(finished, 1) << command << (on_tmpfs ? " on tmpfs" : " under ulimit -f") << ": it never finished";
    }
  }
  if (!tmpfs) GTEST_SKIP() << "no mount namespace here (unshare -m needs root): tested under ulimit -f only";
}

// Issue 15 item 6: max_moves = 10^8 kept one locked-in sphere moving for ever; the packing's move budget (10^6 and
// 10^4 a sphere and site) ends it with the sphere and the keys to change, and nothing written.
TEST_F(Cli, ARunawayMoveCountEndsWithAClearError) {
  const auto r = run("pack " + scene() + " -o " + out("m") + " --set packing.max_moves=100000000");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("small.toml: [packing] max_moves: the packing has taken 7000001 overlap-removal moves"));
  EXPECT_THAT(r.output, HasSubstr("lower max_moves or raise max_step"));
  EXPECT_EQ(entries(), 0u);
}

// A kill (SIGKILL) leaves the temporary folder; the next run for the same output removes it and says so, but not
// one of a live process or of another host (a shared folder).
TEST_F(Cli, TheNextRunRemovesWhatAKilledRunLeft) {
  const std::string cmd = std::string(POREPACK_BINARY) + " --quiet pack " + scene() + " -o " + out("big") +
                          " --set packing.count=3000000 >/dev/null 2>&1 & pid=$!; sleep 1; kill -KILL $pid; wait $pid";
  EXPECT_EQ(WEXITSTATUS(std::system(("bash -c '" + cmd + "'").c_str())), 137);
  ASSERT_EQ(entries(), 1u) << "SIGKILL left no temporary folder to test with";
  const std::string left = fs::directory_iterator(dir_)->path().filename().string();
  EXPECT_THAT(left, ::testing::StartsWith(".big.tmp-"));
  const std::string live = ".big.tmp-" + left.substr(9, left.find('-', 9) - 9) + "-" + std::to_string(::getpid()) + "-abcdef";
  fs::create_directories(dir_ / live);
  fs::create_directories(dir_ / ".big.tmp-otherhost-1-abcdef");
  const auto r = run("pack " + scene() + " -o " + out("big"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("removed '" + out(left) + "', left by a porepack that was killed"));
  EXPECT_FALSE(fs::exists(dir_ / left));
  EXPECT_TRUE(fs::exists(dir_ / live));
  EXPECT_TRUE(fs::exists(dir_ / ".big.tmp-otherhost-1-abcdef"));
}

TEST_F(Cli, CtrlCLeavesNothingHalfWritten) {
  const std::string cmd = std::string(POREPACK_BINARY) + " --quiet pack " + scene() + " -o " + out("big") +
                          " --set packing.count=3000000 >/dev/null 2>&1 & pid=$!; sleep 1; kill -INT $pid; wait $pid";
  const int status = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(entries(), 0u) << "output or temporary folder left behind";
}

}  // namespace

namespace {

TEST_F(Cli, MeshWritesClosedSurfacesOfTheSampleBox) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto r = run("mesh " + out("p") + " -o " + out("m") + " --set mesh.cells_per_diameter=6 --set analysis.margin=1");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"spheres.stl", "spheres.vtp", "scene.toml"}) EXPECT_TRUE(fs::exists(dir_ / "m" / f)) << f;
  EXPECT_THAT(slurp(dir_ / "m/scene.toml"), HasSubstr("[mesh]"));
  EXPECT_THAT(r.output, HasSubstr("periodic along x and y, its top and bottom mirror planes"));  // the default for a lateral flow
}

TEST_F(Cli, CaseRefusesToChangeThePacking) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto r = run("case " + out("p") + " -o " + out("c") + " --set packing.seed=3");
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("describes another packing than the one in"));
  EXPECT_FALSE(fs::exists(dir_ / "c"));
}

TEST_F(Cli, CaseTakesMeshAndFlowFromAnotherSceneOfTheSamePacking) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  std::ofstream(dir_ / "same.toml") << slurp(scene()) << "\n[flow]\naccuracy = \"draft\"\n";
  const auto ok = run("mesh " + out("p") + " --scene " + out("same.toml") + " -o " + out("m") + " --set analysis.margin=1");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_THAT(slurp(dir_ / "m/scene.toml"), HasSubstr("accuracy = 'draft'"));
  const auto bad = run("mesh " + out("p") + " --scene " + out("same.toml") + " -o " + out("m2") + " --set packing.max_moves=7");
  EXPECT_EQ(bad.code, 3);
  EXPECT_THAT(bad.output, HasSubstr("only [mesh], [flow] and [analysis] may differ"));
}

// A case that Allrun has run holds its mesh, logs and time folders: --force replaces them with the
// case, but not a file the user put beside them.
TEST_F(Cli, ForceReplacesARunCaseButNotTheUsersFiles) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const std::string make = "case " + out("p") + " -o " + out("c") + " --set mesh.cells_per_diameter=8";
  ASSERT_EQ(run(make).code, 0);
  for (const char* f : {"log.snappyHexMesh", "constant/polyMesh/boundary", "processor1/constant/polyMesh/faces", "0/U", "31/U",
                        "postProcessing/flowRate/0/volFieldValue.dat", "results.json", "log.simpleFoam.simplec"}) {
    fs::create_directories((dir_ / "c" / f).parent_path());
    std::ofstream(dir_ / "c" / f) << "made by Allrun";
  }
  auto r = run(make + " --force --set flow.tolerance=1e-5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "log.snappyHexMesh"));
  std::ofstream(dir_ / "c" / "my.foam") << "";
  std::ofstream(dir_ / "c" / "log.notes") << "mine, though named like a log";
  fs::create_directories(dir_ / "c" / "constant" / "notes");
  std::ofstream(dir_ / "c" / "constant" / "notes" / "n.txt") << "keep";
  r = run(make + " --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("holds 3 files porepack did not write (constant/notes/n.txt, log.notes, my.foam)"));
  EXPECT_TRUE(fs::exists(dir_ / "c" / "my.foam"));
}

// Issue 15: a case of 7.66 M cells (the README's minimal scene at the default preset) was written without a
// word of its cost. porepack case now says what meshing it will take, and warns beyond 8 GB or this machine.
// Issue 20 item 5: [flow] samples = K cuts K disjoint cubes from the bulk window, each a case, and says what fits.
TEST_F(Cli, SamplesCutDisjointBoxesOrSayWhatFits) {
  std::ofstream(dir_ / "qs.toml") << "[domain]\nsize = [2e-3, 2e-3]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = 2.5e-4\n"
                                     "[packing]\ncount = 300\nseed = 1\n[flow]\naccuracy = \"draft\"\n";
  ASSERT_EQ(run("pack " + out("qs.toml") + " -o " + out("p")).code, 0);
  auto r = run("case " + out("p") + " -o " + out("set") + " --set flow.samples=2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("box 2 of 2 (sample_2/)"));
  EXPECT_THAT(r.output, HasSubstr("for the 2 boxes, meshed one after another"));
  const auto set = nlohmann::json::parse(slurp(dir_ / "set/case.json"));
  EXPECT_EQ(set["samples"], nlohmann::json({"sample_1", "sample_2"}));
  const auto window = nlohmann::json::parse(slurp(dir_ / "p/stats.json"))["porosity_window"];
  double below = window[0].get<double>();
  for (int i = 1; i <= 2; ++i) {
    const auto box = nlohmann::json::parse(slurp(dir_ / ("set/sample_" + std::to_string(i) + "/case.json")));
    EXPECT_EQ(box["sample"]["index"], i);
    const double lo = box["box"]["lo"][2], hi = box["box"]["hi"][2];
    EXPECT_GE(lo, below) << "box " << i << " overlaps the one below or leaves the window";
    EXPECT_NEAR(hi - lo, 2e-3, 1e-12) << "a cube: as tall as the lateral period";
    below = hi;
    EXPECT_TRUE(fs::exists(dir_ / ("set/sample_" + std::to_string(i) + "/Allrun")));
  }
  EXPECT_LE(below, window[1].get<double>());
  EXPECT_THAT(slurp(dir_ / "set/scene.toml"), HasSubstr("samples = 2"));
  // Three cubes do not fit in this window: refused, with what would.
  r = run("case " + out("p") + " -o " + out("three") + " --set flow.samples=3");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("[flow] samples = 3 needs a bulk window 3 cubic boxes tall"));
  EXPECT_THAT(r.output, HasSubstr("or ask for at most 2 samples"));
  EXPECT_FALSE(fs::exists(dir_ / "three"));
  // --force replaces the set it wrote, and a solved set too, but not one with the user's file in a box.
  std::ofstream(dir_ / "set/sample_1/log.Allrun") << "solved\n";
  std::ofstream(dir_ / "set/results.json") << "{}\n";
  EXPECT_EQ(run("case " + out("p") + " -o " + out("set") + " --set flow.samples=2 --force").code, 0);
  std::ofstream(dir_ / "set/sample_2/mine.txt") << "mine\n";
  r = run("case " + out("p") + " -o " + out("set") + " --set flow.samples=2 --force");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "set/sample_2/mine.txt"));
}

TEST_F(Cli, CaseSaysWhatMeshingItWillCost) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  auto r = run("case " + out("p") + " -o " + out("small") + " --set mesh.cells_per_diameter=8");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("cost, from the estimate: snappyHexMesh about"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("warning: a large case")));
  // Many cells, few triangles: one sphere of a lattice, finely meshed.
  std::ofstream(dir_ / "sc.toml") << "[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"sc\"\n"
                                     "solid_fraction = 0.343\n";
  ASSERT_EQ(run("pack " + out("sc.toml") + " -o " + out("sc")).code, 0);
  // 450 cells per D: about 14.5 M cells and 44 GB, beyond this machine's memory: refused before anything is written, unless the
  // case is for a cluster.
  const std::string large = " --set mesh.cells_per_diameter=450 --set flow.extrapolate=false";
  r = run("case " + out("sc") + " -o " + out("large") + large);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("lower [mesh] cells_per_diameter (now 450"));
  EXPECT_THAT(r.output, HasSubstr("or give --cluster"));
  EXPECT_FALSE(fs::exists(dir_ / "large"));
  r = run("case " + out("sc") + " -o " + out("large") + large + " --cluster");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("more than this machine's"));
  // The surfaces alone too (issue 15: 512 cells per D on 31 spheres wrote 7 GB of STL in 351 s without a word).
  r = run("mesh " + out("sc") + " -o " + out("surfaces") + large);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("meshing these surfaces needs about"));
  EXPECT_FALSE(fs::exists(dir_ / "surfaces"));
}

// Issue 15 item 11: a bulk window the packing can never fill was refused only after the packing.
TEST_F(Cli, AWindowTooThickForThePackingIsRefusedBeforePacking) {
  const auto r = run("pack " + scene() + " -o " + out("p") + " --set analysis.margin=1000");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("too thin for a bulk window with [analysis] margin = 1000"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("rearrangement")));
  for (const char* count : {"1", "2"}) {
    const auto few = run("pack " + scene() + " -o " + out("p") + " --set packing.count=" + count);
    EXPECT_EQ(few.code, 3) << few.output;
    EXPECT_THAT(few.output, HasSubstr("lower [analysis] margin or pack more spheres")) << count;
  }
  // Below the bound it still packs: 600 spheres are about 12 diameters thick; margin 3 needs 6.
  EXPECT_EQ(run("pack " + scene() + " -o " + out("ok") + " --set analysis.margin=3").code, 0);
  EXPECT_EQ(entries(), 1u);
}

// Issue 15 item 3: sizes that follow from the scene are checked before the work (count = 1e9 and profile_bin =
// 1e-9 ended in bad_alloc after 72-94 s; rdf_bin = 1e-9 grew to 24 GB).
TEST_F(Cli, WorkBeyondTheMachineIsRefusedBeforeItStarts) {
  auto r = run("pack " + scene() + " -o " + out("p") + " --set packing.count=1000000000");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("spheres ([packing] count) need about 150 GB to pack"));
  r = run("pack " + scene() + " -o " + out("p") + " --set analysis.profile_bin=1e-9");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("profile_bin = 1e-09 mean diameters cuts a packing"));
  r = run("pack " + scene() + " -o " + out("p") + " --set analysis.rdf_bin=1e-9");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("rdf_bin: must be in [rdf_max / 10^6, rdf_max] = [5e-06, 5]"));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(Cli, ReuseKeepsAnOutputOfTheSameScene) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const auto before = fs::last_write_time(dir_ / "p/packing.csv");
  const auto again = run("pack " + scene() + " -o " + out("p") + " --reuse");
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("reused"));
  EXPECT_EQ(fs::last_write_time(dir_ / "p/packing.csv"), before);
  // [flow] does not change a packing: still reused. Another seed does: refused without --force.
  EXPECT_THAT(run("pack " + scene() + " -o " + out("p") + " --reuse --set flow.accuracy=draft").output, HasSubstr("reused"));
  EXPECT_EQ(run("pack " + scene() + " -o " + out("p") + " --reuse --set packing.seed=9").code, 3);
}

TEST_F(Cli, PackWarnsWhenLockUpShrinksLoseMuchOfTheSolid) {
  // phi_0 = 0.30 crowds the placement: 51 of 600 spheres shrink, 3.1% of the volume. The default (0.45) loses none.
  const auto crowded = run("pack " + scene() + " -o " + out("c") + " --set packing.initial_porosity=0.3");
  ASSERT_EQ(crowded.code, 0) << crowded.output;
  EXPECT_THAT(crowded.output, HasSubstr("spheres were shrunk on lock-up, 3.11% of the solid volume"));
  const auto normal = run("pack " + scene() + " -o " + out("n"));
  ASSERT_EQ(normal.code, 0) << normal.output;
  EXPECT_THAT(normal.output, ::testing::Not(HasSubstr("shrunk on lock-up")));
}

TEST_F(Cli, CaseSaysWhatItsBoxAndMeshWillMiss) {
  // sigma = 0.8, 600 spheres in a 2.5 mm period: the box's periodic tile holds 181 spheres up to 1.5 mm across,
  // and its porosity is 0.380 against the bulk's 0.312. At 8 cells per D the smallest are under 4 cells.
  const std::string data = POREPACK_TEST_DATA;
  ASSERT_EQ(run("pack " + data + "/wide_sizes.toml -o " + out("w")).code, 0);
  const auto r = run("case " + out("w") + " -o " + out("c") + " --set flow.accuracy=draft --set mesh.cells_per_diameter=8 --set mesh.z_faces=\"periodic\"");
  ASSERT_EQ(r.code, 0) << r.output;
  // Mirror faces (the default) keep the packing's spheres as they are: the box is the slab, 0.318.
  const auto mirror = run("case " + out("w") + " -o " + out("m") + " --set flow.accuracy=draft --set mesh.cells_per_diameter=8");
  ASSERT_EQ(mirror.code, 0) << mirror.output;
  EXPECT_THAT(mirror.output, HasSubstr("box porosity 0.31810 as packed"));
  EXPECT_THAT(mirror.output, ::testing::Not(HasSubstr("off the packing's bulk porosity")));
  EXPECT_THAT(r.output, HasSubstr("off the packing's bulk porosity 0.3117 (more than 0.05)"));
  EXPECT_THAT(r.output, HasSubstr("surface cells across on this mesh"));
  EXPECT_THAT(r.output, HasSubstr("snappyHexMesh will make about"));
  const auto j = nlohmann::json::parse(slurp(dir_ / "c/case.json"));
  EXPECT_GT(j["mesh"]["small_spheres"]["count"].get<int>(), 0);
  EXPECT_GT(j["mesh"]["estimated_cells"].get<double>(), 0);
}

TEST_F(Cli, PermeabilityOfAnUnsolvedCaseNamesWhatIsMissing) {
  std::ofstream(dir_ / "sc.toml") << "[sizes]\ndistribution = \"uniform\"\nmedian_radius = 1e-4\n[packing]\nlattice = \"sc\"\nsolid_fraction = 0.2\n";
  ASSERT_EQ(run("pack " + out("sc.toml") + " -o " + out("p")).code, 0);
  ASSERT_EQ(run("case " + out("p") + " -o " + out("c") + " --set mesh.cells_per_diameter=8").code, 0);
  const auto r = run("permeability " + out("c"));
  EXPECT_EQ(r.code, 3);
  EXPECT_THAT(r.output, HasSubstr("run ./Allrun in the case first"));
  EXPECT_FALSE(fs::exists(dir_ / "c/results.json"));
}

}  // namespace

namespace {

// Every file under `dir` with its bytes, by relative path.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

TEST_F(Cli, RunPacksAndASecondRunReusesTheSameBytes) {
  const auto first = run("run " + scene() + " -o " + out("r"));
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_TRUE(fs::exists(dir_ / "r/packing/packing.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "r/run.json"));
  const auto stats = nlohmann::json::parse(slurp(dir_ / "r/packing/stats.json"));
  EXPECT_EQ(stats["count"], 600);
  const auto before = tree(dir_ / "r");
  const auto second = run("run " + scene() + " -o " + out("r"));
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("0 of 1 stages ran, 1 reused"));
  EXPECT_THAT(second.output, HasSubstr("pack               reuse: unchanged since"));
  EXPECT_EQ(tree(dir_ / "r"), before) << "a reused stage's output is left as it was";
  // The packing porepack pack makes from the same scene, byte for byte.
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  EXPECT_EQ(slurp(dir_ / "p/packing.csv"), slurp(dir_ / "r/packing/packing.csv"));
}

TEST_F(Cli, RunSaysWhichKeyMakesAStageRunAgain) {
  ASSERT_EQ(run("run " + scene() + " -o " + out("r")).code, 0);
  const auto r = run("run " + scene() + " -o " + out("r") + " --set packing.seed=6 --dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("pack               run: packing.seed: 5 -> 6"));
  EXPECT_THAT(r.output, HasSubstr("dry run: 1 of 1 stages would run"));
  const auto again = run("run " + scene() + " -o " + out("r") + " --set packing.seed=6");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "r/packing/stats.json"))["seed"], 6);
}

TEST_F(Cli, RunDryRunPlansEveryStageAndWritesNothing) {
  std::ofstream(dir_ / "flow.toml") << slurp(scene()) << "\n[flow]\naccuracy = \"draft\"\nsamples = 2\n";
  const auto r = run("run " + out("flow.toml") + " -o " + out("r") + " --dry-run --np 2");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* stage : {"pack ", "case ", "mesh sample_1 ", "mesh sample_2 ", "solve sample_1 ", "solve sample_2 ", "permeability "})
    EXPECT_THAT(r.output, HasSubstr(std::string("  ") + stage)) << stage;
  EXPECT_THAT(r.output, HasSubstr("cells estimated once packed"));
  EXPECT_THAT(r.output, HasSubstr("on 2 MPI ranks"));
  EXPECT_FALSE(fs::exists(dir_ / "r"));
}

TEST_F(Cli, RunWithMeshAndNoFlowWritesSurfacesAndEstimatesTheCells) {
  std::ofstream(dir_ / "mesh.toml") << slurp(scene()) << "\n[mesh]\ncells_per_diameter = 6\n";
  const auto r = run("run " + out("mesh.toml") + " -o " + out("r"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "r/surfaces/spheres.stl"));
  EXPECT_FALSE(fs::exists(dir_ / "r/case"));
  std::ofstream(dir_ / "flow.toml") << slurp(out("mesh.toml")) << "\n[flow]\naccuracy = \"draft\"\n";
  const auto d = run("run " + out("flow.toml") + " -o " + out("r") + " --dry-run");
  ASSERT_EQ(d.code, 0) << d.output;
  EXPECT_THAT(d.output, HasSubstr("pack               reuse"));
  EXPECT_THAT(d.output, ::testing::ContainsRegex("mesh +run \\(about [0-9]+ cells\\)"));
}

TEST_F(Cli, RunReplacesNoFolderItDidNotWrite) {
  fs::create_directories(dir_ / "r/packing");
  std::ofstream(dir_ / "r/packing/my_notes.txt") << "mine\n";
  const auto r = run("run " + scene() + " -o " + out("r"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("r/packing"));
  EXPECT_EQ(slurp(dir_ / "r/packing/my_notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(dir_ / "r/run.json"));
  // --force runs every stage again; it does not make the folder porepack's.
  EXPECT_EQ(run("run " + scene() + " -o " + out("r") + " --force").code, 3);
  EXPECT_EQ(slurp(dir_ / "r/packing/my_notes.txt"), "mine\n");
}

TEST_F(Cli, RunRefusesBadRanksAndAFileAsItsFolder) {
  EXPECT_EQ(run("run " + scene() + " -o " + out("r") + " --np 0").code, 2);
  std::ofstream(dir_ / "file") << "x";
  const auto r = run("run " + scene() + " -o " + out("file"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_THAT(r.output, HasSubstr("not a folder"));
}

TEST_F(Cli, RunStoppedInAStageResumesThere) {
  ASSERT_EQ(run("run " + scene() + " -o " + out("r")).code, 0);
  const std::string cmd = std::string(POREPACK_BINARY) + " --quiet run " + scene() + " -o " + out("r") +
                          " --set packing.count=3000000 >/dev/null 2>&1 & pid=$!; sleep 1; kill -INT $pid; wait $pid";
  const int status = std::system(("bash -c '" + cmd + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(nlohmann::json::parse(slurp(dir_ / "r/run.json"))["stages"].size() > 0) << "the stopped stage keeps no record";
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "r/packing/stats.json"))["count"], 600) << "the earlier packing is still whole";
  const auto r = run("run " + scene() + " -o " + out("r") + " --dry-run");
  EXPECT_THAT(r.output, HasSubstr("pack               run: not run yet here (or an earlier run stopped in it)"));
}

}  // namespace

namespace {

// porepack run keeps a case's mesh when only keys outside [mesh] (and flow.samples, flow.extrapolate) change
// (pipeline::flow_key_changes_mesh): every file that meshing reads must then be written byte for byte alike.
TEST_F(Cli, FlowKeysThatKeepTheMeshLeaveEveryMeshingFileAlike) {
  ASSERT_EQ(run("pack " + scene() + " -o " + out("p")).code, 0);
  const std::string base = " --set flow.accuracy=\"draft\" --set mesh.cells_per_diameter=8 --set analysis.margin=1";
  ASSERT_EQ(run("case " + out("p") + " -o " + out("c0") + base).code, 0);
  const std::vector<std::string> meshing_files = {"system/blockMeshDict", "system/snappyHexMeshDict", "system/createPatchDict",
                                                  "system/topoSetDict.cut", "system/decomposeParDict", "constant/triSurface/spheres.stl",
                                                  "run_functions"};
  // controlDict is read by every application; only its solver entries may change.
  auto controls_of_meshing = [](const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      for (const char* key : {"startTime ", "writeFormat", "writePrecision", "writeCompression", "timeFormat", "timePrecision"})
        if (line.rfind(key, 0) == 0) out += line + "\n";
    return out;
  };
  int k = 0;
  for (const std::string set : {"flow.tolerance=1e-5", "flow.max_iterations=50", "flow.direction=\"y\"", "flow.viscosity=2e-3",
                                "flow.density=900", "flow.reynolds=1"}) {
    const std::string name = "c" + std::to_string(++k);
    const auto r = run("case " + out("p") + " -o " + out(name) + base + " --set " + set);
    ASSERT_EQ(r.code, 0) << set << "\n" << r.output;
    for (const auto& f : meshing_files) EXPECT_EQ(slurp(dir_ / name / f), slurp(dir_ / "c0" / f)) << set << ": " << f;
    EXPECT_EQ(controls_of_meshing(slurp(dir_ / name / "system/controlDict")), controls_of_meshing(slurp(dir_ / "c0/system/controlDict")))
        << set;
  }
  // And the keys that change the mesh do change a meshing file; a tensor crosses the z faces, whose default
  // then turns from mirror to periodic.
  for (const std::string set : {"mesh.cells_per_diameter=10", "mesh.snap_iterations=5", "mesh.facet_size=1", "flow.tensor=true"}) {
    const std::string name = "c" + std::to_string(++k);
    ASSERT_EQ(run("case " + out("p") + " -o " + out(name) + base + " --set " + set).code, 0) << set;
    bool differs = false;
    for (const auto& f : meshing_files) differs = differs || slurp(dir_ / name / f) != slurp(dir_ / "c0" / f);
    EXPECT_TRUE(differs) << set;
  }
}

}  // namespace

namespace {

// A step of the case's Allrun that fails (OpenFOAM replaced by stubs, blockMesh failing): porepack run stops with
// exit code 4 naming the folder and its logs, keeps no record of the stage, and the next run starts there.
TEST_F(Cli, RunStopsAtAFailedStepAndGoesOnThereNextTime) {
  std::ofstream(dir_ / "flow.toml") << slurp(scene()) << "\n[flow]\naccuracy = \"draft\"\n[mesh]\ncells_per_diameter = 6\n";
  const fs::path bin = dir_ / "stub-bin";
  fs::create_directories(bin);
  for (const char* app : {"blockMesh", "snappyHexMesh", "createPatch", "checkMesh", "simpleFoam", "surfaceCheck", "foamDictionary", "topoSet",
                          "subsetMesh", "decomposePar"}) {
    std::ofstream(bin / app) << "#!/usr/bin/env bash\n"
                             << (std::string(app) == "blockMesh" ? "echo 'blockMesh: stub failure' >&2; exit 1\n"
                                                                 : "echo 'Surface is closed.'; echo 'Surface has no illegal triangles.'\n");
    fs::permissions(bin / app, fs::perms::owner_all);
  }
  const std::string with_stubs = "PATH=" + bin.string() + ":$PATH ";
  const auto r = run("run " + out("flow.toml") + " -o " + out("r"), with_stubs);
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_THAT(r.output, HasSubstr("the mesh stage: ./Allrun -np 1 -mesh in"));
  EXPECT_THAT(r.output, HasSubstr("log.*"));
  const auto record = nlohmann::json::parse(slurp(dir_ / "r/run.json"));
  std::vector<std::string> finished;
  for (const auto& s : record["stages"]) finished.push_back(s["name"]);
  EXPECT_THAT(finished, ::testing::ElementsAre("pack", "case"));
  const auto again = run("run " + out("flow.toml") + " -o " + out("r") + " --dry-run", with_stubs);
  EXPECT_THAT(again.output, HasSubstr("pack               reuse"));
  EXPECT_THAT(again.output, HasSubstr("case               reuse"));
  EXPECT_THAT(again.output, ::testing::ContainsRegex("mesh +run .*not run yet here"));
}

}  // namespace
