#include "reorient/config/yaml_fields.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "reorient/error.hpp"

namespace reorient {

struct YamlFields::State {
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
    bool known{false};
  };
  std::string source;
  bool positions{true};  // false: the text was not written by a person (a --set value), no line:column
  std::string path;
  YAML::Mark mark;  // of the mapping itself, for errors about it as a whole
  std::vector<Entry> entries;
  std::vector<std::string> asked;  // keys the loader knows here, in the order it asked for them
  std::vector<std::shared_ptr<State>> children;
};

namespace {

const char* type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "no value";
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// A plain (unquoted, untagged) scalar: only those may be numbers or booleans. yaml-cpp gives quoted
// scalars the tag "!" and plain ones "?" (or an explicit tag, which we do not accept for numbers).
bool plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

}  // namespace

YamlFields::YamlFields(const YAML::Node& map, std::string source, std::string path, bool positions)
    : state_(std::make_shared<State>()) {
  state_->source = std::move(source);
  state_->positions = positions;
  state_->path = std::move(path);
  state_->mark = map.IsDefined() ? map.Mark() : YAML::Mark::null_mark();
  if (!map.IsDefined() || map.IsNull()) return;
  if (!map.IsMap()) {
    throw InputError(at(map.Mark()) + ": " +
                     (state_->path.empty() ? std::string("document") : state_->path) + ": expected a mapping, got " +
                     type_name(map) + (map.IsScalar() ? " '" + map.Scalar() + "'" : std::string()));
  }
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) {
      throw InputError(at(key.Mark()) + ": " +
                       (state_->path.empty() ? std::string("document") : state_->path) +
                       ": keys must be plain names, got " + type_name(key));
    }
    for (const State::Entry& e : state_->entries) {
      if (e.key == key.Scalar()) {
        throw InputError(at(key.Mark()) + ": " + key_path(e.key.c_str()) +
                         ": duplicate key (first at " + at(e.key_node.Mark()) + ")");
      }
    }
    state_->entries.push_back(State::Entry{key.Scalar(), key, it->second, false});
  }
}

const std::string& YamlFields::source() const { return state_->source; }
const std::string& YamlFields::path() const { return state_->path; }

std::string YamlFields::key_path(const char* key) const {
  return state_->path.empty() ? std::string(key) : state_->path + "." + key;
}

const YAML::Node* YamlFields::find(const char* key) {
  state_->asked.emplace_back(key);
  for (State::Entry& e : state_->entries) {
    if (e.key == key) {
      e.known = true;
      return &e.value;
    }
  }
  return nullptr;
}

bool YamlFields::has(const char* key) { return find(key) != nullptr; }

