#pragma once
// `porepack run SCENE -o DIR`: every stage the scene asks for (pack; surfaces or case, mesh, solve, permeability),
// each only if what it depends on changed since the last run into DIR (stages.hpp), carried out by execute.hpp.
#include <filesystem>
#include <string>
#include <vector>

#include "common/log.hpp"

namespace porepack::pipeline {

struct RunOptions {
  std::filesystem::path scene;
  std::filesystem::path output;        ///< the run folder: packing/, surfaces/ or case/, and run.json
  std::vector<std::string> overrides;
  int np = 1;                          ///< MPI ranks of meshing and solving
  bool dry_run = false;                ///< print the plan, run nothing
  bool force = false;                  ///< run every stage, even one whose output is up to date
  bool cluster = false;                ///< write a case whose meshing needs more memory than this machine has
};

/// Plans the run (each stage run or reused, and why, with the estimated cells once packed), then runs the stages
/// that must run and says what the run folder holds at the end: the packing's porosity and the permeability.
void run(const RunOptions& options, const common::Log& log);

}  // namespace porepack::pipeline
