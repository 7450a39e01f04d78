#include "foam_cases/case_writer.hpp"

#include "foam_cases/case_info.hpp"

#include <cerrno>
#include <fnmatch.h>
#include <cmath>
#include <cstring>
#include <fstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "io/surface_files.hpp"
#include "foam_cases/templates.hpp"  // generated from foam_cases/templates/ (CMakeLists.txt)

namespace porepack::foam_cases {
namespace fs = std::filesystem;
namespace {

using meshing::Vec3;
constexpr const char* kAxes[] = {"x", "y", "z"};
// The divergence guard of controlDict: a run whose initial p residual is still above this at this
// iteration or later is stopped (the slowest converging run measured needed 196 iterations to 1e-5;
// the diverging ones were at 0.5 to 0.9 by then).
constexpr double kDivergedResidual = 1e-2;
constexpr int kDivergenceCheckFrom = 200;

void write_text(const fs::path& file, const std::string& text, bool executable = false) {
  fs::create_directories(file.parent_path());
  common::write_file(file, text, executable);
}

// A template of foam_cases/templates/ with every {{name}} replaced by its value. A name the template lacks, or a
// placeholder left without a value, is a bug of porepack's.
std::string fill(std::string_view text, const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out(text);
  for (const auto& [name, value] : values) {
    const std::string key = "{{" + name + "}}";
    std::size_t at = out.find(key);
    if (at == std::string::npos) throw common::InternalError(fmt::format("a case template lacks {}", key));
    for (; at != std::string::npos; at = out.find(key, at + value.size())) out.replace(at, key.size(), value);
  }
  if (const auto left = out.find("{{"); left != std::string::npos)
    throw common::InternalError(fmt::format("a case template's placeholder has no value: {}", out.substr(left, 32)));
  return out;
}

std::string vec(const Vec3& v) { return fmt::format("({:.12g} {:.12g} {:.12g})", v.x(), v.y(), v.z()); }
std::string number(double v) { return fmt::format("{:.12g}", v); }

std::string block_mesh_dict(const meshing::MeshPlan& plan) {
  const Vec3& a = plan.box.lo;
  const Vec3& b = plan.box.hi;
  return fill(templates::system_blockMeshDict,
              {{"x0", number(a.x())}, {"y0", number(a.y())}, {"z0", number(a.z())}, {"x1", number(b.x())}, {"y1", number(b.y())},
               {"z1", number(b.z())}, {"nx", std::to_string(plan.cells[0])}, {"ny", std::to_string(plan.cells[1])},
               {"nz", std::to_string(plan.cells[2])}});
}

// Couples the faces of the box once snappyHexMesh has meshed it with plain patches: cyclicAMI, since
// the two sides of a pair no longer match face for face (docs/meshing.md, "Meshing on MPI ranks").
// Mirror z faces become `symmetry` patches: snapping moves some of their points off the plane, and
// `symmetryPlane` assumes one normal for the whole patch.
std::string create_patch_dict(const meshing::MeshPlan& plan) {
  std::string patches;
  const Vec3 size = plan.box.size();
  if (!plan.box.z_periodic)
    for (const char* side : {"min", "max"})
      patches += fmt::format("    {{\n        name z_{0};\n        patchInfo\n        {{\n            type symmetry;\n        }}\n"
                             "        constructFrom patches;\n        patches (z_{0}_open);\n    }}\n",
                             side);
  for (int a = 0; a < (plan.box.z_periodic ? 3 : 2); ++a) {
    Vec3 sep = Vec3::Zero();
    sep[a] = size[a];
    for (const auto& [self, other, sign] : {std::tuple{"min", "max", 1.0}, std::tuple{"max", "min", -1.0}})
      patches += fmt::format(
          "    {{\n        name {0}_{1};\n        patchInfo\n        {{\n            type cyclicAMI;\n            neighbourPatch {0}_{2};\n"
          "            transform translational;\n            separationVector {3};\n            method partialFaceAreaWeightAMI;\n"
          "            lowWeightCorrection 0.2;\n        }}\n        constructFrom patches;\n        patches ({0}_{1}_open);\n    }}\n",
          kAxes[a], self, other, vec(sign * sep));
  }
  return fill(templates::system_createPatchDict, {{"patches", patches}});
}

std::string snappy_dict(const meshing::MeshPlan& plan) {
  const double h = plan.surface_cell;
  return fill(templates::system_snappyHexMeshDict,
              {{"level", std::to_string(plan.spec.refinement)}, {"clearance", fmt::format("{:.4g}", plan.clearance)},
               {"clearance_cells", fmt::format("{:.3g}", plan.clearance / h)}, {"location", vec(plan.location)},
               {"min_vol", fmt::format("{:.6g}", 1e-8 * h * h * h)}, {"snap_iterations", std::to_string(plan.spec.snap_iterations)}});
}

std::string control_dict(const FlowSpec& flow) {
  return fill(templates::system_controlDict, {{"max_iterations", std::to_string(flow.max_iterations)},
                                              {"diverged_residual", fmt::format("{:g}", kDivergedResidual)},
                                              {"check_from", std::to_string(kDivergenceCheckFrom)}});
}

std::string fv_schemes(const FlowSpec& flow) {
  return fill(templates::system_fvSchemes,
              {{"div_phi_U", flow.creeping() ? "// Creeping flow: convection is O(Re) of diffusion here; central differences cost least.\n"
                                               "    div(phi,U) bounded Gauss linear;"
                                             : "// Re asked for: inertia matters; second-order upwind keeps it bounded.\n"
                                               "    div(phi,U) bounded Gauss linearUpwind grad(U);"}});
}

std::string fv_solution(const FlowSpec& flow) {
  return fill(templates::system_fvSolution, {{"tolerance", fmt::format("{:g}", flow.tolerance)}});
}

std::string fv_options(const Vec3& ubar) { return fill(templates::constant_fvOptions, {{"ubar", vec(ubar)}}); }

std::string transport(const FlowSpec& flow) {
  return fill(templates::constant_transportProperties, {{"viscosity", fmt::format("{:g}", flow.viscosity)},
                                                        {"density", fmt::format("{:g}", flow.density)},
                                                        {"nu", fmt::format("{:.12g}", flow.nu())}});
}

std::string allrun(const FlowSpec& flow, bool coarse) {
  std::string flows = fmt::format("\nif [[ $PHASE != mesh ]]; then\n  # Flow along {}.\n  runFlow\n", kAxes[flow.directions[0]]);
  for (std::size_t k = 1; k < flow.directions.size(); ++k) {
    flows += fmt::format(
        "\n  # Flow along {0}, on the same mesh.\n"
        "  (cd {1} && . ../run_functions && linkMesh .. && runFlow) || exit $?\n",
        kAxes[flow.directions[k]], run_folder(flow, k));
  }
  flows += "fi\n";
  const std::string coarse_run =
      coarse ? "\n# The same box meshed half as finely, for the extrapolation of k to h -> 0 (porepack permeability).\n"
               "(cd coarse && . ../run_functions &&\n"
               " if [[ $PHASE != solve ]]; then\n"
               "   mkdir -p constant && ln -sfn ../../constant/triSurface constant/triSurface && meshPore\n"
               " else\n"
               "   requireMesh\n"
               " fi &&\n"
               " if [[ $PHASE != mesh ]]; then runFlow; fi) || exit $?\n"
             : "";
  return fill(templates::Allrun, {{"flows", flows}, {"coarse", coarse_run}});
}

std::string allclean(const FlowSpec& flow, bool coarse) {
  std::string runs;
  // The runs along y and z only link the mesh: all they hold is flow.
  for (std::size_t k = 1; k < flow.directions.size(); ++k) runs += fmt::format("(cd {} && clean)\n", run_folder(flow, k));
  const std::string coarse_clean =
      coarse ? "if [[ $ONLY == all ]]; then (cd coarse && clean && rm -f constant/triSurface); else (cd coarse && cleanFlow); fi\n" : "";
  return fill(templates::Allclean, {{"runs", runs}, {"coarse", coarse_clean}});
}

}  // namespace

std::string sample_folder(std::size_t i) { return fmt::format("sample_{}", i + 1); }

std::vector<std::string> mesh_products(bool coarse) {
  std::vector<std::string> out;
  for (const std::string f : {"", "coarse/"}) {
    if (!f.empty() && !coarse) continue;
    // processor*/ as a whole: the flow's fields in it are removed by runFlow before it runs again.
    for (const char* p : {"processor[0-9]*", "constant/polyMesh", "log.surfaceCheck", "log.blockMesh", "log.decomposePar.mesh",
                          "log.snappyHexMesh", "log.createPatch", "log.checkMesh", "log.checkMesh.cut", "log.topoSet", "log.subsetMesh"})
      out.push_back(f + p);
  }
  if (coarse) out.push_back("coarse/constant/triSurface");  // the link to the root's surface
  return out;
}

void move_mesh(const fs::path& from, const fs::path& to, bool coarse) {
  for (const auto& pattern : mesh_products(coarse)) {
    const fs::path rel(pattern);
    const fs::path dir = from / rel.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    const std::string name = rel.filename().string();
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string found = entry.path().filename().string();
      if (fnmatch(name.c_str(), found.c_str(), 0) != 0) continue;
      const fs::path target = to / rel.parent_path() / found;
      if (fs::exists(fs::symlink_status(target)))
        throw common::InternalError(fmt::format("cannot keep the mesh of '{}': '{}' exists", from.string(), target.string()));
      fs::create_directories(target.parent_path());
      fs::rename(entry.path(), target);
    }
  }
}

