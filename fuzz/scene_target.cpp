#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/error.hpp"
#include "fuzz/targets.hpp"
#include "scene/scene.hpp"

namespace porepack::fuzz {

int scene_input(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string text = input;
  std::vector<std::string> overrides;
  if (const auto at = input.find("#--set\n"); at != std::string::npos) {
    text = input.substr(0, at);
    std::size_t from = at + 7;
    while (from < input.size()) {
      const auto eol = input.find('\n', from);
      overrides.push_back(input.substr(from, eol == std::string::npos ? std::string::npos : eol - from));
      if (eol == std::string::npos) break;
      from = eol + 1;
    }
  }
  scene::Scene sc;
  try {
    sc = scene::parse_scene(text, "fuzz.toml", overrides);
  } catch (const common::Error&) {
    return 0;  // refused with a message: what a bad scene should get
  }
  const std::string echo = scene::to_toml(sc);
  scene::Scene again;
  try {
    again = scene::parse_scene(echo, "echo.toml");
  } catch (const common::Error& e) {
    throw Finding(fmt::format("the echo of an accepted scene is refused: {}\n--- echo:\n{}", e.what(), echo));
  }
  // The echo's header names its source; the scene it holds must be the same.
  if (scene::to_json(again) != scene::to_json(sc))
    throw Finding(fmt::format("the echo does not reproduce the scene:\n--- scene:\n{}\n--- its echo parsed:\n{}", scene::to_json(sc),
                              scene::to_json(again)));
  return 0;
}

}  // namespace porepack::fuzz
