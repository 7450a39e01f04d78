#pragma once
// VTK's writers, made to write into memory: porepack writes the bytes itself (common::write_file), so that a
// full disk is a clear error. VTK 9.1's XML writer crashes (a double free in DeletePositionArrays) when the disk
// fills under it (issue 15, faults).
#include <filesystem>

class vtkPolyData;

namespace porepack::io {

/// `poly` as a binary VTK XML PolyData file (.vtp) at `file`; InternalError naming the file on any failure.
void write_vtp(const std::filesystem::path& file, vtkPolyData* poly);

}  // namespace porepack::io
