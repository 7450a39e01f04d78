// The meshing stage: closed geodesic spheres, periodic images against brute force, contacts and their
// treatments with exact volumes, the point in the pore space.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "analysis/porosity.hpp"
#include "common/error.hpp"
#include "meshing/contact_treatment.hpp"
#include "meshing/mesh_plan.hpp"
#include "meshing/sample_box.hpp"
#include "meshing/triangle_surface.hpp"
#include "packer/lattice.hpp"

namespace porepack::meshing {
namespace {

constexpr double kPi = std::numbers::pi;
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

TEST(GeodesicSphere, ClosedOrientedAndVolumeExactAtEveryFrequency) {
  for (int m : {1, 2, 3, 5, 8, 17}) {
    const auto s = geodesic_sphere(Vec3(1, 2, 3), 0.5, m);
    EXPECT_EQ(s.triangles.size(), 20u * m * m) << m;
    EXPECT_EQ(s.points.size(), 10u * m * m + 2) << m;  // Euler: V = F/2 + 2
    const auto r = check_surface(s);
    EXPECT_TRUE(r.closed()) << m;
    EXPECT_TRUE(r.oriented()) << m;
    EXPECT_EQ(r.degenerate, 0u) << m;
    EXPECT_NEAR(s.enclosed_volume(), ball(0.5), 1e-12 * ball(0.5)) << m;  // outward and volume-preserving
  }
}

TEST(GeodesicSphere, FrequencyFollowsTheFacetSize) {
  EXPECT_EQ(geodesic_frequency(1.0, 10.0), 2);  // never below 2
  const int m = geodesic_frequency(1.0, 0.05);
  const auto s = geodesic_sphere(Vec3::Zero(), 1.0, m);
  double longest = 0;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (s.points[t[k]] - s.points[t[(k + 1) % 3]]).norm());
  EXPECT_LT(longest, 0.05 * 1.3);  // geodesic edges vary by about 20% about the mean
  EXPECT_THROW(geodesic_frequency(0, 1), std::invalid_argument);
}

TEST(CappedCylinder, ClosedOutwardAndNearItsVolume) {
  const auto c = capped_cylinder(Vec3(0, 0, 0), Vec3(1, 1, 0), 0.1, 0.02);
  const auto r = check_surface(c);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.oriented());
  const double exact = kPi * 0.01 * std::sqrt(2.0);
  EXPECT_GT(c.enclosed_volume(), 0.99 * exact);  // inscribed polygon: slightly less
  EXPECT_LT(c.enclosed_volume(), exact);
}

TEST(TriangleSurface, AppendKeepsEachPartClosed) {
  TriangleSurface all;
  all.append(geodesic_sphere(Vec3::Zero(), 1, 4), 0);
  all.append(geodesic_sphere(Vec3(2, 0, 0), 1, 4), 1);  // touching
  EXPECT_TRUE(check_surface(all).closed());
  EXPECT_EQ(all.region.size(), all.triangles.size());
  EXPECT_NEAR(all.enclosed_volume(), 2 * ball(1), 1e-10);
}

// Brute force: every shift in -2..2 of every sphere of the tile, tested against the box.
std::multiset<std::tuple<std::uint32_t, int, int, int>> brute_images(const std::vector<PlacedSphere>& tile, const Box& box) {
  std::multiset<std::tuple<std::uint32_t, int, int, int>> out;
  const Vec3 L = box.size();
  for (const auto& s : tile)
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j)
        for (int k = -2; k <= 2; ++k) {
          const Vec3 c = s.centre + Vec3(i * L.x(), j * L.y(), k * L.z());
          double d2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double e = std::max({box.lo[a] - c[a], c[a] - box.hi[a], 0.0});
            d2 += e * e;
          }
          if (d2 <= s.radius * s.radius) out.insert({s.source, i, j, k});
        }
  return out;
}

