#pragma once
/// @file
/// YamlFields: strict, typed reading of one YAML mapping, for every configuration and scenario loader.
///
/// A loader names each key it understands; whatever is left in the mapping at finish() is a typo or a
/// key from another version, and a robot silently running on a default it was told to override is worse
/// than a refused file. So:
///
/// * `get(key, value)` reads an optional key: absent leaves `value` untouched (the caller's default),
///   present must convert exactly — an integer for an int (no `1.5`, no `0x10`), a number for a double
///   (no quoted `"0.5"`), `true`/`false` for a bool, a number ≥ 0 for unsigned types, in range.
/// * `.nan` and `.inf` are valid YAML floats but never a valid parameter; they are rejected unless
///   `get_allow_infinite()` is used for a parameter whose documented domain includes ±∞ (NaN never).
/// * `sub(key)` reads a nested mapping (absent = empty: every key keeps its default).
/// * `finish()` on the root checks the whole tree: the first key nobody asked for throws.
///
/// Every error is a reorient::InputError "source:line:column: key.path: what, got 'text'" (1-based
/// line and column; yaml-cpp's marks are 0-based).
///
/// @code
///   const YAML::Node root = YAML::Load(text);
///   YamlFields f(root, "robot.yaml");
///   f.get("radius", params.radius).get("rows", params.rows);
///   f.sub("motion").get_enum("model", params.model, {{"about_camera", Model::a}, {"static_noise", Model::s}});
///   f.finish();
/// @endcode

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace reorient {

class YamlFields {
 public:
  /// `map` must be a mapping, or null/undefined (an empty document or an absent section: no keys).
  /// `source` names the file (or "<string>") in messages; `path` is this mapping's dotted key path
  /// ("" at the document root). Throws InputError when `map` is a scalar or a sequence, when a key is not
  /// a scalar, or when a key appears twice (yaml-cpp would silently keep the first). Without `positions`
  /// messages name the source alone, for text nobody wrote as a file (a command-line setting).
  YamlFields(const YAML::Node& map, std::string source, std::string path = "", bool positions = true);

  /// Reads `key` into `value` if present. T: bool, std::string, any integer type (range-checked), float or
  /// double (finite), std::array<U, N> of those (a YAML sequence of exactly N items).
  template <class T>
  YamlFields& get(const char* key, T& value) {
    if (const YAML::Node* node = find(key)) value = read<T>(*node, key_path(key));
    return *this;
  }

  /// As get() for a double whose domain includes ±∞ (`.inf`, `-.inf`); `.nan` is still rejected.
  YamlFields& get_allow_infinite(const char* key, double& value);

  /// Reads `key` as one of the names in `names` (case-sensitive); anything else throws, listing them.
  /// `names`: any range of std::pair<const char*, E> (e.g. a std::array), or a braced list.
  template <class E, class Names>
  YamlFields& get_enum(const char* key, E& value, const Names& names) {
    if (const YAML::Node* node = find(key)) value = read_enum<E>(*node, key_path(key), names);
    return *this;
  }

  /// Reads `key`, a YAML sequence of any length (possibly empty), as names in `names` (see get_enum).
  template <class E, class Names>
  YamlFields& get_enum_list(const char* key, std::vector<E>& values, const Names& names) {
    const YAML::Node* node = find(key);
    if (!node) return *this;
    if (!node->IsSequence()) fail(*node, key_path(key), "expected a sequence", node->IsScalar() ? node->Scalar() : "");
    values.clear();
    std::size_t i = 0;
    for (const YAML::Node& item : *node)
      values.push_back(read_enum<E>(item, key_path(key) + "[" + std::to_string(i++) + "]", names));
    return *this;
  }
  template <class E>
  YamlFields& get_enum(const char* key, E& value, std::initializer_list<std::pair<const char*, E>> names) {
    return get_enum<E, std::initializer_list<std::pair<const char*, E>>>(key, value, names);
  }

  /// Whether `key` is present as the scalar `false` (a component switched off); such a key counts as read.
  bool is_false(const char* key);

  /// The nested mapping at `key`; absent or null gives an empty mapping. The root's finish() checks it.
  YamlFields sub(const char* key);

  /// Throws InputError naming the first key (here, then in nested mappings obtained through sub()) that
  /// no get/get_enum/sub asked for, with its line and column and the keys that are known there.
  /// Idempotent; call it once after all reads.
  void finish() const;

  /// Whether `key` is present (and marks it as known).
  bool has(const char* key);

  /// The source name and this mapping's key path, as given.
  const std::string& source() const;
  const std::string& path() const;

  /// Throws InputError "source:line:column: path: what, got 'text'" at `node`'s position.
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what,
                         const std::string& text) const;

 private:
  struct State;

  explicit YamlFields(std::shared_ptr<State> state) : state_(std::move(state)) {}

  /// The value at `key`, or nullptr when absent; records `key` as known.
  const YAML::Node* find(const char* key);
  std::string key_path(const char* key) const;
  /// "source:line:column" of `mark` (the source alone without positions or a mark).
  std::string at(const YAML::Mark& mark) const;

  // Scalar conversions, each throwing through fail() with the node's text.
  double read_double(const YAML::Node& node, const std::string& path, bool allow_infinite) const;
  long long read_signed(const YAML::Node& node, const std::string& path, long long lo, long long hi) const;
  unsigned long long read_unsigned(const YAML::Node& node, const std::string& path, unsigned long long hi) const;
  bool read_bool(const YAML::Node& node, const std::string& path) const;
  std::string read_string(const YAML::Node& node, const std::string& path) const;
  std::vector<YAML::Node> read_sequence(const YAML::Node& node, const std::string& path, std::size_t size) const;

  template <class E, class Names>
  E read_enum(const YAML::Node& node, const std::string& path, const Names& names) const {
    const std::string text = read<std::string>(node, path);
    std::string allowed;
    for (const auto& [name, e] : names) {
      if (text == name) return e;
      allowed += allowed.empty() ? std::string(name) : std::string(", ") + name;
    }
    fail(node, path, "unknown value (allowed: " + allowed + ")", text);
  }

  template <class T>
  struct is_std_array : std::false_type {};
  template <class U, std::size_t N>
  struct is_std_array<std::array<U, N>> : std::true_type {};

  template <class T>
  T read(const YAML::Node& node, const std::string& path) const {
    if constexpr (std::is_same_v<T, bool>) {
      return read_bool(node, path);
    } else if constexpr (std::is_same_v<T, std::string>) {
      return read_string(node, path);
    } else if constexpr (std::is_floating_point_v<T>) {
      static_assert(std::numeric_limits<T>::digits <= std::numeric_limits<double>::digits,
                    "YamlFields reads floating-point values through double");
      const double v = read_double(node, path, false);
      if (v > double(std::numeric_limits<T>::max()) || v < double(std::numeric_limits<T>::lowest()))
        fail(node, path, "number out of range", node.Scalar());
      return static_cast<T>(v);
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      static_assert(sizeof(T) <= sizeof(long long));
      return static_cast<T>(
          read_signed(node, path, std::numeric_limits<T>::min(), std::numeric_limits<T>::max()));
    } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
      static_assert(sizeof(T) <= sizeof(unsigned long long));
      return static_cast<T>(read_unsigned(node, path, std::numeric_limits<T>::max()));
    } else if constexpr (is_std_array<T>::value) {
      T out{};
      const std::vector<YAML::Node> items = read_sequence(node, path, out.size());
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = read<typename T::value_type>(items[i], path + "[" + std::to_string(i) + "]");
      return out;
    } else {
      static_assert(!sizeof(T), "YamlFields::get: unsupported type");
    }
  }

  std::shared_ptr<State> state_;
};

/// The YAML document in `text`; InputError "source:line:column: malformed YAML: …" when it does not parse.
YAML::Node parse_yaml_document(const std::string& text, const std::string& source);

/// The whole file at `path`; InputError "path: cannot open <what>: <reason>" when it cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace reorient
