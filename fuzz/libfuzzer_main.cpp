// libFuzzer's entry point for one target; POREPACK_FUZZ_TARGET names it (CMakeLists.txt builds one per target).
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return porepack::fuzz::POREPACK_FUZZ_TARGET(data, size);
}
