#pragma once
// Triangle surfaces on disk: STL for snappyHexMesh (binary, or ASCII on request) and VTK PolyData.
#include <filesystem>
#include <string>

#include "meshing/triangle_surface.hpp"

namespace porepack::io {

/// Writes an STL file with one solid named `solid` (snappyHexMesh's region name for ASCII STL).
/// Binary STL stores single-precision coordinates; for a box of side L that is L * 6e-8 (m).
void write_stl(const std::filesystem::path& file, const meshing::TriangleSurface& surface, const std::string& solid, bool ascii);

/// Reads a binary or ASCII STL back, merging coincident points (tests use it to check a written file).
meshing::TriangleSurface read_stl(const std::filesystem::path& file);

/// Writes the surface as VTK XML PolyData (.vtp) with a cell array "region" (sphere or bridge index).
void write_surface_vtp(const std::filesystem::path& file, const meshing::TriangleSurface& surface);

}  // namespace porepack::io
