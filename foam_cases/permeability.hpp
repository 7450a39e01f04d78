#pragma once
// The permeability of a solved case: k = mu U_s / |grad p| from simpleFoam's log and function objects.
#include <filesystem>
#include <string>
#include <vector>

#include "foam_cases/results.hpp"

namespace porepack::foam_cases {

/// Reads the case porepack wrote (case.json) and its solved runs, and returns what results.json says:
/// k (m^2, darcy, k/D^2), the tensor for three runs, U_s, grad p, mesh porosity against the packing's,
/// Re, iterations and convergence, and the references that apply (Zick & Homsy for a simple cubic
/// lattice at a tabulated c, Kozeny-Carman for a random packing). An unsolved or failed run is an
/// InputError that names the file that is missing or incomplete.
PermeabilityResult permeability_results(const std::filesystem::path& case_dir);

/// The box folders of a case of [flow] samples > 1 (its case.json lists them), in order; empty for a
/// case of one box.
std::vector<std::string> sample_folders(const std::filesystem::path& case_dir);

/// The results of a set of sample boxes: the medium (mean k, its standard error and 95% interval, k/D^2, the
/// mesh error where extrapolated; foam_cases/medium.hpp), each box's k and porosity, their warnings.
/// `box_results` are the boxes' own, in the order of `folders`.
SampleSetResult sample_set_results(const std::filesystem::path& set_dir, const std::vector<std::string>& folders,
                                   const std::vector<PermeabilityResult>& box_results);

/// Zick & Homsy (1982) Table 2: k/a^2 of a simple cubic array at solid fraction c, if c is one of the
/// tabulated values (to 1e-4); else a negative number.
double zick_homsy_k_over_a2(double c);

}  // namespace porepack::foam_cases
