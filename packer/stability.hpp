#pragma once
// The stability rules of Sec. III.B: when a rolling sphere may be registered.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::packer {

/// The rule a sphere was registered under.
enum class SupportKind : std::uint8_t {
  none = 0,     ///< not (yet) stable
  floor,        ///< resting on the floor z = 0
  three_point,  ///< three contacting lower spheres whose centres' xy triangle holds the sphere's xy centre
  bridge,       ///< one or two lower supports and one or two lateral contacts, xy centre inside their triangle
  saddle,       ///< r < r_c, nested on two lower supports
  equilibrium,  ///< a frictionless equilibrium none of the rules above names (e.g. a lateral contact with bridging off)
};
std::string_view to_string(SupportKind kind);

/// A sphere in contact with the one being tested: its centre (the periodic image next to it) and radius.
struct Contact {
  Vec3 centre;
  double radius = 0;
};

/// The rules' parameters.
struct StabilityRules {
  double small_radius = 0;  ///< r_c (m): smaller spheres are stable on two supports (the saddle rule)
  bool bridging = true;     ///< accept bridges (lateral contacts) as stable
};

/// True when the xy projection of `p` lies inside (or on) the xy triangle a b c. Degenerate (collinear)
/// triangles hold nothing: their area is below 1e-12 of the squared longest side.
bool xy_in_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// The first rule, in the order floor, three_point, bridge, saddle, that a sphere of radius r at p with
/// these contacts satisfies; SupportKind::none if none does. A contact is a support when its centre lies
/// below p (z_j < z_i), lateral otherwise. `on_floor`: the sphere touches the floor.
SupportKind stable_kind(const Vec3& p, double r, std::span<const Contact> contacts, bool on_floor, const StabilityRules& rules);

/// True when gravity can be balanced by non-negative normal forces of the contacts (frictionless static
/// equilibrium): the vertical is in the cone of the contact normals (p - c_j) / |p - c_j|.
bool frictionless_equilibrium(const Vec3& p, std::span<const Contact> contacts);

/// True when the sphere satisfies the particular rule `kind` (not merely some rule).
bool satisfies(SupportKind kind, const Vec3& p, double r, std::span<const Contact> contacts, bool on_floor,
               const StabilityRules& rules);

/// Indices of the spheres of a finished packing whose registered rule does not hold with their
/// contacts there (gap <= tolerance * (r_i + r_j), periodic images included). Registration only ever
/// adds contacts to a sphere, so a correct packing gives none. On `threads` threads (the same result).
std::vector<std::size_t> unstable_spheres(const Packing& packing, std::span<const SupportKind> kinds,
                                          const StabilityRules& rules, double tolerance = 1e-9, int threads = 1);

}  // namespace porepack::packer
