#pragma once
// The permeability of a medium from K independent sample boxes ([flow] samples): the mean of their k,
// its standard error and confidence interval, so that a user sees how far one box's k may be from the medium's.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace porepack::foam_cases {

/// What the medium's estimate takes from one box's results.
struct BoxPermeability {
  std::string folder;                             ///< the box's case folder, relative to the set
  double k = 0;                                   ///< permeability (m^2), extrapolated to h -> 0 where the case extrapolates
  double diameter = 0;                            ///< D, the number mean diameter of the box's spheres (m)
  long spheres = 0;                               ///< spheres centred in the box
  double porosity_box = 0;                        ///< the box's porosity as packed
  std::optional<double> fine_minus_extrapolated;  ///< k of the fine mesh / extrapolated k - 1, where extrapolated
  bool converged = true;                          ///< every run of the box reached [flow] tolerance
};

/// The medium's permeability: the K boxes taken as independent samples of it.
struct MediumPermeability {
  int samples = 0;                   ///< K
  double k = 0;                      ///< mean of the boxes' k (m^2)
  std::optional<double> k_sd;        ///< sample standard deviation of the boxes' k (m^2), K > 1
  std::optional<double> k_standard_error;  ///< k_sd / sqrt(K) (m^2), K > 1
  std::optional<std::pair<double, double>> k_interval_95;  ///< k -+ t(0.975, K - 1) standard errors (m^2), K > 1
  double diameter = 0;               ///< mean diameter of all the boxes' spheres (m)
  double k_over_d2 = 0;              ///< k / diameter^2
  double porosity_box = 0;           ///< mean of the boxes' porosity as packed
  std::optional<double> fine_minus_extrapolated;  ///< mean over the boxes, where extrapolated: the mesh error of the finer mesh
  bool converged = true;             ///< every box converged
  bool operator==(const MediumPermeability&) const = default;
};

/// The estimate from the boxes (at least one; each with k > 0 and a diameter > 0).
MediumPermeability medium_permeability(const std::vector<BoxPermeability>& boxes);

/// Student's t quantile t(p, dof) for the interval (p in (0, 1), dof >= 1).
double student_t_quantile(double p, int dof);

}  // namespace porepack::foam_cases
