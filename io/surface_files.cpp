#include "io/surface_files.hpp"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/progress.hpp"
#include "io/vtk_output.hpp"

namespace porepack::io {
namespace {

using meshing::Vec3;

Vec3 unit_normal(const meshing::TriangleSurface& s, const std::array<std::uint32_t, 3>& t) {
  const Vec3 n = (s.points[t[1]] - s.points[t[0]]).cross(s.points[t[2]] - s.points[t[0]]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

void put_float(std::ostream& out, double v) {
  const float f = static_cast<float>(v);
  char bytes[4];
  std::memcpy(bytes, &f, 4);  // STL is little-endian, as is every machine porepack builds on
  out.write(bytes, 4);
}

}  // namespace

void write_stl(const std::filesystem::path& file, const meshing::TriangleSurface& s, const std::string& solid, bool ascii) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw common::InternalError(common::write_failure(file, errno));
  common::Progress progress("stl", s.triangles.size());
  if (ascii) {
    out << "solid " << solid << "\n";
    for (const auto& t : s.triangles) {
      progress.update(static_cast<std::size_t>(&t - s.triangles.data()) + 1);  // also stops on Ctrl-C
      const Vec3 n = unit_normal(s, t);
      out << fmt::format("  facet normal {:.9g} {:.9g} {:.9g}\n    outer loop\n", n.x(), n.y(), n.z());
      for (auto v : t) out << fmt::format("      vertex {:.12g} {:.12g} {:.12g}\n", s.points[v].x(), s.points[v].y(), s.points[v].z());
      out << "    endloop\n  endfacet\n";
    }
    out << "endsolid " << solid << "\n";
  } else {
    std::array<char, 80> header{};
    const std::string text = fmt::format("porepack binary STL, solid {}", solid);
    std::memcpy(header.data(), text.data(), std::min(text.size(), header.size()));
    out.write(header.data(), header.size());
    const auto count = static_cast<std::uint32_t>(s.triangles.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    for (const auto& t : s.triangles) {
      progress.update(static_cast<std::size_t>(&t - s.triangles.data()) + 1);
      const Vec3 n = unit_normal(s, t);
      for (int k = 0; k < 3; ++k) put_float(out, n[k]);
      for (auto v : t)
        for (int k = 0; k < 3; ++k) put_float(out, s.points[v][k]);
      const std::uint16_t attribute = 0;
      out.write(reinterpret_cast<const char*>(&attribute), 2);
    }
  }
  progress.finish();
  out.close();
  if (!out) throw common::InternalError(common::write_failure(file, errno));
}

meshing::TriangleSurface read_stl(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw common::InputError(fmt::format("cannot open '{}': {}", file.string(), std::strerror(errno)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string data = buffer.str();
  meshing::TriangleSurface s;
  std::map<std::array<double, 3>, std::uint32_t> index;
  auto add = [&](const std::array<double, 3>& p) {
    auto [it, inserted] = index.emplace(p, static_cast<std::uint32_t>(s.points.size()));
    if (inserted) s.points.emplace_back(p[0], p[1], p[2]);
    return it->second;
  };
  const bool ascii = data.rfind("solid", 0) == 0 && data.find("facet") != std::string::npos;
  if (ascii) {
    std::istringstream text(data);
    std::string word;
    std::vector<std::uint32_t> corners;
    while (text >> word) {
      if (word != "vertex") continue;
      std::array<double, 3> p{};
      text >> p[0] >> p[1] >> p[2];
      corners.push_back(add(p));
      if (corners.size() == 3) {
        s.triangles.push_back({corners[0], corners[1], corners[2]});
        corners.clear();
      }
    }
  } else {
    if (data.size() < 84) throw common::InputError(fmt::format("'{}': too short for a binary STL", file.string()));
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (data.size() != 84 + 50 * static_cast<std::size_t>(count))
      throw common::InputError(fmt::format("'{}': binary STL says {} triangles but has {} bytes", file.string(), count, data.size()));
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* rec = data.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;
      std::array<std::uint32_t, 3> tri{};
      for (int v = 0; v < 3; ++v) {
        std::array<float, 3> f{};
        std::memcpy(f.data(), rec + 12 * v, 12);
        tri[v] = add({f[0], f[1], f[2]});
      }
      s.triangles.push_back(tri);
    }
  }
  s.region.assign(s.triangles.size(), 0);
  return s;
}

void write_surface_vtp(const std::filesystem::path& file, const meshing::TriangleSurface& s) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(s.points.size()));
  for (std::size_t i = 0; i < s.points.size(); ++i) points->SetPoint(static_cast<vtkIdType>(i), s.points[i].data());
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(s.triangles.size()), static_cast<vtkIdType>(3 * s.triangles.size()));
  vtkNew<vtkIntArray> region;
  region->SetName("region");
  region->SetNumberOfValues(static_cast<vtkIdType>(s.triangles.size()));
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const vtkIdType ids[3] = {s.triangles[t][0], s.triangles[t][1], s.triangles[t][2]};
    polys->InsertNextCell(3, ids);
    region->SetValue(static_cast<vtkIdType>(t), t < s.region.size() ? s.region[t] : 0);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetPolys(polys);
  poly->GetCellData()->AddArray(region);
  write_vtp(file, poly);
}

}  // namespace porepack::io
