#include "foam_cases/results.hpp"

#include <fstream>

#include <fmt/format.h>

#include "common/error.hpp"
#include "foam_cases/json_fields.hpp"

namespace porepack::foam_cases {
namespace {

using nlohmann::json;

using json_fields::number_or_none;
using json_fields::optional_number;
json echoed(const json& j, const char* key) { return j.contains(key) ? j.at(key) : json(); }

json medium_json(const MediumPermeability& m) {
  json out = {{"k", m.k},
              {"k_darcy", m.k / kDarcy},
              {"k_standard_error", optional_number(m.k_standard_error)},
              {"k_relative_standard_error", m.k_standard_error ? json(*m.k_standard_error / m.k) : json(nullptr)},
              {"k_sd_between_boxes", optional_number(m.k_sd)},
              {"k_interval_95", m.k_interval_95 ? json::array({m.k_interval_95->first, m.k_interval_95->second}) : json(nullptr)},
              {"k_over_d2", m.k_over_d2},
              {"diameter", m.diameter},
              {"porosity_box_mean", m.porosity_box},
              {"samples", m.samples},
              {"converged", m.converged}};
  out["mesh_error"] =
      m.fine_minus_extrapolated
          ? json{{"fine_minus_extrapolated", *m.fine_minus_extrapolated},
                 {"note", "the boxes' mean of (k of the finer mesh) / (extrapolated k) - 1: the mesh error the extrapolation removed; k is "
                          "the mean of the extrapolated k"}}
          : json{{"fine_minus_extrapolated", nullptr},
                 {"note", "not extrapolated: the mesh error of the [flow] accuracy preset is measured in docs/accuracy-cost.md, not here"}};
  out["note"] = m.samples > 1
                    ? "k is the mean of the boxes' k, taken as independent samples of the medium; k_standard_error = sd / sqrt(samples), "
                      "the interval k -+ t(0.975, samples - 1) standard errors; the sampling error it measures is docs/sampling-error.md's"
                    : "one box: its k is the medium's only as far as the box stands for it; the spread between boxes of this size is in "
                      "docs/sampling-error.md, and [flow] samples = K measures it for this medium";
  return out;
}

MediumPermeability medium_from_json(const json& j) {
  MediumPermeability m;
  m.samples = j.at("samples");
  m.k = j.at("k");
  m.k_sd = number_or_none(j, "k_sd_between_boxes");
  m.k_standard_error = number_or_none(j, "k_standard_error");
  if (const auto& i = j.at("k_interval_95"); !i.is_null()) m.k_interval_95 = std::pair<double, double>(i.at(0), i.at(1));
  m.diameter = j.at("diameter");
  m.k_over_d2 = j.at("k_over_d2");
  m.porosity_box = j.at("porosity_box_mean");
  m.fine_minus_extrapolated = number_or_none(j.at("mesh_error"), "fine_minus_extrapolated");
  m.converged = j.at("converged");
  return m;
}

json run_json(const RunResult& r) {
  json out = {{"folder", r.folder}, {"direction", r.direction}, {"k_m2", r.k_m2}, {"iterations", r.iterations}, {"converged", r.converged},
              {"k_change_last_tenth", r.k_change_last_tenth}, {"algorithm", r.algorithm}, {"cpu_seconds", r.cpu_seconds}};
  if (r.superficial_velocity) out["superficial_velocity"] = *r.superficial_velocity;
  if (r.pressure_gradient) out["pressure_gradient"] = *r.pressure_gradient;
  if (r.reynolds) out["reynolds"] = *r.reynolds;
  return out;
}

RunResult run_from_json(const json& j) {
  RunResult r;
  r.folder = j.at("folder");
  r.direction = j.at("direction");
  r.k_m2 = j.at("k_m2");
  r.superficial_velocity = number_or_none(j, "superficial_velocity");
  r.pressure_gradient = number_or_none(j, "pressure_gradient");
  r.reynolds = number_or_none(j, "reynolds");
  r.iterations = j.at("iterations");
  r.converged = j.at("converged");
  r.k_change_last_tenth = j.at("k_change_last_tenth");
  r.algorithm = j.at("algorithm");
  r.cpu_seconds = j.at("cpu_seconds");
  return r;
}

std::vector<std::string> strings(const json& j) { return j.get<std::vector<std::string>>(); }

}  // namespace

json to_json(const PermeabilityResult& r) {
  json out;
  out["case"] = r.case_dir;
  if (const auto& e = r.extrapolation) {
    out["extrapolation"] = {{"k_fine_m2", e->k_fine_m2},
                            {"k_coarse_m2", e->k_coarse_m2},
                            {"cell_ratio", e->cell_ratio},
                            {"order", e->order},
                            {"k_m2", e->k_m2},
                            {"fine_minus_extrapolated", e->fine_minus_extrapolated},
                            {"coarse_cells", e->coarse_cells},
                            {"coarse_iterations", e->coarse_iterations},
                            {"coarse_converged", e->coarse_converged},
                            {"note", e->order == 2
                                         ? "k0 = (r^2 k_fine - k_coarse) / (r^2 - 1), the h^2 error the simple cubic array shows from 16 "
                                           "cells per diameter on (docs/accuracy-cost.md); the reported permeability is k0"
                                         : "k0 = (r k_fine - k_coarse) / (r - 1): linear in h, as two uniform random packings fall from 16 to "
                                           "48 cells per diameter; a log-normal one falls more steeply from 24 on, and this k0 still lay "
                                           "within 2% of where its finest meshes point, 1.8-1.9% below it in boxes with mirror z faces "
                                           "(docs/accuracy-cost.md); the reported permeability is k0"}};
    if (e->coarse_solid_volume_vs_spheres) out["extrapolation"]["coarse_solid_volume_vs_spheres"] = *e->coarse_solid_volume_vs_spheres;
    if (!e->coarse_converged) out["converged_coarse"] = false;
  }
  out["permeability"] = {{"m2", r.k_m2},
                         {"darcy", r.k_m2 / kDarcy},
                         {"k_over_d2", r.k_m2 / (r.diameter * r.diameter)},
                         {"diameter", r.diameter},
                         {"diameter_is", "number mean diameter of the spheres whose centres are in the box, as packed"},
                         {"direction", r.direction}};
  if (r.tensor_m2) {
    out["tensor_m2"] = *r.tensor_m2;
    out["tensor_note"] = "column j: the run driven along axis j; K_ij = mu <u_i>_s / |grad p|_j";
  }
  out["definition"] =
      "k = mu U_s / |grad p|: U_s = (integral of U over the fluid cells) / (box volume), i.e. the superficial velocity "
      "averaged over the whole periodic box; grad p the uniform mean pressure gradient meanVelocityForce applies "
      "(rho times the kinematic gradient)";
  out["runs"] = json::array();
  for (const auto& run : r.runs) out["runs"].push_back(run_json(run));
  const auto& p = r.porosity;
  out["porosity"] = {{"mesh", p.mesh}, {"box_packed", p.box_packed}, {"box_treated", p.box_treated}, {"mesh_minus_packed", p.mesh - p.box_packed}};
  if (p.packing_bulk) out["porosity"]["packing_bulk"] = *p.packing_bulk;
  const auto& m = r.mesh;
  out["mesh"] = {{"cells", m.cells},
                 {"regions", m.regions},
                 {"cells_per_diameter", m.cells_per_diameter},
                 {"surface_cell", m.surface_cell},
                 {"checkMesh_failed_checks", m.checkmesh_failed_checks},
                 {"cells_cut", m.cells_cut},
                 {"snappy_illegal_faces", m.snappy_illegal_faces},
                 {"solid_volume_vs_spheres", m.solid_volume_vs_spheres}};
  out["converged"] = r.converged;
  out["simplec_diverged"] = r.simplec_diverged;
  out["iterations"] = r.iterations;
  out["regime"] = r.regime;
  out["contacts"] = r.contacts;
  out["warnings"] = r.warnings;
  if (r.regime != "creeping") out["references_note"] = "none apply: they are creeping-flow permeabilities, and this run keeps inertia (apparent k)";
  json refs = json::object();
  if (const auto& z = r.zick_homsy)
    refs["zick_homsy_1982"] = {{"k_over_a2", z->k_over_a2}, {"k_m2", z->k_m2}, {"relative_error", z->relative_error},
                               {"fine_mesh_relative_error", z->fine_mesh_relative_error},
                               {"source", "Zick & Homsy 1982, J. Fluid Mech. 115:13, Table 2"}};
  if (const auto& kc = r.kozeny_carman)
    refs["kozeny_carman"] = {{"k_m2", kc->k_m2}, {"ratio", kc->ratio}, {"sauter_diameter", kc->sauter_diameter}, {"porosity", kc->porosity},
                             {"note", "k = d32^2 eps^3 / (180 (1 - eps)^2) with the box porosity as packed: a plausibility check"}};
  out["references"] = refs;
  if (r.spheres_in_box) out["spheres_in_box"] = *r.spheres_in_box;
  if (!r.box.is_null()) out["box"] = r.box;
  if (!r.sample.is_null()) out["sample"] = r.sample;
  out["medium"] = medium_json(r.medium);
  if (!r.scene.is_null()) out["scene"] = r.scene;
  return out;
}

PermeabilityResult permeability_result_from_json(const json& j) {
  PermeabilityResult r;
  r.case_dir = j.at("case");
  const auto& k = j.at("permeability");
  r.k_m2 = k.at("m2");
  r.diameter = k.at("diameter");
  r.direction = k.at("direction");
  if (j.contains("tensor_m2")) r.tensor_m2 = j["tensor_m2"].get<std::array<std::array<double, 3>, 3>>();
  for (const auto& run : j.at("runs")) r.runs.push_back(run_from_json(run));
  if (j.contains("extrapolation")) {
    const auto& e = j["extrapolation"];
    r.extrapolation = ExtrapolationResult{e.at("k_fine_m2"),     e.at("k_coarse_m2"),       e.at("cell_ratio"),
                                          e.at("order"),         e.at("k_m2"),              e.at("fine_minus_extrapolated"),
                                          e.at("coarse_cells"),  e.at("coarse_iterations"), e.at("coarse_converged"),
                                          number_or_none(e, "coarse_solid_volume_vs_spheres")};
  }
  const auto& p = j.at("porosity");
  r.porosity = {p.at("mesh"), p.at("box_packed"), p.at("box_treated"), number_or_none(p, "packing_bulk")};
  const auto& m = j.at("mesh");
  r.mesh = {m.at("cells"),     m.at("regions"),   m.at("cells_per_diameter"),   m.at("surface_cell"), m.at("checkMesh_failed_checks"),
            m.at("cells_cut"), m.at("snappy_illegal_faces"), m.at("solid_volume_vs_spheres")};
  r.converged = j.at("converged");
  r.simplec_diverged = j.at("simplec_diverged");
  r.iterations = j.at("iterations");
  r.regime = j.at("regime");
  r.contacts = j.at("contacts");
  r.warnings = strings(j.at("warnings"));
  const auto& refs = j.at("references");
  if (refs.contains("zick_homsy_1982")) {
    const auto& z = refs["zick_homsy_1982"];
    r.zick_homsy = ZickHomsyReference{z.at("k_over_a2"), z.at("k_m2"), z.at("relative_error"), z.at("fine_mesh_relative_error")};
  }
  if (refs.contains("kozeny_carman")) {
    const auto& kc = refs["kozeny_carman"];
    r.kozeny_carman = KozenyCarmanReference{kc.at("k_m2"), kc.at("ratio"), kc.at("sauter_diameter"), kc.at("porosity")};
  }
  if (j.contains("spheres_in_box")) r.spheres_in_box = j["spheres_in_box"].get<long>();
  r.box = echoed(j, "box");
  r.sample = echoed(j, "sample");
  r.scene = echoed(j, "scene");
  r.medium = medium_from_json(j.at("medium"));
  return r;
}

json to_json(const SampleSetResult& r) {
  json samples = json::array();
  for (const auto& s : r.samples)
    samples.push_back({{"folder", s.folder},
                       {"results", s.folder + "/results.json"},
                       {"k_m2", s.k_m2},
                       {"k_over_d2", s.k_over_d2},
                       {"diameter", s.diameter},
                       {"spheres", s.spheres},
                       {"box_lo_z", optional_number(s.box_lo_z)},
                       {"porosity_box_packed", s.porosity_box_packed},
                       {"porosity_mesh", s.porosity_mesh},
                       {"cells", s.cells},
                       {"fine_minus_extrapolated", optional_number(s.fine_minus_extrapolated)},
                       {"converged", s.converged}});
  json out;
  out["case"] = r.case_dir;
  out["medium"] = medium_json(r.medium);
  out["samples"] = samples;
  out["converged"] = r.medium.converged;
  if (r.porosity_packing_bulk) out["porosity_packing_bulk"] = *r.porosity_packing_bulk;
  out["warnings"] = r.warnings;
  if (!r.scene.is_null()) out["scene"] = r.scene;
  return out;
}

SampleSetResult sample_set_result_from_json(const json& j) {
  SampleSetResult r;
  r.case_dir = j.at("case");
  r.medium = medium_from_json(j.at("medium"));
  for (const auto& s : j.at("samples"))
    r.samples.push_back({s.at("folder"), s.at("k_m2"), s.at("k_over_d2"), s.at("diameter"), s.at("spheres"), number_or_none(s, "box_lo_z"),
                         s.at("porosity_box_packed"), s.at("porosity_mesh"), s.at("cells"), number_or_none(s, "fine_minus_extrapolated"),
                         s.at("converged")});
  r.porosity_packing_bulk = number_or_none(j, "porosity_packing_bulk");
  r.warnings = strings(j.at("warnings"));
  r.scene = echoed(j, "scene");
  return r;
}

std::string results_text(const PermeabilityResult& r) { return to_json(r).dump(2) + "\n"; }
std::string results_text(const SampleSetResult& r) { return to_json(r).dump(2) + "\n"; }

std::optional<std::variant<PermeabilityResult, SampleSetResult>> read_results(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const json j = json::parse(in);
    if (j.contains("samples")) return sample_set_result_from_json(j);
    return permeability_result_from_json(j);
  } catch (const json::exception& e) {
    throw common::InputError(
        fmt::format("'{}': {}; is it a results.json that porepack permeability wrote? (give porepack permeability --force)", file.string(), e.what()));
  }
}

