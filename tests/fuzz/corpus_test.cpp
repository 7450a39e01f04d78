// The fuzz corpus replayed through the fuzz targets in every build (release, and debug with the sanitizers):
// every input that once found a bug stays a regression test (fuzz/corpus/<target>/regression-*).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/targets.hpp"

namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t*, std::size_t);

void replay(const std::string& name, Target target) {
  const fs::path dir = fs::path(POREPACK_FUZZ_CORPUS) / name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << "no seed inputs in " << dir;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    try {
      target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const porepack::fuzz::Finding& e) {
      ADD_FAILURE() << f.filename().string() << ": " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << f.filename().string() << ": escaped as " << e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 10) << f.filename().string() << ": libFuzzer's -timeout in scripts/fuzz.sh would call this a hang";
  }
}

TEST(FuzzCorpus, SceneParser) { replay("scene", porepack::fuzz::scene_input); }
TEST(FuzzCorpus, PackingCsvReader) { replay("packing_csv", porepack::fuzz::packing_csv_input); }
TEST(FuzzCorpus, PackingStep) { replay("pack", porepack::fuzz::pack_input); }

}  // namespace
