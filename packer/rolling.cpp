#include "packer/rolling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>

#include <Eigen/Dense>

#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
// A gap below this fraction of the radii sum is a contact.
constexpr double kContactTol = 1e-9;
// Arc events closer than this (radians) to the start are the start itself.
constexpr double kPhiMin = 1e-12;
// The fraction of an arc searched first (Descent::advance): 0.2 to 0.35 ran 9% faster than the whole
// arc at once, 0.1 4% faster (20 000 uniform spheres, rcp, fastest of 9 runs each).
constexpr double kFirstPiece = 0.3;

const Vec3 kUp(0, 0, 1);

// A registered sphere as seen from the rolling one: the image centre next to it and R = r + r_j.
struct Obstacle {
  Vec3 centre;
  double reach;  // R = r_i + r_j, the centre distance at contact
  double radius;
  std::uint64_t rank;  // SizeClassGrid::for_each_near's rank
};

// First phi in [0, end] where F(phi) = a cos(phi) + b sin(phi) + c enters F <= 0 (F' < 0 there).
// A start already at or inside F = 0 (a contact, or an overlap within the tolerance that overlap
// removal leaves) that the arc goes into, F' < 0, or curves into, F' ~ 0 and F'' < 0, counts as an
// entry at phi = 0. Returns +inf when there is none. `cos_end`, if given, is cos(end).
double first_entry(double a, double b, double c, double end, double cos_end = -2) {
  const double f0 = a + c;
  const double scale = std::abs(a) + std::abs(b) + std::abs(c);
  if (f0 <= 1e-12 * scale && (b < 0 || (b <= 1e-12 * scale && a > 0))) return 0.0;
  // Most candidates miss the circle (|c| > rho): tell them without hypot, by more than rounding.
  const double rho2 = a * a + b * b;
  if (c * c > rho2 * (1 + 1e-12)) return kInf;
  // Of the rest, 42% enter beyond `end` (20 000 uniform spheres, rcp). The entering root psi + alpha
  // (below) has cosine and sine (a x - b s, b x + a s) / rho with x = cos(alpha), s = sin(alpha):
  // a root clearly in (pi, 2 pi), or clearly past `end` <= pi, is told without atan2, acos and hypot,
  // by margins far above rounding, so the answer is the one the exact code gives. Only away from a
  // tangency (|x| < 1 - 1e-9 gives 4e-5 < alpha < pi - 4e-5), where that code takes this root alone.
  if (end <= kPi) {
    const double r = std::sqrt(rho2), x = -c / r;
    if (std::abs(x) < 1 - 1e-9) {
      const double s = std::sqrt(1 - x * x);
      if (b * x + a * s < -1e-9 * r || a * x - b * s < (cos_end - 1e-9) * r) return kInf;
    }
  }
  const double rho = std::hypot(a, b);
  if (!(rho > 0)) return kInf;
  const double x = -c / rho;
  if (x > 1 || x < -1) return kInf;
  const double psi = std::atan2(b, a), alpha = std::acos(x);
  auto in_turn = [](double phi) {
    phi = std::fmod(phi, 2 * kPi);
    return phi < 0 ? phi + 2 * kPi : phi;
  };
  // F = rho cos(phi - psi) + c has F' = -rho sin(alpha) at psi + alpha and +rho sin(alpha) at
  // psi - alpha. Away from a tangency the first root enters and the second leaves, beyond what
  // rounding in the test below could change, so the test is needed only near one.
  if (alpha > 1e-6 && alpha < kPi - 1e-6) {
    const double phi = in_turn(psi + alpha);
    return phi < kPhiMin || phi > end ? kInf : phi;
  }
  double best = kInf;
  for (double phi : {psi + alpha, psi - alpha}) {
    phi = in_turn(phi);
    if (phi < kPhiMin || phi > end) continue;
    if (-a * std::sin(phi) + b * std::cos(phi) > 0) continue;  // leaving, not entering
    best = std::min(best, phi);
  }
  return best;
}

