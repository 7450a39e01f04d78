#include "packer/rearrangement.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

#include "common/interrupt.hpp"
#include "common/progress.hpp"
#include "packer/random_stream.hpp"
#include "packer/rolling.hpp"
#include "packer/size_class_grid.hpp"

namespace porepack::packer {
namespace {

// A move has removed an overlap when the gap is above -kOverlapTol of the radii sum; the rolling stage
// then treats the pair as a contact.
constexpr double kOverlapTol = 1e-10;
constexpr int kMaxAttempts = 1000;
// Overlap-removal moves one sphere may take in all its attempts before the packing stops with an error: with
// max_moves up to 10^8 and a max_step down to 1e-12 r_o a locked-in sphere could otherwise move for hours
// (issue 15). The defaults (N_m = 100, at most 1000 attempts) stay two orders of magnitude below it.
constexpr std::uint64_t kMaxMovesPerSphere = 10'000'000;
// And the whole packing: 10^6 moves, plus 10^4 a sphere and stable site (phi_0 = 0.05, the most a scene was seen
// to need, averaged 1250). Without it many spheres each just under their own budget add up to hours.
constexpr std::uint64_t kFreeMoves = 1'000'000, kMovesPerSphereAndSite = 10'000;

class Rearranger {
 public:
  Rearranger(Packing& packing, const RearrangementSpec& spec)
      : packing_(packing),
        spec_(spec),
        rng_(spec.seed, Stream::rearrangement),
        order_(height_order(packing.spheres)),  // lowest first (Fig. 1); registered spheres never move
        work_(reordered(packing, order_).spheres),  // neighbours near the front are then near in memory
        r_max_(max_radius(packing)),
        d_c_(contact_cell_edge(r_max_)),
        grid_(make_grid(packing, work_, r_max_, spec.size_classes)),
        roller_(grid_, RollingSpec{StabilityRules{spec.small_radius, spec.bridging}}) {}

  RearrangementStats run(std::vector<SupportKind>& kinds) {
    auto& sp = packing_.spheres;
    const std::size_t n = sp.size();
    std::vector<SupportKind> kind(n, SupportKind::none);
    double volume0 = 0, volume1 = 0;
    std::vector<bool> removed(n, false);
    common::Progress progress("pack", n);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = order_[k];
      volume0 += cube(work_[k].radius);
      if (!settle(static_cast<std::uint32_t>(k), kind[i])) {
        removed[i] = true;
        ++stats_.removed;
      } else {
        volume1 += cube(work_[k].radius);
      }
      sp[i] = work_[k];
      progress.update(k + 1);
    }
    progress.finish();
    stats_.volume_lost_fraction = volume0 > 0 ? 1 - volume1 / volume0 : 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!removed[i]) ++stats_.registered[std::string(to_string(kind[i]))];
    if (stats_.removed) {
      std::size_t w = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (!removed[i]) sp[w] = sp[i], kind[w++] = kind[i];
      sp.resize(w);
      kind.resize(w);
    }
    stats_.size_classes = grid_.classes();
    const double registered = static_cast<double>(n - stats_.removed);
    RearrangementStats::Travel* phases[4] = {&stats_.freeing, &stats_.descent, &stats_.choice, &stats_.total};
    for (std::size_t k = 0; k < 4; ++k)
      if (registered > 0)
        *phases[k] = {std::sqrt(travel_[k].lateral_squares / registered), travel_[k].vertical / registered,
                      std::sqrt(travel_[k].vertical_squares / registered)};
    kinds = std::move(kind);
    return stats_;
  }

 private:
  static double cube(double r) { return r * r * r; }
  static double max_radius(const Packing& p) {
    double r = 0;
    for (const auto& s : p.spheres) r = std::max(r, s.radius);
    if (!(r > 0)) throw std::invalid_argument("rearrangement needs spheres with radius > 0");
    return r;
  }
  static SizeClassGrid make_grid(const Packing& p, const std::vector<Sphere>& spheres, double r_max, int classes) {
    std::vector<double> radii(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) radii[i] = spheres[i].radius;
    const double X = p.domain.size_x, Y = p.domain.size_y, z_hi = top(p);
    // The grid's cells are a largest diameter wide: a scene whose placement is millions of them tall (phi_0 near 1)
    // or wide is refused here, naming what sets it, before SizeClassGrid's own bound.
    const auto cells = CellGrid::cells_along(X, Y, z_hi, contact_cell_edge(r_max));
    if (cells[2] >= (1 << 21))
      throw common::SettingError("packing", "initial_porosity", fmt::format(
          "the placement is {:.3g} m deep, {:.3g} largest diameters, more than the rearrangement's grid holds (2^21 cells); "
          "give a lower initial porosity or fewer spheres", z_hi, cells[2]));
    if (std::max(cells[0], cells[1]) >= (1 << 21))
      throw common::SettingError("domain", "size", fmt::format(
          "[{}, {}] m is {:.3g} largest diameters across, more than the rearrangement's grid holds (2^21 cells); give a smaller domain",
          X, Y, std::max(cells[0], cells[1])));
    return {X, Y, 0.0, z_hi, r_max, radii, SizeClassGrid::classes_for(X, Y, 0.0, z_hi, r_max, radii, classes)};
  }
  static double top(const Packing& p) {
    double z = 0;
    for (const auto& s : p.spheres) z = std::max(z, s.centre.z() + s.radius);
    return z;
  }

