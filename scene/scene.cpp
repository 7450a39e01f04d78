#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "packer/lattice.hpp"

namespace porepack::scene {

const std::vector<SectionKeys>& known_keys() {
  static const std::vector<SectionKeys> keys = [] {
    std::vector<SectionKeys> out;
    for (const auto& k : key_specs()) {
      if (k.section.empty()) continue;  // the top level's description
      if (out.empty() || out.back().section != k.section) out.push_back({k.section, {}});
      out.back().keys.push_back(k.key);
    }
    return out;
  }();
  return keys;
}
namespace {

using common::InputError;

const std::vector<std::string> kSections = [] {
  std::vector<std::string> out;
  for (const auto& s : known_keys()) out.push_back(s.section);
  return out;
}();

// The keys of `section` (known_keys()).
const std::vector<std::string>& keys_of(const std::string& section) {
  for (const auto& s : known_keys())
    if (s.section == section) return s.keys;
  throw std::logic_error("no scene section " + section);
}

struct AccuracyValues {
  double cells_per_diameter;
  double tolerance;
  int max_iterations;
};

// Measured in docs/accuracy-cost.md (bench/accuracy_cost.py): error against Zick & Homsy and against
// the finest mesh, and wall time, for each preset.
AccuracyValues accuracy_values(const std::string& name) {
  if (name == "draft") return {16, 1e-3, 3000};
  if (name == "fine") return {64, 1e-5, 10000};
  return {32, 1e-4, 6000};
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& word, const std::vector<std::string>& allowed) {
  std::string best;
  std::size_t best_d = 3;  // suggest only close misspellings
  for (const auto& a : allowed) {
    const bool prefix = word.size() >= 3 && (a.rfind(word, 0) == 0 || word.rfind(a, 0) == 0);
    const std::size_t d = prefix ? 0 : edit_distance(word, a);
    if (d < best_d) best_d = d, best = a;
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

std::string describe(const toml::node& n) {
  std::ostringstream os;
  if (n.is_string()) {
    os << '"' << n.value_or<std::string>("") << '"';
  } else if (n.is_table()) {
    return "a table";
  } else if (n.is_floating_point()) {
    return fmt::format("{}", n.as_floating_point()->get());  // the shortest that reads back: 2.1, not 2.1000000000000001
  } else if (n.is_array()) {
    os << *n.as_array();
  } else {
    n.visit([&](auto&& v) { os << v; });
  }
  std::string s = os.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// Where a key came from: "file:line:col", or the --set expression that put it there.
class Locator {
 public:
  Locator(std::string source, std::map<std::string, std::string> overrides)
      : source_(std::move(source)), overrides_(std::move(overrides)) {}
  std::string at(const std::string& path, const toml::node* n) const {
    return n ? at(path, n->source()) : at(path, toml::source_region{});
  }
  std::string at(const std::string& path, const toml::source_region& where) const {
    if (auto it = overrides_.find(path); it != overrides_.end()) return fmt::format("--set {}", it->second);
    if (where.begin.line > 0) return fmt::format("{}:{}:{}", source_, where.begin.line, where.begin.column);
    return source_;
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::string, std::string> overrides_;
};

// What a key's range is, as an error message says it: "in (0, 1)", "> 0 (m)".
std::string allowed_text(const KeySpec& spec) {
  const bool interval = !spec.allowed.empty() && (spec.allowed[0] == '(' || spec.allowed[0] == '[');
  return fmt::format("{}{}{}", interval ? "in " : "", spec.allowed, spec.unit.empty() ? "" : fmt::format(" ({})", spec.unit));
}

// Reads the keys of one section with their types and ranges, and rejects the keys it did not read.
class SectionReader {
 public:
  SectionReader(const toml::table* table, std::string name, const Locator& loc, std::vector<std::string> allowed)
      : table_(table), name_(std::move(name)), loc_(loc), allowed_(std::move(allowed)) {
    if (!table_) return;
    for (auto&& [key, node] : *table_) {
      const std::string k(key.str());
      if (std::find(allowed_.begin(), allowed_.end(), k) == allowed_.end()) {
        throw InputError(fmt::format("{}: [{}] unknown key '{}'{}; allowed: {}", loc_.at(name_ + "." + k, key.source()),
                                     name_, k, suggestion(k, allowed_), fmt::join(allowed_, ", ")));
      }
    }
  }

  const toml::node* node(const std::string& key) const { return table_ ? table_->get(key) : nullptr; }
  bool has(const std::string& key) const { return node(key) != nullptr; }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(fmt::format("{}: [{}] {}: {}", loc_.at(name_ + "." + key, node(key)), name_, key, what));
  }
  [[noreturn]] void fail_type(const std::string& key, const char* expected) const {
    const auto* n = node(key);
    fail(key, n->is_table() ? fmt::format("expected {}, got a table", expected)
                            : fmt::format("expected {}, got {} {}", expected, type_name(*n), describe(*n)));
  }

  // A real number; integers are accepted. `ok` says whether it is in range; `range` says what is.
  std::optional<double> number(const std::string& key, const std::function<bool(double)>& ok, const std::string& range) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    double v;
    if (const auto* f = n->as_floating_point()) v = f->get();
    else if (const auto* i = n->as_integer()) v = static_cast<double>(i->get());
    else fail_type(key, "a number");
    if (!std::isfinite(v) || !ok(v)) fail(key, fmt::format("must be {}, got {}", range, describe(*n)));
    return v;
  }
  // A number in the range of the key's row of scene/keys.cpp; its default there where it is left out.
  std::optional<double> number(const std::string& key) const {
    const auto& spec = key_spec(name_, key);
    return number(key, [&](double v) { return spec.range->contains(v); }, allowed_text(spec));
  }
  double number_or_default(const std::string& key) const { return number(key).value_or(std::get<double>(key_spec(name_, key).plain_default)); }
  std::optional<std::int64_t> integer(const std::string& key) const {
    const auto& r = *key_spec(name_, key).range;
    // The largest int64 does not round-trip through a double: a range up to it is up to the largest.
    const auto hi = r.hi >= 9.2e18 ? std::numeric_limits<std::int64_t>::max() : static_cast<std::int64_t>(r.hi);
    return integer(key, static_cast<std::int64_t>(r.lo), hi);
  }
  std::int64_t integer_or_default(const std::string& key) const {
    return integer(key).value_or(std::get<std::int64_t>(key_spec(name_, key).plain_default));
  }
  bool boolean_or_default(const std::string& key) const { return boolean(key).value_or(std::get<bool>(key_spec(name_, key).plain_default)); }
  std::optional<std::string> choice(const std::string& key) const { return choice(key, key_spec(name_, key).choices); }
  // A choice as its enum (ChoiceKey<E> names the key: its choices are the enum's values in order).
  template <class E>
  std::optional<E> choice_of() const {
    const auto& spec = key_spec(ChoiceKey<E>::section, ChoiceKey<E>::key);
    const auto v = choice(spec.key);
    if (!v) return std::nullopt;
    return static_cast<E>(std::find(spec.choices.begin(), spec.choices.end(), *v) - spec.choices.begin());
  }
  template <class E>
  E choice_of_or_default() const {
    const auto& spec = key_spec(ChoiceKey<E>::section, ChoiceKey<E>::key);
    const auto& d = std::get<std::string>(spec.plain_default);
    return choice_of<E>().value_or(static_cast<E>(std::find(spec.choices.begin(), spec.choices.end(), d) - spec.choices.begin()));
  }
  std::optional<std::int64_t> integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    const auto* i = n->as_integer();
    if (!i) fail_type(key, "an integer");
    if (i->get() < lo || i->get() > hi) fail(key, fmt::format("must be an integer in [{}, {}], got {}", lo, hi, i->get()));
    return i->get();
  }
  std::optional<bool> boolean(const std::string& key) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail_type(key, "true or false");
    return n->as_boolean()->get();
  }
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& options) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail_type(key, fmt::format("one of \"{}\"", fmt::join(options, "\", \"")).c_str());
    const std::string v = n->as_string()->get();
    if (std::find(options.begin(), options.end(), v) == options.end())
      fail(key, fmt::format("must be one of \"{}\", got \"{}\"{}", fmt::join(options, "\", \""), v, suggestion(v, options)));
    return v;
  }
  std::optional<std::string> string(const std::string& key) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail_type(key, "a string");
    return n->as_string()->get();
  }
  // An array of real numbers (integers accepted) of length `size` (0: any length).
  std::optional<std::vector<double>> numbers(const std::string& key, std::size_t size) const {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    const auto* a = n->as_array();
    const std::string expected = size ? fmt::format("an array of {} numbers", size) : std::string("an array of numbers");
    if (!a) fail_type(key, expected.c_str());
    if (size && a->size() != size) fail(key, fmt::format("expected {}, got {} with {} elements", expected, describe(*n), a->size()));
    std::vector<double> out;
    for (const auto& e : *a) {
      if (const auto* f = e.as_floating_point()) out.push_back(f->get());
      else if (const auto* i = e.as_integer()) out.push_back(static_cast<double>(i->get()));
      else fail(key, fmt::format("expected {}, got {} in it", expected, type_name(e)));
      if (!std::isfinite(out.back())) fail(key, "elements must be finite numbers");
    }
    return out;
  }
  const std::string& name() const { return name_; }

 private:
  const toml::table* table_;
  std::string name_;
  const Locator& loc_;
  std::vector<std::string> allowed_;
};

