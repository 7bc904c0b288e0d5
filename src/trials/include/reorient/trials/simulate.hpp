#pragma once
/// @file
/// simulate(): one closed-loop trial written into a directory — PNG plots, the per-frame history as CSV
/// and the recorded stream of the room-awareness' inputs that `reorient replay` reruns offline
/// (`reorient simulate`, docs/trials.md).

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "reorient/geometry/camera_mount.hpp"
#include "reorient/trials/scenario.hpp"
#include "reorient/trials/trial.hpp"

namespace reorient::trials {

struct SimulateOptions {
  Scenario scenario;
  std::string out;  ///< output directory, created if missing
  std::uint64_t seed{1};
  /// The generated hall of this seed (absent: the trial's own, drawn from its seed; Halls). With
  /// scenario.room_image the geometry of the photographed hall.
  std::optional<std::uint32_t> room_seed;
  /// Trial-phase times [s] (negative: training) of the frames whose field, cylinder and camera plots are
  /// drawn. Empty: 0, and 1 s before and 2 s after the first command (found by a first, silent run of
  /// the same trial — a trial depends on its seeds only, so the recorded run repeats it exactly).
  std::optional<std::vector<double>> frames_at;
};

struct SimulateResult {
  std::string scenario;  ///< Scenario::name
  TrialResult trial;
  /// Every file written, in order: confidence.png, per drawn frame field_/cylinder_/camera_t±T.Ts.png,
  /// history.csv, stream.bin, truth.json.
  std::vector<std::string> written;
};

/// Runs the trial of `options` and writes into options.out: confidence.png, field/cylinder/camera PNGs of
/// the frames at options.frames_at, history.csv, stream.bin and truth.json (the world's camera offsets:
/// camera_yaw_deg, camera_pitch_deg, camera_roll_deg, neck_height_m). Progress lines go to `progress` (null:
/// none). InvalidArgument for a bad scenario, an empty output directory or a time outside the run;
/// InputError when a file cannot be written.
SimulateResult simulate(const SimulateOptions& options, std::ostream* progress);

/// The one-line outcome (first command and its time, correct, final pose error), then every written file.
void write_summary(std::ostream& out, const SimulateResult& result);

/// A camera's offsets from the nominal mount as the JSON object of DIR/truth.json — {"camera_yaw_deg",
/// "camera_pitch_deg", "camera_roll_deg", "neck_height_m"}, every value with 17 digits — the keys
/// `reorient calibrate camera --json` reports its estimates under.
std::string camera_offsets_json(const CameraMountOffsets<double>& offsets);

}  // namespace reorient::trials
