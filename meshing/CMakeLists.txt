# Sphere surfaces for snappyHexMesh: the sample box, periodic images, contact treatments, triangles.
# Writing them (STL, VTK) is io/'s job; this module has no file formats and no OpenFOAM.
add_library(porepack_meshing triangle_surface.cpp sample_box.cpp contact_treatment.cpp mesh_plan.cpp)
add_library(porepack::meshing ALIAS porepack_meshing)
target_link_libraries(porepack_meshing PUBLIC porepack::packer Eigen3::Eigen PRIVATE porepack::analysis fmt::fmt)
porepack_target(porepack_meshing)