TEST(PeriodicSample, ImagesMatchBruteForce) {
  // Random spheres in a box; the packing's lateral period is the box's, z is cut from a deeper pile.
  std::vector<packer::Sphere> spheres;
  std::uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int n = 0; n < 400; ++n) spheres.push_back({Vec3(uniform() * 4, uniform() * 3, uniform() * 10), 0.1 + 0.5 * uniform()});
  const Box box{Vec3(0, 0, 3), Vec3(4, 3, 6.5)};
  const auto tile = periodic_tile(spheres, box);
  for (const auto& s : tile) {
    EXPECT_GE(s.centre.z(), 3);
    EXPECT_LT(s.centre.z(), 6.5);
  }
  const auto images = images_meeting_box(tile, box);
  std::multiset<std::tuple<std::uint32_t, int, int, int>> got;
  for (const auto& p : images) got.insert({p.source, p.shift[0], p.shift[1], p.shift[2]});
  EXPECT_EQ(got, brute_images(tile, box));
}

TEST(PeriodicSample, SphereOnTheCornerHasEightImages) {
  const Box box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  const auto tile = periodic_tile({{Vec3(0, 0, 0), 0.2}}, box);
  ASSERT_EQ(tile.size(), 1u);
  EXPECT_EQ(images_meeting_box(tile, box).size(), 8u);
  // Exactly on the far face it wraps to the near one: one sphere, not two.
  EXPECT_EQ(periodic_tile({{Vec3(1, 0.5, 0.5), 0.2}}, box).size(), 1u);
  EXPECT_EQ(periodic_tile({{Vec3(-1e-18, 0.5, 0.5), 0.2}}, box).front().centre.x(), 0.0);
}

TEST(PeriodicSample, RejectsASphereWiderThanTheBox) {
  const Box box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
  EXPECT_THROW(periodic_tile({{Vec3(0.5, 0.5, 0.5), 0.6}}, box), common::SettingError);
  EXPECT_NO_THROW(periodic_tile({{Vec3(0.5, 0.5, 0.5), 0.5}}, box));  // SC at touching
}

// Brute force for face_clearance: every sphere's tangent planes and every near contact, with the
// z tiling's pairs found over all images.
FaceClearance brute_clearance(const std::vector<packer::Sphere>& spheres, const Box& box, double near_gap) {
  const auto tile = periodic_tile(spheres, box);
  const Vec3 size = box.size();
  FaceClearance c;
  c.faces = {1e300, 1e300, 1e300};
  c.tiling_gap = std::numeric_limits<double>::infinity();
  auto face_distance = [&](int a, double x) {
    const double u = x - box.lo[a] - size[a] * std::floor((x - box.lo[a]) / size[a]);
    return std::min(u, size[a] - u);
  };
  for (const auto& s : tile)
    for (int a = 0; a < 3; ++a)
      c.faces[a] = std::min({c.faces[a], face_distance(a, s.centre[a] - s.radius), face_distance(a, s.centre[a] + s.radius)});
  for (std::size_t i = 0; i < tile.size(); ++i) {
    for (std::size_t j = i + 1; j < tile.size(); ++j) {
      const Vec3 d = minimum_image(tile[i].centre, tile[j].centre, box);
      const double sum = tile[i].radius + tile[j].radius, gap = d.norm() - sum;
      const double dz = tile[j].centre.z() - tile[i].centre.z();
      if (std::abs(d.z() - dz) > 0.5 * size.z()) c.tiling_gap = std::min(c.tiling_gap, std::abs(gap));  // across the z face
      if (gap > near_gap * sum) continue;
      const Vec3 p = tile[i].centre + d * (tile[i].radius / sum);
      for (int a = 0; a < 3; ++a) c.faces[a] = std::min(c.faces[a], face_distance(a, p[a]));
    }
  }
  return c;
}

std::vector<packer::Sphere> random_pile(int n, double x, double y, double z, std::uint64_t seed) {
  std::vector<packer::Sphere> spheres;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  for (int k = 0; k < n; ++k) spheres.push_back({Vec3(uniform() * x, uniform() * y, uniform() * z), 0.2 + 0.2 * uniform()});
  return spheres;
}

