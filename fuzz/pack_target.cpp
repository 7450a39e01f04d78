#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "analysis/contacts.hpp"
#include "analysis/measurements.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"
#include "fuzz/targets.hpp"
#include "packer/initial_placement.hpp"
#include "packer/lattice.hpp"
#include "packer/rearrangement.hpp"
#include "pipeline/pack_stage.hpp"
#include "scene/scene.hpp"

namespace porepack::fuzz {
namespace {

constexpr packer::FieldBudget kFieldBudget{.seconds = 1, .bytes = 2e8};

// The bytes, read as choices; past the end every choice is 0.
class Choices {
 public:
  Choices(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  unsigned byte() { return at_ < size_ ? data_[at_++] : 0u; }
  double unit() {  // [0, 1]
    const unsigned high = byte();
    return (high * 256.0 + byte()) / 65535.0;
  }
  double log_between(double lo, double hi) { return lo * std::pow(hi / lo, unit()); }  // log-uniform
  long between(long lo, long hi) { return lo + static_cast<long>(std::lround(unit() * static_cast<double>(hi - lo))); }
  bool one_in(unsigned k) { return byte() % k == 0; }
  // One of `edges` (boundaries and values outside the range) one time in eight, else `usual`.
  template <class T, std::size_t N>
  std::string value(const T (&edges)[N], const std::string& usual) {
    if (byte() % 8 != 0) return usual;
    return fmt::format("{}", edges[byte() % N]);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_, at_ = 0;
};

// A tiny scene: at most 24 spheres, domains from half a diameter to 8, every key in its range or on its edge.
// Each choice is its own statement: the order of a call's arguments is unspecified, and the same bytes must
// give the same scene under gcc (the corpus replay) and clang (the fuzzer).
std::string tiny_scene(Choices& c) {
  const double r = 1e-3;
  const auto number = [](double v) { return fmt::format("{}", v); };
  std::string s;
  if (c.one_in(8)) {
    const char* kinds[] = {"sc", "bcc", "fcc"};
    const double max_fraction[] = {std::numbers::pi / 6, std::sqrt(3.0) * std::numbers::pi / 8, std::sqrt(2.0) * std::numbers::pi / 6};
    const unsigned k = c.byte() % 3;
    const double edges[] = {max_fraction[k], max_fraction[k] * (1 + 1e-12), max_fraction[k] * (1 - 1e-12), 0.0, 1e-9, 1.0};
    const auto fraction = c.value(edges, number(max_fraction[k] * c.unit()));
    const long nx = c.between(1, 3);
    const long ny = c.between(1, 3);
    const long nz = c.between(1, 3);
    return fmt::format("[sizes]\ndistribution = \"uniform\"\nmedian_radius = {}\n[packing]\nlattice = \"{}\"\nsolid_fraction = {}\nlattice_cells = [{}, {}, {}]\n",
                           r, kinds[k], fraction, nx, ny, nz);
  }
  // The period from 0.8 to 12 median diameters: a wide distribution's largest spheres near its size.
  const double edge_sizes[] = {0.0, -1e-3, 1e-12, 2e-3, 1.999999e-3, 1e3};
  const auto size_x = c.value(edge_sizes, number(2 * r * c.log_between(0.8, 12)));
  const auto size_y = c.value(edge_sizes, number(2 * r * c.log_between(0.8, 12)));
  s += fmt::format("[domain]\nsize = [{}, {}]\n", size_x, size_y);
  const bool uniform = c.one_in(3);
  s += fmt::format("[sizes]\ndistribution = \"{}\"\nmedian_radius = {}\n", uniform ? "uniform" : "lognormal", r);
  if (!uniform) {
    const double sigmas[] = {0.0, 1.0, 2.0, 2.0000001, -0.1};
    const double truncations[] = {0.0, 0.5, 1e-12, 0.4999999};
    const auto sigma = c.value(sigmas, number(1.2 * c.unit()));
    const auto truncation = c.value(truncations, number(c.log_between(1e-4, 0.2)));
    s += fmt::format("sigma = {}\ntruncation = {}\n", sigma, truncation);
  }
  const long counts[] = {0, 1, 2, -1};
  const double porosities[] = {1e-9, 0.999999, 0.0, 1.0};
  const auto count = c.value(counts, fmt::format("{}", c.between(1, 24)));
  const auto phi0 = c.value(porosities, number(0.01 + 0.98 * c.unit()));
  const long seed = c.between(0, 1L << 31);
  s += fmt::format("[packing]\ncount = {}\nseed = {}\n", count, seed);
  const unsigned preset = c.byte() % 3;
  if (preset == 1) s += "preset = \"rcp\"\n";
  else if (preset == 2) s += "preset = \"rlp\"\n";
  else {
    const long sites = c.between(1, 8);
    const long index = c.between(1, sites);
    s += fmt::format("initial_porosity = {}\nstable_sites = {}\nporosity_index = {}\n", phi0, sites, index);
  }
  const double moves[] = {0, 1, 100'000'000, 100'000'001};
  const double steps[] = {0.0, 1e-12, 100.0, 101.0};
  const double shrinks[] = {0.0, 1.0, 1e-12, 0.999999};
  const double kicks[] = {0, 1, 1'000'000};
  // Usually moderate move counts and steps, so that the fuzzer runs many inputs a second; the runaway ones (10^8
  // moves, steps of 1e-12 r_o), which end on the move budget after seconds, come from the edges.
  const auto max_moves = c.value(moves, fmt::format("{}", std::lround(c.log_between(1, 1e4))));
  const auto max_step = c.value(steps, number(c.log_between(1e-2, 100)));
  const auto kicks_before_shrink = c.value(kicks, fmt::format("{}", std::lround(c.log_between(1, 1e6))));
  const auto shrink = c.value(shrinks, number(c.log_between(1e-3, 0.9)));
  const double spread = c.unit();
  const double small = c.unit();
  const bool bridging = !c.one_in(4);
  const bool rearrange = !c.one_in(10);
  s += fmt::format("max_moves = {}\nmax_step = {}\nkicks_before_shrink = {}\nshrink = {}\nsite_spread = {}\nsmall_radius = {}\n"
                   "bridging = {}\nrearrange = {}\n",
                   max_moves, max_step, kicks_before_shrink, shrink, 100 * spread * spread, 2 * small, bridging, rearrange);
  const auto packing_end = s.size();  // [packing] threads goes here, drawn last so that older inputs keep their scenes
  const double margin = c.unit();
  const bool rdf = c.one_in(2);
  s += fmt::format("[analysis]\nmargin = {}\nrdf = {}\n", 3 * margin, rdf);
  if (c.one_in(4)) {
    // From a hundredth of a diameter to a hundred domains, and beyond.
    const double lengths[] = {1e-12, 1e3, 0.0, -1.0};
    std::string l[3];
    for (auto& x : l) x = c.value(lengths, number(2 * r * c.log_between(0.01, 800)));
    s += fmt::format("[correlation]\nlengths = [{}, {}, {}]\n", l[0], l[1], l[2]);
  }
  const int threads[] = {1, 1, 2, 0};  // 0: the machine's cores
  s.insert(packing_end, fmt::format("threads = {}\n", threads[c.byte() % 4]));
  return s;
}

void check(bool ok, const std::string& what, const std::string& scene) {
  if (!ok) throw Finding(fmt::format("{}\n--- scene:\n{}", what, scene));
}

// `floor`: the packing rests on z = 0 (a lattice is periodic in z instead).
void check_packing(const packer::Packing& p, bool overlap_free, const std::string& scene, bool floor = true) {
  for (const auto& s : p.spheres) {
    check(s.centre.allFinite() && std::isfinite(s.radius) && s.radius > 0, "a sphere is not finite", scene);
    if (!overlap_free) continue;
    check(!floor || s.centre.z() - s.radius >= -1e-9 * s.radius, fmt::format("a sphere is below the floor: z = {}, r = {}", s.centre.z(), s.radius),
          scene);
    check(s.centre.x() >= 0 && s.centre.x() < p.domain.size_x && s.centre.y() >= 0 && s.centre.y() < p.domain.size_y,
          fmt::format("a centre left the periodic cell: ({}, {})", s.centre.x(), s.centre.y()), scene);
  }
  if (!overlap_free || p.spheres.empty()) return;
  const auto contacts = analysis::find_contacts(p, 1e-6);
  check(contacts.max_overlap_relative <= 1e-9, fmt::format("spheres overlap by {} of their radii sum", contacts.max_overlap_relative),
        scene);
}

}  // namespace

// Seconds of the one-thread rearrangement under which the fuzz target packs again on the scene's threads to compare.
constexpr double kCompareThreadsBelow = 2.0;

PackOutcome pack_scene(const std::string& text) {
  // POREPACK_FUZZ_SHOW=1 prints each scene and how it ended, to see what a corpus reaches.
  const bool show = std::getenv("POREPACK_FUZZ_SHOW") != nullptr;
  const auto refused = [&](const std::exception& e) {
    if (show) fmt::print(stderr, "--- refused: {}\n", e.what());
    return PackOutcome{e.what(), 0};
  };
  if (show) fmt::print(stderr, "--- scene:\n{}", text);
  scene::Scene sc;
  try {
    sc = scene::parse_scene(text, "fuzz.toml");
  } catch (const common::Error& e) {
    return refused(e);
  }
  if (sc.is_lattice()) {
    const auto p = packer::lattice_packing(*sc.packing.lattice, *sc.sizes.median_radius,
                                           sc.packing.solid_fraction, sc.packing.lattice_cells);
    check_packing(p, true, text, false);
    return {"", p.spheres.size()};
  }
  // The libraries' refusals of a scene are common::Error (common::SettingError names the scene key). A
  // std::invalid_argument is a library precondition the scene parser should have refused first, so reaching one from a
  // scene is a finding (porepack would report it as an internal error).
  packer::Packing packing;
  try {
    std::optional<analysis::DepthRatioPilot> pilot;
    // As porepack pack places it, the depth pilot included, within a budget that keeps one input under the fuzzer's
    // -timeout and -rss_limit_mb: the product allows ten minutes and the machine's memory (docs/testing.md, Bounds).
    const auto correlated = pipeline::correlation_for(sc, &pilot, kFieldBudget);
    packing = packer::place_initial(sc.placement(), sc.size_distribution(), correlated ? &*correlated : nullptr);
    check_packing(packing, false, text);
    if (sc.packing.rearrange) {
      // On one thread first, as before threads came; then, where that was quick, on the scene's threads too, which must
      // give the same packing bit for bit. Threads slow libFuzzer's own bookkeeping down many times, so a slow input
      // is packed on one thread only (Rearrangement.AnyNumberOfThreadsGivesTheSamePacking checks slow scenes).
      const auto placed = packing;
      auto one_thread = sc.rearrangement();
      one_thread.threads = 1;
      const common::Stopwatch clock;
      const auto stats = packer::rearrange(packing, one_thread);
      check_packing(packing, true, text);
      if (sc.packing.threads != 1 && clock.seconds() < kCompareThreadsBelow) {
        auto threaded = placed;
        const auto t = packer::rearrange(threaded, sc.rearrangement());
        check(threaded.spheres.size() == packing.spheres.size(), "threads change the number of spheres", text);
        for (std::size_t i = 0; i < threaded.spheres.size(); ++i)
          check(threaded.spheres[i].centre == packing.spheres[i].centre && threaded.spheres[i].radius == packing.spheres[i].radius,
                fmt::format("{} threads move sphere {}", t.threads, i), text);
      }
      check(stats.stability_violations == 0, fmt::format("{} spheres break their stability rule", stats.stability_violations), text);
    }
    if (packing.spheres.empty()) return {"", 0};
    const auto m = analysis::measure(packing, sc.analysis, *sc.sizes.median_radius);
    check(std::isfinite(m.porosity) && std::isfinite(m.porosity_whole), "a porosity is not finite", text);
    if (sc.packing.rearrange) check(m.porosity_whole >= -1e-12 && m.porosity_whole <= 1, fmt::format("porosity {}", m.porosity_whole), text);
  } catch (const common::Error& e) {
    return refused(e);
  } catch (const std::invalid_argument& e) {
    check(false, fmt::format("a library precondition, not a scene error: {}", e.what()), text);
  }
  if (show) fmt::print(stderr, "--- packed {} spheres\n", packing.spheres.size());
  return {"", packing.spheres.size()};
}

int pack_input(const std::uint8_t* data, std::size_t size) {
  Choices choices(data, size);
  pack_scene(tiny_scene(choices));
  return 0;
}

}  // namespace porepack::fuzz
