#include "foam_cases/run_cost.hpp"

#include <algorithm>

namespace porepack::foam_cases {

RunCost estimate_run_cost(double cells, double coarse_cells) {
  const double all = cells + coarse_cells;
  return {all, std::max(cells, coarse_cells) * kSnappyBytesPerCell, all * kMeshSecondsPerCellSerial, all * kMeshSecondsPerCellTwoRanks};
}

}  // namespace porepack::foam_cases
