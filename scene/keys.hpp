#pragma once
// Every key a scene may have, in one table: its type, default, allowed values, unit and meaning. The parser takes
// its ranges, choices and plain defaults from here, the resolved echo writes no other key, and the key tables of
// docs/scene-reference.md are this table printed (`porepack keys`; a test holds the page to it).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace porepack::scene {

/// The largest [mesh] cells_per_diameter a scene may ask for.
inline constexpr double kMaxCellsPerDiameter = 512;
/// The most boxes [flow] samples may ask for.
inline constexpr int kMaxSamples = 100;

/// Where a number must lie: lo < v or lo <= v, and v < hi or v <= hi.
struct Range {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
};

/// The value the parser fills in for a key left out, where it depends on no other key.
using PlainDefault = std::variant<std::monostate, double, std::int64_t, bool, std::string>;

/// One key of a scene.
struct KeySpec {
  std::string section;        ///< "domain", "sizes", ...; "" for the top level
  std::string key;
  std::string type;           ///< as the reference shows it: "number", "integer", "`[X, Y]`", ...
  std::string default_text;   ///< the default as the reference shows it (it may depend on other keys)
  std::string allowed;        ///< what is allowed, as the reference and the parser's messages say it
  std::string unit;           ///< "m", "Pa s", "D" (mean diameters), "r_o", ...; "" for none
  std::optional<Range> range;          ///< a number's or integer's range, checked by the parser
  std::vector<std::string> choices;    ///< a string's values
  PlainDefault plain_default;          ///< what a scene without the key gets, where no other key changes it
  std::string meaning;
};

/// The table, in the order of docs/scene-reference.md.
const std::vector<KeySpec>& key_specs();
/// The row of `section`.`key`; an InternalError if there is none (a key the code reads must be in the table).
const KeySpec& key_spec(const std::string& section, const std::string& key);

/// The key table of `section` in Markdown, as docs/scene-reference.md has it ("" for the top level).
std::string reference_table(const std::string& section);
/// `porepack keys [SECTION]`: the table of `section`, or every section's under its heading where it is empty; an
/// unknown section is a UsageError that lists them.
std::string keys_reference(const std::string& section);

}  // namespace porepack::scene