  struct TravelSums {
    double lateral_squares = 0, vertical = 0, vertical_squares = 0;
  };
  void add_travel(TravelSums& t, const Vec3& from, const Vec3& to) const {
    const double X = packing_.domain.size_x, Y = packing_.domain.size_y;
    double dx = to.x() - from.x(), dy = to.y() - from.y();
    dx -= X * std::round(dx / X);
    dy -= Y * std::round(dy / Y);
    const double dz = to.z() - from.z();
    t.lateral_squares += dx * dx + dy * dy;
    t.vertical += dz;
    t.vertical_squares += dz * dz;
  }

  Vec3 wrapped(const Vec3& p) const {
    return Vec3(wrap_periodic(p.x(), packing_.domain.size_x), wrap_periodic(p.y(), packing_.domain.size_y), p.z());
  }

  // Eqs. 3.9-3.10: x += delta_1 d_c, y += delta_2 d_c, delta uniform on [-1, 1]. The paper writes one
  // delta_1 for both; independent values kick in every horizontal direction, not only diagonally.
  void kick(Vec3& p, double scale) {
    const double dx = (2 * rng_.uniform() - 1) * scale * d_c_;
    const double dy = (2 * rng_.uniform() - 1) * scale * d_c_;
    p = wrapped(p + Vec3(dx, dy, 0));
  }

  // Moves p along O_t (Eqs. 3.4-3.8) until it overlaps no registered sphere and not the floor.
  bool remove_overlaps(Vec3& p, double r) {
    for (int move = 0; move <= spec_.max_moves; ++move) {
      if (++sphere_moves_ > kMaxMovesPerSphere) throw_stuck(p, r);
      if (stats_.moves > packing_moves_) throw_too_many_moves();
      if ((move & 4095) == 4095) common::throw_if_interrupted();  // max_moves may be 10^8 for one sphere
      Vec3 o = Vec3::Zero();
      bool overlapping = false;
      if (p.z() - r < -kOverlapTol * r) {
        o.z() += r - p.z();
        overlapping = true;
      }
      overlapping |= roller_.overlaps(p, r, kOverlapTol, o);
      if (!overlapping) return true;
      if (move == spec_.max_moves) break;
      const double len = o.norm();
      if (len > spec_.max_step) o *= spec_.max_step / len;
      if (!(len > 0)) o = Vec3(0, 0, spec_.max_step);  // opposed overlaps cancel exactly: step up
      p = wrapped(p + o);
      ++stats_.moves;
    }
    return false;
  }

  [[noreturn]] void throw_too_many_moves() const {
    throw common::SettingError("packing", "max_moves", fmt::format(
        "the packing has taken {} overlap-removal moves by its sphere {} of {} (in settling order), more than the {} allowed for "
        "{} spheres with {} stable sites each; with max_moves = {} moves before a kick and moves of at most {:.3g} m (max_step) "
        "locked-in spheres move on for long: lower max_moves or raise max_step (defaults 100 and 1 r_o)",
        stats_.moves, current_ + 1, work_.size(), packing_moves_, work_.size(), spec_.stable_sites, spec_.max_moves, spec_.max_step));
  }

  [[noreturn]] void throw_stuck(const Vec3& p, double r) const {
    throw common::SettingError("packing", "max_moves", fmt::format(
        "sphere {} of {} in settling order (radius {:.4g} m, now at z = {:.4g} m) still overlaps its neighbours after {} overlap-removal moves and {} kicks "
        "of its own; with max_moves = {} moves before a kick and moves of at most {:.3g} m (max_step) it may never come free: "
        "lower max_moves or raise max_step (defaults 100 and 1 r_o)",
        current_ + 1, work_.size(), r, p.z(), kMaxMovesPerSphere, sphere_kicks_, spec_.max_moves, spec_.max_step));
  }

