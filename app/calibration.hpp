#pragma once
// target_porosity: choose the porosity index I for a wanted bulk porosity from pilot packings.
#include <vector>

#include "scene/scene.hpp"

namespace porepack::app {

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

/// Packs `scene.packing.pilot_count` spheres of the scene's size distribution (cubic domain, same
/// seed, same controls) for a ladder of I from 1 to N_s, and picks the I nearest the target. A target
/// outside the range the pilots reach is an InputError that quotes the range.
Calibration calibrate_porosity_index(const scene::Scene& scene);

}  // namespace porepack::app
