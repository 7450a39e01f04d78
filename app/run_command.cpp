#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "common/subprocess.hpp"
#include "foam_cases/case_writer.hpp"
#include "foam_cases/results.hpp"
#include "io/output_dir.hpp"
#include "pipeline/stages.hpp"

namespace porepack::app {
namespace fs = std::filesystem;
using pipeline::StageKind;

namespace {

// Where a killed case stage left the case it was replacing (the mesh moved out of it first).
constexpr const char* kPreviousCase = ".case.previous";

// The options of `porepack mesh` or `case` on the run's packing, written to `output` (replacing it: the plan
// has checked that porepack may).
MeshOptions on_the_packing(const RunOptions& opt, const fs::path& root, const fs::path& output) {
  return {root / pipeline::kPackingFolder, opt.scene, output, opt.overrides, true, false, opt.cluster};
}

// A folder as the user reads it: "run/case/".
std::string folder_text(const fs::path& p) {
  std::string s = p.lexically_normal().string();
  return s.empty() || s.back() == '/' ? s : s + "/";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// One `porepack run` at a time in a run folder: a second would write the same stages.
class RunLock {
 public:
  explicit RunLock(const fs::path& dir) {
    const fs::path file = dir / ".porepack-run.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw common::InputError(fmt::format("cannot write '{}'; is {} writable?", file.string(), dir.string()));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw common::InputError(fmt::format("another porepack run is writing into {} (it holds {}); wait for it, or give another -o",
                                           dir.string(), file.string()));
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

// The last `bytes` of a file (a log that grows).
std::string tail_of(const fs::path& file, std::streamoff bytes) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - bytes));
  std::string out(static_cast<std::size_t>(size - in.tellg()), '\0');
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

// The text after the last `key` in `text`, up to the end of its line or a comma.
std::string after_last(const std::string& text, const std::string& key) {
  const auto at = text.rfind(key);
  if (at == std::string::npos) return {};
  const auto from = at + key.size();
  return text.substr(from, text.find_first_of(",\n", from) - from);
}

// How far a case's Allrun is, on stderr while it runs, a line every 10 s: the step whose log grows and how
// long the stage has run; simpleFoam's iteration and p residual. Whole lines, not a rewritten one: Allrun's own
// lines come in between.
class StepReport {
 public:
  StepReport(fs::path dir, std::string stage) : dir_(std::move(dir)), stage_(std::move(stage)) {}

  void operator()() {
    if (!common::Progress::globally_enabled() || clock_.seconds() - last_ < kEvery) return;
    last_ = clock_.seconds();
    std::error_code ec;
    fs::path newest;
    fs::file_time_type newest_time{};
    for (const char* sub : {"", "coarse", "flow_y", "flow_z"}) {
      const fs::path d = dir_ / sub;
      if (!fs::is_directory(d, ec)) continue;
      for (const auto& e : fs::directory_iterator(d, ec)) {
        if (e.path().filename().string().rfind("log.", 0) != 0) continue;
        const auto t = fs::last_write_time(e.path(), ec);
        if (!ec && (newest.empty() || t > newest_time)) newest = e.path(), newest_time = t;
      }
    }
    if (newest.empty()) return;
    std::string line = fmt::format("[{}] {:.0f} s, {}", stage_, clock_.seconds(), newest.lexically_relative(dir_).string());
    if (newest.filename().string().rfind("log.simpleFoam", 0) == 0) {
      const std::string tail = tail_of(newest, 16384);
      const std::string time = after_last(tail, "\nTime = ");
      const std::string p = after_last(tail, "Solving for p, Initial residual = ");
      if (!time.empty()) line += fmt::format(": iteration {}", time);
      if (!p.empty()) line += fmt::format(", p residual {:.3g}", std::strtod(p.c_str(), nullptr));
    }
    fmt::print(stderr, "{}\n", line);
    std::fflush(stderr);
  }