// Mirror z faces ([mesh] z_faces = "mirror"): the box holds the packing's spheres as they are.
TEST(MirrorFaces, TheTileIsEverySphereThatMeetsTheSlabAsPackedAndHasNoImagesAlongZ) {
  const auto spheres = random_pile(400, 4, 3, 10, 21);
  Box box{Vec3(0, 0, 3), Vec3(4, 3, 6.5)};
  box.z_periodic = false;
  const auto tile = periodic_tile(spheres, box);
  std::set<std::uint32_t> want, got;
  for (std::uint32_t i = 0; i < spheres.size(); ++i)
    if (spheres[i].centre.z() > 3 - spheres[i].radius && spheres[i].centre.z() < 6.5 + spheres[i].radius) want.insert(i);
  for (const auto& s : tile) {
    got.insert(s.source);
    EXPECT_EQ(s.centre.z(), spheres[s.source].centre.z());  // not moved along z
  }
  EXPECT_EQ(got, want);
  EXPECT_GT(std::count_if(tile.begin(), tile.end(), [&](const PlacedSphere& s) { return !centred_in(s, box); }), 0);
  // The lateral images are those of brute force; along z there are none.
  std::multiset<std::tuple<std::uint32_t, int, int, int>> images, lateral;
  for (const auto& p : images_meeting_box(tile, box)) images.insert({p.source, p.shift[0], p.shift[1], p.shift[2]});
  for (const auto& t : brute_images(tile, box))
    if (std::get<3>(t) == 0) lateral.insert(t);
  EXPECT_EQ(images, lateral);
  // A sphere taller than the box but narrower than the period is allowed between mirror faces.
  Box thin{Vec3(0, 0, 3), Vec3(4, 3, 5)};
  thin.z_periodic = false;
  EXPECT_NO_THROW(periodic_tile({{Vec3(1, 1, 4), 1.4}}, thin));
  EXPECT_THROW(periodic_tile({{Vec3(1, 1, 4), 1.6}}, thin), common::SettingError);  // wider than y's 3
}

TEST(MirrorFaces, TheBoxPorosityIsTheSlabsOfThePacking) {
  // Spheres on a jittered grid, none touching, many cut by the faces: the solid between the mirror
  // faces is the packing's slab, sphere by sphere (analysis::slab_porosity, the bulk window's measure).
  std::vector<packer::Sphere> spheres;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), radius(0.2, 0.39);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 8; ++k) spheres.push_back({Vec3(i + 0.5 + jitter(rng), j + 0.5 + jitter(rng), k + 0.5 + jitter(rng)), radius(rng)});
  Box box{Vec3(0, 0, 2.3), Vec3(4, 4, 5.7)};
  box.z_periodic = false;
  MeshSpec spec;
  spec.cells_per_diameter = 4;
  const auto plan = plan_mesh(spheres, box, spec);
  packer::Packing packing;
  packing.domain.size_x = packing.domain.size_y = 4;
  packing.spheres = spheres;
  EXPECT_NEAR(plan.porosity_packed(), analysis::slab_porosity(packing, {2.3, 5.7}), 1e-12);
  // D counts the spheres centred in the box only, with mirror faces as with periodic ones.
  box.z_periodic = true;
  EXPECT_EQ(plan.diameter, plan_mesh(spheres, box, spec).diameter);
}

TEST(MirrorFaces, ASphereCutByAFaceCountsItsPartInside) {
  Box box{Vec3(0, 0, 0), Vec3(2, 2, 2)};
  box.z_periodic = false;
  const double r = 0.5;
  // Centred on the bottom face: half inside; centre r/2 below the top: all but a cap of height r/2.
  const auto tile = periodic_tile({{Vec3(1, 1, 0), r}, {Vec3(0.5, 0.5, 2 - r / 2), r}, {Vec3(1.5, 1.5, 2.5), r}}, box);
  ASSERT_EQ(tile.size(), 2u);  // the third only touches the top face
  const auto treated = treat_contacts(tile, box, ContactTreatment::exact, 0, 1e-6);
  const double cap = kPi * (r / 2) * (r / 2) * (3 * r - r / 2) / 3;
  EXPECT_NEAR(treated.solid_volume_packed, ball(r) / 2 + ball(r) - cap, 1e-14);
}

