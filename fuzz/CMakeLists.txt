# The fuzz targets (targets.hpp): a library every build has, so that tests/fuzz replays the corpus in the
# release and debug builds too; with POREPACK_FUZZ (the fuzz preset, clang) one libFuzzer binary per target.
add_library(porepack_fuzz_targets scene_target.cpp packing_csv_target.cpp pack_target.cpp)
add_library(porepack::fuzz_targets ALIAS porepack_fuzz_targets)
target_link_libraries(porepack_fuzz_targets PUBLIC porepack::scene porepack::io porepack::packer porepack::analysis porepack::pipeline)
porepack_target(porepack_fuzz_targets)

if(POREPACK_FUZZ)
  foreach(target scene packing_csv pack)
    add_executable(${target}_fuzz libfuzzer_main.cpp)
    target_compile_definitions(${target}_fuzz PRIVATE POREPACK_FUZZ_TARGET=${target}_input)
    target_link_libraries(${target}_fuzz PRIVATE porepack::fuzz_targets)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
    porepack_target(${target}_fuzz)
  endforeach()
endif()
