// `reorient calibrate camera|cylinder|confidences ...`: the three calibrations of docs/calibration.md,
// each a subcommand in its own file.
#include <memory>
#include <utility>
#include <vector>

#include "cli/commands.hpp"

namespace reorient::cli {

std::function<int()> add_calibrate_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Calibrate from streams recorded by `reorient simulate` or a robot (docs/calibration.md): the "
                   "camera on the head, the histogram cylinder, the confidences");
  cmd->require_subcommand(1);
  auto subcommands = std::make_shared<std::vector<std::pair<std::string, std::function<int()>>>>();
  subcommands->emplace_back("camera", add_calibrate_camera_command(*cmd));
  subcommands->emplace_back("cylinder", add_calibrate_cylinder_command(*cmd));
  subcommands->emplace_back("confidences", add_calibrate_confidences_command(*cmd));
  return [cmd, subcommands]() {
    for (const auto& [name, run] : *subcommands)
      if (cmd->got_subcommand(name)) return run();
    return static_cast<int>(kFailure);
  };
}

}  // namespace reorient::cli
