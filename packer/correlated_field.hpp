#pragma once
// Where correlated radii come from: the Gaussian random field of Sec. III.A with the anisotropic
// exponential covariance of Eq. 3.2, C(h) = exp(-sqrt((h_x/l_cx)^2 + (h_y/l_cy)^2 + (h_z/l_cz)^2)).
//
// The field lives on a regular grid over the initial domain and is simulated exactly by FFT (FFTW3):
// along x and y the grid is periodic, like the packing, and the covariance is the periodised one,
// sum over images of C(h + (k_x X, k_y Y, 0)), which is exactly positive semi-definite on the torus,
// divided by its value at zero lag so that Y has variance 1 and p = Phi(Y) is exactly uniform;
// along z the grid is embedded in a longer periodic one (circulant embedding, Dietrich & Newsam 1993),
// lengthened until every eigenvalue is non-negative. Nothing is clipped: a negative eigenvalue that
// more padding cannot remove is an error. The p field is p = Phi(Y).
#include <cstdint>
#include <vector>

#include "packer/packing.hpp"

namespace porepack::packer {

/// What simulating a field may cost before it is refused (common::SettingError naming [correlation] lengths or
/// grid_spacing), checked from the scene before anything is allocated.
struct FieldBudget {
  double seconds = 600;  ///< estimated seconds of one core for the covariance (the product: ten minutes)
  double bytes = 0;      ///< estimated peak memory (bytes); 0: this machine's physical memory
};

/// The field to simulate. Lengths in metres.
struct FieldSpec {
  double size_x = 0, size_y = 0, size_z = 0;  ///< domain X, Y (periodic) and Z
  double length_x = 0, length_y = 0, length_z = 0;  ///< l_cx, l_cy, l_cz of Eq. 3.2 (exp(-h/l), not GSLIB's exp(-3h/a))
  double spacing = 0;                          ///< wanted node spacing; actual spacings divide X, Y and Z evenly
  std::uint64_t seed = 1;                      ///< seed of the field's own random stream
  FieldBudget budget;                          ///< refused beyond it
};

/// A standard Gaussian field (mean 0, variance 1) on nodes (i dx, j dy, k dz), i < nx, j < ny, k < nz.
struct GaussianField {
  int nx = 0, ny = 0, nz = 0;
  double dx = 0, dy = 0, dz = 0;
  std::vector<double> values;  ///< index (k ny + j) nx + i
  int embedded_nz = 0;         ///< length of the periodic grid along z that the field was cut from
  int embeddings_tried = 0;    ///< embedding lengths tried until every eigenvalue was >= 0
  double min_eigenvalue = 0;   ///< smallest eigenvalue over the largest, of the embedding used (>= -1e-12)

  double at(int i, int j, int k) const { return values[(static_cast<std::size_t>(k) * ny + j) * nx + i]; }
  /// Value at the node nearest p (periodic in x and y; z clamped to the grid).
  double nearest(const Vec3& p) const;
};

/// The field's covariance at lag h: Eq. 3.2 summed over the lateral images within 30 correlation lengths
/// (the rest add less than 1e-13), divided by the same sum at h = 0. It is 1 at h = 0 and, for
/// correlation lengths well below the period, exp(-|h / l|) up to the images (2 exp(-X / l_x) and so on).
double periodised_covariance(const FieldSpec& spec, double hx, double hy, double hz);
/// The sum periodised_covariance divides by: Eq. 3.2 summed over the lateral images at zero lag (>= 1).
double periodised_zero_lag(const FieldSpec& spec);

/// Simulates the field. Throws std::invalid_argument for bad lengths and std::runtime_error if no
/// embedding up to 8 times the grid is non-negative.
GaussianField simulate_gaussian_field(const FieldSpec& spec);

}  // namespace porepack::packer
