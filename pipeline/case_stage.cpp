#include "pipeline/case_stage.hpp"

#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "foam_cases/case_report.hpp"
#include "foam_cases/permeability.hpp"
#include "io/output_dir.hpp"
#include "io/surface_files.hpp"
#include "pipeline/pack_stage.hpp"

namespace porepack::pipeline {
namespace fs = std::filesystem;
namespace {

// The folder of each box under the output: the output itself for one box, sample_<i>/ for [flow] samples.
fs::path box_folder(const fs::path& root, const PlannedCase& planned, std::size_t i) {
  return planned.plan.boxes.size() == 1 ? root : root / foam_cases::sample_folder(i);
}

// The heading of box i's summary where there are several, and its surface's summary.
void say_box(const PlannedCase& planned, std::size_t i, const meshing::TriangleSurface& surface, const common::Log& log) {
  if (planned.plan.boxes.size() > 1) log.say(fmt::format("box {} of {} ({}/):", i + 1, planned.plan.boxes.size(), foam_cases::sample_folder(i)));
  log.say_lines(foam_cases::box_lines(planned.plan.boxes[i].plan, surface));
}

// The output of `porepack mesh` or `case`, or none if --reuse keeps the one there; checked before any work.
std::optional<io::OutputDir> open_output(const MeshOptions& opt, const PlannedCase& planned, const common::Log& log) {
  if (reuse_output(opt.output, planned.scene_toml, opt.reuse, {}, log)) {
    log.warn_lines(foam_cases::plan_warnings(planned.plan));  // still true of the output kept
    return std::nullopt;
  }
  foam_cases::check_fits_machine(planned.plan, common::physical_memory_bytes(), opt.cluster);
  return std::optional<io::OutputDir>(std::in_place, opt.output, opt.force, std::vector<fs::path>{opt.input, opt.scene});
}

}  // namespace

PlannedCase plan_case_of(const MeshOptions& opt, const common::Log& log) {
  PlannedCase p{io::load_packing_to_mesh(opt.input, opt.scene, opt.overrides), {}, {}};
  p.plan = foam_cases::plan_case(p.loaded.scene, p.loaded.packing, p.loaded.csv);
  for (const auto& w : p.plan.warnings) log.warn("warning: " + w);
  p.scene_toml = scene::to_toml(p.plan.scene, {fmt::format("meshed from {}", p.loaded.csv.string())});
  return p;
}

void mesh(const MeshOptions& opt, const common::Log& log) {
  log.say(fmt::format("porepack mesh {} -> {}", opt.input.string(), opt.output.string()));
  write_surfaces(opt, plan_case_of(opt, log), log);
}

void make_case(const MeshOptions& opt, const common::Log& log) {
  log.say(fmt::format("porepack case {} -> {}", opt.input.string(), opt.output.string()));
  if (!opt.overrides.empty()) log.say(fmt::format("  overrides: --set {}", fmt::join(opt.overrides, " --set ")));
  write_case(opt, plan_case_of(opt, log), log);
}

void write_surfaces(const MeshOptions& opt, const PlannedCase& planned, const common::Log& log) {
  common::Stopwatch clock;
  auto out = open_output(opt, planned, log);
  if (!out) return;
  const bool ascii = planned.plan.scene.mesh.stl == scene::StlFormat::ascii;
  for (std::size_t i = 0; i < planned.plan.boxes.size(); ++i) {
    const auto surface = meshing::build_surface(planned.plan.boxes[i].plan);
    say_box(planned, i, surface, log);
    const fs::path dir = box_folder(out->path(), planned, i);
    fs::create_directories(dir);
    io::write_stl(dir / "spheres.stl", surface, "spheres", ascii);
    io::write_surface_vtp(dir / "spheres.vtp", surface);
  }
  log.warn_lines(foam_cases::plan_warnings(planned.plan));
  common::write_file(out->path() / "scene.toml", planned.scene_toml);
  out->commit();
  const char* each = planned.plan.boxes.size() > 1 ? "sample_*/" : "";
  log.say(fmt::format("wrote {}/{{{}spheres.stl, {}spheres.vtp, scene.toml}} in {:.2f} s", out->target().string(), each, each, clock.seconds()));
}

void write_case(const MeshOptions& opt, const PlannedCase& planned, const common::Log& log) {
  common::Stopwatch clock;
  auto out = open_output(opt, planned, log);
  if (!out) return;
  const auto& plan = planned.plan;
  const bool several = plan.boxes.size() > 1;
  if (several)
    log.say(fmt::format("  {} disjoint boxes of the packing's bulk window, one above the other ([flow] samples): each is a case of its own, "
                        "and porepack permeability gives their mean k and its standard error",
                        plan.boxes.size()));
  std::vector<std::string> folders;
  for (std::size_t i = 0; i < plan.boxes.size(); ++i) {
    const auto& b = plan.boxes[i];
    const auto surface = meshing::build_surface(b.plan);
    say_box(planned, i, surface, log);
    log.say_lines(foam_cases::flow_lines(plan, i));
    const fs::path dir = box_folder(out->path(), planned, i);
    fs::create_directories(dir);
    foam_cases::write_case(dir, b.plan, surface, plan.flow, plan.scene.mesh.stl == scene::StlFormat::ascii, planned.scene_toml, b.facts,
                           b.coarse_or_null());
    if (several) folders.push_back(foam_cases::sample_folder(i));
  }
  log.say_lines(foam_cases::cost_lines(plan));
  log.warn_lines(foam_cases::cost_warnings(plan, common::physical_memory_bytes()));
  log.warn_lines(foam_cases::plan_warnings(plan));
  if (several) foam_cases::write_sample_set(out->path(), folders, plan.flow, planned.scene_toml, plan.facts);
  out->declare_derived(foam_cases::allrun_products(plan.flow, plan.boxes.front().coarse.has_value(), folders));
  out->commit();
  log.say(fmt::format("wrote the OpenFOAM case {} in {:.2f} s; run it with\n  (cd {} && ./Allrun [-np N]) && porepack permeability {}",
                      out->target().string(), clock.seconds(), out->target().string(), out->target().string()));
}

void write_permeability(const PermeabilityOptions& opt, const common::Log& log) {
  const auto folders = foam_cases::sample_folders(opt.case_dir);
  std::vector<fs::path> targets{opt.case_dir / "results.json"};
  for (const auto& f : folders) targets.push_back(opt.case_dir / f / "results.json");
  for (const auto& file : targets)
    if (!opt.force && fs::exists(file)) throw common::InputError(fmt::format("'{}' exists; give --force to replace it", file.string()));
  if (folders.empty()) {
    const auto r = foam_cases::permeability_results(opt.case_dir);
    common::write_file_atomically(targets[0], foam_cases::results_text(r));
    log.say_lines(foam_cases::summary_lines(r));
    log.say(fmt::format("wrote {}", targets[0].string()));
    log.warn_lines(foam_cases::notes(r));
    return;
  }
  std::vector<foam_cases::PermeabilityResult> boxes;
  for (const auto& f : folders) boxes.push_back(foam_cases::permeability_results(opt.case_dir / f));  // all read before any is written
  for (std::size_t i = 0; i < folders.size(); ++i) common::write_file_atomically(targets[i + 1], foam_cases::results_text(boxes[i]));
  const auto set = foam_cases::sample_set_results(opt.case_dir, folders, boxes);
  common::write_file_atomically(targets[0], foam_cases::results_text(set));
  log.say_lines(foam_cases::summary_lines(set));
  log.say(fmt::format("wrote {} and each box's results.json", targets[0].string()));
  for (const auto& w : set.warnings) log.warn("warning: " + w);
}

}  // namespace porepack::pipeline
