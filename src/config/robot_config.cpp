#include "reorient/config/robot_config.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <utility>

#include "reorient/error.hpp"

namespace reorient {
namespace {

// Enumerator names are the YAML spellings.
constexpr std::array<std::pair<const char*, ViewDistanceKind>, 3> kDistanceKinds{{
    {"ssd", ViewDistanceKind::ssd},
    {"chi2", ViewDistanceKind::chi2},
    {"patch", ViewDistanceKind::patch},
}};
constexpr std::array<std::pair<const char*, HistogramNorm>, 2> kHistogramNorms{{
    {"ssd", HistogramNorm::ssd},
    {"chi2", HistogramNorm::chi2},
}};
constexpr std::array<std::pair<const char*, UnseenTiles>, 2> kUnseenTiles{{
    {"skip", UnseenTiles::skip},
    {"penalty", UnseenTiles::penalty},
}};
constexpr std::array<std::pair<const char*, ViewMotionModel>, 3> kMotionModels{{
    {"about_camera", ViewMotionModel::about_camera},  // F^R
    {"about_centre", ViewMotionModel::about_centre},  // F^W
    {"static_noise", ViewMotionModel::static_noise},  // F^S
}};
constexpr std::array<std::pair<const char*, ViewInitialisation>, 2> kInitialisations{{
    {"uniform", ViewInitialisation::uniform},
    {"given", ViewInitialisation::given},
}};

// The key list exists once: each *_fields function names every member of one struct and hands it to a
// visitor together with the same member of every other struct in the pack. The reader, the writer and
// the comparison are visitors, so a member added to a struct and here is read, written and compared.
//   v.field(key, m...)      a bool, integer, double or Eigen 2-vector
//   v.unbounded(key, m...)  a double whose domain includes ±∞
//   v.choice(key, names, m...)
//   v.section(key, fn)      a nested mapping; fn(visitor of the nested mapping)

template <class V, class... P>
void cylinder_fields(V& v, P&... p) {
  v.field("radius", p.radius...);
  v.field("rows", p.rows...);
  v.field("columns", p.columns...);
  v.field("z_min", p.z_min...);
  v.field("z_max", p.z_max...);
  v.field("first_column_angle", p.first_column_angle...);
  v.field("center", p.center...);
}

template <class V, class... P>
void distance_fields(V& v, P&... p) {
  v.choice("kind", kDistanceKinds, p.kind...);
  v.choice("patch_norm", kHistogramNorms, p.patch_norm...);
  v.choice("unseen", kUnseenTiles, p.unseen...);
  v.field("unseen_penalty", p.unseen_penalty...);
}

template <class V, class... P>
void motion_fields(V& v, P&... p) {
  v.choice("model", kMotionModels, p.model...);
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
  v.choice("initialisation", kInitialisations, p.initialisation...);
  v.field("initial_theta", p.initial_theta...);
  v.field("initial_z", p.initial_z...);
}

template <class V, class... P>
void room_awareness_fields(V& v, P&... p) {
  v.section("cylinder", [&](auto& s) { cylinder_fields(s, p.cylinder...); });
  v.field("model_window", p.model_window...);
  v.section("filter", [&](auto& s) { filter_fields(s, p.filter...); });
  v.section("confidence", [&](auto& s) {
    s.field("window", p.confidence.window...);
    s.field("average_cycles", p.confidence.average_cycles...);
  });
  v.field("min_trained_fraction", p.min_trained_fraction...);
  v.field("landmark_fraction", p.landmark_fraction...);
  v.field("twin_aware_motion", p.twin_aware_motion...);
  v.field("seed", p.seed...);
  v.field("min_twin_contrast", p.min_twin_contrast...);
  v.field("min_contrast_tiles", p.min_contrast_tiles...);
  v.field("contrast_floor", p.contrast_floor...);
  v.field("contrast_evidence_temperature", p.contrast_evidence_temperature...);
  v.field("training_outlier_distance", p.training_outlier_distance...);
  v.field("training_outlier_min_count", p.training_outlier_min_count...);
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
  v.field("pause_training_when_ambiguous", p.pause_training_when_ambiguous...);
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
  });
}

template <class V, class... P>
void robot_fields(V& v, P&... p) {
  v.section("room_awareness", [&](auto& s) { room_awareness_fields(s, p.room_awareness...); });
  v.section("controller", [&](auto& s) { controller_fields(s, p.controller...); });
  v.section("mcl", [&](auto& s) { mcl_fields(s, p.mcl...); });
  v.section("sensor", [&](auto& s) { sensor_fields(s, p.sensor...); });
  v.section("perception", [&](auto& s) { perception_fields(s, p.perception...); });
  v.section("combine", [&](auto& s) { s.field("floor", p.combine.floor...); });
  v.section("team_ball", [&](auto& s) {
    s.field("sigma", p.team_ball.sigma...);
    s.field("outlier_floor", p.team_ball.outlier_floor...);
  });
}

