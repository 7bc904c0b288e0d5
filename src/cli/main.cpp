// reorient: the library's command-line front end (docs/map-analysis.md, docs/trials.md, docs/calibration.md).

#include <CLI/CLI.hpp>
#include <glog/logging.h>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  using namespace reorient::cli;
  // Ceres logs through glog: its warnings (a rank-deficient covariance, which the calibrations report
  // themselves) would otherwise go to stderr with a banner; its errors still do.
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = google::GLOG_ERROR;
  CLI::App app{"reorient: symmetry of maps and reorientation of beliefs for robots in symmetric environments"};
  app.require_subcommand(1);
  const auto analyze = add_analyze_command(app);
  const auto trials = add_trials_command(app);
  const auto merge = add_merge_command(app);
  const auto table = add_table_command(app);
  const auto plot = add_plot_command(app);
  const auto simulate = add_simulate_command(app);
  const auto replay = add_replay_command(app);
  const auto calibrate = add_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  return exit_code_of("reorient", [&]() -> int {
    if (app.got_subcommand("analyze")) return analyze();
    if (app.got_subcommand("trials")) return trials();
    if (app.got_subcommand("merge")) return merge();
    if (app.got_subcommand("table")) return table();
    if (app.got_subcommand("plot")) return plot();
    if (app.got_subcommand("simulate")) return simulate();
    if (app.got_subcommand("replay")) return replay();
    if (app.got_subcommand("calibrate")) return calibrate();
    return kFailure;
  });
}
