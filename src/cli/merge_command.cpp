// `reorient merge PART.json...`: the parts of a sharded batch (`reorient trials --shard K/N --json`)
// combined into the JSON one unsharded run prints (docs/trials.md).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/batch_json.hpp"
#include "cli/commands.hpp"
#include "reorient/error.hpp"

namespace reorient::cli {

std::function<int()> add_merge_command(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the --json outputs of `reorient trials --shard K/N` (every K of 0 ... N-1 once) into the "
               "JSON the whole batch prints (docs/trials.md)");
  cmd->add_option("parts", *files, "The parts' JSON files")->required();
  return [files]() {
    std::vector<nlohmann::json> parts;
    for (const std::string& f : *files) parts.push_back(read_json_file(f));
    std::cout << batch_json(merge_parts(parts, *files)).dump() << "\n";
    return static_cast<int>(kOk);
  };
}

}  // namespace reorient::cli
