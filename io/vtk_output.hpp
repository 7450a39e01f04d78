#pragma once
// VTK's writers onto a stream whose every write porepack checks (as common::write_file does), so that a full disk is
// a clear error. VTK 9.1's XML writer crashes (a double free in DeletePositionArrays) when the disk fills under it
// (issue 15, faults), so it never sees the failure; writing into memory instead held the file twice over at the peak
// of `porepack pack` (issue 19, docs/performance_notes.md).
#include <filesystem>

class vtkPolyData;

namespace porepack::io {

/// `poly` as a binary VTK XML PolyData file (.vtp) at `file`; InternalError naming the file on any failure.
void write_vtp(const std::filesystem::path& file, vtkPolyData* poly);

}  // namespace porepack::io
