#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "analysis/porosity.hpp"
#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "foam_cases/case_plan.hpp"
#include "foam_cases/case_writer.hpp"
#include "foam_cases/permeability.hpp"
#include "foam_cases/run_cost.hpp"
#include "io/output_dir.hpp"
#include "io/surface_files.hpp"
#include "meshing/mesh_plan.hpp"

namespace porepack::app {
namespace fs = std::filesystem;

namespace {
// The whole text of a file, or nothing if it cannot be opened.
std::optional<std::string> read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string scene_fingerprint(const std::string& text, const std::vector<std::string>& leave_out) {
  std::istringstream in(text);
  std::string line, out;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') skipping = std::find(leave_out.begin(), leave_out.end(), line.substr(1, line.find(']') - 1)) != leave_out.end();
    if (!skipping) out += line + "\n";
  }
  return out;
}

bool can_reuse(const fs::path& dir, const std::string& resolved_toml, bool reuse, bool packing_only) {
  if (!reuse) return false;
  const auto existing = read_text(dir / "scene.toml");
  if (!existing) return false;
  const std::vector<std::string> leave_out = packing_only ? std::vector<std::string>{"mesh", "flow"} : std::vector<std::string>{};
  if (scene_fingerprint(*existing, leave_out) != scene_fingerprint(resolved_toml, leave_out)) return false;
  fmt::print("porepack: {} was made from the same scene: reused (--reuse)\n", dir.string());
  return true;
}

