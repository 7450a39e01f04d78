#pragma once
// What `porepack mesh`, `case` and `run` say of a planned case before anything is meshed: each box's geometry and
// mesh, the flow, the cost from the cell estimate, and the warnings about how far its k may be from the packing's.
// Text, line by line, so that the commands only print it.
#include <optional>
#include <string>
#include <vector>

#include "foam_cases/case_plan.hpp"
#include "foam_cases/run_cost.hpp"
#include "meshing/triangle_surface.hpp"

namespace porepack::foam_cases {

/// A count rounded to three significant digits, as an integer: an estimate's precision ("1230000").
std::string three_digits(double n);

/// What meshing the case's boxes will cost, from the cell estimate; none where a mesh has no estimate.
std::optional<RunCost> case_run_cost(const CasePlan& plan);

/// Each box's estimated cells (with coarse/'s), none where a mesh has no estimate, and the whole case's cost.
struct CaseEstimate {
  std::vector<std::optional<double>> box_cells;
  std::optional<RunCost> cost;
};
CaseEstimate estimate_case(const CasePlan& plan);

/// A case whose meshing needs more memory than `available_bytes` (0: unknown) is an InputError that gives the
/// estimate and the key that sets it, unless `cluster` (it is written for -np N ranks elsewhere).
void check_fits_machine(const CasePlan& plan, double available_bytes, bool cluster);

/// One box's summary: the box, its faces' clearance, the spheres, the background mesh, the estimate, the smallest
/// sphere's cells, the porosity as packed and as meshed, locationInMesh.
std::vector<std::string> box_lines(const meshing::MeshPlan& box, const meshing::TriangleSurface& surface);
/// The flow the case solves, and the coarse mesh of an extrapolation, for box `i`.
std::vector<std::string> flow_lines(const CasePlan& plan, std::size_t i);
/// The cost line, from the estimate; and a warning where it is beyond `available_bytes` or large.
std::vector<std::string> cost_lines(const CasePlan& plan);
std::vector<std::string> cost_warnings(const CasePlan& plan, double available_bytes);

/// What porepack can tell before meshing about how far the case's k will be from the packing's: a box whose
/// porosity is far from the bulk's, spheres the mesh barely resolves (with the resolution that would).
std::vector<std::string> plan_warnings(const CasePlan& plan);

}  // namespace porepack::foam_cases
