#pragma once
// The pack stage as a library: a scene's spheres placed (Sec. III.A), rearranged (Sec. III.B), measured, and
// written to a pack output folder. `porepack pack` and `porepack run` print what it reports.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/calibration.hpp"
#include "analysis/measurements.hpp"
#include "common/log.hpp"
#include "packer/initial_placement.hpp"
#include "io/stats_json.hpp"
#include "packer/packing.hpp"
#include "scene/scene.hpp"

namespace porepack::pipeline {

/// `porepack pack SCENE -o DIR`.
struct PackOptions {
  std::filesystem::path scene;
  std::filesystem::path output;
  std::vector<std::string> overrides;  ///< "section.key=value"
  bool force = false;                  ///< replace an output porepack wrote
  bool reuse = false;                  ///< keep an output packed from the same scene
};

/// `porepack analyze DIR|packing.csv`.
struct AnalyzeOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv (default: scene.toml beside it)
  std::filesystem::path output;  ///< empty: stats.json to the log
  std::vector<std::string> overrides;  ///< [analysis] keys only
  bool force = false;
};

/// `porepack slices DIR|packing.csv`.
struct SlicesOptions {
  std::filesystem::path input;   ///< a pack output folder or a packing.csv
  std::filesystem::path scene;   ///< scene for a bare packing.csv
  std::filesystem::path output;  ///< default: INPUT-slices
  double every = 2.0;            ///< spacing of the slices in largest diameters
  int width = 800;               ///< pixels across X
  bool force = false;
};

/// Packs the scene into a new output folder, or keeps the one there with `reuse` if it was packed from the same
/// scene; says what it does, then the summary, in `log`.
void pack(const PackOptions& options, const common::Log& log);
/// Measures an existing packing again (stats.json and its CSVs into `output`, or stats.json to the log).
void analyze(const AnalyzeOptions& options, const common::Log& log);
/// Horizontal slices of a packing as PNG pictures (the paper's Fig. 14).
void draw_slices(const SlicesOptions& options, const common::Log& log);

/// The scene's correlated radii as a packing uses them: for even_solid without `[correlation] vertical_scale`, the
/// scale measured on a depth pilot (analysis::depth_ratio_from_pilot, returned in `pilot`), with rearrange = false
/// too, so that a placement written is the one a packing of the scene starts from. No correlation: nullopt.
/// `budget`: what the field may cost (the fuzz target's is smaller than the product's).
std::optional<packer::Correlation> correlation_for(const scene::Scene& scene, std::optional<analysis::DepthRatioPilot>* pilot,
                                                   const packer::FieldBudget& budget = {});

/// True (and a line in `log`) when `reuse` is set and `dir` holds an output made from the scene `resolved_toml`,
/// the sections in `leave_out` aside.
bool reuse_output(const std::filesystem::path& dir, const std::string& resolved_toml, bool reuse, const std::vector<std::string>& leave_out,
                  const common::Log& log);

/// A scene packed and measured.
struct PackedScene {
  scene::Scene scene;                 ///< as resolved, with the porosity index target_porosity chose
  packer::Packing packing;
  io::RunInfo info;
  analysis::Measurements measurements;
};

/// Peak memory of a packing per sphere (bytes), rounded up from docs/performance.md's 127 to 149 at 10^6.
inline constexpr double kPackBytesPerSphere = 150;

/// What packing the scene will need in memory, from the scene, before anything is drawn (the packing, or
/// target_porosity's pilots where they are larger): an InputError naming [packing] count (or [domain] height, or
/// pilot_count) above `available_bytes` (0: unknown); a warning above common::kAnnouncedMemoryBytes.
std::optional<std::string> check_packing_memory(const scene::Scene& scene, double available_bytes);

/// Places the scene's spheres, calibrating the porosity index first for [packing] target_porosity, and rearranges
/// them unless [packing] rearrange = false; then measures them with the scene's [analysis]. A scene whose packing
/// cannot fill its bulk window, or whose porosity profile would need too many slabs, is an InputError naming the
/// [analysis] key, raised before the rearrangement. Setting errors name the scene's file.
PackedScene pack_scene(scene::Scene scene, const common::Log& log = {});

/// Writes packing.csv, packing.vtp, scene.toml (the resolved scene), stats.json and its CSVs into `dir`; the
/// time it took joins packed.info's timings.
void write_packed(const std::filesystem::path& dir, PackedScene& packed);

/// A regular lattice ([packing] lattice): its spheres and exact porosity, written into `dir`.
packer::Packing write_lattice(const std::filesystem::path& dir, const scene::Scene& scene);

/// The scene's analysis settings, with the correlation of ln r switched on for a correlated scene (lags up to 4
/// correlation lengths or half the period, fits to 2 lengths).
analysis::AnalysisSpec analysis_spec_for(const scene::Scene& scene);
/// Measures with analysis_spec_for(scene); a window that does not fit is an InputError naming [analysis] margin
/// and the scene's file.
analysis::Measurements measure_for_scene(const packer::Packing& packing, const scene::Scene& scene);

/// The summary `porepack pack` and `analyze` print, line by line, and the warnings after it (stderr).
std::vector<std::string> summary_lines(const analysis::Measurements& m, const io::RunInfo& info);
std::vector<std::string> summary_warnings(const analysis::Measurements& m, const io::RunInfo& info);

}  // namespace porepack::pipeline
