#pragma once
// Where a sphere is moved: the iterative rearrangement of Sec. III.B (the paper's Fig. 1).
//
// Unregistered spheres are taken lowest first. Each is moved along the vector sum O_t of its overlaps
// with registered spheres and the floor (Eqs. 3.4-3.8), at most O_t,m a move, until it overlaps
// nothing; after N_m moves without success it gets a random horizontal kick (Eqs. 3.9-3.10), and after
// `kicks_before_shrink` kicks it is locked in (Fig. 2) and shrinks by 10%. Overlap-free, it rolls to a
// stable site (packer/rolling.hpp); this is repeated from N_s starting points, the sites are ordered
// by height, z(1) > ... > z(N_s), and the porosity index I picks site I. The sphere is registered there
// and never moves again.
//
// With more than one thread, spheres later in the order are settled ahead of their turn against the packing as it
// was, and applied in turn only where nothing registered since lies where they read it, and where they read the
// random numbers the spheres before them left: the packing is the one thread's, bit for bit.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "packer/packing.hpp"
#include "packer/stability.hpp"

namespace porepack::packer {

/// Controls of the rearrangement. Lengths in metres.
struct RearrangementSpec {
  int stable_sites = 1;          ///< N_s, stable sites found per sphere
  int porosity_index = 1;        ///< I, 1 <= I <= N_s: the site taken (larger I, lower site)
  int max_moves = 100;           ///< N_m, overlap-removal moves before a kick
  double max_step = 0;           ///< O_t,m (m): largest overlap-removal move (the paper: about r_o)
  double small_radius = 0;       ///< r_c (m): smaller spheres are stable in the saddle of two (0.2 r_o)
  bool bridging = true;          ///< register bridged spheres (lateral support)
  int kicks_before_shrink = 10;  ///< kicks after which a sphere counts as locked in and shrinks
  double shrink = 0.1;           ///< fraction of the radius lost in each shrink (the paper: 10%)
  double site_spread = 1.0;      ///< starting points of sites 2..N_s: horizontal offsets up to this many d_c
  std::uint64_t seed = 1;        ///< scene seed (rearrangement stream)
  bool stop_early = true;        ///< stop descents that cannot give the I-th site (exact; off only to test that)
  int threads = 1;               ///< threads that settle spheres, 0: as many as the machine has. Speed only: any number gives the same packing, bit for bit
  int size_classes = 0;          ///< classes of radii held apart (SizeClassGrid), 0 to 8; 0: by the radii. Speed only: any value gives the same packing (fewer are built if cells of their edges would outnumber the spheres 16 to 1)
};

/// What the rearrangement did.
struct RearrangementStats {
  std::map<std::string, std::uint64_t> registered;  ///< spheres registered under each rule
  std::uint64_t moves = 0;            ///< overlap-removal moves
  std::uint64_t kicks = 0;            ///< random horizontal kicks (Eqs. 3.9-3.10)
  std::uint64_t shrunk_spheres = 0;   ///< spheres that shrank at least once
  std::uint64_t shrinks = 0;          ///< shrinks in all
  double volume_lost_fraction = 0;    ///< solid volume lost to shrinking (and removal) / initial solid volume
  std::uint64_t failed_descents = 0;  ///< descents that gave up in a degenerate configuration (then kicked)
  std::uint64_t sites_found = 0;      ///< stable sites found (N_s per sphere when none fails or stops)
  std::uint64_t stopped_descents = 0; ///< descents stopped below the I-th highest site already found (they could not be chosen)
  std::uint64_t removed = 0;          ///< spheres given up on after 1000 attempts (should stay 0)
  std::uint64_t size_classes = 1;     ///< classes of radii the registered spheres were held in (SizeClassGrid; speed only)
  std::uint64_t stability_violations = 0;  ///< spheres whose rule fails in the finished packing (must be 0)
  double check_seconds = 0;           ///< wall time of that check (s)
  std::uint64_t threads = 1;          ///< threads that settled spheres
  std::uint64_t settled_again = 0;    ///< settlings done ahead of their turn on a thread and done again: an earlier sphere came to rest where they read the packing, or read other random numbers
  /// How far spheres travel in one phase of their settling (m), over the spheres registered.
  struct Travel {
    double lateral_rms = 0;  ///< root mean square of the horizontal displacement (periodic, the shortest)
    double vertical_mean = 0;  ///< mean of the vertical displacement (negative: down)
    double vertical_rms = 0;
  };
  /// From the placed centre to the first overlap-free point of the attempt that registered (overlap-removal
  /// moves and kicks), from there to the first descent's site, from that site to the one chosen among the
  /// N_s (0 when the first descent found none), and in all.
  Travel freeing, descent, choice, total;
};

/// Rearranges `packing` in place: positions, radii (after shrinks) and, in `kinds`, the rule each
/// sphere was registered under (index-aligned with packing.spheres). Spheres given up on are removed.
/// At the end every sphere's rule is checked again on the finished packing (stability_violations).
RearrangementStats rearrange(Packing& packing, const RearrangementSpec& spec, std::vector<SupportKind>* kinds = nullptr);

}  // namespace porepack::packer