const toml::table* section_table(const toml::table& root, const std::string& name, const Locator& loc) {
  const auto* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw InputError(fmt::format("{}: '{}' must be a section [{}], got {}", loc.at(name, n), name, name, type_name(*n)));
  return n->as_table();
}

// Applies "section.key=value" to the document; returns the location table for messages.
std::map<std::string, std::string> apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  std::map<std::string, std::string> where;
  for (const auto& expr : overrides) {
    const auto eq = expr.find('=');
    const std::string path = eq == std::string::npos ? expr : expr.substr(0, eq);
    const auto dot = path.find('.');
    if (eq == std::string::npos || dot == std::string::npos || path.find('.', dot + 1) != std::string::npos || dot == 0 ||
        dot + 1 == path.size()) {
      throw common::UsageError(fmt::format("--set '{}': expected section.key=value, e.g. packing.count=1000", expr));
    }
    const std::string section = path.substr(0, dot), key = path.substr(dot + 1), text = expr.substr(eq + 1);
    if (std::find(kSections.begin(), kSections.end(), section) == kSections.end()) {
      throw InputError(fmt::format("--set {}: unknown section [{}]{}; allowed: {}", expr, section, suggestion(section, kSections),
                                   fmt::join(kSections, ", ")));
    }
    toml::table value_doc;
    try {
      value_doc = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      value_doc = toml::table{{"v", text}};  // a bare word: a string
    }
    auto* sec = root.get(section);
    if (!sec) {
      root.insert(section, toml::table{});
      sec = root.get(section);
    }
    if (!sec->is_table()) throw InputError(fmt::format("--set {}: '{}' is not a section in the scene", expr, section));
    sec->as_table()->insert_or_assign(key, *value_doc.get("v"));
    where[path] = expr;
  }
  return where;
}

