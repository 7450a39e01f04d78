#include "foam_cases/permeability.hpp"

#include <array>
#include <cmath>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "foam_cases/case_info.hpp"
#include "foam_cases/medium.hpp"
#include "foam_cases/results.hpp"
#include "meshing/sample_box.hpp"

namespace porepack::foam_cases {
namespace fs = std::filesystem;
namespace {

using common::InputError;
using nlohmann::json;
// A run whose k moved by more than this over its last tenth of iterations is reported as not converged in k.
constexpr double kDriftWarning = 0.005;

// A mesh whose solid volume is this far (relative) from the spheres' it was made from does not resolve
// them: the quick start's packing at 8 cells per diameter was +17% (k -33% against the finest mesh), at
// 12 +6% (docs/accuracy-cost.md); a lost sphere is -100%.
constexpr double kSolidVolumeWarning = 0.10;

std::string read_file(const fs::path& file, const std::string& what) {
  std::optional<std::string> text = common::read_text_file(file);
  if (!text) throw InputError(fmt::format("'{}' not found: {}", file.string(), what));
  return std::move(*text);
}

struct Run {
  std::string folder, direction;
  int axis = 0;
  double gradient = 0;                 // kinematic (m/s^2), along the run's axis
  std::array<double, 3> integral{};    // integral of U over the fluid (m^4/s)
  double fluid_volume = 0;             // m^3
  long cells = 0;
  int iterations = 0;
  bool converged = false;
  double execution_time = 0;           // s, CPU of rank 0
  bool retried = false;                // SIMPLEC diverged and this is runFlow's SIMPLE run (system/fvSolution.retry)
  std::vector<double> gradient_history;  // last gradient of each iteration
};

Run read_run(const fs::path& dir, const std::string& folder, const std::string& direction) {
  Run r;
  r.folder = folder;
  r.direction = direction;
  r.axis = direction == "x" ? 0 : direction == "y" ? 1 : 2;
  r.retried = fs::exists(dir / "system/fvSolution.retry");
  const fs::path log = dir / "log.simpleFoam";
  const std::string text = read_file(log, "run ./Allrun in the case first");
  std::istringstream lines(text);
  std::string line;
  static const std::regex grad_re(R"(pressure gradient = ([-+0-9.eE]+))");
  static const std::regex conv_re(R"(SIMPLE solution converged in (\d+) iterations)");
  static const std::regex exec_re(R"(^ExecutionTime = ([-+0-9.eE]+) s)");
  std::smatch m;
  bool have_gradient = false;
  double last = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("Time = ", 0) == 0) {
      if (have_gradient) r.gradient_history.push_back(last);
      ++r.iterations;
    } else if (std::regex_search(line, m, grad_re)) {
      last = std::stod(m[1]);
      have_gradient = true;
    } else if (std::regex_search(line, m, conv_re)) {
      r.converged = true;
    } else if (std::regex_search(line, m, exec_re)) {
      r.execution_time = std::stod(m[1]);
    }
  }
  if (have_gradient) r.gradient_history.push_back(last);
  if (text.find("diverging condition satisfied") != std::string::npos)
    throw InputError(fmt::format("'{}': simpleFoam diverged and the divergence guard of system/controlDict stopped it, so there is no "
                                 "k to report; look for bad cells in log.checkMesh, or mesh at another resolution",
                                 log.string()));
  if (text.find("\nEnd") == std::string::npos)
    throw InputError(fmt::format("'{}' does not end with \"End\": simpleFoam did not finish (still running, or failed)", log.string()));
  if (!have_gradient)
    throw InputError(fmt::format("'{}' has no \"pressure gradient =\" line: was the case run with porepack's fvOptions?", log.string()));
  r.gradient = last;

