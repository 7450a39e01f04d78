# OpenFOAM v1912 case directories (dictionaries, Allrun) and the permeability read back from them.
add_library(porepack_foam_cases case_writer.cpp case_plan.cpp medium.cpp permeability.cpp run_cost.cpp)
add_library(porepack::foam_cases ALIAS porepack_foam_cases)
target_link_libraries(porepack_foam_cases PUBLIC porepack::meshing porepack::scene nlohmann_json::nlohmann_json PRIVATE porepack::io fmt::fmt GSL::gsl)
porepack_target(porepack_foam_cases)
