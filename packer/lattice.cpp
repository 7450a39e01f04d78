#include "packer/lattice.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace porepack::packer {

LatticeKind lattice_kind_from(const std::string& name) {
  if (name == "sc") return LatticeKind::sc;
  if (name == "bcc") return LatticeKind::bcc;
  if (name == "fcc") return LatticeKind::fcc;
  throw std::invalid_argument(fmt::format("unknown lattice \"{}\"; allowed: sc, bcc, fcc", name));
}

std::string to_string(LatticeKind kind) {
  switch (kind) {
    case LatticeKind::bcc: return "bcc";
    case LatticeKind::fcc: return "fcc";
    default: return "sc";
  }
}

int spheres_per_cell(LatticeKind kind) { return kind == LatticeKind::sc ? 1 : kind == LatticeKind::bcc ? 2 : 4; }

double touching_solid_fraction(LatticeKind kind) {
  constexpr double pi = std::numbers::pi;
  switch (kind) {
    case LatticeKind::bcc: return std::sqrt(3.0) * pi / 8;
    case LatticeKind::fcc: return std::sqrt(2.0) * pi / 6;
    default: return pi / 6;
  }
}

double lattice_spacing(LatticeKind kind, double radius, double c) {
  return std::cbrt(spheres_per_cell(kind) * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius / c);
}

Packing lattice_packing(LatticeKind kind, double radius, double c, const std::array<int, 3>& cells) {
  const double touching = touching_solid_fraction(kind);
  if (!(c > 0 && c <= touching * (1 + 1e-12)))
    throw std::invalid_argument(fmt::format("solid_fraction {} out of range for a {} lattice: (0, {:.6f}] (touching)", c, to_string(kind), touching));
  if (!(radius > 0) || cells[0] < 1 || cells[1] < 1 || cells[2] < 1)
    throw std::invalid_argument("lattice_packing: radius must be > 0 and every cell count >= 1");
  const double L = lattice_spacing(kind, radius, std::min(c, touching));
  // Basis in units of L. SC at the centre; BCC and FCC shifted by L/4 so that no sphere sits on a corner.
  std::vector<Vec3> basis;
  if (kind == LatticeKind::sc) basis = {Vec3(0.5, 0.5, 0.5)};
  else if (kind == LatticeKind::bcc) basis = {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.75)};
  else basis = {Vec3(0.25, 0.25, 0.25), Vec3(0.75, 0.75, 0.25), Vec3(0.75, 0.25, 0.75), Vec3(0.25, 0.75, 0.75)};
  Packing p;
  p.domain = {cells[0] * L, cells[1] * L, cells[2] * L};
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k)
        for (const auto& b : basis) p.spheres.push_back({(Vec3(i, j, k) + b) * L, radius});
  return p;
}

}  // namespace porepack::packer
