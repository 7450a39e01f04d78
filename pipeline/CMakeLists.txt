# porepack's commands as a library: each stage (pack, surfaces, case, permeability), and `porepack run`'s stages,
# what each depends on, run.json, and which a run redoes (and why).
add_library(porepack_pipeline stages.cpp pack_stage.cpp case_stage.cpp execute.cpp run.cpp)
add_library(porepack::pipeline ALIAS porepack_pipeline)
target_link_libraries(porepack_pipeline PUBLIC porepack::scene porepack::io porepack::analysis porepack::foam_cases porepack::common PRIVATE nlohmann_json::nlohmann_json
                      PkgConfig::tomlplusplus fmt::fmt)
target_compile_definitions(porepack_pipeline PRIVATE POREPACK_VERSION="${PROJECT_VERSION}")
porepack_target(porepack_pipeline)
