#include "packer/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {

// Integral of r^m d(ln r) from ln a to ln b.
double power_integral(double log_a, double log_b, double m) {
  if (std::abs(m) < 1e-300) return log_b - log_a;
  return (std::exp(m * log_b) - std::exp(m * log_a)) / m;
}

// ln r at fraction u of a table segment whose density over ln r is ~ r^m.
double segment_inverse(double log_a, double log_b, double m, double u) {
  if (m == 0.0) return log_a + u * (log_b - log_a);
  const double ea = std::exp(m * log_a), eb = std::exp(m * log_b);
  return std::log(ea + u * (eb - ea)) / m;
}

}  // namespace

SizeDistribution::SizeDistribution(const LognormalSizes& s) {
  if (!(s.median_radius > 0) || !(s.sigma >= 0) || !(s.truncation > 0 && s.truncation < 0.5)) {
    throw std::invalid_argument(fmt::format("log-normal needs r_o > 0, sigma >= 0, 0 < truncation < 0.5; got {}, {}, {}",
                                            s.median_radius, s.sigma, s.truncation));
  }
  const double mu = std::log(s.median_radius);
  // For a truncation below 1e-16, 1 - truncation rounds to 1, whose quantile is infinite: the upper point by symmetry.
  const double z_hi = 1.0 - s.truncation < 1.0 ? gsl_cdf_ugaussian_Pinv(1.0 - s.truncation) : -gsl_cdf_ugaussian_Pinv(s.truncation);
  kind_ = Lognormal{mu, s.sigma, s.truncation, 1.0 - s.truncation, mu + s.sigma * gsl_cdf_ugaussian_Pinv(s.truncation), mu + s.sigma * z_hi};
}

SizeDistribution SizeDistribution::volume_weighted() const {
  SizeDistribution v;
  if (const auto* ln = std::get_if<Lognormal>(&kind_)) {
    // r^3 times the normal density of z = (ln r - mu) / sigma is the normal density of z - 3 sigma, times a constant.
    Lognormal w = *ln;
    if (ln->sigma > 0) {
      const double shift = 3 * ln->sigma;
      w.log_median += shift * ln->sigma;
      w.p_lo = gsl_cdf_ugaussian_P(gsl_cdf_ugaussian_Pinv(ln->p_lo) - shift);
      w.p_hi = gsl_cdf_ugaussian_P(gsl_cdf_ugaussian_Pinv(ln->p_hi) - shift);
    }
    v.kind_ = w;
    return v;
  }
  const auto& t = std::get<Table>(kind_);
  Table w = t;
  w.exponent = t.exponent + 3;
  double total = 0;
  for (std::size_t k = 0; k + 1 < t.log_r.size(); ++k) {
    const double weight = t.cum[k + 1] - t.cum[k];
    const double solid = weight > 0 ? weight * power_integral(t.log_r[k], t.log_r[k + 1], w.exponent) /
                                          power_integral(t.log_r[k], t.log_r[k + 1], t.exponent)
                                    : 0.0;
    total += solid;
    w.cum[k + 1] = total;
  }
  for (double& c : w.cum) c /= total;
  w.cum.back() = 1.0;
  v.kind_ = std::move(w);
  return v;
}

SizeDistribution::SizeDistribution(const TabulatedSizes& s) {
  const auto& d = s.diameters;
  const auto& f = s.cumulative;
  if (d.size() != f.size() || d.size() < 2) throw std::invalid_argument("the table needs at least two rows [d, F]");
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!(d[k] > 0)) throw std::invalid_argument(fmt::format("row {}: diameter must be > 0, got {}", k + 1, d[k]));
    if (k > 0 && !(d[k] > d[k - 1]))
      throw std::invalid_argument(fmt::format("row {}: diameters must increase strictly, got {} after {}", k + 1, d[k], d[k - 1]));
    if (!(f[k] >= 0 && f[k] <= 1)) throw std::invalid_argument(fmt::format("row {}: fraction must be in [0, 1], got {}", k + 1, f[k]));
    if (k > 0 && f[k] < f[k - 1])
      throw std::invalid_argument(fmt::format("row {}: fractions must not decrease, got {} after {}", k + 1, f[k], f[k - 1]));
  }
  if (f.front() != 0.0 || f.back() != 1.0)
    throw std::invalid_argument(fmt::format("the fractions must run from 0 to 1, got {} to {}", f.front(), f.back()));

  Table t;
  t.exponent = s.mass_basis ? -3.0 : 0.0;
  for (double dk : d) t.log_r.push_back(std::log(0.5 * dk));
  // Number weight of each segment: (dF / d ln r) * integral of r^exponent over the segment.
  std::vector<double> w(d.size() - 1);
  double total = 0;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    const double df = f[k + 1] - f[k];
    const double span = t.log_r[k + 1] - t.log_r[k];
    w[k] = df > 0 ? df / span * power_integral(t.log_r[k], t.log_r[k + 1], t.exponent) : 0.0;
    total += w[k];
  }
  // Trim empty segments at both ends so that min_radius/max_radius are the real extremes.
  std::size_t first = 0, last = w.size();
  while (first < last && w[first] == 0) ++first;
  while (last > first && w[last - 1] == 0) --last;
  Table trimmed;
  trimmed.exponent = t.exponent;
  trimmed.cum.push_back(0.0);
  for (std::size_t k = first; k < last; ++k) {
    trimmed.log_r.push_back(t.log_r[k]);
    trimmed.cum.push_back(trimmed.cum.back() + w[k] / total);
  }
  trimmed.log_r.push_back(t.log_r[last]);
  trimmed.cum.back() = 1.0;
  kind_ = std::move(trimmed);
}

