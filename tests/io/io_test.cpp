// packing.csv round trip and strictness; atomic output folders.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "io/output_dir.hpp"
#include "io/packing_csv.hpp"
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

TEST_F(OutputFolder, RefusesANonEmptyFolderUnlessForced) {
  const fs::path target = root_ / "out";
  fs::create_directories(target);
  write(target / "old.txt", "keep me");
  EXPECT_THROW(OutputDir(target, false), common::InputError);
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
