// The cell grid against brute force (every sphere, every image within two periods), and its boundary
// cases pinned: periods of one and two cells, points on the periodic corner, z outside the grid.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "packer/cell_grid.hpp"
#include "packer/random_stream.hpp"

namespace porepack::packer {
namespace {

using Hit = std::tuple<std::uint32_t, long, long>;  // id, image index along x, along y

std::set<Hit> brute_force(const std::vector<Vec3>& pts, const Vec3& q, double cutoff, double X, double Y) {
  std::set<Hit> out;
  for (std::uint32_t j = 0; j < pts.size(); ++j)
    for (long kx = -3; kx <= 3; ++kx)
      for (long ky = -3; ky <= 3; ++ky) {
        const Vec3 p = pts[j] + Vec3(kx * X, ky * Y, 0);
        if ((p - q).norm() < cutoff) out.emplace(j, kx, ky);
      }
  return out;
}

std::set<Hit> from_grid(const CellGrid& g, const std::vector<Vec3>& pts, const Vec3& q, double cutoff, double X, double Y) {
  std::set<Hit> out;
  std::size_t reports = 0;
  g.for_each_candidate(q, cutoff, [&](std::uint32_t j, const Vec3& shift) {
    if ((pts[j] + shift - q).norm() >= cutoff) return;
    ++reports;
    out.emplace(j, std::lround(shift.x() / X), std::lround(shift.y() / Y));
  });
  EXPECT_EQ(reports, out.size()) << "an image was reported twice";
  return out;
}

// n points uniform in [0, X) x [0, Y) x [0, Z).
std::vector<Vec3> random_points(RandomStream& rng, std::size_t n, double X, double Y, double Z) {
  std::vector<Vec3> pts(n);
  for (auto& p : pts) p = Vec3(X * rng.uniform(), Y * rng.uniform(), Z * rng.uniform());
  return pts;
}
// A grid over z in [0, Z] with cell edges >= `edge`, holding every point (id = index).
CellGrid grid_holding(const std::vector<Vec3>& pts, double X, double Y, double Z, double edge) {
  CellGrid g(X, Y, 0.0, Z, edge, pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) g.insert(i, pts[i]);
  return g;
}

struct GridCase {
  double X, Y, edge, cutoff;
};

class GridVsBruteForce : public ::testing::TestWithParam<GridCase> {};

TEST_P(GridVsBruteForce, SameNeighboursEveryImageOnce) {
  const auto c = GetParam();
  RandomStream rng(11, Stream::positions);
  const auto pts = random_points(rng, 300, c.X, c.Y, 5.0);
  const auto g = grid_holding(pts, c.X, c.Y, 5.0, c.edge);
  for (int q = 0; q < 200; ++q) {
    // Query points also outside [0, X) and below/above the grid.
    const Vec3 p((2 * rng.uniform() - 0.5) * c.X, (2 * rng.uniform() - 0.5) * c.Y, 7.0 * rng.uniform() - 1.0);
    ASSERT_EQ(from_grid(g, pts, p, c.cutoff, c.X, c.Y), brute_force(pts, p, c.cutoff, c.X, c.Y)) << "query " << q;
  }
}

INSTANTIATE_TEST_SUITE_P(Periods, GridVsBruteForce,
                         ::testing::Values(GridCase{10, 10, 1, 1},      // many cells
                                           GridCase{10, 7, 1, 0.5},     // cutoff below the edge
                                           GridCase{2.0, 2.0, 1, 1},    // two cells: the domain two diameters wide
                                           GridCase{1.5, 3.0, 1, 1},    // one cell along x
                                           GridCase{0.7, 0.7, 1, 1},    // period below the cutoff: several images
                                           GridCase{10, 10, 1, 2.5}));  // cutoff over two edges (the RDF)

TEST(CellGrid, CellEdgesAreAtLeastTheMinimum) {
  CellGrid g(10.0, 7.3, 0.0, 4.0, 1.1, 1);
  EXPECT_EQ(g.cells_x(), 9);
  EXPECT_EQ(g.cells_y(), 6);
  EXPECT_GE(g.edge_x(), 1.1);
  EXPECT_GE(g.edge_y(), 1.1);
  EXPECT_EQ(g.edge_z(), 1.1);
}

// A sparse packing (two spheres in a period 10^4 edges wide) gets cells of about 8 a sphere, at least 10^6 in all,
// not 10^8 or more (the pack fuzzer's sparse lattice, fuzz/corpus/pack/regression-sparse-lattice-cell-grid), and its
// queries stay right.
TEST(CellGrid, ASparsePackingGetsLargerCells) {
  const double X = 1e4, Y = 1e4;
  const std::vector<Vec3> pts = {Vec3(1, 1, 1), Vec3(X - 0.5, 1, 1.2)};
  CellGrid g(X, Y, 0, 500, 1, pts.size());
  EXPECT_LE(double(g.cells_x()) * g.cells_y() * g.cells_z(), 1.1e6);  // 10^6 and the rounding of each axis
  EXPECT_GE(g.edge_z(), 1.0);
  for (std::uint32_t i = 0; i < pts.size(); ++i) g.insert(i, pts[i]);
  for (const Vec3& q : {Vec3(0.2, 1, 1), Vec3(X - 0.2, 1.5, 1.1), Vec3(5000, 5000, 250)})
    EXPECT_EQ(from_grid(g, pts, q, 2.0, X, Y), brute_force(pts, q, 2.0, X, Y));
}

TEST(CellGrid, PointOnThePeriodicCornerIsFoundFromEveryCorner) {
  const double X = 4, Y = 4;
  const std::vector<Vec3> pts = {Vec3(0, 0, 1), Vec3(std::nextafter(X, 0.0), std::nextafter(Y, 0.0), 1)};
  CellGrid g(X, Y, 0, 2, 1, pts.size());
  for (std::uint32_t i = 0; i < pts.size(); ++i) g.insert(i, pts[i]);
  for (const Vec3& q : {Vec3(0.1, 0.1, 1), Vec3(X - 0.1, 0.1, 1), Vec3(0.1, Y - 0.1, 1), Vec3(X - 0.1, Y - 0.1, 1)}) {
    EXPECT_EQ(from_grid(g, pts, q, 0.5, X, Y), brute_force(pts, q, 0.5, X, Y));
    EXPECT_EQ(from_grid(g, pts, q, 0.5, X, Y).size(), 2u);
  }
}

TEST(CellGrid, WrapPeriodicNeverReturnsThePeriod) {
  EXPECT_EQ(wrap_periodic(-1e-20, 1.0), 0.0);
  EXPECT_EQ(wrap_periodic(1.0, 1.0), 0.0);
  EXPECT_EQ(wrap_periodic(-1.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_periodic(2.25, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(wrap_periodic(-0.25, 1.0), 0.75);
}

TEST(CellGrid, MoveAndRemoveKeepQueriesRight) {
  const double X = 6, Y = 6;
  RandomStream rng(5, Stream::positions);
  auto pts = random_points(rng, 100, X, Y, 6);
  auto g = grid_holding(pts, X, Y, 6, 1);
  for (std::uint32_t i = 0; i < pts.size(); i += 2) {
    pts[i] = Vec3(X * rng.uniform(), Y * rng.uniform(), 6 * rng.uniform());
    g.move(i, pts[i]);
  }
  std::vector<Vec3> kept;
  for (std::uint32_t i = 0; i < pts.size(); ++i) {
    if (i % 3 == 0) g.remove(i);
    EXPECT_EQ(g.contains(i), i % 3 != 0);
  }
  for (int q = 0; q < 50; ++q) {
    const Vec3 p(X * rng.uniform(), Y * rng.uniform(), 6 * rng.uniform());
    auto expected = brute_force(pts, p, 1.0, X, Y);
    std::erase_if(expected, [](const Hit& h) { return std::get<0>(h) % 3 == 0; });
    EXPECT_EQ(from_grid(g, pts, p, 1.0, X, Y), expected);
  }
}

TEST(CellGrid, RejectsBadGeometry) {
  EXPECT_THROW(CellGrid(0.0, 1.0, 0, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(CellGrid(1.0, 1.0, 1, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(CellGrid(1.0, 1.0, 0, 1, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace porepack::packer
