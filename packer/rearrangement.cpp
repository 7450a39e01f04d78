#include "packer/rearrangement.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/interrupt.hpp"
#include "common/machine.hpp"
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

// What settling one sphere found and did, kept until its turn comes to be applied (Rearranger::commit). Spheres
// are settled on threads out of turn against the packing as it was; the result is the sequential one when no
// sphere registered since came to rest where this settling read the packing (its footprint), and it read the
// stream's numbers from where the spheres before it stopped. Otherwise it is settled again.
struct alignas(64) Settled {  // a cache line of its own: threads write neighbouring ones
  enum class End { registered, removed, error };
  explicit Settled(double period_x, double period_y) : footprint(period_x, period_y) {}
  void reset(std::uint32_t k, std::uint64_t from, std::size_t registered_before, std::uint64_t moves) {
    sphere = k, done = false, draws_from = draws_to = from, seen = registered_before, moves_before = moves;
    end = End::registered, error = nullptr, shrunk = false, stale = false, over_budget = false;
    moves_made = kicks = shrinks = failed_descents = sites_found = stopped_descents = 0;
    footprint.clear();
  }
  std::uint32_t sphere = 0;                    // index into the settling order
  bool done = false;                           // worked out (perhaps against a packing that has since changed)
  bool stale = false;                          // worked out, and found not to be the sequential order's
  std::uint64_t draws_from = 0, draws_to = 0;  // the rearrangement stream's numbers it read, [from, to)
  std::size_t seen = 0;                        // spheres registered when it started (Rearranger::log_)
  std::uint64_t moves_before = 0;              // the packing's overlap-removal moves taken as made before it
  End end = End::registered;
  std::exception_ptr error;                    // End::error: what a sequential run throws here, if the rest is exact
  bool over_budget = false;                    // End::error on the packing's move budget (else one sphere's own)
  Vec3 freed = Vec3::Zero(), first_site = Vec3::Zero(), centre = Vec3::Zero();  // End::registered
  double radius = 0;
  SupportKind kind = SupportKind::none;
  std::uint64_t moves_made = 0, kicks = 0, shrinks = 0, failed_descents = 0, sites_found = 0, stopped_descents = 0;
  bool shrunk = false;
  bool choice_from_first = false;  // the first descent found a site (the choice among the N_s is measured from it)
  Footprint footprint;  // where it read the registered spheres (recorded only with more than one thread)
};

// What every settling reads and none writes while spheres are settled.
struct Setting {
  const Domain& domain;
  const RearrangementSpec& spec;
  const std::vector<Sphere>& work;  // the spheres in settling order, as placed (and as registered, before)
  const SizeClassGrid& grid;
  double r_max, d_c;
  std::uint64_t packing_moves;  // the packing's overlap-removal moves allowed in all
};

// Settles one sphere at a time against the registered spheres: Fig. 1 for one sphere. One for each thread,
// since the roller's buffers and the sites are its own.
class Settler {
 public:
  Settler(const Setting& setting, bool record)
      : set_(setting),
        roller_(setting.grid, RollingSpec{StabilityRules{setting.spec.small_radius, setting.spec.bridging}}),
        recording_(record) {}

  // Finds N_s stable sites for sphere out.sphere and picks site I, into `out`; reads the stream from out.draws_from.
  // `record`: keep its footprint (a sphere settled in its turn, with nothing ahead, needs none).
  void settle(Settled& out, const DrawnStream& drawn, bool record = true) {
    StreamReader draws(drawn, out.draws_from);
    out_ = &out;
    draws_ = &draws;
    roller_.forget();  // what a gather kept belongs to another sphere's footprint
    roller_.record(recording_ && record ? &out.footprint : nullptr);
    try {
      out.end = find_site() ? Settled::End::registered : Settled::End::removed;
    } catch (const common::SettingError&) {
      out.end = Settled::End::error;
      out.error = std::current_exception();
    }
    out.draws_to = draws.position();
    out.done = true;
  }

