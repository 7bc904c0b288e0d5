#pragma once
/// @file
/// A localization other than the reference MCL, run by the trials in its place (docs/experiments.md,
/// "Beside MRPT"): it gets the odometry and percepts the reference MCL would get, from the same seeds, and
/// the same events (a belief moved onto a twin, an orientation reset, a re-entry after a penalty). It has
/// no symmetry-breaking feature and never commands, so its trials show what a team gets from that
/// localization alone. The SPL field only: its percepts are the field's (SplPercepts).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/geometry/pose2.hpp"
#include "reorient/world/spl_field.hpp"

namespace reorient::trials {

class PeerLocalization {
 public:
  virtual ~PeerLocalization() = default;
  /// Particles drawn about each of `poses` (equal shares), N(0, σ_xy²) per axis and N(0, σ_θ²).
  virtual void initialize_around(const std::vector<Pose2d>& poses, double sigma_xy, double sigma_theta) = 0;
  /// Every particle's pose replaced by f(pose): a wrong-side start moves the belief onto a twin.
  virtual void map_particles(const std::function<Pose2d(const Pose2d&)>& f) = 0;
  /// Every particle's heading drawn uniformly, positions kept (after a fall).
  virtual void reset_orientation() = 0;
  /// One filter step: the odometry since the last step (robot frame) and this frame's percepts.
  virtual void step(const Pose2d& odometry, const SplPercepts<double>& percepts) = 0;
  /// The filter's pose estimate.
  virtual Pose2d estimate() const = 0;
};

/// Makes the peer of one trial: the field it localizes on and the seed of its random stream (derived from
/// the trial seed, so a trial depends on its seeds only).
using PeerFactory = std::function<std::unique_ptr<PeerLocalization>(const SplFieldModel<double>&, std::uint32_t)>;

/// A peer as a scenario names it: what the JSON's "localization" says, and how to make one.
struct Peer {
  std::string name;
  PeerFactory make;
};

}  // namespace reorient::trials