struct Reader {
  YamlFields fields;

  template <class T>
  void field(const char* key, T& value) {
    fields.get(key, value);
  }
  void field(const char* key, Eigen::Vector2d& value) {
    std::array<double, 2> xy{{value.x(), value.y()}};
    fields.get(key, xy);
    value = Eigen::Vector2d(xy[0], xy[1]);
  }
  void unbounded(const char* key, double& value) { fields.get_allow_infinite(key, value); }
  template <class Names, class E>
  void choice(const char* key, const Names& names, E& value) {
    fields.get_enum(key, value, names);
  }
  template <class F>
  void section(const char* key, F&& fn) {
    Reader nested{fields.sub(key)};
    fn(nested);
  }
};

std::string format_double(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  // Shortest decimal that reads back to exactly v (std::to_chars without a precision).
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

struct Writer {
  std::ostringstream& out;
  int indent;

  std::ostream& key_line(const char* key) { return out << std::string(static_cast<std::size_t>(indent), ' ') << key << ": "; }

  void field(const char* key, double value) { key_line(key) << format_double(value) << '\n'; }
  void field(const char* key, bool value) { key_line(key) << (value ? "true" : "false") << '\n'; }
  void field(const char* key, const Eigen::Vector2d& value) {
    key_line(key) << '[' << format_double(value.x()) << ", " << format_double(value.y()) << "]\n";
  }
  template <class T, class = std::enable_if_t<std::is_integral_v<T>>>
  void field(const char* key, T value) {
    key_line(key) << std::to_string(value) << '\n';
  }
  void unbounded(const char* key, double value) { field(key, value); }
  template <class Names, class E>
  void choice(const char* key, const Names& names, E value) {
    for (const auto& [name, e] : names)
      if (e == value) key_line(key) << name << '\n';
  }
  template <class F>
  void section(const char* key, F&& fn) {
    out << std::string(static_cast<std::size_t>(indent), ' ') << key << ":\n";
    Writer nested{out, indent + 2};
    fn(nested);
  }
};

struct Comparison {
  bool same{true};

  template <class T>
  void field(const char*, const T& a, const T& b) {
    same = same && a == b;
  }
  void unbounded(const char* key, double a, double b) { field(key, a, b); }
  template <class Names, class E>
  void choice(const char* key, const Names&, E a, E b) {
    field(key, a, b);
  }
  template <class F>
  void section(const char*, F&& fn) {
    fn(*this);
  }
};

template <class Params>
void check(const Params& params, const std::string& source, const char* section) {
  try {
    params.validate();
  } catch (const InvalidArgument& e) {
    throw InputError(source + ": " + section + ": " + e.what());
  }
}

}  // namespace

void read_robot_config(YamlFields& fields, RobotConfig& config) {
  Reader reader{fields};
  robot_fields(reader, config);
}

void validate_robot_config(const RobotConfig& config, const std::string& source) {
  check(config.room_awareness, source, "room_awareness");
  check(config.controller, source, "controller");
  check(config.mcl, source, "mcl");
  try {
    PoseMetric<double> metric(config.mcl.metric.lambda);  // the metric checks its domain when constructed
    (void)metric;
  } catch (const InvalidArgument& e) {
    throw InputError(source + ": mcl: " + e.what());
  }
  check(config.sensor, source, "sensor");
  check(config.perception, source, "perception");
  check(config.combine, source, "combine");
  check(config.team_ball, source, "team_ball");
}

RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = parse_yaml_document(yaml_text, source);
  RobotConfig config;
  YamlFields fields(root, source);
  read_robot_config(fields, config);
  fields.finish();
  validate_robot_config(config, source);
  return config;
}

RobotConfig load_robot_config(const std::string& path) {
  return parse_robot_config(read_text_file(path, "robot configuration"), path);
}

std::string to_yaml(const RobotConfig& config) {
  std::ostringstream out;
  Writer writer{out, 0};
  robot_fields(writer, config);
  return out.str();
}

bool operator==(const RobotConfig& a, const RobotConfig& b) {
  Comparison comparison;
  robot_fields(comparison, a, b);
  return comparison.same;
}

bool operator!=(const RobotConfig& a, const RobotConfig& b) { return !(a == b); }

}  // namespace reorient