TEST(FaceClearance, MatchesBruteForce) {
  const auto spheres = random_pile(300, 3, 3, 12, 7);
  for (const Box& box : {Box{Vec3(0, 0, 4), Vec3(3, 3, 7)}, Box{Vec3(1.3, 2.9, 5.1), Vec3(4.3, 5.9, 8.1)}}) {
    const auto got = face_clearance(spheres, box, 0.05);
    const auto want = brute_clearance(spheres, box, 0.05);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(got.faces[a], want.faces[a], 1e-12) << a;
    // The grid finds the tiling's pairs within its reach only; the nearest ones are what matters.
    if (want.tiling_gap < 0.4) {
      EXPECT_NEAR(got.tiling_gap, want.tiling_gap, 1e-12);
    }
  }
}

TEST(FaceClearance, TheClearestBoxBeatsEveryLateralOriginOfAFineScan) {
  const auto spheres = random_pile(300, 3, 3, 12, 11);
  const Vec3 size(3, 3, 3);
  const auto [box, clear] = clearest_box(spheres, size, std::nullopt, 5);
  EXPECT_EQ(box.lo.z(), 5);
  EXPECT_NEAR((box.hi - box.lo - size).norm(), 0, 1e-12);
  // What it reports is what the box has.
  const auto check = face_clearance(spheres, box, 0.05);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(check.faces[a], clear.faces[a], 1e-12) << a;
  EXPECT_NEAR(check.tiling_gap, clear.tiling_gap, 1e-12);
  // No lateral origin of a 48 x 48 scan has clearer x or y faces.
  double scan_x = 0, scan_y = 0;
  for (int i = 0; i < 48; ++i)
    for (int j = 0; j < 48; ++j) {
      const Vec3 lo(3.0 * i / 48, 3.0 * j / 48, 5);
      const auto c = face_clearance(spheres, Box{lo, lo + size}, 0.05);
      scan_x = std::max(scan_x, c.faces[0]), scan_y = std::max(scan_y, c.faces[1]);
    }
  EXPECT_GE(clear.faces[0], scan_x - 1e-12);
  EXPECT_GE(clear.faces[1], scan_y - 1e-12);
  const auto origin = face_clearance(spheres, Box{Vec3(0, 0, 5), Vec3(3, 3, 8)}, 0.05);
  EXPECT_GT(std::min(clear.faces[0], clear.faces[1]), std::min(origin.faces[0], origin.faces[1]));
}

TEST(FaceClearance, AFixedOriginIsKeptAndAGrazedFaceIsAvoided) {
  // A sphere whose top is 1e-9 below the face y = 0 of the default origin: the choice moves the face.
  const std::vector<packer::Sphere> spheres = {{Vec3(0.5, -0.3 + 2 - 1e-9, 0.5), 0.3}, {Vec3(1.5, 1.0, 0.6), 0.3}};
  const Vec3 size(2, 2, 2);
  EXPECT_LT(face_clearance(spheres, Box{Vec3(0, 0, 0), Vec3(2, 2, 2)}).faces[1], 1e-8);
  const auto [box, clear] = clearest_box(spheres, size, std::nullopt, 0);
  EXPECT_GT(clear.faces[1], 0.1);
  EXPECT_EQ(box.lo.z(), 0);
  const auto [fixed, fixed_clear] = clearest_box(spheres, size, std::array<double, 2>{0, 0}, 0);
  EXPECT_EQ(fixed.lo, Vec3(0, 0, 0));
  EXPECT_LT(fixed_clear.faces[1], 1e-8);
  EXPECT_THROW(clearest_box(spheres, size, std::nullopt, 10), common::SettingError);  // no centre there
}

TEST(StackedFloors, DisjointWithEqualGapsInsideTheSlab) {
  const auto floors = stacked_floors(1.0, 11.0, 2.0, 3);  // 6 of 10 used: gaps of 1
  ASSERT_EQ(floors.size(), 3u);
  EXPECT_NEAR(floors[0], 2.0, 1e-12);
  EXPECT_NEAR(floors[1], 5.0, 1e-12);
  EXPECT_NEAR(floors[2], 8.0, 1e-12);
  EXPECT_NEAR(11.0 - (floors[2] + 2.0), floors[0] - 1.0, 1e-12);  // the same gap above as below
}