namespace {

using foam_cases::BoxPlan;

struct Planned {
  LoadedPacking loaded;
  foam_cases::CasePlan plan;
  std::string scene_toml;  // the resolved scene, as the case's scene.toml echoes it
};

Planned plan_for(const MeshOptions& opt) {
  Planned p{load_packing(opt.input, opt.scene, opt.overrides), {}, {}};
  // The packing is made: a scene given with --scene, and --set, may change how it is meshed and
  // solved ([mesh], [flow]), not the packing itself.
  const fs::path made_with = p.loaded.csv.parent_path() / "scene.toml";
  if (const auto text = read_text(made_with)) {
    const std::vector<std::string> how = {"mesh", "flow", "analysis"};  // how it is meshed, solved and cut
    if (scene_fingerprint(*text, how) != scene_fingerprint(scene::to_toml(p.loaded.scene), how))
      throw common::InputError(fmt::format(
          "{}{}{} describes another packing than the one in '{}' (made with {}): only [mesh], [flow] and [analysis] may "
          "differ here; pack again to change the rest",
          opt.scene.empty() ? made_with.string() : opt.scene.string(), opt.overrides.empty() ? "" : " with --set ",
          fmt::join(opt.overrides, " --set "), p.loaded.csv.parent_path().string(), made_with.string()));
  }
  p.plan = foam_cases::plan_case(p.loaded.scene, p.loaded.packing, p.loaded.csv);
  for (const auto& w : p.plan.warnings) fmt::print(stderr, "warning: {}\n", w);
  p.scene_toml = scene::to_toml(p.plan.scene, {fmt::format("meshed from {}", p.loaded.csv.string())});
  return p;
}

// The resolution from which the cell estimate stayed close to every mesh measured (docs/cell-estimate.md).
constexpr double kEstimateCloseFrom = 16;

// How far the cell estimate was from the meshes measured at this resolution.
std::string estimate_note(const meshing::MeshPlan& plan) {
  return plan.spec.cells_per_diameter >= kEstimateCloseFrom
             ? "estimated: -4% to +8.3% of every mesh measured from 16 cells per D on, docs/cell-estimate.md"
             : "estimated: below 16 cells per D it can be far above, +38% for a random packing at 8, docs/cell-estimate.md";
}

// A count rounded to three significant digits, as an integer: an estimate's precision.
std::string three_digits(double n) {
  if (!(n >= 1000)) return fmt::format("{:.0f}", n);
  const double unit = std::pow(10.0, std::floor(std::log10(n)) - 2);
  return fmt::format("{:.0f}", std::round(n / unit) * unit);
}

void print_plan(const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface) {
  const auto size = plan.box.size();
  fmt::print("  box {:.6g} x {:.6g} x {:.6g} m from ({:.6g}, {:.6g}, {:.6g}) m, periodic along x, y and z\n", size.x(), size.y(), size.z(),
             plan.box.lo.x(), plan.box.lo.y(), plan.box.lo.z());
  if (const auto& c = plan.face_clearance)
    fmt::print("  its faces pass {:.2f}, {:.2f}, {:.2f} surface cells (x, y, z) from the nearest sphere tangent or contact; "
               "the z tiling's tightest gap is {:.2f}\n",
               c->faces[0] / plan.surface_cell, c->faces[1] / plan.surface_cell, c->faces[2] / plan.surface_cell,
               c->tiling_gap / plan.surface_cell);
  fmt::print("  {} spheres centred in the box, {} with their images; D = {:.6g} m; {} contacts ({}; solid volume {:+.3f}%)\n",
             plan.tile.spheres.size(), plan.spheres.size(), plan.diameter, plan.tile.contacts, meshing::to_string(plan.spec.contacts),
             100 * (plan.tile.solid_volume_treated / plan.tile.solid_volume_packed - 1));
  fmt::print("  background {} x {} x {} cells, refinement level {}: {:.4g} surface cells per D; {} triangles\n", plan.cells[0],
             plan.cells[1], plan.cells[2], plan.spec.refinement, plan.diameter / plan.surface_cell, surface.triangles.size());
  if (plan.estimated_cells)
    fmt::print("  snappyHexMesh will make about {} cells ({})\n", three_digits(*plan.estimated_cells), estimate_note(plan));
  else
    fmt::print("  no estimate of the cells snappyHexMesh will make at refinement level {} (measured at 0 and 1 only)\n", plan.spec.refinement);
  fmt::print("  smallest sphere d = {:.6g} m: {:.3g} surface cells across\n", plan.small.smallest_diameter,
             plan.small.smallest_diameter / plan.surface_cell);
  fmt::print("  box porosity {:.5f} as packed, {:.5f} as meshed; locationInMesh ({:.6g} {:.6g} {:.6g}), {:.2f} surface cells from a sphere\n",
             plan.porosity_packed(), plan.porosity_treated(), plan.location.x(), plan.location.y(), plan.location.z(),
             plan.clearance / plan.surface_cell);
}

// A box whose porosity is far from the packing's bulk porosity samples too few spheres, or too large
// ones, to stand for the packing: its k is that box's.
void warn_unrepresentative(const meshing::MeshPlan& plan, double bulk_porosity, bool box_z_given) {
  if (meshing::stands_for_packing(plan.porosity_packed(), bulk_porosity)) return;
  double largest = 0;
  for (const auto& s : plan.tile.spheres) largest = std::max(largest, 2 * s.radius);
  std::fflush(stdout);
  fmt::print(stderr,
             "warning: the sample box's porosity as packed, {:.4f}, is {:+.4f} off the packing's bulk porosity {:.4f} (more than "
             "{:g}): its {} spheres (up to {:.3g} m across, in a box {:.3g} m wide) do not stand for the packing, and its k is that "
             "box's (docs/meshing.md, \"A box too small for its spheres\"). {}\n",
             plan.porosity_packed(), plan.porosity_packed() - bulk_porosity, bulk_porosity, meshing::kBoxPorosityWarning,
             plan.tile.spheres.size(), largest, plan.box.size().head<2>().minCoeff(),
             box_z_given ? "[mesh] box_z is given: a height inside the bulk window, or a larger box, may stand for it better"
                         : "A larger box needs a wider [domain] size and proportionally more spheres ([packing] count), packed again");
}

// Spheres the mesh barely resolves: k from such a mesh is not the packing's, so say how many, how much
// of the solid they are, and what resolution would put them at 4 cells across. coarse/ of an
// extrapolation, with cells twice as large, is the mesh that gives them fewest.
void warn_small_spheres(const meshing::MeshPlan& plan, const meshing::MeshPlan* coarse) {
  const meshing::MeshPlan& m = coarse ? *coarse : plan;
  const auto& s = m.small;
  if (s.few_cells == 0) return;
  const double ratio = plan.spec.cells_per_diameter / m.spec.cells_per_diameter;
  const double needed = std::ceil(meshing::kFewCellsAcross * m.diameter / s.smallest_diameter * ratio);
  const std::string fix =
      needed <= scene::kMaxCellsPerDiameter
          ? fmt::format("[mesh] cells_per_diameter = {:g} or more (now {:g}) puts every sphere at {:g} cells or more{}", needed,
                        plan.spec.cells_per_diameter, meshing::kFewCellsAcross, coarse ? " in coarse/ too" : "")
          : fmt::format("no [mesh] cells_per_diameter up to {:g} puts the smallest at {:g} cells (it would take {:g}); a narrower "
                        "size distribution would",
                        scene::kMaxCellsPerDiameter, meshing::kFewCellsAcross, needed);
  std::fflush(stdout);  // after the summary, also when both go to one log
  fmt::print(stderr,
             "warning: {} of the box's {} spheres are under {:g} surface cells across on {}, the smallest {:.3g}; they hold {:.3g}% "
             "of the sphere volume. snappyHexMesh meshes such a sphere as a lump, or loses it (docs/meshing.md, \"Small spheres\"). "
             "{}; a sphere alone was still +70% off at 4 cells, +19% at 8\n",
             s.few_cells, m.tile.spheres.size(), meshing::kFewCellsAcross,
             coarse ? fmt::format("coarse/, the extrapolation's mesh at {:g} cells per D", m.spec.cells_per_diameter)
                    : std::string("this mesh"),
             s.smallest_diameter / m.surface_cell, 100 * s.solid_share, fix);
}

// A duration for a person: seconds, minutes or hours.
std::string duration(double s) {
  if (s < 120) return fmt::format("{:.0f} s", s);
  if (s < 7200) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// What the case will cost to mesh, from the cell estimate, before anything runs; a warning where it is more
// than this machine has or more than an hour.
// What meshing the boxes will cost, from the cell estimate; nothing where a mesh has no estimate.
std::optional<foam_cases::RunCost> run_cost(const std::vector<BoxPlan>& boxes) {
  std::vector<double> cells;
  for (const auto& b : boxes) {
    for (const meshing::MeshPlan* m : {&b.plan, b.coarse_or_null()}) {
      if (!m) continue;
      if (!m->estimated_cells) return std::nullopt;
      cells.push_back(*m->estimated_cells);
    }
  }
  return foam_cases::estimate_run_cost(cells);
}

// A case whose meshing needs more memory than this machine has is refused before anything is written, unless the
// user says it is for a cluster (issue 15: work beyond the machine is refused with the estimate and the key).
void refuse_beyond_this_machine(const std::vector<BoxPlan>& boxes, bool cluster) {
  const auto cost = run_cost(boxes);
  const double have = common::physical_memory_bytes();
  if (cluster || !cost || have <= 0 || cost->snappy_bytes <= have) return;
  throw common::InputError(fmt::format(
      "meshing these surfaces needs about {:.2g} GB (snappyHexMesh, from the estimate of {} cells; docs/meshing.md), more than this "
      "machine's {:.2g} GB: lower [mesh] cells_per_diameter (now {:g}; the memory goes as its cube) or the box, or give --cluster "
      "to write it for -np N ranks that have that much between them",
      cost->snappy_bytes / 1e9, three_digits(*boxes.front().plan.estimated_cells), have / 1e9, boxes.front().plan.spec.cells_per_diameter));
}

void print_cost(const std::vector<BoxPlan>& boxes) {
  const auto estimated = run_cost(boxes);
  if (!estimated) return;
  const auto& cost = *estimated;
  const double have = common::physical_memory_bytes();
  const auto& plan = boxes.front().plan;
  fmt::print("  cost, from the estimate{}: snappyHexMesh about {:.2g} GB of memory{} (N ranks share it), about {} serially or {} on "
             "2 ranks (a random packing's rate on this 2-core machine: docs/meshing.md, \"How many cells\")\n",
             boxes.size() > 1 ? fmt::format(" for the {} boxes, meshed one after another", boxes.size())
                              : boxes.front().coarse ? std::string(" with coarse/") : std::string(),
             cost.snappy_bytes / 1e9, boxes.size() > 1 ? " for the largest" : " in all", duration(cost.mesh_seconds_serial),
             duration(cost.mesh_seconds_two_ranks));
  if (have > 0 && cost.snappy_bytes > have) {
    std::fflush(stdout);
    fmt::print(stderr,
               "warning: meshing this case needs about {:.2g} GB, more than this machine's {:.2g} GB: run its Allrun with -np N where "
               "N ranks have that much between them (a cluster: docs/flow.md), or lower [mesh] cells_per_diameter (now {:g}; the memory "
               "goes as its cube) or the box\n",
               cost.snappy_bytes / 1e9, have / 1e9, plan.spec.cells_per_diameter);
  } else if (cost.mesh_seconds_two_ranks > 3600 || cost.snappy_bytes > common::kAnnouncedMemoryBytes) {
    std::fflush(stdout);
    fmt::print(stderr, "warning: a large case: meshing it takes about {:.2g} GB and {} on 2 ranks of this machine ({} serially); [mesh] "
                       "cells_per_diameter (now {:g}) sets both, as its cube{}\n",
               cost.snappy_bytes / 1e9, duration(cost.mesh_seconds_two_ranks), duration(cost.mesh_seconds_serial), plan.spec.cells_per_diameter,
               boxes.size() > 1 ? fmt::format(", and [flow] samples (now {}) the time", boxes.size()) : std::string());
  }
}

// What porepack can tell before meshing about how far the case's k will be from the packing's.
void warn_plan(const Planned& planned) {
  for (const auto& b : planned.plan.boxes) {
    warn_unrepresentative(b.plan, planned.plan.bulk_porosity, planned.loaded.scene.mesh.box_z.has_value());
    warn_small_spheres(b.plan, b.coarse_or_null());
  }
}

// The folder of each box under the output: the output itself for one box, sample_<i>/ for [flow] samples.
fs::path box_folder(const fs::path& root, const Planned& planned, std::size_t i) {
  return planned.plan.boxes.size() == 1 ? root : root / foam_cases::sample_folder(i);
}

// The heading of box i's summary where there are several.
void print_box_heading(const Planned& planned, std::size_t i) {
  if (planned.plan.boxes.size() > 1) fmt::print("box {} of {} ({}/):\n", i + 1, planned.plan.boxes.size(), foam_cases::sample_folder(i));
}

}  // namespace

CaseEstimate estimate_case(const MeshOptions& opt) {
  const auto planned = plan_for(opt);
  CaseEstimate out;
  for (const auto& b : planned.plan.boxes) {
    std::optional<double> cells = b.plan.estimated_cells;
    if (cells && b.coarse) cells = b.coarse->estimated_cells ? std::optional<double>(*cells + *b.coarse->estimated_cells) : std::nullopt;
    out.box_cells.push_back(cells);
  }
  out.cost = run_cost(planned.plan.boxes);
  return out;
}

int run_mesh(const MeshOptions& opt) {
  common::Stopwatch clock;
  fmt::print("porepack mesh {} -> {}\n", opt.input.string(), opt.output.string());
  auto planned = plan_for(opt);
  if (can_reuse(opt.output, planned.scene_toml, opt.reuse)) {
    warn_plan(planned);  // still true of the surfaces kept
    return 0;
  }
  refuse_beyond_this_machine(planned.plan.boxes, opt.cluster);  // surfaces for a mesh this machine cannot make
  io::OutputDir out(opt.output, opt.force, {opt.input, opt.scene});
  const bool ascii = planned.loaded.scene.mesh.stl == "ascii";
  for (std::size_t i = 0; i < planned.plan.boxes.size(); ++i) {
    const auto surface = meshing::build_surface(planned.plan.boxes[i].plan);
    print_box_heading(planned, i);
    print_plan(planned.plan.boxes[i].plan, surface);
    const fs::path dir = box_folder(out.path(), planned, i);
    fs::create_directories(dir);
    io::write_stl(dir / "spheres.stl", surface, "spheres", ascii);
    io::write_surface_vtp(dir / "spheres.vtp", surface);
  }
  warn_plan(planned);
  common::write_file(out.path() / "scene.toml", planned.scene_toml);
  out.commit();
  fmt::print("wrote {}/{{{}spheres.stl, {}spheres.vtp, scene.toml}} in {:.2f} s\n", out.target().string(),
             planned.plan.boxes.size() > 1 ? "sample_*/" : "", planned.plan.boxes.size() > 1 ? "sample_*/" : "", clock.seconds());
  return 0;
}

int run_case(const MeshOptions& opt) {
  common::Stopwatch clock;
  fmt::print("porepack case {} -> {}\n", opt.input.string(), opt.output.string());
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  auto planned = plan_for(opt);
  if (can_reuse(opt.output, planned.scene_toml, opt.reuse)) {
    warn_plan(planned);  // still true of the case kept
    return 0;
  }
  refuse_beyond_this_machine(planned.plan.boxes, opt.cluster);
  io::OutputDir out(opt.output, opt.force, {opt.input, opt.scene});
  const auto& sc = planned.loaded.scene;
  const auto& flow = planned.plan.flow;
  const bool several = planned.plan.boxes.size() > 1;
  if (several)
    fmt::print("  {} disjoint boxes of the packing's bulk window, one above the other ([flow] samples): each is a case of its own, and "
               "porepack permeability gives their mean k and its standard error\n",
               planned.plan.boxes.size());
  std::vector<std::string> folders;
  for (std::size_t i = 0; i < planned.plan.boxes.size(); ++i) {
    const auto& b = planned.plan.boxes[i];
    const auto surface = meshing::build_surface(b.plan);
    print_box_heading(planned, i);
    print_plan(b.plan, surface);
    if (i == 0)
      fmt::print("  flow: {} along {}, Re = {:g}, accuracy \"{}\" (residuals {:g}, at most {} iterations), mu = {:g} Pa s, rho = {:g} kg/m^3\n",
                 flow.creeping() ? "creeping" : "inertial", sc.flow.tensor ? std::string("x, y and z") : sc.flow.direction,
                 flow.run_reynolds(), sc.flow.accuracy, flow.tolerance, flow.max_iterations, flow.viscosity, flow.density);
    if (b.coarse)
      fmt::print("  extrapolated: also {} x {} x {} background cells ({:.4g} per D{}) in coarse/; k is taken to h -> 0 {}\n",
                 b.coarse->cells[0], b.coarse->cells[1], b.coarse->cells[2], b.coarse->spec.cells_per_diameter,
                 b.coarse->estimated_cells
                     ? fmt::format(", about {} cells{}", three_digits(*b.coarse->estimated_cells),
                                   b.coarse->spec.cells_per_diameter < kEstimateCloseFrom ? ", an estimate that can be far above below 16 per D" : "")
                     : std::string(),
                 flow.extrapolation_order == 1 ? "linearly in h" : "as h^2");
    const fs::path dir = box_folder(out.path(), planned, i);
    fs::create_directories(dir);
    foam_cases::write_case(dir, b.plan, surface, flow, sc.mesh.stl == "ascii", planned.scene_toml, b.facts.dump(), b.coarse_or_null());
    if (several) folders.push_back(foam_cases::sample_folder(i));
  }
  print_cost(planned.plan.boxes);
  warn_plan(planned);
  if (several) foam_cases::write_sample_set(out.path(), folders, flow, planned.scene_toml, planned.plan.facts);
  out.declare_derived(foam_cases::allrun_products(flow, planned.plan.boxes.front().coarse.has_value(), folders));
  out.commit();
  fmt::print("wrote the OpenFOAM case {} in {:.2f} s; run it with\n  (cd {} && ./Allrun [-np N]) && porepack permeability {}\n",
             out.target().string(), clock.seconds(), out.target().string(), out.target().string());
  return 0;
}

namespace {

// porepack permeability on a set of sample boxes: each box's results.json, then the set's with `medium`.
// Refuses, before anything is read, results.json files an earlier call wrote, unless --force.
void refuse_existing(const std::vector<fs::path>& files, bool force) {
  if (force) return;
  for (const auto& file : files)
    if (fs::exists(file)) throw common::InputError(fmt::format("'{}' exists; give --force to replace it", file.string()));
}

int run_sample_set_permeability(const PermeabilityOptions& opt, const std::vector<std::string>& folders) {
  std::vector<fs::path> targets{opt.case_dir / "results.json"};
  for (const auto& f : folders) targets.push_back(opt.case_dir / f / "results.json");
  refuse_existing(targets, opt.force);
  std::vector<foam_cases::PermeabilityResult> boxes;
  for (const auto& f : folders) boxes.push_back(foam_cases::permeability_results(opt.case_dir / f));  // all read before any is written
  for (std::size_t i = 0; i < folders.size(); ++i) common::write_file_atomically(targets[i + 1], foam_cases::results_text(boxes[i]));
  const auto set = foam_cases::sample_set_results(opt.case_dir, folders, boxes);
  common::write_file_atomically(targets[0], foam_cases::results_text(set));
  for (const auto& line : foam_cases::summary_lines(set)) fmt::print("{}\n", line);
  fmt::print("wrote {} and each box's results.json\n", targets[0].string());
  std::fflush(stdout);
  for (const auto& w : set.warnings) fmt::print(stderr, "warning: {}\n", w);
  return 0;
}

}  // namespace

int run_permeability(const PermeabilityOptions& opt) {
  if (const auto folders = foam_cases::sample_folders(opt.case_dir); !folders.empty()) return run_sample_set_permeability(opt, folders);
  const fs::path results = opt.case_dir / "results.json";
  refuse_existing({results}, opt.force);
  const auto r = foam_cases::permeability_results(opt.case_dir);
  common::write_file_atomically(results, foam_cases::results_text(r));
  for (const auto& line : foam_cases::summary_lines(r)) fmt::print("{}\n", line);
  fmt::print("wrote {}\n", results.string());
  std::fflush(stdout);  // the notes below follow the summary, also when both go to one log
  for (const auto& note : foam_cases::notes(r)) fmt::print(stderr, "{}\n", note);
  return 0;
}

}  // namespace porepack::app
