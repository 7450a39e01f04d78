// porepack: random packings of random-size spheres, measured. A thin binary: it parses the options and hands
// them to the libraries (pipeline/), which say what they do through a console log.
//
//   porepack run SCENE -o DIR [--np N] [--set section.key=value ...] [--dry-run] [--force] [--cluster]
//   porepack pack SCENE -o DIR [--set section.key=value ...] [--force] [--quiet]
//   porepack analyze DIR|packing.csv [--scene FILE] [-o DIR] [--set ...] [--force] [--quiet]
//   porepack slices DIR|packing.csv [--scene FILE] [-o DIR] [--every K] [--width PX] [--force]
//   porepack mesh DIR|packing.csv -o SURF [--set mesh.key=value ...] [--force] [--reuse] [--cluster]
//   porepack case DIR|packing.csv -o CASE [--set mesh.key=value --set flow.key=value ...] [--force] [--reuse] [--cluster]
//   porepack permeability CASE [--force]
//   porepack keys [SECTION]
//
// Exit codes: 0 success, 1 internal failure, 2 usage error, 3 bad input, 4 a program run for the user (OpenFOAM)
// failed, 130 interrupted.
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/log.hpp"
#include "common/progress.hpp"
#include "pipeline/case_stage.hpp"
#include "pipeline/pack_stage.hpp"
#include "pipeline/run.hpp"
#include "scene/keys.hpp"

