#include "pipeline/execute.hpp"

#include <algorithm>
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

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/progress.hpp"
#include "common/subprocess.hpp"
#include "foam_cases/case_writer.hpp"
#include "io/output_dir.hpp"

namespace porepack::pipeline {
namespace fs = std::filesystem;
namespace {

// Where a killed case stage left the case it was replacing (the mesh moved out of it first).
constexpr const char* kPreviousCase = ".case.previous";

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
        if (!e.path().filename().string().starts_with("log.")) continue;
        const auto t = fs::last_write_time(e.path(), ec);
        if (!ec && (newest.empty() || t > newest_time)) newest = e.path(), newest_time = t;
      }
    }
    if (newest.empty()) return;
    std::string line = fmt::format("[{}] {:.0f} s, {}", stage_, clock_.seconds(), newest.lexically_relative(dir_).string());
    if (newest.filename().string().starts_with("log.simpleFoam")) {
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

std::optional<nlohmann::json> read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

RunLock::RunLock(const fs::path& dir) {
  const fs::path file = dir / ".porepack-run.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw common::InputError(fmt::format("cannot write '{}'; is {} writable?", file.string(), dir.string()));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw common::InputError(
        fmt::format("another porepack run is writing into {} (it holds {}); wait for it, or give another -o", dir.string(), file.string()));
  }
}

RunLock::~RunLock() { ::close(fd_); }

void run_case_script(const fs::path& dir, const std::vector<std::string>& argv, const std::string& stage) {
  StepReport report(dir, stage);
  const int code = common::run_program(dir, argv, [&report] { report(); });
  if (code != 0)
    throw common::ProgramFailed(fmt::format("the {} stage: {} in {} failed with exit code {}; its steps' logs are {}/log.*", stage,
                                            fmt::join(argv, " "), dir.string(), code, dir.string()));
}

void rewrite_case_keeping_meshes(const fs::path& root, const std::vector<StagePlan>& plan, const std::vector<fs::path>& inputs,
                                 const std::function<void(const fs::path&)>& write_case, const common::Log& log) {
  const fs::path case_dir = root / kCaseFolder, previous = root / kPreviousCase;
  std::vector<const Stage*> kept;
  for (const auto& p : plan)
    if (p.stage.kind == StageKind::mesh && !p.run) kept.push_back(&p.stage);
  std::error_code ec;
  if (fs::exists(fs::symlink_status(previous, ec))) {
    // A case stage that was stopped: its old case is of no more use than any other earlier output.
    if (const auto why = io::why_not_replaceable(previous, inputs); !why.empty())
      throw common::InputError(fmt::format("{} is in the way: {}; move it away", previous.string(), why));
    fs::remove_all(previous);
  }
  const bool keep = !kept.empty() && fs::exists(case_dir, ec);
  if (keep) {
    if (const auto why = io::why_not_replaceable(case_dir, inputs); !why.empty())
      throw common::InputError(fmt::format("porepack may not replace {}: {}", case_dir.string(), why));
    fs::rename(case_dir, previous);
  }
  try {
    write_case(case_dir);
  } catch (...) {
    if (keep && !fs::exists(fs::symlink_status(case_dir, ec))) fs::rename(previous, case_dir);  // the case and its mesh, as they were
    throw;
  }
  if (!keep) return;
  for (const auto* stage : kept) {
    const fs::path rel = stage->folder.lexically_relative(kCaseFolder);
    foam_cases::move_mesh(previous / rel, case_dir / rel, stage->inputs.at("flow.extrapolate") == "true");
    log.say(fmt::format("  kept the mesh of {} (the {} stage is unchanged)", folder_text(case_dir / rel), stage->name));
  }
  if (io::why_not_replaceable(previous, inputs).empty()) fs::remove_all(previous);
  else log.warn(fmt::format("warning: the case replaced is left in {}: it holds files porepack did not write", previous.string()));
}

std::size_t execute(const fs::path& root, const std::vector<StagePlan>& plan, RunRecord& record,
                    const std::function<void(const StagePlan&)>& run_stage, const std::function<bool(const StagePlan&)>& stop_before,
                    const common::Log& log) {
  const fs::path record_file = root / kRunRecordFile;
  const auto to_run = static_cast<std::size_t>(std::count_if(plan.begin(), plan.end(), [](const StagePlan& p) { return p.run; }));
  std::size_t done = 0;
  for (const auto& p : plan) {
    if (!p.run) continue;
    common::throw_if_interrupted();
    if (stop_before(p)) break;
    ++done;
    log.say(fmt::format("\n[{}/{}] {} ({}): {}", done, to_run, p.stage.name, folder_text(root / p.stage.folder), fmt::join(p.reasons, "; ")));
    record.erase(p.stage.name);  // a stage stopped half-way has no record: the next run redoes it
    write_run_record(record_file, record);
    common::Stopwatch clock;
    run_stage(p);
    record.set({p.stage.name, p.stage.fingerprint(), p.stage.inputs, clock.seconds(), utc_now()});
    write_run_record(record_file, record);
  }
  write_run_record(record_file, record);
  return done;
}

std::vector<std::string> plan_lines(const std::vector<StagePlan>& plan, const std::optional<foam_cases::CaseEstimate>& estimate) {
  std::vector<std::string> out;
  std::size_t box = 0;
  for (const auto& p : plan) {
    std::string cells;
    if (p.stage.kind == StageKind::mesh) {
      if (!estimate) cells = " (cells estimated once packed)";
      else if (box < estimate->box_cells.size())
        cells = estimate->box_cells[box] ? fmt::format(" (about {} cells)", foam_cases::three_digits(*estimate->box_cells[box])) : " (no estimate)";
      ++box;
    }
    out.push_back(fmt::format("  {:<18} {}{}: {}", p.stage.name, p.run ? "run" : "reuse", cells, fmt::join(p.reasons, "; ")));
  }
  if (estimate && estimate->cost)
    out.push_back(fmt::format("  meshing, from the estimate: about {:.2g} GB of memory, {:.0f} s serially or {:.0f} s on 2 ranks (docs/meshing.md)",
                              estimate->cost->snappy_bytes / 1e9, estimate->cost->mesh_seconds_serial, estimate->cost->mesh_seconds_two_ranks));
  return out;
}

RunResults read_run_results(const fs::path& root, bool flow) {
  RunResults out;
  out.stats = (root / kPackingFolder / "stats.json").lexically_normal();
  if (const auto s = read_json(out.stats)) {
    out.count = s->value("count", 0L);
    out.porosity = s->value("porosity", -1.0);
    out.in_window = s->contains("porosity_window");
    if (s->contains("coordination_mean")) out.coordination = (*s)["coordination_mean"].get<double>();
  }
  out.results = (root / kCaseFolder / "results.json").lexically_normal();
  if (flow) out.permeability = foam_cases::read_results(out.results);
  return out;
}

}  // namespace porepack::pipeline
