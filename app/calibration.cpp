#include "app/calibration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/measurements.hpp"
#include "common/error.hpp"
#include "packer/initial_placement.hpp"
#include "packer/rearrangement.hpp"

namespace porepack::app {

Calibration calibrate_porosity_index(const scene::Scene& sc) {
  Calibration c;
  c.target = *sc.packing.target_porosity;
  const auto sizes = sc.size_distribution();
  // A cube about as tall as wide, so that the pilot has a bulk window with the scene's margins.
  const double n = static_cast<double>(sc.packing.pilot_count);
  const double solid = n * 4.0 / 3.0 * std::numbers::pi * sizes.moment(3);
  const double width = std::cbrt(solid / (1 - 0.42));
  packer::PlacementSpec place{width, width, std::nullopt, sc.packing.pilot_count, sc.packing.initial_porosity, sc.packing.seed};

  const int ns = sc.packing.stable_sites;
  std::vector<int> ladder;
  for (int i : {1, 2, 3, 5, 8, 12, 16, 20, 30, 50, 100, 200, 500, 1000})
    if (i < ns) ladder.push_back(i);
  ladder.push_back(ns);
  for (int index : ladder) {
    auto pilot = packer::place_initial(place, sizes);
    auto spec = sc.rearrangement();
    spec.porosity_index = index;
    packer::rearrange(pilot, spec);
    double porosity;
    try {
      porosity = analysis::measure(pilot, sc.analysis, sizes.median_radius()).porosity;
    } catch (const common::SettingError& e) {  // the pilot's window, not the scene's: the pilot's size is the key
      throw common::SettingError("packing", "pilot_count", fmt::format("{} is too small for a bulk window: {}", sc.packing.pilot_count, e.what()))
          .in(sc.source);
    }
    c.pilots.push_back({index, porosity});
    fmt::print("  pilot: I = {:>4}  porosity {:.4f}\n", index, porosity);
  }
  double lo = c.pilots.front().porosity, hi = lo;
  for (const auto& p : c.pilots) lo = std::min(lo, p.porosity), hi = std::max(hi, p.porosity);
  // Half the spread between neighbouring pilots is as close as the index can get; allow that beyond the ends.
  const double slack = 0.002;
  if (c.target < lo - slack || c.target > hi + slack) {
    throw common::InputError(fmt::format(
        "{}: [packing] target_porosity = {} is outside what the porosity index reaches for this size distribution: "
        "{:.4f} to {:.4f} on {}-sphere pilot packings with stable_sites = {} and initial_porosity = {}",
        sc.source, c.target, lo, hi, sc.packing.pilot_count, ns, sc.packing.initial_porosity));
  }
  const Pilot* best = &c.pilots.front();
  for (const auto& p : c.pilots)
    if (std::abs(p.porosity - c.target) < std::abs(best->porosity - c.target)) best = &p;
  c.porosity_index = best->porosity_index;
  c.pilot_porosity = best->porosity;
  return c;
}

}  // namespace porepack::app
