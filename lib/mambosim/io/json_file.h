#pragma once
/// Reading the JSON files mambosim writes (sweep.json, tune.json, metrics.json) back: every such
/// read goes through here, so that a damaged or edited file is a ConfigError (exit 2) naming the
/// file and the key, never a raw nlohmann::json exception. Header-only, for the modules that link
/// nlohmann_json (privately).

#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include <mambosim/io/config_error.h>
#include <mambosim/io/text_file.h>

namespace mambosim::json {

/// The JSON document in the file `path` (read with ReadInputFile). Throws ConfigError(path): the
/// file cannot be read, is not valid JSON, or, with `object`, is not a JSON object.
template <class Json = nlohmann::json>
Json ReadFile(const std::string& path, bool object = false) {
  Json j;
  try {
    j = Json::parse(ReadInputFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (object && !j.is_object()) throw ConfigError(path, 0, "", std::string("expected a JSON object, got ") + j.type_name());
  return j;
}

/// What a value of type T is called in messages.
template <class T>
std::string KindOf() {
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
  else if constexpr (std::is_same_v<T, bool>) return "true or false";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a value of another type";
}

[[noreturn]] inline void Mismatch(const std::string& path, const std::string& key, const std::string& kind, const char* type) {
  throw ConfigError(path, 0, key, "expected " + kind + ", got " + type);
}

/// `j[key]` as T, or `fallback` when `j` has no `key`. Throws ConfigError(path, key, "expected
/// KIND, got TYPE") when the value is of another type (null included).
template <class T, class Json>
T Value(const std::string& path, const Json& j, const std::string& key, T fallback) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    if (!it->is_number()) Mismatch(path, key, KindOf<T>(), it->type_name());
  }
  try {
    return it->template get<T>();
  } catch (const nlohmann::json::exception&) {
    Mismatch(path, key, KindOf<T>(), it->type_name());
  }
}

}  // namespace mambosim::json