TEST(StackedFloors, OneBoxIsCentredAndBoxesThatFillTheSlabExactlyFit) {
  EXPECT_EQ(stacked_floors(0.0015, 0.0069908, 0.002, 1), std::vector<double>{0.5 * (0.0015 + 0.0069908) - 0.001});
  const auto exact = stacked_floors(0.0, 6.0, 2.0, 3);  // no gap at all: still disjoint
  ASSERT_EQ(exact.size(), 3u);
  EXPECT_DOUBLE_EQ(exact[1], 2.0);
}

TEST(StackedFloors, TooManyOrDegenerateBoxesGiveNone) {
  EXPECT_TRUE(stacked_floors(0.0, 5.9, 2.0, 3).empty());
  EXPECT_TRUE(stacked_floors(0.0, 6.0, 2.0, 0).empty());
  EXPECT_TRUE(stacked_floors(0.0, 6.0, 0.0, 2).empty());
  EXPECT_TRUE(stacked_floors(0.0, 6.0, std::nan(""), 2).empty());
  EXPECT_TRUE(stacked_floors(3.0, 1.0, 1.0, 1).empty());  // an empty slab
}

TEST(Lens, KnownCases) {
  EXPECT_EQ(lens_volume(1, 1, 2), 0);
  EXPECT_NEAR(lens_volume(1, 1, 0), ball(1), 1e-12);
  EXPECT_NEAR(lens_volume(1, 0.5, 0.2), ball(0.5), 1e-12);  // inside
  // Two unit spheres at distance 1: two caps of height 1/2, each pi h^2 (3 - h) / 3.
  EXPECT_NEAR(lens_volume(1, 1, 1), 2 * kPi * 0.25 * 2.5 / 3, 1e-12);
}

TEST(ContactTreatment, TouchingSimpleCubicTouchesItsOwnImages) {
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 0.5, std::numbers::pi / 6, {1, 1, 1});
  const Box box{Vec3::Zero(), Vec3(lat.domain.size_x, lat.domain.size_y, lat.domain.height)};
  const auto tile = periodic_tile(lat.spheres, box);
  const auto exact = treat_contacts(tile, box, ContactTreatment::exact, 0, 1e-9);
  EXPECT_EQ(exact.contacts, 3u);  // +x, +y, +z neighbours (each pair once)
  EXPECT_NEAR(exact.solid_volume_packed, ball(0.5), 1e-12);
  const auto bridged = treat_contacts(tile, box, ContactTreatment::bridge, 0.2, 1e-9);
  EXPECT_EQ(bridged.bridges.size(), 3u);
  EXPECT_GT(bridged.solid_volume_treated, exact.solid_volume_packed);
}

TEST(ContactTreatment, ShrinkAndEnlargeChangeTheVolumeExactly) {
  const Box box{Vec3::Zero(), Vec3(4, 4, 4)};
  const std::vector<packer::Sphere> pair = {{Vec3(1, 2, 2), 0.5}, {Vec3(2, 2, 2), 0.5}};  // touching
  const auto tile = periodic_tile(pair, box);
  const auto shrunk = treat_contacts(tile, box, ContactTreatment::shrink, 0.01, 1e-9);
  EXPECT_EQ(shrunk.contacts, 1u);
  EXPECT_NEAR(shrunk.solid_volume_treated, 2 * ball(0.495), 1e-12);
  const auto grown = treat_contacts(tile, box, ContactTreatment::enlarge, 0.01, 1e-9);
  EXPECT_NEAR(grown.solid_volume_treated, 2 * ball(0.505) - lens_volume(0.505, 0.505, 1), 1e-12);
  // Across the periodic face: the same pair split by x = 0 gives the same volumes.
  const std::vector<packer::Sphere> split = {{Vec3(3.5, 2, 2), 0.5}, {Vec3(0.5, 2, 2), 0.5}};
  const auto g2 = treat_contacts(periodic_tile(split, box), box, ContactTreatment::enlarge, 0.01, 1e-9);
  EXPECT_EQ(g2.contacts, 1u);
  EXPECT_NEAR(g2.solid_volume_treated, grown.solid_volume_treated, 1e-12);
  EXPECT_THROW(treat_contacts(tile, box, ContactTreatment::shrink, 1.5, 1e-9), std::invalid_argument);
}

