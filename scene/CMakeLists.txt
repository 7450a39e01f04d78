# The scene file: what the user wants, parsed strictly, echoed resolved into every output.
add_library(porepack_scene scene.cpp keys.cpp)
add_library(porepack::scene ALIAS porepack_scene)
target_link_libraries(porepack_scene PUBLIC porepack::packer porepack::analysis PRIVATE PkgConfig::tomlplusplus fmt::fmt)
porepack_target(porepack_scene)
