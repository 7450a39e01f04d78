#pragma once
// What a case will be, decided from the scene and the packing before anything is written: the sample
// boxes (one, or [flow] samples stacked in the bulk window), each box's mesh and the coarse mesh of an
// extrapolation, the flow, and the facts case.json records. `porepack case`, `mesh` and `run` share it.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "foam_cases/case_info.hpp"
#include "foam_cases/case_writer.hpp"
#include "meshing/mesh_plan.hpp"
#include "packer/initial_placement.hpp"
#include "scene/scene.hpp"

namespace porepack::foam_cases {

/// One sample box: its mesh, the coarse one of an extrapolation, and its facts for case.json.
struct BoxPlan {
  meshing::MeshPlan plan;
  std::optional<meshing::MeshPlan> coarse;  ///< [flow] extrapolate: the same box, cells twice as large
  CaseFacts facts;                          ///< what case.json says of the box beyond the mesh: the scene, the packing, the sample
  const meshing::MeshPlan* coarse_or_null() const { return coarse ? &*coarse : nullptr; }
};

/// A whole case.
struct CasePlan {
  scene::Scene scene;          ///< the scene as the case records it: with [mesh] and [flow] (has_flow)
  std::vector<BoxPlan> boxes;  ///< one, or [flow] samples disjoint boxes from the bottom up
  double bulk_porosity = -1;   ///< of the packing's bulk window; -1 for a lattice
  CaseFacts facts;             ///< what every box's case.json, and a sample set's, says of the lattice or packing, and the scene
  FlowSpec flow;
  /// Warnings about the plan that do not stop it (a box_z outside the bulk window, a coarse mesh below 16
  /// cells per D), in the order found.
  std::vector<std::string> warnings;
};

/// The mesh settings of the scene's [mesh] section (and [analysis] contact_tolerance).
meshing::MeshSpec mesh_spec(const scene::Scene& scene);

/// The flow of the scene's [flow] section, made absolute (a tensor: three runs; inertia: a tolerance ten times
/// finer, the nonlinear term converging slower).
FlowSpec flow_spec(const scene::Scene& scene);

/// Plans the case of `packing` (read from `csv`, named in case.json) as `scene` says: a lattice's box is its
/// period; a packing's box is as tall as the lateral period (or the bulk window, if thinner), centred in the bulk
/// window, or [mesh] box_z; [flow] samples > 1 stacks that many cubes in the bulk window. Laterally each box is
/// placed where its faces are clearest (meshing::clearest_box) or at [mesh] box_xy. What the scene asks for and
/// the packing cannot give is an InputError naming the key and what would fit.
CasePlan plan_case(const scene::Scene& scene, const packer::Packing& packing, const std::filesystem::path& csv);

}  // namespace porepack::foam_cases
