#include "packer/correlated_field.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>

#include <fftw3.h>
#include <fmt/format.h>

#include "common/error.hpp"
#include <gsl/gsl_randist.h>

#include "common/interrupt.hpp"
#include "common/machine.hpp"
#include "common/progress.hpp"
#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {

struct FftwFree {
  void operator()(fftw_complex* p) const { fftw_free(p); }
};
using FftwBuffer = std::unique_ptr<fftw_complex[], FftwFree>;

// In-place 3D complex DFT (unnormalised), dimensions given slowest first.
void dft(fftw_complex* data, int n0, int n1, int n2, int sign) {
  fftw_plan plan = fftw_plan_dft_3d(n0, n1, n2, data, data, sign, FFTW_ESTIMATE);
  if (!plan) throw std::runtime_error("FFTW could not plan the transform");
  fftw_execute(plan);
  fftw_destroy_plan(plan);
}

constexpr double kImageCut = 30;  // images within this many lengths are summed

// Periodic images on each side of an axis of `period` that can lie within `cut` lengths of a node (a double: the
// estimate of image_terms must not overflow where the lengths are absurd).
double images_within(double cut, double length, double period) { return std::ceil(cut * length / period) + 1; }

// Squared (lag + image) / length along one axis for every lag of an n-node periodic axis, keeping the
// images that lie within `cut` lengths.
std::vector<std::vector<double>> axis_terms(int n, double spacing, double period, double length, double cut) {
  std::vector<std::vector<double>> terms(n);
  const int images = static_cast<int>(images_within(cut, length, period));
  for (int a = 0; a < n; ++a) {
    const double h = a * spacing;
    terms[a].reserve(static_cast<std::size_t>(2 * images + 1));
    for (int k = -images; k <= images; ++k) {
      const double t = (h + k * period) / length;
      if (std::abs(t) <= cut) terms[a].push_back(t * t);
    }
  }
  return terms;
}

// Seconds per covariance term (one exp and sqrt of the image sum, on one core): 12.3 s for the 2.2e9 terms of
// the first embedding of lengths 0.04 m on tests/data/small.toml's 4 mm domain, rounded up.
constexpr double kSecondsPerCovarianceTerm = 6e-9;

// Terms axis_terms keeps along one axis, counted without building them.
double axis_term_count(int n, double spacing, double period, double length, double cut) {
  const double images = images_within(cut, length, period);
  double count = 0;
  for (int a = 0; a < n; ++a) {
    const double h = a * spacing;
    const double lo = std::max(-images, std::ceil((-cut * length - h) / period));
    const double hi = std::min(images, std::floor((cut * length - h) / period));
    count += std::max(0.0, hi - lo + 1);
  }
  return count;
}

// The covariance of every node pair sums the periodic images within kImageCut lengths: with lengths far beyond the
// domain that is 10^8 images a node and hours in all (issue 15: lengths of 1 m on a 2 cm domain), and the images an
// axis are held in memory. Both follow from the scene, so they are estimated before each embedding is tried and
// before anything is allocated, and refused beyond the spec's budget (ten minutes of one core, the machine's memory).
// `m` is the embedding about to be tried, `sx` and `sy` the terms of axis_terms; `terms`, those summed for the
// embeddings tried before, is updated.
void refuse_beyond_budget(const FieldSpec& s, int nx, int ny, int nz, int m, double sx, double sy, double& terms) {
  terms += m * sx * sy;
  const double seconds = terms * kSecondsPerCovarianceTerm;
  if (seconds > s.budget.seconds)
    throw common::SettingError("correlation", "lengths", fmt::format(
        "[{}, {}, {}] m on a {} x {} m domain: the periodic field's covariance would sum {:.3g} image terms, "
        "about {:.3g} minutes on one core (at most {:.3g}); lengths beyond the domain add little but images (a length of {} periods sums {:.0f} "
        "images an axis); give lengths of at most a few domain widths, or a larger [correlation] grid_spacing (now {} m)",
        s.length_x, s.length_y, s.length_z, s.size_x, s.size_y, terms, seconds / 60, s.budget.seconds / 60, s.length_x / s.size_x,
        2 * images_within(kImageCut, s.length_x, s.size_x) + 1, s.spacing));
  const double image_bytes = 8 * (sx + sy);
  const double grid_bytes = 16.0 * nx * ny * m + 8.0 * nx * ny * nz;  // the embedding's complex buffer and the field
  const double limit = s.budget.bytes > 0 ? s.budget.bytes : common::physical_memory_bytes();
  if (limit > 0 && image_bytes + grid_bytes > limit)
    throw common::SettingError("correlation", image_bytes > grid_bytes ? "lengths" : "grid_spacing", fmt::format(
        "[{}, {}, {}] m with a spacing of {} m on a {} x {} m domain: the field needs about {:.3g} GB ({:.3g} GB for the periodic images "
        "within {} lengths, {:.3g} GB for the grid of {} x {} x {} nodes), more than the {:.3g} GB {}; give shorter lengths or a larger "
        "[correlation] grid_spacing",
        s.length_x, s.length_y, s.length_z, s.spacing, s.size_x, s.size_y, (image_bytes + grid_bytes) / 1e9, image_bytes / 1e9, kImageCut,
        grid_bytes / 1e9, nx, ny, m, limit / 1e9, s.budget.bytes > 0 ? "allowed" : "this machine has"));
}

}  // namespace