std::vector<std::string> allrun_products(const FlowSpec& flow, bool coarse, const std::vector<std::string>& samples) {
  if (!samples.empty()) {
    std::vector<std::string> out = {"results.json", ".results.json.tmp"};
    for (const auto& s : samples) {
      out.push_back(s + "/log.Allrun");
      out.push_back(s + "/log.Allrun.running");
      for (const auto& p : allrun_products(flow, coarse)) out.push_back(s + "/" + p);
    }
    return out;
  }
  std::vector<std::string> folders;
  for (std::size_t k = 0; k < flow.directions.size(); ++k) folders.push_back(k == 0 ? std::string() : run_folder(flow, k) + "/");
  if (coarse) folders.push_back("coarse/");
  std::vector<std::string> out = {"results.json", ".results.json.tmp"};
  if (coarse) out.push_back("coarse/constant/triSurface");  // Allrun's link to the root's surface
  // Narrow on purpose: what a user adds beside them (log.notes, postProcessing/plots, processor_notes.txt) is refused.
  for (const auto& f : folders)
    for (const char* p : {"0", "#", "processor[0-9]*", "postProcessing/flowRate", "postProcessing/divergence", "constant/polyMesh",
                          "constant/triSurface/spheres.vtp", "system/fvSolution.retry", "log.surfaceCheck", "log.blockMesh",
                          "log.decomposePar*", "log.snappyHexMesh", "log.createPatch", "log.checkMesh*", "log.topoSet*", "log.subsetMesh",
                          "log.simpleFoam*", "log.reconstructPar*"})
      out.push_back(f + p);
  return out;
}

