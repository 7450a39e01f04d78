cmake_minimum_required(VERSION 3.25)
project(porepack VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Random packings of random-size spheres (Yang, Miller & Turcoliver 1996) to OpenFOAM permeability")

# ---- options ---------------------------------------------------------------------------------
option(POREPACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(POREPACK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(POREPACK_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(porepack_target)

# ---- dependencies (Debian 12 packages, installed by scripts/setup.sh) -------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL 2.7 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(tomlplusplus REQUIRED IMPORTED_TARGET tomlplusplus>=3.3)
pkg_check_modules(fftw3 REQUIRED IMPORTED_TARGET fftw3>=3.3)
find_package(CLI11 2.1 REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)

# ---- modules, in pipeline order -------------------------------------------------------------
add_subdirectory(common)    # errors, progress, interrupts
add_subdirectory(packer)    # radii drawn, spheres placed and (later) moved; no VTK/gmsh/OpenFOAM
add_subdirectory(analysis)  # porosity, coordination, RDF, overlap (Sec. IV)
add_subdirectory(meshing)   # sphere surfaces for snappyHexMesh: sample box, images, contacts
add_subdirectory(scene)     # scene TOML: strict parsing, overrides, resolved echo
add_subdirectory(io)        # packing.csv, stats.json, packing.vtp, STL, atomic output folders
add_subdirectory(foam_cases) # OpenFOAM case directories and the permeability they give
add_subdirectory(pipeline)  # porepack run: stages, their inputs, what a rerun redoes
add_subdirectory(app)       # the `porepack` command
add_subdirectory(fuzz)      # fuzz targets: scene parser, packing.csv reader, a packing step

if(POREPACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
