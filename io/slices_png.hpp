#pragma once
// Horizontal slices of a packing as pictures (the paper's Fig. 14): each sphere's cross-section with
// the plane, filled and coloured by radius, periodic images included.
#include <filesystem>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::io {

/// The initial placement to draw beside the packing, at its own heights (one for each of the packing's, m).
struct PlacedSlices {
  packer::Packing packing;
  std::vector<double> heights;
};

/// Writes slice_<k>.png at each height in `heights` (m): `width` pixels across X, Y in proportion.
/// Colour is ln r on the viridis scale from r_lo (dark) to r_hi (yellow); the pore space is white.
/// With `placed`, each picture shows the placement's slice on the left of the packing's, a grey bar between.
void write_slices_png(const std::filesystem::path& dir, const packer::Packing& packing, const std::vector<double>& heights,
                      int width, double r_lo, double r_hi, const PlacedSlices* placed = nullptr);

}  // namespace porepack::io
