#pragma once
// The stages `porepack run` takes a scene through, what each depends on, and which of them a run must
// redo: the Snakemake habit, a stage is redone only when something it depends on changed, and says why.
//
// A stage depends on named inputs: the keys of the resolved scene that it reads ("packing.seed"), the
// fingerprints of the stages before it ("stage pack"), the MPI ranks where it meshes or solves ("np") and
// porepack's version. A finished stage is recorded in the run folder's run.json with those inputs; a
// stage is complete when its record matches and its output is all there.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace porepack::pipeline {

/// A stage's inputs: name -> value as text, ordered by name.
using Inputs = std::map<std::string, std::string>;

/// What a stage does.
enum class StageKind {
  pack,          ///< `porepack pack` -> packing/ (the packing and its measurements)
  surfaces,      ///< `porepack mesh` -> surfaces/ (a scene with [mesh] and no [flow])
  case_files,    ///< `porepack case` -> case/ (the OpenFOAM case as written, no mesh)
  mesh,          ///< the case's `./Allrun -mesh` (snappyHexMesh), one stage per sample box
  solve,         ///< the case's `./Allrun -solve` (simpleFoam), one stage per sample box
  permeability,  ///< `porepack permeability` -> case/results.json
};

/// "pack", "surfaces", "case", "mesh", "solve", "permeability".
std::string to_string(StageKind kind);

/// One stage of a run.
struct Stage {
  StageKind kind = StageKind::pack;
  std::string name;                 ///< unique in the run: "pack", "mesh", "mesh sample_2"
  std::filesystem::path folder;     ///< where it works, relative to the run folder: "packing", "case", "case/sample_2"
  Inputs inputs;                    ///< what it depends on
  std::vector<std::string> after;   ///< the stages whose output it reads; when one runs, this one runs too
  /// 16 hex digits (FNV-1a, 64 bits) over the inputs: equal inputs give equal fingerprints, on any machine.
  std::string fingerprint() const;
};

/// The run folder's stage folders.
inline constexpr const char* kPackingFolder = "packing";
inline constexpr const char* kSurfacesFolder = "surfaces";
inline constexpr const char* kCaseFolder = "case";
/// The run folder's record of finished stages.
inline constexpr const char* kRunRecordFile = "run.json";

/// The keys of the resolved scene (scene::to_toml), "section.key" -> value, with the values that [flow]
/// accuracy sets written out ("mesh.cells_per_diameter", "flow.tolerance", "flow.max_iterations",
/// "flow.extrapolate"), and "flow.direction" also where it is the default x.
Inputs scene_keys(const scene::Scene& sc);

/// The [flow] keys that change the mesh (the boxes, the coarse mesh); every other [flow] key changes only
/// the flow solved on it.
bool flow_key_changes_mesh(const std::string& key);

/// The stages a scene asks for, in order: pack always; surfaces for [mesh] without [flow]; with [flow]
/// (`flow_asked`), case, then mesh and solve for each sample box, then permeability. `np` is the MPI ranks
/// of meshing and solving; `version` porepack's.
std::vector<Stage> stages_for(const scene::Scene& sc, bool flow_asked, int np, const std::string& version);

/// A finished stage as run.json records it.
struct StageRecord {
  std::string name;
  std::string fingerprint;
  Inputs inputs;
  double seconds = 0;    ///< how long it took (s)
  std::string finished;  ///< when it finished (UTC, ISO 8601)
};

/// run.json: the finished stages of a run folder.
struct RunRecord {
  std::vector<StageRecord> stages;
  const StageRecord* find(const std::string& name) const;
  /// Adds or replaces the record of `r.name`.
  void set(StageRecord r);
  /// Removes the record of `name`, if any.
  void erase(const std::string& name);
  /// Removes the records of stages not in `stages` (a scene that no longer asks for them).
  void keep_only(const std::vector<Stage>& stages);
};

/// Reads a run.json; a missing file is an empty record. One that is not what porepack writes is an
/// InputError naming the file.
RunRecord read_run_record(const std::filesystem::path& file);
/// Writes run.json through a temporary file beside it, so that it is always whole.
void write_run_record(const std::filesystem::path& file, const RunRecord& record);

/// Whether a stage's output is all in the run folder `root` (stage_complete_on_disk for the real files).
using OutputCheck = std::function<bool(const Stage&)>;
/// The files a finished stage leaves: every file its folder's porepack marker lists (pack, surfaces, case), the
/// mesh and checkMesh's log (mesh), simpleFoam's log (solve), results.json (permeability).
bool stage_complete_on_disk(const std::filesystem::path& root, const Stage& stage);

/// What a run does with a stage.
struct StagePlan {
  Stage stage;
  bool run = false;                  ///< false: its output is reused
  std::vector<std::string> reasons;  ///< why it runs ("flow.tolerance: 0.001 -> 0.0001"), or why it is reused
};

/// Which stages to run: a stage runs when it has no record (never run, or interrupted), its inputs differ
/// from the record's (the reasons name each input), its output is not all there, a stage it comes `after`
/// runs, or `force`. The others are reused.
std::vector<StagePlan> plan_run(const std::vector<Stage>& stages, const RunRecord& record, const OutputCheck& complete, bool force);

/// Every stage folder of `root` that the plan's pack, surfaces and case stages will replace, checked before any
/// work: one that porepack did not write, or that holds one of `inputs`, is an InputError naming the stage and why.
void check_replaceable(const std::filesystem::path& root, const std::vector<StagePlan>& plan, const std::vector<std::filesystem::path>& inputs);

}  // namespace porepack::pipeline
