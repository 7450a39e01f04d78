#pragma once
// packing.vtp: the sphere centres as VTK PolyData vertices with point arrays "radius" (m) and
// "diameter" (m), ready for ParaView's Glyph filter (sphere glyph, scale by "diameter").
#include <filesystem>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::io {

void write_packing_vtp(const std::filesystem::path& file, const std::vector<packer::Sphere>& spheres);

}  // namespace porepack::io
