#include <algorithm>
#include <cstdio>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "pipeline/execute.hpp"

namespace porepack::app {
namespace fs = std::filesystem;
using pipeline::StageKind;

namespace {

// The options of `porepack mesh` or `case` on the run's packing, written to `output` (replacing it: the plan
// has checked that porepack may).
MeshOptions on_the_packing(const RunOptions& opt, const fs::path& root, const fs::path& output) {
  return {root / pipeline::kPackingFolder, opt.scene, output, opt.overrides, true, false, opt.cluster};
}

// The case of the run's packing, planned once the packing is there, and once only.
class CaseOfTheRun {
 public:
  CaseOfTheRun(const RunOptions& opt, fs::path root) : opt_(opt), root_(std::move(root)) {}
  const PlannedCase& get() {
    if (!planned_) planned_ = plan_for(on_the_packing(opt_, root_, root_ / pipeline::kCaseFolder));
    return *planned_;
  }
  void forget() { planned_.reset(); }  // the packing is made again

 private:
  const RunOptions& opt_;
  fs::path root_;
  std::optional<PlannedCase> planned_;
};

void run_stage(const RunOptions& opt, const fs::path& root, const pipeline::StagePlan& p, const std::vector<pipeline::StagePlan>& plan,
               CaseOfTheRun& planned, const pipeline::RunLog& log) {
  const auto& stage = p.stage;
  const fs::path dir = root / stage.folder;
  const std::string np = std::to_string(opt.np);
  switch (stage.kind) {
    case StageKind::pack:
      planned.forget();
      run_pack({opt.scene, dir, opt.overrides, true, false});
      return;
    case StageKind::surfaces: run_mesh(on_the_packing(opt, root, dir), planned.get()); return;
    case StageKind::case_files:
      pipeline::rewrite_case_keeping_meshes(
          root, plan, {opt.scene}, [&](const fs::path& case_dir) { run_case(on_the_packing(opt, root, case_dir), planned.get()); }, log);
      return;
    case StageKind::mesh:
      pipeline::run_case_script(dir, {"./Allclean"}, stage.name);  // what an earlier, stopped Allrun left
      pipeline::run_case_script(dir, {"./Allrun", "-np", np, "-mesh"}, stage.name);
      return;
    case StageKind::solve:
      pipeline::run_case_script(dir, {"./Allclean", "-flow"}, stage.name);
      pipeline::run_case_script(dir, {"./Allrun", "-np", np, "-solve"}, stage.name);
      return;
    case StageKind::permeability: run_permeability({dir, true}); return;
  }
}

// What the run found, whether its stages ran now or before: the packing's porosity and the permeability.
void print_results(const pipeline::RunResults& r) {
  if (r.porosity >= 0)
    fmt::print("packing: {} spheres, porosity {:.5f}{}{} ({})\n", r.count, r.porosity, r.in_window ? " in the bulk window" : "",
               r.coordination ? fmt::format(", coordination {:.4g}", *r.coordination) : "", r.stats.string());
  if (!r.permeability) return;
  if (const auto* set = std::get_if<foam_cases::SampleSetResult>(&*r.permeability)) {
    const auto& m = set->medium;
    fmt::print("permeability of the medium, from {} boxes: k = {:.6g} m^2 = {:.6g} darcy, standard error {:.2f}% ({})\n", m.samples, m.k,
               m.k / foam_cases::kDarcy, 100 * m.k_standard_error.value_or(0) / m.k, r.results.string());
    return;
  }
  const auto& k = std::get<foam_cases::PermeabilityResult>(*r.permeability);
  fmt::print("permeability along {}: k = {:.6g} m^2 = {:.6g} darcy, k/D^2 = {:.6g} ({})\n", k.direction, k.k_m2, k.k_m2 / foam_cases::kDarcy,
             k.k_m2 / (k.diameter * k.diameter), r.results.string());
  if (k.tensor_m2)
    for (const auto& row : *k.tensor_m2) fmt::print("  {:12.5g} {:12.5g} {:12.5g}  (tensor, m^2)\n", row[0], row[1], row[2]);
}

}  // namespace

int run_scene(const RunOptions& opt) {
  common::Stopwatch clock;
  POREPACK_CHECK(opt.np >= 1, common::UsageError, "--np must be at least 1, got {}", opt.np);
  const auto sc = scene::load_scene(opt.scene, opt.overrides);
  const fs::path root = opt.output;
  std::error_code ec;
  if (fs::exists(root, ec) && !fs::is_directory(root, ec))
    throw common::InputError(fmt::format("-o {}: exists and is not a folder", root.string()));
  const auto stages = pipeline::stages_for(sc, sc.flow_section, opt.np, POREPACK_VERSION);
  auto record = pipeline::read_run_record(root / pipeline::kRunRecordFile);
  record.keep_only(stages);  // a stage this scene no longer has is no longer done
  const auto plan =
      pipeline::plan_run(stages, record, [&](const pipeline::Stage& s) { return pipeline::stage_complete_on_disk(root, s); }, opt.force);

  fmt::print("porepack run {} -> {}{}\n", opt.scene.string(), root.string(), opt.np > 1 ? fmt::format(" on {} MPI ranks", opt.np) : "");
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  CaseOfTheRun planned(opt, root);
  std::optional<foam_cases::CaseEstimate> estimate;
  if (!plan.front().run && sc.flow_section) estimate = foam_cases::estimate_case(planned.get().plan);  // packed: the cells can be estimated
  print_lines(pipeline::plan_lines(plan, estimate), stdout);
  const auto to_run = static_cast<std::size_t>(std::count_if(plan.begin(), plan.end(), [](const auto& p) { return p.run; }));
  if (opt.dry_run) {
    fmt::print("dry run: {} of {} stages would run\n", to_run, plan.size());
    return 0;
  }
  pipeline::check_replaceable(root, plan, {opt.scene});  // before any work: porepack replaces only what it wrote
  fs::create_directories(root);
  pipeline::RunLock lock(root);
  const pipeline::RunLog log{[](const std::string& line) { print_lines({line}, stdout); },
                             [](const std::string& line) { print_lines({line}, stderr); }};
  // With --cluster, a case whose meshing needs more memory than this machine has is written, not meshed here.
  const auto beyond_this_machine = [&](const pipeline::StagePlan& p) {
    if (p.stage.kind != StageKind::mesh || !opt.cluster) return false;
    const auto cost = foam_cases::case_run_cost(planned.get().plan);
    const double have = common::physical_memory_bytes();
    return cost && have > 0 && cost->snappy_bytes > have;
  };
  const auto ran = pipeline::execute(
      root, plan, record, [&](const pipeline::StagePlan& p) { run_stage(opt, root, p, plan, planned, log); }, beyond_this_machine, log);
  if (ran < to_run) {
    const auto case_dir = (root / pipeline::kCaseFolder).lexically_normal().string();
    fmt::print("\nporepack run: meshing {}/ needs more memory than this machine has (--cluster): the case is written; run its Allrun with "
               "-np N on machines that have it, then porepack permeability {}/\n",
               case_dir, case_dir);
    return 0;
  }
  fmt::print("\nporepack run: {} of {} stages ran, {} reused, in {:.1f} s; {} records them\n", to_run, plan.size(), plan.size() - to_run,
             clock.seconds(), (root / pipeline::kRunRecordFile).lexically_normal().string());
  print_results(pipeline::read_run_results(root, sc.flow_section));
  return 0;
}

}  // namespace porepack::app
