// libFuzzer target: read_ros_grid_from_memory on a YAML text and an image (scripts/fuzz,
// docs/map-formats.md). An input is the YAML, then a line "..." (YAML's end of document), then the image's
// bytes; without that line it is all YAML and the image is empty. The corpus holds PGM and PNG images in
// trinary, scale and raw modes. PNG chunk checksums are recomputed before reading: libpng refuses a chunk
// whose CRC does not match, so almost every mutation of a PNG would otherwise stop there.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "reader_promises.hpp"
#include "reorient/map/map.hpp"
#include "reorient/map/readers.hpp"

namespace {

const std::string kSource = "fuzz.yaml";

std::uint32_t crc32(const char* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<unsigned char>(data[i]);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// Each complete chunk (length, type, data, CRC) after the signature gets the CRC of its type and data.
void fix_png_checksums(std::string& png) {
  if (png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    std::size_t length = 0;
    for (std::size_t i = 0; i < 4; ++i) length = (length << 8) | static_cast<unsigned char>(png[at + i]);
    if (length > png.size() - at - 12) return;
    const std::uint32_t crc = crc32(png.data() + at + 4, length + 4);
    for (std::size_t i = 0; i < 4; ++i) png[at + 8 + length + i] = static_cast<char>(crc >> (24 - 8 * i));
    at += 12 + length;
  }
}

void check_grid(const reorient::Map& map, const reorient::GridReadParams& params) {
  using reorient::fuzz::broken;
  if (!(map.resolution > 0) || !std::isfinite(map.resolution)) broken("a grid's resolution is finite and > 0", kSource);
  if (map.speckle_cells < map.speckle_blobs) broken("a speckle blob has at least one cell", kSource);
  if (params.min_blob_cells == 1 && map.speckle_blobs != 0) broken("min_blob_cells = 1 keeps every cell", kSource);
  if (map.unknown) {
    const auto& u = *map.unknown;
    if (u.width <= 0 || u.height <= 0 ||
        u.cells.size() != static_cast<std::size_t>(u.width) * static_cast<std::size_t>(u.height))
      broken("the unknown cells cover the image", kSource);
    if (u.resolution != map.resolution) broken("the unknown cells have the grid's resolution", kSource);
  }
  for (const reorient::MapElement& e : map.elements) {
    if (e.label != "wall") broken("every element of a grid is a wall", e.label);
    if (!reorient::fuzz::starts_with(e.source, kSource + ": contour "))
      broken("a grid element names its contour", e.source);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n...\n";
  const std::size_t at = input.find(separator);
  const std::string yaml = at == std::string::npos ? input : input.substr(0, at + 1);
  std::string image = at == std::string::npos ? std::string() : input.substr(at + separator.size());
  fix_png_checksums(image);
  // The default keeps blobs of 3 cells and more; 1 reaches the points and polylines of single cells and pairs.
  for (const int min_blob_cells : {3, 1}) {
    const reorient::GridReadParams params{min_blob_cells};
    const auto [map, error] = reorient::fuzz::read_checked(
        kSource, [&] { return reorient::read_ros_grid_from_memory(yaml, image, kSource, params); });
    if (map) check_grid(*map, params);
    if (image.empty()) break;  // nothing past the YAML depends on min_blob_cells
  }
  return 0;
}
