#include "analysis/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "common/error.hpp"
#include "packer/initial_placement.hpp"

namespace porepack::analysis {

namespace {
// The pilot's cube is sized for this porosity, about a dense packing's, so that it is about as tall as wide.
constexpr double kPilotPorosity = 0.42;
// Half the spread between neighbouring pilots is as close as the index can get: a target this far beyond the
// pilots' range is still taken.
constexpr double kSlack = 0.002;
}  // namespace

Calibration calibrate_porosity_index(const PilotSpec& spec, const packer::SizeDistribution& sizes,
                                     const std::function<void(const Pilot&)>& on_pilot) {
  Calibration c;
  c.target = spec.target_porosity;
  const double n = static_cast<double>(spec.pilot_count);
  const double solid = n * 4.0 / 3.0 * std::numbers::pi * sizes.moment(3);
  const double width = std::cbrt(solid / (1 - kPilotPorosity));
  const packer::PlacementSpec place{width, width, std::nullopt, spec.pilot_count, spec.initial_porosity, spec.seed};

  const int ns = spec.rearrangement.stable_sites;
  std::vector<int> ladder;
  for (int i : {1, 2, 3, 5, 8, 12, 16, 20, 30, 50, 100, 200, 500, 1000})
    if (i < ns) ladder.push_back(i);
  ladder.push_back(ns);
  auto pack_pilot = [&](int index) {
    auto pilot = packer::place_initial(place, sizes);
    auto rearrangement = spec.rearrangement;
    rearrangement.porosity_index = index;
    packer::rearrange(pilot, rearrangement);
    double porosity;
    try {
      porosity = measure(pilot, spec.analysis, sizes.median_radius()).porosity;
    } catch (const common::SettingError& e) {  // the pilot's window: the pilot's size is what to change
      throw common::SettingError("packing", "pilot_count", fmt::format("{} is too small for a bulk window: {}", spec.pilot_count, e.what()));
    }
    c.pilots.push_back({index, porosity});
    if (on_pilot) on_pilot(c.pilots.back());
    return porosity;
  };
  for (int index : ladder) pack_pilot(index);
  // Porosity changes fastest between the ladder's last rungs, further apart than the target needs (docs/validation.md,
  // "Target porosity"): where neighbouring rungs bracket the target, bisect between them down to neighbouring indices.
  // Of several brackets (the pilots' noise), the one with the pilot nearest the target.
  const auto side = [&](double porosity) { return porosity - c.target; };
  // How near the target the pilots of rungs j and j + 1 come.
  const auto nearest = [&](std::size_t j) { return std::min(std::abs(side(c.pilots[j].porosity)), std::abs(side(c.pilots[j + 1].porosity))); };
  std::size_t bracket = ladder.size();
  for (std::size_t k = 0; k + 1 < ladder.size(); ++k) {
    if (side(c.pilots[k].porosity) * side(c.pilots[k + 1].porosity) > 0) continue;
    if (bracket == ladder.size() || nearest(k) < nearest(bracket)) bracket = k;
  }
  if (bracket < ladder.size()) {
    int a = ladder[bracket], b = ladder[bracket + 1];
    double pa = c.pilots[bracket].porosity;
    while (b - a > 1) {
      const int m = a + (b - a) / 2;
      const double pm = pack_pilot(m);
      if (side(pa) * side(pm) <= 0) b = m;
      else a = m, pa = pm;
    }
  }
  double lo = c.pilots.front().porosity, hi = lo;
  for (const auto& p : c.pilots) lo = std::min(lo, p.porosity), hi = std::max(hi, p.porosity);
  if (c.target < lo - kSlack || c.target > hi + kSlack)
    throw common::SettingError(
        "packing", "target_porosity",
        fmt::format("{} is outside what the porosity index reaches for this size distribution: {:.4f} to {:.4f} on {}-sphere pilot "
                    "packings with stable_sites = {} and initial_porosity = {}",
                    c.target, lo, hi, spec.pilot_count, ns, spec.initial_porosity));
  const Pilot* best = &c.pilots.front();
  for (const auto& p : c.pilots)
    if (std::abs(p.porosity - c.target) < std::abs(best->porosity - c.target)) best = &p;
  c.porosity_index = best->porosity_index;
  c.pilot_porosity = best->porosity;
  return c;
}

DepthRatioPilot depth_ratio_from_pilot(const packer::Packing& placed, const packer::RearrangementSpec& rearrangement,
                                       std::uint64_t pilot_count, double initial_porosity, const AnalysisSpec& analysis) {
  DepthRatioPilot out;
  if (placed.spheres.empty()) return out;
  double r_max = 0, sum_d = 0;
  for (const auto& s : placed.spheres) r_max = std::max(r_max, s.radius), sum_d += 2 * s.radius;
  const auto& dom = placed.domain;
  const double share = std::min(1.0, static_cast<double>(pilot_count) / static_cast<double>(placed.spheres.size()));
  const double w = std::min(std::min(dom.size_x, dom.size_y), std::max(6 * r_max, std::sqrt(share * dom.size_x * dom.size_y)));
  packer::Packing pilot;
  pilot.domain = {w, w, dom.height};
  for (const auto& s : placed.spheres)
    if (s.centre.x() < w && s.centre.y() < w) pilot.spheres.push_back(s);
  out.spheres = pilot.spheres.size(), out.width = w;
  if (pilot.spheres.empty()) return out;
  packer::rearrange(pilot, rearrangement);
  const double d = sum_d / static_cast<double>(placed.spheres.size());
  double top = 0;
  for (const auto& s : pilot.spheres) top = std::max(top, s.centre.z() + s.radius);
  const Slab window{analysis.margin * d, top - analysis.margin * d};
  if (!(window.thickness() > 4 * d)) {
    out.measured = false;  // a packing this thin has no interior to keep a vertical structure in either
    return out;
  }
  out.porosity = stationary_interior(pilot, d, window, top).porosity;
  out.scale = std::min(1.0, (1 - initial_porosity) / (1 - out.porosity));
  return out;
}

}  // namespace porepack::analysis
