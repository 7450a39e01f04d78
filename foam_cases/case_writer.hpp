#pragma once
// OpenFOAM v1912 case directories that compute the permeability of a sample box's pore space:
// blockMesh (a box with plain patches) + snappyHexMesh (the spheres' STL, serial or on MPI ranks) +
// createPatch (x and y coupled as cyclicAMI pairs, z as a third pair or as symmetry patches) + simpleFoam (SIMPLEC,
// laminar) driven by meanVelocityForce, so that no inlet or outlet biases the result.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>


#include "meshing/mesh_plan.hpp"

namespace porepack::foam_cases {

struct CaseFacts;  // case_info.hpp

/// The flow the scene asks for ([flow]), made absolute.
struct FlowSpec {
  std::vector<int> directions{0};   ///< axes of the runs (0 x, 1 y, 2 z); three for the tensor
  double viscosity = 1e-3;          ///< mu (Pa s)
  double density = 1000;            ///< rho (kg/m^3)
  std::optional<double> reynolds;   ///< Re = rho U_s D / mu asked for; absent: creeping flow
  double tolerance = 1e-4;          ///< initial residual of p and U at which SIMPLE stops
  int max_iterations = 6000;        ///< SIMPLE iterations at most
  int extrapolation_order = 2;      ///< with a coarse mesh: k(h) = k0 + C h^p, p this (1 or 2)

  double nu() const { return viscosity / density; }  ///< kinematic viscosity (m^2/s)
  /// Creeping flow: Re below 0.01 (or none asked for). Inertia changes k by O(Re^2) there.
  bool creeping() const { return !reynolds || *reynolds < 0.01; }
  /// The Reynolds number the run uses: the one asked for, or 1e-3 for creeping flow.
  double run_reynolds() const { return reynolds.value_or(1e-3); }
};

/// Where the runs of a case are: "." for the first direction, "flow_y", "flow_z" for the others.
std::string run_folder(const FlowSpec& flow, std::size_t k);

/// What the case's Allrun, Allclean and `porepack permeability` make in it, relative to the case
/// folder, as io::OutputDir::declare_derived patterns: the mesh, time and processor folders, logs,
/// results.json. `porepack case --force` may replace these with the case; nothing else the user put there.
/// With `samples` (the box folders of a sample set), each box's, and the set's own.
std::vector<std::string> allrun_products(const FlowSpec& flow, bool coarse, const std::vector<std::string>& samples = {});

/// The folder of box i (from 0) of a case of [flow] samples > 1: "sample_1", "sample_2", ...
std::string sample_folder(std::size_t i);

/// What `./Allrun -mesh` makes in a case (or a box of a sample set), relative to it, as glob patterns like
/// allrun_products': the mesh (constant/polyMesh, processor*/), its logs, and coarse/'s with `coarse`.
std::vector<std::string> mesh_products(bool coarse);

/// Moves every path of mesh_products(coarse) that `from` holds into `to`, a case written for the same mesh
/// (the same [mesh] keys, packing and ranks): `porepack run` rewrites a case whose flow changed and keeps its
/// mesh. A path `to` already holds is an InternalError (write_case writes none of them).
void move_mesh(const std::filesystem::path& from, const std::filesystem::path& to, bool coarse);

/// Writes a complete case into `dir` (which must exist and be empty): system/, constant/ (with
/// triSurface/spheres.stl), 0.orig/, Allrun, Allclean, run_functions, README.md, case.json (what
/// `porepack permeability` needs: case_info.hpp, with `facts`) and scene.toml.
/// With `coarse` (the same box meshed half as finely), a sub-case coarse/ is written too, and Allrun
/// solves it after the fine one, on the same STL: `porepack permeability` then extrapolates k to h -> 0.
void write_case(const std::filesystem::path& dir, const meshing::MeshPlan& plan, const meshing::TriangleSurface& surface,
                const FlowSpec& flow, bool ascii_stl, const std::string& scene_toml, const CaseFacts& facts,
                const meshing::MeshPlan* coarse = nullptr);

/// Writes the top of a set of sample boxes ([flow] samples > 1) into `dir`, whose `samples` folders
/// write_case has filled: Allrun (each box's Allrun in turn, on N ranks, a finished box kept; or only the
/// boxes named), Allclean, README.md, scene.toml and case.json (SampleSetInfo: `facts` and the folders).
void write_sample_set(const std::filesystem::path& dir, const std::vector<std::string>& samples, const FlowSpec& flow,
                      const std::string& scene_toml, const CaseFacts& facts);

}  // namespace porepack::foam_cases
