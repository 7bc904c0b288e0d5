#pragma once
// What every map reader promises (reorient/map/readers.hpp), checked by the fuzz targets: an input gives
// either reorient::InputError whose message starts with the source, or a non-empty map that passes
// validate() and names its source on every element. A broken promise aborts, so that libFuzzer keeps the
// input; so does any other exception, which would escape a caller's `catch (const InputError&)`.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <typeinfo>

#include "reorient/error.hpp"
#include "reorient/map/map.hpp"

namespace reorient::fuzz {

[[noreturn]] inline void broken(const char* promise, const std::string& detail) {
  std::fprintf(stderr, "\n*** broken promise: %s\n*** %s\n", promise, detail.c_str());
  std::fflush(stderr);
  std::abort();
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// A reader's outcome: the map, or the message of the InputError it threw.
struct Outcome {
  std::optional<Map> map;
  std::string error;
};

/// Runs `read()` and checks the promises above; aborts on a broken one.
template <class Read>
Outcome read_checked(const std::string& source, Read read) {
  Outcome out;
  std::optional<Map>& map = out.map;
  try {
    map = read();
  } catch (const InputError& e) {
    out.error = e.what();
    if (!starts_with(out.error, source)) broken("an InputError names the source first", out.error);
    return out;
  } catch (const std::exception& e) {
    broken("nothing but reorient::InputError escapes a reader", std::string(typeid(e).name()) + ": " + e.what());
  } catch (...) {
    broken("nothing but reorient::InputError escapes a reader", "an exception not derived from std::exception");
  }
  if (map->empty()) broken("a reader never returns an empty map", source);
  try {
    validate(*map);
  } catch (const InputError& e) {
    broken("every map a reader returns passes validate()", e.what());
  }
  if (map->source != source) broken("Map::source is the source", map->source);
  for (const MapElement& e : map->elements)
    if (!starts_with(e.source, source)) broken("every element's source starts with the map's source", e.source);
  return out;
}

}  // namespace reorient::fuzz
