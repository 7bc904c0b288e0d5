#pragma once
/// @file
/// data_path(): where the bundled data (maps, configurations) is, in a build and after installation.

#include <filesystem>
#include <string_view>

namespace reorient {

/// The path of the bundled data file or directory `relative` (e.g. "maps/hexagon_arena.geojson",
/// "spl_nao/config/ours.yaml"), so that no library or program names an absolute source path.
///
/// Looked up, the first that exists wins:
///  1. with the environment variable REORIENT_DATA_DIR set (and not empty): REORIENT_DATA_DIR/<relative>,
///     and nothing else — the variable overrides both places below;
///  2. the source tree's examples/<relative> (a build, or an installation whose source tree still exists);
///  3. the installed share directory, <prefix>/share/reorient/<relative> (after `cmake --install`).
///
/// Throws InvalidArgument when `relative` is empty or absolute, and InputError naming every path tried
/// when none exists.
std::filesystem::path data_path(std::string_view relative);

}  // namespace reorient
