#pragma once
// case.json as types: what porepack wrote into a case (CaseInfo, one box) or a set of sample boxes (SampleSetInfo),
// and what `porepack permeability` reads back. One writer (to_json) and one reader (*_from_json) each; the reader
// takes what porepack writes today, with the defaults of keys that earlier cases did not have.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "foam_cases/case_writer.hpp"

namespace porepack::foam_cases {

/// A lattice case's lattice.
struct LatticeFacts {
  std::string kind;              ///< "sc", "bcc", "fcc"
  double solid_fraction = 0;     ///< c
  double radius = 0;             ///< a (m)
  double spacing = 0;            ///< the unit cell's side (m)
  std::array<int, 3> cells{1, 1, 1};
  bool operator==(const LatticeFacts&) const = default;
};

/// What the plan knows of where a box comes from, beyond its mesh.
struct CaseFacts {
  std::optional<LatticeFacts> lattice;           ///< a lattice's; none for a packing
  std::optional<std::string> packing;            ///< the packing.csv meshed
  std::optional<double> packing_bulk_porosity;   ///< of the packing's bulk window
  std::optional<double> sauter_diameter;         ///< d_32 of the box's spheres, as packed (m), for Kozeny-Carman
  std::optional<std::array<std::size_t, 2>> sample;  ///< box index (from 1) and count of a set of samples
  nlohmann::json scene;                          ///< the resolved scene (scene::to_json), echoed
  bool operator==(const CaseFacts&) const = default;
};

/// One mesh of the case (the fine one, or coarse/'s).
struct MeshInfo {
  std::array<long, 3> background_cells{};
  std::array<double, 3> background_cell{};  ///< (m)
  double surface_cell = 0;                  ///< (m)
  double cells_per_diameter = 0;
  int refinement = 1;
  double facet_size = 1;
  int snap_iterations = 3;
  std::array<double, 3> location_in_mesh{};  ///< (m)
  double clearance = 0;                       ///< locationInMesh's distance to a sphere (m)
  std::optional<long long> estimated_cells;
  double smallest_diameter = 0;               ///< (m)
  long small_spheres = 0;                     ///< spheres under kFewCellsAcross surface cells across
  double small_spheres_volume_share = 0;
  std::optional<long> triangles;              ///< of the STL (the fine mesh's)
  bool operator==(const MeshInfo&) const = default;
};

/// One box's case.json.
struct CaseInfo {
  CaseFacts facts;
  std::array<double, 3> box_lo{}, box_hi{};  ///< (m)
  double box_volume = 0;                     ///< (m^3)
  bool z_periodic = true;                    ///< the top and bottom: periodic, or mirror planes ([mesh] z_faces)
  /// Distances (m) from the faces to the nearest sphere tangent or contact (x, y, z, the z tiling's gap), none where
  /// infinite; and the smallest in surface cells. Absent for a lattice.
  std::optional<std::array<std::optional<double>, 4>> face_clearance;
  std::optional<double> face_clearance_cells;
  double diameter = 0;                       ///< D (m)
  double viscosity = 0, density = 0;         ///< mu (Pa s), rho (kg/m^3)
  std::string regime;                        ///< "creeping" or "inertial"
  double reynolds = 0, superficial_velocity = 0;
  std::optional<double> tolerance;
  int max_iterations = 0;
  struct Run {
    std::string folder, direction;
    double ubar = 0;                         ///< meanVelocityForce's mean interstitial velocity (m/s)
    bool operator==(const Run&) const = default;
  };
  std::vector<Run> runs;
  MeshInfo mesh;
  std::optional<MeshInfo> coarse;            ///< coarse/ of an extrapolation
  int extrapolation_order = 2;
  std::array<std::size_t, 3> spheres{};      ///< in the tile, in the surface (images), bridges
  std::string contacts;                      ///< the contact treatment
  double contact_change = 0;
  std::size_t contact_pairs = 0;
  double solid_volume_packed = 0, solid_volume_treated = 0;  ///< (m^3)
  double porosity_packed = 0, porosity_treated = 0;          ///< of the box
  double nu() const { return viscosity / density; }
  bool operator==(const CaseInfo&) const = default;
};

/// The case.json of a set of sample boxes.
struct SampleSetInfo {
  CaseFacts facts;
  std::vector<std::string> samples;  ///< the box folders, in order
  std::size_t directions = 1;
  double tolerance = 0;
  bool operator==(const SampleSetInfo&) const = default;
};

nlohmann::json to_json(const CaseInfo& info);
nlohmann::json to_json(const SampleSetInfo& info);
/// Readers of to_json's output; a missing or mistyped key is an nlohmann::json exception.
CaseInfo case_info_from_json(const nlohmann::json& j);
SampleSetInfo sample_set_info_from_json(const nlohmann::json& j);

/// case.json's `box` and `contacts`, as results.json echoes them.
nlohmann::json box_json(const CaseInfo& info);
nlohmann::json contacts_json(const CaseInfo& info);

/// The case.json of one box: `facts` with what the plan, the flow and the surface say of it.
CaseInfo case_info(const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface, const FlowSpec& flow, const CaseFacts& facts,
                   const meshing::MeshPlan* coarse);

}  // namespace porepack::foam_cases