struct PresetValues {
  double initial_porosity;
  int stable_sites, porosity_index;
};

// Measured (docs/validation.md): with phi_0 >= 0.45 the porosity index alone spans the range, from the
// highest of N_s = 20 sites (RLP) to the lowest (RCP); lower phi_0 densifies only by shrinking spheres.
PresetValues preset_values(const std::string& name) {
  if (name == "rlp") return {0.50, 20, 1};
  return {0.50, 20, 20};
}

// 32 or more cells per diameter, one direction: the coarse mesh (half as fine) is then where k falls
// regularly, as h^2 for the simple cubic array and about as h for random packings.
bool extrapolate_by_default(const Scene& sc) { return sc.mesh.cells_per_diameter >= 32 && !sc.flow.tensor; }

int extrapolation_order_by_default(const Scene& sc) { return sc.is_lattice() ? 2 : 1; }

// Mirror faces need a flow that does not cross them, and a lattice's box is its period.
bool mirror_faces_allowed(const Scene& sc) { return !sc.is_lattice() && !sc.flow.tensor && sc.flow.direction != Axis::z; }

// Mirror where it can be: measured, the z tiling's seam raises a lateral k by far more than mirror faces lower it
// (docs/meshing.md#the-z-faces).
ZFaces z_faces_by_default(const Scene& sc) { return mirror_faces_allowed(sc) ? ZFaces::mirror : ZFaces::periodic; }

std::string toml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML tells floats from integers
  return s;
}

std::string toml_string(const std::string& s) {
  std::ostringstream os;
  os << toml::value<std::string>(s);
  return os.str();
}

}  // namespace

packer::SizeDistribution Scene::size_distribution() const {
  if (sizes.distribution == Distribution::table) {
    packer::TabulatedSizes t;
    for (const auto& [d, f] : sizes.table) {
      t.diameters.push_back(d);
      t.cumulative.push_back(f);
    }
    t.mass_basis = sizes.table_basis == TableBasis::mass;
    return packer::SizeDistribution(t);
  }
  const double sigma = sizes.distribution == Distribution::uniform ? 0.0 : sizes.sigma;
  return packer::SizeDistribution(packer::LognormalSizes{*sizes.median_radius, sigma, sizes.truncation});
}

std::optional<packer::Correlation> Scene::correlated_radii() const {
  if (!correlation) return std::nullopt;
  packer::Correlation c;
  c.field.length_x = correlation->length_x;
  c.field.length_y = correlation->length_y;
  c.field.length_z = correlation->length_z;
  c.field.spacing = correlation->grid_spacing.value_or(2 * size_distribution().median_radius());
  c.field.seed = correlation->seed.value_or(packing.seed);
  c.placement = correlation->placement;
  c.vertical_scale = correlation->vertical_scale.value_or(1.0);  // absent: the pack stage measures it on a pilot
  return c;
}

packer::RearrangementSpec Scene::rearrangement() const {
  const double r_o = size_distribution().median_radius();
  packer::RearrangementSpec r;
  r.stable_sites = packing.stable_sites;
  r.porosity_index = packing.porosity_index;
  r.max_moves = packing.max_moves;
  r.max_step = packing.max_step * r_o;
  r.small_radius = packing.small_radius * r_o;
  r.bridging = packing.bridging;
  r.kicks_before_shrink = packing.kicks_before_shrink;
  r.shrink = packing.shrink;
  r.site_spread = packing.site_spread;
  r.threads = packing.threads;
  r.seed = packing.seed;
  return r;
}

packer::PlacementSpec Scene::placement() const {
  packer::PlacementSpec p;
  p.size_x = domain.size_x;
  p.size_y = domain.size_y;
  p.height = domain.height;
  p.count = packing.count;
  p.initial_porosity = packing.initial_porosity;
  p.seed = packing.seed;
  return p;
}

