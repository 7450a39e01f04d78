#pragma once
// packing.csv: one sphere a line, header "x,y,z,r", metres, shortest round-trip decimal.
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "packer/packing.hpp"
#include "scene/scene.hpp"

namespace porepack::io {

/// Writes the spheres; reading the file back gives the same doubles bit for bit.
void write_packing_csv(const std::filesystem::path& file, const std::vector<packer::Sphere>& spheres);

/// Reads spheres; a wrong header, a malformed or non-finite number or a radius <= 0 is an InputError
/// naming the file and line.
std::vector<packer::Sphere> read_packing_csv(const std::filesystem::path& file);

/// The same from a stream; `source` names it in the errors (the file, or what the fuzzer fed in).
std::vector<packer::Sphere> parse_packing_csv(std::istream& in, const std::string& source);

/// A packing read back from disk with the scene that made it.
struct LoadedPacking {
  scene::Scene scene;
  packer::Packing packing;
  std::filesystem::path csv;
  double solid_volume = 0;  ///< sum of sphere volumes (m^3)
};

/// Reads `input` (a `porepack pack` output folder or a packing.csv) and its scene (`scene`, or the scene.toml beside
/// the packing.csv) with `overrides` applied: centres wrapped into the lateral period, the height the scene gives or,
/// for a packing of [packing] count, the initial height Z of Eq. 3.3. A missing packing or scene is an InputError
/// that says what to give.
LoadedPacking load_packing(const std::filesystem::path& input, const std::filesystem::path& scene,
                           const std::vector<std::string>& overrides);

/// load_packing for meshing and solving it (`porepack mesh`, `case`): the packing is made, so the scene given
/// (`scene`, `overrides`) may differ from the scene.toml it was packed with in [mesh], [flow] and [analysis] only;
/// another difference is an InputError that names both and says to pack again.
LoadedPacking load_packing_to_mesh(const std::filesystem::path& input, const std::filesystem::path& scene,
                                   const std::vector<std::string>& overrides);

}  // namespace porepack::io
