#pragma once
// packing.csv: one sphere a line, header "x,y,z,r", metres, shortest round-trip decimal.
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::io {

/// Writes the spheres; reading the file back gives the same doubles bit for bit.
void write_packing_csv(const std::filesystem::path& file, const std::vector<packer::Sphere>& spheres);

/// Reads spheres; a wrong header, a malformed or non-finite number or a radius <= 0 is an InputError
/// naming the file and line.
std::vector<packer::Sphere> read_packing_csv(const std::filesystem::path& file);

/// The same from a stream; `source` names it in the errors (the file, or what the fuzzer fed in).
std::vector<packer::Sphere> parse_packing_csv(std::istream& in, const std::string& source);

}  // namespace porepack::io