 private:
  Vec3 wrapped(const Vec3& p) const {
    return Vec3(wrap_periodic(p.x(), set_.domain.size_x), wrap_periodic(p.y(), set_.domain.size_y), p.z());
  }

  // Eqs. 3.9-3.10: x += delta_1 d_c, y += delta_2 d_c, delta uniform on [-1, 1]. The paper writes one
  // delta_1 for both; independent values kick in every horizontal direction, not only diagonally.
  void kick(Vec3& p, double scale) {
    const double dx = (2 * draws_->uniform() - 1) * scale * set_.d_c;
    const double dy = (2 * draws_->uniform() - 1) * scale * set_.d_c;
    p = wrapped(p + Vec3(dx, dy, 0));
  }

  // Moves p along O_t (Eqs. 3.4-3.8) until it overlaps no registered sphere and not the floor.
  bool remove_overlaps(Vec3& p, double r) {
    const auto& spec = set_.spec;
    for (int move = 0; move <= spec.max_moves; ++move) {
      if (++sphere_moves_ > kMaxMovesPerSphere) throw_stuck(p, r);
      if (out_->moves_before + out_->moves_made > set_.packing_moves) throw_too_many_moves();
      if ((move & 4095) == 4095) common::throw_if_interrupted();  // max_moves may be 10^8 for one sphere
      Vec3 o = Vec3::Zero();
      bool overlapping = false;
      if (p.z() - r < -kOverlapTol * r) {
        o.z() += r - p.z();
        overlapping = true;
      }
      overlapping |= roller_.overlaps(p, r, kOverlapTol, o);
      if (!overlapping) return true;
      if (move == spec.max_moves) break;
      const double len = o.norm();
      if (len > spec.max_step) o *= spec.max_step / len;
      if (!(len > 0)) o = Vec3(0, 0, spec.max_step);  // opposed overlaps cancel exactly: step up
      p = wrapped(p + o);
      ++out_->moves_made;
    }
    return false;
  }

  [[noreturn]] void throw_too_many_moves() const {
    const auto& spec = set_.spec;
    out_->over_budget = true;
    throw common::SettingError("packing", "max_moves", fmt::format(
        "the packing has taken {} overlap-removal moves by its sphere {} of {} (in settling order), more than the {} allowed for "
        "{} spheres with {} stable sites each; with max_moves = {} moves before a kick and moves of at most {:.3g} m (max_step) "
        "locked-in spheres move on for long: lower max_moves or raise max_step (defaults 100 and 1 r_o)",
        out_->moves_before + out_->moves_made, out_->sphere + 1, set_.work.size(), set_.packing_moves, set_.work.size(),
        spec.stable_sites, spec.max_moves, spec.max_step));
  }

  [[noreturn]] void throw_stuck(const Vec3& p, double r) const {
    throw common::SettingError("packing", "max_moves", fmt::format(
        "sphere {} of {} in settling order (radius {:.4g} m, now at z = {:.4g} m) still overlaps its neighbours after {} overlap-removal moves and {} kicks "
        "of its own; with max_moves = {} moves before a kick and moves of at most {:.3g} m (max_step) it may never come free: "
        "lower max_moves or raise max_step (defaults 100 and 1 r_o)",
        out_->sphere + 1, set_.work.size(), r, p.z(), kMaxMovesPerSphere, out_->kicks, set_.spec.max_moves, set_.spec.max_step));
  }

