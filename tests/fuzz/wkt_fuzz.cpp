// libFuzzer target: read_wkt on arbitrary bytes (scripts/fuzz, docs/map-formats.md).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "reader_promises.hpp"
#include "reorient/map/readers.hpp"

namespace {

const std::string kSource = "fuzz.wkt";

// "<source>:<line>" and "<source>:<line>:<column>: ": the line must exist in the text.
void check_line(const std::string& where, std::size_t lines) {
  const std::size_t start = kSource.size() + 1;
  if (where.size() <= start || where[kSource.size()] != ':') return;
  std::size_t end = start;
  while (end < where.size() && where[end] >= '0' && where[end] <= '9') ++end;
  if (end == start) return;
  const std::string digits = where.substr(start, end - start);
  if (digits.size() > 19 || std::stoull(digits) < 1 || std::stoull(digits) > lines)
    reorient::fuzz::broken("a WKT line number lies within the text", where);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using reorient::MapElement;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t lines = 1 + static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  const auto [map, error] = reorient::fuzz::read_checked(kSource, [&] { return reorient::read_wkt(text, kSource); });
  if (!map) {
    check_line(error, lines);
    return 0;
  }
  if (map->resolution != 0 || map->unknown || map->speckle_blobs != 0)
    reorient::fuzz::broken("a vector map has no grid properties", kSource);
  for (const MapElement& e : map->elements) {
    const char* expected = e.kind == MapElement::Kind::Point      ? "point"
                           : e.kind == MapElement::Kind::Polyline ? "linestring"
                                                                  : "polygon";
    if (e.label != expected) reorient::fuzz::broken("a WKT label is its element's kind", e.label);
    check_line(e.source, lines);
  }
  return 0;
}