double SizeDistribution::radius_at(double p) const {
  p = std::clamp(p, 0.0, 1.0);
  if (const auto* ln = std::get_if<Lognormal>(&kind_)) {
    if (ln->sigma == 0) return std::exp(ln->log_median);
    const double q = ln->p_lo + p * (ln->p_hi - ln->p_lo);
    // The clamp holds the radii to the support where the CDF rounds to 0 or 1 (a truncation below 1e-16, and the
    // volume-weighted distribution's small end).
    return std::exp(std::clamp(ln->log_median + ln->sigma * gsl_cdf_ugaussian_Pinv(q), ln->log_lo, ln->log_hi));
  }
  const auto& t = std::get<Table>(kind_);
  // Segment k holds cum[k] <= p <= cum[k+1]; skip zero-weight segments.
  auto it = std::upper_bound(t.cum.begin(), t.cum.end(), p);
  std::size_t k = it == t.cum.begin() ? 0 : static_cast<std::size_t>(it - t.cum.begin()) - 1;
  k = std::min(k, t.log_r.size() - 2);
  const double width = t.cum[k + 1] - t.cum[k];
  const double u = width > 0 ? std::clamp((p - t.cum[k]) / width, 0.0, 1.0) : 0.0;
  return std::exp(segment_inverse(t.log_r[k], t.log_r[k + 1], t.exponent, u));
}

double SizeDistribution::cdf(double r) const {
  if (!(r > 0)) return 0.0;
  const double lr = std::log(r);
  if (const auto* ln = std::get_if<Lognormal>(&kind_)) {
    if (ln->sigma == 0) return lr < ln->log_median ? 0.0 : 1.0;
    const double q = gsl_cdf_ugaussian_P((lr - ln->log_median) / ln->sigma);
    return std::clamp((q - ln->p_lo) / (ln->p_hi - ln->p_lo), 0.0, 1.0);
  }
  const auto& t = std::get<Table>(kind_);
  if (lr <= t.log_r.front()) return 0.0;
  if (lr >= t.log_r.back()) return 1.0;
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(t.log_r.begin(), t.log_r.end(), lr) - t.log_r.begin()) - 1;
  const double part = power_integral(t.log_r[k], lr, t.exponent) / power_integral(t.log_r[k], t.log_r[k + 1], t.exponent);
  return t.cum[k] + part * (t.cum[k + 1] - t.cum[k]);
}

double SizeDistribution::draw(RandomStream& rng) const { return radius_at(rng.uniform_open()); }

double SizeDistribution::moment(int k) const {
  if (const auto* ln = std::get_if<Lognormal>(&kind_)) {
    // Truncated normal in z = (ln r - mu)/sigma on [a, b]: E[e^{k sigma z}] =
    // e^{k^2 sigma^2 / 2} (Phi(b - k sigma) - Phi(a - k sigma)) / (Phi(b) - Phi(a)).
    const double s = ln->sigma, ks = k * s;
    const double scale = std::pow(std::exp(ln->log_median), k);
    if (s == 0) return scale;
    const double a = gsl_cdf_ugaussian_Pinv(ln->p_lo), b = gsl_cdf_ugaussian_Pinv(ln->p_hi);
    const double num = gsl_cdf_ugaussian_P(b - ks) - gsl_cdf_ugaussian_P(a - ks);
    return scale * std::exp(0.5 * ks * ks) * num / (ln->p_hi - ln->p_lo);
  }
  const auto& t = std::get<Table>(kind_);
  double m = 0;
  for (std::size_t j = 0; j + 1 < t.log_r.size(); ++j) {
    const double weight = t.cum[j + 1] - t.cum[j];
    if (weight == 0) continue;
    m += weight * power_integral(t.log_r[j], t.log_r[j + 1], t.exponent + k) /
         power_integral(t.log_r[j], t.log_r[j + 1], t.exponent);
  }
  return m;
}

}  // namespace porepack::packer