  // The sphere's N_s stable sites and site I, into out_; false if it had to be given up.
  bool find_site() {
    const auto& spec = set_.spec;
    Settled& out = *out_;
    sphere_moves_ = 0;
    const auto& s = set_.work[out.sphere];
    Vec3 p = wrapped(s.centre);
    double r = s.radius;
    int kicks = 0;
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
        const auto rank = static_cast<std::size_t>(spec.porosity_index);
        bool first_descent_found = false;
        for (int t = 0; t < spec.stable_sites; ++t) {
          Vec3 q = p;
          if (t > 0) {
            kick(q, spec.site_spread);
            if (!remove_overlaps(q, r)) continue;
          }
          const auto site = roller_.roll(q, r, *draws_, stop_below);
          if (site.stopped) {
            ++out.stopped_descents;
            continue;
          }
          if (site.kind == SupportKind::none) {
            ++out.failed_descents;
            continue;
          }
          sites.push_back(site);
          if (t == 0) first_descent_found = true;
          if (spec.stop_early && sites.size() >= rank) {
            heights.clear();
            for (const auto& x : sites) heights.push_back(x.centre.z());
            std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(rank - 1), heights.end(), std::greater<>());
            // The margin: snapping onto a contact circle may lift a centre by up to the contact
            // tolerance (1e-9 of a radii sum) or an overlap left within kOverlapTol.
            stop_below = heights[rank - 1] - 1e-8 * (r + set_.r_max);
          }
        }
        if (!sites.empty()) {
          out.sites_found += sites.size();
          out.freed = p;
          out.first_site = first_descent_found ? sites.front().centre : p;
          std::stable_sort(sites.begin(), sites.end(), [](const RollResult& a, const RollResult& b) { return a.centre.z() > b.centre.z(); });
          const auto& chosen = sites[std::min<std::size_t>(spec.porosity_index, sites.size()) - 1];
          out.centre = chosen.centre;
          out.radius = r;
          out.kind = chosen.kind;
          out.choice_from_first = first_descent_found;
          return true;
        }
      }
      kick(p, 1.0);
      ++out.kicks;
      if (++kicks % spec.kicks_before_shrink == 0) {  // locked in (Fig. 2)
        r *= 1 - spec.shrink;
        ++out.shrinks;
        out.shrunk = true;
      }
    }
    return false;
  }

  const Setting& set_;
  Roller roller_;
  bool recording_;  // footprints kept (more than one thread)
  std::vector<RollResult> sites_;  // find_site()'s sites and their heights
  std::vector<double> heights_;
  Settled* out_ = nullptr;       // the sphere being settled
  StreamReader* draws_ = nullptr;
  std::uint64_t sphere_moves_ = 0;  // its overlap-removal moves so far, against kMaxMovesPerSphere
};

// Threads that run one task together, again and again: the caller and threads - 1 others. Between tasks they
// spin a while (a round of the rearrangement is a few spheres, tens of microseconds, less than waking a sleeping
// thread takes), then sleep, so that a long serial stretch, or a machine busy with other work, loses no core.
class Crew {
 public:
  explicit Crew(int threads)
      : spin_limit_(threads <= common::usable_cores() ? 4000 : 16), errors_(static_cast<std::size_t>(std::max(threads, 1))) {
    for (int t = 1; t < threads; ++t) others_.emplace_back([this, t] { serve(t); });
  }
  Crew(const Crew&) = delete;
  Crew& operator=(const Crew&) = delete;
  ~Crew() {
    stop_ = true;
    round_.fetch_add(1, std::memory_order_release);
    round_.notify_all();
    for (auto& t : others_) t.join();
  }
  // Runs task(t) on every thread t (the caller's is 0) and returns when all have; rethrows the first error.
  void run(const std::function<void(int)>& f) {
    task_ = &f;
    busy_.store(static_cast<int>(others_.size()), std::memory_order_relaxed);
    round_.fetch_add(1, std::memory_order_release);
    round_.notify_all();
    std::exception_ptr mine;
    try {
      f(0);
    } catch (...) {
      mine = std::current_exception();
    }
    for (int spins = 0;; ++spins) {
      const int busy = busy_.load(std::memory_order_acquire);
      if (busy == 0) break;
      if (spins < spin_limit_) pause(); else busy_.wait(busy, std::memory_order_acquire);
    }
    task_ = nullptr;
    if (mine) std::rethrow_exception(mine);
    for (auto& e : errors_)
      if (e) std::rethrow_exception(std::exchange(e, nullptr));
  }

