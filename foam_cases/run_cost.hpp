#pragma once
// What an OpenFOAM case will cost to mesh, estimated from its cell count before anything runs, so that
// `porepack case` can say it (and warn) before a user starts a run this machine cannot finish.
#include <cstddef>
#include <vector>

namespace porepack::foam_cases {

/// Peak resident memory of snappyHexMesh per cell of the mesh it makes (bytes): 849 MB for 286 k cells of
/// a 40-sphere packing, serially (../shared/notes/openfoam-v1912.md). N ranks share the cells.
inline constexpr double kSnappyBytesPerCell = 3.0e3;
/// Wall seconds of snappyHexMesh per cell of a random packing's mesh with the default settings, serially and
/// on 2 ranks: the quick start's packing, 76.2 s for 313 390 cells at 24 cells per D serially and 93.4 s for
/// 657 695 at 32 on 2 ranks (docs/accuracy-cost.md, "Today's defaults"). Lattices mesh faster per cell.
inline constexpr double kMeshSecondsPerCellSerial = 0.24e-3;
inline constexpr double kMeshSecondsPerCellTwoRanks = 0.14e-3;

/// The estimate for a case whose meshes have these cell counts (each box's, and coarse/'s), made one
/// after another: the memory is the largest mesh's, the time the sum.
struct RunCost {
  double cells = 0;                ///< all meshes
  double snappy_bytes = 0;         ///< peak memory of snappyHexMesh, all ranks together (bytes)
  double mesh_seconds_serial = 0;  ///< wall time of snappyHexMesh serially (s)
  double mesh_seconds_two_ranks = 0;
};
RunCost estimate_run_cost(const std::vector<double>& mesh_cells);

}  // namespace porepack::foam_cases
