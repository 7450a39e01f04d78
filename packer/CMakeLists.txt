# The packing engine. Deliberately free of VTK, gmsh and OpenFOAM so that its tests stay fast.
add_library(porepack_packer
  random_stream.cpp
  size_distribution.cpp
  initial_placement.cpp
  cell_grid.cpp
  size_class_grid.cpp
  stability.cpp
  rolling.cpp
  rearrangement.cpp
  correlated_field.cpp
  lattice.cpp)
add_library(porepack::packer ALIAS porepack_packer)
target_link_libraries(porepack_packer PUBLIC porepack::common Eigen3::Eigen GSL::gsl PRIVATE PkgConfig::fftw3)
porepack_target(porepack_packer)
