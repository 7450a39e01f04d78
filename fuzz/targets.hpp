#pragma once
// The fuzz targets: each takes one input of arbitrary bytes and either accepts it, or refuses it as a user
// error (common::Error), or finds a bug: a crash, a sanitizer report, a hang (libFuzzer's -timeout), or a
// Finding, thrown where a property that must hold for every input fails. libFuzzer calls them through
// libfuzzer_main.cpp; tests/fuzz/corpus_test.cpp replays the corpus through them in every build.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace porepack::fuzz {

/// A property that holds for every input failed: a bug, whatever the input was.
class Finding : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// The scene parser: the bytes are a scene's TOML; lines after a line "#--set" are --set overrides, one a line.
/// Property: a scene that parses echoes (to_toml) as a scene that parses to the same echo.
int scene_input(const std::uint8_t* data, std::size_t size);

/// The packing.csv reader. Property: every sphere it returns is finite with a radius > 0.
int packing_csv_input(const std::uint8_t* data, std::size_t size);

/// A packing step on a tiny scene whose keys the bytes choose, in range or not (at most 24 spheres).
/// Properties: no NaN; a rearranged packing is overlap-free (gaps above -1e-9 of the radii sum), every
/// sphere's rule holds, and no sphere leaves the periodic cell or falls below the floor.
int pack_input(const std::uint8_t* data, std::size_t size);

/// How a scene's packing ended: refused (`refusal` holds the message), or packed into `spheres` spheres.
struct PackOutcome {
  std::string refusal;
  std::size_t spheres = 0;
};

/// Parses `toml`, packs it (or builds its lattice) and measures it through the libraries, checking pack_input's
/// properties (a failed one throws Finding). The fuzzer and the hard-case suite (tests/hard) both go through it.
PackOutcome pack_scene(const std::string& toml);

}  // namespace porepack::fuzz