// An arc p(phi) = m + rho (cos(phi) e1 + sin(phi) e2), phi in [0, end].
struct Arc {
  Vec3 m, e1, e2;
  double rho = 0, end = 0;
  Vec3 at(double phi) const { return m + rho * (std::cos(phi) * e1 + std::sin(phi) * e2); }
  // Axis-aligned bounds of the piece [from, to] of the arc (0 <= from < to <= pi): its ends, and along
  // each axis the circle's extreme where it lies inside the piece. A direction (cos t, sin t) is
  // inside (from, to) when sin t > 0 and cos(to) < cos t < cos(from).
  void bounds(double from, double to, Vec3& lo, Vec3& hi) const {
    const Vec3 a = at(from), b = at(to);
    lo = a.cwiseMin(b);
    hi = a.cwiseMax(b);
    const double cos_from = std::cos(from), cos_to = std::cos(to);
    for (int k = 0; k < 3; ++k) {
      const double n = std::sqrt(e1[k] * e1[k] + e2[k] * e2[k]);
      if (!(n > 0)) continue;
      const double c = e1[k] / n, s = e2[k] / n;  // the direction of the maximum; the minimum is opposite
      if (s > 0 && c > cos_to && c < cos_from) hi[k] = std::max(hi[k], m[k] + rho * n);
      if (-s > 0 && -c > cos_to && -c < cos_from) lo[k] = std::min(lo[k], m[k] - rho * n);
    }
    // Rounding must not shrink the box below the arc.
    lo.array() -= 1e-12 * rho;
    hi.array() += 1e-12 * rho;
  }
};

}  // namespace

// The buffers of a descent, kept by the Roller so that its descents do not allocate.
struct DescentScratch {
  std::vector<Obstacle> near, touching, forced, active;
  std::vector<Contact> cs;
  std::vector<Vec3> normals;
  // The last gather, kept across descents: it serves any later query inside its box for a sphere of
  // the same radius while the grid is unchanged (the overlap test and the first contact test of a
  // descent query the same point).
  std::size_t near_count = 0;
  Vec3 near_lo = Vec3::Constant(kInf), near_hi = Vec3::Constant(-kInf);
  double near_r = -1;
  std::uint64_t near_version = 0;
  Footprint* footprint = nullptr;  // where the grid is read, when recorded (Roller::record)
};

void Footprint::add(const Vec3& lo, const Vec3& hi) {
  if (empty_) {
    lo_ = lo, hi_ = hi, empty_ = false;
    return;
  }
  for (int a = 0; a < 2; ++a) {
    const double p = period_[a];
    if (hi_[a] - lo_[a] >= p) continue;  // the whole period already
    const double d = 0.5 * (lo_[a] + hi_[a]) - 0.5 * (lo[a] + hi[a]);
    const double shift = std::abs(d) < 0.5 * p ? 0.0 : p * std::round(d / p);  // mostly the same image
    lo_[a] = std::min(lo_[a], lo[a] + shift);
    hi_[a] = std::max(hi_[a], hi[a] + shift);
  }
  lo_.z() = std::min(lo_.z(), lo.z());
  hi_.z() = std::max(hi_.z(), hi.z());
}

bool Footprint::meets(const Vec3& c) const {
  if (empty_ || c.z() < lo_.z() || c.z() > hi_.z()) return false;
  for (int a = 0; a < 2; ++a) {
    const double p = period_[a];
    if (hi_[a] - lo_[a] >= p) continue;
    // The image at or just above lo, and the one before it in case the division rounded.
    const double m = std::ceil((lo_[a] - c[a]) / p);
    const double x0 = c[a] + (m - 1) * p, x1 = c[a] + m * p;
    if (!((x0 >= lo_[a] && x0 <= hi_[a]) || (x1 >= lo_[a] && x1 <= hi_[a]))) return false;
  }
  return true;
}

namespace {

class Descent {
 public:
  // r_max_ is the largest radius the grid holds (class 0's); it sets the height of a fall's search layers.
  Descent(const SizeClassGrid& grid, const RollingSpec& spec, double r, StreamReader* rng, DescentScratch& scratch)
      : grid_(grid), r_max_(grid.class_max_radius(0)), spec_(spec), r_(r),
        grow_(kept_within(r + r_max_) - (r + r_max_)), rng_(rng), sc_(scratch), buf_(scratch.near) {
    if (sc_.near_r != r || sc_.near_version != grid.version()) {  // the kept gather is stale: none
      sc_.near_count = 0;
      sc_.near_lo = Vec3::Constant(kInf), sc_.near_hi = Vec3::Constant(-kInf);
    }
  }

