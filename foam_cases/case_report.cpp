#include "foam_cases/case_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/machine.hpp"
#include "meshing/sample_box.hpp"

namespace porepack::foam_cases {
namespace {

// The resolution from which the cell estimate stayed close to every mesh measured (docs/cell-estimate.md).
constexpr double kEstimateCloseFrom = 16;

// How far the cell estimate was from the meshes measured at this resolution.
std::string estimate_note(const meshing::MeshPlan& plan) {
  return plan.spec.cells_per_diameter >= kEstimateCloseFrom
             ? "estimated: -4% to +8.3% of every mesh measured from 16 cells per D on, docs/cell-estimate.md"
             : "estimated: below 16 cells per D it can be far above, +38% for a random packing at 8, docs/cell-estimate.md";
}

// A duration for a person: seconds, minutes or hours.
std::string duration(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// A box whose porosity is far from the packing's bulk porosity samples too few spheres, or too large
// ones, to stand for the packing: its k is that box's.
std::optional<std::string> unrepresentative(const meshing::MeshPlan& plan, double bulk_porosity, bool box_z_given) {
  if (meshing::stands_for_packing(plan.porosity_packed(), bulk_porosity)) return std::nullopt;
  double largest = 0;
  for (const auto& s : plan.tile.spheres) largest = std::max(largest, 2 * s.radius);
  return fmt::format(
      "the sample box's porosity as packed, {:.4f}, is {:+.4f} off the packing's bulk porosity {:.4f} (more than {:g}): its {} spheres "
      "(up to {:.3g} m across, in a box {:.3g} m wide) do not stand for the packing, and its k is that box's (docs/meshing.md, \"A box "
      "too small for its spheres\"). {}",
      plan.porosity_packed(), plan.porosity_packed() - bulk_porosity, bulk_porosity, meshing::kBoxPorosityWarning, plan.tile.spheres.size(),
      largest, plan.box.size().head<2>().minCoeff(),
      box_z_given ? "[mesh] box_z is given: a height inside the bulk window, or a larger box, may stand for it better"
                  : "A larger box needs a wider [domain] size and proportionally more spheres ([packing] count), packed again");
}

// Spheres the mesh barely resolves: k from such a mesh is not the packing's, so say how many, how much
// of the solid they are, and what resolution would put them at 4 cells across. coarse/ of an
// extrapolation, with cells twice as large, is the mesh that gives them fewest.
std::optional<std::string> small_spheres(const meshing::MeshPlan& plan, const meshing::MeshPlan* coarse) {
  const meshing::MeshPlan& m = coarse ? *coarse : plan;
  const auto& s = m.small;
  if (s.few_cells == 0) return std::nullopt;
  const double ratio = plan.spec.cells_per_diameter / m.spec.cells_per_diameter;
  const double needed = std::ceil(meshing::kFewCellsAcross * m.diameter / s.smallest_diameter * ratio);
  const std::string fix =
      needed <= scene::kMaxCellsPerDiameter
          ? fmt::format("[mesh] cells_per_diameter = {:g} or more (now {:g}) puts every sphere at {:g} cells or more{}", needed,
                        plan.spec.cells_per_diameter, meshing::kFewCellsAcross, coarse ? " in coarse/ too" : "")
          : fmt::format("no [mesh] cells_per_diameter up to {:g} puts the smallest at {:g} cells (it would take {:g}); a narrower "
                        "size distribution would",
                        scene::kMaxCellsPerDiameter, meshing::kFewCellsAcross, needed);
  return fmt::format(
      "{} of the box's {} spheres are under {:g} surface cells across on {}, the smallest {:.3g}; they hold {:.3g}% of the sphere volume. "
      "snappyHexMesh meshes such a sphere as a lump, or loses it (docs/meshing.md, \"Small spheres\"). {}; a sphere alone was still +70% "
      "off at 4 cells, +19% at 8",
      s.few_cells, m.tile.spheres.size(), meshing::kFewCellsAcross,
      coarse ? fmt::format("coarse/, the extrapolation's mesh at {:g} cells per D", m.spec.cells_per_diameter) : std::string("this mesh"),
      s.smallest_diameter / m.surface_cell, 100 * s.solid_share, fix);
}

}  // namespace

std::string three_digits(double n) {
  if (!(n >= 1000)) return fmt::format("{:.0f}", n);
  const double unit = std::pow(10.0, std::floor(std::log10(n)) - 2);
  return fmt::format("{:.0f}", std::round(n / unit) * unit);
}

std::optional<RunCost> case_run_cost(const CasePlan& plan) {
  std::vector<double> cells;
  for (const auto& b : plan.boxes) {
    for (const meshing::MeshPlan* m : {&b.plan, b.coarse_or_null()}) {
      if (!m) continue;
      if (!m->estimated_cells) return std::nullopt;
      cells.push_back(*m->estimated_cells);
    }
  }
  return estimate_run_cost(cells);
}

CaseEstimate estimate_case(const CasePlan& plan) {
  CaseEstimate out;
  for (const auto& b : plan.boxes) {
    std::optional<double> cells = b.plan.estimated_cells;
    if (cells && b.coarse) cells = b.coarse->estimated_cells ? std::optional<double>(*cells + *b.coarse->estimated_cells) : std::nullopt;
    out.box_cells.push_back(cells);
  }
  out.cost = case_run_cost(plan);
  return out;
}

void check_fits_machine(const CasePlan& plan, double available_bytes, bool cluster) {
  const auto cost = case_run_cost(plan);
  if (cluster || !cost || available_bytes <= 0 || cost->snappy_bytes <= available_bytes) return;
  const auto& first = plan.boxes.front().plan;
  throw common::InputError(fmt::format(
      "meshing these surfaces needs about {:.2g} GB (snappyHexMesh, from the estimate of {} cells; docs/meshing.md), more than this "
      "machine's {:.2g} GB: lower [mesh] cells_per_diameter (now {:g}; the memory goes as its cube) or the box, or give --cluster "
      "to write it for -np N ranks that have that much between them",
      cost->snappy_bytes / 1e9, three_digits(*first.estimated_cells), available_bytes / 1e9, first.spec.cells_per_diameter));
}

std::vector<std::string> box_lines(const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface) {
  std::vector<std::string> out;
  const auto size = plan.box.size();
  const bool z_periodic = plan.box.z_periodic;
  out.push_back(fmt::format("  box {:.6g} x {:.6g} x {:.6g} m from ({:.6g}, {:.6g}, {:.6g}) m, {}", size.x(), size.y(), size.z(), plan.box.lo.x(),
                            plan.box.lo.y(), plan.box.lo.z(),
                            z_periodic ? "periodic along x, y and z" : "periodic along x and y, its top and bottom mirror planes"));
  if (const auto& c = plan.face_clearance)
    out.push_back(fmt::format("  its faces pass {:.2f}, {:.2f}, {:.2f} surface cells (x, y, z) from the nearest sphere tangent or contact{}",
                              c->faces[0] / plan.surface_cell, c->faces[1] / plan.surface_cell, c->faces[2] / plan.surface_cell,
                              z_periodic ? fmt::format("; the z tiling's tightest gap is {:.2f}", c->tiling_gap / plan.surface_cell) : ""));
  out.push_back(fmt::format("  {} spheres {}, {} with their images; D = {:.6g} m; {} contacts ({}; solid volume {:+.3f}%)",
                            plan.tile.spheres.size(), z_periodic ? "centred in the box" : "meet the box", plan.spheres.size(), plan.diameter,
                            plan.tile.contacts,
                            meshing::to_string(plan.spec.contacts), 100 * (plan.tile.solid_volume_treated / plan.tile.solid_volume_packed - 1)));
  out.push_back(fmt::format("  background {} x {} x {} cells, refinement level {}: {:.4g} surface cells per D; {} triangles", plan.cells[0],
                            plan.cells[1], plan.cells[2], plan.spec.refinement, plan.diameter / plan.surface_cell, surface.triangles.size()));
  out.push_back(plan.estimated_cells
                    ? fmt::format("  snappyHexMesh will make about {} cells ({})", three_digits(*plan.estimated_cells), estimate_note(plan))
                    : fmt::format("  no estimate of the cells snappyHexMesh will make at refinement level {} (measured at 0 and 1 only)",
                                  plan.spec.refinement));
  out.push_back(fmt::format("  smallest sphere d = {:.6g} m: {:.3g} surface cells across", plan.small.smallest_diameter,
                            plan.small.smallest_diameter / plan.surface_cell));
  out.push_back(fmt::format("  box porosity {:.5f} as packed, {:.5f} as meshed; locationInMesh ({:.6g} {:.6g} {:.6g}), {:.2f} surface cells "
                            "from a sphere",
                            plan.porosity_packed(), plan.porosity_treated(), plan.location.x(), plan.location.y(), plan.location.z(),
                            plan.clearance / plan.surface_cell));
  return out;
}

std::vector<std::string> flow_lines(const CasePlan& plan, std::size_t i) {
  std::vector<std::string> out;
  const auto& flow = plan.flow;
  const auto& sc = plan.scene;
  if (i == 0)
    out.push_back(fmt::format("  flow: {} along {}, Re = {:g}, accuracy \"{}\" (residuals {:g}, at most {} iterations), mu = {:g} Pa s, "
                              "rho = {:g} kg/m^3",
                              flow.creeping() ? "creeping" : "inertial", sc.flow.tensor ? std::string("x, y and z") : scene::name_of(sc.flow.direction),
                              flow.run_reynolds(), scene::name_of(sc.flow.accuracy), flow.tolerance, flow.max_iterations, flow.viscosity, flow.density));
  if (const auto& c = plan.boxes.at(i).coarse)
    out.push_back(fmt::format(
        "  extrapolated: also {} x {} x {} background cells ({:.4g} per D{}) in coarse/; k is taken to h -> 0 {}", c->cells[0], c->cells[1],
        c->cells[2], c->spec.cells_per_diameter,
        c->estimated_cells ? fmt::format(", about {} cells{}", three_digits(*c->estimated_cells),
                                         c->spec.cells_per_diameter < kEstimateCloseFrom ? ", an estimate that can be far above below 16 per D" : "")
                           : std::string(),
        flow.extrapolation_order == 1 ? "linearly in h" : "as h^2"));
  return out;
}

std::vector<std::string> cost_lines(const CasePlan& plan) {
  const auto cost = case_run_cost(plan);
  if (!cost) return {};
  const auto& boxes = plan.boxes;
  return {fmt::format("  cost, from the estimate{}: snappyHexMesh about {:.2g} GB of memory{} (N ranks share it), about {} serially or {} "
                      "on 2 ranks (a random packing's rate on this 2-core machine: docs/meshing.md, \"How many cells\")",
                      boxes.size() > 1 ? fmt::format(" for the {} boxes, meshed one after another", boxes.size())
                                       : boxes.front().coarse ? std::string(" with coarse/") : std::string(),
                      cost->snappy_bytes / 1e9, boxes.size() > 1 ? " for the largest" : " in all", duration(cost->mesh_seconds_serial),
                      duration(cost->mesh_seconds_two_ranks))};
}

std::vector<std::string> cost_warnings(const CasePlan& plan, double available_bytes) {
  const auto cost = case_run_cost(plan);
  if (!cost) return {};
  const double cells_per_d = plan.boxes.front().plan.spec.cells_per_diameter;
  if (available_bytes > 0 && cost->snappy_bytes > available_bytes)
    return {fmt::format("warning: meshing this case needs about {:.2g} GB, more than this machine's {:.2g} GB: run its Allrun with -np N "
                        "where N ranks have that much between them (a cluster: docs/flow.md), or lower [mesh] cells_per_diameter (now "
                        "{:g}; the memory goes as its cube) or the box",
                        cost->snappy_bytes / 1e9, available_bytes / 1e9, cells_per_d)};
  if (cost->mesh_seconds_two_ranks > 3600 || cost->snappy_bytes > common::kAnnouncedMemoryBytes)
    return {fmt::format("warning: a large case: meshing it takes about {:.2g} GB and {} on 2 ranks of this machine ({} serially); [mesh] "
                        "cells_per_diameter (now {:g}) sets both, as its cube{}",
                        cost->snappy_bytes / 1e9, duration(cost->mesh_seconds_two_ranks), duration(cost->mesh_seconds_serial), cells_per_d,
                        plan.boxes.size() > 1 ? fmt::format(", and [flow] samples (now {}) the time", plan.boxes.size()) : std::string())};
  return {};
}

std::vector<std::string> plan_warnings(const CasePlan& plan) {
  std::vector<std::string> out;
  for (const auto& b : plan.boxes) {
    if (const auto w = unrepresentative(b.plan, plan.bulk_porosity, plan.scene.mesh.box_z.has_value())) out.push_back("warning: " + *w);
    if (const auto w = small_spheres(b.plan, b.coarse_or_null())) out.push_back("warning: " + *w);
  }
  return out;
}

}  // namespace porepack::foam_cases