BoxPermeability box_permeability(const PermeabilityResult& r, const std::string& folder) {
  BoxPermeability b;
  b.folder = folder;
  b.k = r.k_m2;
  b.diameter = r.diameter;
  b.spheres = r.spheres_in_box.value_or(0);
  b.porosity_box = r.porosity.box_packed;
  if (r.extrapolation) b.fine_minus_extrapolated = r.extrapolation->fine_minus_extrapolated;
  b.converged = r.converged;
  return b;
}

SampleResult sample_result(const PermeabilityResult& r, const std::string& folder) {
  std::optional<double> lo_z;
  if (r.box.is_object() && r.box.contains("lo")) lo_z = r.box["lo"].at(2).get<double>();
  return {folder,
          r.k_m2,
          r.k_m2 / (r.diameter * r.diameter),
          r.diameter,
          r.spheres_in_box.value_or(0),
          lo_z,
          r.porosity.box_packed,
          r.porosity.mesh,
          r.mesh.cells,
          r.extrapolation ? std::optional<double>(r.extrapolation->fine_minus_extrapolated) : std::nullopt,
          r.converged};
}

std::vector<std::string> summary_lines(const PermeabilityResult& r) {
  std::vector<std::string> out;
  out.push_back(fmt::format("permeability along {}: k = {:.6g} m^2 = {:.6g} darcy, k/D^2 = {:.6g} (D = {:.6g} m)", r.direction, r.k_m2,
                            r.k_m2 / kDarcy, r.k_m2 / (r.diameter * r.diameter), r.diameter));
  if (const auto& e = r.extrapolation)
    out.push_back(fmt::format("extrapolated to h -> 0 from {:.6g} m^2 (this mesh) and {:.6g} m^2 (coarse/, cells {:.3g} times larger): the "
                              "fine mesh is {:+.2f}% off",
                              e->k_fine_m2, e->k_coarse_m2, e->cell_ratio, 100 * e->fine_minus_extrapolated));
  if (r.tensor_m2) {
    out.emplace_back("tensor (m^2):");
    for (const auto& row : *r.tensor_m2) out.push_back(fmt::format("  {:12.5g} {:12.5g} {:12.5g}", row[0], row[1], row[2]));
  }
  out.push_back(fmt::format("porosity: mesh {:.5f}, box as packed {:.5f}{}", r.porosity.mesh, r.porosity.box_packed,
                            r.porosity.packing_bulk ? fmt::format(", packing bulk {:.5f}", *r.porosity.packing_bulk) : std::string()));
  out.push_back(fmt::format("{} cells; {} iterations, {}; Re = {:.3g} ({} flow)", r.mesh.cells, r.iterations,
                            r.converged ? "converged" : "NOT converged (max_iterations reached)",
                            r.runs.front().reynolds.value_or(0), r.regime));
  if (const auto& z = r.zick_homsy)
    out.push_back(fmt::format("Zick & Homsy (1982): k/a^2 = {:.5g}; porepack {:+.2f}%", z->k_over_a2, 100 * z->relative_error));
  if (const auto& kc = r.kozeny_carman)
    out.push_back(fmt::format("Kozeny-Carman (d32 = {:.4g} m, porosity {:.4f}): {:.4g} m^2; porepack / KC = {:.3f}", kc->sauter_diameter,
                              kc->porosity, kc->k_m2, kc->ratio));
  return out;
}

