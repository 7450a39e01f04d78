#include "foam_cases/run_cost.hpp"

#include <unistd.h>

#include <algorithm>

namespace porepack::foam_cases {

RunCost estimate_run_cost(double cells, double coarse_cells) {
  const double all = cells + coarse_cells;
  return {all, std::max(cells, coarse_cells) * kSnappyBytesPerCell, all * kMeshSecondsPerCellSerial, all * kMeshSecondsPerCellTwoRanks};
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0;
}

}  // namespace porepack::foam_cases
