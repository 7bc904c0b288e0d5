#pragma once
// Subcommands of the reorient command-line tool; each registers itself on the CLI11 app and returns the
// exit code through `run` after parsing.

#include <functional>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "reorient/trials/peer_localization.hpp"


namespace reorient::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2 };

/// Runs a parsed command and turns what it throws into the exit code, the message on stderr after
/// `program`: bad input (InputError, InvalidArgument) 2, anything else 1 as an internal error.
int exit_code_of(const std::string& program, const std::function<int()>& run);

/// Adds `reorient analyze` to `app`; the returned function runs it once the command line is parsed.
std::function<int()> add_analyze_command(CLI::App& app);

/// Adds `reorient trials` (batches of closed-loop reorientation trials) to `app`. With `peer` (a peer
/// program, examples/peers) every trial's localization is that peer, without features.
std::function<int()> add_trials_command(CLI::App& app, const std::optional<trials::Peer>& peer = std::nullopt);

/// Adds `reorient plot` (columns of CSV files as a PNG chart) to `app`.
std::function<int()> add_plot_command(CLI::App& app);

/// Adds `reorient table` (batch JSON files as the Markdown table of docs/experiments.md) to `app`.
std::function<int()> add_table_command(CLI::App& app);

/// Adds `reorient merge` (the parts of a sharded `reorient trials` batch combined) to `app`.
std::function<int()> add_merge_command(CLI::App& app);

/// Adds `reorient simulate` (one trial written as PNG plots and history.csv) to `app`.
std::function<int()> add_simulate_command(CLI::App& app);

/// Adds `reorient replay` (the room-awareness rerun offline on a stream recorded by simulate) to `app`.
std::function<int()> add_replay_command(CLI::App& app);

/// Adds `reorient calibrate` with its subcommands (docs/calibration.md): `camera`, `cylinder`,
/// `confidences`, each registered by its own function below on the `calibrate` app.
std::function<int()> add_calibrate_command(CLI::App& app);

/// `reorient calibrate camera STREAM`: the camera's mount on the head from the stream's line pixels.
std::function<int()> add_calibrate_camera_command(CLI::App& calibrate);

/// `reorient calibrate cylinder STREAM`: the histogram cylinder's radius, band and wall offset from the
/// stream's training views.
std::function<int()> add_calibrate_cylinder_command(CLI::App& calibrate);

/// `reorient calibrate confidences --train STREAM... --test STREAM...`: the fused evidence's confidences as
/// probabilities of being at each twin.
std::function<int()> add_calibrate_confidences_command(CLI::App& calibrate);

}  // namespace reorient::cli
