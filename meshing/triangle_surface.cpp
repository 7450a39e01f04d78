#include "meshing/triangle_surface.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/Geometry>

namespace porepack::meshing {
namespace {

struct UnitGeodesic {
  std::vector<Vec3> points;  // on the unit sphere
  std::vector<std::array<std::uint32_t, 3>> triangles;
  double volume_scale = 1;  // (4/3 pi / enclosed volume)^(1/3): the radius factor that keeps the volume
};

UnitGeodesic build_unit_geodesic(int m) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  const std::array<Vec3, 12> ico = {Vec3(-1, g, 0), Vec3(1, g, 0),  Vec3(-1, -g, 0), Vec3(1, -g, 0),
                                    Vec3(0, -1, g), Vec3(0, 1, g),  Vec3(0, -1, -g), Vec3(0, 1, -g),
                                    Vec3(g, 0, -1), Vec3(g, 0, 1),  Vec3(-g, 0, -1), Vec3(-g, 0, 1)};
  std::array<std::array<int, 3>, 20> faces = {{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}}};
  for (auto& f : faces) {  // make every face outward, whatever order the table has
    const Vec3 n = (ico[f[1]] - ico[f[0]]).cross(ico[f[2]] - ico[f[0]]);
    if (n.dot(ico[f[0]] + ico[f[1]] + ico[f[2]]) < 0) std::swap(f[1], f[2]);
  }
  UnitGeodesic u;
  // A point of face (A, B, C) at integer weights (m - i - j, i, j) is keyed by its nonzero
  // (vertex, weight) pairs, sorted: the same point on a shared edge or corner gets the same key.
  std::map<std::array<int, 6>, std::uint32_t> index;
  auto point = [&](const std::array<int, 3>& f, int i, int j) {
    std::array<std::pair<int, int>, 3> w = {{{f[0], m - i - j}, {f[1], i}, {f[2], j}}};
    std::sort(w.begin(), w.end());
    std::array<int, 6> key{-1, 0, -1, 0, -1, 0};
    int k = 0;
    for (const auto& [v, wt] : w)
      if (wt > 0) key[2 * k] = v, key[2 * k + 1] = wt, ++k;
    auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(u.points.size()));
    if (inserted) {
      Vec3 p = Vec3::Zero();
      for (const auto& [v, wt] : w) p += wt * ico[v];
      u.points.push_back(p.normalized());
    }
    return it->second;
  };
  for (const auto& f : faces) {
    for (int i = 0; i < m; ++i) {
      for (int j = 0; i + j < m; ++j) {
        u.triangles.push_back({point(f, i, j), point(f, i + 1, j), point(f, i, j + 1)});
        if (i + j < m - 1) u.triangles.push_back({point(f, i + 1, j), point(f, i + 1, j + 1), point(f, i, j + 1)});
      }
    }
  }
  double v = 0;
  for (const auto& t : u.triangles) v += u.points[t[0]].dot(u.points[t[1]].cross(u.points[t[2]])) / 6;
  u.volume_scale = std::cbrt(4.0 / 3.0 * std::numbers::pi / v);
  return u;
}

const UnitGeodesic& unit_geodesic(int m) {
  static std::mutex mutex;
  static std::unordered_map<int, UnitGeodesic> cache;
  std::lock_guard lock(mutex);
  auto it = cache.find(m);
  if (it == cache.end()) it = cache.emplace(m, build_unit_geodesic(m)).first;
  return it->second;
}

}  // namespace

void TriangleSurface::append(const TriangleSurface& other, std::int32_t label) {
  const auto offset = static_cast<std::uint32_t>(points.size());
  points.insert(points.end(), other.points.begin(), other.points.end());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  region.insert(region.end(), other.triangles.size(), label);
}

double TriangleSurface::enclosed_volume() const {
  double v = 0;
  for (const auto& t : triangles) v += points[t[0]].dot(points[t[1]].cross(points[t[2]]));
  return v / 6;
}

