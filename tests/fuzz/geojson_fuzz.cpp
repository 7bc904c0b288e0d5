// libFuzzer target: read_geojson on arbitrary bytes (scripts/fuzz, docs/map-formats.md).

#include <cstddef>
#include <cstdint>
#include <string>

#include "reader_promises.hpp"
#include "reorient/map/readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.geojson";
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto [map, error] = reorient::fuzz::read_checked(source, [&] { return reorient::read_geojson(text, source); });
  if (!map) return 0;
  if (map->resolution != 0 || map->unknown || map->speckle_blobs != 0)
    reorient::fuzz::broken("a vector map has no grid properties", source);
  for (const reorient::MapElement& e : map->elements) {
    // An empty label would stand for "absent"; properties.label must be non-empty (docs/map-formats.md).
    if (e.label.empty()) reorient::fuzz::broken("every GeoJSON element has a non-empty label", e.source);
    if (!reorient::fuzz::starts_with(e.source, source + ": feature "))
      reorient::fuzz::broken("a GeoJSON element's source names its feature", e.source);
  }
  return 0;
}
