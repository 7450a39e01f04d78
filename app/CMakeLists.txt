# The `porepack` command: a thin main over the modules.
add_executable(porepack main.cpp pack_command.cpp analyze_command.cpp case_command.cpp run_command.cpp)
target_link_libraries(porepack PRIVATE porepack::scene porepack::io porepack::foam_cases porepack::pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(porepack PRIVATE POREPACK_VERSION="${PROJECT_VERSION}")
porepack_target(porepack)
set_target_properties(porepack PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
