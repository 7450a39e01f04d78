# The `porepack` command: a thin main over the modules.
add_executable(porepack main.cpp)
target_link_libraries(porepack PRIVATE porepack::pipeline porepack::scene CLI11::CLI11)
target_compile_definitions(porepack PRIVATE POREPACK_VERSION="${PROJECT_VERSION}")
porepack_target(porepack)
set_target_properties(porepack PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
