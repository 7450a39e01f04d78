find_package(GTest REQUIRED)
include(GoogleTest)

# porepack_test(<name> <sources...> LIBS <targets...>): one test executable per module.
function(porepack_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 1500)  # ctest's default
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE POREPACK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             POREPACK_BINARY="$<TARGET_FILE:porepack>")
  porepack_target(${name})
  target_compile_options(${name} PRIVATE -Wno-conversion)  # test arithmetic mixes int and double freely
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

porepack_test(packer_tests
  SOURCES packer/size_distribution_test.cpp packer/cell_grid_test.cpp packer/size_class_grid_test.cpp packer/initial_placement_test.cpp
          packer/correlated_field_test.cpp
  LIBS porepack::packer LABELS unit)
porepack_test(engine_tests
  SOURCES packer/rolling_test.cpp packer/rearrangement_test.cpp packer/random_stream_test.cpp
  LIBS porepack::packer porepack::analysis LABELS unit)
porepack_test(analysis_tests
  SOURCES analysis/porosity_test.cpp analysis/contacts_test.cpp analysis/rdf_test.cpp analysis/calibration_test.cpp
          analysis/radius_correlation_test.cpp
  LIBS porepack::analysis GTest::gmock LABELS unit)
porepack_test(scene_tests SOURCES scene/scene_test.cpp LIBS porepack::scene GTest::gmock LABELS unit)
porepack_test(io_tests SOURCES io/io_test.cpp LIBS porepack::io GTest::gmock LABELS unit)
porepack_test(cli_tests SOURCES cli/cli_test.cpp LIBS nlohmann_json::nlohmann_json GTest::gmock LABELS cli)
add_dependencies(cli_tests porepack)
porepack_test(meshing_tests SOURCES meshing/meshing_test.cpp LIBS porepack::meshing porepack::analysis LABELS unit)
porepack_test(foam_cases_tests SOURCES foam_cases/case_test.cpp foam_cases/case_plan_test.cpp LIBS porepack::foam_cases porepack::packer nlohmann_json::nlohmann_json GTest::gmock LABELS unit)
porepack_test(openfoam_tests SOURCES foam_cases/openfoam_test.cpp LIBS nlohmann_json::nlohmann_json LABELS openfoam)
add_dependencies(openfoam_tests porepack)
porepack_test(fuzz_corpus_tests SOURCES fuzz/corpus_test.cpp LIBS porepack::fuzz_targets LABELS unit)
target_compile_definitions(fuzz_corpus_tests PRIVATE POREPACK_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")
# Each hard case bounds its own time; the timeout turns a hang into a failure (under the sanitizers too).
porepack_test(hard_tests SOURCES hard/hard_cases_test.cpp LIBS porepack::fuzz_targets porepack::packer porepack::analysis GTest::gmock
              LABELS hard TIMEOUT 600)
porepack_test(pipeline_tests SOURCES pipeline/stages_test.cpp pipeline/pack_stage_test.cpp pipeline/execute_test.cpp pipeline/case_stage_test.cpp LIBS porepack::pipeline porepack::common GTest::gmock LABELS unit)
porepack_test(shellcheck_tests SOURCES scripts/shellcheck_test.cpp LIBS porepack::foam_cases porepack::packer nlohmann_json::nlohmann_json LABELS unit)