  // Eqs. 3.4-3.8: adds to `push`, in gather order, (R - d) times the unit vector towards p from each
  // registered sphere that p overlaps by more than `tolerance` of the radii sum.
  bool overlaps(const Vec3& p, double tolerance, Vec3& push) {
    if (!inside(p)) gather(p, p);
    bool any = false;
    for (const auto& o : near()) {
      const Vec3 delta = p - o.centre;
      const double d2 = delta.squaredNorm();
      if (d2 >= o.reach * o.reach * (1 - tolerance) * (1 - tolerance)) continue;
      const double d = std::sqrt(d2);
      any = true;
      // Coincident centres have no overlap direction: push straight up, which the descent undoes.
      const Vec3 dir = d > 1e-12 * o.reach ? Vec3(delta / d) : Vec3(0, 0, 1);
      push += (o.reach - d) * dir;
    }
    return any;
  }

  RollResult run(Vec3 p, double stop_below) {
    RollResult out;
    auto& forced = sc_.forced;  // contacts a curved path would enter at once: roll on them too
    auto& cs = sc_.cs;
    auto& active = sc_.active;
    forced.clear();
    for (out.events = 0; out.events < spec_.max_events; ++out.events) {
      if (p.z() < stop_below) {
        out.stopped = true;
        break;
      }
      const bool on_floor = p.z() - r_ <= kContactTol * r_;
      const auto& touching = contacts(p);  // unchanged by the motion below: only contacts() writes it
      cs.clear();
      for (const auto& o : touching) cs.push_back({o.centre, o.radius});
      out.kind = stable_kind(p, r_, cs, on_floor, spec_.rules);
      if (out.kind != SupportKind::none) break;

      // Which contacts to keep: gravity projected onto the cone of feasible directions.
      project(p, touching, active);
      for (const auto& f : forced)
        if (std::none_of(active.begin(), active.end(), [&](const Obstacle& a) { return same(a, f); })) active.push_back(f);
      forced.clear();
      if (active.size() >= 3) {
        // Pinned by three contacts that no rule names: a frictionless equilibrium, or a lock that no
        // descent can leave; the caller kicks the sphere if it gives up here.
        out.kind = frictionless_equilibrium(p, cs) ? SupportKind::equilibrium : SupportKind::none;
        break;
      }

      std::optional<Obstacle> blocked;
      if (active.empty()) {
        p = fall(p);
      } else if (active.size() == 1) {
        if (!roll_on_one(p, active[0], blocked)) break;
      } else {
        const auto r = roll_on_two(p, active[0], active[1], blocked);
        if (r == Step::stuck) break;
        if (r == Step::resting) {
          // The bottom of a groove is a rest only if both contact forces push (the pair may have been forced).
          out.kind = frictionless_equilibrium(p, cs) ? SupportKind::equilibrium : SupportKind::none;
          break;
        }
      }
      if (blocked) {
        forced = active;
        forced.push_back(*blocked);
      }
    }
    if (out.events >= spec_.max_events || out.stopped) out.kind = SupportKind::none;
    out.centre = Vec3(wrap_periodic(p.x(), grid_.period_x()), wrap_periodic(p.y(), grid_.period_y()), p.z());
    return out;
  }

 private:
  enum class Step { moved, resting, stuck };

  // How far beyond a box, per axis, gather() keeps a sphere of radii sum R, and contacts() looks for one
  // about p: a contact within the tolerance lies up to (1 + kContactTol) R away, so both must agree.
  static double kept_within(double reach) { return reach * (1 + 2 * kContactTol); }

  static bool same(const Obstacle& a, const Obstacle& b) { return (a.centre - b.centre).squaredNorm() <= 1e-24 * a.reach * a.reach; }