int geodesic_frequency(double radius, double facet_size) {
  if (!(radius > 0) || !(facet_size > 0)) throw std::invalid_argument("geodesic_frequency: radius and facet size must be > 0");
  // The icosahedron inscribed in the unit sphere has edges 1.0515 long; frequency m divides them.
  const double m = std::ceil(1.0515 * radius / facet_size);
  return static_cast<int>(std::clamp(m, 2.0, 512.0));
}

TriangleSurface geodesic_sphere(const Vec3& centre, double radius, int frequency) {
  if (frequency < 1 || frequency > 512) throw std::invalid_argument("geodesic_sphere: frequency must be in [1, 512]");
  const auto& u = unit_geodesic(frequency);
  TriangleSurface s;
  s.points.reserve(u.points.size());
  const double rho = radius * u.volume_scale;
  for (const auto& p : u.points) s.points.push_back(centre + rho * p);
  s.triangles = u.triangles;
  s.region.assign(s.triangles.size(), 0);
  return s;
}

TriangleSurface capped_cylinder(const Vec3& a, const Vec3& b, double radius, double facet_size) {
  const Vec3 axis = b - a;
  const double length = axis.norm();
  if (!(length > 0) || !(radius > 0)) throw std::invalid_argument("capped_cylinder: length and radius must be > 0");
  const Vec3 e = axis / length;
  const Vec3 u = e.unitOrthogonal(), v = e.cross(u);
  const int around = std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * radius / facet_size)));
  const int along = std::max(1, static_cast<int>(std::ceil(length / facet_size)));
  TriangleSurface s;
  for (int k = 0; k <= along; ++k) {
    const Vec3 c = a + axis * (static_cast<double>(k) / along);
    for (int i = 0; i < around; ++i) {
      const double t = 2 * std::numbers::pi * i / around;
      s.points.push_back(c + radius * (std::cos(t) * u + std::sin(t) * v));
    }
  }
  const auto ring = [&](int k, int i) { return static_cast<std::uint32_t>(k * around + (i % around)); };
  for (int k = 0; k < along; ++k) {
    for (int i = 0; i < around; ++i) {  // (u, v, e) is right-handed: this order faces outward
      s.triangles.push_back({ring(k, i), ring(k, i + 1), ring(k + 1, i + 1)});
      s.triangles.push_back({ring(k, i), ring(k + 1, i + 1), ring(k + 1, i)});
    }
  }
  const auto bottom = static_cast<std::uint32_t>(s.points.size());
  s.points.push_back(a);
  const auto top = static_cast<std::uint32_t>(s.points.size());
  s.points.push_back(b);
  for (int i = 0; i < around; ++i) {
    s.triangles.push_back({bottom, ring(0, i + 1), ring(0, i)});
    s.triangles.push_back({top, ring(along, i), ring(along, i + 1)});
  }
  s.region.assign(s.triangles.size(), 0);
  return s;
}

SurfaceReport check_surface(const TriangleSurface& s) {
  SurfaceReport r;
  // Each undirected edge: how many triangles use it in each direction.
  std::unordered_map<std::uint64_t, std::pair<int, int>> edges;
  edges.reserve(s.triangles.size() * 2);
  double mean_area = 0;
  std::vector<double> area(s.triangles.size());
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& tri = s.triangles[t];
    area[t] = 0.5 * (s.points[tri[1]] - s.points[tri[0]]).cross(s.points[tri[2]] - s.points[tri[0]]).norm();
    mean_area += area[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t p = tri[k], q = tri[(k + 1) % 3];
      auto& e = edges[p < q ? (p << 32 | q) : (q << 32 | p)];
      (p < q ? e.first : e.second) += 1;
    }
  }
  mean_area /= static_cast<double>(std::max<std::size_t>(1, s.triangles.size()));
  for (double a : area)
    if (a <= 1e-12 * mean_area) ++r.degenerate;
  for (const auto& [key, e] : edges) {
    const int uses = e.first + e.second;
    if (uses == 1) ++r.open_edges;
    else if (uses > 2) ++r.non_manifold_edges;
    else if (e.first != 1) ++r.misoriented_edges;
  }
  return r;
}

}  // namespace porepack::meshing
