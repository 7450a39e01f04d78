#include "foam_cases/case_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/porosity.hpp"
#include "common/error.hpp"
#include "meshing/contact_treatment.hpp"
#include "meshing/sample_box.hpp"

namespace porepack::foam_cases {

namespace {

// The resolution from which k was measured to converge regularly (docs/accuracy-cost.md).
constexpr double kConvergesFrom = 16;

// The floors of the boxes [flow] samples asks for in the bulk window, or a refusal that says what fits.
std::vector<double> sample_floors(const scene::Scene& sc, const analysis::Slab& bulk, double h, std::size_t spheres, double top) {
  const int k = sc.flow.samples;
  auto floors = meshing::stacked_floors(bulk.z_lo, bulk.z_hi, h, k);
  if (!floors.empty()) return floors;
  const double needed_top = top + k * h - std::max(0.0, bulk.thickness());  // the margins and the top layer as thick as now
  throw common::InputError(fmt::format(
      "{}: [flow] samples = {} needs a bulk window {} cubic boxes tall, {:.4g} m (each as tall as the lateral period, {:.4g} m); "
      "the packing's (its stationary interior) is {:.4g} m ({} spheres, top {:.4g} m, [analysis] margin = {} mean diameters). Pack about {:.0f} spheres "
      "([packing] count, the same [domain] size), or ask for at most {} samples",
      sc.source, k, k, k * h, h, std::max(0.0, bulk.thickness()), spheres, top, sc.analysis.margin,
      std::ceil(1.05 * static_cast<double>(spheres) * needed_top / top), std::max(1, static_cast<int>(bulk.thickness() / h))));
}

}  // namespace

meshing::MeshSpec mesh_spec(const scene::Scene& sc) {
  meshing::MeshSpec spec;
  spec.cells_per_diameter = sc.mesh.cells_per_diameter;
  spec.refinement = sc.mesh.refinement;
  spec.contacts = meshing::contact_treatment_from(scene::name_of(sc.mesh.contacts));
  spec.contact_change = sc.mesh.contact_change;
  spec.contact_tolerance = sc.analysis.contact_tolerance;
  spec.facet_size = sc.mesh.facet_size;
  spec.snap_iterations = sc.mesh.snap_iterations;
  return spec;
}

FlowSpec flow_spec(const scene::Scene& sc) {
  FlowSpec f;
  const auto& fl = sc.flow;
  if (fl.tensor) f.directions = {0, 1, 2};
  else f.directions = {static_cast<int>(fl.direction)};  // x, y, z: 0, 1, 2
  f.viscosity = fl.viscosity;
  f.density = fl.density;
  f.reynolds = fl.reynolds;
  f.tolerance = f.creeping() ? fl.tolerance : fl.tolerance * 0.1;  // inertia: the nonlinear term converges slower
  f.max_iterations = fl.max_iterations;
  f.extrapolation_order = fl.extrapolation_order;
  return f;
}

CasePlan plan_case(const scene::Scene& scene, const packer::Packing& packing, const std::filesystem::path& csv) {
  CasePlan p;
  p.scene = scene;
  p.scene.has_flow = true;  // a case's scene says how it was meshed and solved
  const auto& sc = p.scene;
  const auto& spheres = packing.spheres;
  std::vector<meshing::Box> boxes;
  std::vector<std::optional<meshing::FaceClearance>> clearances;  // packings only: a lattice's box is its period
  if (sc.is_lattice()) {
    meshing::Box box;
    box.hi = {sc.domain.size_x, sc.domain.size_y, *sc.domain.height};
    boxes.push_back(box);
    clearances.emplace_back();
  } else {
    const auto interior = analysis::bulk_window(packing, sc.analysis.margin);  // the boxes lie where stats.json's porosity is measured
    const analysis::Slab bulk = interior.window;
    const double top = interior.top;
    const double period = std::max(sc.domain.size_x, sc.domain.size_y);
    std::vector<double> floors;  // the boxes' lo.z
    double h;                    // their height
    if (sc.mesh.box_z) {
      const auto [lo_z, z1] = *sc.mesh.box_z;
      if (z1 > top)
        throw common::InputError(fmt::format("{}: [mesh] box_z = [{}, {}] reaches above the packing's top {} m", sc.source, lo_z, z1, top));
      if (lo_z < bulk.z_lo || z1 > bulk.z_hi)
        p.warnings.push_back(fmt::format("[mesh] box_z = [{}, {}] m leaves the bulk window [{:.6g}, {:.6g}] m (the stationary interior, "
                                         "[analysis] margin = {} D): the box holds floor or top layers",
                                         lo_z, z1, bulk.z_lo, bulk.z_hi, sc.analysis.margin));
      floors = {lo_z}, h = z1 - lo_z;
    } else {
      if (!(bulk.thickness() > 0))
        throw common::InputError(fmt::format("{}: the packing ({} spheres, top {:.6g} m) has no bulk window with [analysis] margin = {} "
                                             "mean diameters; pack more spheres, lower the margin or give [mesh] box_z",
                                             sc.source, spheres.size(), top, sc.analysis.margin));
      // In the middle of the bulk window, or K cubes stacked in it. Not chosen for clear faces: the height
      // decides which spheres the tile holds and how the z tiling joins them, and the clearest heights are
      // where few spheres cross the faces, i.e. loose seams (measured: docs/meshing.md).
      h = sc.flow.samples > 1 ? period : std::min(bulk.thickness(), period);
      floors = sample_floors(sc, bulk, h, spheres.size(), top);
    }
    // Where the lateral faces cut the packing matters to snappyHexMesh (meshing/sample_box.hpp), and the
    // packing is periodic laterally, so every lateral origin samples the same medium: the origin is
    // chosen where the faces are clearest.
    for (const double z0 : floors) {
      try {
        const auto [box, clearance] = meshing::clearest_box(spheres, meshing::Vec3(sc.domain.size_x, sc.domain.size_y, h), sc.mesh.box_xy, z0,
                                                              sc.mesh.z_faces == scene::ZFaces::periodic);
        boxes.push_back(box);
        clearances.emplace_back(clearance);
      } catch (const common::SettingError& e) {
        throw e.in(sc.source);
      }
    }
    if (bulk.thickness() > 0) p.bulk_porosity = interior.porosity;
  }
  const auto spec = mesh_spec(sc);
  p.flow = flow_spec(sc);
  // The scene goes into case.json, beside the lattice's facts or the packing's (each box's Sauter diameter is
  // for the Kozeny-Carman estimate).
  if (sc.is_lattice())
    p.facts.lattice = LatticeFacts{scene::name_of(*sc.packing.lattice), sc.packing.solid_fraction, *sc.sizes.median_radius,
                                   sc.domain.size_x / sc.packing.lattice_cells[0], sc.packing.lattice_cells};
  else
    p.facts.packing = csv.string(), p.facts.packing_bulk_porosity = p.bulk_porosity;
  p.facts.scene = nlohmann::json::parse(scene::to_json(sc));
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    BoxPlan b;
    try {
      b.plan = meshing::plan_mesh(spheres, boxes[i], spec);
      b.plan.face_clearance = clearances[i];
      if (sc.flow.extrapolate) {
        auto half = spec;
        half.cells_per_diameter /= 2;
        if (half.cells_per_diameter < kConvergesFrom && i == 0)
          p.warnings.push_back(fmt::format("[flow] extrapolate with {} cells per diameter: the coarse mesh ({}) is below the {} from which "
                                           "k was measured to converge regularly (docs/accuracy-cost.md)",
                                           spec.cells_per_diameter, half.cells_per_diameter, kConvergesFrom));
        b.coarse = meshing::plan_mesh(spheres, boxes[i], half);
      }
    } catch (const common::SettingError& e) {
      throw e.in(sc.source);
    }
    b.facts = p.facts;
    if (!sc.is_lattice()) b.facts.sauter_diameter = b.plan.sauter_diameter;
    if (boxes.size() > 1) b.facts.sample = std::array<std::size_t, 2>{i + 1, boxes.size()};
    p.boxes.push_back(std::move(b));
  }
  return p;
}

}  // namespace porepack::foam_cases