  // Registered sphere images whose centres lie within their reach (and the contact tolerance) of the
  // box [lo, hi], into near(), straight from the grid. The filter is branchless (each candidate is
  // written, and kept by moving the end past it): which candidates pass is unpredictable, and
  // mispredicted branches made it the largest cost of a descent. The grid reports them in no
  // particular order; they are sorted into the order of a single grid of cells, which decides which
  // of two simultaneous events is taken, so that the packing does not depend on how the grid stores them.
  void gather(const Vec3& lo, const Vec3& hi) {
    if (buf_.size() < 64) buf_.resize(64);  // room for the write past the end; never shrunk
    std::size_t k = 0, room = buf_.size();
    auto take = [&](std::uint32_t, const Vec3& c, double radius, std::uint64_t rank) {
      const double reach = r_ + radius;
      const double far = kept_within(reach);
      const bool keep = (c.x() >= lo.x() - far) & (c.x() <= hi.x() + far) & (c.y() >= lo.y() - far) &
                        (c.y() <= hi.y() + far) & (c.z() >= lo.z() - far) & (c.z() <= hi.z() + far);
      buf_[k] = {c, reach, radius, rank};
      k += keep;
      if (k == room) buf_.resize(room = 2 * k);
    };
    // for_each_near finds every centre within r + r_j of its box; the keep test reaches the contact
    // tolerance beyond that, so the box it is given is grown by as much (grow_).
    grid_.for_each_near(lo - Vec3::Constant(grow_), hi + Vec3::Constant(grow_), r_, take);
    if (sc_.footprint) {  // every centre kept lies within (r + r_max)(1 + 2 kContactTol) of the box
      const Vec3 m = Vec3::Constant((r_ + r_max_) * (1 + 1e-6));
      sc_.footprint->add(lo - m, hi + m);
    }
    const auto by_rank = [](const Obstacle& a, const Obstacle& b) { return a.rank < b.rank; };
    if (k <= 16) {
      for (std::size_t i = 1; i < k; ++i)  // insertion sort: a handful
        for (std::size_t m = i; m > 0 && by_rank(buf_[m], buf_[m - 1]); --m) std::swap(buf_[m], buf_[m - 1]);
    } else {
      std::sort(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(k), by_rank);
    }
    sc_.near_count = k, sc_.near_lo = lo, sc_.near_hi = hi, sc_.near_r = r_, sc_.near_version = grid_.version();
  }

  // The spheres of the last gather, and whether p lies in the box it was made for.
  std::span<const Obstacle> near() const { return {buf_.data(), sc_.near_count}; }
  bool inside(const Vec3& p) const { return (p.array() >= sc_.near_lo.array()).all() && (p.array() <= sc_.near_hi.array()).all(); }

  // The contacts at p. After a motion, p lies in the box the motion gathered (unless rounding put it
  // a hair outside), so near() already holds every candidate, in the order a new gather would give.
  const std::vector<Obstacle>& contacts(const Vec3& p) {
    const bool inside = this->inside(p);
    if (!inside) gather(p, p);
    auto& touching = sc_.touching;
    touching.clear();
    for (const auto& o : near()) {
      const double far = kept_within(o.reach);
      if (inside && ((o.centre.array() < p.array() - far).any() || (o.centre.array() > p.array() + far).any())) continue;
      if ((p - o.centre).squaredNorm() <= o.reach * o.reach * (1 + kContactTol) * (1 + kContactTol)) touching.push_back(o);
    }
    return touching;
  }

  // The contacts with a positive multiplier in the projection of -e_z onto {d : d.n_j >= 0}.
  void project(const Vec3& p, const std::vector<Obstacle>& touching, std::vector<Obstacle>& out) const {
    out.clear();
    const std::size_t n = touching.size();
    auto& normals = sc_.normals;
    normals.resize(n);
    for (std::size_t j = 0; j < n; ++j) normals[j] = (p - touching[j].centre).normalized();
    auto feasible = [&](const Vec3& d) {
      for (const auto& nj : normals)
        if (d.dot(nj) < -1e-12) return false;
      return true;
    };
    if (feasible(-kUp)) return;
    for (std::size_t i = 0; i < n; ++i) {
      const double mu = normals[i].z();
      if (mu > 0 && feasible(-kUp + mu * normals[i])) return out.push_back(touching[i]);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double c = normals[i].dot(normals[j]);
        if (1 - c * c < 1e-14) continue;
        const double mi = (normals[i].z() - c * normals[j].z()) / (1 - c * c);
        const double mj = (normals[j].z() - c * normals[i].z()) / (1 - c * c);
        if (mi > 0 && mj > 0 && feasible(-kUp + mi * normals[i] + mj * normals[j])) {
          out.push_back(touching[i]);
          return out.push_back(touching[j]);
        }
      }
    // No subset of one or two keeps descending: three or more contacts hold it.
    if (touching.size() >= 3) out = touching;
  }

