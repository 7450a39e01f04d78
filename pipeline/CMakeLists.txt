# `porepack run`'s stages: what each depends on, run.json, and which a run redoes (and why).
add_library(porepack_pipeline stages.cpp pack_stage.cpp execute.cpp)
add_library(porepack::pipeline ALIAS porepack_pipeline)
target_link_libraries(porepack_pipeline PUBLIC porepack::scene porepack::io porepack::analysis porepack::foam_cases PRIVATE porepack::io nlohmann_json::nlohmann_json
                      PkgConfig::tomlplusplus fmt::fmt)
porepack_target(porepack_pipeline)
