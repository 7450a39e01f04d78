# Files in and out: packing.csv, stats.json and its CSVs, packing.vtp, atomic output folders.
add_library(porepack_io packing_csv.cpp stats_json.cpp packing_vtp.cpp output_dir.cpp slices_png.cpp surface_files.cpp vtk_output.cpp)
add_library(porepack::io ALIAS porepack_io)
target_link_libraries(porepack_io
  PUBLIC porepack::packer porepack::analysis porepack::meshing porepack::scene
  PRIVATE nlohmann_json::nlohmann_json VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage)
target_compile_definitions(porepack_io PRIVATE POREPACK_VERSION="${PROJECT_VERSION}")
porepack_target(porepack_io)