 private:
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  void serve(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      for (int spins = 0;; ++spins) {
        const std::uint64_t now = round_.load(std::memory_order_acquire);
        if (now != seen) {
          seen = now;
          break;
        }
        if (spins < spin_limit_) pause(); else round_.wait(now, std::memory_order_acquire);
      }
      if (stop_) return;
      try {
        (*task_)(t);
      } catch (...) {
        errors_[static_cast<std::size_t>(t)] = std::current_exception();
      }
      if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_.notify_all();
    }
  }

  int spin_limit_;  // pauses before a thread sleeps: few where the threads outnumber the cores
  std::vector<std::exception_ptr> errors_;  // each thread's, read once it is done
  std::vector<std::thread> others_;
  std::atomic<std::uint64_t> round_{0};
  std::atomic<int> busy_{0};
  std::atomic<bool> stop_{false};
  const std::function<void(int)>* task_ = nullptr;
};

class Rearranger {
 public:
  Rearranger(Packing& packing, const RearrangementSpec& spec, int threads)
      : packing_(packing),
        spec_(spec),
        threads_(threads),
        drawn_(spec.seed, Stream::rearrangement),
        order_(height_order(packing.spheres)),  // lowest first (Fig. 1); registered spheres never move
        work_(reordered(packing, order_).spheres),  // neighbours near the front are then near in memory
        r_max_(max_radius(packing)),
        d_c_(contact_cell_edge(r_max_)),
        grid_(make_grid(packing, work_, r_max_, spec.size_classes)),
        setting_{packing.domain, spec, work_, grid_, r_max_, d_c_,
                 kFreeMoves + kMovesPerSphereAndSite * work_.size() * static_cast<std::uint64_t>(spec.stable_sites)} {}

