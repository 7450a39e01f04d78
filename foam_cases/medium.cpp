#include "foam_cases/medium.hpp"

#include <cmath>
#include <stdexcept>

#include <gsl/gsl_cdf.h>

namespace porepack::foam_cases {

double student_t_quantile(double p, int dof) { return gsl_cdf_tdist_Pinv(p, static_cast<double>(dof)); }

MediumPermeability medium_permeability(const std::vector<BoxPermeability>& boxes) {
  if (boxes.empty()) throw std::invalid_argument("medium_permeability: no boxes");
  MediumPermeability m;
  m.samples = static_cast<int>(boxes.size());
  const double n = static_cast<double>(boxes.size());
  double sum_k = 0, sum_por = 0, sum_d = 0, sum_mesh = 0;
  long spheres = 0;
  int extrapolated = 0;
  for (const auto& b : boxes) {
    sum_k += b.k, sum_por += b.porosity_box;
    sum_d += b.diameter * static_cast<double>(b.spheres), spheres += b.spheres;
    if (b.fine_minus_extrapolated) sum_mesh += *b.fine_minus_extrapolated, ++extrapolated;
    m.converged = m.converged && b.converged;
  }
  m.k = sum_k / n;
  m.porosity_box = sum_por / n;
  // D weighted by the boxes' sphere counts: the mean diameter of all their spheres together.
  m.diameter = spheres > 0 ? sum_d / static_cast<double>(spheres) : boxes.front().diameter;
  m.k_over_d2 = m.k / (m.diameter * m.diameter);
  if (extrapolated == m.samples) m.fine_minus_extrapolated = sum_mesh / n;
  if (m.samples > 1) {
    double ss = 0;
    for (const auto& b : boxes) ss += (b.k - m.k) * (b.k - m.k);
    m.k_sd = std::sqrt(ss / (n - 1));
    m.k_standard_error = *m.k_sd / std::sqrt(n);
    const double half = student_t_quantile(0.975, m.samples - 1) * *m.k_standard_error;
    m.k_interval_95 = std::make_pair(m.k - half, m.k + half);
  }
  return m;
}

}  // namespace porepack::foam_cases
