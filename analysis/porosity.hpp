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

/// Slabs of the stationary-interior rule: 2 mean diameters thick; the top layer is the run of slabs at the top each more
/// than 0.02 looser than the lower half's median (issue 18: rlp and correlated packings grow a loose top layer many
/// diameters thick, which a bulk window 3 D below the top takes in).
inline constexpr double kInteriorSlabDiameters = 2.0;
inline constexpr double kInteriorLooserBy = 0.02;

/// The packing's stationary interior and the loose top layer above it.
struct Interior {
  Slab window;                     ///< from `margin` D above the floor to where the interior ends (m)
  double porosity = 0;             ///< of `window`
  Slab margins;                    ///< [margin D, top - margin D], within which `window` lies (m)
  double margins_porosity = 0;     ///< of `margins`: what the bulk measures took in before issue 18
  double reference = 0;            ///< the median porosity of the slabs in the lower half of [window.z_lo, top]
  double top_layer_porosity = 0;   ///< of [window.z_hi, top]
  double top_layer_thickness() const { return top - window.z_hi; }  ///< (m)
  double top = 0;                  ///< the packing's top (m)
};

/// The stationary interior of a packing whose spheres have mean diameter `d` and reach `top` (m): slabs of
/// kInteriorSlabDiameters D from `margin` D above the floor; the top layer is the run of slabs at the top each more than
/// kInteriorLooserBy looser than the median of the slabs in the lower half, and the interior ends below it, at `margin` D
/// below the top at the latest. `window` is the bulk window [margin D, top - margin D] (not empty). A packing too thin for a slab in its lower
/// half keeps the bulk window, with its porosity as the reference.
Interior stationary_interior(const packer::Packing& packing, double d, const Slab& window, double top);

/// The window of the bulk measures (porosity, coordination, RDF, the correlation of ln r, the case's boxes; issue 18):
/// the stationary interior within [margin D, top - margin D], D the spheres' number-mean diameter and top the highest
/// sphere's top. Where the spheres leave no margin window (it is empty, or there are none), `window` and `margins`
/// are that empty window and the porosities 0: the caller says what to change.
Interior bulk_window(const packer::Packing& packing, double margin);

}  // namespace porepack::analysis