 private:
  static constexpr double kEvery = 10;  // seconds between lines
  fs::path dir_;
  std::string stage_;
  common::Stopwatch clock_;
  double last_ = 0;
};

// The case's Allrun or Allclean in `dir`, with porepack's output; a failure is a ProgramFailed naming the logs.
void run_script(const fs::path& dir, const std::vector<std::string>& argv, const std::string& stage) {
  StepReport report(dir, stage);
  const int code = common::run_program(dir, argv, [&report] { report(); });
  if (code != 0)
    throw common::ProgramFailed(fmt::format("the {} stage: {} in {} failed with exit code {}; its steps' logs are {}/log.*", stage,
                                            fmt::join(argv, " "), dir.string(), code, dir.string()));
}

std::string cells_text(const std::optional<double>& cells) {
  if (!cells) return "no estimate";
  const double unit = *cells >= 1000 ? std::pow(10.0, std::floor(std::log10(*cells)) - 2) : 1;
  return fmt::format("about {:.0f} cells", std::round(*cells / unit) * unit);
}

void print_plan(const std::vector<pipeline::StagePlan>& plan, const std::optional<CaseEstimate>& estimate) {
  std::size_t box = 0;
  for (const auto& p : plan) {
    std::string extra;
    if (p.stage.kind == StageKind::mesh) {
      if (estimate && box < estimate->box_cells.size()) extra = fmt::format(" ({})", cells_text(estimate->box_cells[box]));
      else if (!estimate) extra = " (cells estimated once packed)";
      ++box;
    }
    fmt::print("  {:<18} {}{}: {}\n", p.stage.name, p.run ? "run" : "reuse", extra, fmt::join(p.reasons, "; "));
  }
}

// The reused meshes of a case that is written again (its flow changed): moved into the new case.
void write_case_keeping_meshes(const RunOptions& opt, const fs::path& root, const std::vector<pipeline::StagePlan>& plan) {
  const fs::path case_dir = root / pipeline::kCaseFolder, previous = root / kPreviousCase;
  std::vector<const pipeline::Stage*> kept;
  for (const auto& p : plan)
    if (p.stage.kind == StageKind::mesh && !p.run) kept.push_back(&p.stage);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(previous, ec))) {
    // A case stage that was stopped: its old case is of no more use than any other earlier output.
    if (const auto why = io::why_not_replaceable(previous, {opt.scene}); !why.empty())
      throw common::InputError(fmt::format("{} is in the way: {}; move it away", previous.string(), why));
    fs::remove_all(previous);
  }
  const bool keep = !kept.empty() && fs::exists(case_dir, ec);
  if (keep) {
    if (const auto why = io::why_not_replaceable(case_dir, {opt.scene}); !why.empty())
      throw common::InputError(fmt::format("porepack may not replace {}: {}", case_dir.string(), why));
    fs::rename(case_dir, previous);
  }
  try {
    run_case(on_the_packing(opt, root, case_dir));
  } catch (...) {
    if (keep && !fs::exists(fs::symlink_status(case_dir, ec))) fs::rename(previous, case_dir);  // the case and its mesh, as they were
    throw;
  }
  if (!keep) return;
  for (const auto* stage : kept) {
    const fs::path rel = stage->folder.lexically_relative(pipeline::kCaseFolder);
    const bool coarse = stage->inputs.at("flow.extrapolate") == "true";
    foam_cases::move_mesh(previous / rel, case_dir / rel, coarse);
    fmt::print("  kept the mesh of {} (the {} stage is unchanged)\n", folder_text(case_dir / rel), stage->name);
  }
  if (io::why_not_replaceable(previous, {opt.scene}).empty()) fs::remove_all(previous);
  else fmt::print(stderr, "warning: the case replaced is left in {}: it holds files porepack did not write\n", previous.string());
}

void run_stage(const RunOptions& opt, const fs::path& root, const pipeline::StagePlan& p, const std::vector<pipeline::StagePlan>& plan) {
  const auto& stage = p.stage;
  const fs::path dir = root / stage.folder;
  const std::string np = std::to_string(opt.np);
  switch (stage.kind) {
    case StageKind::pack: run_pack({opt.scene, dir, opt.overrides, true, false}); return;
    case StageKind::surfaces: run_mesh(on_the_packing(opt, root, dir)); return;
    case StageKind::case_files: write_case_keeping_meshes(opt, root, plan); return;
    case StageKind::mesh:
      run_script(dir, {"./Allclean"}, stage.name);  // what an earlier, stopped Allrun left
      run_script(dir, {"./Allrun", "-np", np, "-mesh"}, stage.name);
      return;
    case StageKind::solve:
      run_script(dir, {"./Allclean", "-flow"}, stage.name);
      run_script(dir, {"./Allrun", "-np", np, "-solve"}, stage.name);
      return;
    case StageKind::permeability: run_permeability({dir, true}); return;
  }
}

std::optional<nlohmann::json> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// What the run found, whether its stages ran now or before: the packing's porosity and the permeability.
void print_results(const fs::path& root, bool flow) {
  if (const auto s = read_json(root / pipeline::kPackingFolder / "stats.json")) {
    const auto& j = *s;
    fmt::print("packing: {} spheres, porosity {:.5f}{}{} ({})\n", j.value("count", 0), j.value("porosity", -1.0),
               j.contains("porosity_window") ? " in the bulk window" : "",
               j.contains("coordination_mean") ? fmt::format(", coordination {:.4g}", j["coordination_mean"].get<double>()) : "",
               (root / pipeline::kPackingFolder / "stats.json").lexically_normal().string());
  }
  if (!flow) return;
  const fs::path file = (root / pipeline::kCaseFolder / "results.json").lexically_normal();
  const auto results = foam_cases::read_results(file);
  if (!results) return;
  if (const auto* set = std::get_if<foam_cases::SampleSetResult>(&*results)) {
    const auto& m = set->medium;
    fmt::print("permeability of the medium, from {} boxes: k = {:.6g} m^2 = {:.6g} darcy, standard error {:.2f}% ({})\n", m.samples, m.k,
               m.k / foam_cases::kDarcy, 100 * m.k_standard_error.value_or(0) / m.k, file.string());
    return;
  }
  const auto& r = std::get<foam_cases::PermeabilityResult>(*results);
  fmt::print("permeability along {}: k = {:.6g} m^2 = {:.6g} darcy, k/D^2 = {:.6g} ({})\n", r.direction, r.k_m2, r.k_m2 / foam_cases::kDarcy,
             r.k_m2 / (r.diameter * r.diameter), file.string());
  if (r.tensor_m2)
    for (const auto& row : *r.tensor_m2) fmt::print("  {:12.5g} {:12.5g} {:12.5g}  (tensor, m^2)\n", row[0], row[1], row[2]);
}