int main(int argc, char** argv) {
  using namespace porepack;
  CLI::App cli{"porepack: random packings of random-size spheres (Yang, Miller & Turcoliver 1996), measured", "porepack"};
  cli.set_version_flag("--version", POREPACK_VERSION);
  cli.require_subcommand(1);
  bool quiet = false;
  cli.add_flag("-q,--quiet", quiet, "no progress lines on stderr");

  pipeline::RunOptions run;
  auto* run_cmd = cli.add_subcommand("run", "every stage the scene asks for, from packing to permeability; a second run redoes only "
                                            "what changed (run.json records why)");
  run_cmd->add_option("scene", run.scene, "scene file (TOML)")->required();
  run_cmd->add_option("-o,--output", run.output, "run folder: packing/, and surfaces/ ([mesh]) or case/ ([flow]), run.json")->required();
  run_cmd->add_option("--np", run.np, "MPI ranks for snappyHexMesh and simpleFoam (default 1)")->check(CLI::PositiveNumber);
  run_cmd->add_option("--set", run.overrides, "override a scene key: section.key=value (repeatable)");
  run_cmd->add_flag("--dry-run", run.dry_run, "print each stage, whether it runs or is reused and why, and the estimated cells; run nothing");
  run_cmd->add_flag("--force", run.force, "run every stage again, even those whose output is up to date");
  run_cmd->add_flag("--cluster", run.cluster, "write a case even if meshing it needs more memory than this machine has");

  pipeline::PackOptions pack;
  auto* pack_cmd = cli.add_subcommand("pack", "place the spheres of a scene and measure them");
  pack_cmd->add_option("scene", pack.scene, "scene file (TOML)")->required();
  pack_cmd->add_option("-o,--output", pack.output, "output folder (created; must not exist or be empty)")->required();
  pack_cmd->add_option("--set", pack.overrides, "override a scene key: section.key=value (repeatable)");
  pack_cmd->add_flag("--force", pack.force, "replace an existing output folder");
  pack_cmd->add_flag("--reuse", pack.reuse, "keep an existing output folder packed from the same scene");

  pipeline::AnalyzeOptions an;
  auto* an_cmd = cli.add_subcommand("analyze", "measure an existing packing (pack output folder or packing.csv)");
  an_cmd->add_option("input", an.input, "pack output folder or packing.csv")->required();
  an_cmd->add_option("--scene", an.scene, "scene for a packing.csv (default: scene.toml beside it)");
  an_cmd->add_option("-o,--output", an.output, "write stats.json and CSVs here instead of printing stats.json");
  an_cmd->add_option("--set", an.overrides, "override a scene key, e.g. analysis.margin=2 (repeatable)");
  an_cmd->add_flag("--force", an.force, "replace an existing output folder");

  pipeline::SlicesOptions sl;
  auto* sl_cmd = cli.add_subcommand("slices", "draw horizontal slices of a packing as PNG (the paper's Fig. 14)");
  sl_cmd->add_option("input", sl.input, "pack output folder or packing.csv")->required();
  sl_cmd->add_option("--scene", sl.scene, "scene for a packing.csv (default: scene.toml beside it)");
  sl_cmd->add_option("-o,--output", sl.output, "folder for the pictures (default: INPUT-slices)");
  sl_cmd->add_option("--every", sl.every, "slice spacing in largest diameters (default 2)");
  sl_cmd->add_option("--width", sl.width, "pixels across the period X (default 800)");
  sl_cmd->add_flag("--force", sl.force, "replace an existing output folder");

  pipeline::MeshOptions me;
  auto* me_cmd = cli.add_subcommand("mesh", "sphere surfaces (STL, VTP) of a sample box of a packing, periodic images included");
  pipeline::MeshOptions ca;
  auto* ca_cmd = cli.add_subcommand("case", "an OpenFOAM v1912 case that computes the permeability of a packing's pore space");
  for (auto [cmd, o] : {std::pair{me_cmd, &me}, std::pair{ca_cmd, &ca}}) {
    cmd->add_option("input", o->input, "pack output folder or packing.csv")->required();
    cmd->add_option("--scene", o->scene,
                    "scene to mesh and solve with (default: scene.toml beside the packing); its sections other than [mesh] "
                    "and [flow] must describe that packing");
    cmd->add_option("-o,--output", o->output, "output folder (created; must not exist or be empty)")->required();
    cmd->add_option("--set", o->overrides, "override a scene key, e.g. mesh.cells_per_diameter=16 (repeatable)");
    cmd->add_flag("--force", o->force, "replace an existing output folder");
    cmd->add_flag("--reuse", o->reuse, "keep an existing output folder made from the same scene");
    cmd->add_flag("--cluster", o->cluster,
                  "write it even if meshing it needs more memory than this machine has (for -np N on a cluster)");
  }
  std::string keys_section;
  auto* keys_cmd = cli.add_subcommand("keys", "the scene keys of a section (or all), with type, default, range, unit and meaning, as "
                                              "a Markdown table (docs/scene-reference.md prints them)");
  keys_cmd->add_option("section", keys_section, "domain, sizes, packing, correlation, analysis, mesh or flow (default: all)");
  pipeline::PermeabilityOptions pe;
  auto* pe_cmd = cli.add_subcommand("permeability", "the permeability of a solved case (after its Allrun) -> CASE/results.json");
  pe_cmd->add_option("case", pe.case_dir, "case folder written by `porepack case` and run")->required();
  pe_cmd->add_flag("--force", pe.force, "replace an existing results.json");

  // Where a user puts it: before the subcommand or after it (`porepack pack scene.toml -o p --quiet`).
  for (auto* cmd : {run_cmd, pack_cmd, an_cmd, sl_cmd, me_cmd, ca_cmd, pe_cmd, keys_cmd}) cmd->add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);  // prints help or the error
    return code == 0 ? 0 : 2;
  }
  common::Progress::set_globally_enabled(!quiet);
  common::install_interrupt_handlers();
  const auto log = common::console_log();
  try {
    if (*keys_cmd) log.say(scene::keys_reference(keys_section));
    else if (*run_cmd) pipeline::run(run, log);
    else if (*pack_cmd) pipeline::pack(pack, log);
    else if (*sl_cmd) pipeline::draw_slices(sl, log);
    else if (*me_cmd) pipeline::mesh(me, log);
    else if (*ca_cmd) pipeline::make_case(ca, log);
    else if (*pe_cmd) pipeline::write_permeability(pe, log);
    else pipeline::analyze(an, log);
    return 0;
  } catch (const common::Error& e) {
    fmt::print(stderr, "porepack: error: {}\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "porepack: internal error: {}\n", e.what());
    return 1;
  }
}