  // Finds N_s stable sites for sphere i (of work_), registers it at site I; false if it had to be given up.
  bool settle(std::uint32_t i, SupportKind& kind_out) {
    current_ = i;
    sphere_moves_ = 0;
    sphere_kicks_ = 0;
    auto& s = work_[i];
    Vec3 p = wrapped(s.centre);
    double r = s.radius;
    int kicks = 0;
    bool shrunk = false;
    auto& sites = sites_;  // kept across spheres: allocating them for each sphere cost about 1% of the time
    auto& heights = heights_;
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      if (remove_overlaps(p, r)) {
        sites.clear();
        // Once I sites are found, a lower site cannot be the I-th highest, so a descent stops as soon
        // as it is below the I-th highest so far (it only goes down): the same site is chosen. Only a
        // sphere balanced exactly on top of another (a random roll-off direction) would draw from the
        // stream differently, and so change later kicks. This shortens rlp (I = 1); rcp (I = N_s)
        // never has I sites before its last descent.
        double stop_below = -std::numeric_limits<double>::infinity();
        const auto rank = static_cast<std::size_t>(spec_.porosity_index);
        bool first_descent_found = false;
        for (int t = 0; t < spec_.stable_sites; ++t) {
          Vec3 q = p;
          if (t > 0) {
            kick(q, spec_.site_spread);
            if (!remove_overlaps(q, r)) continue;
          }
          const auto site = roller_.roll(q, r, rng_, stop_below);
          if (site.stopped) {
            ++stats_.stopped_descents;
            continue;
          }
          if (site.kind == SupportKind::none) {
            ++stats_.failed_descents;
            continue;
          }
          sites.push_back(site);
          if (t == 0) first_descent_found = true;
          if (spec_.stop_early && sites.size() >= rank) {
            heights.clear();
            for (const auto& x : sites) heights.push_back(x.centre.z());
            std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(rank - 1), heights.end(), std::greater<>());
            // The margin: snapping onto a contact circle may lift a centre by up to the contact
            // tolerance (1e-9 of a radii sum) or an overlap left within kOverlapTol.
            stop_below = heights[rank - 1] - 1e-8 * (r + r_max_);
          }
        }
        if (!sites.empty()) {
          stats_.sites_found += sites.size();
          const Vec3 first_site = first_descent_found ? sites.front().centre : p;
          std::stable_sort(sites.begin(), sites.end(), [](const RollResult& a, const RollResult& b) { return a.centre.z() > b.centre.z(); });
          const auto& chosen = sites[std::min<std::size_t>(spec_.porosity_index, sites.size()) - 1];
          add_travel(travel_[0], s.centre, p);
          add_travel(travel_[1], p, first_site);
          add_travel(travel_[2], first_site, first_descent_found ? chosen.centre : first_site);
          add_travel(travel_[3], s.centre, chosen.centre);
          s.centre = chosen.centre;
          s.radius = r;
          kind_out = chosen.kind;
          grid_.insert(i, s.centre, s.radius);
          return true;
        }
      }
      kick(p, 1.0);
      ++stats_.kicks;
      ++sphere_kicks_;
      if (++kicks % spec_.kicks_before_shrink == 0) {  // locked in (Fig. 2)
        r *= 1 - spec_.shrink;
        ++stats_.shrinks;
        if (!shrunk) ++stats_.shrunk_spheres;
        shrunk = true;
      }
    }
    return false;
  }

  Packing& packing_;
  const RearrangementSpec& spec_;
  RandomStream rng_;
  std::vector<std::uint32_t> order_;  // processing order: order_[k] is the packing index of work_[k]
  std::vector<Sphere> work_;          // the spheres in that order; the grid's ids index it
  double r_max_, d_c_;
  SizeClassGrid grid_;
  Roller roller_;
  RearrangementStats stats_;
  TravelSums travel_[4];           // freeing, descent, choice, total (RearrangementStats::Travel)
  std::vector<RollResult> sites_;  // settle()'s sites and their heights
  std::vector<double> heights_;
  std::uint32_t current_ = 0;        // the sphere settle() works on (index into work_)
  std::uint64_t sphere_moves_ = 0;   // its overlap-removal moves so far, against kMaxMovesPerSphere
  std::uint64_t sphere_kicks_ = 0;
  std::uint64_t packing_moves_ = kFreeMoves + kMovesPerSphereAndSite * work_.size() * static_cast<std::uint64_t>(spec_.stable_sites);
};

}  // namespace

RearrangementStats rearrange(Packing& packing, const RearrangementSpec& spec, std::vector<SupportKind>* kinds) {
  if (spec.stable_sites < 1 || spec.porosity_index < 1 || spec.porosity_index > spec.stable_sites)
    throw std::invalid_argument(fmt::format("need 1 <= I <= N_s, got I = {}, N_s = {}", spec.porosity_index, spec.stable_sites));
  if (spec.size_classes < 0 || spec.size_classes > 8)
    throw std::invalid_argument(fmt::format("need 0 <= size_classes <= 8, got {}", spec.size_classes));
  if (spec.max_moves < 1 || !(spec.max_step > 0) || spec.kicks_before_shrink < 1 || !(spec.shrink > 0 && spec.shrink < 1))
    throw std::invalid_argument("need N_m >= 1, O_t,m > 0, kicks_before_shrink >= 1 and 0 < shrink < 1");
  if (packing.spheres.empty()) return {};
  std::vector<SupportKind> kind;
  RearrangementStats stats;
  {
    Rearranger rearranger(packing, spec);
    stats = rearranger.run(kind);
  }
  // Checked after the rearranger's grid and copy of the spheres are freed: the check makes a grid of its own.
  stats.stability_violations = unstable_spheres(packing, kind, StabilityRules{spec.small_radius, spec.bridging}).size();
  if (kinds) *kinds = std::move(kind);
  return stats;
}

}  // namespace porepack::packer
