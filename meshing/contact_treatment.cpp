#include "meshing/contact_treatment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/porosity.hpp"

namespace porepack::meshing {
namespace {

constexpr double kPi = std::numbers::pi;

double ball_volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// The part of a cylinder of radius rho, its axis through the centre of a ball of radius r, that lies
// inside the ball on one side of the centre: a straight piece to sqrt(r^2 - rho^2), then a cap.
double half_cylinder_in_ball(double rho, double r) {
  const double h0 = std::sqrt(std::max(0.0, r * r - rho * rho));
  const double cap = r - h0;
  return kPi * rho * rho * h0 + kPi * cap * cap * (3 * r - cap) / 3;
}

struct Pair {
  std::size_t i, j;
  Vec3 d;  // minimum-image vector from i to j
};

// Every pair of spheres of the periodic tile that overlap or touch, through any image: a sphere as
// wide as the box touches its own images (a simple cubic lattice at touching), and in a box under
// four radii wide two spheres can meet through more than one image.
std::vector<Pair> overlapping_pairs(const std::vector<PlacedSphere>& s, const Box& box, double tolerance) {
  std::vector<Pair> pairs;
  const Vec3 size = box.size();
  const int kz = box.z_periodic ? 2 : 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = i; j < s.size(); ++j) {
      const double reach = (s[i].radius + s[j].radius) * (1 + tolerance);
      const Vec3 nearest = minimum_image(s[i].centre, s[j].centre, box);
      if (i != j && nearest.squaredNorm() > reach * reach) continue;  // no image is nearer than the nearest
      const Vec3 direct = s[j].centre - s[i].centre;
      for (int a = -2; a <= 2; ++a) {
        for (int b = -2; b <= 2; ++b) {
          for (int c = -kz; c <= kz; ++c) {
            // A sphere and its own image: count each pair of images once (the shift, not its negative).
            if (i == j && (a < 0 || (a == 0 && (b < 0 || (b == 0 && c <= 0))))) continue;
            const Vec3 d = direct + Vec3(a * size.x(), b * size.y(), c * size.z());
            if (d.squaredNorm() <= reach * reach) pairs.push_back({i, j, d});
          }
        }
      }
    }
  }
  return pairs;
}

// Whether the solid between a pair (a lens, a bridge) is the box's: with a periodic z, always; between mirror
// faces, where the middle of the pair's centres lies (a lens cut by a face is counted whole or not at all:
// exact contacts have none, treated ones are thin).
bool pair_counts(const Box& box, const Vec3& a, const Vec3& d) {
  const double mid = a.z() + 0.5 * d.z();
  return box.z_periodic || (mid >= box.lo.z() && mid < box.hi.z());
}

// The solid in the box: with a periodic z, one period of it; without, the balls cut by the z faces.
double solid_volume(const std::vector<PlacedSphere>& s, const std::vector<Pair>& pairs, const Box& box) {
  double v = 0;
  for (const auto& p : s)
    v += box.z_periodic ? ball_volume(p.radius) : analysis::slab_solid_volume({p.centre, p.radius}, {box.lo.z(), box.hi.z()});
  for (const auto& p : pairs)
    if (pair_counts(box, s[p.i].centre, p.d)) v -= lens_volume(s[p.i].radius, s[p.j].radius, p.d.norm());
  return v;
}

}  // namespace

ContactTreatment contact_treatment_from(const std::string& name) {
  if (name == "exact") return ContactTreatment::exact;
  if (name == "shrink") return ContactTreatment::shrink;
  if (name == "enlarge") return ContactTreatment::enlarge;
  if (name == "bridge") return ContactTreatment::bridge;
  throw std::invalid_argument(fmt::format("unknown contact treatment \"{}\"; allowed: exact, shrink, enlarge, bridge", name));
}

std::string to_string(ContactTreatment t) {
  switch (t) {
    case ContactTreatment::shrink: return "shrink";
    case ContactTreatment::enlarge: return "enlarge";
    case ContactTreatment::bridge: return "bridge";
    default: return "exact";
  }
}

double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0;
  if (d <= std::abs(r1 - r2)) return ball_volume(std::min(r1, r2));
  const double s = r1 + r2 - d;
  return kPi * s * s * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) / (12 * d);
}

TreatedTile treat_contacts(const std::vector<PlacedSphere>& tile, const Box& box, ContactTreatment treatment, double change,
                           double tolerance) {
  if (treatment != ContactTreatment::exact && !(change > 0 && change < 1))
    throw std::invalid_argument(fmt::format("contact change must be in (0, 1), got {}", change));
  TreatedTile out;
  const auto packed_pairs = overlapping_pairs(tile, box, tolerance);
  out.solid_volume_packed = solid_volume(tile, packed_pairs, box);
  out.contacts = packed_pairs.size();
  out.spheres = tile;
  if (treatment == ContactTreatment::shrink || treatment == ContactTreatment::enlarge) {
    const double f = treatment == ContactTreatment::shrink ? 1 - change : 1 + change;
    for (auto& s : out.spheres) s.radius *= f;
    out.solid_volume_treated = solid_volume(out.spheres, overlapping_pairs(out.spheres, box, 0), box);
    return out;
  }
  out.solid_volume_treated = out.solid_volume_packed;
  if (treatment == ContactTreatment::bridge) {
    for (const auto& p : packed_pairs) {
      const auto& a = tile[p.i];
      const auto& b = tile[p.j];
      const double rho = change * std::min(a.radius, b.radius);
      const double dist = p.d.norm();
      if (!(dist > 0)) continue;  // coincident centres: one sphere hides the other, nothing to bridge
      Bridge br{a.centre, a.centre + p.d, rho, {0, 0, 0}};
      out.bridges.push_back(br);
      if (pair_counts(box, a.centre, p.d))
        out.solid_volume_treated += std::max(0.0, kPi * rho * rho * dist - half_cylinder_in_ball(rho, a.radius) -
                                                    half_cylinder_in_ball(rho, b.radius));
    }
  }
  return out;
}

std::vector<Bridge> bridge_images_meeting_box(const std::vector<Bridge>& bridges, const Box& box) {
  const Vec3 size = box.size();
  const int kz = box.z_periodic ? 1 : 0;
  std::vector<Bridge> out;
  for (const auto& b : bridges) {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -kz; k <= kz; ++k) {
          const Vec3 shift(i * size.x(), j * size.y(), k * size.z());
          const Vec3 lo = b.a.cwiseMin(b.b) + shift - Vec3::Constant(b.radius);
          const Vec3 hi = b.a.cwiseMax(b.b) + shift + Vec3::Constant(b.radius);
          if ((lo.array() > box.hi.array()).any() || (hi.array() < box.lo.array()).any()) continue;
          out.push_back({b.a + shift, b.b + shift, b.radius, {i, j, k}});
        }
      }
    }
  }
  return out;
}

}  // namespace porepack::meshing