  RearrangementStats run(std::vector<SupportKind>& kinds) {
    auto& sp = packing_.spheres;
    const std::size_t n = sp.size();
    std::vector<SupportKind> kind(n, SupportKind::none);
    std::vector<bool> removed(n, false);
    // Spheres worked out ahead of their turn (the window): enough that a thread that finishes early finds work, few
    // enough that they seldom come to rest in one another's way, which depends on the domain's width against a
    // sphere's reach; so the window follows the share of settlings made again (bench/threads.py).
    const std::size_t most = threads_ == 1 ? 1 : static_cast<std::size_t>(kMostAheadPerThread * threads_);
    std::size_t window = threads_ == 1 ? 1 : static_cast<std::size_t>(2 * threads_);
    // A domain only a few footprints wide (a sphere reads about (site_spread + 1.5) d_c about its start each way) would
    // have most spheres ahead come to rest where the next reads: one at a time from the start there (measured: half
    // of them at 6 d_c, a tenth at 8.3 d_c, a box (2 site_spread + 3) d_c wide being 5 d_c at the default).
    const double reach = 2 * (spec_.site_spread + 1.5) * d_c_;
    if (packing_.domain.size_x * packing_.domain.size_y < 2 * reach * reach) window = 1;
    std::uint64_t period_settled = 0, period_again = 0, serial_since = 0;
    std::vector<Settled> slots(most, Settled(packing_.domain.size_x, packing_.domain.size_y));
    std::vector<std::unique_ptr<Settler>> settlers;
    for (int t = 0; t < threads_; ++t) settlers.push_back(std::make_unique<Settler>(setting_, threads_ > 1));
    Crew crew(threads_);
    // A sphere that needs no kick reads 2 numbers for each site after its first.
    const std::uint64_t typical = 2 * static_cast<std::uint64_t>(spec_.stable_sites - 1);
    const std::uint64_t reserve = typical + 256;  // a sphere that reads beyond draws on from a copy of the generator
    std::vector<std::uint32_t> todo;
    common::Progress progress("pack", n);
    for (std::size_t next = 0; next < n;) {
      // Which spheres of the window to settle now, and from which of the stream's numbers each starts: after the
      // numbers the sphere before it read, or the typical count when that is not known yet.
      std::uint64_t from = committed_draws_;
      todo.clear();
      const std::size_t end = std::min(n, next + window);
      for (std::size_t k = next; k < end; ++k) {
        Settled& s = slots[k % most];
        if (s.done && s.sphere == k && s.draws_from == from) {
          from = s.draws_to;
          continue;
        }
        if (s.sphere == k && (s.done || s.stale)) ++stats_.settled_again, ++period_again;
        s.reset(static_cast<std::uint32_t>(k), from, log_first_ + log_.size(), committed_moves_);
        todo.push_back(static_cast<std::uint32_t>(k));
        from += typical;
      }
      period_settled += todo.size();
      drawn_.draw_until(from + reserve);
      if (todo.size() == 1) {
        settlers[0]->settle(slots[todo[0] % most], drawn_, window > 1);
      } else {
        std::atomic<std::size_t> claimed{0};
        crew.run([&](int t) {
          for (std::size_t j; (j = claimed.fetch_add(1, std::memory_order_relaxed)) < todo.size();)
            settlers[static_cast<std::size_t>(t)]->settle(slots[todo[j] % most], drawn_);
        });
      }
      // Applied in turn while each is what the sequential order gives; the first that is not is settled again.
      for (; next < end; ++next) {
        Settled& s = slots[next % most];
        if (!exact(s)) {
          s.done = false, s.stale = true;
          break;
        }
        if (s.end == Settled::End::error) std::rethrow_exception(s.error);
        commit(s, kind, removed);
        progress.update(next + 1);
      }
      if (committed_draws_ - drawn_.first() > (1u << 16)) drawn_.forget_before(committed_draws_);
      trim_log(slots, next);
      // Wider while under 1.5% are made again, narrower above 3%; one sphere at a time (no waste) where even two
      // threads' worth mostly fail, tried again every 4096 spheres.
      if (threads_ > 1 && window == 1) {
        if (++serial_since >= 4096) window = static_cast<std::size_t>(threads_), serial_since = 0, period_settled = period_again = 0;
      } else if (period_settled >= 512) {
        const double again = static_cast<double>(period_again) / static_cast<double>(period_settled);
        if (again > 0.03)
          window = window <= static_cast<std::size_t>(threads_) ? (again > 0.5 ? 1 : window) : std::max<std::size_t>(threads_, window * 3 / 4);
        else if (again < 0.015)
          window = std::min(most, window + std::max<std::size_t>(1, window / 4));
        period_settled = period_again = 0;
      }
    }
    progress.finish();
    stats_.volume_lost_fraction = volume0_ > 0 ? 1 - volume1_ / volume0_ : 0;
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
    stats_.threads = static_cast<std::uint64_t>(threads_);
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
  // The widest window, per thread.
  static constexpr int kMostAheadPerThread = 32;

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

  // Whether a settling is the one the sequential order gives now: it read the numbers from where the spheres
  // before it stopped, no sphere registered since it started lies where it read the packing, and the packing's
  // move count it assumed gives the same checks (an error only with the exact count).
  bool exact(const Settled& s) const {
    if (!s.done || s.draws_from != committed_draws_) return false;
    for (std::size_t j = s.seen - log_first_; j < log_.size(); ++j)
      if (s.footprint.meets(log_[j])) return false;
    // The packing's move budget is checked before every move: crossed with the count now known, the sequential run
    // stops there, and an error on the budget is word for word the sequential one only with the exact count.
    if (s.end == Settled::End::error && s.over_budget) return s.moves_before == committed_moves_;
    return committed_moves_ + s.moves_made <= setting_.packing_moves;
  }

  void commit(const Settled& s, std::vector<SupportKind>& kind, std::vector<bool>& removed) {
    const std::uint32_t i = order_[s.sphere];
    auto& w = work_[s.sphere];
    volume0_ += cube(w.radius);
    if (s.end == Settled::End::registered) {
      add_travel(travel_[0], w.centre, s.freed);
      add_travel(travel_[1], s.freed, s.first_site);
      add_travel(travel_[2], s.first_site, s.choice_from_first ? s.centre : s.first_site);
      add_travel(travel_[3], w.centre, s.centre);
      w.centre = s.centre;
      w.radius = s.radius;
      kind[i] = s.kind;
      grid_.insert(s.sphere, s.centre, s.radius);
      log_.push_back(s.centre);
      volume1_ += cube(s.radius);
    } else {
      removed[i] = true;
      ++stats_.removed;
    }
    packing_.spheres[i] = w;
    stats_.moves += s.moves_made;
    stats_.kicks += s.kicks;
    stats_.shrinks += s.shrinks;
    stats_.shrunk_spheres += s.shrunk;
    stats_.failed_descents += s.failed_descents;
    stats_.sites_found += s.sites_found;
    stats_.stopped_descents += s.stopped_descents;
    committed_moves_ += s.moves_made;
    committed_draws_ = s.draws_to;
  }

  // Drops the registrations that every settling still to be applied (sphere `next` on) started after.
  void trim_log(const std::vector<Settled>& slots, std::size_t next) {
    std::size_t oldest = log_first_ + log_.size();
    for (const auto& s : slots)
      if (s.sphere >= next && (s.done || s.stale)) oldest = std::min(oldest, s.seen);
    if (oldest - log_first_ < 4096) return;
    log_.erase(log_.begin(), log_.begin() + static_cast<std::ptrdiff_t>(oldest - log_first_));
    log_first_ = oldest;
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

  Packing& packing_;
  const RearrangementSpec& spec_;
  int threads_;
  DrawnStream drawn_;                 // the rearrangement stream, drawn ahead of the spheres that read it
  std::vector<std::uint32_t> order_;  // processing order: order_[k] is the packing index of work_[k]
  std::vector<Sphere> work_;          // the spheres in that order; the grid's ids index it
  double r_max_, d_c_;
  SizeClassGrid grid_;
  Setting setting_;
  RearrangementStats stats_;
  TravelSums travel_[4];            // freeing, descent, choice, total (RearrangementStats::Travel)
  double volume0_ = 0, volume1_ = 0;  // solid volume before and after shrinking (m^3 / (4 pi / 3))
  std::uint64_t committed_draws_ = 0, committed_moves_ = 0;  // the stream's numbers and moves of the spheres applied
  std::vector<Vec3> log_;           // centres registered, from the log_first_-th on
  std::size_t log_first_ = 0;
};

}  // namespace

RearrangementStats rearrange(Packing& packing, const RearrangementSpec& spec, std::vector<SupportKind>* kinds) {
  if (spec.stable_sites < 1 || spec.porosity_index < 1 || spec.porosity_index > spec.stable_sites)
    throw std::invalid_argument(fmt::format("need 1 <= I <= N_s, got I = {}, N_s = {}", spec.porosity_index, spec.stable_sites));
  if (spec.threads < 0) throw std::invalid_argument(fmt::format("need threads >= 0, got {}", spec.threads));
  if (spec.size_classes < 0 || spec.size_classes > 8)
    throw std::invalid_argument(fmt::format("need 0 <= size_classes <= 8, got {}", spec.size_classes));
  if (spec.max_moves < 1 || !(spec.max_step > 0) || spec.kicks_before_shrink < 1 || !(spec.shrink > 0 && spec.shrink < 1))
    throw std::invalid_argument("need N_m >= 1, O_t,m > 0, kicks_before_shrink >= 1 and 0 < shrink < 1");
  if (packing.spheres.empty()) return {};
  std::vector<SupportKind> kind;
  RearrangementStats stats;
  const int threads = spec.threads > 0 ? spec.threads : common::usable_cores();
  {
    Rearranger rearranger(packing, spec, threads);
    stats = rearranger.run(kind);
  }
  // Checked after the rearranger's grid and copy of the spheres are freed: the check makes a grid of its own.
  const common::Stopwatch check;
  stats.stability_violations = unstable_spheres(packing, kind, StabilityRules{spec.small_radius, spec.bridging}, 1e-9, threads).size();
  stats.check_seconds = check.seconds();
  if (kinds) *kinds = std::move(kind);
  return stats;
}

}  // namespace porepack::packer
