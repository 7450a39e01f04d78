#pragma once
// Regular lattices of equal spheres: the classical cases the flow pipeline is validated against
// (simple cubic against Zick & Homsy 1982; BCC and FCC beside it).
#include <array>
#include <string>

#include "packer/packing.hpp"

namespace porepack::packer {

enum class LatticeKind { sc, bcc, fcc };
LatticeKind lattice_kind_from(const std::string& name);  ///< "sc", "bcc", "fcc"
std::string to_string(LatticeKind kind);

/// Spheres per cubic unit cell (1, 2, 4) and the solid fraction at which they touch
/// (pi/6, sqrt(3) pi/8, sqrt(2) pi/6).
int spheres_per_cell(LatticeKind kind);
double touching_solid_fraction(LatticeKind kind);

/// The cube side L (m) of a unit cell holding spheres of `radius` at solid fraction c:
/// c = n (4/3) pi r^3 / L^3.
double lattice_spacing(LatticeKind kind, double radius, double solid_fraction);

/// cells[0] x cells[1] x cells[2] unit cells of spheres of `radius` (m) at `solid_fraction` c. The
/// domain is the lattice's period (size_x, size_y, height); the simple cubic sphere sits at the cell
/// centre, so that below touching no sphere crosses the box. Throws std::invalid_argument when c is
/// not in (0, touching].
Packing lattice_packing(LatticeKind kind, double radius, double solid_fraction, const std::array<int, 3>& cells);

}  // namespace porepack::packer
