#pragma once
// Everything the OpenFOAM case needs to know about the geometry: the box, the background cells,
// the spheres and bridges that go into the surface, and a point in the pore space.
#include <array>
#include <optional>
#include <vector>

#include "meshing/contact_treatment.hpp"
#include "meshing/sample_box.hpp"
#include "meshing/triangle_surface.hpp"

namespace porepack::meshing {

/// The scene's [mesh] section, made absolute.
struct MeshSpec {
  double cells_per_diameter = 24;  ///< surface cells per mean diameter D of the tile's spheres
  int refinement = 1;              ///< snappy surface refinement level; background cells are 2^level larger
  ContactTreatment contacts = ContactTreatment::exact;
  double contact_change = 0.01;    ///< see treat_contacts
  double contact_tolerance = 1e-6; ///< relative gap that counts as contact
  double facet_size = 1.0;         ///< triangle edge length in surface cells
  int snap_iterations = 10;        ///< snappyHexMesh's snapping iterations (nFeatureSnapIter)
};

/// Spheres of the tile that the mesh barely resolves. snappyHexMesh meshes a sphere under
/// kFewCellsAcross surface cells across as a lump, or loses it (docs/meshing.md, "Small spheres": a
/// simple cubic array at c = 0.125 gave k +70% at 4 cells per diameter and lost its sphere at 3).
inline constexpr double kFewCellsAcross = 4;
struct SmallSpheres {
  double smallest_diameter = 0;  ///< (m) of the tile's spheres, after the contact treatment
  std::size_t few_cells = 0;     ///< spheres under kFewCellsAcross surface cells across
  double solid_share = 0;        ///< the few_cells spheres' share of the tile's sphere volume
};

/// The geometry of one case.
struct MeshPlan {
  Box box;
  std::array<int, 3> cells{1, 1, 1};  ///< background (blockMesh) cells along x, y, z
  Vec3 background_cell = Vec3::Zero(); ///< their size (m)
  double surface_cell = 0;            ///< cell size at the spheres after refinement (m)
  double diameter = 0;                ///< D: number mean diameter of the spheres centred in the box (m), as packed
  double sauter_diameter = 0;         ///< d_32 = 2 sum r^3 / sum r^2 of the spheres centred in the box (m), as packed
  MeshSpec spec;
  TreatedTile tile;                   ///< the tile's spheres and bridges after the contact treatment
  std::vector<PlacedSphere> spheres;  ///< every image of those that meets the box
  std::vector<Bridge> bridges;        ///< every image of the bridges that meets the box
  Vec3 location = Vec3::Zero();       ///< locationInMesh: a point in the pore space
  double clearance = 0;               ///< its distance to the nearest sphere surface (m)
  std::optional<FaceClearance> face_clearance;  ///< how clear the box's faces are (packings; a lattice's box is its period)
  SmallSpheres small;                 ///< the tile's spheres that the mesh barely resolves
  std::optional<double> estimated_cells;  ///< estimate_cells of this plan
  double porosity_packed() const { return 1 - tile.solid_volume_packed / box.volume(); }
  double porosity_treated() const { return 1 - tile.solid_volume_treated / box.volume(); }
};

/// Plans the case for `spheres` (a packing; centres in x and y anywhere, they are wrapped) in `box`.
/// A box that holds no sphere, or a sphere too large for it, is a common::SettingError naming [mesh] box_z; a spec out
/// of range (which the scene parser refuses first) is std::invalid_argument.
MeshPlan plan_mesh(const std::vector<packer::Sphere>& spheres, const Box& box, const MeshSpec& spec);

/// About how many cells snappyHexMesh makes of the plan: every background cell whose centre is in the
/// pore space, and the fluid eighths of every one within kRefinedBand background cells of a sphere
/// surface, images outside the box included (refinement level 1 and its buffer). kRefinedBand was
/// fitted to 16 meshes snappyHexMesh made (simple cubic arrays and two random packings, 8 to 64 cells
/// per diameter); of every mesh measured, the estimate met the random packings' within -1.1% to +5.4%
/// and the lattices' within -4.0% to +8.3% from 16 cells per diameter on, and lay far above below
/// (docs/cell-estimate.md). Evaluated on about `max_samples` (>= 1) background cells, a regular
/// subset, if there are more. Bridges are left out. At refinement level 0 (the background cells are
/// the surface cells) it counts the cells whose centre is in the pore space. Levels 0 and 1 only, the
/// ones measured.
inline constexpr double kRefinedBand = 1.75;
std::optional<double> estimate_cells(const MeshPlan& plan, double max_samples = 2e5);

/// The closed surface of the plan's spheres and bridges; triangles about spec.facet_size surface cells.
/// Regions: sphere k of plan.spheres is region k; bridge k is region spheres.size() + k.
TriangleSurface build_surface(const MeshPlan& plan);

/// A point in the pore space, as far from every sphere as the background cells allow, placed at
/// irrational fractions of a background cell so that it never lies on a face of the refined mesh.
/// Returns the point and its clearance (m); clearance <= 0 means no point of the pore space was found.
std::pair<Vec3, double> pore_point(const std::vector<PlacedSphere>& spheres, const std::vector<Bridge>& bridges, const Box& box,
                                   const std::array<int, 3>& cells);

}  // namespace porepack::meshing
