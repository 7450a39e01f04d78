#include "io/slices_png.hpp"

#include "common/interrupt.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include "common/error.hpp"
#include "common/file_output.hpp"

namespace porepack::io {
namespace {

// Viridis (matplotlib's default colour map) at 9 evenly spaced points, interpolated linearly.
std::array<unsigned char, 3> viridis(double t) {
  static const double table[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},   {44, 113, 142}, {33, 144, 141},
                                     {39, 173, 129}, {92, 200, 99},  {170, 220, 50},  {253, 231, 37}};
  t = std::clamp(t, 0.0, 1.0) * 8;
  const int k = std::min(7, static_cast<int>(t));
  const double f = t - k;
  std::array<unsigned char, 3> c;
  for (int i = 0; i < 3; ++i) c[i] = static_cast<unsigned char>(std::lround(table[k][i] + f * (table[k + 1][i] - table[k][i])));
  return c;
}

}  // namespace

namespace {

// Paints the packing's cross-sections at height z into the image columns [offset, offset + width) of a picture
// `stride` pixels wide.
void paint(unsigned char* pixels, int stride, int offset, int width, int height, const packer::Packing& packing, double z, double log_lo,
           double span) {
  const auto& d = packing.domain;
  const double px = d.size_x / width;  // metres per pixel
  for (const auto& s : packing.spheres) {
    const double dz = z - s.centre.z();
    if (std::abs(dz) >= s.radius) continue;
    const double rc = std::sqrt(s.radius * s.radius - dz * dz);
    const auto colour = viridis((std::log(s.radius) - log_lo) / span);
    // The circle and its images across the lateral edges.
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy) {
        const double cx = s.centre.x() + ix * d.size_x, cy = s.centre.y() + iy * d.size_y;
        const int x0 = std::max(0, static_cast<int>(std::floor((cx - rc) / px))), x1 = std::min(width - 1, static_cast<int>(std::floor((cx + rc) / px)));
        const int y0 = std::max(0, static_cast<int>(std::floor((cy - rc) / px))), y1 = std::min(height - 1, static_cast<int>(std::floor((cy + rc) / px)));
        for (int j = y0; j <= y1; ++j)
          for (int i = x0; i <= x1; ++i) {
            const double u = (i + 0.5) * px - cx, v = (j + 0.5) * px - cy;
            if (u * u + v * v > rc * rc) continue;
            unsigned char* p = pixels + (static_cast<std::size_t>(j) * stride + offset + i) * 3;
            p[0] = colour[0], p[1] = colour[1], p[2] = colour[2];
          }
      }
  }
}

}  // namespace

void write_slices_png(const std::filesystem::path& dir, const packer::Packing& packing, const std::vector<double>& heights,
                      int width, double r_lo, double r_hi, const PlacedSlices* placed) {
  const auto& d = packing.domain;
  const double px = d.size_x / width;  // metres per pixel
  const int height = std::max(1, static_cast<int>(std::lround(d.size_y / px)));
  const int gap = placed ? std::max(4, width / 40) : 0;
  const int stride = placed ? 2 * width + gap : width;
  const double log_lo = std::log(r_lo), span = std::max(1e-300, std::log(r_hi) - log_lo);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    common::throw_if_interrupted();
    vtkNew<vtkImageData> image;
    image->SetDimensions(stride, height, 1);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* pixels = static_cast<unsigned char*>(image->GetScalarPointer());
    std::fill(pixels, pixels + static_cast<std::size_t>(stride) * height * 3, 255);
    if (placed) {
      paint(pixels, stride, 0, width, height, placed->packing, placed->heights.at(k), log_lo, span);
      for (int j = 0; j < height; ++j)  // a grey bar between the two
        for (int i = width; i < width + gap; ++i) std::fill_n(pixels + (static_cast<std::size_t>(j) * stride + i) * 3, 3, 160);
    }
    paint(pixels, stride, placed ? width + gap : 0, width, height, packing, heights[k], log_lo, span);
    // Encoded in memory and written by write_file, so that a full disk names the file and the reason.
    vtkNew<vtkPNGWriter> writer;
    const auto file = dir / fmt::format("slice_{:03d}.png", k);
    writer->SetInputData(image);
    writer->WriteToMemoryOn();
    writer->Write();
    vtkUnsignedCharArray* png = writer->GetResult();
    if (writer->GetErrorCode() != 0 || !png) throw common::InternalError(fmt::format("cannot write '{}': VTK's PNG writer failed", file.string()));
    common::write_file(file, std::string_view(reinterpret_cast<const char*>(png->GetPointer(0)),
                                              static_cast<std::size_t>(png->GetNumberOfTuples() * png->GetNumberOfComponents())));
  }
}

}  // namespace porepack::io