std::string run_folder(const FlowSpec& flow, std::size_t k) {
  return k == 0 ? std::string(".") : fmt::format("flow_{}", kAxes[flow.directions.at(k)]);
}

namespace {

void write_flow_files(const fs::path& run, const FlowSpec& flow, const Vec3& ubar) {
  write_text(run / "system/controlDict", control_dict(flow));
  write_text(run / "system/fvSchemes", fv_schemes(flow));
  write_text(run / "system/fvSolution", fv_solution(flow));
  // What fvSolution.retry changes: plain SIMPLE, under-relaxed. On a mesh with skewed faces where SIMPLEC
  // oscillated (residuals flat at 0.5), it converged in 53 iterations (docs/flow.md).
  write_text(run / "system/fvSolution.simple", std::string(templates::system_fvSolution_simple));
  write_text(run / "system/decomposeParDict", std::string(templates::system_decomposeParDict));
  write_text(run / "constant/transportProperties", transport(flow));
  write_text(run / "constant/turbulenceProperties", std::string(templates::constant_turbulenceProperties));
  write_text(run / "constant/fvOptions", fv_options(ubar));
  write_text(run / "0.orig/U", std::string(templates::_0_orig_U));
  write_text(run / "0.orig/p", std::string(templates::_0_orig_p));
}


}  // namespace

