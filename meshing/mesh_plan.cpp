#include "meshing/mesh_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "common/error.hpp"

#include "common/interrupt.hpp"
#include "common/progress.hpp"

namespace porepack::meshing {
namespace {

// Distance from p to the segment ab.
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

SmallSpheres small_spheres(const std::vector<PlacedSphere>& tile, double surface_cell) {
  SmallSpheres out;
  out.smallest_diameter = std::numeric_limits<double>::infinity();
  double volume = 0, small_volume = 0;
  for (const auto& s : tile) {
    const double d = 2 * s.radius, v = s.radius * s.radius * s.radius;
    out.smallest_diameter = std::min(out.smallest_diameter, d);
    volume += v;
    if (d < kFewCellsAcross * surface_cell) {
      ++out.few_cells;
      small_volume += v;
    }
  }
  out.solid_share = volume > 0 ? small_volume / volume : 0;
  return out;
}

}  // namespace

std::pair<Vec3, double> pore_point(const std::vector<PlacedSphere>& spheres, const std::vector<Bridge>& bridges, const Box& box,
                                   const std::array<int, 3>& cells) {
  // pi/10, e/10, sqrt(2)/4: no refinement level puts a face at these fractions of a cell.
  const Vec3 frac(0.31415926535, 0.27182818284, 0.35355339059);
  const Vec3 h = box.size().cwiseQuotient(Vec3(cells[0], cells[1], cells[2]));
  // At most about 32^3 candidates: a stride over the background cells keeps this cheap.
  const std::size_t total = static_cast<std::size_t>(cells[0]) * cells[1] * cells[2];
  const int stride = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(total) / 32768.0))));
  Vec3 best = box.lo;
  double best_clearance = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < cells[0]; i += stride) {
    common::throw_if_interrupted();
    for (int j = 0; j < cells[1]; j += stride) {
      for (int k = 0; k < cells[2]; k += stride) {
        const Vec3 p = box.lo + (Vec3(i, j, k) + frac).cwiseProduct(h);
        double c = std::numeric_limits<double>::infinity();
        for (const auto& s : spheres) {
          c = std::min(c, (p - s.centre).norm() - s.radius);
          if (c <= best_clearance) break;
        }
        for (const auto& b : bridges) {
          if (c <= best_clearance) break;
          c = std::min(c, segment_distance(p, b.a, b.b) - b.radius);
        }
        if (c > best_clearance) best_clearance = c, best = p;
      }
    }
  }
  return {best, best_clearance};
}

MeshPlan plan_mesh(const std::vector<packer::Sphere>& spheres, const Box& box, const MeshSpec& spec) {
  if (!(spec.cells_per_diameter > 0) || spec.refinement < 0 || spec.refinement > 6 || !(spec.facet_size > 0) || spec.snap_iterations < 1)
    throw std::invalid_argument("plan_mesh: cells_per_diameter and facet_size must be > 0, refinement in [0, 6], snap_iterations >= 1");
  MeshPlan plan;
  plan.box = box;
  plan.spec = spec;
  const auto tile = periodic_tile(spheres, box);
  // D and d_32 of the spheres centred in the box, whether or not its z faces are periodic.
  double sum_d = 0, sum_r2 = 0, sum_r3 = 0;
  std::size_t centred = 0;
  for (const auto& s : tile) {
    if (!centred_in(s, box)) continue;
    ++centred;
    sum_d += 2 * s.radius, sum_r2 += s.radius * s.radius, sum_r3 += s.radius * s.radius * s.radius;
  }
  if (centred == 0)
    throw common::SettingError("mesh", "box_z", fmt::format("the sample box z = [{}, {}] m holds no sphere centre", box.lo.z(), box.hi.z()));
  plan.diameter = sum_d / static_cast<double>(centred);
  plan.sauter_diameter = 2 * sum_r3 / sum_r2;
  plan.surface_cell = plan.diameter / spec.cells_per_diameter;
  const double background = plan.surface_cell * std::ldexp(1.0, spec.refinement);
  for (int k = 0; k < 3; ++k) {
    plan.cells[k] = std::max(1, static_cast<int>(std::lround(box.size()[k] / background)));
    plan.background_cell[k] = box.size()[k] / plan.cells[k];
  }
  plan.tile = treat_contacts(tile, box, spec.contacts, spec.contact_change, spec.contact_tolerance);
  plan.small = small_spheres(plan.tile.spheres, plan.surface_cell);
  plan.spheres = images_meeting_box(plan.tile.spheres, box);
  plan.bridges = bridge_images_meeting_box(plan.tile.bridges, box);
  std::tie(plan.location, plan.clearance) = pore_point(plan.spheres, plan.bridges, box, plan.cells);
  if (!(plan.clearance > 0))
    throw common::SettingError("mesh", "cells_per_diameter", "the sample box has no pore space a background cell can reach; give more cells");
  plan.estimated_cells = estimate_cells(plan);
  return plan;
}

