#pragma once
/// @file
/// The parameter schema: every parameter of a robot's reorient stack described once, as the key it has
/// in files and the struct member it fills. The YAML reader and writer (robot_config.hpp), the recorded
/// streams (which store a section as its YAML text) and the parameter reference of docs/configuration.md
/// (checked against parameter_keys() by a test) all walk this description, so a parameter added here
/// is read, written, compared, recorded and documented — and nowhere else needs to change.
///
/// Each `*_fields(v, p...)` names the members of one struct and hands each to a visitor `v` together
/// with the same member of every other struct in the pack `p...` (one struct to read or write, two to
/// compare). A visitor provides:
///
///   v.field(key, m...)          a bool, integer, double or Eigen 2-vector
///   v.unbounded(key, m...)      a double whose domain includes ±∞
///   v.choice(key, m...)         an enum, spelt as in its EnumNames (enum_names.hpp)
///   v.section(key, fn)          a nested mapping; fn(visitor of the nested mapping)
///   v.component(key, fn, o...)  an optional component (std::optional<Params>, or a component_slot of
///                               a RoomAwarenessComponents): present = on, absent = off;
///                               fn(visitor of the nested mapping, *o...) describes its parameters
///
/// Keys are the C++ member names, so that `room_awareness.filter.motion.alpha` is
/// `RobotConfig::room_awareness.filter.motion.alpha`.

#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/belief/mcl/monte_carlo_localization.hpp"
#include "reorient/belief/mcl/spl_sensor_model.hpp"
#include "reorient/features/room_awareness/histogram_extraction.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/established_tiles_only.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "reorient/features/room_awareness/twin_likelihood.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"
#include "reorient/features/team_ball.hpp"

namespace reorient::schema {

/// One component of a RoomAwarenessComponents as the std::optional a visitor's component() expects.
template <class P, class Set>
struct ComponentSlot {
  using value_type = P;
  Set& set;

