#pragma once
// The case stages as a library: a packing's sample box as surfaces (`porepack mesh`), as an OpenFOAM case
// (`porepack case`), and the permeability of the solved case (`porepack permeability`).
#include <filesystem>
#include <string>
#include <vector>

#include "common/log.hpp"
#include "foam_cases/case_plan.hpp"
#include "io/packing_csv.hpp"

namespace porepack::pipeline {

/// `porepack mesh` and `porepack case`: a packing, the scene to mesh and solve it with, and the output.
struct MeshOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv, or to mesh with (default: scene.toml beside it)
  std::filesystem::path output;
  std::vector<std::string> overrides;
  bool force = false;
  bool reuse = false;    ///< an existing output made from the same scene is kept as it is
  bool cluster = false;  ///< write surfaces or a case whose meshing needs more memory than this machine has
};

/// A case planned from MeshOptions: the packing, the plan, the resolved scene its files echo.
struct PlannedCase {
  io::LoadedPacking loaded;
  foam_cases::CasePlan plan;
  std::string scene_toml;
};

/// Loads the packing (its scene may differ in [mesh], [flow], [analysis] only: io::load_packing_to_mesh) and plans
/// its case; the plan's warnings go to `log`.
PlannedCase plan_case_of(const MeshOptions& options, const common::Log& log);

/// `porepack mesh`: says what it does, plans the case and writes its surfaces (write_surfaces).
void mesh(const MeshOptions& options, const common::Log& log);
/// `porepack case`: says what it does, plans the case and writes it (write_case).
void make_case(const MeshOptions& options, const common::Log& log);

/// The sample box's sphere surfaces (STL, VTP) into options.output, or none with --reuse where they are there.
void write_surfaces(const MeshOptions& options, const PlannedCase& planned, const common::Log& log);
/// The OpenFOAM case (one box, or a set of [flow] samples) into options.output.
void write_case(const MeshOptions& options, const PlannedCase& planned, const common::Log& log);

/// `porepack permeability CASE`.
struct PermeabilityOptions {
  std::filesystem::path case_dir;
  bool force = false;  ///< replace an existing results.json
};
/// k from the solved case, written to CASE/results.json (and each box's for a set of samples); every results.json to
/// be written is refused before anything is read unless `force`.
void write_permeability(const PermeabilityOptions& options, const common::Log& log);

}  // namespace porepack::pipeline
