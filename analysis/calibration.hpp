#pragma once
// [packing] target_porosity: the porosity index I (Sec. III.B) that gives a wanted bulk porosity, chosen on pilot
// packings of the scene's sizes and rearrangement controls, each measured as the packing will be.
#include <cstdint>
#include <functional>
#include <vector>

#include "analysis/measurements.hpp"
#include "packer/rearrangement.hpp"
#include "packer/size_distribution.hpp"

namespace porepack::analysis {

/// One pilot packing: the index tried and the bulk porosity it gave.
struct Pilot {
  int porosity_index;
  double porosity;
};

/// The pilots and the index chosen.
struct Calibration {
  double target = 0;
  std::vector<Pilot> pilots;
  int porosity_index = 1;  ///< the I whose pilot porosity is nearest the target
  double pilot_porosity = 0;
};

/// What the pilots are made of.
struct PilotSpec {
  double target_porosity = 0;            ///< the bulk porosity wanted
  std::uint64_t pilot_count = 4000;      ///< spheres in each pilot
  double initial_porosity = 0.45;        ///< phi_0 of Eq. 3.3
  std::uint64_t seed = 1;                ///< the scene's seed, the same for every pilot
  packer::RearrangementSpec rearrangement;  ///< the scene's controls; porosity_index is the one varied
  AnalysisSpec analysis;                 ///< how each pilot's bulk porosity is measured
};

/// Packs `pilot_count` spheres of `sizes` in a cube about as tall as wide for a ladder of I from 1 to N_s
/// (rearrangement.stable_sites: 1, 2, 3, 5, 8, 12, 16, 20, ... below it, and N_s), bisects between the two neighbouring
/// rungs that bracket the target down to neighbouring indices, and picks the I whose bulk porosity is nearest the
/// target; `on_pilot` hears of each pilot as it is measured. A target the pilots do not reach (to 0.002) is a common::SettingError naming
/// [packing] target_porosity with the range they reach; pilots too small for a bulk window, one naming
/// [packing] pilot_count.
Calibration calibrate_porosity_index(const PilotSpec& spec, const packer::SizeDistribution& sizes,
                                     const std::function<void(const Pilot&)>& on_pilot = {});

/// [correlation] placement = "even_solid": how much shallower than the placement the packing will be, so that the
/// field can be read where the spheres will lie (packer::Correlation::vertical_scale). A pilot: the spheres of
/// `placed` (read where placed) in a column [0, w) x [0, w) of the full depth, w chosen for about `pilot_count`
/// spheres (at least three of the largest diameters, at most the period), rearranged as the scene says and periodic
/// with period w; the scale is (1 - phi_0) / (1 - phi), phi the porosity of the pilot's stationary interior.
struct DepthRatioPilot {
  std::uint64_t spheres = 0;  ///< in the pilot
  double width = 0;           ///< w (m)
  double porosity = 0;        ///< of its stationary interior
  double scale = 1;           ///< (1 - phi_0) / (1 - phi), at most 1
  bool measured = true;       ///< false: the pilot packed too thin for an interior (under 4 D between the margins); scale 1
};
DepthRatioPilot depth_ratio_from_pilot(const packer::Packing& placed, const packer::RearrangementSpec& rearrangement,
                                       std::uint64_t pilot_count, double initial_porosity, const AnalysisSpec& analysis);

}  // namespace porepack::analysis
