#include "cli/batch_json.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"
#include "reorient/geometry/angle.hpp"

namespace reorient::cli {

namespace {

nlohmann::json opt_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json without_json(const std::vector<sim::ConditionPart>& parts) {
  nlohmann::json out = nlohmann::json::array();
  for (const sim::ConditionPart p : parts) out.push_back(to_string(p));
  return out;
}

/// With --calibrate: how many trials calibrated and the RMS of the calibrated minus the true offsets;
/// null without it.
nlohmann::json features_json(const trials::BatchStats& s) {
  nlohmann::json j = nlohmann::json::array();
  if (s.room_awareness) j.push_back("room");
  if (s.team_ball) j.push_back("ball");
  return j;
}

nlohmann::json calibration_json(const trials::BatchStats& s) {
  if (s.calibrated == 0 && s.calibration_failed == 0) return nullptr;
  nlohmann::json j{{"calibrated", s.calibrated}, {"refused", s.calibration_failed}};
  if (const auto& e = s.calibration_rms_error) {
    const double deg = 180 / pi_v<double>;
    j["rms_error"] = {{"camera_yaw_deg", e->yaw * deg},
                      {"camera_pitch_deg", e->pitch * deg},
                      {"camera_roll_deg", e->roll * deg},
                      {"neck_height_m", e->neck_height}};
  }
  return j;
}

/// With --calibrate-cylinder: how many trials fitted their cylinder, the fitted radii and the mean tile
/// spread before and after; null without it.
nlohmann::json cylinder_fit_json(const trials::BatchStats& s) {
  if (s.cylinders_fitted == 0 && s.cylinder_fit_failed == 0) return nullptr;
  nlohmann::json j{{"fitted", s.cylinders_fitted}, {"refused", s.cylinder_fit_failed}};
  const trials::Summary& r = s.fitted_radius_m;
  if (r.median) j["radius_m"] = {{"min", *r.min}, {"median", *r.median}, {"max", *r.max}};
  if (s.spread_before) j["spread_before"] = *s.spread_before;
  if (s.spread_after) j["spread_after"] = *s.spread_after;
  return j;
}

/// The counts per hall.
nlohmann::json per_room_json(const trials::BatchStats& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : s.per_room)
    out.push_back({{"room", r.room},
                   {"trials", r.trials},
                   {"correct", r.correct},
                   {"failed", r.failed},
                   {"wrong_command", r.wrong_command},
                   {"false_flip", r.false_flip}});
  return out;
}

/// What tally() reads of a trial, exactly (doubles print with enough digits to read back the same).
nlohmann::json trial_json(const trials::TrialResult& r) {
  nlohmann::json j{{"seed", r.seed},
                   {"first_command", to_string(r.first_command)},
                   {"time_to_command_s", opt_json(r.time_to_command_s)},
                   {"correct", r.correct},
                   {"failed", r.failed},
                   {"wrong_command", r.wrong_command},
                   {"false_flip", r.false_flip},
                   {"later_wrong_command", r.later_wrong_command},
                   {"calibration_failed", r.calibration_failed},
                   {"calibration_error", nullptr},
                   {"cylinder_fit_failed", r.cylinder_fit_failed},
                   {"cylinder_fit", nullptr},
                   {"final_pose_error_m", r.final_pose_error_m},
                   {"room", r.room}};
  if (const auto& e = r.calibration_error)
    j["calibration_error"] = {{"yaw", e->yaw}, {"pitch", e->pitch}, {"roll", e->roll}, {"neck_height", e->neck_height}};
  if (const auto& c = r.cylinder_fit)
    j["cylinder_fit"] = {{"radius", c->cylinder.radius},
                         {"z_min", c->cylinder.z_min},
                         {"z_max", c->cylinder.z_max},
                         {"wall_offset", {c->cylinder.wall_offset.x(), c->cylinder.wall_offset.y()}},
                         {"spread_before", c->spread_before},
                         {"spread_after", c->spread_after}};
  return j;
}

/// Reads what the JSON of a part holds, naming the part and the key in every complaint.
class PartReader {
 public:
  PartReader(const nlohmann::json& j, std::string source) : j_(j), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw InputError(detail::concat(source_, ": ", where, ": ", problem));
  }