  // Vertical drop to the first contact or the floor, searched one layer at a time. The drop is the
  // smallest over every sphere below, so the layers' height changes only the time: layers of one
  // largest radii sum r + r_max ran 7 to 8% faster than two (20 000 spheres, rcp, uniform and sigma =
  // 0.5, medians of 5), half of one as fast, a quarter slower.
  Vec3 fall(const Vec3& p) {
    double best = p.z() - r_;  // drop to the floor
    const double layer = r_max_ + r_;
    // Nothing is touched above the highest centre below, plus both radii: the scan starts there
    // instead of stepping through the empty space between the start and the packing's surface.
    const double ceiling = grid_.highest_contact(p.x(), p.y(), r_);
    for (double s0 = std::max(0.0, p.z() - ceiling); s0 < best; s0 += layer) {
      const double s1 = std::min(best, s0 + layer);
      gather(Vec3(p.x(), p.y(), p.z() - s1), Vec3(p.x(), p.y(), p.z() - s0));
      for (const auto& o : near()) {
        const double h2 = (p.head<2>() - o.centre.head<2>()).squaredNorm();
        if (h2 >= o.reach * o.reach) continue;
        const double top = o.centre.z() + std::sqrt(o.reach * o.reach - h2);  // centre height at contact
        if (top > p.z() + kContactTol * o.reach) continue;                    // below it already, or beside
        best = std::min(best, std::max(0.0, p.z() - top));
      }
    }
    if (sc_.footprint) {  // the drop read every sphere within reach of its path (the ceiling only saves time)
      const double m = (r_ + r_max_) * (1 + 1e-6);
      sc_.footprint->add(Vec3(p.x() - m, p.y() - m, p.z() - best - m), Vec3(p.x() + m, p.y() + m, p.z() + m));
    }
    return Vec3(p.x(), p.y(), p.z() - best);
  }

  // Moves p along the arc to its first event; returns the angle moved (0 when `blocked` is set).
  // Most events come early (20 000 uniform spheres, rcp: 37% in the first tenth of the arc, 63% in the
  // first fifth), so the spheres are gathered for a first piece of the arc, and for the rest only if
  // nothing stops the sphere in that piece. Every sphere that the arc meets in a piece lies in that
  // piece's box, so the first event is the same as over the whole arc.
  double advance(Vec3& p, const Arc& arc, const std::vector<Obstacle>& rolling,
                 const std::vector<std::array<double, 3>>& releases, std::optional<Obstacle>& blocked) {
    // The floor, z(phi) - r = 0, and the contact forces that fall to zero do not need the neighbours.
    double best = std::min(arc.end, first_entry(arc.rho * arc.e1.z(), arc.rho * arc.e2.z(), arc.m.z() - r_, arc.end));
    for (const auto& f : releases) {
      if (f[0] + f[2] <= 0) continue;  // the multiplier starts at zero: the projection already decided
      best = std::min(best, std::max(kPhiMin, first_entry(f[0], f[1], f[2], best)));
    }
    double from = 0;
    for (const double piece_end : {kFirstPiece * arc.end, arc.end}) {
      const double to = std::min(piece_end, best);
      if (from > 0 && !(to > from)) continue;  // the first piece always runs: a sphere may block at the start
      Vec3 lo, hi;
      arc.bounds(from, to, lo, hi);
      gather(lo, hi);
      double cos_best = std::cos(best);
      for (const auto& o : near()) {
        // |p(phi) - c|^2 - R^2 = |w|^2 + rho^2 - R^2 + 2 rho (w.e1 cos + w.e2 sin), w = m - c; scaled by 1/(2 rho R).
        const Vec3 w = arc.m - o.centre;
        const double reach_all = arc.rho + o.reach;
        if (w.squaredNorm() > reach_all * reach_all) continue;  // cannot touch any point of the circle
        if (std::any_of(rolling.begin(), rolling.end(), [&](const Obstacle& r) { return same(r, o); })) continue;
        const double s = 1.0 / (2 * arc.rho * o.reach);
        const double phi = first_entry(2 * arc.rho * w.dot(arc.e1) * s, 2 * arc.rho * w.dot(arc.e2) * s,
                                       (w.squaredNorm() + arc.rho * arc.rho - o.reach * o.reach) * s, best, cos_best);
        if (phi < kPhiMin) {
          blocked = o;
          return 0.0;
        }
        if (phi < best) best = phi, cos_best = std::cos(best);
      }
      if (best <= to) break;  // stopped in this piece
      from = to;
    }
    p = arc.at(best);
    return best;
  }

