#pragma once
// Porosity from exact sphere-slab intersection volumes.
//
// The lateral window is always the whole period X by Y, so periodic wrapping needs no special case:
// the part of a sphere beyond x = X is the part of its image inside. Only the z cut matters.
// Overlapping spheres count their common volume twice; the overlap check says when that matters.
#include <vector>

#include "packer/packing.hpp"

namespace porepack::analysis {

/// A horizontal slab z_lo <= z <= z_hi (m) across the whole lateral period.
struct Slab {
  double z_lo = 0;
  double z_hi = 0;
  double thickness() const { return z_hi - z_lo; }
};

/// Volume (m^3) of the part of a sphere between the planes z_lo and z_hi: the integral of
/// pi (r^2 - (z - z_c)^2) over their overlap with [z_c - r, z_c + r]. Exact; 0 when disjoint.
double slab_solid_volume(const packer::Sphere& sphere, Slab slab);

/// Porosity of the slab: 1 - (sum of slab_solid_volume) / (X Y (z_hi - z_lo)).
double slab_porosity(const packer::Packing& packing, Slab slab);

/// Porosity in consecutive slabs of thickness `bin` (m) from z = 0 up to `z_top` (m); the last slab
/// is cut at z_top. One pass over the spheres: each adds its volume to the slabs it crosses.
struct ProfileBin {
  double z_lo, z_hi, porosity;
};
std::vector<ProfileBin> porosity_profile(const packer::Packing& packing, double bin, double z_top);

}  // namespace porepack::analysis