  const fs::path dat = dir / "postProcessing/flowRate/0/volFieldValue.dat";
  const std::string table = read_file(dat, "the flowRate function object writes it while simpleFoam runs");
  std::istringstream rows(table);
  std::string last_row;
  while (std::getline(rows, line)) {
    if (line.rfind("# Volume", 0) == 0) r.fluid_volume = std::stod(line.substr(line.find(':') + 1));
    else if (line.rfind("# Cells", 0) == 0) r.cells = std::stol(line.substr(line.find(':') + 1));
    else if (!line.empty() && line[0] != '#') last_row = line;
  }
  static const std::regex vec_re(R"(\(([-+0-9.eE]+) ([-+0-9.eE]+) ([-+0-9.eE]+)\))");
  if (!std::regex_search(last_row, m, vec_re) || !(r.fluid_volume > 0))
    throw InputError(fmt::format("'{}': no volume in the header or no (x y z) row", dat.string()));
  for (int k = 0; k < 3; ++k) r.integral[k] = std::stod(m[k + 1]);
  return r;
}

// How much k moved over the last tenth of a run's iterations: what the stopping rule left.
double last_tenth_drift(const Run& r) {
  const auto& h = r.gradient_history;
  return h.size() >= 10 ? std::abs(h.back() / h[h.size() - h.size() / 10 - 1] - 1) : 0.0;
}

// nFaces of a patch in constant/polyMesh/boundary (-1 if not found).
long patch_faces(const std::string& boundary, const std::string& patch) {
  const std::regex re(patch + R"(\s*\{[^}]*?nFaces\s+(\d+);)");
  std::smatch m;
  return std::regex_search(boundary, m, re) ? std::stol(m[1]) : -1;
}

}  // namespace

double zick_homsy_k_over_a2(double c) {
  // Zick & Homsy (1982), J. Fluid Mech. 115:13, Table 2, as k/a^2 = 2 / (9 c K).
  static const std::array<std::pair<double, double>, 7> table = {
      {{0.027, 4.099}, {0.064, 1.236}, {0.125, 0.4142}, {0.216, 0.1382}, {0.343, 0.04207}, {0.45, 0.01757}, {0.5236, 0.01008}}};
  for (const auto& [cc, k] : table)
    if (std::abs(c - cc) < 1e-4) return k;
  return -1;
}

namespace {

PermeabilityResult results_of(const fs::path& case_dir);

// A case.json edited by hand or cut short: named, rather than reported as an internal error.
InputError corrupt_case_json(const fs::path& file, const json::exception& e) {
  return InputError(fmt::format("'{}': {}; is it a case.json that `porepack case` wrote? (write the case again)", file.string(), e.what()));
}

}  // namespace

PermeabilityResult permeability_results(const fs::path& case_dir) {
  try {
    return results_of(case_dir);
  } catch (const json::exception& e) {
    throw corrupt_case_json(case_dir / "case.json", e);
  }
}