Scene parse_scene(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: not valid TOML: {}", source, b.line, b.column, e.description()));
  }
  const Locator loc(source, apply_overrides(root, overrides));

  Scene sc;
  sc.source = source;
  sc.overrides = overrides;
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    if (k == "description") continue;
    if (std::find(kSections.begin(), kSections.end(), k) == kSections.end()) {
      throw InputError(fmt::format("{}: unknown section or key '{}'{}; allowed: description, [{}]", loc.at(k, key.source()), k,
                                   suggestion(k, kSections), fmt::join(kSections, "], [")));
    }
  }
  if (const auto* d = root.get("description")) {
    if (!d->is_string()) throw InputError(fmt::format("{}: description: expected a string, got {}", loc.at("description", d), type_name(*d)));
    sc.description = d->as_string()->get();
  }

  const toml::table* packing_table = section_table(root, "packing", loc);
  const bool lattice = packing_table && packing_table->get("lattice");

  // [domain]
  const SectionReader domain(section_table(root, "domain", loc), "domain", loc, keys_of("domain"));
  if (lattice) {
    if (root.get("domain"))
      throw InputError(fmt::format("{}: [domain] does not apply to a lattice: its period follows from [packing] solid_fraction, "
                                   "lattice_cells and the radius", loc.at("domain", root.get("domain"))));
    if (root.get("correlation"))
      throw InputError(fmt::format("{}: [correlation] does not apply to a lattice (all spheres have one radius)", loc.at("correlation", root.get("correlation"))));
  } else if (!domain.has("size")) throw InputError(fmt::format("{}: [domain] size = [X, Y] is required (lateral period in metres)", source));
  if (!lattice) {
    const auto size = *domain.numbers("size", 2);
    if (!(size[0] > 0 && size[1] > 0)) domain.fail("size", fmt::format("both lengths must be > 0 (metres), got [{}, {}]", size[0], size[1]));
    sc.domain.size_x = size[0];
    sc.domain.size_y = size[1];
    sc.domain.height = domain.number("height");
  }

  // [sizes]
  const SectionReader sizes(section_table(root, "sizes", loc), "sizes", loc, keys_of("sizes"));
  sc.sizes.distribution = sizes.choice_of_or_default<Distribution>();
  const std::string& dist = name_of(sc.sizes.distribution);
  if (lattice && sc.sizes.distribution != Distribution::uniform)
    throw InputError(fmt::format("{}: a lattice has one radius: [sizes] distribution must be \"uniform\" (with median_radius the "
                                 "sphere radius), got \"{}\"",
                                 sizes.has("distribution") ? loc.at("sizes.distribution", sizes.node("distribution")) : source,
                                 dist));
  auto only_for = [&](const std::string& key, const std::vector<std::string>& kinds) {
    if (sizes.has(key) && std::find(kinds.begin(), kinds.end(), dist) == kinds.end())
      sizes.fail(key, fmt::format("applies to distribution = \"{}\" only, not \"{}\"", fmt::join(kinds, "\" or \""), dist));
  };
  only_for("median_radius", {"lognormal", "uniform"});
  only_for("sigma", {"lognormal"});
  only_for("truncation", {"lognormal"});
  only_for("table", {"table"});
  only_for("table_basis", {"table"});
  if (dist != "table") {
    sc.sizes.median_radius = sizes.number("median_radius");
    if (!sc.sizes.median_radius)
      throw InputError(fmt::format("{}: [sizes] median_radius (r_o, metres) is required for distribution = \"{}\"", source, dist));
  }
  if (dist == "lognormal") {
    sc.sizes.sigma = sizes.number_or_default("sigma");
    sc.sizes.truncation = sizes.number_or_default("truncation");
  } else if (dist == "uniform") {
    sc.sizes.sigma = 0;  // a log-normal of no spread, cut where the table's default cuts it
    sc.sizes.truncation = sizes.number_or_default("truncation");
  } else {
    const auto* n = sizes.node("table");
    if (!n) throw InputError(fmt::format("{}: [sizes] table = [[d, F], ...] is required for distribution = \"table\"", source));
    const auto* rows = n->as_array();
    if (!rows) sizes.fail_type("table", "an array of [diameter, cumulative fraction] pairs");
    for (std::size_t k = 0; k < rows->size(); ++k) {
      const auto* row = (*rows)[k].as_array();
      auto num = [&](std::size_t j) -> std::optional<double> {
        if (!row || row->size() != 2) return std::nullopt;
        if (const auto* f = (*row)[j].as_floating_point()) return f->get();
        if (const auto* i = (*row)[j].as_integer()) return static_cast<double>(i->get());
        return std::nullopt;
      };
      const auto d = num(0), f = num(1);
      if (!d || !f) sizes.fail("table", fmt::format("row {} must be [diameter (m), cumulative fraction], got {}", k + 1, describe((*rows)[k])));
      sc.sizes.table.emplace_back(*d, *f);
    }
    sc.sizes.table_basis = sizes.choice_of_or_default<TableBasis>();
    try {
      (void)sc.size_distribution();
    } catch (const std::invalid_argument& e) {
      sizes.fail("table", e.what());
    }
  }

  // [packing]
  const auto& packing_keys = keys_of("packing");
  std::vector<std::string> random_keys;  // the keys of a random packing, which a lattice refuses
  for (const auto& k : packing_keys)
    if (k != "seed" && k != "lattice" && k != "solid_fraction" && k != "lattice_cells") random_keys.push_back(k);
  const SectionReader packing(packing_table, "packing", loc, packing_keys);
  auto& pk = sc.packing;
  if (lattice) {
    for (const auto& key : random_keys)
      if (packing.has(key)) packing.fail(key, "applies to random packings only, not to a lattice");
    pk.lattice = packing.choice_of<packer::LatticeKind>();
    const auto kind = *pk.lattice;
    const double touching = packer::touching_solid_fraction(kind);
    const auto c = packing.number("solid_fraction", [&](double v) { return v > 0 && v <= touching; },
                                  fmt::format("in (0, {}] (touching spheres)", touching));
    if (!c) throw InputError(fmt::format("{}: [packing] solid_fraction (c, 0 < c <= {}) is required with lattice", source, touching));
    pk.solid_fraction = *c;
    if (auto cells = packing.numbers("lattice_cells", 3)) {
      for (int k = 0; k < 3; ++k) {
        const double v = (*cells)[k];
        if (!(v >= 1 && v <= 64 && v == std::floor(v))) packing.fail("lattice_cells", "must be three integers in [1, 64]");
        pk.lattice_cells[k] = static_cast<int>(v);
      }
    }
    pk.rearrange = false;
    pk.count = static_cast<std::uint64_t>(packer::spheres_per_cell(kind)) * pk.lattice_cells[0] * pk.lattice_cells[1] * pk.lattice_cells[2];
    const double L = packer::lattice_spacing(kind, *sc.sizes.median_radius, pk.solid_fraction);
    sc.domain.size_x = L * pk.lattice_cells[0];
    sc.domain.size_y = L * pk.lattice_cells[1];
    sc.domain.height = L * pk.lattice_cells[2];
  } else {
    for (const char* key : {"solid_fraction", "lattice_cells"})
      if (packing.has(key)) packing.fail(key, "applies only with lattice = \"sc\", \"bcc\" or \"fcc\"");
  }
  pk.preset = packing.choice_of<Preset>();
  // Without a preset or target_porosity: the key table's defaults.
  double phi0 = std::get<double>(key_spec("packing", "initial_porosity").plain_default);
  auto ns = std::get<std::int64_t>(key_spec("packing", "stable_sites").plain_default);
  auto index = std::get<std::int64_t>(key_spec("packing", "porosity_index").plain_default);
  if (pk.preset) {
    for (const char* key : {"initial_porosity", "stable_sites", "porosity_index"})
      if (packing.has(key)) packing.fail(key, fmt::format("is set by preset = \"{}\"; give one or the other", name_of(*pk.preset)));
    const auto p = preset_values(name_of(*pk.preset));
    phi0 = p.initial_porosity, ns = p.stable_sites, index = p.porosity_index;
  }
  pk.target_porosity = packing.number("target_porosity");
  if (pk.target_porosity) {
    if (pk.preset) packing.fail("target_porosity", "cannot be combined with preset; give one or the other");
    if (packing.has("porosity_index")) packing.fail("porosity_index", "is chosen by target_porosity; give one or the other");
    phi0 = 0.50, ns = 20, index = 1;  // the calibration varies I over N_s = 20 sites (docs/algorithm.md)
  }
  pk.pilot_count = static_cast<std::uint64_t>(packing.integer_or_default("pilot_count"));
  if (packing.has("pilot_count") && !pk.target_porosity) packing.fail("pilot_count", "applies only with target_porosity");
  if (auto c = packing.integer("count")) pk.count = static_cast<std::uint64_t>(*c);
  pk.initial_porosity = packing.number("initial_porosity").value_or(phi0);
  pk.stable_sites = static_cast<int>(packing.integer("stable_sites").value_or(ns));
  pk.porosity_index = static_cast<int>(packing.integer("porosity_index").value_or(index));
  pk.rearrange = packing.boolean_or_default("rearrange");
  pk.max_step = packing.number_or_default("max_step");
  pk.small_radius = packing.number_or_default("small_radius");
  pk.bridging = packing.boolean_or_default("bridging");
  pk.kicks_before_shrink = static_cast<int>(packing.integer_or_default("kicks_before_shrink"));
  pk.shrink = packing.number_or_default("shrink");
  pk.site_spread = packing.number_or_default("site_spread");
  pk.threads = static_cast<int>(packing.integer_or_default("threads"));
  if (sc.packing.porosity_index > sc.packing.stable_sites)
    packing.fail(packing.has("porosity_index") ? "porosity_index" : "stable_sites",
                 fmt::format("porosity_index I = {} must be <= stable_sites N_s = {}", sc.packing.porosity_index, sc.packing.stable_sites));
  sc.packing.max_moves = static_cast<int>(packing.integer_or_default("max_moves"));
  sc.packing.seed = static_cast<std::uint64_t>(packing.integer_or_default("seed"));

  if (lattice) pk.rearrange = false;
  if (!lattice && sc.domain.height.has_value() == sc.packing.count.has_value()) {
    throw InputError(fmt::format("{}: give exactly one of [domain] height (and spheres fill it to phi_0 by Eq. 3.3) "
                                 "or [packing] count (and the height follows); {}",
                                 source, sc.domain.height ? "both are given" : "neither is given"));
  }

  // [correlation]
  if (const auto* table = section_table(root, "correlation", loc)) {
    const SectionReader co(table, "correlation", loc, keys_of("correlation"));
    CorrelationSection c;
    c.model = co.choice_of_or_default<CorrelationModel>();
    c.placement = co.choice_of_or_default<packer::CorrelatedPlacement>();
    if (!co.has("lengths")) throw InputError(fmt::format("{}: [correlation] lengths = [l_cx, l_cy, l_cz] (metres) is required", source));
    const auto l = *co.numbers("lengths", 3);
    if (!(l[0] > 0 && l[1] > 0 && l[2] > 0)) co.fail("lengths", fmt::format("all three must be > 0 (metres), got [{}, {}, {}]", l[0], l[1], l[2]));
    c.length_x = l[0], c.length_y = l[1], c.length_z = l[2];
    c.grid_spacing = co.number("grid_spacing");
    c.vertical_scale = co.number("vertical_scale");
    if (c.vertical_scale && c.placement != packer::CorrelatedPlacement::even_solid)
      co.fail("vertical_scale", "applies to placement = \"even_solid\" only (the paper's placement reads the field where each sphere is placed)");
    if (auto seed = co.integer("seed")) c.seed = static_cast<std::uint64_t>(*seed);
    sc.correlation = c;
  }

  // [analysis]
  const SectionReader an(section_table(root, "analysis", loc), "analysis", loc, keys_of("analysis"));
  auto& a = sc.analysis;
  a.margin = an.number_or_default("margin");
  a.rdf = an.boolean_or_default("rdf");
  a.rdf_max = an.number_or_default("rdf_max");
  // At most 10^6 bins: g(r) needs far fewer, and 5 / 1e-9 of them grew to 24 GB (issue 15).
  a.rdf_bin = an.number("rdf_bin", [&](double v) { return v >= a.rdf_max * 1e-6 && v <= a.rdf_max; },
                        fmt::format("in [rdf_max / 10^6, rdf_max] = [{:.3g}, {}] mean diameters", a.rdf_max * 1e-6, a.rdf_max))
                  .value_or(0.02);
  a.rdf_error = an.number_or_default("rdf_error");
  a.profile_bin = an.number_or_default("profile_bin");
  a.contact_tolerance =
      an.number_or_default("contact_tolerance");
  if (auto e = an.numbers("radius_class_edges", 0)) {
    if (e->size() < 2) an.fail("radius_class_edges", "needs at least two edges (metres)");
    for (std::size_t k = 0; k < e->size(); ++k) {
      if (!((*e)[k] >= 0) || (k > 0 && !((*e)[k] > (*e)[k - 1])))
        an.fail("radius_class_edges", fmt::format("edges must be >= 0 and increase strictly; element {} is {}", k + 1, (*e)[k]));
    }
    a.radius_class_edges = *e;
  }

  // [flow] first: its accuracy preset gives [mesh] cells_per_diameter its default.
  sc.has_flow = root.get("mesh") || root.get("flow");
  sc.flow_section = root.get("flow") != nullptr;
  const SectionReader fl(section_table(root, "flow", loc), "flow", loc, keys_of("flow"));
  auto& f = sc.flow;
  f.accuracy = fl.choice_of_or_default<Accuracy>();
  const auto acc = accuracy_values(name_of(f.accuracy));
  f.direction = fl.choice_of_or_default<Axis>();
  f.tensor = fl.boolean_or_default("tensor");
  if (f.tensor && fl.has("direction")) fl.fail("direction", "tensor = true runs all three directions; give one or the other");
  f.viscosity = fl.number_or_default("viscosity");
  f.density = fl.number_or_default("density");
  f.reynolds = fl.number("reynolds");
  f.tolerance = fl.number("tolerance").value_or(acc.tolerance);
  f.max_iterations = static_cast<int>(fl.integer("max_iterations").value_or(acc.max_iterations));

  // A sphere wider than the lateral period overlaps its own image across it, which no move can undo
  // (issue 15: domain.size = [1e-4, 1e-4] with 0.2 mm spheres packed to porosity -1.24).
  if (!lattice) {
    const double d_max = 2 * sc.size_distribution().max_radius();
    const double period = std::min(sc.domain.size_x, sc.domain.size_y);
    if (d_max > period * (1 + 1e-12))  // a sphere exactly as wide as the period touches its image: allowed
      throw InputError(fmt::format("{}: [sizes] allows spheres up to {:.4g} m across, wider than the lateral period {:.4g} m ([domain] "
                                   "size): such a sphere overlaps its own periodic image; widen [domain] size to at least {} m or "
                                   "narrow [sizes] (sigma, truncation, the table)",
                                   source, d_max, period, d_max));
  }

  // [mesh]
  const SectionReader me(section_table(root, "mesh", loc), "mesh", loc, keys_of("mesh"));
  auto& m = sc.mesh;
  if (auto z = me.numbers("box_z", 2)) {
    if (lattice) me.fail("box_z", "does not apply to a lattice: the box is its period");
    if (!((*z)[0] >= 0 && (*z)[1] > (*z)[0])) me.fail("box_z", fmt::format("must be [z0, z1] with 0 <= z0 < z1 (metres), got [{}, {}]", (*z)[0], (*z)[1]));
    m.box_z = std::make_pair((*z)[0], (*z)[1]);
  }
  if (auto xy = me.numbers("box_xy", 2)) {
    if (lattice) me.fail("box_xy", "does not apply to a lattice: the box is its period");
    if (!((*xy)[0] >= 0 && (*xy)[0] < sc.domain.size_x && (*xy)[1] >= 0 && (*xy)[1] < sc.domain.size_y))
      me.fail("box_xy", fmt::format("must be [x0, y0] with 0 <= x0 < {} and 0 <= y0 < {} (metres, within the period), got [{}, {}]",
                                    sc.domain.size_x, sc.domain.size_y, (*xy)[0], (*xy)[1]));
    m.box_xy = std::array<double, 2>{(*xy)[0], (*xy)[1]};
  }
  m.z_faces = me.choice_of<ZFaces>().value_or(z_faces_by_default(sc));
  if (m.z_faces == ZFaces::mirror && !mirror_faces_allowed(sc)) {
    if (lattice) me.fail("z_faces", "\"mirror\" does not apply to a lattice: its box is its period, periodic along z");
    me.fail("z_faces", "\"mirror\" closes the box's top and bottom, so no flow crosses them: give [flow] direction = \"x\" or \"y\" "
                       "(and no tensor), or z_faces = \"periodic\"");
  }
  m.cells_per_diameter = me.number("cells_per_diameter").value_or(acc.cells_per_diameter);
  m.refinement = static_cast<int>(me.integer_or_default("refinement"));
  m.contacts = me.choice_of_or_default<Contacts>();
  m.contact_change = me.number("contact_change").value_or(m.contacts == Contacts::bridge ? 0.1 : 0.01);
  if (me.has("contact_change") && m.contacts == Contacts::exact) me.fail("contact_change", "applies to contacts = \"shrink\", \"enlarge\" or \"bridge\" only");
  m.facet_size = me.number_or_default("facet_size");
  m.snap_iterations = static_cast<int>(me.integer("snap_iterations").value_or(lattice ? kLatticeSnapIterations : kPackingSnapIterations));
  m.stl = me.choice_of_or_default<StlFormat>();

  // Measured (docs/accuracy-cost.md): a lattice's k converges as h^2 from 16 cells per diameter, so the
  // extrapolation from 16 and 32 lands within 0.7% of Zick & Homsy; two random packings' k falls about
  // linearly in h from 16 to 48, and the linear extrapolation from 16 and 32 removes most of the 32
  // mesh's 6-11% error.
  f.extrapolate = fl.boolean("extrapolate").value_or(extrapolate_by_default(sc));
  if (f.extrapolate && f.tensor) fl.fail("extrapolate", "applies to one flow direction, not with tensor = true");
  // Measured: a lattice's error falls as h^2, two random packings' about as h (docs/accuracy-cost.md).
  f.extrapolation_order = static_cast<int>(fl.integer("extrapolation_order").value_or(extrapolation_order_by_default(sc)));
  if (fl.has("extrapolation_order") && !f.extrapolate) fl.fail("extrapolation_order", "applies only with extrapolate = true");
  f.samples = static_cast<int>(fl.integer_or_default("samples"));
  if (f.samples > 1 && lattice) fl.fail("samples", "does not apply to a lattice: every box of it is the same period; give 1");
  if (f.samples > 1 && m.box_z)
    fl.fail("samples", "places its boxes in the bulk window itself, one above the other; [mesh] box_z places one box: give one or the other");
  return sc;
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  // A folder opens as an empty stream, which parsed as a scene with no keys ("[domain] size is required").
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(fmt::format("'{}' is a folder, not a scene file: give the scene's TOML file{}", file.string(),
                                 std::filesystem::exists(file / "scene.toml", ec) ? fmt::format(" (e.g. '{}')", (file / "scene.toml").string()) : ""));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open scene '{}': {}", file.string(), std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file.string(), overrides);
}

