#pragma once
// Closed triangle surfaces of spheres and of contact bridges, for snappyHexMesh's triSurfaceMesh.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace porepack::meshing {

using Vec3 = Eigen::Vector3d;

/// Triangles over shared points, each triangle counter-clockwise seen from outside (outward normal).
/// `region[t]` labels triangle t with the sphere or bridge it belongs to (for the VTK output).
struct TriangleSurface {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::int32_t> region;

  /// Appends `other`, its regions relabelled to `label`.
  void append(const TriangleSurface& other, std::int32_t label);
  /// Volume enclosed (m^3), by the divergence theorem; exact for the polyhedron.
  double enclosed_volume() const;
};

/// A geodesic sphere: an icosahedron whose faces are split into frequency^2 triangles, the points put
/// on a sphere about `centre`. The points' radius is chosen so that the polyhedron encloses exactly
/// the volume of the sphere of `radius` (m): a faceted sphere inscribed in the true one would lose
/// volume as O(facet^2) and open a gap at every exact contact; this one does neither on average.
TriangleSurface geodesic_sphere(const Vec3& centre, double radius, int frequency);

/// The frequency that makes the geodesic edges about `facet_size` (m) long (at least 2).
int geodesic_frequency(double radius, double facet_size);

/// A closed cylinder of `radius` (m) from `a` to `b`, triangles about `facet_size` (m): the bridge
/// of the "bridge" contact treatment, its ends buried in the two spheres it joins.
TriangleSurface capped_cylinder(const Vec3& a, const Vec3& b, double radius, double facet_size);

/// What `check_surface` finds; surfaceCheck's criteria that matter to snappyHexMesh.
struct SurfaceReport {
  std::size_t open_edges = 0;        ///< edges used by one triangle only
  std::size_t non_manifold_edges = 0;  ///< edges used by more than two triangles
  std::size_t misoriented_edges = 0;   ///< edges two triangles traverse in the same direction
  std::size_t degenerate = 0;        ///< triangles with an area below 1e-12 of the mean
  bool closed() const { return open_edges == 0 && non_manifold_edges == 0; }
  bool oriented() const { return misoriented_edges == 0; }
};
SurfaceReport check_surface(const TriangleSurface& surface);

}  // namespace porepack::meshing