double GaussianField::nearest(const Vec3& p) const {
  const auto wrap = [](long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int i = wrap(std::lround(p.x() / dx), nx);
  const int j = wrap(std::lround(p.y() / dy), ny);
  const int k = dz > 0 ? static_cast<int>(std::clamp<long>(std::lround(p.z() / dz), 0, nz - 1)) : 0;
  return at(i, j, k);
}

namespace {
// The terms image_sum adds up.
double image_terms(const FieldSpec& s) {
  const double kx = images_within(kImageCut, s.length_x, s.size_x), ky = images_within(kImageCut, s.length_y, s.size_y);
  return (2 * kx + 1) * (2 * ky + 1);
}

double image_sum(const FieldSpec& s, double hx, double hy, double hz) {
  constexpr double cut = kImageCut;
  const int kx = static_cast<int>(images_within(cut, s.length_x, s.size_x));
  const int ky = static_cast<int>(images_within(cut, s.length_y, s.size_y));
  const double tz = hz / s.length_z;
  double c = 0;
  for (int a = -kx; a <= kx; ++a) {
    common::throw_if_interrupted();  // 10^8 images where the lengths are far beyond the domain
    for (int b = -ky; b <= ky; ++b) {
      const double tx = (hx + a * s.size_x) / s.length_x, ty = (hy + b * s.size_y) / s.length_y;
      const double d = std::sqrt(tx * tx + ty * ty + tz * tz);
      if (d <= cut) c += std::exp(-d);
    }
  }
  return c;
}
}  // namespace

double periodised_covariance(const FieldSpec& s, double hx, double hy, double hz) {
  return image_sum(s, hx, hy, hz) / periodised_zero_lag(s);
}

double periodised_zero_lag(const FieldSpec& s) { return image_sum(s, 0, 0, 0); }

GaussianField simulate_gaussian_field(const FieldSpec& s) {
  if (!(s.size_x > 0 && s.size_y > 0 && s.size_z > 0 && s.spacing > 0))
    throw std::invalid_argument(fmt::format("field needs a domain and a spacing > 0, got [{}, {}, {}] and {}", s.size_x, s.size_y,
                                            s.size_z, s.spacing));
  if (!(s.length_x > 0 && s.length_y > 0 && s.length_z > 0))
    throw std::invalid_argument(fmt::format("correlation lengths must be > 0, got [{}, {}, {}]", s.length_x, s.length_y, s.length_z));
  GaussianField f;
  f.nx = std::max(1, static_cast<int>(std::lround(s.size_x / s.spacing)));
  f.ny = std::max(1, static_cast<int>(std::lround(s.size_y / s.spacing)));
  f.nz = std::max(2, static_cast<int>(std::lround(s.size_z / s.spacing)) + 1);  // nodes on z = 0 and z = Z
  f.dx = s.size_x / f.nx;
  f.dy = s.size_y / f.ny;
  f.dz = s.size_z / (f.nz - 1);
  const double cells = static_cast<double>(f.nx) * f.ny * f.nz;
  if (cells > 4e8)
    throw common::SettingError("correlation", "grid_spacing", fmt::format("a field of {:.3g} nodes is too large; give a larger one", cells));

  constexpr double cut = kImageCut;
  // Unit variance: the images add to the covariance at zero lag too. Their sum is counted, and the first
  // embedding's covariance, before either is computed or the images are held.
  const double sx = axis_term_count(f.nx, f.dx, s.size_x, s.length_x, cut);
  const double sy = axis_term_count(f.ny, f.dy, s.size_y, s.length_y, cut);
  double terms = image_terms(s);
  refuse_beyond_budget(s, f.nx, f.ny, f.nz, 2 * (f.nz - 1), sx, sy, terms);
  const auto tx = axis_terms(f.nx, f.dx, s.size_x, s.length_x, cut);
  const auto ty = axis_terms(f.ny, f.dy, s.size_y, s.length_y, cut);
  const double c0 = image_sum(s, 0, 0, 0);
  // Circulant embedding along z: m >= 2 (nz - 1), lengthened by a quarter until the eigenvalues are >= 0.
  int m = 2 * (f.nz - 1);
  FftwBuffer buf;
  std::size_t total = 0;
  for (;;) {
    ++f.embeddings_tried;
    if (f.embeddings_tried > 1) refuse_beyond_budget(s, f.nx, f.ny, f.nz, m, sx, sy, terms);
    total = static_cast<std::size_t>(f.nx) * f.ny * m;
    buf.reset(fftw_alloc_complex(total));
    if (!buf) throw std::bad_alloc();
    common::Progress progress("field covariance", static_cast<std::size_t>(m));
    for (int c = 0; c < m; ++c) {
      const double hz = std::min(c, m - c) * f.dz / s.length_z;
      const double hz2 = hz * hz;
      for (int b = 0; b < f.ny; ++b) {
        for (int a = 0; a < f.nx; ++a) {
          double cov = 0;
          for (double x2 : tx[a]) {
            // With lengths far beyond the domain one node sums 10^8 images: look for Ctrl-C within it.
            common::throw_if_interrupted();
            for (double y2 : ty[b]) {
              const double d2 = x2 + y2 + hz2;
              if (d2 <= cut * cut) cov += std::exp(-std::sqrt(d2));
            }
          }
          auto& e = buf[(static_cast<std::size_t>(c) * f.ny + b) * f.nx + a];
          e[0] = cov / c0;
          e[1] = 0;
        }
      }
      progress.update(static_cast<std::size_t>(c) + 1);
    }
    progress.finish();
    dft(buf.get(), m, f.ny, f.nx, FFTW_FORWARD);
    double lo = buf[0][0], hi = buf[0][0];
    for (std::size_t q = 0; q < total; ++q) lo = std::min(lo, buf[q][0]), hi = std::max(hi, buf[q][0]);
    f.min_eigenvalue = lo / hi;
    if (f.min_eigenvalue >= -1e-12) break;
    if (m >= 8 * f.nz)
      throw common::SettingError("correlation", "lengths", fmt::format(
          "l_cz = {} m against a field {:.3g} m deep (the packing's initial depth): no circulant embedding "
          "along z up to {} nodes is non-negative (smallest eigenvalue {:.3g} of the largest), so the field cannot be drawn exactly; "
          "give a shorter l_cz or a deeper packing (more spheres)",
          s.length_z, s.size_z, m, f.min_eigenvalue));
    m += std::max(2, m / 4);
  }
  f.embedded_nz = m;

  // W = DFT(sqrt(lambda / M) xi), xi complex standard normal: Re W has covariance C.
  RandomStream rng(s.seed, Stream::field);
  const double inv_total = 1.0 / static_cast<double>(total);
  for (std::size_t q = 0; q < total; ++q) {
    const double amp = std::sqrt(std::max(0.0, buf[q][0]) * inv_total);  // round-off below zero: |lambda| < 1e-12 max
    buf[q][0] = amp * gsl_ran_gaussian_ziggurat(rng.get(), 1.0);
    buf[q][1] = amp * gsl_ran_gaussian_ziggurat(rng.get(), 1.0);
  }
  dft(buf.get(), m, f.ny, f.nx, FFTW_BACKWARD);
  f.values.resize(static_cast<std::size_t>(f.nx) * f.ny * f.nz);
  for (int k = 0; k < f.nz; ++k)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i)
        f.values[(static_cast<std::size_t>(k) * f.ny + j) * f.nx + i] = buf[(static_cast<std::size_t>(k) * f.ny + j) * f.nx + i][0];
  return f;
}

}  // namespace porepack::packer