  explicit operator bool() const { return set.template get<P>() != nullptr; }
  bool has_value() const { return static_cast<bool>(*this); }
  auto& operator*() const { return *set.template get<P>(); }
  P& emplace() const { return set.set(P{}); }
  void reset() const { set.template erase<P>(); }
};

/// component_slot<TrainingGuardParams>(p.components): the slot of that component in `p`.
template <template <class> class P, class S>
ComponentSlot<P<S>, RoomAwarenessComponents<S>> component_slot(RoomAwarenessComponents<S>& set) {
  return {set};
}
template <template <class> class P, class S>
ComponentSlot<P<S>, const RoomAwarenessComponents<S>> component_slot(const RoomAwarenessComponents<S>& set) {
  return {set};
}

template <class V, class... P>
void cylinder_fields(V& v, P&... p) {
  v.field("radius", p.radius...);
  v.field("rows", p.rows...);
  v.field("columns", p.columns...);
  v.field("z_min", p.z_min...);
  v.field("z_max", p.z_max...);
  v.field("first_column_angle", p.first_column_angle...);
  v.field("center", p.center...);
  v.field("wall_offset", p.wall_offset...);
}

template <class V, class... P>
void distance_fields(V& v, P&... p) {
  v.choice("kind", p.kind...);
  v.choice("patch_norm", p.patch_norm...);
  v.choice("unseen", p.unseen...);
  v.field("unseen_penalty", p.unseen_penalty...);
}

template <class V, class... P>
void motion_fields(V& v, P&... p) {
  v.choice("model", p.model...);
  v.field("alpha", p.alpha...);
  v.field("alpha_per_radian", p.alpha_per_radian...);
  v.field("alpha_per_metre", p.alpha_per_metre...);
}

template <class V, class... P>
void filter_fields(V& v, P&... p) {
  v.field("particles", p.particles...);
  v.section("distance", [&](auto& s) { distance_fields(s, p.distance...); });
  v.section("motion", [&](auto& s) { motion_fields(s, p.motion...); });
  v.field("resample_rate", p.resample_rate...);
  v.field("injection", p.injection...);
  v.field("injection_rate", p.injection_rate...);
  v.field("temperature", p.temperature...);
  v.choice("initialization", p.initialization...);
  v.field("initial_theta", p.initial_theta...);
  v.field("initial_z", p.initial_z...);
}

template <class V, class... P>
void twin_contrast_fields(V& v, P&... p) {
  v.field("min_tiles", p.min_tiles...);
  v.field("floor", p.floor...);
  v.component("gate", [](auto& s, auto&... g) { s.field("open_at", g.open_at...); }, p.gate...);
  v.component("evidence", [](auto& s, auto&... e) { s.field("temperature", e.temperature...); }, p.evidence...);
  v.component("tile_outliers", [](auto& s, auto&... o) { s.field("max_distance", o.max_distance...); },
              p.tile_outliers...);
}

template <class V, class... P>
void twin_likelihood_fields(V& v, P&... p) {
  v.field("noise", p.noise...);
  v.field("dof", p.dof...);
  v.field("min_count", p.min_count...);
  v.field("outlier", p.outlier...);
  v.field("outlier_sigma", p.outlier_sigma...);
  v.field("window_columns", p.window_columns...);
  v.field("novelty", p.novelty...);
  v.field("confirm", p.confirm...);
  v.field("temperature", p.temperature...);
  v.field("average_cycles", p.average_cycles...);
  v.component("gate", [](auto&, auto&...) {}, p.gate...);
  v.component("pause_training", [](auto& s, auto&... q) { s.field("below", q.below...); }, p.pause_training...);
}

template <class V, class... P>
void room_awareness_fields(V& v, P&... p) {
  v.section("cylinder", [&](auto& s) { cylinder_fields(s, p.cylinder...); });
  v.field("model_window", p.model_window...);
  v.section("filter", [&](auto& s) { filter_fields(s, p.filter...); });
  v.section("confidence", [&](auto& s) {
    s.field("window", p.confidence.window...);
    s.field("average_cycles", p.confidence.average_cycles...);
    s.choice("measure", p.confidence.measure...);
  });
  v.field("min_trained_fraction", p.min_trained_fraction...);
  v.field("landmark_fraction", p.landmark_fraction...);
  v.field("seed", p.seed...);
  // The optional components (room_awareness_component.hpp), one line each.
  v.component("twin_aware_motion", [](auto&, auto&...) {}, component_slot<TwinAwareMotionParams>(p.components)...);
  v.component("twin_contrast", [](auto& s, auto&... c) { twin_contrast_fields(s, c...); },
              component_slot<TwinContrastParams>(p.components)...);
  v.component("training_guard", [](auto& s, auto&... g) {
    s.field("max_distance", g.max_distance...);
    s.field("min_count", g.min_count...);
  }, component_slot<TrainingGuardParams>(p.components)...);
  v.component("established_tiles_only", [](auto& s, auto&... e) { s.field("min_count", e.min_count...); },
              component_slot<EstablishedTilesOnlyParams>(p.components)...);
  v.component("twin_likelihood", [](auto& s, auto&... c) { twin_likelihood_fields(s, c...); },
              component_slot<TwinLikelihoodParams>(p.components)...);
}

template <class V, class... P>
void confidence_calibration_fields(V& v, P&... p) {
  v.field("temperature", p.temperature...);
  v.field("floor", p.floor...);
}

template <class V, class... P>
void controller_fields(V& v, P&... p) {
  v.field("flip_threshold", p.flip_threshold...);
  v.field("purge_threshold", p.purge_threshold...);
  v.field("margin", p.margin...);
  v.field("min_cycles", p.min_cycles...);
  v.field("purge_min_twin_weight", p.purge_min_twin_weight...);
  v.field("cooldown_s", p.cooldown_s...);
  v.field("settle_s", p.settle_s...);
  v.field("min_cluster_weight", p.min_cluster_weight...);
  v.unbounded("max_cluster_spread", p.max_cluster_spread...);  // +inf switches the spread test off
  v.field("injection_min_confidence", p.injection_min_confidence...);
  v.choice("injection_gate", p.injection_gate...);
  v.field("goal_min_fraction", p.goal_min_fraction...);
  v.component("ambiguity_pause", [](auto& s, auto&... a) {
    s.component("silence", [](auto& t, auto&... q) { t.field("after_s", q.after_s...); }, a.silence...);
  }, p.ambiguity_pause...);
  v.component("estimate_twin_injection", [](auto&, auto&...) {}, p.estimate_twin_injection...);
  v.component("streaks_through_silence", [](auto&, auto&...) {}, p.streaks_through_silence...);
  v.component("confidence_calibration", [](auto& s, auto&... c) { confidence_calibration_fields(s, c...); },
              p.confidence_calibration...);
  v.component("jump_guard", [](auto& s, auto&... j) {
    s.field("max_shift", j.max_shift...);
    s.field("max_turn", j.max_turn...);
    s.field("settle_s", j.settle_s...);
  }, p.jump_guard...);
}

template <class V, class... P>
void mcl_fields(V& v, P&... p) {
  v.field("particle_count", p.particle_count...);
  v.field("resample_ess_fraction", p.resample_ess_fraction...);
  v.field("injection_fraction", p.injection_fraction...);
  v.field("injection_sigma_xy", p.injection_sigma_xy...);
  v.field("injection_sigma_theta", p.injection_sigma_theta...);
  v.field("cluster_radius", p.cluster_radius...);
  v.field("cluster_heading_radius", p.cluster_heading_radius...);
  v.section("metric", [&](auto& s) { s.field("lambda", p.metric.lambda...); });
}

template <class V, class... P>
void sensor_fields(V& v, P&... p) {
  v.field("goal_post_bearing_sigma", p.goal_post_bearing_sigma...);
  v.field("goal_post_distance_sigma", p.goal_post_distance_sigma...);
  v.field("goal_post_distance_ratio", p.goal_post_distance_ratio...);
  v.field("line_point_sigma", p.line_point_sigma...);
  v.field("line_point_ratio", p.line_point_ratio...);
  v.field("point_sigma", p.point_sigma...);
  v.field("point_ratio", p.point_ratio...);
  v.field("intersection_orientation_sigma", p.intersection_orientation_sigma...);
  v.field("outlier_probability", p.outlier_probability...);
  v.field("line_point_weight", p.line_point_weight...);
  v.unbounded("off_carpet_log_likelihood", p.off_carpet_log_likelihood...);  // -inf: off the carpet is impossible
  v.field("circle_candidate_headings", p.circle_candidate_headings...);
  v.field("goal_width_tolerance", p.goal_width_tolerance...);
  v.field("max_candidate_intersections", p.max_candidate_intersections...);
  v.component("line_distance_grid", [](auto& s, auto&... g) {
    s.field("resolution", g.resolution...);
    s.field("margin", g.margin...);
  }, p.line_distance_grid...);
  v.component("camera_deviation", [](auto& s, auto&... c) {
    s.field("pitch_sigma", c.pitch_sigma...);
    s.field("roll_sigma", c.roll_sigma...);
    s.field("camera_height", c.camera_height...);
    s.field("pitch_nodes", c.pitch_nodes...);
  }, p.camera_deviation...);
}

template <class V, class... P>
void perception_fields(V& v, P&... p) {
  v.section("projection", [&](auto& s) {
    s.field("min_distance", p.projection.min_distance...);
    s.field("max_incidence", p.projection.max_incidence...);
    s.field("image_margin", p.projection.image_margin...);
  });
  v.section("histogram", [&](auto& s) {
    s.section("thresholds", [&](auto& t) {
      t.field("c1", p.histogram.thresholds.c1...);
      t.field("c2", p.histogram.thresholds.c2...);
      t.field("c3", p.histogram.thresholds.c3...);
    });
    s.field("step", p.histogram.step...);
    s.field("blur", p.histogram.blur...);
    s.field("min_samples", p.histogram.min_samples...);
    s.component("normalise", [](auto& n, auto&... q) {
      n.field("spread", q.spread...);
      n.field("min_spread", q.min_spread...);
      n.field("sample_step", q.sample_step...);
      n.component("floor", [](auto& f, auto&... r) {
        f.field("near", r.near...);
        f.field("far", r.far...);
        f.field("half_width", r.half_width...);
        f.field("y", r.y...);
        f.field("cb", r.cb...);
        f.field("cr", r.cr...);
        f.field("min_samples", r.min_samples...);
        f.field("max_chroma_offset", r.max_chroma_offset...);
      }, q.floor...);
    }, p.histogram.normalise...);
  });
}

template <class V, class... P>
void combine_fields(V& v, P&... p) {
  v.field("floor", p.floor...);
}

template <class V, class... P>
void mount_fields(V& v, P&... p) {
  v.field("neck_height", p.neck_height...);
  v.field("forward", p.forward...);
  v.field("up", p.up...);
  v.field("camera_pitch", p.camera_pitch...);
  v.field("camera_yaw", p.camera_yaw...);
  v.field("camera_roll", p.camera_roll...);
}

template <class V, class... P>
void robot_fields(V& v, P&... p) {
  v.section("room_awareness", [&](auto& s) { room_awareness_fields(s, p.room_awareness...); });
  v.section("controller", [&](auto& s) { controller_fields(s, p.controller...); });
  v.section("mcl", [&](auto& s) { mcl_fields(s, p.mcl...); });
  v.section("sensor", [&](auto& s) { sensor_fields(s, p.sensor...); });
  v.section("perception", [&](auto& s) { perception_fields(s, p.perception...); });
  v.section("combine", [&](auto& s) { combine_fields(s, p.combine...); });
  v.section("team_ball", [&](auto& s) {
    s.field("sigma", p.team_ball.sigma...);
    s.field("outlier_floor", p.team_ball.outlier_floor...);
  });
  v.section("mount", [&](auto& s) { mount_fields(s, p.mount...); });
}

}  // namespace reorient::schema