std::string to_toml(const Scene& sc, const std::vector<std::string>& notes) {
  std::string out = "# Resolved scene: every key porepack used, defaults filled in; `porepack pack` on this file\n"
                    "# gives the same packing.\n";
  // Comments may hold no control characters (TOML): a source, an override or a note that has one is escaped, or the
  // echo would not parse (found by the scene fuzzer: an override with a \x06 in it).
  const auto comment = [](const std::string& text) { return common::quoted(text, std::string::npos); };
  out += fmt::format("# From {}", comment(sc.source));
  for (std::size_t i = 0; i < sc.overrides.size(); ++i) out += fmt::format("{}{}", i ? " --set " : " with --set ", comment(sc.overrides[i]));
  out += "\n";
  for (const auto& n : notes) out += fmt::format("# {}\n", comment(n));
  if (!sc.description.empty()) out += fmt::format("description = {}\n", toml_string(sc.description));

  if (!sc.is_lattice()) {
    out += fmt::format("\n[domain]\nsize = [{}, {}]\n", toml_number(sc.domain.size_x), toml_number(sc.domain.size_y));
    if (sc.domain.height) out += fmt::format("height = {}\n", toml_number(*sc.domain.height));
  }

  const auto& s = sc.sizes;
  out += fmt::format("\n[sizes]\ndistribution = {}\n", toml_string(name_of(s.distribution)));
  if (s.median_radius) out += fmt::format("median_radius = {}\n", toml_number(*s.median_radius));
  if (s.distribution == Distribution::lognormal)
    out += fmt::format("sigma = {}\ntruncation = {}\n", toml_number(s.sigma), toml_number(s.truncation));
  if (s.distribution == Distribution::table) {
    out += "table = [\n";
    for (const auto& [d, f] : s.table) out += fmt::format("  [{}, {}],\n", toml_number(d), toml_number(f));
    out += fmt::format("]\ntable_basis = {}\n", toml_string(name_of(s.table_basis)));
  }

  const auto& p = sc.packing;
  out += "\n[packing]\n";
  if (sc.is_lattice()) {
    out += fmt::format("lattice = {}  # period {} x {} x {} m\nsolid_fraction = {}\nlattice_cells = [{}, {}, {}]\nseed = {}\n",
                       toml_string(name_of(*p.lattice)), sc.domain.size_x, sc.domain.size_y, *sc.domain.height, toml_number(p.solid_fraction),
                       p.lattice_cells[0], p.lattice_cells[1], p.lattice_cells[2], p.seed);
  } else {
  if (p.count) out += fmt::format("count = {}\n", *p.count);
  if (p.preset) {
    out += fmt::format("preset = {}  # initial_porosity = {}, stable_sites = {}, porosity_index = {}\n", toml_string(name_of(*p.preset)),
                       toml_number(p.initial_porosity), p.stable_sites, p.porosity_index);
  } else if (p.target_porosity) {
    out += fmt::format("target_porosity = {}  # porosity_index is calibrated on pilot packings\npilot_count = {}\n"
                       "initial_porosity = {}\nstable_sites = {}\n",
                       toml_number(*p.target_porosity), p.pilot_count, toml_number(p.initial_porosity), p.stable_sites);
  } else {
    out += fmt::format("initial_porosity = {}\nstable_sites = {}\nporosity_index = {}\n", toml_number(p.initial_porosity),
                       p.stable_sites, p.porosity_index);
  }
  out += fmt::format("max_moves = {}\nseed = {}\nrearrange = {}\nmax_step = {}\nsmall_radius = {}\nbridging = {}\n"
                     "kicks_before_shrink = {}\nshrink = {}\nsite_spread = {}\nthreads = {}\n",
                     p.max_moves, p.seed, p.rearrange, toml_number(p.max_step), toml_number(p.small_radius), p.bridging,
                     p.kicks_before_shrink, toml_number(p.shrink), toml_number(p.site_spread), p.threads);
  }

  if (const auto& c = sc.correlation) {
    out += fmt::format("\n[correlation]\nmodel = {}\nplacement = {}\nlengths = [{}, {}, {}]\n", toml_string(name_of(c->model)),
                       toml_string(name_of(c->placement)), toml_number(c->length_x), toml_number(c->length_y), toml_number(c->length_z));
    if (c->grid_spacing) out += fmt::format("grid_spacing = {}\n", toml_number(*c->grid_spacing));
    if (c->vertical_scale) out += fmt::format("vertical_scale = {}\n", toml_number(*c->vertical_scale));
    if (c->seed) out += fmt::format("seed = {}\n", *c->seed);
  }

  const auto& a = sc.analysis;
  out += fmt::format("\n[analysis]\nmargin = {}\nrdf = {}\nrdf_max = {}\nrdf_bin = {}\nrdf_error = {}\nprofile_bin = {}\ncontact_tolerance = {}\n",
                     toml_number(a.margin), a.rdf, toml_number(a.rdf_max), toml_number(a.rdf_bin), toml_number(a.rdf_error), toml_number(a.profile_bin),
                     toml_number(a.contact_tolerance));
  if (!a.radius_class_edges.empty()) {
    std::vector<std::string> e;
    for (double v : a.radius_class_edges) e.push_back(toml_number(v));
    out += fmt::format("radius_class_edges = [{}]\n", fmt::join(e, ", "));
  }
  if (sc.has_flow) {
    // Keys that [flow] accuracy sets are echoed only where they differ from it, so that the echo, given
    // another accuracy later (porepack case --set flow.accuracy=fine), takes that preset's values.
    const auto& m = sc.mesh;
    const auto& f = sc.flow;
    const auto acc = accuracy_values(name_of(f.accuracy));
    const bool extrapolate_default = extrapolate_by_default(sc);
    out += "\n[mesh]\n";
    if (m.box_z) out += fmt::format("box_z = [{}, {}]\n", toml_number(m.box_z->first), toml_number(m.box_z->second));
    if (m.box_xy) out += fmt::format("box_xy = [{}, {}]\n", toml_number((*m.box_xy)[0]), toml_number((*m.box_xy)[1]));
    // Echoed only where it differs from the default, which follows the flow: the echo, given a flow along z
    // later (porepack case --set flow.direction=...), takes that flow's default.
    const bool faces_default = m.z_faces == z_faces_by_default(sc);
    out += fmt::format("{}z_faces = {}{}\n", faces_default ? "# " : "", toml_string(name_of(m.z_faces)),
                       faces_default ? "  (the default for this flow)" : "");
    if (m.cells_per_diameter != acc.cells_per_diameter) out += fmt::format("cells_per_diameter = {}\n", toml_number(m.cells_per_diameter));
    out += fmt::format("refinement = {}\ncontacts = {}\n", m.refinement, toml_string(name_of(m.contacts)));
    if (m.contacts != Contacts::exact) out += fmt::format("contact_change = {}\n", toml_number(m.contact_change));
    out += fmt::format("facet_size = {}\nsnap_iterations = {}\nstl = {}\n", toml_number(m.facet_size), m.snap_iterations, toml_string(name_of(m.stl)));
    out += fmt::format("\n[flow]\naccuracy = {}  # cells_per_diameter = {}, tolerance = {}, max_iterations = {}, extrapolate = {}\n",
                       toml_string(name_of(f.accuracy)), toml_number(m.cells_per_diameter), toml_number(f.tolerance), f.max_iterations, f.extrapolate);
    if (f.tensor) out += "tensor = true\n";
    else if (f.direction != Axis::x) out += fmt::format("direction = {}\n", toml_string(name_of(f.direction)));  // x is the default
    out += fmt::format("viscosity = {}\ndensity = {}\n", toml_number(f.viscosity), toml_number(f.density));
    if (f.reynolds) out += fmt::format("reynolds = {}\n", toml_number(*f.reynolds));
    if (f.tolerance != acc.tolerance) out += fmt::format("tolerance = {}\n", toml_number(f.tolerance));
    if (f.max_iterations != acc.max_iterations) out += fmt::format("max_iterations = {}\n", f.max_iterations);
    // extrapolation_order needs extrapolate = true, which then is written even where it is the default: the
    // echo, given another accuracy whose default is false, must still parse.
    const bool order_echoed = f.extrapolate && f.extrapolation_order != extrapolation_order_by_default(sc);
    if (f.extrapolate != extrapolate_default || order_echoed) out += fmt::format("extrapolate = {}\n", f.extrapolate);
    if (order_echoed) out += fmt::format("extrapolation_order = {}\n", f.extrapolation_order);
    if (f.samples != 1) out += fmt::format("samples = {}\n", f.samples);
  }
  return out;
}

std::string to_json(const Scene& sc) {
  const std::string text = to_toml(sc);
  const toml::table table = toml::parse(text, std::string_view("resolved scene"));
  std::ostringstream os;
  os << toml::json_formatter(table);
  return os.str();
}

bool same_scene_text(const std::string& a, const std::string& b, const std::vector<std::string>& leave_out) {
  toml::table ta, tb;
  try {
    ta = toml::parse(a, std::string_view("scene a"));
    tb = toml::parse(b, std::string_view("scene b"));
  } catch (const toml::parse_error&) {
    return false;
  }
  for (const auto& section : leave_out) ta.erase(section), tb.erase(section);
  return ta == tb;
}

}  // namespace porepack::scene
