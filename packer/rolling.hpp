#pragma once
// Where a sphere rolls: the descent of Sec. III.B from an overlap-free position to a stable site.
//
// The sphere moves under gravity over the registered spheres, which do not move, as a frictionless
// rigid body in slow motion: it falls until it touches something, rolls on one sphere, then in the
// groove of two, until one of the stability rules (packer/stability.hpp) holds. Every path is exact
// geometry: a vertical drop, an arc of a great circle about one sphere, or an arc of the circle of
// centres that keep contact with two spheres. Along an arc every event (a new contact, the floor, the
// equator of the sphere rolled on, a contact force falling to zero) solves a cos(phi) + b sin(phi) = c
// in closed form, so the sphere stops exactly at contact and never passes through anything.
//
// Which contacts it rolls on is decided at each step by projecting gravity onto the cone of directions
// that do not enter any contact (a non-negative least-squares over at most three contact normals): the
// contacts with a positive multiplier are the ones it keeps. A zero projection is a static equilibrium.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "packer/packing.hpp"
#include "packer/size_class_grid.hpp"
#include "packer/stability.hpp"

namespace porepack::packer {

class StreamReader;
struct DescentScratch;

/// The part of the registered packing that some descents and overlap tests read (m): every registered sphere
/// they could have found has a periodic image of its centre in the box. x and y are unwrapped about the first
/// box added, and cover the whole period once the boxes spread over one. A sphere registered outside it cannot
/// have changed what they found, which is what lets spheres be settled on threads out of turn (rearrangement).
class Footprint {
 public:
  Footprint(double period_x, double period_y) : period_{period_x, period_y} {}
  void clear() { empty_ = true; }
  /// Adds the box [lo, hi] (m); lo and hi may lie outside the period.
  void add(const Vec3& lo, const Vec3& hi);
  /// Whether some periodic image of `centre` (m) lies in the footprint.
  bool meets(const Vec3& centre) const;

 private:
  double period_[2];
  bool empty_ = true;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
};

/// Parameters of the descent.
struct RollingSpec {
  StabilityRules rules;
  int max_events = 1000;  ///< motions tried before giving up (degenerate configurations); then kind = none
};

/// Where the descent ended.
struct RollResult {
  Vec3 centre;                          ///< final centre, x and y wrapped into the period
  SupportKind kind = SupportKind::none;  ///< rule that holds there; none if the descent gave up or was stopped
  int events = 0;                       ///< motions made (drops and arcs)
  bool stopped = false;                 ///< went below `stop_below` (then kind = none)
};

/// Rolls spheres over the registered spheres held in `grid` (their centres and radii as inserted).
class Roller {
 public:
  Roller(const SizeClassGrid& grid, RollingSpec spec);
  ~Roller();

  /// Descends from `start` (which must not overlap registered spheres or the floor beyond the contact
  /// tolerance) to a stable site. `draws` break exact symmetries (a sphere balanced on top of another).
  /// A descent only goes down, so once its centre is below `stop_below` (m) its site will be too: it
  /// stops there (RollResult::stopped) for a caller that has no use for lower sites.
  RollResult roll(const Vec3& start, double r, StreamReader& draws, double stop_below = -std::numeric_limits<double>::infinity());

  /// Whether a sphere of radius r (m) at p overlaps a registered sphere by more than `tolerance` of
  /// the radii sum; adds O_t of Eqs. 3.4-3.8 for those overlaps to `push` (m): the sum of (R - d) n,
  /// n the unit vector from each towards p. It gathers the neighbours as a descent does, so a
  /// descent from p that follows does not gather them again.
  bool overlaps(const Vec3& p, double r, double tolerance, Vec3& push);

  /// From now on adds to `footprint` where each query reads the grid (null: no longer).
  void record(Footprint* footprint);
  /// Drops the gather kept across queries, so that the next query reads the grid itself (and is recorded).
  void forget();

 private:
  const SizeClassGrid& grid_;
  RollingSpec spec_;
  std::unique_ptr<DescentScratch> scratch_;
};

}  // namespace porepack::packer
