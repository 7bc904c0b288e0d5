// YamlFields: typed optional keys, unknown keys and bad values reported with file:line:column.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "reorient/config/yaml_fields.hpp"
#include "reorient/error.hpp"

using Catch::Matchers::Contains;
using reorient::InputError;
using reorient::YamlFields;

namespace {

enum class Colour { red, green };

struct Values {
  double d{1.5};
  int i{7};
  bool b{false};
  std::string s{"x"};
  std::uint32_t u32{3};
  std::size_t sz{4};
  std::array<double, 2> xy{{0, 0}};
  Colour c{Colour::red};
  double depth{2};
};

Values read(const std::string& text) {
  Values v;
  const YAML::Node root = YAML::Load(text);
  YamlFields f(root, "test.yaml");
  f.get("d", v.d).get("i", v.i).get("b", v.b).get("s", v.s).get("u32", v.u32).get("sz", v.sz).get("xy", v.xy);
  f.get_enum("c", v.c, {{"red", Colour::red}, {"green", Colour::green}});
  f.sub("nested").get_allow_infinite("depth", v.depth);
  f.finish();
  return v;
}

std::string error_of(const std::string& text) {
  try {
    read(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("YamlFields reads every supported type", "[config][yaml_fields]") {
  const Values v = read(
      "d: -2.5e-3\ni: -12\nb: true\ns: hello\nu32: 4294967295\nsz: 18446744073709551615\nxy: [1, -2.25]\n"
      "c: green\nnested:\n  depth: .inf\n");
  CHECK(v.d == -2.5e-3);
  CHECK(v.i == -12);
  CHECK(v.b);
  CHECK(v.s == "hello");
  CHECK(v.u32 == 4294967295u);
  CHECK(v.sz == std::numeric_limits<std::size_t>::max());
  CHECK(v.xy[0] == 1.0);
  CHECK(v.xy[1] == -2.25);
  CHECK(v.c == Colour::green);
  CHECK(v.depth == std::numeric_limits<double>::infinity());
}

TEST_CASE("YamlFields keeps defaults for absent keys and empty documents", "[config][yaml_fields]") {
  for (const char* text : {"", "{}", "nested: {}", "nested:"}) {
    const Values v = read(text);
    CHECK(v.d == 1.5);
    CHECK(v.i == 7);
    CHECK(v.s == "x");
    CHECK(v.c == Colour::red);
    CHECK(v.depth == 2);
  }
}

TEST_CASE("YamlFields names an unknown key with its line and column", "[config][yaml_fields]") {
  const std::string e = error_of("d: 1\nnested:\n  depht: 3\n");
  CHECK_THAT(e, Contains("test.yaml:3:3: nested.depht: unknown key"));
  CHECK_THAT(e, Contains("'depth'"));
  CHECK_THAT(error_of("d: 1\n\ncolour: red\n"), Contains("test.yaml:3:1: colour: unknown key"));
}

TEST_CASE("YamlFields rejects wrong types with the offending text", "[config][yaml_fields]") {
  CHECK_THAT(error_of("i: 1.5\n"), Contains("test.yaml:1:4: i: expected an integer, got '1.5'"));
  CHECK_THAT(error_of("d: fast\n"), Contains("test.yaml:1:4: d: expected a number, got 'fast'"));
  CHECK_THAT(error_of("d: \"0.5\"\n"), Contains("d: expected a number, got '0.5'"));
  CHECK_THAT(error_of("d: [1]\n"), Contains("d: expected a number, got a sequence"));
  CHECK_THAT(error_of("d:\n"), Contains("d: expected a number, got no value"));
  CHECK_THAT(error_of("b: yes\n"), Contains("b: expected true or false, got 'yes'"));
  CHECK_THAT(error_of("s: {a: 1}\n"), Contains("s: expected a string, got a mapping"));
  CHECK_THAT(error_of("xy: [1, 2, 3]\n"), Contains("xy: expected a sequence of 2 items, got 3 items"));
  CHECK_THAT(error_of("xy: [1, a]\n"), Contains("xy[1]: expected a number, got 'a'"));
  CHECK_THAT(error_of("nested: 3\n"), Contains("test.yaml:1:9: nested: expected a mapping, got a scalar '3'"));
  CHECK_THAT(error_of("c: blue\n"), Contains("c: unknown value (allowed: red, green), got 'blue'"));
}

TEST_CASE("YamlFields rejects NaN and infinity", "[config][yaml_fields]") {
  CHECK_THAT(error_of("d: .nan\n"), Contains("test.yaml:1:4: d: expected a finite number, got '.nan'"));
  CHECK_THAT(error_of("d: -.inf\n"), Contains("d: expected a finite number, got '-.inf'"));
  CHECK_THAT(error_of("d: nan\n"), Contains("d: expected a finite number, got 'nan'"));
  CHECK_THAT(error_of("d: 1e999\n"), Contains("d: number out of range, got '1e999'"));
  CHECK_THAT(error_of("nested:\n  depth: .NaN\n"),
             Contains("test.yaml:2:10: nested.depth: expected a finite number, got '.NaN'"));
}

TEST_CASE("YamlFields range-checks integers", "[config][yaml_fields]") {
  CHECK_THAT(error_of("u32: -1\n"), Contains("u32: expected a non-negative integer, got '-1'"));
  CHECK_THAT(error_of("sz: -0\n"), Contains("sz: expected a non-negative integer, got '-0'"));
  CHECK_THAT(error_of("u32: 4294967296\n"), Contains("u32: integer out of range [0, 4294967295], got '4294967296'"));
  CHECK_THAT(error_of("i: 2147483648\n"), Contains("i: integer out of range"));
  CHECK_THAT(error_of("i: 0x10\n"), Contains("i: expected an integer, got '0x10'"));
}

TEST_CASE("YamlFields rejects duplicate keys and non-mapping documents", "[config][yaml_fields]") {
  CHECK_THAT(error_of("d: 1\nd: 2\n"), Contains("test.yaml:2:1: d: duplicate key (first at test.yaml:1:1)"));
  CHECK_THAT(error_of("- 1\n- 2\n"), Contains("test.yaml:1:1: document: expected a mapping, got a sequence"));
}
