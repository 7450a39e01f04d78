// The RDF: an ideal gas gives g = 1 (the normalisation), a lattice gives its shells.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/rdf.hpp"
#include "packer/random_stream.hpp"

namespace porepack::analysis {
namespace {

using packer::Packing;
using packer::Vec3;

// 20 000 centres uniform in a 12-unit cube.
Packing ideal_gas(std::uint64_t seed) {
  packer::RandomStream rng(seed, packer::Stream::positions);
  Packing p;
  p.domain = {12, 12, 12};
  for (int i = 0; i < 20000; ++i) p.spheres.push_back({Vec3(12 * rng.uniform(), 12 * rng.uniform(), 12 * rng.uniform()), 0.1});
  return p;
}

TEST(Rdf, IdealGasIsOneEverywhere) {
  const auto p = ideal_gas(21);
  // A window thinner than the RDF range: the shells are cut by it, and the normalisation must know.
  const auto g = radial_distribution(p, {2.0, 6.0}, 1.0, 5.0, 0.25);
  ASSERT_EQ(g.r.size(), 20u);
  for (std::size_t k = 2; k < g.g.size(); ++k) {
    // Poisson error of the bin count.
    const double tol = 5.0 / std::sqrt(static_cast<double>(g.pairs[k]));
    EXPECT_NEAR(g.g[k], 1.0, tol) << "r = " << g.r[k];
  }
}

// A random subset of references, against every centre as one (nanoflann's way: the fast path against brute force):
// the same ideal gas of 20 000 centres, 1% asked for at s = 1, gives g within 5 of its stated errors of the full
// count's in every bin, with fewer references; the same seed the same subset, another seed another.
TEST(Rdf, ASubsetOfReferencesKeepsItsStatedError) {
  const auto p = ideal_gas(22);
  const auto all = radial_distribution(p, {1.0, 11.0}, 1.0, 5.0, 0.1);
  EXPECT_EQ(all.reference_spheres, all.centres);
  const auto some = radial_distribution(p, {1.0, 11.0}, 1.0, 5.0, 0.1, 0.05, 7);
  EXPECT_LT(some.reference_spheres, all.centres / 4);
  EXPECT_EQ(some.centres, all.centres);
  EXPECT_LE(some.relative_error, 0.05);
  EXPECT_GT(some.relative_error, 0.03);  // not many more references than asked for
  for (std::size_t k = 10; k < some.g.size(); ++k) {
    const double error_at = some.relative_error * some.r[10] / some.r[k];  // the shells grow as s^2: pairs too
    EXPECT_NEAR(some.g[k], all.g[k], 5 * error_at) << "r = " << some.r[k];
  }
  EXPECT_EQ(radial_distribution(p, {1.0, 11.0}, 1.0, 5.0, 0.1, 0.05, 7).pairs, some.pairs);
  EXPECT_NE(radial_distribution(p, {1.0, 11.0}, 1.0, 5.0, 0.1, 0.05, 8).pairs, some.pairs);
  // A bound looser than the whole window's count needs keeps every centre.
  EXPECT_EQ(radial_distribution(p, {1.0, 11.0}, 1.0, 5.0, 0.1, 1e-4, 7).reference_spheres, all.centres);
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
