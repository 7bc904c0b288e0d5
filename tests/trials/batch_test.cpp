// The batch statistics of tally() over any list of trial results: the time to a right first command and
// the mean times to a first flip and a first purge, computed here again from their definitions.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "reorient/trials/batch.hpp"

using namespace reorient;
using namespace reorient::trials;

namespace {

/// A trial result as run_trial makes them: a time exactly when there is a command, a wrong command
/// only when there is one. Times are frame times at 10 Hz.
TrialResult random_result(std::uint64_t seed) {
  TrialResult r;
  r.seed = seed;
  r.first_command =
      *rc::gen::element(ReorientationCommand::none, ReorientationCommand::flip, ReorientationCommand::purge);
  if (r.first_command != ReorientationCommand::none) {
    r.time_to_command_s = *rc::gen::inRange(0, 2000) / 10.0;
    r.wrong_command = *rc::gen::arbitrary<bool>();
  }
  r.correct = !r.wrong_command && *rc::gen::arbitrary<bool>();
  r.failed = r.first_command == ReorientationCommand::none && !r.correct;
  r.final_pose_error_m = *rc::gen::inRange(0, 500) / 100.0;
  r.room = "generated 1";
  return r;
}

/// Nearest-rank statistics of a sample, as Summary documents them.
struct Expected {
  std::optional<double> median, p90, max, min;
};

Expected summary_of(std::vector<double> v) {
  Expected e;
  if (v.empty()) return e;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  e.median = n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
  e.p90 = v[(9 * n + 9) / 10 - 1];  // ⌈0.9 n⌉ − 1 in whole numbers
  e.max = v.back();
  e.min = v.front();
  return e;
}

std::optional<double> mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double sum = 0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

bool close(const std::optional<double>& a, const std::optional<double>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || std::abs(*a - *b) <= 1e-9 * std::max(1.0, std::abs(*b));
}

}  // namespace

TEST_CASE("tally's command times are those of their definitions over any results", "[trials][batch][property]") {
  rc::prop("time to a right command, mean flip and purge times", [] {
    const int n = *rc::gen::inRange(0, 60);
    std::vector<TrialResult> results;
    // Seeds in any order (tally sorts the results by them).
    for (int i = 0; i < n; ++i) results.push_back(random_result(*rc::gen::inRange<std::uint64_t>(0, 1000)));
    std::vector<double> right, flips, purges;
    for (const TrialResult& r : results) {
      if (!r.time_to_command_s) continue;
      if (!r.wrong_command) right.push_back(*r.time_to_command_s);
      (r.first_command == ReorientationCommand::flip ? flips : purges).push_back(*r.time_to_command_s);
    }
    const BatchStats b = tally(BatchStats{}, results);
    const Expected e = summary_of(right);
    RC_ASSERT(b.time_to_correct_command_s.median == e.median);
    RC_ASSERT(b.time_to_correct_command_s.p90 == e.p90);
    RC_ASSERT(b.time_to_correct_command_s.max == e.max);
    RC_ASSERT(b.time_to_correct_command_s.min == e.min);
    RC_ASSERT(close(b.flip_time_mean_s, mean_of(flips)));
    RC_ASSERT(close(b.purge_time_mean_s, mean_of(purges)));
    RC_ASSERT(b.flip_time_mean_s.has_value() == (b.flip > 0));
    RC_ASSERT(b.purge_time_mean_s.has_value() == (b.purge > 0));
    // A right command is a command: never more of them, and never a later one than the latest command.
    RC_ASSERT(right.size() <= static_cast<std::size_t>(b.flip + b.purge));
    if (b.time_to_correct_command_s.max) RC_ASSERT(*b.time_to_correct_command_s.max <= *b.time_to_command_s.max);
  });
}

TEST_CASE("Without flips or purges their mean times are absent, without right commands their times too",
          "[trials][batch]") {
  std::vector<TrialResult> results(3);
  for (std::size_t i = 0; i < results.size(); ++i) results[i].seed = i;
  const BatchStats none = tally(BatchStats{}, results);
  CHECK(none.none == 3);
  CHECK_FALSE(none.flip_time_mean_s);
  CHECK_FALSE(none.purge_time_mean_s);
  CHECK_FALSE(none.time_to_correct_command_s.median);

  results[0].first_command = ReorientationCommand::flip;
  results[0].time_to_command_s = 2.0;
  results[0].wrong_command = true;
  results[1].first_command = ReorientationCommand::flip;
  results[1].time_to_command_s = 3.0;
  results[1].wrong_command = true;
  const BatchStats wrong = tally(BatchStats{}, results);
  CHECK(wrong.flip_time_mean_s == 2.5);
  CHECK_FALSE(wrong.purge_time_mean_s);
  CHECK(wrong.time_to_command_s.median == 2.5);
  CHECK_FALSE(wrong.time_to_correct_command_s.median);  // every command was wrong

  results[2].first_command = ReorientationCommand::purge;
  results[2].time_to_command_s = 7.0;
  const BatchStats purge = tally(BatchStats{}, results);
  CHECK(purge.purge_time_mean_s == 7.0);
  CHECK(purge.flip_time_mean_s == 2.5);
  CHECK(purge.time_to_correct_command_s.median == 7.0);
  CHECK(purge.time_to_correct_command_s.max == 7.0);
  CHECK(purge.time_to_command_s.max == 7.0);
  // same_outcome sees the new statistics.
  CHECK_FALSE(purge.same_outcome(wrong));
  BatchStats other = purge;
  other.purge_time_mean_s = 7.5;
  CHECK_FALSE(purge.same_outcome(other));
  other = purge;
  other.time_to_correct_command_s.median = 1.0;
  CHECK_FALSE(purge.same_outcome(other));
  CHECK(purge.same_outcome(tally(BatchStats{}, results)));
}
