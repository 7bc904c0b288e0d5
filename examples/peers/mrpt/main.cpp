// reorient_peer_mrpt: `reorient trials` with MRPT's localization in place of the reference MCL and no
// symmetry-breaking feature (docs/experiments.md, "Beside MRPT"). Same options, scenarios, seeds and JSON
// as `reorient trials`, whose batches it sits beside; "localization": "mrpt" in the JSON.
#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "mrpt_localization.hpp"

int main(int argc, char** argv) {
  using namespace reorient::cli;
  CLI::App app{"reorient_peer_mrpt: closed-loop trials with MRPT's CMonteCarloLocalization2D as the localization"};
  app.require_subcommand(1);
  const auto trials = add_trials_command(app, reorient::peers::mrpt_peer());
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  return exit_code_of("reorient_peer_mrpt", trials);
}
