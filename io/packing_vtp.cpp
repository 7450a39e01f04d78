#include "io/packing_vtp.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "common/error.hpp"
#include "io/vtk_output.hpp"

namespace porepack::io {

void write_packing_vtp(const std::filesystem::path& file, const std::vector<packer::Sphere>& spheres) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(spheres.size()));
  vtkNew<vtkDoubleArray> radius, diameter;
  radius->SetName("radius");
  diameter->SetName("diameter");
  radius->SetNumberOfValues(static_cast<vtkIdType>(spheres.size()));
  diameter->SetNumberOfValues(static_cast<vtkIdType>(spheres.size()));
  vtkNew<vtkCellArray> vertices;
  vertices->AllocateExact(static_cast<vtkIdType>(spheres.size()), static_cast<vtkIdType>(spheres.size()));
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto id = static_cast<vtkIdType>(i);
    points->SetPoint(id, spheres[i].centre.data());
    radius->SetValue(id, spheres[i].radius);
    diameter->SetValue(id, 2 * spheres[i].radius);
    vertices->InsertNextCell(1, &id);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(vertices);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(diameter);
  poly->GetPointData()->SetActiveScalars("radius");

  write_vtp(file, poly);
}

}  // namespace porepack::io