std::vector<std::string> summary_lines(const SampleSetResult& r) {
  std::vector<std::string> out;
  for (const auto& s : r.samples)
    out.push_back(fmt::format("{}: k = {:.6g} m^2, k/D^2 = {:.6g}, porosity {:.5f} as packed, {} spheres, {} cells{}", s.folder, s.k_m2,
                              s.k_over_d2, s.porosity_box_packed, s.spheres, s.cells, s.converged ? "" : ", NOT converged"));
  const auto& m = r.medium;
  // One box has no spread; a set always has K > 1 boxes, so these are there.
  const double se = m.k_standard_error.value_or(0), sd = m.k_sd.value_or(0);
  const auto interval = m.k_interval_95.value_or(std::pair<double, double>(m.k, m.k));
  out.push_back(fmt::format("medium, from {} boxes: k = {:.6g} m^2 = {:.6g} darcy, standard error {:.3g} m^2 ({:.2f}%), 95% interval [{:.6g}, "
                            "{:.6g}] m^2; k/D^2 = {:.6g} (D = {:.6g} m); boxes' sd {:.2f}%",
                            m.samples, m.k, m.k / kDarcy, se, 100 * se / m.k, interval.first, interval.second, m.k_over_d2, m.diameter,
                            100 * sd / m.k));
  if (m.fine_minus_extrapolated)
    out.push_back(fmt::format("the boxes' k are extrapolated to h -> 0; their finer meshes were {:+.2f}% off on average",
                              100 * *m.fine_minus_extrapolated));
  return out;
}

std::vector<std::string> notes(const PermeabilityResult& r) {
  std::vector<std::string> out;
  if (r.mesh.snappy_illegal_faces > 0)
    out.push_back(fmt::format("note: snappyHexMesh left {} illegal faces and checkMesh failed {} checks (log.snappyHexMesh, log.checkMesh)",
                              r.mesh.snappy_illegal_faces, r.mesh.checkmesh_failed_checks));
  if (r.mesh.cells_cut > 0)
    out.push_back(fmt::format("note: {} broken cells that snappyHexMesh left (inverted, or on wrongly oriented or folded faces) were cut out "
                              "of the mesh (log.checkMesh, log.topoSet, log.checkMesh.cut)",
                              r.mesh.cells_cut));
  if (r.simplec_diverged)
    out.emplace_back("note: simpleFoam diverged with SIMPLEC and was run again with under-relaxed SIMPLE (runs[].algorithm; "
                     "log.simpleFoam.simplec); on a mesh where both converge their k differ by about 0.5% (docs/flow.md)");
  for (const auto& w : r.warnings) out.push_back("warning: " + w);
  return out;
}

}  // namespace porepack::foam_cases
