#pragma once
// Carrying out a run's plan (stages.hpp): the stages in order, each recorded in run.json only once it finished, so
// that Ctrl-C, a kill or a failure resumes there; the case's Allrun run with a progress line; a case written again
// around the meshes it keeps; one run at a time in a run folder.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/log.hpp"
#include "foam_cases/case_report.hpp"
#include "foam_cases/results.hpp"
#include "pipeline/stages.hpp"

namespace porepack::pipeline {

/// One `porepack run` at a time in a run folder (a lock file in it, held while the object lives): a second
/// is an InputError that says which folder.
class RunLock {
 public:
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};


/// Runs `argv` (the case's Allrun or Allclean) in `dir`, its output passed through, stopped with porepack on
/// Ctrl-C; every 10 s a line on stderr says which step's log grows, and simpleFoam's iteration and p residual.
/// A failure is a common::ProgramFailed naming the stage, the command and the logs.
void run_case_script(const std::filesystem::path& dir, const std::vector<std::string>& argv, const std::string& stage);

/// Writes the run's case/ again (`write_case` writes a new case into the folder it is given) and moves into it
/// the meshes of the plan's mesh stages that are reused, so that a changed flow is solved without meshing again.
/// A case stopped half-way by a kill is replaced; `inputs` are the run's own files, which are never removed.
void rewrite_case_keeping_meshes(const std::filesystem::path& root, const std::vector<StagePlan>& plan,
                                 const std::vector<std::filesystem::path>& inputs,
                                 const std::function<void(const std::filesystem::path& case_dir)>& write_case, const common::Log& log);

/// The stages of `plan` that run, in order: `run_stage` does each; before a stage starts its record is removed
/// from run.json (in `root`), and once it finished its record is written with how long it took. `stop_before`
/// may end the run before a stage (true: the stages from there on are not run, and the record says so).
/// Returns how many stages ran.
std::size_t execute(const std::filesystem::path& root, const std::vector<StagePlan>& plan, RunRecord& record,
                    const std::function<void(const StagePlan&)>& run_stage, const std::function<bool(const StagePlan&)>& stop_before,
                    const common::Log& log);

/// The plan as `porepack run` prints it: each stage, run or reuse and why, a mesh stage's estimated cells (where
/// the packing is there to estimate them: `estimate`), and the meshing cost.
std::vector<std::string> plan_lines(const std::vector<StagePlan>& plan, const std::optional<foam_cases::CaseEstimate>& estimate);

/// What a run folder holds at its end, whether its stages ran now or before: the packing's count and porosity,
/// and the permeability.
struct RunResults {
  std::filesystem::path stats;  ///< packing/stats.json
  long count = 0;
  double porosity = -1;
  bool in_window = false;       ///< the porosity is the bulk window's
  std::optional<double> coordination;
  std::filesystem::path results;  ///< case/results.json
  std::optional<std::variant<foam_cases::PermeabilityResult, foam_cases::SampleSetResult>> permeability;
};
/// Reads them; a file that is not there is left out.
RunResults read_run_results(const std::filesystem::path& root, bool flow);

}  // namespace porepack::pipeline