TEST(ContactTreatment, CoincidentCentresGiveNoBridgeAndNoNaN) {
  const Box box{Vec3::Zero(), Vec3(4, 4, 4)};
  const auto tile = periodic_tile({{Vec3(2, 2, 2), 0.5}, {Vec3(2, 2, 2), 0.5}}, box);
  const auto t = treat_contacts(tile, box, ContactTreatment::bridge, 0.1, 1e-9);
  EXPECT_TRUE(t.bridges.empty());
  EXPECT_NEAR(t.solid_volume_treated, ball(0.5), 1e-12);  // one sphere hides the other
}

TEST(PorePoint, IsInThePoreSpaceAndNotOnAFace) {
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 0.4, 0.343, {1, 1, 1});
  const Box box{Vec3::Zero(), Vec3(lat.domain.size_x, lat.domain.size_y, lat.domain.height)};
  MeshSpec spec;
  spec.cells_per_diameter = 16;
  const auto plan = plan_mesh(lat.spheres, box, spec);
  EXPECT_GT(plan.clearance, 0);
  // Brute-force clearance of the point.
  double c = 1e300;
  for (const auto& s : plan.spheres) c = std::min(c, (plan.location - s.centre).norm() - s.radius);
  EXPECT_NEAR(plan.clearance, c, 1e-15);
  // Never on a face of the background mesh or of one refinement level below it.
  for (int k = 0; k < 3; ++k) {
    const double f = (plan.location[k] - box.lo[k]) / (plan.background_cell[k] / 2);
    EXPECT_GT(std::abs(f - std::round(f)), 0.05);
  }
}

// One unit cell of the simple cubic array at c = 0.343 (radius 0.1 mm) and its box, the period.
std::pair<std::vector<packer::Sphere>, Box> simple_cubic_cell() {
  const auto lat = packer::lattice_packing(packer::LatticeKind::sc, 1e-4, 0.343, {1, 1, 1});
  return {lat.spheres, Box{Vec3::Zero(), Vec3(lat.domain.size_x, lat.domain.size_y, lat.domain.height)}};
}

TEST(MeshPlan, SimpleCubicCellsAndPorosity) {
  const auto [spheres, box] = simple_cubic_cell();
  MeshSpec spec;
  spec.cells_per_diameter = 24;
  const auto plan = plan_mesh(spheres, box, spec);
  EXPECT_NEAR(plan.porosity_packed(), 1 - 0.343, 1e-12);
  EXPECT_EQ(plan.cells[0], 14);  // L / (2 D / 24) = 12 / 0.8685 = 13.8
  EXPECT_EQ(plan.spheres.size(), 1u);  // below touching nothing crosses the box
  const auto surface = build_surface(plan);
  EXPECT_TRUE(check_surface(surface).closed());
  EXPECT_THROW(plan_mesh(spheres, Box{Vec3(0, 0, 5), Vec3(box.hi.x(), box.hi.y(), 6)}, spec), common::SettingError);  // empty box
}