void write_case(const fs::path& dir, const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface, const FlowSpec& flow,
                bool ascii_stl, const std::string& scene_toml, const CaseFacts& facts, const meshing::MeshPlan* coarse) {
  const auto info = case_info(plan, surface, flow, facts, coarse);
  const double re = info.reynolds;

  for (std::size_t k = 0; k < flow.directions.size(); ++k) {
    const int axis = flow.directions[k];
    Vec3 ubar = Vec3::Zero();
    ubar[axis] = info.runs[k].ubar;
    write_flow_files(dir / run_folder(flow, k), flow, ubar);
    if (k == 0 && coarse) {
      write_flow_files(dir / "coarse", flow, ubar);
      write_text(dir / "coarse/system/blockMeshDict", block_mesh_dict(*coarse));
      write_text(dir / "coarse/system/snappyHexMeshDict", snappy_dict(*coarse));
      write_text(dir / "coarse/system/topoSetDict.cut", std::string(templates::system_topoSetDict_cut));
      write_text(dir / "coarse/system/createPatchDict", create_patch_dict(*coarse));
    }
  }
  write_text(dir / "system/blockMeshDict", block_mesh_dict(plan));
  write_text(dir / "system/snappyHexMeshDict", snappy_dict(plan));
  write_text(dir / "system/topoSetDict.cut", std::string(templates::system_topoSetDict_cut));
  write_text(dir / "system/createPatchDict", create_patch_dict(plan));
  fs::create_directories(dir / "constant/triSurface");
  io::write_stl(dir / "constant/triSurface/spheres.stl", surface, "spheres", ascii_stl);
  io::write_surface_vtp(dir / "spheres.vtp", surface);
  write_text(dir / "run_functions", std::string(templates::run_functions));
  write_text(dir / "Allrun", allrun(flow, coarse != nullptr), true);
  write_text(dir / "Allclean", allclean(flow, coarse != nullptr), true);
  write_text(dir / "scene.toml", scene_toml);

  write_text(dir / "case.json", to_json(info).dump(2) + "\n");
  const Vec3 size = plan.box.size();

  const std::string along = flow.directions.size() == 3 ? std::string("x (here), y (flow_y/) and z (flow_z/)")
                                                         : std::string(kAxes[flow.directions[0]]);
  std::string readme = fmt::format(
      "# OpenFOAM case written by porepack\n\n"
      "Steady {} flow (simpleFoam, SIMPLEC, laminar) through the pore space of a {:.4g} x {:.4g} x {:.4g} m box of "
      "spheres, {}, driven by `meanVelocityForce`: a uniform pressure "
      "gradient that holds the mean interstitial velocity at Ubar. No inlet or outlet.\n\n"
      "    ./Allrun [-np N]              # mesh, then simpleFoam, serially or on N MPI ranks\n"
      "                                  # (on N ranks the mesh and fields stay in processor*/: open the case in\n"
      "                                  # ParaView as a decomposed case, or reconstructParMesh -constant and\n"
      "                                  # reconstructPar -latestTime first)\n"
      "    porepack permeability .       # k from the converged run -> results.json\n"
      "    ./Allclean                    # back to what porepack wrote\n\n"
      "k = mu U_s / |grad p|: U_s is the integral of U over the fluid (function object flowRate) divided by the box "
      "volume, grad p is meanVelocityForce's gradient (kinematic, times rho). Flow along {}. Reynolds number "
      "Re = rho U_s D / mu = {:g} with D = {:.6g} m, the mean diameter of the spheres centred in the box.{}\n\n"
      "`case.json` has the numbers `porepack permeability` needs; `scene.toml` is the scene that made the case; "
      "`spheres.vtp` is the surface for ParaView.\n",
      flow.creeping() ? "creeping" : "laminar", size.x(), size.y(), size.z(),
      plan.box.z_periodic ? "periodic along every axis (three cyclicAMI pairs, coupled by createPatch after meshing)"
                          : "periodic along x and y (two cyclicAMI pairs, coupled by createPatch after meshing), its top and bottom "
                            "symmetry planes that cut the packing's spheres as they are ([mesh] z_faces = \"mirror\")",
      along, re, plan.diameter,
      coarse ? " coarse/ is the same box with cells twice as large: k is extrapolated to h -> 0 from the two." : "");
  write_text(dir / "README.md", readme);
}

void write_sample_set(const fs::path& dir, const std::vector<std::string>& samples, const FlowSpec& flow, const std::string& scene_toml,
                      const CaseFacts& facts) {
  std::string names;
  for (const auto& s : samples) names += (names.empty() ? "" : " ") + s;
  write_text(dir / "Allrun",
             fill(templates::sample_set_Allrun,
                  {{"count", std::to_string(samples.size())}, {"first", samples.front()}, {"last", samples.back()}, {"boxes", names}}),
             true);
  write_text(dir / "Allclean", fill(templates::sample_set_Allclean, {{"boxes", names}}), true);
  write_text(dir / "scene.toml", scene_toml);
  write_text(dir / "case.json", to_json(SampleSetInfo{facts, samples, flow.directions.size(), flow.tolerance}).dump(2) + "\n");
  write_text(dir / "README.md", fmt::format(
      "# OpenFOAM cases of {0} sample boxes, written by porepack\n\n"
      "{0} disjoint boxes cut from one packing's bulk window, one above the other with equal gaps ([flow] samples = {0}). "
      "Each of {1}/ to {2}/ is a complete case (its README.md says what it solves); their k are taken as independent "
      "samples of the medium's.\n\n"
      "    ./Allrun [-np N] [BOX ...]    # each box's Allrun in turn (serially or on N MPI ranks), or only the boxes named\n"
      "    porepack permeability .       # each box's results.json, and here results.json: medium.k (their mean),\n"
      "                                  # medium.k_standard_error, the 95% interval, k/D^2\n"
      "    ./Allclean                    # back to what porepack wrote\n\n"
      "A box that finished keeps its log.Allrun, and a second ./Allrun skips it. The boxes are independent: on a cluster "
      "run one job per box (`./Allrun -np 16 {1}`), then `porepack permeability .` once all are done "
      "(docs/flow.md, \"The permeability of a medium\").\n",
      samples.size(), samples.front(), samples.back()));
}

}  // namespace porepack::foam_cases
