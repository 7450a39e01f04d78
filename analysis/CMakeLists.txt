# Measurements of Sec. IV on a packing: porosity, coordination number, RDF, overlaps.
add_library(porepack_analysis porosity.cpp contacts.cpp rdf.cpp measurements.cpp radius_correlation.cpp calibration.cpp)
add_library(porepack::analysis ALIAS porepack_analysis)
target_link_libraries(porepack_analysis PUBLIC porepack::packer)
porepack_target(porepack_analysis)
