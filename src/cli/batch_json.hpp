#pragma once
// A batch of trials as `reorient trials --json` prints it, and the per-trial results a part of a sharded
// batch carries so that `reorient merge` can put the whole batch back together (docs/trials.md).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reorient/trials/batch.hpp"

namespace reorient::cli {

/// The batch's JSON object: counts, statistics, its scenario's settings, the per-hall counts (for at most
/// 50 halls); `as_part` (a `--shard K/N` run) adds "shard" {index, count, batch_trials, seed} and
/// "trial_results", what merging needs.
nlohmann::json batch_json(const trials::BatchStats& s, bool as_part = false);

/// The parts of one sharded batch (each the JSON of a `reorient trials --shard K/N --json` run, named by
/// `sources[i]` in messages) merged into the statistics of the whole batch, wall time summed. Throws
/// InputError naming the file and the problem when a part is malformed, belongs to another batch, or
/// when the parts are not every K of 0 … N−1 exactly once.
/// The JSON value in file `path`; InputError naming the file when it cannot be opened or is not JSON.
nlohmann::json read_json_file(const std::string& path);

trials::BatchStats merge_parts(const std::vector<nlohmann::json>& parts, const std::vector<std::string>& sources);

}  // namespace reorient::cli
