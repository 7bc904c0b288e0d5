#pragma once
/// @file
/// Scenario files: a YAML file names a built-in scenario to start from and overrides its fields by
/// name (docs/trials.md lists the keys).

#include <string>

#include "reorient/trials/scenario.hpp"

namespace reorient::trials {

/// A scenario from a YAML file: `base:` names a built-in scenario to start from (default
/// wrong-side-head), every other key overrides the field of that name (docs/trials.md lists them).
/// InputError naming the file, line and key for unknown keys, bad types and bad values.
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source);

/// A built-in name or, when `name_or_file` ends in .yaml / .yml, the file.
Scenario resolve_scenario(const std::string& name_or_file);

}  // namespace reorient::trials
