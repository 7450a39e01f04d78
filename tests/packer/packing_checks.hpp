#pragma once
// Checks shared by the rearrangement tests and the hard-case suite: a packing that is overlap-free, finite, inside
// its periodic cell and on or above the floor, with every sphere's rule holding.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/contacts.hpp"
#include "packer/rearrangement.hpp"
#include "packer/stability.hpp"

namespace porepack::packer {

inline RearrangementSpec spec_for(double r_o) {
  RearrangementSpec s;
  s.max_step = r_o;
  s.small_radius = 0.2 * r_o;
  return s;
}

inline void expect_valid(const Packing& p, const std::vector<SupportKind>& kinds, const RearrangementSpec& spec,
                  const RearrangementStats& stats) {
  ASSERT_EQ(kinds.size(), p.spheres.size());
  for (const auto& s : p.spheres) {
    ASSERT_TRUE(std::isfinite(s.centre.x()) && std::isfinite(s.centre.y()) && std::isfinite(s.centre.z()) && std::isfinite(s.radius));
    ASSERT_GE(s.centre.x(), 0);
    ASSERT_LT(s.centre.x(), p.domain.size_x);
    ASSERT_GE(s.centre.y(), 0);
    ASSERT_LT(s.centre.y(), p.domain.size_y);
  }
  const auto contacts = analysis::find_contacts(p, 0.0);
  EXPECT_LE(contacts.max_overlap_relative, 1e-9);
  EXPECT_LE(contacts.max_floor_penetration_relative, 1e-9);
  EXPECT_TRUE(unstable_spheres(p, kinds, StabilityRules{spec.small_radius, spec.bridging}).empty());
  EXPECT_EQ(stats.stability_violations, 0u);
  EXPECT_EQ(stats.removed, 0u);
  for (auto k : kinds) ASSERT_NE(k, SupportKind::none);
}

}  // namespace porepack::packer
