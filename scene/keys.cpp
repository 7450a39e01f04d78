#include "scene/keys.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.hpp"

namespace porepack::scene {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxInteger = static_cast<double>(std::numeric_limits<std::int64_t>::max());
}  // namespace

const std::vector<KeySpec>& key_specs() {
  // Each row names only the fields it has; the others keep their defaults.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
  // clang-format off
  static const std::vector<KeySpec> table = {
      {.section = "", .key = "description", .type = "string", .default_text = "`\"\"`", .allowed = "", .unit = "", .plain_default = std::string(""), .meaning = "free text, echoed into the outputs"},
      {.section = "domain", .key = "size", .type = "`[X, Y]`", .default_text = "required", .allowed = "both > 0, and at least the largest diameter `[sizes]` allows", .unit = "m", .meaning = "lateral period (m); the domain is periodic in x and y"},
      {.section = "domain", .key = "height", .type = "number", .default_text = "—", .allowed = "> 0", .unit = "m", .range = Range{0, kInf, true, true}, .meaning = "initial depth Z (m); spheres are added while Eq. 3.3 holds. Give this **or** `[packing] count`"},
      {.section = "sizes", .key = "distribution", .type = "string", .default_text = "`\"lognormal\"`", .allowed = "`\"lognormal\"`, `\"uniform\"`, `\"table\"`", .unit = "", .choices = {"lognormal", "uniform", "table"}, .plain_default = std::string("lognormal"), .meaning = "number distribution of radii"},
      {.section = "sizes", .key = "median_radius", .type = "number", .default_text = "required (lognormal, uniform)", .allowed = "> 0", .unit = "m", .range = Range{0, kInf, true, true}, .meaning = "r_o (m): exp of the mean of ln r (Eq. 3.1); the radius of uniform spheres"},
      {.section = "sizes", .key = "sigma", .type = "number", .default_text = "0.3", .allowed = "[0, 2]", .unit = "", .range = Range{0, 2, false, false}, .plain_default = 0.3, .meaning = "σ, standard deviation of ln r (lognormal only)"},
      {.section = "sizes", .key = "truncation", .type = "number", .default_text = "0.005", .allowed = "(0, 0.5)", .unit = "", .range = Range{0, 0.5, true, true}, .plain_default = 0.005, .meaning = "probability cut from each tail; 0.005 is the paper's 99% interval (lognormal only)"},
      {.section = "sizes", .key = "table", .type = "`[[d, F], ...]`", .default_text = "required (table)", .allowed = "d > 0 strictly increasing, F non-decreasing from 0 to 1", .unit = "m", .meaning = "grading curve: diameter d (m) and cumulative fraction finer F; linear in ln d between rows"},
      {.section = "sizes", .key = "table_basis", .type = "string", .default_text = "`\"mass\"`", .allowed = "`\"mass\"`, `\"number\"`", .unit = "", .choices = {"mass", "number"}, .plain_default = std::string("mass"), .meaning = "what F counts: mass passing (a sieve analysis) or number of grains (table only)"},
      {.section = "packing", .key = "preset", .type = "string", .default_text = "—", .allowed = "`\"rcp\"`, `\"rlp\"`", .unit = "", .choices = {"rcp", "rlp"}, .meaning = "sets `initial_porosity`, `stable_sites` and `porosity_index` to the densest or loosest setting ([algorithm.md](algorithm.md#presets)); giving those keys too is an error"},
      {.section = "packing", .key = "target_porosity", .type = "number", .default_text = "—", .allowed = "(0, 1)", .unit = "", .range = Range{0, 1, true, true}, .meaning = "bulk porosity wanted; porepack chooses `porosity_index` on pilot packings ([algorithm.md](algorithm.md#target-porosity)); not with `preset` or `porosity_index`"},
      {.section = "packing", .key = "pilot_count", .type = "integer", .default_text = "4000", .allowed = "[500, 10^7]", .unit = "", .range = Range{500, 1e7, false, false}, .plain_default = std::int64_t{4000}, .meaning = "spheres in each pilot packing (with `target_porosity`; and the column of even_solid's depth pilot, `[correlation] vertical_scale`); larger pilots meet a target more closely for more time, measured in [validation.md](validation.md#target-porosity)"},
      {.section = "packing", .key = "count", .type = "integer", .default_text = "—", .allowed = "[1, 10^9]", .unit = "", .range = Range{1, 1e9, false, false}, .meaning = "N; the initial depth follows from Eq. 3.3 with equality. Give this **or** `[domain] height`"},
      {.section = "packing", .key = "initial_porosity", .type = "number", .default_text = "0.45", .allowed = "(0, 1)", .unit = "", .range = Range{0, 1, true, true}, .plain_default = 0.45, .meaning = "φ0 of Eq. 3.3 (overlaps allowed, so φ0 = 1 − solid volume / V_t)"},
      {.section = "packing", .key = "porosity_index", .type = "integer", .default_text = "1", .allowed = "[1, stable_sites]", .unit = "", .range = Range{1, 1000, false, false}, .plain_default = std::int64_t{1}, .meaning = "I: which of the N_s stable sites is taken (Sec. III.B)"},
      {.section = "packing", .key = "stable_sites", .type = "integer", .default_text = "1", .allowed = "[1, 1000]", .unit = "", .range = Range{1, 1000, false, false}, .plain_default = std::int64_t{1}, .meaning = "N_s: stable sites tried per sphere"},
      {.section = "packing", .key = "max_moves", .type = "integer", .default_text = "100", .allowed = "[1, 10^8]", .unit = "", .range = Range{1, 1e8, false, false}, .plain_default = std::int64_t{100}, .meaning = "N_m: moves before a random horizontal kick (Eqs. 3.9–3.10). A packing whose spheres take more than 10^6 + 10^4 N N_s overlap-removal moves in all, or one sphere more than 10^7, stops with an error naming the sphere, `max_moves` and `max_step` ([testing.md](testing.md#bounds))"},
      {.section = "packing", .key = "seed", .type = "integer", .default_text = "1", .allowed = "≥ 0", .unit = "", .range = Range{0, kMaxInteger, false, false}, .plain_default = std::int64_t{1}, .meaning = "seed of every random stream; the same scene gives the same packing bit for bit"},
      {.section = "packing", .key = "rearrange", .type = "boolean", .default_text = "true", .allowed = "", .unit = "", .plain_default = true, .meaning = "false stops after the initial, overlapping placement (Sec. III.A)"},
      {.section = "packing", .key = "max_step", .type = "number", .default_text = "1.0", .allowed = "(0, 100]", .unit = "r_o", .range = Range{0, 100, true, false}, .plain_default = 1.0, .meaning = "O_t,m, the longest overlap-removal move, in units of r_o"},
      {.section = "packing", .key = "small_radius", .type = "number", .default_text = "0.2", .allowed = "[0, 100]", .unit = "r_o", .range = Range{0, 100, false, false}, .plain_default = 0.2, .meaning = "r_c in units of r_o: smaller spheres are stable in the saddle of two supports"},
      {.section = "packing", .key = "bridging", .type = "boolean", .default_text = "true", .allowed = "", .unit = "", .plain_default = true, .meaning = "register bridged spheres (one or two supports balanced by lateral contacts)"},
      {.section = "packing", .key = "kicks_before_shrink", .type = "integer", .default_text = "10", .allowed = "[1, 10^6]", .unit = "", .range = Range{1, 1e6, false, false}, .plain_default = std::int64_t{10}, .meaning = "kicks after which a sphere counts as locked in (Fig. 2)"},
      {.section = "packing", .key = "shrink", .type = "number", .default_text = "0.1", .allowed = "(0, 1)", .unit = "", .range = Range{0, 1, true, true}, .plain_default = 0.1, .meaning = "fraction of the radius a locked-in sphere loses"},
      {.section = "packing", .key = "site_spread", .type = "number", .default_text = "1.0", .allowed = "[0, 100]", .unit = "d_c", .range = Range{0, 100, false, false}, .plain_default = 1.0, .meaning = "starting points of sites 2..N_s: horizontal offsets up to this many d_c"},
      {.section = "packing", .key = "threads", .type = "integer", .default_text = "0", .allowed = "[0, 1024]", .unit = "", .range = Range{0, 1024, false, false}, .plain_default = std::int64_t{0}, .meaning = "threads that settle spheres; 0: as many as the machine has. Speed only: any number gives the same packing bit for bit, and `porepack run` does not pack again when only this changes ([performance.md](performance.md))"},
      {.section = "packing", .key = "lattice", .type = "string", .default_text = "none", .allowed = "`\"sc\"`, `\"bcc\"`, `\"fcc\"`", .unit = "", .choices = {"sc", "bcc", "fcc"}, .meaning = "simple, body-centred or face-centred cubic"},
      {.section = "packing", .key = "solid_fraction", .type = "number", .default_text = "required with `lattice`", .allowed = "(0, π/6], (0, √3π/8], (0, √2π/6]", .unit = "", .meaning = "c = n (4/3) π a³ / L³ (n = 1, 2, 4 spheres a cell); the upper limit is touching"},
      {.section = "packing", .key = "lattice_cells", .type = "`[nx, ny, nz]`", .default_text = "`[1, 1, 1]`", .allowed = "integers in [1, 64]", .unit = "", .meaning = "unit cells along x, y, z"},
      {.section = "correlation", .key = "model", .type = "string", .default_text = "`\"exponential\"`", .allowed = "`\"exponential\"`", .unit = "", .choices = {"exponential"}, .plain_default = std::string("exponential"), .meaning = "Eq. 3.2: C(h) = exp(−√((h_x/l_cx)² + (h_y/l_cy)² + (h_z/l_cz)²)). Mind the convention: this is exp(−h/l), not later GSLIB's exp(−3h/a)"},
      {.section = "correlation", .key = "placement", .type = "string", .default_text = "`\"even_solid\"`", .allowed = "`\"paper\"`, `\"even_solid\"`", .unit = "", .choices = {"paper", "even_solid"}, .plain_default = std::string("even_solid"), .meaning = "how radii and centres follow the field: `\"paper\"`, centres uniform and each radius F⁻¹(Φ(Y)) at its centre (Sec. III.A), so patches of large spheres hold more solid; `\"even_solid\"`, Y gives the radius of the solid at each point through the volume-weighted distribution, centres are placed as densely as makes the solid fraction even, and the uncorrelated placement's own radii are handed out by the rank of Y. The default: it keeps more of the correlation, loses no solid to lock-up, keeps the radii exactly and packs faster ([algorithm.md](algorithm.md#correlated-radii-sec-iiia-eq-32), [validation.md](validation.md#keeping-the-correlation))"},
      {.section = "correlation", .key = "lengths", .type = "`[l_cx, l_cy, l_cz]`", .default_text = "required", .allowed = "all > 0", .unit = "m", .meaning = "correlation lengths (m). Refused before any work when the field's periodic covariance would take more than 10 minutes of one core or its images more than this machine's memory (lengths many times the domain: each adds 60 l/X images an axis and node), or when no circulant embedding along z is non-negative (l_cz far beyond the packing's depth) ([testing.md](testing.md#bounds))"},
      {.section = "correlation", .key = "grid_spacing", .type = "number", .default_text = "the median diameter 2 r_o", .allowed = "> 0", .unit = "m", .range = Range{0, kInf, true, true}, .meaning = "node spacing of the field (m); the actual spacings divide X, Y and Z evenly"},
      {.section = "correlation", .key = "vertical_scale", .type = "number", .default_text = "from a pilot", .allowed = "(0, 1]; `placement = \"even_solid\"` only", .unit = "", .range = Range{0, 1, true, false}, .meaning = "s, the packed depth over the placed one: the field is simulated over s Z and read at s z, so that its l_cz holds where the spheres come to lie. By default measured on a pilot: the placement's spheres in a column of about `[packing] pilot_count` of them, packed as the scene says, s = (1 − φ0)/(1 − φ) of its stationary interior ([algorithm.md](algorithm.md#correlated-radii-sec-iiia-eq-32)); 1 reads the field where each sphere is placed"},
      {.section = "correlation", .key = "seed", .type = "integer", .default_text = "`[packing] seed`", .allowed = "≥ 0", .unit = "", .range = Range{0, kMaxInteger, false, false}, .meaning = "the field's own seed, so that the field can stay while the packing's seed changes"},
      {.section = "analysis", .key = "margin", .type = "number", .default_text = "3.0", .allowed = "[0, 1000]", .unit = "D", .range = Range{0, 1000, false, false}, .plain_default = 3.0, .meaning = "D excluded above the floor and below the top of the packing for the bulk measures, which use the stationary interior within these margins ([outputs.md](outputs.md#definitions))"},
      {.section = "analysis", .key = "rdf", .type = "boolean", .default_text = "true", .allowed = "", .unit = "", .plain_default = true, .meaning = "compute g(r)"},
      {.section = "analysis", .key = "rdf_max", .type = "number", .default_text = "5.0", .allowed = "(0, 100]", .unit = "D", .range = Range{0, 100, true, false}, .plain_default = 5.0, .meaning = "largest r of g(r), in D; clipped to half the smaller lateral period"},
      {.section = "analysis", .key = "rdf_bin", .type = "number", .default_text = "0.02", .allowed = "[rdf_max / 10⁶, rdf_max]", .unit = "D", .plain_default = 0.02, .meaning = "bin width of g(r), in D"},
      {.section = "analysis", .key = "rdf_error", .type = "number", .default_text = "0.01", .allowed = "[0, 0.5]", .unit = "", .range = Range{0, 0.5, false, false}, .plain_default = 0.01, .meaning = "relative standard error of g(r) aimed at in the bin at one mean diameter (an ideal gas's pair count there, Poisson): the reference spheres are a random subset of the bulk window's centres just large enough for it, every centre still a neighbour; 0 takes every centre as a reference. stats.json `rdf` says how many and the error reached ([outputs.md](outputs.md#definitions), [performance.md](performance.md))"},
      {.section = "analysis", .key = "profile_bin", .type = "number", .default_text = "0.1", .allowed = "(0, 100]", .unit = "D", .range = Range{0, 100, true, false}, .plain_default = 0.1, .meaning = "slab thickness of the porosity profile, in D"},
      {.section = "analysis", .key = "contact_tolerance", .type = "number", .default_text = "1e-6", .allowed = "[0, 0.1)", .unit = "", .range = Range{0, 0.1, false, true}, .plain_default = 1e-6, .meaning = "spheres touch when their gap ≤ tolerance × (r_i + r_j)"},
      {.section = "analysis", .key = "radius_class_edges", .type = "array of numbers", .default_text = "r_o (0.2 + 0.4 k)", .allowed = "≥ 0, strictly increasing, ≥ 2 edges", .unit = "m", .meaning = "radius classes (m) of the coordination distribution (the paper's Fig. 7)"},
      {.section = "mesh", .key = "box_z", .type = "`[z0, z1]`", .default_text = "the bulk window's middle, as tall as the larger lateral period (or the whole window if thinner)", .allowed = "0 ≤ z0 < z1 ≤ top", .unit = "m", .meaning = "height range (m) of the sample box; laterally the box is always the whole period. A warning if it leaves the bulk window (the stationary interior within `[analysis] margin`). Not for lattices (the box is their period)"},
      {.section = "mesh", .key = "box_xy", .type = "`[x0, y0]`", .default_text = "the clearest lateral origin", .allowed = "0 ≤ x0 < X, 0 ≤ y0 < Y", .unit = "m", .meaning = "lateral origin (m) of the sample box. By default porepack puts the faces where they are farthest from the spheres' tangent planes and the contacts, which snappyHexMesh meshes badly ([meshing.md](meshing.md#where-the-box-is-cut)). Not for lattices"},
      {.section = "mesh", .key = "z_faces", .type = "string", .default_text = "`\"mirror\"` for a packing's lateral flow (`[flow] direction` x or y); `\"periodic\"` for a lattice, `direction = \"z\"` and `tensor`", .allowed = "`\"periodic\"`, `\"mirror\"`", .unit = "", .choices = {"periodic", "mirror"}, .meaning = "the sample box's top and bottom: `\"mirror\"` keeps the packing's spheres as they are, cut by the faces, which are symmetry planes (no flow crosses them); `\"periodic\"` tiles the spheres centred in the box along z, with a seam where its top meets its bottom that raises a lateral k ([meshing.md](meshing.md#the-z-faces))"},
      {.section = "mesh", .key = "cells_per_diameter", .type = "number", .default_text = "from `[flow] accuracy`: draft 16, standard 32, fine 64", .allowed = "[2, 512]", .unit = "", .range = Range{2, 512, false, false}, .meaning = "surface cells per mean diameter D of the spheres centred in the box; spheres under 4 surface cells across are warned of ([meshing.md](meshing.md#small-spheres))"},
      {.section = "mesh", .key = "refinement", .type = "integer", .default_text = "1", .allowed = "[0, 4]", .unit = "", .range = Range{0, 4, false, false}, .plain_default = std::int64_t{1}, .meaning = "snappyHexMesh surface refinement level: background cells are 2^level times the surface cells. Level 0 was measured too: in a packing about the same time at 16 cells per D and 29% more cells at 32 ([accuracy-cost.md](accuracy-cost.md#snappyhexmeshs-settings))"},
      {.section = "mesh", .key = "contacts", .type = "string", .default_text = "`\"exact\"`", .allowed = "`\"exact\"`, `\"shrink\"`, `\"enlarge\"`, `\"bridge\"`", .unit = "", .choices = {"exact", "shrink", "enlarge", "bridge"}, .plain_default = std::string("exact"), .meaning = "contact treatment (measured in [accuracy-cost.md](accuracy-cost.md))"},
      {.section = "mesh", .key = "contact_change", .type = "number", .default_text = "0.01 (shrink, enlarge), 0.1 (bridge)", .allowed = "(0, 0.5)", .unit = "", .range = Range{0, 0.5, true, true}, .meaning = "radius fraction removed or added, or bridge radius / smaller sphere radius; rejected with `\"exact\"`"},
      {.section = "mesh", .key = "facet_size", .type = "number", .default_text = "2.0", .allowed = "[0.1, 4]", .unit = "surface cells", .range = Range{0.1, 4, false, false}, .plain_default = 2.0, .meaning = "triangle edge length in surface cells (the triangles enclose each sphere's volume whatever their size; 2 moved k by under 0.4% against 1, [accuracy-cost.md](accuracy-cost.md#snappyhexmeshs-settings))"},
      {.section = "mesh", .key = "snap_iterations", .type = "integer", .default_text = "3; 10 for a lattice", .allowed = "[1, 50]", .unit = "", .range = Range{1, 50, false, false}, .meaning = "snappyHexMesh's snapping iterations (`nFeatureSnapIter`). In a packing 3 instead of 10 halve the snapping and moved k by 0.04–0.35% at 32 cells per D; fewer leave the mesh's surface short of the spheres ([accuracy-cost.md](accuracy-cost.md#snapping-iterations))"},
      {.section = "mesh", .key = "stl", .type = "string", .default_text = "`\"binary\"`", .allowed = "`\"binary\"`, `\"ascii\"`", .unit = "", .choices = {"binary", "ascii"}, .plain_default = std::string("binary"), .meaning = "STL encoding"},
      {.section = "flow", .key = "accuracy", .type = "string", .default_text = "`\"standard\"`", .allowed = "`\"draft\"`, `\"standard\"`, `\"fine\"`", .unit = "", .choices = {"draft", "standard", "fine"}, .plain_default = std::string("standard"), .meaning = "preset: cells per diameter 16 / 32 / 64 and residual tolerance 1e-3 / 1e-4 / 1e-5, at most 3000 / 6000 / 10000 iterations (errors and times in [accuracy-cost.md](accuracy-cost.md))"},
      {.section = "flow", .key = "direction", .type = "string", .default_text = "`\"x\"`", .allowed = "`\"x\"`, `\"y\"`, `\"z\"`", .unit = "", .choices = {"x", "y", "z"}, .plain_default = std::string("x"), .meaning = "axis of the mean flow"},
      {.section = "flow", .key = "tensor", .type = "boolean", .default_text = "false", .allowed = "", .unit = "", .plain_default = false, .meaning = "three runs on one mesh (x, y, z) and the full permeability tensor; excludes `direction`"},
      {.section = "flow", .key = "viscosity", .type = "number", .default_text = "1e-3", .allowed = "> 0", .unit = "Pa s", .range = Range{0, kInf, true, true}, .plain_default = 1e-3, .meaning = "μ (Pa s), water at 20 °C"},
      {.section = "flow", .key = "density", .type = "number", .default_text = "1000", .allowed = "> 0", .unit = "kg/m^3", .range = Range{0, kInf, true, true}, .plain_default = 1000.0, .meaning = "ρ (kg/m³)"},
      {.section = "flow", .key = "reynolds", .type = "number", .default_text = "none: creeping flow at Re = 10⁻³", .allowed = "(0, 100]", .unit = "", .range = Range{0, 100, true, false}, .meaning = "Re = ρ U_s D / μ. From 0.01 up the run keeps inertia (second-order upwind convection, a tolerance ten times tighter) and reports the apparent permeability at that Re"},
      {.section = "flow", .key = "tolerance", .type = "number", .default_text = "from `accuracy`", .allowed = "(0, 0.1)", .unit = "", .range = Range{0, 0.1, true, true}, .meaning = "initial residual of p and U at which SIMPLE stops"},
      {.section = "flow", .key = "max_iterations", .type = "integer", .default_text = "from `accuracy`", .allowed = "[10, 10⁶]", .unit = "", .range = Range{10, 1e6, false, false}, .meaning = "SIMPLE iterations at most; results.json says whether the run converged before it"},
      {.section = "flow", .key = "extrapolate", .type = "boolean", .default_text = "true at 32 or more cells per diameter (standard, fine), else false", .allowed = "not with `tensor`", .unit = "", .meaning = "also mesh and solve the box with cells twice as large (`coarse/`), and report k extrapolated to h → 0, with both meshes' k ([flow.md](flow.md#extrapolation-to-h--0))"},
      {.section = "flow", .key = "extrapolation_order", .type = "integer", .default_text = "2 for a lattice, 1 for a random packing", .allowed = "1 or 2, only with `extrapolate = true`", .unit = "", .range = Range{1, 2, false, false}, .meaning = "p of the error C hᵖ assumed: k₀ = (2ᵖ k_h − k_2h) / (2ᵖ − 1). The simple cubic array converges as h², two random packings about linearly in h from 16 cells per diameter on ([accuracy-cost.md](accuracy-cost.md#a-random-packing))"},
      {.section = "flow", .key = "samples", .type = "integer", .default_text = "1", .allowed = "[1, 100]; not with `[mesh] box_z`, not for a lattice", .unit = "", .range = Range{1, kMaxSamples, false, false}, .plain_default = std::int64_t{1}, .meaning = "K disjoint cubic boxes (each as tall as the lateral period), stacked in the bulk window with equal gaps below, between and above them, each meshed and solved as a case of its own (`sample_1/` to `sample_K/`); `porepack permeability` reports `medium`: their mean k, its standard error and 95% interval ([flow.md](flow.md#the-permeability-of-a-medium)). Refused, with the count that fits and the spheres that would, if the window is shorter than K boxes"},
  };
  // clang-format on
#pragma GCC diagnostic pop
  return table;
}

