#include "io/vtk_output.hpp"

#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/file_output.hpp"

namespace porepack::io {

void write_vtp(const std::filesystem::path& file, vtkPolyData* poly) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  writer->SetDataModeToBinary();
  writer->WriteToOutputStringOn();
  if (writer->Write() != 1 || writer->GetErrorCode() != 0)
    throw common::InternalError(fmt::format("cannot write '{}': VTK's XML writer failed", file.string()));
  common::write_file(file, writer->GetOutputString());
}

}  // namespace porepack::io
