#pragma once
// The radial distribution function g(r) of sphere centres (Sec. IV.A, Fig. 4).
#include <cstdint>
#include <vector>

#include "analysis/porosity.hpp"
#include "packer/packing.hpp"

namespace porepack::analysis {

/// g(s) of the centres in a slab window, in units of `unit` (the mean diameter).
///
/// Both the reference sphere and its neighbour must have their centres in the window, and every
/// periodic image counts. Each bin is normalised by the exact volume of its spherical shell inside the
/// window, summed over the reference spheres (a shell of radius s about a centre a above the window's
/// bottom and b below its top has area 2 pi s (min(s, a) + min(s, b)) inside it), times the density
/// (N - 1) / V of the other centres. An ideal gas then has g = 1 without bias, whatever the window.
///
/// Above a size the reference spheres are a random subset of the window's centres (every centre still counts as a
/// neighbour), as many as give the bin at s = 1 an expected count of at least 1 / e^2 pairs for an ideal gas:
/// a relative standard error of g of at most e there (Poisson), and less beyond, where the shells grow as s^2.
struct Rdf {
  double unit = 0;                ///< length unit (m) of `r`
  double bin = 0;                 ///< bin width in units of `unit`
  double max_used = 0;            ///< largest s reached, in units of `unit` (clipped to half the period)
  std::uint64_t centres = 0;      ///< centres in the window (the neighbours)
  std::uint64_t reference_spheres = 0;  ///< the centres about which pairs are counted (all, or a random subset)
  double relative_error = 0;      ///< 1 / sqrt(expected pairs) in the bin holding s = 1 for an ideal gas (0: none)
  std::vector<double> r;          ///< bin centres, in units of `unit`
  std::vector<double> g;          ///< g at each bin
  std::vector<std::uint64_t> pairs;  ///< ordered pairs counted in each bin
};

/// `max` and `bin` in units of `unit`; `max` is clipped to half the smaller lateral period, beyond which
/// g reflects the periodic images rather than the packing.
/// `relative_error`: e above (0: every centre is a reference); the subset is drawn from the GSL stream of `seed`.
Rdf radial_distribution(const packer::Packing& packing, Slab window, double unit, double max, double bin, double relative_error = 0,
                        std::uint64_t seed = 1);

}  // namespace porepack::analysis
