#include "pipeline/run.hpp"

#include <algorithm>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "pipeline/case_stage.hpp"
#include "pipeline/execute.hpp"
#include "pipeline/pack_stage.hpp"

namespace porepack::pipeline {
namespace fs = std::filesystem;
namespace {

// The options of `porepack mesh` or `case` on the run's packing, written to `output` (replacing it: the plan
// has checked that porepack may).
MeshOptions on_the_packing(const RunOptions& opt, const fs::path& root, const fs::path& output) {
  return {root / kPackingFolder, opt.scene, output, opt.overrides, true, false, opt.cluster};
}

// The case of the run's packing, planned once the packing is there, and once only.
class CaseOfTheRun {
 public:
  CaseOfTheRun(const RunOptions& opt, fs::path root, const common::Log& log) : opt_(opt), root_(std::move(root)), log_(log) {}
  const PlannedCase& get() {
    if (!planned_) planned_ = plan_case_of(on_the_packing(opt_, root_, root_ / kCaseFolder), log_);
    return *planned_;
  }
  void forget() { planned_.reset(); }  // the packing is made again

 private:
  const RunOptions& opt_;
  fs::path root_;
  const common::Log& log_;
  std::optional<PlannedCase> planned_;
};

void run_stage(const RunOptions& opt, const fs::path& root, const StagePlan& p, const std::vector<StagePlan>& plan, CaseOfTheRun& planned,
               const common::Log& log) {
  const auto& stage = p.stage;
  const fs::path dir = root / stage.folder;
  const std::string np = std::to_string(opt.np);
  switch (stage.kind) {
    case StageKind::pack:
      planned.forget();
      pack({opt.scene, dir, opt.overrides, true, false}, log);
      return;
    case StageKind::surfaces: write_surfaces(on_the_packing(opt, root, dir), planned.get(), log); return;
    case StageKind::case_files:
      rewrite_case_keeping_meshes(
          root, plan, {opt.scene}, [&](const fs::path& case_dir) { write_case(on_the_packing(opt, root, case_dir), planned.get(), log); }, log);
      return;
    case StageKind::mesh:
      run_case_script(dir, {"./Allclean"}, stage.name);  // what an earlier, stopped Allrun left
      run_case_script(dir, {"./Allrun", "-np", np, "-mesh"}, stage.name);
      return;
    case StageKind::solve:
      run_case_script(dir, {"./Allclean", "-flow"}, stage.name);
      run_case_script(dir, {"./Allrun", "-np", np, "-solve"}, stage.name);
      return;
    case StageKind::permeability: write_permeability({dir, true}, log); return;
  }
}

// What the run found, whether its stages ran now or before: the packing's porosity and the permeability.
std::vector<std::string> results_lines(const RunResults& r) {
  std::vector<std::string> out;
  if (r.porosity >= 0)
    out.push_back(fmt::format("packing: {} spheres, porosity {:.5f}{}{} ({})", r.count, r.porosity, r.in_window ? " in the bulk window" : "",
                              r.coordination ? fmt::format(", coordination {:.4g}", *r.coordination) : "", r.stats.string()));
  if (!r.permeability) return out;
  if (const auto* set = std::get_if<foam_cases::SampleSetResult>(&*r.permeability)) {
    const auto& m = set->medium;
    out.push_back(fmt::format("permeability of the medium, from {} boxes: k = {:.6g} m^2 = {:.6g} darcy, standard error {:.2f}% ({})", m.samples,
                              m.k, m.k / foam_cases::kDarcy, 100 * m.k_standard_error.value_or(0) / m.k, r.results.string()));
    return out;
  }
  const auto& k = std::get<foam_cases::PermeabilityResult>(*r.permeability);
  out.push_back(fmt::format("permeability along {}: k = {:.6g} m^2 = {:.6g} darcy, k/D^2 = {:.6g} ({})", k.direction, k.k_m2,
                            k.k_m2 / foam_cases::kDarcy, k.k_m2 / (k.diameter * k.diameter), r.results.string()));
  if (k.tensor_m2)
    for (const auto& row : *k.tensor_m2) out.push_back(fmt::format("  {:12.5g} {:12.5g} {:12.5g}  (tensor, m^2)", row[0], row[1], row[2]));
  return out;
}

}  // namespace

void run(const RunOptions& opt, const common::Log& log) {
  common::Stopwatch clock;
  POREPACK_CHECK(opt.np >= 1, common::UsageError, "--np must be at least 1, got {}", opt.np);
  const auto sc = scene::load_scene(opt.scene, opt.overrides);
  const fs::path root = opt.output;
  std::error_code ec;
  if (fs::exists(root, ec) && !fs::is_directory(root, ec))
    throw common::InputError(fmt::format("-o {}: exists and is not a folder", root.string()));
  const auto stages = stages_for(sc, sc.flow_section, opt.np, POREPACK_VERSION);
  auto record = read_run_record(root / kRunRecordFile);
  record.keep_only(stages);  // a stage this scene no longer has is no longer done
  const auto plan = plan_run(stages, record, [&](const Stage& s) { return stage_complete_on_disk(root, s); }, opt.force);

  log.say(fmt::format("porepack run {} -> {}{}", opt.scene.string(), root.string(), opt.np > 1 ? fmt::format(" on {} MPI ranks", opt.np) : ""));
  if (!opt.overrides.empty()) log.say(fmt::format("  overrides: --set {}", fmt::join(opt.overrides, " --set ")));
  CaseOfTheRun planned(opt, root, log);
  std::optional<foam_cases::CaseEstimate> estimate;
  if (!plan.front().run && sc.flow_section) estimate = foam_cases::estimate_case(planned.get().plan);  // packed: the cells can be estimated
  log.say_lines(plan_lines(plan, estimate));
  const auto to_run = static_cast<std::size_t>(std::count_if(plan.begin(), plan.end(), [](const StagePlan& p) { return p.run; }));
  if (opt.dry_run) {
    log.say(fmt::format("dry run: {} of {} stages would run", to_run, plan.size()));
    return;
  }
  check_replaceable(root, plan, {opt.scene});  // before any work: porepack replaces only what it wrote
  fs::create_directories(root);
  RunLock lock(root);
  // With --cluster, a case whose meshing needs more memory than this machine has is written, not meshed here.
  const auto beyond_this_machine = [&](const StagePlan& p) {
    if (p.stage.kind != StageKind::mesh || !opt.cluster) return false;
    const auto cost = foam_cases::case_run_cost(planned.get().plan);
    const double have = common::physical_memory_bytes();
    return cost && have > 0 && cost->snappy_bytes > have;
  };
  const auto ran = execute(root, plan, record, [&](const StagePlan& p) { run_stage(opt, root, p, plan, planned, log); }, beyond_this_machine, log);
  if (ran < to_run) {
    const auto case_dir = (root / kCaseFolder).lexically_normal().string();
    log.say(fmt::format("\nporepack run: meshing {}/ needs more memory than this machine has (--cluster): the case is written; run its Allrun "
                        "with -np N on machines that have it, then porepack permeability {}/",
                        case_dir, case_dir));
    return;
  }
  log.say(fmt::format("\nporepack run: {} of {} stages ran, {} reused, in {:.1f} s; {} records them", to_run, plan.size(), plan.size() - to_run,
                      clock.seconds(), (root / kRunRecordFile).lexically_normal().string()));
  log.say_lines(results_lines(read_run_results(root, sc.flow_section)));
}

}  // namespace porepack::pipeline
