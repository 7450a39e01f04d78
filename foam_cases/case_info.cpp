#include "foam_cases/case_info.hpp"

#include <cmath>

#include "foam_cases/json_fields.hpp"
#include "meshing/contact_treatment.hpp"

namespace porepack::foam_cases {
namespace {

using nlohmann::json;

using json_fields::number_or_none;
using json_fields::optional_number;
std::optional<double> finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

void write_facts(json& j, const CaseFacts& f) {
  if (const auto& l = f.lattice)
    j["lattice"] = {{"kind", l->kind}, {"solid_fraction", l->solid_fraction}, {"radius", l->radius}, {"spacing", l->spacing}, {"cells", l->cells}};
  if (f.packing) j["packing"] = *f.packing;
  if (f.packing_bulk_porosity) j["packing_bulk_porosity"] = *f.packing_bulk_porosity;
  if (f.sauter_diameter) j["sauter_diameter"] = *f.sauter_diameter;
  if (f.sample) j["sample"] = {{"index", (*f.sample)[0]}, {"of", (*f.sample)[1]}};
  if (!f.scene.is_null()) j["scene"] = f.scene;
}

CaseFacts read_facts(const json& j) {
  CaseFacts f;
  if (j.contains("lattice")) {
    const auto& l = j["lattice"];
    f.lattice = LatticeFacts{l.at("kind"), l.at("solid_fraction"), l.at("radius"), l.value("spacing", 0.0),
                             l.value("cells", std::array<int, 3>{1, 1, 1})};
  }
  if (j.contains("packing")) f.packing = j["packing"].get<std::string>();
  f.packing_bulk_porosity = number_or_none(j, "packing_bulk_porosity");
  f.sauter_diameter = number_or_none(j, "sauter_diameter");
  if (j.contains("sample")) f.sample = std::array<std::size_t, 2>{j["sample"].at("index"), j["sample"].at("of")};
  if (j.contains("scene")) f.scene = j["scene"];
  return f;
}

json mesh_json(const MeshInfo& m) {
  json out = {{"background_cells", m.background_cells},
              {"background_cell", m.background_cell},
              {"surface_cell", m.surface_cell},
              {"cells_per_diameter", m.cells_per_diameter},
              {"refinement", m.refinement},
              {"facet_size", m.facet_size},
              {"snap_iterations", m.snap_iterations},
              {"location_in_mesh", m.location_in_mesh},
              {"clearance", m.clearance},
              {"estimated_cells", m.estimated_cells ? json(*m.estimated_cells) : json(nullptr)},
              // The tile's spheres under kFewCellsAcross surface cells across (mesh_plan.hpp).
              {"small_spheres",
               {{"smallest_diameter", m.smallest_diameter},
                {"smallest_cells_across", m.surface_cell > 0 ? m.smallest_diameter / m.surface_cell : 0.0},
                {"under_cells_across", meshing::kFewCellsAcross},
                {"count", m.small_spheres},
                {"sphere_volume_share", m.small_spheres_volume_share}}}};
  if (m.triangles) out["triangles"] = *m.triangles;
  return out;
}

MeshInfo mesh_from_json(const json& j) {
  MeshInfo m;
  m.surface_cell = j.at("surface_cell");
  m.cells_per_diameter = j.at("cells_per_diameter");
  m.background_cells = j.value("background_cells", m.background_cells);
  m.background_cell = j.value("background_cell", m.background_cell);
  m.refinement = j.value("refinement", m.refinement);
  m.facet_size = j.value("facet_size", m.facet_size);
  m.snap_iterations = j.value("snap_iterations", m.snap_iterations);
  m.location_in_mesh = j.value("location_in_mesh", m.location_in_mesh);
  m.clearance = j.value("clearance", 0.0);
  if (j.contains("estimated_cells") && !j["estimated_cells"].is_null()) m.estimated_cells = j["estimated_cells"].get<long long>();
  if (j.contains("small_spheres")) {
    const auto& s = j["small_spheres"];
    m.smallest_diameter = s.at("smallest_diameter");
    m.small_spheres = s.at("count");
    m.small_spheres_volume_share = s.at("sphere_volume_share");
  }
  if (j.contains("triangles")) m.triangles = j["triangles"].get<long>();
  return m;
}

MeshInfo mesh_info(const meshing::MeshPlan& plan) {
  MeshInfo m;
  m.background_cells = {plan.cells[0], plan.cells[1], plan.cells[2]};
  m.background_cell = {plan.background_cell.x(), plan.background_cell.y(), plan.background_cell.z()};
  m.surface_cell = plan.surface_cell;
  m.cells_per_diameter = plan.spec.cells_per_diameter;
  m.refinement = plan.spec.refinement;
  m.facet_size = plan.spec.facet_size;
  m.snap_iterations = plan.spec.snap_iterations;
  m.location_in_mesh = {plan.location.x(), plan.location.y(), plan.location.z()};
  m.clearance = plan.clearance;
  if (plan.estimated_cells) m.estimated_cells = std::llround(*plan.estimated_cells);
  m.smallest_diameter = plan.small.smallest_diameter;
  m.small_spheres = static_cast<long>(plan.small.few_cells);
  m.small_spheres_volume_share = plan.small.solid_share;
  return m;
}

}  // namespace

json box_json(const CaseInfo& c) {
  json box = {{"lo", c.box_lo}, {"hi", c.box_hi}, {"volume", c.box_volume}, {"z_faces", c.z_periodic ? "periodic" : "mirror"}};
  if (const auto& f = c.face_clearance)
    box["face_clearance"] = {{"x", optional_number((*f)[0])}, {"y", optional_number((*f)[1])}, {"z", optional_number((*f)[2])},
                             {"tiling_gap", optional_number((*f)[3])}, {"surface_cells", optional_number(c.face_clearance_cells)}};
  return box;
}

json contacts_json(const CaseInfo& c) {
  return {{"treatment", c.contacts},
          {"change", c.contact_change},
          {"pairs", c.contact_pairs},
          {"solid_volume_packed", c.solid_volume_packed},
          {"solid_volume_treated", c.solid_volume_treated},
          {"solid_volume_change", c.solid_volume_packed > 0 ? c.solid_volume_treated / c.solid_volume_packed - 1 : 0.0}};
}

json to_json(const CaseInfo& c) {
  json j;
  write_facts(j, c.facts);
  j["box"] = box_json(c);
  j["diameter"] = c.diameter;
  j["fluid"] = {{"viscosity", c.viscosity}, {"density", c.density}, {"nu", c.nu()}};
  j["regime"] = c.regime;
  j["reynolds"] = c.reynolds;
  j["superficial_velocity"] = c.superficial_velocity;
  if (c.tolerance) j["tolerance"] = *c.tolerance;
  j["max_iterations"] = c.max_iterations;
  j["runs"] = json::array();
  for (const auto& r : c.runs) j["runs"].push_back({{"folder", r.folder}, {"direction", r.direction}, {"ubar", r.ubar}});
  j["mesh"] = mesh_json(c.mesh);
  if (c.coarse) j["extrapolation"] = {{"folder", "coarse"}, {"mesh", mesh_json(*c.coarse)}, {"order", c.extrapolation_order}};
  j["spheres"] = {{"tile", c.spheres[0]}, {"in_surface", c.spheres[1]}, {"bridges", c.spheres[2]}};
  j["contacts"] = contacts_json(c);
  j["porosity"] = {{"box_packed", c.porosity_packed}, {"box_treated", c.porosity_treated}};
  return j;
}

CaseInfo case_info_from_json(const json& j) {
  CaseInfo c;
  c.facts = read_facts(j);
  const auto& box = j.at("box");
  c.box_lo = box.value("lo", c.box_lo);
  c.box_hi = box.value("hi", c.box_hi);
  c.box_volume = box.at("volume");
  c.z_periodic = box.value("z_faces", std::string("periodic")) != "mirror";  // cases written before z_faces are periodic
  if (box.contains("face_clearance")) {
    const auto& f = box["face_clearance"];
    c.face_clearance = std::array<std::optional<double>, 4>{number_or_none(f, "x"), number_or_none(f, "y"), number_or_none(f, "z"),
                                                            number_or_none(f, "tiling_gap")};
    c.face_clearance_cells = number_or_none(f, "surface_cells");
  }
  c.diameter = j.at("diameter");
  c.viscosity = j.at("fluid").at("viscosity");
  c.density = j.at("fluid").at("density");
  c.regime = j.at("regime");
  c.reynolds = j.value("reynolds", 0.0);
  c.superficial_velocity = j.value("superficial_velocity", 0.0);
  c.tolerance = number_or_none(j, "tolerance");
  c.max_iterations = j.value("max_iterations", 0);
  for (const auto& r : j.at("runs")) c.runs.push_back({r.at("folder"), r.at("direction"), r.value("ubar", 0.0)});
  c.mesh = mesh_from_json(j.at("mesh"));
  if (j.contains("extrapolation")) {
    const auto& e = j["extrapolation"];
    c.coarse = mesh_from_json(e.at("mesh"));
    c.extrapolation_order = e.value("order", 2);  // cases written before the order was recorded used 2
  }
  if (j.contains("spheres")) {
    const auto& s = j["spheres"];
    c.spheres = {s.at("tile"), s.value("in_surface", std::size_t{0}), s.value("bridges", std::size_t{0})};
  }
  const auto& ct = j.at("contacts");
  c.contacts = ct.at("treatment");
  c.contact_change = ct.value("change", 0.0);
  c.contact_pairs = ct.value("pairs", std::size_t{0});
  c.solid_volume_packed = ct.value("solid_volume_packed", 0.0);
  c.solid_volume_treated = ct.value("solid_volume_treated", 0.0);
  c.porosity_packed = j.at("porosity").at("box_packed");
  c.porosity_treated = j.at("porosity").at("box_treated");
  return c;
}

json to_json(const SampleSetInfo& s) {
  json j;
  write_facts(j, s.facts);
  j["samples"] = s.samples;
  j["flow"] = {{"directions", s.directions}, {"tolerance", s.tolerance}};
  return j;
}

SampleSetInfo sample_set_info_from_json(const json& j) {
  SampleSetInfo s;
  s.facts = read_facts(j);
  s.samples = j.at("samples").get<std::vector<std::string>>();
  if (j.contains("flow")) s.directions = j["flow"].value("directions", std::size_t{1}), s.tolerance = j["flow"].value("tolerance", 0.0);
  return s;
}

CaseInfo case_info(const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface, const FlowSpec& flow, const CaseFacts& facts,
                   const meshing::MeshPlan* coarse) {
  CaseInfo c;
  c.facts = facts;
  c.box_lo = {plan.box.lo.x(), plan.box.lo.y(), plan.box.lo.z()};
  c.box_hi = {plan.box.hi.x(), plan.box.hi.y(), plan.box.hi.z()};
  c.box_volume = plan.box.volume();
  c.z_periodic = plan.box.z_periodic;
  if (const auto& f = plan.face_clearance) {
    c.face_clearance = std::array<std::optional<double>, 4>{finite(f->faces[0]), finite(f->faces[1]), finite(f->faces[2]), finite(f->tiling_gap)};
    c.face_clearance_cells = finite(f->overall() / plan.surface_cell);
  }
  c.diameter = plan.diameter;
  c.viscosity = flow.viscosity;
  c.density = flow.density;
  c.regime = flow.creeping() ? "creeping" : "inertial";
  // The velocity that gives the Reynolds number asked for: U_s = Re mu / (rho D), and meanVelocityForce
  // holds the mean over the fluid, U_s / porosity.
  c.reynolds = flow.run_reynolds();
  c.superficial_velocity = c.reynolds * flow.viscosity / (flow.density * plan.diameter);
  c.tolerance = flow.tolerance;
  c.max_iterations = flow.max_iterations;
  static constexpr const char* kAxes[] = {"x", "y", "z"};
  for (std::size_t k = 0; k < flow.directions.size(); ++k)
    c.runs.push_back({run_folder(flow, k), kAxes[flow.directions[k]], c.superficial_velocity / plan.porosity_treated()});
  c.mesh = mesh_info(plan);
  c.mesh.triangles = static_cast<long>(surface.triangles.size());
  if (coarse) c.coarse = mesh_info(*coarse), c.extrapolation_order = flow.extrapolation_order;
  c.spheres = {plan.tile.spheres.size(), plan.spheres.size(), plan.bridges.size()};
  c.contacts = meshing::to_string(plan.spec.contacts);
  c.contact_change = plan.spec.contacts == meshing::ContactTreatment::exact ? 0.0 : plan.spec.contact_change;
  c.contact_pairs = plan.tile.contacts;
  c.solid_volume_packed = plan.tile.solid_volume_packed;
  c.solid_volume_treated = plan.tile.solid_volume_treated;
  c.porosity_packed = plan.porosity_packed();
  c.porosity_treated = plan.porosity_treated();
  return c;
}

}  // namespace porepack::foam_cases