const KeySpec& key_spec(const std::string& section, const std::string& key) {
  for (const auto& k : key_specs())
    if (k.section == section && k.key == key) return k;
  throw common::InternalError(fmt::format("no scene key [{}] {} in scene/keys.cpp", section, key));
}

std::string reference_table(const std::string& section) {
  std::string out = section.empty() ? "| key | type | default | meaning |\n|---|---|---|---|\n"
                                    : "| key | type | default | allowed | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : key_specs()) {
    if (k.section != section) continue;
    if (section.empty()) out += fmt::format("| `{}` | {} | {} | {} |\n", k.key, k.type, k.default_text, k.meaning);
    else out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.key, k.type, k.default_text, k.allowed, k.unit, k.meaning);
  }
  return out;
}

std::string keys_reference(const std::string& section) {
  std::vector<std::string> sections;
  for (const auto& k : key_specs())
    if (!k.section.empty() && (sections.empty() || sections.back() != k.section)) sections.push_back(k.section);
  if (!section.empty()) {
    if (std::find(sections.begin(), sections.end(), section) == sections.end())
      throw common::UsageError(fmt::format("porepack keys: no section [{}]; the sections are {}", section, fmt::join(sections, ", ")));
    return reference_table(section);
  }
  std::string out = "## Top level\n\n" + reference_table("");
  for (const auto& s : sections) out += fmt::format("\n## `[{}]`\n\n{}", s, reference_table(s));
  return out;
}

}  // namespace porepack::scene