std::optional<double> estimate_cells(const MeshPlan& plan, double max_samples) {
  if (!(max_samples >= 1)) throw std::invalid_argument(fmt::format("estimate_cells: max_samples must be >= 1, got {}", max_samples));
  if (plan.spec.refinement > 1) return std::nullopt;
  const auto& n = plan.cells;
  const Vec3 h = plan.background_cell;
  // At level 0 the background cells are the surface cells: none is split.
  const double band = plan.spec.refinement == 1 ? kRefinedBand * h.maxCoeff() : 0.0;
  // The images within reach of a cell in the box, those just outside it included (a cell near a face
  // is refined for a sphere across it).
  const auto images = images_meeting_box(plan.tile.spheres, plan.box, std::min(band + h.maxCoeff(), plan.box.size().minCoeff() / 2));
  // A regular subset: a stride per axis whose product is about total / max_samples, shortest axis
  // first, so that a flat grid is still sampled through.
  std::array<int, 3> stride{1, 1, 1}, order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return n[a] < n[b]; });
  double factor = static_cast<double>(n[0]) * n[1] * n[2] / max_samples;
  for (int m = 0; m < 3; ++m) {
    const int a = order[m];
    const double want = std::ceil(std::pow(std::max(1.0, factor), 1.0 / (3 - m)) - 1e-9);
    stride[a] = static_cast<int>(std::min<double>(n[a], std::max(1.0, want)));
    factor /= stride[a];
  }
  std::vector<const PlacedSphere*> near;
  double counted = 0, sampled = 0;
  auto in_fluid = [&](const Vec3& p) {
    for (const auto* s : near)
      if ((p - s->centre).squaredNorm() < s->radius * s->radius) return false;
    return true;
  };
  for (int i = (stride[0] - 1) / 2; i < n[0]; i += stride[0]) {
    common::throw_if_interrupted();
    for (int j = (stride[1] - 1) / 2; j < n[1]; j += stride[1])
      for (int k = (stride[2] - 1) / 2; k < n[2]; k += stride[2]) {
        const Vec3 c = plan.box.lo + (Vec3(i, j, k) + Vec3::Constant(0.5)).cwiseProduct(h);
        near.clear();
        bool refined = false;
        for (const auto& s : images) {
          const double reach = s.radius + band + h.maxCoeff();
          if (((c - s.centre).cwiseAbs().array() > reach).any()) continue;
          near.push_back(&s);
          if (std::abs((c - s.centre).norm() - s.radius) < band) refined = true;
        }
        sampled += 1;
        if (!refined) {
          counted += in_fluid(c) ? 1 : 0;
          continue;
        }
        for (int e = 0; e < 8; ++e) {
          const Vec3 q = c + 0.25 * Vec3(e & 1 ? 1 : -1, e & 2 ? 1 : -1, e & 4 ? 1 : -1).cwiseProduct(h);
          counted += in_fluid(q) ? 1 : 0;
        }
      }
  }
  if (!(sampled > 0)) return std::nullopt;
  return counted * (static_cast<double>(n[0]) * n[1] * n[2]) / sampled;
}

TriangleSurface build_surface(const MeshPlan& plan) {
  const double facet = plan.spec.facet_size * plan.surface_cell;
  TriangleSurface surface;
  common::Progress progress("surfaces", plan.spheres.size());  // a long stage says how far it is (issue 15)
  for (std::size_t k = 0; k < plan.spheres.size(); ++k) {
    const auto& s = plan.spheres[k];
    surface.append(geodesic_sphere(s.centre, s.radius, geodesic_frequency(s.radius, facet)), static_cast<std::int32_t>(k));
    progress.update(k + 1);  // also stops on Ctrl-C
  }
  progress.finish();
  for (std::size_t k = 0; k < plan.bridges.size(); ++k) {
    const auto& b = plan.bridges[k];
    surface.append(capped_cylinder(b.a, b.b, b.radius, facet), static_cast<std::int32_t>(plan.spheres.size() + k));
  }
  return surface;
}

}  // namespace porepack::meshing