TEST(MeshPlan, CountsTheSpheresUnderFourCellsAcross) {
  // Two large spheres and two small ones in a 1 x 1 x 1 box: D = (0.4 + 0.4 + 0.1 + 0.06) / 4 = 0.24,
  // 12 cells per D: surface cells of 0.02, so the small ones are 5 and 3 cells across.
  const std::vector<packer::Sphere> spheres = {{{0.25, 0.25, 0.25}, 0.2}, {{0.75, 0.75, 0.75}, 0.2},
                                               {{0.75, 0.25, 0.5}, 0.05}, {{0.25, 0.75, 0.5}, 0.03}};
  MeshSpec spec;
  spec.cells_per_diameter = 12;
  const auto plan = plan_mesh(spheres, Box{Vec3::Zero(), Vec3(1, 1, 1)}, spec);
  EXPECT_NEAR(plan.surface_cell, 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(plan.small.smallest_diameter, 0.06);
  EXPECT_EQ(plan.small.few_cells, 1u);  // 3 cells across; 5 is enough
  EXPECT_NEAR(plan.small.solid_share, 0.03 * 0.03 * 0.03 / (2 * 0.008 + 0.05 * 0.05 * 0.05 + 0.03 * 0.03 * 0.03), 1e-15);
  spec.cells_per_diameter = 24;  // 6 and 10 cells across
  EXPECT_EQ(plan_mesh(spheres, Box{Vec3::Zero(), Vec3(1, 1, 1)}, spec).small.few_cells, 0u);
  spec.cells_per_diameter = 6;  // 1.5 and 2.5 cells across
  EXPECT_EQ(plan_mesh(spheres, Box{Vec3::Zero(), Vec3(1, 1, 1)}, spec).small.few_cells, 2u);
}

TEST(MeshPlan, CellEstimateMeetsAMeshSnappyMade) {
  // The simple cubic array at c = 0.343 and 16 cells per D: snappyHexMesh made 3075 cells
  // (docs/accuracy-cost.md); beyond the levels measured (0 and 1) there is no estimate.
  const auto [spheres, box] = simple_cubic_cell();
  MeshSpec spec;
  spec.cells_per_diameter = 16;
  const auto plan = plan_mesh(spheres, box, spec);
  ASSERT_TRUE(plan.estimated_cells);
  EXPECT_NEAR(*plan.estimated_cells / 3075, 1.0, 0.05);
  // Level 0, the background cells the surface cells: 3832 cells (docs/accuracy-cost.md, "snappyHexMesh's settings").
  spec.refinement = 0;
  const auto level0 = plan_mesh(spheres, box, spec);
  ASSERT_TRUE(level0.estimated_cells);
  EXPECT_NEAR(*level0.estimated_cells / 3832, 1.0, 0.05);
  spec.refinement = 2;
  EXPECT_FALSE(plan_mesh(spheres, box, spec).estimated_cells);
}

TEST(MeshPlan, SampledCellEstimateMatchesEveryCell) {
  // 60 spheres at random in a unit box, 90^3 background cells: the default samples every second cell
  // per axis; max_samples = 1e7 takes them all. A flat grid is sampled through.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<packer::Sphere> spheres;
  for (int i = 0; i < 60; ++i) spheres.push_back({{u(rng), u(rng), u(rng)}, 0.06 + 0.08 * u(rng)});
  MeshSpec spec;
  spec.cells_per_diameter = 36;
  const auto plan = plan_mesh(spheres, Box{Vec3::Zero(), Vec3(1, 1, 1)}, spec);
  ASSERT_GT(static_cast<double>(plan.cells[0]) * plan.cells[1] * plan.cells[2], 4e5);
  const double every = *estimate_cells(plan, 1e7);
  EXPECT_NEAR(*plan.estimated_cells / every, 1.0, 0.02);
  EXPECT_GT(every, 0.5 * plan.cells[0] * plan.cells[1] * plan.cells[2] * plan.porosity_packed());
  // A grid one background cell tall (125 x 125 x 1): the stride along z is 1, the others 4.
  std::vector<packer::Sphere> small;
  for (int i = 0; i < 60; ++i) small.push_back({{u(rng), u(rng), 0.008 * u(rng)}, 0.003});
  spec.cells_per_diameter = 1.5;
  const auto flat = plan_mesh(small, Box{Vec3::Zero(), Vec3(1, 1, 0.008)}, spec);
  ASSERT_EQ(flat.cells[2], 1);
  const auto sampled = estimate_cells(flat, 1000);
  ASSERT_TRUE(sampled);
  EXPECT_NEAR(*sampled / *estimate_cells(flat, 1e7), 1.0, 0.1);
  EXPECT_THROW(estimate_cells(flat, 0), std::invalid_argument);
}

}  // namespace
}  // namespace porepack::meshing
