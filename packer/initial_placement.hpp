#pragma once
// Sec. III.A: the initial, overlapping placement of spheres in the domain.
#include <cstdint>
#include <optional>

#include "packer/correlated_field.hpp"
#include "packer/packing.hpp"
#include "packer/size_distribution.hpp"

namespace porepack::packer {

/// What fixes the number of spheres: either the initial depth Z, and spheres are added while
/// Eq. 3.3 still holds, or the count N, and Z follows from Eq. 3.3 taken with equality.
struct PlacementSpec {
  double size_x = 0;                   ///< X (m)
  double size_y = 0;                   ///< Y (m)
  std::optional<double> height;        ///< Z (m); exactly one of height and count is set
  std::optional<std::uint64_t> count;  ///< N
  double initial_porosity = 0.45;      ///< phi_0 of Eq. 3.3
  std::uint64_t seed = 1;              ///< scene seed for the radii and positions streams
};

/// How correlated radii and centres are placed.
enum class CorrelatedPlacement {
  /// Sec. III.A as the paper writes it: centres uniform, each radius F^-1(Phi(Y)) at its centre. Patches
  /// of large spheres then hold more solid than patches of small ones (the solid fraction follows r^3).
  paper,
  /// The field gives the radius of the solid at each point, G^-1(Phi(Y)) with G the volume-weighted
  /// distribution (SizeDistribution::volume_weighted), and centres are placed with a density proportional
  /// to 1 / r^3 there, so that every patch holds the same share of solid and the radii of the spheres
  /// still follow the number distribution F.
  even_solid,
};

/// Spatially correlated radii (Sec. III.A): the field to simulate over the initial domain. Its size is
/// filled in by place_initial.
struct Correlation {
  FieldSpec field;  ///< lengths, spacing and seed; size_x, size_y, size_z are set by place_initial
  CorrelatedPlacement placement = CorrelatedPlacement::paper;
  /// even_solid only: the field's z over the placement's, s in (0, 1]. The field is simulated over s Z and read at
  /// s z, so that a packing s times as deep as the placement has the field's l_cz where the spheres lie (1: read
  /// where they are placed).
  double vertical_scale = 1;
};

/// What the correlated placement did.
struct CorrelationReport {
  int nodes_x = 0, nodes_y = 0, nodes_z = 0, embedded_nz = 0, embeddings_tried = 0;
  double min_eigenvalue = 0;  ///< smallest over largest eigenvalue of the embedding
  double z_stretch = 1;       ///< count mode: Z / (Z the field was simulated over), ~ 1 +- 1/sqrt(N)
  double seconds = 0;         ///< time to simulate the field
};

/// Places spheres with radii from `sizes` and centres uniform in [0,X) x [0,Y) x [0,Z).
///
/// Eq. 3.3, phi_0 <= 1 - (4 pi / 3 V_t) sum r_i^3, is read as: add spheres while it holds, so with a
/// given Z the result has the largest N for which it holds. With a given N, Z is chosen so that it holds
/// with equality. Radii and positions come from separate streams of the scene seed.
/// Throws std::invalid_argument for an inconsistent spec (messages name the parameter).
///
/// With `correlation`, each radius is instead F^-1(Phi(Y)) at the field node nearest the sphere's centre
/// (the p field). With a given N the field is simulated over the depth that Eq. 3.3 gives for the
/// distribution's E[r^3], and the centres' z are then stretched so that Eq. 3.3 holds with equality for
/// the radii drawn (report->z_stretch).
Packing place_initial(const PlacementSpec& spec, const SizeDistribution& sizes, const Correlation* correlation = nullptr,
                      CorrelationReport* report = nullptr);

/// 1 - (4 pi / 3 V_t) sum r_i^3 for the packing's domain: the right-hand side of Eq. 3.3.
double initial_porosity_eq_3_3(const Packing& packing);

}  // namespace porepack::packer
