#include "reorient/config/robot_config.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <optional>
#include <utility>
#include <vector>

#include "reorient/config/parameter_schema.hpp"
#include "reorient/enum_names.hpp"
#include "reorient/error.hpp"

namespace reorient {
namespace {

using namespace schema;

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
  template <class E>
  void choice(const char* key, E& value) {
    fields.get_enum(key, value, EnumNames<E>::values);
  }
  template <class F>
  void section(const char* key, F&& fn) {
    Reader nested{fields.sub(key)};
    fn(nested);
  }
  // Present (a mapping, possibly empty `{}`) = on: the component starts from its defaults unless it was
  // on already; `false` = off (what `--set` needs to take one out of a file); absent = left as it is.
  template <class F, class O>
  void component(const char* key, F&& fn, O&& value) {
    if (fields.is_false(key)) {
      value.reset();
      return;
    }
    if (!fields.has(key)) return;
    if (!value) value.emplace();
    Reader nested{fields.sub(key)};
    fn(nested, *value);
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
  template <class E>
  void choice(const char* key, E value) {
    key_line(key) << to_string(value) << '\n';
  }
  template <class F>
  void section(const char* key, F&& fn) {
    out << std::string(static_cast<std::size_t>(indent), ' ') << key << ":\n";
    Writer nested{out, indent + 2};
    fn(nested);
  }
  // An absent component is not written; one without parameters is `key: {}`.
  template <class F, class O>
  void component(const char* key, F&& fn, const O& value) {
    if (!value) return;
    std::ostringstream body;
    Writer nested{body, indent + 2};
    fn(nested, *value);
    if (body.str().empty()) {
      key_line(key) << "{}\n";
    } else {
      out << std::string(static_cast<std::size_t>(indent), ' ') << key << ":\n" << body.str();
    }
  }
};

struct Comparison {
  bool same{true};

  template <class T>
  void field(const char*, const T& a, const T& b) {
    same = same && a == b;
  }
  void unbounded(const char* key, double a, double b) { field(key, a, b); }
  template <class E>
  void choice(const char* key, E a, E b) {
    field(key, a, b);
  }
  template <class F>
  void section(const char*, F&& fn) {
    fn(*this);
  }
  template <class F, class O>
  void component(const char*, F&& fn, const O& a, const O& b) {
    same = same && a.has_value() == b.has_value();
    if (same && a) fn(*this, *a, *b);
  }
};

// The dotted key of every parameter, components included (each visited as if present).
struct KeyLister {
  std::vector<std::string>& keys;
  std::string prefix;

  std::string key_of(const char* key) const { return prefix.empty() ? std::string(key) : prefix + "." + key; }
  template <class T>
  void field(const char* key, T&) {
    keys.push_back(key_of(key));
  }
  template <class T>
  void unbounded(const char* key, T&) {
    keys.push_back(key_of(key));
  }
  template <class E>
  void choice(const char* key, E&) {
    keys.push_back(key_of(key));
  }
  template <class F>
  void section(const char* key, F&& fn) {
    KeyLister nested{keys, key_of(key)};
    fn(nested);
  }
  template <class F, class O>
  void component(const char* key, F&& fn, O&& value) {
    keys.push_back(key_of(key));
    if (!value) value.emplace();
    KeyLister nested{keys, key_of(key)};
    fn(nested, *value);
  }
};

// One struct of RobotConfig and its schema: the section it is and its fields function.
template <class T>
struct Section;
template <>
struct Section<RoomAwarenessParams<double>> {
  static constexpr const char* key = "room_awareness";
  template <class V, class... P>
  static void fields(V& v, P&... p) {
    room_awareness_fields(v, p...);
  }
};
template <>
struct Section<CombineParams<double>> {
  static constexpr const char* key = "combine";
  template <class V, class... P>
  static void fields(V& v, P&... p) {
    combine_fields(v, p...);
  }
};
template <>
struct Section<CameraMount<double>> {
  static constexpr const char* key = "mount";
  template <class V, class... P>
  static void fields(V& v, P&... p) {
    mount_fields(v, p...);
  }
};
template <>
struct Section<CylinderParams<double>> {
  static constexpr const char* key = "cylinder";
  template <class V, class... P>
  static void fields(V& v, P&... p) {
    cylinder_fields(v, p...);
  }
};
template <>
struct Section<ConfidenceCalibrationParams<double>> {
  static constexpr const char* key = "confidence_calibration";
  template <class V, class... P>
  static void fields(V& v, P&... p) {
    confidence_calibration_fields(v, p...);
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
  check(config.mount, source, "mount");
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

RobotConfig with_settings(RobotConfig config, const std::vector<std::string>& settings, const std::string& source) {
  for (const std::string& kv : settings) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
      throw InputError(source + ": expects KEY=VALUE (e.g. room_awareness.filter.motion.alpha=0.24), got '" + kv + "'");
    std::vector<std::string> keys;
    std::stringstream path(kv.substr(0, eq));
    for (std::string k; std::getline(path, k, '.');) keys.push_back(k);
    if (keys.empty() || kv[eq - 1] == '.' ||
        std::any_of(keys.begin(), keys.end(), [](const std::string& k) { return k.empty(); }))
      throw InputError(source + ": an empty part in the key of '" + kv + "'");
    YAML::Node doc;
    try {
      doc = YAML::Load(kv.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw InputError(source + ": the value of '" + kv + "' is not YAML: " + e.what());
    }
    // The document {k1: {k2: … {kn: VALUE}}}, built from the inside out.
    for (auto k = keys.rbegin(); k != keys.rend(); ++k) {
      YAML::Node map(YAML::NodeType::Map);
      map[*k] = doc;
      doc = map;
    }
    YamlFields fields(doc, source + " '" + kv + "'", "", false);
    read_robot_config(fields, config);
    fields.finish();
  }
  validate_robot_config(config, source);
  return config;
}

std::vector<std::string> parameter_keys() {
  std::vector<std::string> keys;
  RobotConfig config;
  KeyLister lister{keys, ""};
  robot_fields(lister, config);
  return keys;
}

template <class Params>
std::string section_to_yaml(const Params& params, int indent) {
  REORIENT_CHECK(indent >= 0, "section_to_yaml: indent must be >= 0, got ", indent);
  std::ostringstream out;
  Writer writer{out, indent};
  Section<Params>::fields(writer, params);
  return out.str();
}

template <class Params>
Params parse_section(const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = parse_yaml_document(yaml_text, source);
  Params params;
  YamlFields fields(root, source, Section<Params>::key);
  Reader reader{fields};
  Section<Params>::fields(reader, params);
  fields.finish();
  check(params, source, Section<Params>::key);
  return params;
}

template std::string section_to_yaml(const RoomAwarenessParams<double>&, int);
template std::string section_to_yaml(const CombineParams<double>&, int);
template RoomAwarenessParams<double> parse_section(const std::string&, const std::string&);
template CombineParams<double> parse_section(const std::string&, const std::string&);
template std::string section_to_yaml(const CameraMount<double>&, int);
template CameraMount<double> parse_section(const std::string&, const std::string&);
template std::string section_to_yaml(const CylinderParams<double>&, int);
template CylinderParams<double> parse_section(const std::string&, const std::string&);
template std::string section_to_yaml(const ConfidenceCalibrationParams<double>&, int);
template ConfidenceCalibrationParams<double> parse_section(const std::string&, const std::string&);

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
