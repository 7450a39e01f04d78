#pragma once
// The subcommands of `porepack`. Each returns the process exit code; errors are thrown as
// common::Error subclasses and turned into exit codes by main.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/measurements.hpp"
#include "foam_cases/case_plan.hpp"
#include "io/packing_csv.hpp"
#include "io/stats_json.hpp"
#include "scene/scene.hpp"

namespace porepack::app {

struct PackOptions {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::vector<std::string> overrides;
  bool force = false;
  bool reuse = false;  ///< an existing output packed from the same scene is kept
};

struct AnalyzeOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv (default: scene.toml beside it)
  std::filesystem::path output;  ///< empty: print stats.json to stdout
  std::vector<std::string> overrides;
  bool force = false;
};

struct SlicesOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv
  std::filesystem::path output;  ///< default: INPUT-slices
  double every = 2.0;            ///< spacing of the slices in largest diameters
  int width = 800;               ///< pixels across X
  bool force = false;
};

using io::LoadedPacking;
using io::load_packing;

/// `porepack pack SCENE -o DIR`: place the spheres of a scene and measure them.
int run_pack(const PackOptions& options);
/// `porepack analyze DIR|packing.csv`: measure an existing packing again.
int run_analyze(const AnalyzeOptions& options);
/// `porepack slices DIR|packing.csv`: horizontal slices as PNG pictures (the paper's Fig. 14).
int run_slices(const SlicesOptions& options);

/// Prints each line (stderr after flushing stdout, so that both keep their order in one log).
void print_lines(const std::vector<std::string>& lines, std::FILE* to);

}  // namespace porepack::app

namespace porepack::app {

struct MeshOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv
  std::filesystem::path output;
  std::vector<std::string> overrides;
  bool force = false;
  bool reuse = false;            ///< an existing output made from the same scene is kept as it is
  bool cluster = false;          ///< write surfaces or a case whose meshing needs more memory than this machine has
};

/// `porepack mesh DIR -o SURF`: the sample box's sphere surfaces (STL, VTP) and their geometry.
int run_mesh(const MeshOptions& options);
/// `porepack case DIR -o CASE`: a complete OpenFOAM case for the permeability.
int run_case(const MeshOptions& options);

/// A case planned from `porepack mesh` or `case`'s options: the packing, the plan, the resolved scene its files echo.
struct PlannedCase {
  io::LoadedPacking loaded;
  foam_cases::CasePlan plan;
  std::string scene_toml;
};
/// Loads the packing (its scene may differ in [mesh], [flow], [analysis] only) and plans its case; prints the
/// plan's warnings.
PlannedCase plan_for(const MeshOptions& options);

/// The same on a case planned already (porepack run plans it once).
int run_mesh(const MeshOptions& options, const PlannedCase& planned);
int run_case(const MeshOptions& options, const PlannedCase& planned);

struct PermeabilityOptions {
  std::filesystem::path case_dir;
  bool force = false;  ///< replace an existing results.json
};
/// `porepack permeability CASE`: k from the solved case, written to CASE/results.json.
int run_permeability(const PermeabilityOptions& options);

/// True (and a line printed) when `reuse` is set and `dir` holds an output made from the scene `resolved_toml`
/// ([mesh] and [flow] aside with `packing_only`).
bool can_reuse(const std::filesystem::path& dir, const std::string& resolved_toml, bool reuse, bool packing_only = false);

}  // namespace porepack::app

namespace porepack::app {

struct RunOptions {
  std::filesystem::path scene;
  std::filesystem::path output;        ///< the run folder: packing/, surfaces/ or case/, and run.json
  std::vector<std::string> overrides;
  int np = 1;                          ///< MPI ranks of meshing and solving
  bool dry_run = false;                ///< print the plan, run nothing
  bool force = false;                  ///< run every stage, even one whose output is up to date
  bool cluster = false;                ///< write a case whose meshing needs more memory than this machine has
};
/// `porepack run SCENE -o DIR`: every stage the scene asks for (pack; surfaces or case, mesh, solve,
/// permeability), each only if what it depends on changed since the last run into DIR (pipeline/stages.hpp).
int run_scene(const RunOptions& options);

}  // namespace porepack::app
