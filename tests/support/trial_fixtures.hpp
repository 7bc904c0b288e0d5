#pragma once
// Fixtures shared by the trials tests: a built-in scenario shortened to a test's budget, and a trial run
// with an observer that keeps the frame records.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "reorient/trials/scenario.hpp"
#include "reorient/trials/trial.hpp"

namespace reorient::testing {

/// A built-in scenario with a 20 s training phase, `timeout_s` and `observe_after_command_s`, so that a
/// test executable stays within a few seconds; the batch figures in docs/trials.md use the real values.
/// In the ideal world: these tests are about what a trial does (its events, its bookkeeping), which
/// must not hang on how a realistic world happens to treat one seed; the realistic world has tests of
/// its own.
inline trials::Scenario shortened_scenario(const std::string& name, double timeout_s, double observe_after_command_s) {
  trials::Scenario s = trials::builtin_scenario(name);
  s.conditions = trials::Conditions::ideal;
  s.training_s = 20.0;
  s.timeout_s = timeout_s;
  s.observe_after_command_s = observe_after_command_s;
  return s;
}

/// A trial's result and the frame records its observer received, in frame order.
struct ObservedTrial {
  trials::TrialResult result;
  std::vector<trials::FrameRecord> frames;
};

/// How much of each frame record observe_trial keeps.
enum class RecordDetail {
  whole,  ///< every field, particles and images included
  light,  ///< frame, phase, time, truth, estimate, fallen, penalised, decision, confidences, perceived: no particles, no image
};

/// Runs one trial of `s` in `world` with an observer that keeps each frame record (images on the frames
/// at `image_times`). An observer only reads, so `result` is that of the same trial without one.
inline ObservedTrial observe_trial(const trials::Scenario& s, const trials::TrialWorld& world, std::uint64_t seed,
                                   RecordDetail detail = RecordDetail::whole, std::vector<double> image_times = {}) {
  ObservedTrial o;
  trials::TrialObserver obs;
  obs.image_times = std::move(image_times);
  obs.on_frame = [&](const trials::FrameRecord& r) {
    if (detail == RecordDetail::whole) {
      o.frames.push_back(r);
      return;
    }
    trials::FrameRecord light;
    light.frame = r.frame;
    light.phase = r.phase;
    light.time = r.time;
    light.truth = r.truth;
    light.estimate = r.estimate;
    light.fallen = r.fallen;
    light.penalised = r.penalised;
    light.decision = r.decision;
    light.confidence = r.confidence;
    light.evidence_available = r.evidence_available;
    light.perceived = r.perceived;
    o.frames.push_back(light);
  };
  o.result = trials::run_trial(s, world, seed, obs);
  return o;
}

}  // namespace reorient::testing
