#include "packer/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "common/parallel.hpp"
#include "packer/cell_grid.hpp"

namespace porepack::packer {

std::string_view to_string(SupportKind kind) {
  switch (kind) {
    case SupportKind::none: return "none";
    case SupportKind::floor: return "floor";
    case SupportKind::three_point: return "three_point";
    case SupportKind::bridge: return "bridge";
    case SupportKind::saddle: return "saddle";
    case SupportKind::equilibrium: return "equilibrium";
  }
  return "unknown";
}

bool xy_in_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  auto cross = [](const Vec3& o, const Vec3& u, const Vec3& v) {
    return (u.x() - o.x()) * (v.y() - o.y()) - (u.y() - o.y()) * (v.x() - o.x());
  };
  const double area = cross(a, b, c);
  const double longest = std::max({(b - a).head<2>().squaredNorm(), (c - b).head<2>().squaredNorm(), (a - c).head<2>().squaredNorm()});
  if (!(std::abs(area) > 1e-12 * longest)) return false;
  // Same side of each edge as the opposite vertex, boundaries included (with a rounding allowance).
  const double tol = -1e-12 * std::abs(area);
  const double s = area > 0 ? 1.0 : -1.0;
  return s * cross(a, b, p) >= tol && s * cross(b, c, p) >= tol && s * cross(c, a, p) >= tol;
}

namespace {

// Triples of contacts whose xy triangle holds p, by how many of the three are supports (below p).
struct Triples {
  bool all_lower = false;  // three supports: the three-point rule
  bool mixed = false;      // one or two supports and two or one lateral contacts: a bridge
};

Triples triangles_holding(const Vec3& p, std::span<const Contact> contacts) {
  Triples t;
  const std::size_t n = contacts.size();
  auto below = [&](std::size_t j) { return contacts[j].centre.z() < p.z() ? 1 : 0; };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        const int lower = below(i) + below(j) + below(k);
        if (lower == 0 || (lower == 3 && t.all_lower) || (lower < 3 && t.mixed)) continue;  // nothing new to learn
        if (!xy_in_triangle(p, contacts[i].centre, contacts[j].centre, contacts[k].centre)) continue;
        (lower == 3 ? t.all_lower : t.mixed) = true;
        if (t.all_lower && t.mixed) return t;
      }
  return t;
}

std::size_t supports(const Vec3& p, std::span<const Contact> contacts) {
  return static_cast<std::size_t>(std::count_if(contacts.begin(), contacts.end(), [&](const Contact& c) { return c.centre.z() < p.z(); }));
}

}  // namespace

SupportKind stable_kind(const Vec3& p, double r, std::span<const Contact> contacts, bool on_floor, const StabilityRules& rules) {
  if (on_floor) return SupportKind::floor;
  const Triples t = triangles_holding(p, contacts);
  if (t.all_lower) return SupportKind::three_point;
  if (t.mixed && rules.bridging) return SupportKind::bridge;
  if (r < rules.small_radius && supports(p, contacts) >= 2) return SupportKind::saddle;
  return SupportKind::none;
}

bool satisfies(SupportKind kind, const Vec3& p, double r, std::span<const Contact> contacts, bool on_floor,
               const StabilityRules& rules) {
  switch (kind) {
    case SupportKind::none: return false;
    case SupportKind::floor: return on_floor;
    case SupportKind::three_point: return triangles_holding(p, contacts).all_lower;
    case SupportKind::bridge: return rules.bridging && triangles_holding(p, contacts).mixed;
    case SupportKind::saddle: return r < rules.small_radius && supports(p, contacts) >= 2;
    case SupportKind::equilibrium: return frictionless_equilibrium(p, contacts);
  }
  return false;
}

std::vector<std::size_t> unstable_spheres(const Packing& packing, std::span<const SupportKind> kinds,
                                          const StabilityRules& rules, double tolerance, int threads) {
  // Over the spheres in height order, for locality (10^6 spheres at sigma = 0.5 took longer to check
  // than to pack in packing order).
  const auto order = height_order(packing.spheres);
  const Packing sorted = reordered(packing, order);
  const auto grid = CellGrid::for_packing(sorted);
  const auto& sp = sorted.spheres;
  double r_max = 0;
  for (const auto& s : sp) r_max = std::max(r_max, s.radius);
  std::vector<std::vector<std::size_t>> bad(static_cast<std::size_t>(std::max(threads, 1)));
  common::for_each_chunk(sp.size(), threads, [&](std::size_t begin, std::size_t end, int t) {
    std::vector<Contact> cs;
    for (std::size_t i = begin; i < end; ++i) {
      cs.clear();
      grid.for_each_candidate(sp[i].centre, (sp[i].radius + r_max) * (1 + tolerance), [&](std::uint32_t j, const Vec3& shift) {
        if (j == i && shift.isZero(0.0)) return;
        const Vec3 c = sp[j].centre + shift;
        const double sum = sp[i].radius + sp[j].radius;
        if ((c - sp[i].centre).norm() <= sum * (1 + tolerance)) cs.push_back({c, sp[j].radius});
      });
      const bool on_floor = sp[i].centre.z() - sp[i].radius <= tolerance * sp[i].radius;
      if (!satisfies(kinds[order[i]], sp[i].centre, sp[i].radius, cs, on_floor, rules)) bad[static_cast<std::size_t>(t)].push_back(order[i]);
    }
  });
  std::vector<std::size_t> all;
  for (const auto& b : bad) all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end());
  return all;
}

bool frictionless_equilibrium(const Vec3& p, std::span<const Contact> contacts) {
  // Is e_z = sum mu_j n_j with mu_j >= 0? Check the subsets of at most three normals (Caratheodory).
  const std::size_t n = contacts.size();
  std::vector<Vec3> normals(n);
  for (std::size_t j = 0; j < n; ++j) normals[j] = (p - contacts[j].centre).normalized();
  const Vec3 ez(0, 0, 1);
  auto solves = [&](std::initializer_list<std::size_t> idx) {
    Eigen::Matrix<double, 3, Eigen::Dynamic> a(3, idx.size());
    std::size_t c = 0;
    for (std::size_t j : idx) a.col(c++) = normals[j];
    const Eigen::VectorXd mu = a.colPivHouseholderQr().solve(ez);
    return (mu.array() >= -1e-12).all() && (a * mu - ez).norm() < 1e-9;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (solves({i})) return true;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (solves({i, j})) return true;
      for (std::size_t k = j + 1; k < n; ++k)
        if (solves({i, j, k})) return true;
    }
  }
  return false;
}

}  // namespace porepack::packer
