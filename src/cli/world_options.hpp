#pragma once
// The options `trials` and `simulate` share: which robot configuration, which hall and which conditions a
// scenario runs with (docs/trials.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "reorient/trials/scenario.hpp"

namespace reorient::cli {

struct WorldOptions {
  std::string config;
  std::vector<std::string> set;
  std::optional<std::uint32_t> room_seed;
  std::string room_image;
  std::string conditions;
  std::vector<std::string> without;
  std::string head;
  std::vector<std::string> features;
  bool calibrate{false};
  bool calibrate_cylinder{false};
  bool known_mount{false};

  /// Registers --config, --set, --room-seed, --room-image, --conditions, --without, --head, --features, --calibrate, --calibrate-cylinder and --known-mount on `cmd`.
  void add_to(CLI::App& cmd);
  /// The options given, applied to `scenario` (config, room image, conditions, head, features); the room seed is the
  /// caller's. InputError / InvalidArgument for a bad file or value.
  void apply(trials::Scenario& scenario) const;
};

}  // namespace reorient::cli