  const nlohmann::json& at(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) fail(where, detail::concat("missing '", key, "'"));
    return j.at(key);
  }
  double number(const nlohmann::json& j, const char* key, const std::string& where) const {
    const nlohmann::json& v = at(j, key, where);
    if (!v.is_number()) fail(where, detail::concat("'", key, "' must be a number"));
    return v.get<double>();
  }
  std::optional<double> optional_number(const nlohmann::json& j, const char* key, const std::string& where) const {
    if (at(j, key, where).is_null()) return std::nullopt;
    return number(j, key, where);
  }
  bool boolean(const nlohmann::json& j, const char* key, const std::string& where) const {
    const nlohmann::json& v = at(j, key, where);
    if (!v.is_boolean()) fail(where, detail::concat("'", key, "' must be true or false"));
    return v.get<bool>();
  }
  std::string text(const nlohmann::json& j, const char* key, const std::string& where) const {
    const nlohmann::json& v = at(j, key, where);
    if (!v.is_string()) fail(where, detail::concat("'", key, "' must be a string"));
    return v.get<std::string>();
  }
  template <class E>
  E named(const nlohmann::json& j, const char* key, const std::string& where) const {
    const std::string name = text(j, key, where);
    const std::optional<E> e = enum_from_string<E>(name);
    if (!e) fail(where, detail::concat("'", key, "': unknown value '", name, "'"));
    return *e;
  }
  std::uint64_t whole(const nlohmann::json& j, const char* key, const std::string& where) const {
    const nlohmann::json& v = at(j, key, where);
    if (!v.is_number_unsigned()) fail(where, detail::concat("'", key, "' must be a whole number >= 0"));
    return v.get<std::uint64_t>();
  }

  trials::TrialResult trial(const nlohmann::json& t, std::size_t i) const {
    const std::string where = detail::concat("trial_results[", i, "]");
    trials::TrialResult r;
    r.seed = whole(t, "seed", where);
    r.first_command = named<ReorientationCommand>(t, "first_command", where);
    r.time_to_command_s = optional_number(t, "time_to_command_s", where);
    r.correct = boolean(t, "correct", where);
    r.failed = boolean(t, "failed", where);
    r.wrong_command = boolean(t, "wrong_command", where);
    r.false_flip = boolean(t, "false_flip", where);
    r.later_wrong_command = boolean(t, "later_wrong_command", where);
    r.calibration_failed = boolean(t, "calibration_failed", where);
    if (const nlohmann::json& e = at(t, "calibration_error", where); !e.is_null())
      r.calibration_error = calibration::MountOffsets{number(e, "yaw", where), number(e, "pitch", where),
                                                      number(e, "roll", where), number(e, "neck_height", where)};
    r.cylinder_fit_failed = boolean(t, "cylinder_fit_failed", where);
    if (const nlohmann::json& c = at(t, "cylinder_fit", where); !c.is_null()) {
      trials::TrialResult::CylinderFit fit;
      fit.cylinder.radius = number(c, "radius", where);
      fit.cylinder.z_min = number(c, "z_min", where);
      fit.cylinder.z_max = number(c, "z_max", where);
      const nlohmann::json& o = at(c, "wall_offset", where);
      if (!o.is_array() || o.size() != 2 || !o[0].is_number() || !o[1].is_number())
        fail(where, "'wall_offset' must be an array of two numbers");
      fit.cylinder.wall_offset = Eigen::Vector2d(o[0].get<double>(), o[1].get<double>());
      fit.spread_before = number(c, "spread_before", where);
      fit.spread_after = number(c, "spread_after", where);
      r.cylinder_fit = fit;
    }
    r.final_pose_error_m = number(t, "final_pose_error_m", where);
    r.room = text(t, "room", where);
    return r;
  }

 private:
  const nlohmann::json& j_;
  std::string source_;
};

}  // namespace

nlohmann::json batch_json(const trials::BatchStats& s, bool as_part) {
  nlohmann::json j{{"scenario", s.scenario},
                   {"trials", s.trials},
                   {"correct", s.correct},
                   {"flip", s.flip},
                   {"purge", s.purge},
                   {"none", s.none},
                   {"failed", s.failed},
                   {"wrong_command", s.wrong_command},
                   {"false_flip", s.false_flip},
                   {"later_wrong_command", s.later_wrong_command},
                   {"time_to_command_s",
                    {{"median", opt_json(s.time_to_command_s.median)},
                     {"p90", opt_json(s.time_to_command_s.p90)},
                     {"max", opt_json(s.time_to_command_s.max)}}},
                   {"time_to_correct_command_s",
                    {{"median", opt_json(s.time_to_correct_command_s.median)},
                     {"p90", opt_json(s.time_to_correct_command_s.p90)},
                     {"max", opt_json(s.time_to_correct_command_s.max)}}},
                   {"flip_time_mean_s", opt_json(s.flip_time_mean_s)},
                   {"purge_time_mean_s", opt_json(s.purge_time_mean_s)},
                   {"final_pose_error_m",
                    {{"median", opt_json(s.final_pose_error_m.median)}, {"p90", opt_json(s.final_pose_error_m.p90)}}},
                   {"rooms", s.per_room.size()},
                   {"conditions", to_string(s.conditions)},
                   {"conditions_without", without_json(s.conditions_without)},
                   {"head", to_string(s.head)},
                   {"features", features_json(s)},
                   {"localization", s.localization},
                   {"calibration", calibration_json(s)},
                   {"cylinder_calibration", cylinder_fit_json(s)},
                   {"wall_s", s.wall_s}};
  if (s.per_room.size() <= 50) j["per_room"] = per_room_json(s);
  if (as_part) {
    j["shard"] = {{"index", s.shard.index}, {"count", s.shard.count}, {"batch_trials", s.batch_trials}, {"seed", s.seed}};
    nlohmann::json results = nlohmann::json::array();
    for (const trials::TrialResult& r : s.results) results.push_back(trial_json(r));
    j["trial_results"] = std::move(results);
  }
  return j;
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not JSON: " + e.what());
  }
}

