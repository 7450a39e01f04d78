// The descent on hand-built beds with analytic answers, and its degenerate cases.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "packer/random_stream.hpp"
#include "packer/rolling.hpp"
#include "packer/size_class_grid.hpp"

namespace porepack::packer {
namespace {

// Registered spheres in a 10 x 10 periodic box, and a roller over them.
class Bed {
 public:
  explicit Bed(std::vector<Sphere> spheres, double small_radius = 0.2, double period = 10)
      : spheres_(std::move(spheres)), grid_(period, period, 0, 20, 1.0, radii(spheres_), 1),
        roller_(grid_, RollingSpec{StabilityRules{small_radius, true}}), rng_(1, Stream::rearrangement) {
    for (std::uint32_t i = 0; i < spheres_.size(); ++i) {
      spheres_[i].centre.x() = wrap_periodic(spheres_[i].centre.x(), period);
      spheres_[i].centre.y() = wrap_periodic(spheres_[i].centre.y(), period);
      grid_.insert(i, spheres_[i].centre, spheres_[i].radius);
    }
  }
  RollResult drop(const Vec3& from, double r, double stop_below = -std::numeric_limits<double>::infinity()) {
    rng_.draw_until(rng_.end() + 64);  // a drop reads at most a few
    StreamReader draws(rng_, rng_.end() - 64);
    return roller_.roll(from, r, draws, stop_below);
  }
  // Smallest gap to any bed sphere (any image), relative to the radii sum.
  double min_gap(const Vec3& p, double r, double period = 10) const {
    double g = 1e300;
    for (const auto& s : spheres_)
      for (int kx = -1; kx <= 1; ++kx)
        for (int ky = -1; ky <= 1; ++ky) {
          const double d = (p - s.centre - Vec3(kx * period, ky * period, 0)).norm();
          g = std::min(g, (d - r - s.radius) / (r + s.radius));
        }
    return g;
  }

