// The RDF: an ideal gas gives g = 1 (the normalisation), a lattice gives its shells.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/rdf.hpp"
#include "packer/random_stream.hpp"

namespace porepack::analysis {
namespace {

using packer::Packing;
using packer::Vec3;

TEST(Rdf, IdealGasIsOneEverywhere) {
  packer::RandomStream rng(21, packer::Stream::positions);
  Packing p;
  p.domain = {12, 12, 12};
  for (int i = 0; i < 20000; ++i) p.spheres.push_back({Vec3(12 * rng.uniform(), 12 * rng.uniform(), 12 * rng.uniform()), 0.1});
  // A window thinner than the RDF range: the shells are cut by it, and the normalisation must know.
  const auto g = radial_distribution(p, {2.0, 6.0}, 1.0, 5.0, 0.25);
  ASSERT_EQ(g.r.size(), 20u);
  for (std::size_t k = 2; k < g.g.size(); ++k) {
    // Poisson error of the bin count.
    const double tol = 5.0 / std::sqrt(static_cast<double>(g.pairs[k]));
    EXPECT_NEAR(g.g[k], 1.0, tol) << "r = " << g.r[k];
  }
}

TEST(Rdf, SimpleCubicLatticeShells) {
  Packing p;
  p.domain = {10, 10, 10};
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k) p.spheres.push_back({Vec3(i + 0.5, j + 0.5, k + 0.5), 0.5});
  const auto g = radial_distribution(p, {0.0, 10.0}, 1.0, 2.5, 0.05);
  auto bin_of = [&](double r) { return static_cast<std::size_t>(r / 0.05); };
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double r_lo = k * 0.05, r_hi = r_lo + 0.05;
    bool shell = false;
    for (double s : {1.0, std::sqrt(2.0), std::sqrt(3.0), 2.0, std::sqrt(5.0), std::sqrt(6.0)}) shell |= s >= r_lo && s < r_hi;
    if (shell) EXPECT_GT(g.g[k], 1.0) << g.r[k]; else EXPECT_EQ(g.pairs[k], 0u) << g.r[k];
  }
  // In a window of the whole (non-periodic in z) lattice, the 800 interior-ish spheres see
  // 6 neighbours at distance 1 except those in the top and bottom layers, which see 5.
  EXPECT_EQ(g.pairs[bin_of(1.0)], 1000u * 6 - 200);
}

TEST(Rdf, ClipsAtHalfThePeriod) {
  Packing p;
  p.domain = {4, 6, 10};
  for (int i = 0; i < 10; ++i) p.spheres.push_back({Vec3(0.3 * i, 0.5, i), 0.1});
  const auto g = radial_distribution(p, {0.0, 10.0}, 1.0, 5.0, 0.1);
  EXPECT_NEAR(g.max_used, 2.0, 1e-12);
  EXPECT_EQ(g.r.size(), 20u);
}

}  // namespace
}  // namespace porepack::analysis