namespace {
PermeabilityResult results_of(const fs::path& case_dir) {
  const CaseInfo info = case_info_from_json(json::parse(read_file(case_dir / "case.json", "is this a case `porepack case` wrote?")));
  const double nu = info.nu(), mu = info.viscosity, rho = info.density;
  const double v_box = info.box_volume, D = info.diameter;

  // The mesh's patches: constant/polyMesh/boundary, or each rank's where Allrun -np N left the mesh decomposed.
  std::vector<std::string> boundaries;
  if (!fs::exists(case_dir / "processor0/constant/polyMesh/boundary")) {
    boundaries.push_back(read_file(case_dir / "constant/polyMesh/boundary", "run ./Allrun in the case first"));
  } else {
    for (int r = 0; fs::exists(case_dir / fmt::format("processor{}/constant/polyMesh/boundary", r)); ++r)
      boundaries.push_back(read_file(case_dir / fmt::format("processor{}/constant/polyMesh/boundary", r), "run ./Allrun in the case first"));
  }
  const auto faces_on = [&](const std::string& patch) {
    long sum = 0;
    for (const auto& b : boundaries) sum += std::max(0L, patch_faces(b, patch));
    return sum;
  };
  // Allrun's checkPoreMesh may have cut out inverted cells: log.checkMesh.cut then checks the mesh solved on.
  const std::string first_check = read_file(case_dir / "log.checkMesh", "run ./Allrun in the case first");
  const bool was_cut = fs::exists(case_dir / "log.checkMesh.cut");
  const std::string check = was_cut ? read_file(case_dir / "log.checkMesh.cut", "run ./Allrun in the case first") : first_check;
  std::smatch m;
  long regions = -1, failed_checks = 0, cells_cut = 0;
  // The cells cut out (inverted, or on broken faces): the first check's count less the second's.
  static const std::regex cells_re(R"(\n\s*cells:\s*(\d+))");
  std::smatch m2;
  if (was_cut && std::regex_search(first_check, m, cells_re) && std::regex_search(check, m2, cells_re))
    cells_cut = std::stol(m[1]) - std::stol(m2[1]);
  if (std::regex_search(check, m, std::regex(R"(Number of regions: (\d+))"))) regions = std::stol(m[1]);
  if (std::regex_search(check, m, std::regex(R"(Failed (\d+) mesh checks)"))) failed_checks = std::stol(m[1]);
  const std::string snappy = read_file(case_dir / "log.snappyHexMesh", "run ./Allrun in the case first");
  long illegal_faces = 0;
  if (std::regex_search(snappy, m, std::regex(R"(Finished meshing with (\d+) illegal faces)"))) illegal_faces = std::stol(m[1]);

  std::vector<Run> runs;
  for (const auto& r : info.runs) {
    runs.push_back(read_run(case_dir / r.folder, r.folder, r.direction));
    const std::string dir = runs.back().direction;
    const long faces = std::min(faces_on(dir + "_min"), faces_on(dir + "_max"));
    if (faces == 0)
      throw InputError(fmt::format("{}: the meshed pore space has no face on the {}_min/{}_max cyclic pair: it does not percolate "
                                   "along {}",
                                   (case_dir / (boundaries.size() > 1 ? "processor*/constant/polyMesh/boundary" : "constant/polyMesh/boundary")).string(),
                                   dir, dir, dir));
  }

  PermeabilityResult out;
  out.case_dir = fs::absolute(case_dir).lexically_normal().string();
  std::array<std::array<double, 3>, 3> tensor{};
  // Which pressure-velocity coupling gave the run: runFlow falls back to SIMPLE if SIMPLEC diverged.
  auto algorithm = [](const Run& r) { return r.retried ? "SIMPLE (SIMPLEC diverged: log.simpleFoam.simplec)" : "SIMPLEC"; };
  for (const auto& r : runs) out.simplec_diverged = out.simplec_diverged || r.retried;
  for (const auto& r : runs) {
    for (int i = 0; i < 3; ++i) tensor[i][r.axis] = nu * (r.integral[i] / v_box) / r.gradient;
    const double us = r.integral[r.axis] / v_box;
    out.runs.push_back({r.folder, r.direction, tensor[r.axis][r.axis], us, rho * r.gradient, rho * us * D / mu, r.iterations, r.converged,
                        last_tenth_drift(r), algorithm(r), r.execution_time});
  }
  const auto& first = runs.front();
  const double k_fine = tensor[first.axis][first.axis];
  double k = k_fine;
  double coarse_fluid_volume = 0;  // m^3; 0 without extrapolation
  if (info.coarse) {
    // Richardson: k(h) = k0 + C h^p on the fine mesh (h) and the coarse one (r h); cases written before
    // the order was recorded used p = 2.
    const int p = info.extrapolation_order;
    const Run c = read_run(case_dir / "coarse", "coarse", first.direction);
    const double kc = nu * (c.integral[c.axis] / v_box) / c.gradient;
    coarse_fluid_volume = c.fluid_volume;
    const double r = info.coarse->surface_cell / info.mesh.surface_cell;
    const double rp = std::pow(r, p);
    k = (rp * k_fine - kc) / (rp - 1);
    out.extrapolation = ExtrapolationResult{k_fine, kc, r, p, k, k_fine / k - 1, c.cells, c.iterations, c.converged, std::nullopt};
    out.runs.push_back({c.folder, c.direction, kc, std::nullopt, std::nullopt, std::nullopt, c.iterations, c.converged, last_tenth_drift(c),
                        algorithm(c), c.execution_time});
    out.simplec_diverged = out.simplec_diverged || c.retried;
  }
  out.k_m2 = k;
  out.diameter = D;
  out.direction = first.direction;
  if (runs.size() == 3) out.tensor_m2 = tensor;
  out.porosity = {first.fluid_volume / v_box, info.porosity_packed, info.porosity_treated, info.facts.packing_bulk_porosity};
  out.mesh = {first.cells, regions, info.mesh.cells_per_diameter, info.mesh.surface_cell, failed_checks, cells_cut, illegal_faces, 0.0};
  // Meshes that do not resolve the spheres (docs/meshing.md, "Small spheres"): said in results.json
  // and by porepack permeability, with the k kept, since it is what the mesh gives.
  auto& warnings = out.warnings;
  const double solid_treated = 1 - out.porosity.box_treated;
  auto solid_change = [&](double fluid) { return solid_treated > 0 ? (1 - fluid / v_box) / solid_treated - 1 : 0.0; };
  auto check_solid = [&](double fluid, const std::string& which) {
    if (const double c = solid_change(fluid); std::abs(c) > kSolidVolumeWarning)
      warnings.push_back(fmt::format("the solid volume of {} is {:+.1f}% off that of the spheres it was made from, more than {:g}%: it "
                                     "does not resolve them, and its k is that of another medium (docs/meshing.md, \"Small spheres\"); "
                                     "raise [mesh] cells_per_diameter",
                                     which, 100 * c, 100 * kSolidVolumeWarning));
  };
  auto check_small = [&](const MeshInfo& mesh, const std::string& which) {
    if (mesh.small_spheres > 0)
      warnings.push_back(fmt::format("{} of the box's spheres are under {:g} surface cells across on {}, the smallest {:.3g}; they hold "
                                     "{:.3g}% of the sphere volume: meshed as lumps or lost (docs/meshing.md, \"Small spheres\"; "
                                     "porepack case said what cells_per_diameter puts them at {:g})",
                                     mesh.small_spheres, meshing::kFewCellsAcross, which, mesh.smallest_diameter / mesh.surface_cell,
                                     100 * mesh.small_spheres_volume_share, meshing::kFewCellsAcross));
  };
  // A run the residuals stopped while k still moved: its k is that far from the converged one (a random
  // packing's 32-cell mesh at draft's 1e-3 stopped with k moving 1.9% over its last tenth, 2026-12-17).
  for (const auto& r : out.runs)
    if (r.k_change_last_tenth > kDriftWarning)
      warnings.push_back(fmt::format("k of the run in {} still moved by {:.2g}% over its last tenth of iterations when it stopped "
                                     "([flow] tolerance{}, or max_iterations): it is that far from converged; a tighter tolerance "
                                     "(standard's 1e-4), and enough iterations, converge it",
                                     r.folder, 100 * r.k_change_last_tenth,
                                     info.tolerance ? fmt::format(" = {:g}", *info.tolerance) : std::string()));
  if (const auto& bulk = out.porosity.packing_bulk; bulk && !meshing::stands_for_packing(out.porosity.box_packed, *bulk))
    warnings.push_back(fmt::format("the sample box's porosity as packed, {:.4f}, is {:+.4f} off the packing's bulk porosity {:.4f} (more "
                                   "than {:g}): the box does not stand for the packing, and k is that box's (docs/meshing.md, \"A box "
                                   "too small for its spheres\"); a larger box needs a wider [domain] size and proportionally more "
                                   "spheres, packed again",
                                   out.porosity.box_packed, out.porosity.box_packed - *bulk, *bulk, meshing::kBoxPorosityWarning));
  out.mesh.solid_volume_vs_spheres = solid_change(first.fluid_volume);
  check_solid(first.fluid_volume, "the mesh");
  check_small(info.mesh, "the mesh");
  if (coarse_fluid_volume > 0) {
    out.extrapolation->coarse_solid_volume_vs_spheres = solid_change(coarse_fluid_volume);
    check_solid(coarse_fluid_volume, "the coarse/ mesh of the extrapolation");
    check_small(*info.coarse, "the coarse/ mesh of the extrapolation");
  }
  for (const auto& r : runs) out.converged = out.converged && r.converged, out.iterations += r.iterations;
  for (const auto& r : runs)
    if (!r.converged)
      warnings.push_back(fmt::format("simpleFoam in {} stopped at [flow] max_iterations ({}) before the residuals reached [flow] tolerance: "
                                     "k is that run's last iterate (runs[].k_change_last_tenth says how far it still moved)",
                                     r.folder, r.iterations));
  if (out.extrapolation && !out.extrapolation->coarse_converged)
    warnings.push_back("simpleFoam in coarse/ (the extrapolation's mesh) stopped at [flow] max_iterations before the residuals reached "
                       "[flow] tolerance: the extrapolated k takes that run's last iterate");
  out.regime = info.regime;
  out.contacts = contacts_json(info);

  const bool creeping = out.regime == "creeping";
  if (const auto& lat = info.facts.lattice; creeping && lat) {
    const double c = lat->solid_fraction, a = lat->radius;
    if (lat->kind == "sc")
      if (const double zh = zick_homsy_k_over_a2(c); zh > 0)
        out.zick_homsy = ZickHomsyReference{zh, zh * a * a, k / (zh * a * a) - 1, k_fine / (zh * a * a) - 1};
  }
  if (creeping && info.facts.sauter_diameter) {
    const double d32 = *info.facts.sauter_diameter, eps = out.porosity.box_packed;
    const double kc = d32 * d32 * eps * eps * eps / (180 * (1 - eps) * (1 - eps));
    out.kozeny_carman = KozenyCarmanReference{kc, k / kc, d32, eps};
  }
  out.spheres_in_box = static_cast<long>(info.spheres[0]);
  out.box = box_json(info);
  if (const auto& s = info.facts.sample) out.sample = {{"index", (*s)[0]}, {"of", (*s)[1]}};
  out.medium = medium_permeability({box_permeability(out, ".")});
  out.scene = info.facts.scene;
  return out;
}

}  // namespace