 private:
  static std::vector<double> radii(const std::vector<Sphere>& spheres) {
    std::vector<double> r;
    for (const auto& s : spheres) r.push_back(s.radius);
    return r;
  }
  std::vector<Sphere> spheres_;
  SizeClassGrid grid_;
  Roller roller_;
  DrawnStream rng_;
};

// Three unit spheres touching in a triangle on the floor, centred on (cx, cy).
std::vector<Sphere> triangle(double cx, double cy) {
  const double h = std::sqrt(3.0);
  const Vec3 centroid(1, h / 3, 0);
  std::vector<Sphere> s = {{Vec3(0, 0, 1), 1}, {Vec3(2, 0, 1), 1}, {Vec3(1, h, 1), 1}};
  for (auto& x : s) x.centre += Vec3(cx, cy, 0) - centroid;
  return s;
}
const double kNest = 1 + std::sqrt(8.0 / 3.0);  // centre height of a unit sphere nested on the triangle

TEST(Rolling, FallsToTheFloor) {
  Bed bed({});
  const auto r = bed.drop(Vec3(3, 4, 7.5), 0.5);
  EXPECT_EQ(r.kind, SupportKind::floor);
  EXPECT_NEAR(r.centre.z(), 0.5, 1e-15);
  EXPECT_EQ(r.centre.x(), 3);
}

TEST(Rolling, DroppedOnTheNestLandsInIt) {
  Bed bed(triangle(5, 5));
  const auto r = bed.drop(Vec3(5, 5, 9), 1.0);
  EXPECT_EQ(r.kind, SupportKind::three_point);
  EXPECT_NEAR(r.centre.z(), kNest, 1e-12);
  EXPECT_NEAR(r.centre.x(), 5, 1e-12);
  EXPECT_NEAR(r.centre.y(), 5, 1e-12);
}

TEST(Rolling, ADescentStopsOnlyBelowItsStopHeight) {
  Bed bed(triangle(5, 5));
  const Vec3 from(4.3, 4.6, 9);
  const auto full = bed.drop(from, 1.0);
  // Above the nest: the descent stops on the way, with no site.
  const auto stopped = bed.drop(from, 1.0, kNest + 0.1);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.kind, SupportKind::none);
  EXPECT_GE(stopped.centre.z(), kNest);
  // Just below it: the same descent, to the same site.
  const auto kept = bed.drop(from, 1.0, kNest - 1e-9);
  EXPECT_FALSE(kept.stopped);
  EXPECT_EQ(kept.kind, full.kind);
  EXPECT_EQ(kept.centre, full.centre);
  EXPECT_EQ(kept.events, full.events);
}

TEST(Rolling, RollsFromOneSphereIntoTheGrooveAndTheNest) {
  Bed bed(triangle(5, 5));
  // Above the first sphere, off the nest: it drops onto one sphere, rolls into the groove of two and
  // along it into the nest, by exact arcs.
  const auto r = bed.drop(Vec3(4.3, 4.6, 9), 1.0);
  EXPECT_EQ(r.kind, SupportKind::three_point);
  EXPECT_NEAR(r.centre.z(), kNest, 1e-10);
  EXPECT_NEAR(r.centre.x(), 5, 1e-10);
  EXPECT_NEAR(r.centre.y(), 5, 1e-10);
  EXPECT_GE(r.events, 3);
  EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
}

TEST(Rolling, NestAcrossThePeriodicCorner) {
  Bed bed(triangle(0, 0));  // the nest sits exactly on the corner (0, 0) = (X, Y)
  for (const Vec3& from : {Vec3(0, 0, 9), Vec3(9.9, 9.8, 9), Vec3(0.2, 9.9, 9)}) {
    const auto r = bed.drop(from, 1.0);
    EXPECT_EQ(r.kind, SupportKind::three_point);
    EXPECT_NEAR(r.centre.z(), kNest, 1e-10);
    EXPECT_NEAR(std::min(r.centre.x(), 10 - r.centre.x()), 0, 1e-10);
    EXPECT_NEAR(std::min(r.centre.y(), 10 - r.centre.y()), 0, 1e-10);
    EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
  }
}

TEST(Rolling, SmallSphereNestsInTheSaddleOfTwo) {
  Bed bed({{Vec3(4, 5, 1), 1}, {Vec3(6, 5, 1), 1}}, 0.2);
  const auto r = bed.drop(Vec3(5.05, 5.3, 6), 0.1);
  EXPECT_EQ(r.kind, SupportKind::saddle);
  EXPECT_NEAR((r.centre - Vec3(4, 5, 1)).norm(), 1.1, 1e-10);
  EXPECT_NEAR((r.centre - Vec3(6, 5, 1)).norm(), 1.1, 1e-10);
}

TEST(Rolling, LargerSphereRollsOutOfTheSaddle) {
  Bed bed({{Vec3(4, 5, 1), 1}, {Vec3(6, 5, 1), 1}}, 0.2);
  const auto r = bed.drop(Vec3(5.05, 5.3, 6), 0.5);  // not below r_c: the groove is no rest
  EXPECT_EQ(r.kind, SupportKind::floor);
  EXPECT_NEAR(r.centre.z(), 0.5, 1e-12);
  EXPECT_GT(bed.min_gap(r.centre, 0.5), -1e-12);
}

TEST(Rolling, FallsThroughAWideGap) {
  Bed bed({{Vec3(3, 5, 1), 1}, {Vec3(7, 5, 1), 1}});
  const auto r = bed.drop(Vec3(5, 5, 9), 0.5);
  EXPECT_EQ(r.kind, SupportKind::floor);
  EXPECT_NEAR(r.centre.z(), 0.5, 1e-15);
}

TEST(Rolling, BalancedOnTopRollsOff) {
  Bed bed({{Vec3(5, 5, 1), 1}});
  const auto r = bed.drop(Vec3(5, 5, 9), 1.0);  // lands exactly on the top: an unstable balance
  EXPECT_EQ(r.kind, SupportKind::floor);
  EXPECT_NEAR(r.centre.z(), 1.0, 1e-12);
  EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
}

TEST(Rolling, SymmetricLandingOnTwoAtOnce) {
  Bed bed({{Vec3(4, 5, 1), 1}, {Vec3(6, 5, 1), 1}});
  const auto r = bed.drop(Vec3(5, 5, 9), 1.0);  // touches both at the same instant, at the groove's top
  EXPECT_EQ(r.kind, SupportKind::floor);
  EXPECT_TRUE(std::isfinite(r.centre.x()) && std::isfinite(r.centre.y()) && std::isfinite(r.centre.z()));
  EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
}

TEST(Rolling, CollinearSupportsDoNotStall) {
  Bed bed({{Vec3(3, 5, 1), 1}, {Vec3(5, 5, 1), 1}, {Vec3(7, 5, 1), 1}});
  for (double y : {5.0, 5.0 + 1e-13, 5.4}) {
    const auto r = bed.drop(Vec3(5, y, 9), 1.0);
    EXPECT_NE(r.kind, SupportKind::none);
    EXPECT_TRUE(std::isfinite(r.centre.z()));
    EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
  }
}

TEST(Rolling, BridgeOnALateralContact) {
  // A unit sphere rolling off a low sphere into a tall one that stands beside it.
  Bed bed({{Vec3(4, 5, 1), 1}, {Vec3(5.6, 6.2, 1), 1}, {Vec3(5.9, 4.1, 2.6), 1}, {Vec3(5.9, 4.1, 1), 0.6}});
  const auto r = bed.drop(Vec3(5.0, 5.0, 9), 1.0);
  EXPECT_NE(r.kind, SupportKind::none);
  EXPECT_GT(bed.min_gap(r.centre, 1.0), -1e-12);
}

TEST(Rolling, AContactWithinTheToleranceInACellBeyondTheReachIsSeen) {
  // A contact lies up to (1 + 1e-9) R away, R = r + r_j, while the grid promises only the centres within
  // R of a query, plus a slack of 1e-9 of a cell. For a sphere much larger than the grid's (r = 8, r_j =
  // 1) the tolerance, 9e-9, is larger than that slack, 2.1e-9 of the 40 / 19 cell: a contact at
  // (1 + 6e-10) R just past a cell face was missed until the descent's queries were grown by the
  // tolerance. Here that contact is the lateral one of a bridge, so the sphere is stable where it
  // starts, with no motion; when it was missed the sphere rolled into it and found it one event later.
  const double period = 40, r = 8, R = r + 1;
  const double face = 10 * period / 19;  // a face of the grid's cells along x (19 cells of 40 / 19)
  const double px = face - R - 3.8e-9;   // the query reaches face - 1.7e-9 with the slack, and stops there
  const Vec3 p(px, 20, 10);
  const double h = std::sqrt(R * R - 18);
  const Vec3 lateral(px + R * (1 + 6e-10), 20, 10);  // 1.6e-9 past the face
  ASSERT_GT(lateral.x(), face);
  Bed bed({{Vec3(px - 3, 23, 10 - h), 1}, {Vec3(px - 3, 17, 10 - h), 1}, {lateral, 1}}, 0.2, period);
  const auto rest = bed.drop(p, r);
  EXPECT_EQ(rest.kind, SupportKind::bridge);
  EXPECT_EQ(rest.events, 0);
  EXPECT_EQ(rest.centre, p);
}

TEST(Xy, TriangleContainmentAndDegenerateTriangles) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_TRUE(xy_in_triangle(Vec3(0.5, 0.5, 7), a, b, c));
  EXPECT_TRUE(xy_in_triangle(Vec3(1, 0, 0), a, b, c));  // on an edge
  EXPECT_FALSE(xy_in_triangle(Vec3(1.5, 1.5, 0), a, b, c));
  EXPECT_FALSE(xy_in_triangle(Vec3(1, 0, 0), a, b, Vec3(3, 0, 1)));  // collinear: holds nothing
}

}  // namespace
}  // namespace porepack::packer
