#include "foam_cases/run_cost.hpp"

#include <algorithm>

namespace porepack::foam_cases {

RunCost estimate_run_cost(const std::vector<double>& mesh_cells) {
  double all = 0, largest = 0;
  for (const double c : mesh_cells) all += c, largest = std::max(largest, c);
  return {all, largest * kSnappyBytesPerCell, all * kMeshSecondsPerCellSerial, all * kMeshSecondsPerCellTwoRanks};
}

}  // namespace porepack::foam_cases