std::string YamlFields::at(const YAML::Mark& mark) const {
  if (!state_->positions || mark.is_null()) return state_->source;
  return state_->source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

bool YamlFields::is_false(const char* key) {
  const YAML::Node* node = find(key);
  return node && plain_scalar(*node) && node->Scalar() == "false";
}

void YamlFields::fail(const YAML::Node& node, const std::string& path, const std::string& what,
                      const std::string& text) const {
  // An empty value (`key:`) has no mark of its own in some yaml-cpp versions; report the key instead.
  YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (mark.is_null()) {
    for (const State::Entry& e : state_->entries)
      if (path == key_path(e.key.c_str())) mark = e.key_node.Mark();
  }
  std::string message = at(mark) + ": " + path + ": " + what;
  if (node.IsScalar()) {
    message += ", got '" + text + "'";
  } else if (text.empty()) {
    message += std::string(", got ") + type_name(node);
  } else {
    message += ", got " + text;
  }
  throw InputError(message);
}

YamlFields& YamlFields::get_allow_infinite(const char* key, double& value) {
  if (const YAML::Node* node = find(key)) value = read_double(*node, key_path(key), true);
  return *this;
}

YamlFields YamlFields::sub(const char* key) {
  const YAML::Node* node = find(key);
  YamlFields child(node ? *node : YAML::Node(), state_->source, key_path(key), state_->positions);
  state_->children.push_back(child.state_);
  return child;
}

void YamlFields::finish() const {
  for (const State::Entry& e : state_->entries) {
    if (e.known) continue;
    std::string known;
    for (const std::string& k : state_->asked) {
      if (known.find("'" + k + "'") != std::string::npos) continue;
      known += (known.empty() ? "'" : ", '") + k + "'";
    }
    throw InputError(at(e.key_node.Mark()) + ": " + key_path(e.key.c_str()) +
                     ": unknown key" + (known.empty() ? std::string(" (no keys are read here)")
                                                      : " (known here: " + known + ")"));
  }
  for (const auto& child : state_->children) YamlFields(child).finish();
}

double YamlFields::read_double(const YAML::Node& node, const std::string& path, bool allow_infinite) const {
  if (!plain_scalar(node)) fail(node, path, "expected a number", node.IsScalar() ? node.Scalar() : "");
  const std::string& text = node.Scalar();
  // YAML 1.2 core schema spellings of the special floats.
  if (text == ".nan" || text == ".NaN" || text == ".NAN")
    fail(node, path, "expected a finite number", text);
  for (const char* inf : {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"}) {
    if (text == inf) {
      if (!allow_infinite) fail(node, path, "expected a finite number", text);
      return std::numeric_limits<double>::infinity();
    }
  }
  for (const char* inf : {"-.inf", "-.Inf", "-.INF"}) {
    if (text == inf) {
      if (!allow_infinite) fail(node, path, "expected a finite number", text);
      return -std::numeric_limits<double>::infinity();
    }
  }
  // from_chars is locale-independent and exact (correctly rounded); it takes no leading '+'.
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  double v = 0;
  const auto [end, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range) fail(node, path, "number out of range", text);
  if (ec != std::errc() || end != last || first == last) fail(node, path, "expected a number", text);
  if (!std::isfinite(v)) fail(node, path, "expected a finite number", text);  // "nan", "inf" spellings
  return v;
}

long long YamlFields::read_signed(const YAML::Node& node, const std::string& path, long long lo,
                                  long long hi) const {
  if (!plain_scalar(node)) fail(node, path, "expected an integer", node.IsScalar() ? node.Scalar() : "");
  const std::string& text = node.Scalar();
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  long long v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == last && (v < lo || v > hi)))
    fail(node, path, "integer out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", text);
  if (ec != std::errc() || end != last || first == last) fail(node, path, "expected an integer", text);
  return v;
}

unsigned long long YamlFields::read_unsigned(const YAML::Node& node, const std::string& path,
                                             unsigned long long hi) const {
  if (!plain_scalar(node))
    fail(node, path, "expected a non-negative integer", node.IsScalar() ? node.Scalar() : "");
  const std::string& text = node.Scalar();
  if (!text.empty() && text.front() == '-') fail(node, path, "expected a non-negative integer", text);
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  unsigned long long v = 0;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == last && v > hi))
    fail(node, path, "integer out of range [0, " + std::to_string(hi) + "]", text);
  if (ec != std::errc() || end != last || first == last) fail(node, path, "expected a non-negative integer", text);
  return v;
}

bool YamlFields::read_bool(const YAML::Node& node, const std::string& path) const {
  if (plain_scalar(node)) {
    const std::string& t = node.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
  }
  fail(node, path, "expected true or false", node.IsScalar() ? node.Scalar() : "");
}

std::string YamlFields::read_string(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "expected a string", "");
  return node.Scalar();
}

std::vector<YAML::Node> YamlFields::read_sequence(const YAML::Node& node, const std::string& path,
                                                  std::size_t size) const {
  if (!node.IsSequence())
    fail(node, path, "expected a sequence of " + std::to_string(size) + " items", node.IsScalar() ? node.Scalar() : "");
  if (node.size() != size) {
    fail(node, path, "expected a sequence of " + std::to_string(size) + " items",
         std::to_string(node.size()) + " items");
  }
  std::vector<YAML::Node> items;
  items.reserve(size);
  for (const YAML::Node& item : node) items.push_back(item);
  return items;
}

YAML::Node parse_yaml_document(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where = source;
    if (!e.mark.is_null()) where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    throw InputError(where + ": malformed YAML: " + e.msg);
  }
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + what + ": " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read " + what + ": " + std::strerror(errno));
  return text.str();
}

}  // namespace reorient