// With --cluster: a case whose meshing needs more memory than this machine has is written, not meshed here.
bool beyond_this_machine(const RunOptions& opt, const fs::path& root) {
  const auto e = estimate_case(on_the_packing(opt, root, root / pipeline::kCaseFolder));
  const double have = common::physical_memory_bytes();
  return e.cost && have > 0 && e.cost->snappy_bytes > have;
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
  const fs::path record_file = root / pipeline::kRunRecordFile;
  auto record = pipeline::read_run_record(record_file);
  for (auto it = record.stages.begin(); it != record.stages.end();)  // stages this scene no longer has
    it = std::any_of(stages.begin(), stages.end(), [&](const pipeline::Stage& s) { return s.name == it->name; }) ? it + 1
                                                                                                                : record.stages.erase(it);
  const auto plan =
      pipeline::plan_run(stages, record, [&](const pipeline::Stage& s) { return pipeline::stage_complete_on_disk(root, s); }, opt.force);

  fmt::print("porepack run {} -> {}{}\n", opt.scene.string(), root.string(), opt.np > 1 ? fmt::format(" on {} MPI ranks", opt.np) : "");
  if (!opt.overrides.empty()) fmt::print("  overrides: --set {}\n", fmt::join(opt.overrides, " --set "));
  std::optional<CaseEstimate> estimate;
  const bool packed = !plan.front().run;
  if (packed && sc.flow_section)
    estimate = estimate_case(on_the_packing(opt, root, root / pipeline::kCaseFolder));
  print_plan(plan, estimate);
  if (estimate && estimate->cost)
    fmt::print("  meshing, from the estimate: about {:.2g} GB of memory, {:.0f} s serially or {:.0f} s on 2 ranks (docs/meshing.md)\n",
               estimate->cost->snappy_bytes / 1e9, estimate->cost->mesh_seconds_serial, estimate->cost->mesh_seconds_two_ranks);
  std::size_t to_run = 0;
  for (const auto& p : plan) to_run += p.run ? 1 : 0;
  if (opt.dry_run) {
    fmt::print("dry run: {} of {} stages would run\n", to_run, plan.size());
    return 0;
  }
  // Every stage folder that will be replaced is checked before any work: porepack replaces only what it wrote.
  for (const auto& p : plan) {
    if (!p.run || (p.stage.kind != StageKind::pack && p.stage.kind != StageKind::surfaces && p.stage.kind != StageKind::case_files)) continue;
    const fs::path dir = root / p.stage.folder;
    if (fs::exists(fs::symlink_status(dir, ec)))
      if (const auto why = io::why_not_replaceable(dir, {opt.scene}); !why.empty())
        throw common::InputError(fmt::format("the {} stage would replace {}, which porepack may not: {}", p.stage.name, dir.string(), why));
  }
  fs::create_directories(root);
  RunLock lock(root);
  std::size_t done = 0;
  for (const auto& p : plan) {
    if (!p.run) continue;
    common::throw_if_interrupted();
    if (p.stage.kind == StageKind::mesh && opt.cluster && beyond_this_machine(opt, root)) {
      fmt::print("\nporepack run: meshing {} needs more memory than this machine has (--cluster): the case is written; run its "
                 "Allrun with -np N on machines that have it, then porepack permeability {}\n",
                 folder_text(root / pipeline::kCaseFolder), folder_text(root / pipeline::kCaseFolder));
      pipeline::write_run_record(record_file, record);
      return 0;
    }
    ++done;
    fmt::print("\n[{}/{}] {} ({}): {}\n", done, to_run, p.stage.name, folder_text(root / p.stage.folder),
               fmt::join(p.reasons, "; "));
    record.erase(p.stage.name);  // a stage stopped half-way has no record: the next run redoes it
    pipeline::write_run_record(record_file, record);
    common::Stopwatch stage_clock;
    run_stage(opt, root, p, plan);
    record.set({p.stage.name, p.stage.fingerprint(), p.stage.inputs, stage_clock.seconds(), utc_now()});
    pipeline::write_run_record(record_file, record);
  }
  fmt::print("\nporepack run: {} of {} stages ran, {} reused, in {:.1f} s; {} records them\n", to_run, plan.size(), plan.size() - to_run,
             clock.seconds(), record_file.lexically_normal().string());
  print_results(root, sc.flow_section);
  return 0;
}

}  // namespace porepack::app
