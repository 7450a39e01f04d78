#pragma once
// What `porepack permeability` finds in a solved case, as types: one box's PermeabilityResult, a set of boxes'
// SampleSetResult. results.json is their one writer's text (to_json) and is read back by one reader each
// (permeability_result_from_json, sample_set_result_from_json); the reader takes what the writer writes,
// not the derived fields (darcy, k/D^2, notes), which the writer computes again.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "foam_cases/medium.hpp"

namespace porepack::foam_cases {

/// 1 darcy in m^2.
inline constexpr double kDarcy = 9.869233e-13;

/// One simpleFoam run of a case (a direction, or coarse/ of an extrapolation).
struct RunResult {
  std::string folder;                          ///< relative to the case: ".", "flow_y", "flow_z", "coarse"
  std::string direction;                       ///< "x", "y" or "z": the axis the run is driven along
  double k_m2 = 0;                             ///< K_jj of this run (m^2)
  std::optional<double> superficial_velocity;  ///< U_s along the run's axis (m/s); the fine mesh's runs only
  std::optional<double> pressure_gradient;     ///< |grad p| (Pa/m), rho times meanVelocityForce's kinematic gradient
  std::optional<double> reynolds;              ///< Re = rho U_s D / mu
  int iterations = 0;
  bool converged = false;                      ///< the residuals reached [flow] tolerance
  double k_change_last_tenth = 0;              ///< |k change| over the last tenth of the iterations (relative)
  std::string algorithm;                       ///< "SIMPLEC", or SIMPLE where SIMPLEC diverged
  double cpu_seconds = 0;                      ///< ExecutionTime of rank 0
  bool operator==(const RunResult&) const = default;
};

/// Richardson extrapolation of k to h -> 0 from the fine mesh and coarse/ (cells cell_ratio times larger).
struct ExtrapolationResult {
  double k_fine_m2 = 0, k_coarse_m2 = 0;
  double cell_ratio = 2;                ///< r, coarse surface cell / fine surface cell
  int order = 2;                        ///< p of k(h) = k0 + C h^p
  double k_m2 = 0;                      ///< k0 = (r^p k_fine - k_coarse) / (r^p - 1), the reported k
  double fine_minus_extrapolated = 0;   ///< k_fine / k0 - 1
  long coarse_cells = 0;
  int coarse_iterations = 0;
  bool coarse_converged = true;
  std::optional<double> coarse_solid_volume_vs_spheres;  ///< coarse/'s solid volume / the spheres' - 1
  bool operator==(const ExtrapolationResult&) const = default;
};

/// The case's porosities.
struct PorosityResult {
  double mesh = 0;                    ///< fluid volume of the mesh / box volume
  double box_packed = 0;              ///< the box as packed
  double box_treated = 0;             ///< the box after the contact treatment (what was meshed)
  std::optional<double> packing_bulk; ///< the packing's bulk window; none for a lattice
  bool operator==(const PorosityResult&) const = default;
};

/// The fine mesh as OpenFOAM made it.
struct MeshResult {
  long cells = 0;
  long regions = -1;                  ///< checkMesh's regions; -1 where it did not say
  double cells_per_diameter = 0;      ///< [mesh] cells_per_diameter
  double surface_cell = 0;            ///< cell size at the spheres (m)
  long checkmesh_failed_checks = 0;
  long cells_cut = 0;                 ///< broken cells cut out after meshing
  long snappy_illegal_faces = 0;
  double solid_volume_vs_spheres = 0; ///< the mesh's solid volume / the spheres' it was made from - 1
  bool operator==(const MeshResult&) const = default;
};

/// Zick & Homsy (1982) Table 2 for a simple cubic array at a tabulated solid fraction.
struct ZickHomsyReference {
  double k_over_a2 = 0, k_m2 = 0;
  double relative_error = 0;            ///< k / k_ZH - 1
  double fine_mesh_relative_error = 0;  ///< the fine mesh's k / k_ZH - 1
  bool operator==(const ZickHomsyReference&) const = default;
};

/// Kozeny-Carman, k = d32^2 eps^3 / (180 (1 - eps)^2), a plausibility check for a random packing.
struct KozenyCarmanReference {
  double k_m2 = 0, ratio = 0, sauter_diameter = 0, porosity = 0;
  bool operator==(const KozenyCarmanReference&) const = default;
};

/// One box's permeability: CASE/results.json.
struct PermeabilityResult {
  std::string case_dir;        ///< absolute
  double k_m2 = 0;             ///< k (m^2), extrapolated where the case extrapolates
  double diameter = 0;         ///< D, the number mean diameter of the spheres centred in the box (m)
  std::string direction;       ///< the first run's axis
  std::optional<std::array<std::array<double, 3>, 3>> tensor_m2;  ///< [flow] tensor: K_ij, column j the run along j
  std::vector<RunResult> runs;  ///< the fine mesh's, then coarse/'s
  std::optional<ExtrapolationResult> extrapolation;
  PorosityResult porosity;
  MeshResult mesh;
  bool converged = true;         ///< every run of the fine mesh converged
  bool simplec_diverged = false;
  int iterations = 0;            ///< of the fine mesh's runs
  std::string regime;            ///< "creeping" or "inertial"
  nlohmann::json contacts;       ///< case.json's contact treatment, echoed
  std::vector<std::string> warnings;
  std::optional<ZickHomsyReference> zick_homsy;
  std::optional<KozenyCarmanReference> kozeny_carman;
  std::optional<long> spheres_in_box;
  nlohmann::json box;            ///< case.json's box, echoed (null where absent)
  nlohmann::json sample;         ///< case.json's sample index of a set (null where absent)
  nlohmann::json scene;          ///< the resolved scene (null where absent)
  MediumPermeability medium;     ///< the medium's estimate from this box alone
  bool operator==(const PermeabilityResult&) const = default;
};

/// One box of a set, as the set's results.json lists it.
struct SampleResult {
  std::string folder;
  double k_m2 = 0, k_over_d2 = 0, diameter = 0;
  long spheres = 0;
  std::optional<double> box_lo_z;
  double porosity_box_packed = 0, porosity_mesh = 0;
  long cells = 0;
  std::optional<double> fine_minus_extrapolated;
  bool converged = true;
  bool operator==(const SampleResult&) const = default;
};

/// A set of sample boxes ([flow] samples > 1): CASE/results.json of the set.
struct SampleSetResult {
  std::string case_dir;
  MediumPermeability medium;
  std::vector<SampleResult> samples;
  std::optional<double> porosity_packing_bulk;
  std::vector<std::string> warnings;  ///< each box's, prefixed with its folder
  nlohmann::json scene;
  bool operator==(const SampleSetResult&) const = default;
};

nlohmann::json to_json(const PermeabilityResult& r);
nlohmann::json to_json(const SampleSetResult& r);
/// results.json's text: to_json, indented.
std::string results_text(const PermeabilityResult& r);
std::string results_text(const SampleSetResult& r);
/// The readers of to_json's output; a missing or mistyped key is an nlohmann::json exception.
PermeabilityResult permeability_result_from_json(const nlohmann::json& j);
SampleSetResult sample_set_result_from_json(const nlohmann::json& j);

/// A results.json that porepack permeability wrote: one box's or a set's. A file that is missing is none; one that
/// is not such a file is an InputError naming it.
std::optional<std::variant<PermeabilityResult, SampleSetResult>> read_results(const std::filesystem::path& file);

/// What the medium's estimate takes from one box's results.
BoxPermeability box_permeability(const PermeabilityResult& r, const std::string& folder);
/// The set's entry for one box.
SampleResult sample_result(const PermeabilityResult& r, const std::string& folder);

/// The summary porepack permeability prints, line by line; `notes` is what it says on stderr after it (illegal
/// faces, cut cells, SIMPLEC's fallback, the warnings).
std::vector<std::string> summary_lines(const PermeabilityResult& r);
std::vector<std::string> summary_lines(const SampleSetResult& r);
std::vector<std::string> notes(const PermeabilityResult& r);

}  // namespace porepack::foam_cases
