#include "reorient/data_path.hpp"

#include <cstdlib>
#include <string>
#include <system_error>

#include "reorient/error.hpp"

namespace reorient {

std::filesystem::path data_path(std::string_view relative) {
  namespace fs = std::filesystem;
  const fs::path rel{std::string(relative)};
  REORIENT_CHECK(!rel.empty() && rel.is_relative(), "data_path: expected a path relative to the data directory, got '",
                 std::string(relative), "'");
  std::error_code ec;
  if (const char* dir = std::getenv("REORIENT_DATA_DIR"); dir && *dir) {
    const fs::path p = fs::path(dir) / rel;
    if (fs::exists(p, ec)) return p;
    throw InputError("data_path: bundled data '" + rel.string() + "' not found: tried '" + p.string() +
                     "' (REORIENT_DATA_DIR)");
  }
  const fs::path source = fs::path(REORIENT_DATA_SOURCE_DIR) / rel;
  if (fs::exists(source, ec)) return source;
  const fs::path installed = fs::path(REORIENT_DATA_INSTALL_DIR) / rel;
  if (fs::exists(installed, ec)) return installed;
  throw InputError("data_path: bundled data '" + rel.string() + "' not found: tried '" + source.string() +
                   "' (source tree) and '" + installed.string() +
                   "' (installed); set REORIENT_DATA_DIR to the directory that holds it");
}

}  // namespace reorient