std::vector<std::string> sample_folders(const fs::path& case_dir) {
  const fs::path file = case_dir / "case.json";
  if (!fs::exists(file)) return {};
  try {
    const json info = json::parse(read_file(file, "not a case porepack wrote"));
    return info.contains("samples") ? sample_set_info_from_json(info).samples : std::vector<std::string>{};
  } catch (const json::exception& e) {
    throw corrupt_case_json(file, e);
  }
}

SampleSetResult sample_set_results(const fs::path& set_dir, const std::vector<std::string>& folders,
                                   const std::vector<PermeabilityResult>& box_results) {
  const auto info = sample_set_info_from_json(json::parse(read_file(set_dir / "case.json", "not a case porepack wrote")));
  SampleSetResult out;
  out.case_dir = fs::absolute(set_dir).lexically_normal().string();
  std::vector<BoxPermeability> boxes;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    const auto& r = box_results.at(i);
    boxes.push_back(box_permeability(r, folders[i]));
    out.samples.push_back(sample_result(r, folders[i]));
    for (const auto& w : r.warnings) out.warnings.push_back(folders[i] + ": " + w);
  }
  out.medium = medium_permeability(boxes);
  out.porosity_packing_bulk = info.facts.packing_bulk_porosity;
  out.scene = info.facts.scene;
  return out;
}

}  // namespace porepack::foam_cases
