// data_path: the bundled data in the source tree of a build, the REORIENT_DATA_DIR override, and an
// error that names every place it looked.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "reorient/data_path.hpp"
#include "reorient/error.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

/// Sets (or, with nullopt, unsets) REORIENT_DATA_DIR for one scope and restores it afterwards.
class DataDirOverride {
 public:
  explicit DataDirOverride(const std::optional<std::string>& value) {
    if (const char* old = std::getenv("REORIENT_DATA_DIR")) old_ = old;
    if (value)
      ::setenv("REORIENT_DATA_DIR", value->c_str(), 1);
    else
      ::unsetenv("REORIENT_DATA_DIR");
  }
  ~DataDirOverride() {
    if (old_)
      ::setenv("REORIENT_DATA_DIR", old_->c_str(), 1);
    else
      ::unsetenv("REORIENT_DATA_DIR");
  }
  DataDirOverride(const DataDirOverride&) = delete;
  DataDirOverride& operator=(const DataDirOverride&) = delete;

 private:
  std::optional<std::string> old_;
};

}  // namespace

TEST_CASE("data_path finds the bundled maps in the source tree of a build", "[data]") {
  const DataDirOverride none(std::nullopt);
  const fs::path p = reorient::data_path("maps/hexagon_arena.geojson");
  CHECK(fs::equivalent(p, fs::path(REORIENT_SOURCE_DIR) / "examples/maps/hexagon_arena.geojson"));
  CHECK(fs::is_directory(reorient::data_path("maps")));
  CHECK(fs::is_regular_file(reorient::data_path("spl_nao/config/ours.yaml")));
}

TEST_CASE("REORIENT_DATA_DIR overrides the source tree and the installed directory", "[data]") {
  const fs::path dir = fs::temp_directory_path() / "reorient_data_path_test";
  fs::create_directories(dir / "maps");
  { std::ofstream(dir / "maps/hexagon_arena.geojson") << "{}\n"; }
  {
    const DataDirOverride env(dir.string());
    CHECK(reorient::data_path("maps/hexagon_arena.geojson") == dir / "maps/hexagon_arena.geojson");
    // Only the override is searched: what it lacks is not taken from the source tree.
    CHECK_THROWS_WITH(reorient::data_path("maps/spl_2012.geojson"),
                      Contains((dir / "maps/spl_2012.geojson").string()) && Contains("REORIENT_DATA_DIR"));
  }
  {
    const DataDirOverride empty(std::string{});  // set but empty: as if unset
    CHECK(fs::equivalent(reorient::data_path("maps/hexagon_arena.geojson"),
                         fs::path(REORIENT_SOURCE_DIR) / "examples/maps/hexagon_arena.geojson"));
  }
  fs::remove_all(dir);
}

TEST_CASE("data_path names the source-tree and the installed path when neither has the file", "[data]") {
  const DataDirOverride none(std::nullopt);
  CHECK_THROWS_AS(reorient::data_path("maps/no_such_map.geojson"), reorient::InputError);
  CHECK_THROWS_WITH(reorient::data_path("maps/no_such_map.geojson"),
                    Contains(std::string(REORIENT_SOURCE_DIR) + "/examples/maps/no_such_map.geojson") &&
                        Contains("share/reorient/maps/no_such_map.geojson"));
  CHECK_THROWS_AS(reorient::data_path(""), reorient::InvalidArgument);
  CHECK_THROWS_AS(reorient::data_path("/etc/passwd"), reorient::InvalidArgument);
}
