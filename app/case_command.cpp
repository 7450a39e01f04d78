#include <cstdio>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "foam_cases/case_report.hpp"
#include "foam_cases/permeability.hpp"
#include "io/output_dir.hpp"
#include "io/surface_files.hpp"

namespace porepack::app {
namespace fs = std::filesystem;

bool can_reuse(const fs::path& dir, const std::string& resolved_toml, bool reuse, bool packing_only) {
  if (!reuse || !io::made_from_scene(dir, resolved_toml, packing_only ? std::vector<std::string>{"mesh", "flow"} : std::vector<std::string>{}))
    return false;
  fmt::print("porepack: {} was made from the same scene: reused (--reuse)\n", dir.string());
  return true;
}

PlannedCase plan_for(const MeshOptions& opt) {
  PlannedCase p{io::load_packing_to_mesh(opt.input, opt.scene, opt.overrides), {}, {}};
  p.plan = foam_cases::plan_case(p.loaded.scene, p.loaded.packing, p.loaded.csv);
  for (const auto& w : p.plan.warnings) fmt::print(stderr, "warning: {}\n", w);
  p.scene_toml = scene::to_toml(p.plan.scene, {fmt::format("meshed from {}", p.loaded.csv.string())});
  return p;
}

namespace {

// The folder of each box under the output: the output itself for one box, sample_<i>/ for [flow] samples.
fs::path box_folder(const fs::path& root, const PlannedCase& planned, std::size_t i) {
  return planned.plan.boxes.size() == 1 ? root : root / foam_cases::sample_folder(i);
}

// The heading of box i's summary where there are several, and its surface's summary.
void print_box(const PlannedCase& planned, std::size_t i, const meshing::TriangleSurface& surface) {
  if (planned.plan.boxes.size() > 1) fmt::print("box {} of {} ({}/):\n", i + 1, planned.plan.boxes.size(), foam_cases::sample_folder(i));
  print_lines(foam_cases::box_lines(planned.plan.boxes[i].plan, surface), stdout);
}

// The output of `porepack mesh` or `case`, or none if --reuse keeps the one there; checked before any work.
std::optional<io::OutputDir> open_output(const MeshOptions& opt, const PlannedCase& planned) {
  if (can_reuse(opt.output, planned.scene_toml, opt.reuse)) {
    print_lines(foam_cases::plan_warnings(planned.plan), stderr);  // still true of the output kept
    return std::nullopt;
  }
  foam_cases::check_fits_machine(planned.plan, common::physical_memory_bytes(), opt.cluster);
  return std::optional<io::OutputDir>(std::in_place, opt.output, opt.force, std::vector<fs::path>{opt.input, opt.scene});
}

}  // namespace

int run_mesh(const MeshOptions& opt) {
  fmt::print("porepack mesh {} -> {}\n", opt.input.string(), opt.output.string());
  return run_mesh(opt, plan_for(opt));
}

int run_mesh(const MeshOptions& opt, const PlannedCase& planned) {
  common::Stopwatch clock;
  auto out = open_output(opt, planned);
  if (!out) return 0;
  const bool ascii = planned.plan.scene.mesh.stl == "ascii";
  for (std::size_t i = 0; i < planned.plan.boxes.size(); ++i) {
    const auto surface = meshing::build_surface(planned.plan.boxes[i].plan);
    print_box(planned, i, surface);
    const fs::path dir = box_folder(out->path(), planned, i);
    fs::create_directories(dir);
    io::write_stl(dir / "spheres.stl", surface, "spheres", ascii);
    io::write_surface_vtp(dir / "spheres.vtp", surface);
  }
  print_lines(foam_cases::plan_warnings(planned.plan), stderr);
  common::write_file(out->path() / "scene.toml", planned.scene_toml);
  out->commit();
  const char* each = planned.plan.boxes.size() > 1 ? "sample_*/" : "";
  fmt::print("wrote {}/{{{}spheres.stl, {}spheres.vtp, scene.toml}} in {:.2f} s\n", out->target().string(), each, each, clock.seconds());
  return 0;
}

int run_case(const MeshOptions& opt) {
  fmt::print("porepack case {} -> {}\n", opt.input.string(), opt.output.string());
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  return run_case(opt, plan_for(opt));
}

int run_case(const MeshOptions& opt, const PlannedCase& planned) {
  common::Stopwatch clock;
  auto out = open_output(opt, planned);
  if (!out) return 0;
  const auto& plan = planned.plan;
  const bool several = plan.boxes.size() > 1;
  if (several)
    fmt::print("  {} disjoint boxes of the packing's bulk window, one above the other ([flow] samples): each is a case of its own, and "
               "porepack permeability gives their mean k and its standard error\n",
               plan.boxes.size());
  std::vector<std::string> folders;
  for (std::size_t i = 0; i < plan.boxes.size(); ++i) {
    const auto& b = plan.boxes[i];
    const auto surface = meshing::build_surface(b.plan);
    print_box(planned, i, surface);
    print_lines(foam_cases::flow_lines(plan, i), stdout);
    const fs::path dir = box_folder(out->path(), planned, i);
    fs::create_directories(dir);
    foam_cases::write_case(dir, b.plan, surface, plan.flow, plan.scene.mesh.stl == "ascii", planned.scene_toml, b.facts.dump(),
                           b.coarse_or_null());
    if (several) folders.push_back(foam_cases::sample_folder(i));
  }
  print_lines(foam_cases::cost_lines(plan), stdout);
  print_lines(foam_cases::cost_warnings(plan, common::physical_memory_bytes()), stderr);
  print_lines(foam_cases::plan_warnings(plan), stderr);
  if (several) foam_cases::write_sample_set(out->path(), folders, plan.flow, planned.scene_toml, plan.facts);
  out->declare_derived(foam_cases::allrun_products(plan.flow, plan.boxes.front().coarse.has_value(), folders));
  out->commit();
  fmt::print("wrote the OpenFOAM case {} in {:.2f} s; run it with\n  (cd {} && ./Allrun [-np N]) && porepack permeability {}\n",
             out->target().string(), clock.seconds(), out->target().string(), out->target().string());
  return 0;
}

int run_permeability(const PermeabilityOptions& opt) {
  // Every results.json to be written is refused before anything is read, unless --force.
  const auto folders = foam_cases::sample_folders(opt.case_dir);
  std::vector<fs::path> targets{opt.case_dir / "results.json"};
  for (const auto& f : folders) targets.push_back(opt.case_dir / f / "results.json");
  for (const auto& file : targets)
    if (!opt.force && fs::exists(file)) throw common::InputError(fmt::format("'{}' exists; give --force to replace it", file.string()));
  if (folders.empty()) {
    const auto r = foam_cases::permeability_results(opt.case_dir);
    common::write_file_atomically(targets[0], foam_cases::results_text(r));
    print_lines(foam_cases::summary_lines(r), stdout);
    fmt::print("wrote {}\n", targets[0].string());
    print_lines(foam_cases::notes(r), stderr);  // after the summary, also when both go to one log
    return 0;
  }
  std::vector<foam_cases::PermeabilityResult> boxes;
  for (const auto& f : folders) boxes.push_back(foam_cases::permeability_results(opt.case_dir / f));  // all read before any is written
  for (std::size_t i = 0; i < folders.size(); ++i) common::write_file_atomically(targets[i + 1], foam_cases::results_text(boxes[i]));
  const auto set = foam_cases::sample_set_results(opt.case_dir, folders, boxes);
  common::write_file_atomically(targets[0], foam_cases::results_text(set));
  print_lines(foam_cases::summary_lines(set), stdout);
  fmt::print("wrote {} and each box's results.json\n", targets[0].string());
  std::fflush(stdout);
  for (const auto& w : set.warnings) fmt::print(stderr, "warning: {}\n", w);
  return 0;
}

}  // namespace porepack::app