  bool roll_on_one(Vec3& p, const Obstacle& a, std::optional<Obstacle>& blocked) {
    Vec3 n = (p - a.centre).normalized();
    const double nh = n.head<2>().norm();
    if (!(n.z() > 0)) return false;
    Vec3 h;
    if (nh < 1e-12) {  // balanced on top: roll off in a random direction
      const double t = 2 * kPi * rng_->uniform();
      h = Vec3(std::cos(t), std::sin(t), 0);
    } else {
      h = Vec3(n.x() / nh, n.y() / nh, 0);
    }
    Arc arc;
    arc.m = a.centre;
    arc.rho = a.reach;
    arc.e1 = n;
    arc.e2 = n.z() * h - nh * kUp;
    arc.end = std::atan2(n.z(), nh);  // down to the equator, where it leaves the sphere
    advance(p, arc, {a}, {}, blocked);
    return true;
  }

  Step roll_on_two(Vec3& p, const Obstacle& a, const Obstacle& b, std::optional<Obstacle>& blocked) {
    const Vec3 axis = b.centre - a.centre;
    const double len = axis.norm();
    if (!(len > 0)) return Step::stuck;
    const Vec3 u = axis / len;
    const double along = (a.reach * a.reach - b.reach * b.reach + len * len) / (2 * len);
    const double rho2 = a.reach * a.reach - along * along;
    if (!(rho2 > 1e-18 * a.reach * a.reach)) return Step::stuck;  // the contacts pinch it on their axis
    Arc arc;
    arc.rho = std::sqrt(rho2);
    arc.m = a.centre + along * u;
    Vec3 w = p - arc.m;
    w -= w.dot(u) * u;
    if (!(w.norm() > 1e-12 * arc.rho)) return Step::stuck;
    arc.e1 = w.normalized();
    arc.e2 = u.cross(arc.e1);
    const double tilt = arc.e2.z();
    if (std::abs(tilt) < 1e-14) {
      if (arc.e1.z() < 0) return Step::resting;  // at the bottom of the circle: a two-contact minimum
      if (rng_->uniform() < 0.5) arc.e2 = -arc.e2;  // balanced at the top: either way down
    } else if (tilt > 0) {
      arc.e2 = -arc.e2;
    }
    // Down to the bottom of the circle: z(phi) ~ cos(phi - psi) has its minimum at phi = pi + psi.
    const double psi = std::atan2(arc.e2.z(), arc.e1.z());
    arc.end = std::clamp(kPi + psi, 0.0, kPi);
    // Multipliers along the circle: mu_a ~ n_a.z - c n_b.z with c = n_a . n_b constant on the circle.
    const double c = (a.reach * a.reach + b.reach * b.reach - len * len) / (2 * a.reach * b.reach);
    auto release = [&](const Obstacle& x, const Obstacle& y) {
      const double k = arc.rho * (1 / x.reach - c / y.reach);
      return std::array<double, 3>{k * arc.e1.z(), k * arc.e2.z(),
                                   (arc.m.z() - x.centre.z()) / x.reach - c * (arc.m.z() - y.centre.z()) / y.reach};
    };
    p = arc.at(0);  // onto the circle exactly
    advance(p, arc, {a, b}, {release(a, b), release(b, a)}, blocked);
    return Step::moved;
  }

  const SizeClassGrid& grid_;
  double r_max_;
  const RollingSpec& spec_;
  double r_;
  double grow_;        // (m) how far beyond r + r_max a gather's keep test reaches: the contact tolerance
  StreamReader* rng_;  // null for Roller::overlaps, which draws nothing
  DescentScratch& sc_;
  std::vector<Obstacle>& buf_;        // gathered spheres (near()), and room beyond them
};

}  // namespace

Roller::Roller(const SizeClassGrid& grid, RollingSpec spec)
    : grid_(grid), spec_(spec), scratch_(std::make_unique<DescentScratch>()) {}

Roller::~Roller() = default;

RollResult Roller::roll(const Vec3& start, double r, StreamReader& rng, double stop_below) {
  return Descent(grid_, spec_, r, &rng, *scratch_).run(start, stop_below);
}

bool Roller::overlaps(const Vec3& p, double r, double tolerance, Vec3& push) {
  return Descent(grid_, spec_, r, nullptr, *scratch_).overlaps(p, tolerance, push);
}

void Roller::record(Footprint* footprint) { scratch_->footprint = footprint; }

void Roller::forget() { scratch_->near_r = -1; }  // no radius: the next Descent finds the kept gather stale

}  // namespace porepack::packer
