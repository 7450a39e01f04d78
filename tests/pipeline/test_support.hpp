#pragma once
// What the pipeline tests share: the scene they run (300 equal spheres, packed in a few milliseconds, and a draft
// flow), and a fixture with a folder of its own for each test.
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

namespace porepack::test_data {

inline constexpr const char* kSmallScene = R"(
[domain]
size = [2e-3, 2e-3]
[sizes]
distribution = "uniform"
median_radius = 2.5e-4
[packing]
count = 300
seed = 1
[flow]
accuracy = "draft"
)";

/// dir_: an empty folder for the test, removed after it.
class FolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("porepack-pipeline-" + std::to_string(::getpid()) + "-" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace porepack::test_data