trials::BatchStats merge_parts(const std::vector<nlohmann::json>& parts, const std::vector<std::string>& sources) {
  if (parts.empty()) throw InputError("merge: no part files given");
  // What makes two parts parts of one batch: the same scenario and settings, seed, size and N.
  const auto batch_of = [](const nlohmann::json& j) {
    nlohmann::json key;
    for (const char* k : {"scenario", "conditions", "conditions_without", "head", "features", "localization"})
      if (j.contains(k)) key[k] = j.at(k);
    if (j.contains("shard") && j.at("shard").is_object()) {
      key["count"] = j.at("shard").value("count", nlohmann::json());
      key["batch_trials"] = j.at("shard").value("batch_trials", nlohmann::json());
      key["seed"] = j.at("shard").value("seed", nlohmann::json());
    }
    return key;
  };
  const nlohmann::json batch = batch_of(parts.front());
  trials::BatchStats header;
  std::vector<trials::TrialResult> results;
  std::set<int> seen;
  int count = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const PartReader read(parts[p], sources[p]);
    const nlohmann::json& j = parts[p];
    const nlohmann::json& shard = read.at(j, "shard", "the part");
    const int index = static_cast<int>(read.whole(shard, "index", "shard"));
    count = static_cast<int>(read.whole(shard, "count", "shard"));
    if (index >= count) read.fail("shard", detail::concat("index ", index, " is not below count ", count));
    if (batch_of(j) != batch)
      read.fail("the part", detail::concat("belongs to another batch than ", sources.front(), " (scenario, settings, seed, "
                                           "size or number of parts differ)"));
    if (!seen.insert(index).second) read.fail("shard", detail::concat("part ", index, "/", count, " given twice"));
    if (p == 0) {
      header.scenario = read.text(j, "scenario", "the part");
      header.conditions = read.named<sim::Conditions>(j, "conditions", "the part");
      header.head = read.named<trials::HeadMotion>(j, "head", "the part");
      for (const nlohmann::json& w : read.at(j, "conditions_without", "the part")) {
        if (!w.is_string()) read.fail("conditions_without", "entries must be strings");
        const auto part = enum_from_string<sim::ConditionPart>(w.get<std::string>());
        if (!part) read.fail("conditions_without", detail::concat("unknown value '", w.get<std::string>(), "'"));
        header.conditions_without.push_back(*part);
      }
      const nlohmann::json& features = read.at(j, "features", "the part");
      if (!features.is_array()) read.fail("features", "must be an array");
      header.team_ball = std::find(features.begin(), features.end(), "ball") != features.end();
      header.room_awareness = std::find(features.begin(), features.end(), "room") != features.end();
      if (j.contains("localization")) header.localization = read.text(j, "localization", "the part");
      header.seed = read.whole(shard, "seed", "shard");
      header.batch_trials = static_cast<int>(read.whole(shard, "batch_trials", "shard"));
    }
    header.wall_s += read.number(j, "wall_s", "the part");
    const nlohmann::json& list = read.at(j, "trial_results", "the part");
    if (!list.is_array()) read.fail("trial_results", "must be an array");
    const trials::Shard part{index, count};
    int expected = 0;
    for (int i = 0; i < header.batch_trials; ++i) expected += part.holds(i);
    if (static_cast<int>(list.size()) != expected)
      read.fail("trial_results", detail::concat(list.size(), " trials, but part ", index, "/", count, " of ",
                                                header.batch_trials, " holds ", expected));
    for (std::size_t i = 0; i < list.size(); ++i) {
      trials::TrialResult r = read.trial(list[i], i);
      if (r.seed < header.seed || r.seed - header.seed >= static_cast<std::uint64_t>(header.batch_trials) ||
          !part.holds(static_cast<int>(r.seed - header.seed)))
        read.fail(detail::concat("trial_results[", i, "]"), detail::concat("seed ", r.seed, " is not a trial of part ",
                                                                           index, "/", count));
      results.push_back(std::move(r));
    }
  }
  if (static_cast<int>(seen.size()) != count) {
    std::string missing;
    for (int k = 0; k < count; ++k)
      if (!seen.count(k)) missing += detail::concat(missing.empty() ? "" : ", ", k, "/", count);
    throw InputError(detail::concat("merge: parts missing: ", missing));
  }
  return trials::tally(std::move(header), std::move(results));
}

}  // namespace reorient::cli
