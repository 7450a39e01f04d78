#pragma once
// stats.json and the CSV files beside it: what `measure` found, with the scene it was run with.
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "analysis/calibration.hpp"
#include "analysis/measurements.hpp"
#include "packer/initial_placement.hpp"
#include "packer/packing.hpp"
#include "packer/rearrangement.hpp"

namespace porepack::io {

/// What a run adds to the measurements: how the packing was made and how long each stage took.
struct RunInfo {
  std::string stage;                 ///< state of the packing, e.g. "initial_placement"
  std::uint64_t seed = 0;
  packer::Domain domain;
  double initial_porosity_eq_3_3 = 0;  ///< right-hand side of Eq. 3.3 for the placed spheres
  std::string scene_json;            ///< the resolved scene (scene::to_json)
  std::map<std::string, double> timings;  ///< seconds per stage, merged with the measurement timings
  std::optional<packer::RearrangementStats> rearrangement;  ///< set when the spheres were rearranged
  /// target_porosity: the pilots (porosity index, bulk porosity) and the index chosen.
  struct Calibration {
    double target = 0;
    std::vector<std::pair<int, double>> pilots;
    int porosity_index = 0;
  };
  std::optional<Calibration> calibration;
  /// Correlated radii: the field and the correlation of ln r in the initial placement.
  struct Correlation {
    packer::CorrelationReport field;
    double length_x = 0, length_y = 0, length_z = 0;  ///< l_c of Eq. 3.2 (m)
    std::optional<analysis::RadiusCorrelation> initial;
    std::string placement;  ///< the scene's [correlation] placement
    std::optional<double> vertical_scale;  ///< even_solid: the field's z over the placement's (unknown to analyze without the scene's)
    std::optional<analysis::DepthRatioPilot> depth_pilot;  ///< where vertical_scale came from, if from a pilot
  };
  std::optional<Correlation> correlation;
};

/// stats.json text: count, porosity, porosity_window, coordination_mean, coordination_histogram,
/// max_overlap_relative, seed, timings and the rest (see docs/outputs.md).
std::string stats_json(const analysis::Measurements& m, const RunInfo& info);

/// Writes stats.json, porosity_profile.csv, coordination_by_radius.csv and (if computed) rdf.csv
/// into `dir`.
void write_measurement_files(const std::filesystem::path& dir, const analysis::Measurements& m, const RunInfo& info);

}  // namespace porepack::io
