#pragma once
// The JSON fields case.json and results.json share the handling of: a number that may be absent (null).
#include <optional>

#include <nlohmann/json.hpp>

namespace porepack::foam_cases::json_fields {

inline nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

/// The number at `key`, or none where the key is absent or null.
inline std::optional<double> number_or_none(const nlohmann::json& j, const char* key) {
  return j.contains(key) && !j.at(key).is_null() ? std::optional<double>(j.at(key).get<double>()) : std::nullopt;
}

}  // namespace porepack::foam_cases::json_fields
