#include "analysis/porosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace porepack::analysis {
namespace {
// Antiderivative of pi (r^2 - t^2) in t = z - z_c.
double cap_primitive(double r, double t) { return std::numbers::pi * (r * r * t - t * t * t / 3.0); }
}  // namespace

double slab_solid_volume(const packer::Sphere& s, Slab slab) {
  const double r = s.radius;
  const double t_lo = std::max(slab.z_lo - s.centre.z(), -r);
  const double t_hi = std::min(slab.z_hi - s.centre.z(), r);
  if (!(t_hi > t_lo)) return 0.0;
  return cap_primitive(r, t_hi) - cap_primitive(r, t_lo);
}

double slab_porosity(const packer::Packing& packing, Slab slab) {
  if (!(slab.thickness() > 0)) throw std::invalid_argument("porosity slab must have z_hi > z_lo");
  double solid = 0;
  for (const auto& s : packing.spheres) solid += slab_solid_volume(s, slab);
  return 1.0 - solid / (packing.domain.size_x * packing.domain.size_y * slab.thickness());
}

std::vector<ProfileBin> porosity_profile(const packer::Packing& packing, double bin, double z_top) {
  if (!(bin > 0) || !(z_top > 0)) throw std::invalid_argument("porosity profile needs bin > 0 and z_top > 0");
  std::size_t n = static_cast<std::size_t>(std::ceil(z_top / bin));
  if (n > 1 && bin * static_cast<double>(n - 1) >= z_top) --n;  // z_top / bin rounded up past an integer
  std::vector<double> solid(n, 0.0);
  for (const auto& s : packing.spheres) {
    const double lo = std::max(0.0, s.centre.z() - s.radius), hi = std::min(z_top, s.centre.z() + s.radius);
    if (!(hi > lo)) continue;
    const std::size_t first = std::min(n - 1, static_cast<std::size_t>(lo / bin));
    const std::size_t last = std::min(n - 1, static_cast<std::size_t>(hi / bin));
    for (std::size_t k = first; k <= last; ++k) {
      solid[k] += slab_solid_volume(s, {bin * static_cast<double>(k), std::min(z_top, bin * static_cast<double>(k + 1))});
    }
  }
  std::vector<ProfileBin> out(n);
  const double area = packing.domain.size_x * packing.domain.size_y;
  for (std::size_t k = 0; k < n; ++k) {
    const double lo = bin * static_cast<double>(k), hi = std::min(z_top, bin * static_cast<double>(k + 1));
    out[k] = {lo, hi, 1.0 - solid[k] / (area * (hi - lo))};
  }
  return out;
}

Interior stationary_interior(const packer::Packing& packing, double d, const Slab& window, double top) {
  Interior out;
  out.top = top;
  // Whole slabs of 2 D from the bulk window's floor up to the top, in one pass over the spheres.
  const double slab = kInteriorSlabDiameters * d;
  const auto n = static_cast<std::size_t>(std::max(0.0, std::floor((top - window.z_lo) / slab)));
  std::vector<double> solid(n, 0.0);
  for (const auto& s : packing.spheres) {
    const double lo = s.centre.z() - s.radius - window.z_lo, hi = s.centre.z() + s.radius - window.z_lo;
    if (n == 0 || hi <= 0 || lo >= slab * static_cast<double>(n)) continue;
    const auto first = static_cast<std::size_t>(std::max(0.0, lo / slab));
    const auto last = std::min(n - 1, static_cast<std::size_t>(hi / slab));
    for (std::size_t k = first; k <= last; ++k)
      solid[k] += slab_solid_volume(s, {window.z_lo + slab * static_cast<double>(k), window.z_lo + slab * static_cast<double>(k + 1)});
  }
  const double area = packing.domain.size_x * packing.domain.size_y;
  std::vector<ProfileBin> slabs;
  for (std::size_t k = 0; k < n; ++k)
    slabs.push_back({window.z_lo + slab * static_cast<double>(k), window.z_lo + slab * static_cast<double>(k + 1), 1 - solid[k] / (area * slab)});
  out.window = out.margins = window;
  out.margins_porosity = slab_porosity(packing, window);
  const double half = 0.5 * (window.z_lo + out.top);
  std::vector<double> lower;
  for (const auto& s : slabs)
    if (s.z_hi <= half) lower.push_back(s.porosity);
  if (!lower.empty()) {
    std::nth_element(lower.begin(), lower.begin() + static_cast<std::ptrdiff_t>(lower.size() / 2), lower.end());
    out.reference = lower[lower.size() / 2];
    // The top layer: the run of slabs at the top that are each looser than the reference by more than the margin. Read
    // from the top down, one loose slab deep in a narrow column (its slabs hold few spheres) does not end the interior.
    double z = out.top;
    for (auto s = slabs.rbegin(); s != slabs.rend() && s->porosity > out.reference + kInteriorLooserBy; ++s) z = s->z_lo;
    out.window.z_hi = std::min(window.z_hi, z);
  }
  if (!(out.window.thickness() > 0)) out.window = window;  // the first slab is already loose: the bulk window stands
  out.porosity = out.window.z_hi == window.z_hi ? out.margins_porosity : slab_porosity(packing, out.window);
  if (lower.empty()) out.reference = out.porosity;
  out.top_layer_porosity = out.window.z_hi < out.top ? slab_porosity(packing, {out.window.z_hi, out.top}) : 0.0;
  return out;
}

Interior bulk_window(const packer::Packing& packing, double margin) {
  Interior out;
  if (packing.spheres.empty()) return out;
  double sum_d = 0;
  for (const auto& s : packing.spheres) out.top = std::max(out.top, s.centre.z() + s.radius), sum_d += 2 * s.radius;
  const double d = sum_d / static_cast<double>(packing.spheres.size());
  const Slab margins{margin * d, out.top - margin * d};
  if (!(margins.thickness() > 0)) {
    out.window = out.margins = margins;
    return out;
  }
  return stationary_interior(packing, d, margins, out.top);
}

}  // namespace porepack::analysis
