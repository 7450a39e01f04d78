#pragma once
// Horizontal slices of a packing as pictures (the paper's Fig. 14): each sphere's cross-section with
// the plane, filled and coloured by radius, periodic images included.
#include <filesystem>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::io {

/// Writes slice_<k>.png at each height in `heights` (m): `width` pixels across X, Y in proportion.
/// Colour is ln r on the viridis scale from r_lo (dark) to r_hi (yellow); the pore space is white.
void write_slices_png(const std::filesystem::path& dir, const packer::Packing& packing, const std::vector<double>& heights,
                      int width, double r_lo, double r_hi);

}  // namespace porepack::io
