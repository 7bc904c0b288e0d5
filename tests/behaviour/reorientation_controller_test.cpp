// The reorientation behaviour (thesis §3.3, §3.6–3.7, §4.3): flip/purge rules, cooldown and hysteresis,
// training pauses, injection gates, parameter checks.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "reorient/behaviour/injection_gates.hpp"
#include "reorient/behaviour/reorientation_controller.hpp"
#include "reorient/error.hpp"
#include "reorient/features/symmetry_breaking_feature.hpp"

using namespace reorient;
using Catch::Contains;

namespace {

using Controller = ReorientationController<double>;
using Input = ReorientationInput<double>;
using Command = ReorientationCommand;

constexpr double kDt = 1.0 / 30.0;

SymmetryEvidence<double> evidence(std::vector<double> c, bool available = true) {
  SymmetryEvidence<double> e(static_cast<int>(c.size()));
  e.confidence = std::move(c);
  e.available = available;
  return e;
}

Input input(SymmetryEvidence<double> e, double t) {
  Input in;
  in.evidence = std::move(e);
  in.time = t;
  return in;
}

/// A view confidence as the feature keeps it (moving average over `window` cycles of raw fractions,
/// reset() to zeros, §3.6.1), expressed about the current estimate. The world: the robot is really at the
/// `truth`-th twin of the estimate it started with; `estimate` is which twin the belief is on now. A flip
/// applied by the caller moves `estimate`; the evidence is therefore always in the frame of the current
/// estimate (the frame semantics of the controller).
struct SimulatedRoom {
  int n, truth, estimate{0}, window{10};
  std::vector<std::vector<double>> history;
  std::size_t head{0};
  std::mt19937 rng{7};

  SimulatedRoom(int order, int true_twin) : n(order), truth(true_twin) { reset(); }

  void reset() { history.assign(static_cast<std::size_t>(window), std::vector<double>(static_cast<std::size_t>(n), 0.0)); }

  /// One cycle: raw fractions with the true twin dominant (0.6–0.9), the rest spread over the others.
  SymmetryEvidence<double> update() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int rel = ((truth - estimate) % n + n) % n;
    std::vector<double> raw(static_cast<std::size_t>(n), 0.0);
    raw[static_cast<std::size_t>(rel)] = 0.6 + 0.3 * u(rng);
    const double rest = (1.0 - raw[static_cast<std::size_t>(rel)]) * u(rng);
    for (int m = 0; m < n; ++m)
      if (m != rel) raw[static_cast<std::size_t>(m)] = rest / double(n - 1) * u(rng);
    history[head] = raw;
    head = (head + 1) % history.size();
    SymmetryEvidence<double> view(n);
    for (int m = 0; m < n; ++m) {
      double s = 0;
      for (const auto& h : history) s += h[static_cast<std::size_t>(m)];
      view.confidence[static_cast<std::size_t>(m)] = s / double(window);
    }
    view.available = true;
    return combine(std::vector<SymmetryEvidence<double>>{view});  // the fused evidence, as the caller passes it
  }

  void apply(const ReorientationDecision& d) {
    if (d.command == Command::flip) estimate = (estimate + d.m) % n;
    if (d.reset_confidences) reset();
  }
};

struct Issued {
  int cycle;
  double time;
  Command command;
  int m;
};

}  // namespace

TEST_CASE("Wrong-side start flips once to reflection 1 after min_cycles and then stays", "[behaviour]") {
  Controller c(2);
  SimulatedRoom room(2, 1);
  std::vector<Issued> issued;
  for (int k = 0; k < 900; ++k) {  // 30 s
    Input in = input(room.update(), k * kDt);
    in.reset = k == 0;
    const auto d = c.step(in);
    if (d.command != Command::none) issued.push_back({k, in.time, d.command, d.m});
    room.apply(d);
  }
  REQUIRE(issued.size() == 1);
  CHECK(issued[0].command == Command::flip);
  CHECK(issued[0].m == 1);
  // The smoothed view confidence climbs from its reset over the averaging window (10 cycles); combine()
  // reads the part it has not assigned yet as "don't know", so the fused evidence crosses the flip
  // threshold part-way up, and the streak then needs min_cycles more.
  CHECK(issued[0].cycle >= c.params().min_cycles - 1);
  CHECK(issued[0].cycle <= c.params().min_cycles + 10);
  CHECK(room.estimate == room.truth);
}

TEST_CASE("A flip followed by a purge once the current view wins and twins keep weight", "[behaviour]") {
  // Fig. 3.23: the flip, then a purge of the particles left on the other twin.
  Controller c(2);
  SimulatedRoom room(2, 1);
  std::vector<Issued> issued;
  for (int k = 0; k < 900; ++k) {
    Input in = input(room.update(), k * kDt);
    in.twin_weight = 0.3;  // the belief keeps a cluster on the other twin until purged
    for (const auto& i : issued)
      if (i.command == Command::purge) in.twin_weight = 0.0;
    const auto d = c.step(in);
    if (d.command != Command::none) issued.push_back({k, in.time, d.command, d.m});
    room.apply(d);
  }
  REQUIRE(issued.size() == 2);
  CHECK(issued[0].command == Command::flip);
  CHECK(issued[0].m == 1);
  CHECK(issued[1].command == Command::purge);
  CHECK(issued[1].time - issued[0].time >= c.params().cooldown_s);
  CHECK(issued[1].time - issued[0].time < c.params().cooldown_s + 2 * kDt);  // due at once after the cooldown
}

TEST_CASE("Evidence that stays high for m after the flip does not flip back and forth", "[behaviour]") {
  // A caller that never resets (or a feature still reporting in the old frame): c_1 = 0.9 forever. Read
  // in the new frame it would ask to flip back; the controller takes it as stale and flips only once.
  Controller c(2);
  int flips = 0;
  for (int k = 0; k < 3000; ++k)
    if (c.step(input(evidence({0.1, 0.9}), k * kDt)).command == Command::flip) ++flips;
  CHECK(flips == 1);
  CHECK_FALSE(c.flip_armed());

  // One cycle without a flip condition (the reset taking effect) re-arms: fresh evidence can flip again.
  double t = 3000 * kDt;
  c.step(input(evidence({0.5, 0.5}), t));
  CHECK(c.flip_armed());
  int at = -1;
  for (int k = 1; k <= 20 && at < 0; ++k)
    if (c.step(input(evidence({0.1, 0.9}), t + k * kDt)).command == Command::flip) at = k;
  CHECK(at == c.params().min_cycles);
}

TEST_CASE("Closed loop never flips back and ends on the true twin", "[behaviour][property]") {
  rc::prop("for any n, true twin and noise: one flip iff the start was wrong, none after", [] {
    const int n = *rc::gen::inRange(2, 7);
    const int truth = *rc::gen::inRange(0, n);
    const auto seed = *rc::gen::arbitrary<std::uint32_t>();
    Controller c(n);
    SimulatedRoom room(n, truth);
    room.rng.seed(seed);
    int flips = 0;
    for (int k = 0; k < 600; ++k) {
      const auto d = c.step(input(room.update(), k * kDt));
      if (d.command == Command::flip) ++flips;
      RC_ASSERT(d.command != Command::purge);  // no twin weight given
      room.apply(d);
    }
    RC_ASSERT(flips == (truth == 0 ? 0 : 1));
    RC_ASSERT(room.estimate == truth);
  });
}

TEST_CASE("Correct start with noise never flips", "[behaviour][property]") {
  rc::prop("c_0 dominant plus spikes shorter than min_cycles: no false alarm", [] {
    const auto seed = *rc::gen::arbitrary<std::uint32_t>();
    const int n = *rc::gen::inRange(2, 7);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Controller c(n);
    int spike = 0;
    bool was_spike = false;
    for (int k = 0; k < 2000; ++k) {
      std::vector<double> conf(static_cast<std::size_t>(n));
      // Bursts are separated by at least one ordinary cycle.
      if (spike == 0 && !was_spike && u(rng) < 0.02) spike = 1 + static_cast<int>(u(rng) * (c.params().min_cycles - 1));
      const int wrong = 1 + static_cast<int>(u(rng) * (n - 1)) % (n - 1);
      double rest;
      was_spike = spike > 0;
      if (spike > 0) {  // a short burst where a twin wins (a reflection glimpsed)
        --spike;
        conf[static_cast<std::size_t>(wrong)] = 0.8 + 0.2 * u(rng);
        rest = 1.0 - conf[static_cast<std::size_t>(wrong)];
        conf[0] = rest;
      } else {
        conf[0] = 0.45 + 0.55 * u(rng);
        rest = 1.0 - conf[0];
        for (int m = 1; m < n; ++m) conf[static_cast<std::size_t>(m)] = rest / double(n - 1);
      }
      const bool available = u(rng) < 0.9;
      const auto d = c.step(input(evidence(conf, available), k * kDt));
      RC_ASSERT(d.command != Command::flip);
    }
  });
}

TEST_CASE("Purge needs twin weight and a winning current view for min_cycles", "[behaviour]") {
  Controller c(2);
  const auto& p = c.params();
  // No twin weight: nothing to purge.
  for (int k = 0; k < 100; ++k) CHECK(c.step(input(evidence({0.9, 0.1}), k * kDt)).command == Command::none);
  // Twin weight at the limit is not enough either.
  for (int k = 100; k < 200; ++k) {
    Input in = input(evidence({0.9, 0.1}), k * kDt);
    in.twin_weight = p.purge_min_twin_weight;
    CHECK(c.step(in).command == Command::none);
  }
  // Twin weight present: purge after min_cycles, with the confidence reset.
  int at = -1;
  for (int k = 0; k < 50 && at < 0; ++k) {
    Input in = input(evidence({0.9, 0.1}), (200 + k) * kDt);
    in.twin_weight = 0.2;
    const auto d = c.step(in);
    if (d.command == Command::purge) {
      at = k;
      CHECK(d.reset_confidences);
      CHECK(d.m == 0);
    }
  }
  CHECK(at == p.min_cycles - 1);
  // c_0 above the threshold but within the margin of a twin (n = 3, unnormalised): no purge.
  Controller three(3);
  for (int k = 0; k < 100; ++k) {
    Input in = input(evidence({0.75, 0.6, 0.0}), k * kDt);
    in.twin_weight = 0.5;
    CHECK(three.step(in).command == Command::none);
  }
}

TEST_CASE("Cooldown holds back the next command and it comes right after", "[behaviour]") {
  ReorientationControllerParams<double> p;
  p.cooldown_s = 2.0;
  p.min_cycles = 3;
  Controller c(2, p);
  std::vector<Issued> issued;
  for (int k = 0; k < 300; ++k) {
    Input in = input(evidence(k % 2 == 0 && k < 10 ? std::vector<double>{0.5, 0.5} : std::vector<double>{0.1, 0.9}),
                     k * kDt);
    // After the flip, the evidence says "current pose right" with twins still weighted: purge wanted at once.
    if (!issued.empty()) in.evidence = evidence({0.95, 0.05}), in.twin_weight = 0.4;
    const auto d = c.step(in);
    if (d.command != Command::none) issued.push_back({k, in.time, d.command, d.m});
  }
  REQUIRE(issued.size() >= 2);
  CHECK(issued[0].command == Command::flip);
  CHECK(issued[1].command == Command::purge);
  CHECK(issued[1].time - issued[0].time >= p.cooldown_s);
  CHECK(issued[1].time - issued[0].time < p.cooldown_s + 2 * kDt);
  for (std::size_t i = 1; i < issued.size(); ++i) CHECK(issued[i].time - issued[i - 1].time >= p.cooldown_s);
}

TEST_CASE("The silence bound only adds training pauses and never changes a command", "[behaviour][property]") {
  rc::prop("with it, the same inputs give the same commands and train in a subset of the cycles", [] {
    const int n = *rc::gen::inRange(2, 7);
    ReorientationControllerParams<double> p;
    p.min_cycles = *rc::gen::inRange(1, 12);
    p.ambiguity_pause.emplace();
    Controller plain(n, p);
    p.ambiguity_pause->silence = SilenceParams<double>{*rc::gen::inRange(0, 30) * 0.1};
    Controller bounded(n, p);
    std::mt19937 rng(*rc::gen::arbitrary<std::uint32_t>());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double t = 0;
    int fewer = 0;
    for (int k = 0; k < 1500; ++k) {
      t += 0.2 * u(rng);
      std::vector<double> conf(static_cast<std::size_t>(n));
      for (auto& v : conf) v = u(rng);
      Input in = input(evidence(conf, u(rng) < 0.7), t);
      in.reset = u(rng) < 0.01;
      in.twin_weight = u(rng);
      in.cluster_weight = 0.5 + 0.5 * u(rng);
      in.cluster_spread = 0.4 * u(rng);
      const auto a = bounded.step(in), b = plain.step(in);
      RC_ASSERT(a.command == b.command);
      RC_ASSERT(a.m == b.m);
      RC_ASSERT(!a.train_background || b.train_background);
      if (b.train_background && !a.train_background) {
        RC_ASSERT(a.pause == TrainingPause::ambiguous);
        ++fewer;
      }
    }
    RC_TAG(fewer > 0 ? "more pauses" : "no difference");
  });
}

TEST_CASE("Any evidence sequence gives at most one command per cooldown window", "[behaviour][property]") {
  rc::prop("commands are at least cooldown_s apart and each resets the confidences", [] {
    const int n = *rc::gen::inRange(1, 7);
    ReorientationControllerParams<double> p;
    p.min_cycles = *rc::gen::inRange(1, 12);
    p.cooldown_s = *rc::gen::inRange(0, 50) * 0.1;
    if (*rc::gen::arbitrary<bool>()) p.streaks_through_silence.emplace();
    const auto seed = *rc::gen::arbitrary<std::uint32_t>();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Controller c(n, p), twin(n, p);
    double t = 0, last = -1e9;
    for (int k = 0; k < 1500; ++k) {
      t += u(rng) < 0.1 ? 0.0 : 0.2 * u(rng);
      std::vector<double> conf(static_cast<std::size_t>(n));
      for (auto& v : conf) v = u(rng) < 0.3 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
      Input in = input(evidence(conf, u(rng) < 0.8), t);
      in.fallen = u(rng) < 0.05;
      in.penalised = u(rng) < 0.05;
      in.reset = u(rng) < 0.01;
      in.twin_weight = u(rng);
      in.cluster_weight = u(rng);
      in.cluster_spread = u(rng);
      const auto d = c.step(in);
      const auto d2 = twin.step(in);  // determinism: same inputs, same decisions
      RC_ASSERT(d.command == d2.command);
      RC_ASSERT(d.m == d2.m);
      RC_ASSERT(d.train_background == d2.train_background);
      if (d.command != Command::none) {
        RC_ASSERT(t - last >= p.cooldown_s);
        RC_ASSERT(d.reset_confidences);
        RC_ASSERT(!in.fallen && !in.penalised && in.evidence.available);
        last = t;
      }
      if (d.command == Command::flip) RC_ASSERT(d.m >= 1 && d.m < n);
      else RC_ASSERT(d.m == 0);
      RC_ASSERT(d.train_background == (d.pause == TrainingPause::none));
    }
  });
}

TEST_CASE("With streaks through silence, spells of evidence shorter than min_cycles add up to a command",
          "[behaviour]") {
  ReorientationControllerParams<double> p;
  REQUIRE(p.min_cycles == 10);
  Controller rule2(2, p);
  p.streaks_through_silence.emplace();
  Controller patient(2, p);
  double t = 0;
  std::vector<Command> issued_rule2, issued_patient;
  const auto cycle = [&](std::vector<double> c, bool available) {
    Input in = input(evidence(std::move(c), available), t += kDt);
    in.twin_weight = 0.3;  // something to purge
    const auto a = rule2.step(in), b = patient.step(in);
    if (a.command != Command::none) issued_rule2.push_back(a.command);
    if (b.command != Command::none) issued_patient.push_back(b.command);
    return b;
  };
  // Spells of 7 cycles for the twin, 40 silent cycles between them (the kidnapped robot's gate).
  for (int k = 0; k < 7; ++k) cycle({0.05, 0.95}, true);
  for (int k = 0; k < 40; ++k) CHECK(cycle({0.5, 0.5}, false).command == Command::none);  // never on silence
  CHECK(patient.flip_streak() == 7);
  CHECK(rule2.flip_streak() == 0);
  for (int k = 0; k < 2; ++k) cycle({0.05, 0.95}, true);
  CHECK(issued_patient.empty());
  const auto d = cycle({0.05, 0.95}, true);  // the tenth cycle of evidence
  CHECK(d.command == Command::flip);
  CHECK(d.m == 1);
  CHECK(issued_rule2.empty());
  // Evidence without the condition ends a streak; silence does not.
  t += p.cooldown_s;
  for (int k = 0; k < 5; ++k) cycle({0.95, 0.05}, true);
  cycle({0.5, 0.5}, true);
  CHECK(patient.purge_streak() == 0);
  for (int k = 0; k < 5; ++k) cycle({0.95, 0.05}, true);
  for (int k = 0; k < 5; ++k) cycle({0.5, 0.5}, false);
  CHECK(patient.purge_streak() == 5);
  // A fall clears the streaks as in rule 1.
  Input fallen = input(evidence({0.95, 0.05}), t += kDt);
  fallen.twin_weight = 0.3;
  fallen.fallen = true;
  patient.step(fallen);
  CHECK(patient.purge_streak() == 0);
}

TEST_CASE("With the thesis training policy ambiguous evidence does not pause training", "[behaviour]") {
  ReorientationControllerParams<double> p;
  REQUIRE_FALSE(p.ambiguity_pause);  // absent by default: the thesis trains whenever localized
  Controller c(2, p);
  Input in = input(evidence({0.1, 0.9}), 0.1);  // the evidence says the estimate is on the twin
  in.cluster_weight = 0.8;
  in.cluster_spread = 0.1;
  const auto d = c.step(in);
  CHECK(d.train_background);
  CHECK(d.pause == TrainingPause::none);
  in.time = 0.2;
  in.fallen = true;  // the other pauses still hold
  CHECK(c.step(in).pause == TrainingPause::fallen);
}

TEST_CASE("With the silence bound silent evidence trains only shortly after a verdict", "[behaviour]") {
  ReorientationControllerParams<double> p;
  p.ambiguity_pause.emplace();
  p.ambiguity_pause->silence = SilenceParams<double>{0.5};
  Controller c(2, p);
  double t = 0;
  const auto step = [&](std::vector<double> conf, bool available, bool reset = false) {
    Input in = input(evidence(std::move(conf), available), t);
    in.cluster_weight = 0.8;
    in.cluster_spread = 0.1;
    in.reset = reset;
    t += 0.1;
    return c.step(in);
  };
  // No verdict yet: silent evidence does not train (the model bootstraps on a trusted pose instead).
  for (int k = 0; k < 20; ++k) CHECK(step({0.5, 0.5}, false).pause == TrainingPause::ambiguous);
  CHECK(step({0.9, 0.1}, true).train_background);  // a verdict for the pose, at t = 2.0 s
  for (int k = 1; k <= 4; ++k) CHECK(step({0.5, 0.5}, false).train_background);  // 0.1–0.4 s after it
  step({0.5, 0.5}, false);                 // 0.5 s: the bound itself, either way in floating point
  const auto d = step({0.5, 0.5}, false);  // 0.6 s after it: the verdict has expired
  CHECK_FALSE(d.train_background);
  CHECK(d.pause == TrainingPause::ambiguous);
  CHECK(step({0.9, 0.1}, true).train_background);  // a fresh verdict trains again
  // A localization reset forgets the verdict: after the settle time, silent evidence still waits.
  step({0.5, 0.5}, false, true);
  t += p.settle_s;
  CHECK(step({0.5, 0.5}, false).pause == TrainingPause::ambiguous);
  CHECK(step({0.9, 0.1}, true).train_background);
  CHECK_THROWS_WITH(SilenceParams<double>{-1.0}.validate(), Contains("after_s"));
  CHECK_THROWS_WITH(SilenceParams<double>{std::nan("")}.validate(), Contains("after_s"));
}

TEST_CASE("Training is paused in each pause condition and runs when the pose is trusted", "[behaviour]") {
  const auto trusted = [](double t) {
    Input in = input(evidence({0.9, 0.1}), t);
    in.cluster_weight = 0.8;
    in.cluster_spread = 0.1;
    return in;
  };
  ReorientationControllerParams<double> with_pause;
  with_pause.ambiguity_pause.emplace();  // the `ambiguous` condition exists only with the component
  Controller c(2, with_pause);
  const auto& p = c.params();
  double t = 0;
  const auto step = [&](Input in) {
    in.time = (t += kDt);
    return c.step(in);
  };
  auto d = step(trusted(0));
  CHECK(d.train_background);
  CHECK(d.pause == TrainingPause::none);

  Input in = trusted(0);
  in.fallen = true;
  CHECK(step(in).pause == TrainingPause::fallen);
  in = trusted(0);
  in.penalised = true;
  CHECK(step(in).pause == TrainingPause::penalised);
  in = trusted(0);
  in.cluster_weight = p.min_cluster_weight - 0.01;
  CHECK(step(in).pause == TrainingPause::poor_localization);
  in = trusted(0);
  in.cluster_spread = p.max_cluster_spread + 0.01;
  CHECK(step(in).pause == TrainingPause::poor_localization);
  in = trusted(0);
  in.evidence = evidence({0.55, 0.45});  // current pose not clearly the most confident
  CHECK(step(in).pause == TrainingPause::ambiguous);
  in.evidence = evidence({0.0, 0.0});  // freshly reset view confidences
  CHECK(step(in).pause == TrainingPause::ambiguous);
  // Unavailable evidence right after evidence against the pose: that verdict still holds.
  in.evidence = evidence({0.5, 0.5}, false);
  CHECK(step(in).pause == TrainingPause::ambiguous);
  // ... until evidence for the pose arrives; then unavailable evidence trains again.
  in.evidence = evidence({0.9, 0.1});
  CHECK(step(in).train_background);
  in.evidence = evidence({0.5, 0.5}, false);
  CHECK(step(in).train_background);
  {
    // With no available evidence yet, training follows pose trust alone (the model must bootstrap).
    Controller fresh(2);
    Input u = trusted(0.1);
    u.evidence = evidence({0.5, 0.5}, false);
    CHECK(fresh.step(u).train_background);
  }

  // Within settle_s after a localization reset.
  in = trusted(0);
  in.reset = true;
  d = step(in);
  CHECK(d.pause == TrainingPause::settling);
  CHECK(d.reset_confidences);
  const double reset_at = t;
  while (t + kDt - reset_at < p.settle_s) CHECK(step(trusted(0)).pause == TrainingPause::settling);
  CHECK(step(trusted(0)).train_background);

  // Within settle_s after a command (a purge).
  int commands = 0;
  double command_at = 0;
  while (commands == 0) {
    in = trusted(0);
    in.twin_weight = 0.5;
    d = step(in);
    if (d.command == Command::purge) {
      ++commands;
      command_at = t;
      CHECK(d.pause == TrainingPause::settling);
    }
  }
  while (t + kDt - command_at < p.settle_s) CHECK(step(trusted(0)).pause == TrainingPause::settling);
  CHECK(step(trusted(0)).train_background);
}

TEST_CASE("Fallen or penalised robots and unavailable evidence issue no command", "[behaviour]") {
  Controller c(2);
  for (int k = 0; k < 100; ++k) {
    Input in = input(evidence({0.0, 1.0}), k * kDt);
    in.fallen = k % 2 == 0;
    in.penalised = k % 2 == 1;
    CHECK(c.step(in).command == Command::none);
  }
  for (int k = 100; k < 200; ++k) CHECK(c.step(input(evidence({0.0, 1.0}, false), k * kDt)).command == Command::none);
  // An interruption breaks the streak: min_cycles - 1 good cycles, a fall, min_cycles - 1 again: nothing.
  const int half = c.params().min_cycles - 1;
  double t = 200 * kDt;
  for (int rep = 0; rep < 5; ++rep) {
    for (int k = 0; k < half; ++k) CHECK(c.step(input(evidence({0.0, 1.0}), t += kDt)).command == Command::none);
    Input in = input(evidence({0.0, 1.0}), t += kDt);
    in.fallen = true;
    CHECK(c.step(in).command == Command::none);
  }
}

TEST_CASE("n = 6 flips to each twin m = 1 to 5", "[behaviour]") {
  for (int m = 1; m < 6; ++m) {
    Controller c(6);
    std::vector<double> conf(6, 0.02);
    conf[static_cast<std::size_t>(m)] = 0.9;
    int at = -1;
    ReorientationDecision flip;
    for (int k = 0; k < 50 && at < 0; ++k) {
      const auto d = c.step(input(evidence(conf), k * kDt));
      if (d.command != Command::none) {
        at = k;
        flip = d;
      }
    }
    CHECK(at == c.params().min_cycles - 1);
    CHECK(flip.command == Command::flip);
    CHECK(flip.m == m);
  }
}

TEST_CASE("The streak restarts when the winning twin changes", "[behaviour]") {
  Controller c(3);
  double t = 0;
  const int mc = c.params().min_cycles;
  for (int k = 0; k < 4 * mc; ++k) {
    const std::vector<double> conf = (k / (mc - 1)) % 2 == 0 ? std::vector<double>{0.05, 0.9, 0.05}
                                                             : std::vector<double>{0.05, 0.05, 0.9};
    CHECK(c.step(input(evidence(conf), t += kDt)).command == Command::none);
  }
}

TEMPLATE_TEST_CASE("The evidence injection gate maps to the winning twin and vetoes otherwise", "[behaviour][injection]",
                   float, double) {
  using S = TestType;
  const SymmetryGroup<S> field(2, Eigen::Matrix<S, 2, 1>::Zero());
  const Pose2<S> estimate(S(2), S(0.5), S(3));
  const Pose2<S> near_estimate(S(2.2), S(0.4), S(2.9)), near_twin = field.apply(1, near_estimate);
  const auto ev = [](S c0, S c1, bool available = true) {
    SymmetryEvidence<S> e(2);
    e.confidence = {c0, c1};
    e.available = available;
    return e;
  };
  const std::function<std::optional<int>(const Pose2<S>&)> unavailable =
      injection_gate(field, ev(S(0.9), S(0.1), false), estimate);
  CHECK_FALSE(unavailable(near_estimate));
  const std::function<std::optional<int>(const Pose2<S>&)> ambiguous = injection_gate(field, ev(S(0.55), S(0.45)), estimate);
  CHECK_FALSE(ambiguous(near_estimate));
  CHECK_FALSE(ambiguous(near_twin));
  // The estimate is right: hypotheses go to their twin near the estimate.
  const std::function<std::optional<int>(const Pose2<S>&)> right = injection_gate(field, ev(S(0.9), S(0.1)), estimate);
  CHECK(right(near_estimate) == std::optional<int>(0));
  CHECK(right(near_twin) == std::optional<int>(1));
  // The robot is at the estimate's twin: hypotheses go there.
  const auto wrong = injection_gate(field, ev(S(0.1), S(0.9)), estimate);
  CHECK(wrong(near_estimate) == std::optional<int>(1));
  CHECK(wrong(near_twin) == std::optional<int>(0));
  REQUIRE(wrong.target());
  CHECK(field.distance_modulo_orbit(*wrong.target(), field.apply(1, estimate)) < S(1e-4));
  CHECK(injection_twin(field, ev(S(0.1), S(0.9)), estimate, near_estimate) == std::optional<int>(1));
  CHECK_THROWS_AS(injection_gate(SymmetryGroup<S>(3, Eigen::Matrix<S, 2, 1>::Zero()), ev(S(0.1), S(0.9)), estimate),
                  InvalidArgument);

  // n = 6: a clear twin k maps every hypothesis near the estimate to k.
  const SymmetryGroup<S> hexagon(6, Eigen::Matrix<S, 2, 1>::Zero());
  for (int k = 0; k < 6; ++k) {
    SymmetryEvidence<S> e(6);
    e.confidence.assign(6, S(0.02));
    e.confidence[static_cast<std::size_t>(k)] = S(0.9);
    e.available = true;
    CHECK(injection_gate(hexagon, e, estimate)(near_estimate) == std::optional<int>(k));
  }
}

TEST_CASE("The estimate injection gate puts every hypothesis on its twin nearest the estimate",
          "[behaviour][injection]") {
  rc::prop("g_m·H is at least as near the estimate as every other twin of H, and nothing is vetoed", [] {
    const int n = *rc::gen::inRange(1, 9);
    const SymmetryGroupd group(n, Eigen::Vector2d(*rc::gen::inRange(-20, 21) / 10.0, *rc::gen::inRange(-20, 21) / 10.0));
    const auto pose = [] {
      return Pose2d(*rc::gen::inRange(-500, 501) / 100.0, *rc::gen::inRange(-400, 401) / 100.0,
                    *rc::gen::inRange(-314, 315) / 100.0);
    };
    const Pose2d estimate = pose(), hypothesis = pose();
    const PoseMetric<double> metric;
    const EstimateInjectionGate<double> gate(group, estimate);
    const std::optional<int> m = gate(hypothesis);
    RC_ASSERT(m.has_value());
    RC_ASSERT(*m >= 0 && *m < n);
    const double chosen = metric(group.apply(*m, hypothesis), estimate);
    for (int k = 0; k < n; ++k) RC_ASSERT(chosen <= metric(group.apply(k, hypothesis), estimate) + 1e-12);
  });
  // The SPL field: a hypothesis near the estimate's twin is moved next to the estimate.
  const SymmetryGroupd field(2, Eigen::Vector2d::Zero());
  const Pose2d estimate(2, 0.5, 3), near_estimate(2.2, 0.4, 2.9);
  const EstimateInjectionGate<double> gate(field, estimate);
  CHECK(gate(near_estimate) == std::optional<int>(0));
  CHECK(gate(field.apply(1, near_estimate)) == std::optional<int>(1));
}

TEMPLATE_TEST_CASE("The goal-region injection gate follows twin_by_regions", "[behaviour][injection]", float,
                   double) {
  using S = TestType;
  const Cylinder<S> cyl{CylinderParams<S>{}};
  const SymmetryGroup<S> field(2, Eigen::Matrix<S, 2, 1>::Zero());
  const std::vector<ViewRegion> goals{{"goal A", 25, 2}, {"goal B", 12, 2}};  // A around +x, B around -x
  const Pose2<S> facing_b(S(2), S(0), pi_v<S>), facing_a(S(-2), S(0), S(0));
  // Goal A is in view.
  const std::function<std::optional<int>(const Pose2<S>&)> gate =
      injection_gate(cyl, field, goals, std::vector<S>{S(0.9), S(0.1)}, S(0.5), S(0), S(0));
  CHECK(gate(facing_b) == std::optional<int>(1));
  CHECK(gate(facing_a) == std::optional<int>(0));
  // No goal clearly in view: veto.
  const auto even = injection_gate(cyl, field, goals, std::vector<S>{S(0.5), S(0.5)}, S(0.3), S(0), S(0));
  CHECK_FALSE(even(facing_a));
  const auto weak = injection_gate(cyl, field, goals, std::vector<S>{S(0.2), S(0.0)}, S(0.5), S(0), S(0));
  CHECK_FALSE(weak(facing_a));
  CHECK_THROWS_AS(injection_gate(cyl, field, goals, std::vector<S>{S(0.9)}, S(0.5), S(0), S(0)), InvalidArgument);
}

TEST_CASE("Bad parameters and inputs throw InvalidArgument naming the field", "[behaviour][params]") {
  using P = ReorientationControllerParams<double>;
  const auto bad = [](auto mutate, const char* field) {
    P p;
    mutate(p);
    CHECK_THROWS_WITH(p.validate(), Contains(field));
    CHECK_THROWS_AS(Controller(2, p), InvalidArgument);
  };
  bad([](P& p) { p.flip_threshold = 0; }, "flip_threshold");
  bad([](P& p) { p.flip_threshold = 1.5; }, "flip_threshold");
  bad([](P& p) { p.purge_threshold = std::nan(""); }, "purge_threshold");
  bad([](P& p) { p.margin = -0.1; }, "margin");
  bad([](P& p) { p.margin = 1; }, "margin");
  bad([](P& p) { p.min_cycles = 0; }, "min_cycles");
  bad([](P& p) { p.purge_min_twin_weight = 1; }, "purge_min_twin_weight");
  bad([](P& p) { p.cooldown_s = -1; }, "cooldown_s");
  bad([](P& p) { p.cooldown_s = INFINITY; }, "cooldown_s");
  bad([](P& p) { p.settle_s = -0.5; }, "settle_s");
  bad([](P& p) { p.min_cluster_weight = 1.1; }, "min_cluster_weight");
  bad([](P& p) { p.max_cluster_spread = -1; }, "max_cluster_spread");
  bad([](P& p) { p.injection_min_confidence = 0; }, "injection_min_confidence");
  P fine;
  fine.max_cluster_spread = INFINITY;  // disables the spread check
  CHECK_NOTHROW(fine.validate());
  CHECK_NOTHROW(P{}.validate());
  CHECK_THROWS_AS(Controller(0), InvalidArgument);

  Controller c(2);
  CHECK_THROWS_WITH(c.step(input(evidence({0.3, 0.3, 0.4}), 0)), Contains("n = 2"));
  CHECK_THROWS_WITH(c.step(input(evidence({1.3, 0.3}), 0)), Contains("confidence[0]"));
  Input in = input(evidence({0.5, 0.5}), 0);
  in.twin_weight = 2;
  CHECK_THROWS_WITH(c.step(in), Contains("twin_weight"));
  in = input(evidence({0.5, 0.5}), 0);
  in.cluster_spread = -1;
  CHECK_THROWS_WITH(c.step(in), Contains("cluster_spread"));
  CHECK_NOTHROW(c.step(input(evidence({0.5, 0.5}), 1.0)));
  CHECK_THROWS_WITH(c.step(input(evidence({0.5, 0.5}), 0.5)), Contains("time went back"));
  CHECK_NOTHROW(c.step(input(evidence({0.5, 0.5}), 1.0)));  // equal time is fine
}

// Both scalars compile in full.
template class reorient::ReorientationController<float>;
template class reorient::ReorientationController<double>;
template class reorient::EvidenceInjectionGate<float>;
template class reorient::RegionInjectionGate<float>;

TEST_CASE("Order 1 has no twins so nothing is ever commanded", "[behaviour]") {
  ReorientationController<float> c(1);
  for (int k = 0; k < 100; ++k) {
    ReorientationInput<float> in;
    in.evidence = SymmetryEvidence<float>(1);
    in.evidence.available = true;
    in.evidence.confidence = {1.0f};
    in.twin_weight = 0.5f;
    in.time = float(k) * 0.03f;
    const auto d = c.step(in);
    CHECK(d.command == ReorientationCommand::none);
    CHECK(d.train_background);
  }
}

// Adversarial evidence: whatever the features say — alternating, ambiguous, slowly drifting, or
// favouring a wrong twin for fewer than min_cycles cycles — the controller keeps its contract.
namespace {

enum class Adversary { alternating, ambiguous, drifting, short_bursts, random };

SymmetryEvidence<double> adversarial(Adversary kind, int n, int cycle, std::mt19937& rng, int min_cycles) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> c(static_cast<std::size_t>(n), 0.0);
  switch (kind) {
    case Adversary::alternating:  // the winner changes every cycle
      c[static_cast<std::size_t>(cycle % n)] = 0.95;
      break;
    case Adversary::ambiguous:  // near-equal confidences
      for (auto& v : c) v = 1.0 / n + 0.05 * (u(rng) - 0.5);
      break;
    case Adversary::drifting: {  // the winner drifts slowly round the orbit
      const double phase = 0.002 * cycle * n;
      for (int m = 0; m < n; ++m) {
        const double d = std::fmod(std::abs(phase - m) + n, double(n));
        c[static_cast<std::size_t>(m)] = std::exp(-3.0 * std::min(d, n - d));
      }
      break;
    }
    case Adversary::short_bursts:  // a wrong twin for min_cycles − 1 cycles, then the estimate
      c[static_cast<std::size_t>(cycle % min_cycles == min_cycles - 1 ? 0 : 1 + (cycle / min_cycles) % (n - 1))] = 0.95;
      break;
    case Adversary::random:
      for (auto& v : c) v = u(rng);
      break;
  }
  double sum = 0;
  for (const double v : c) sum += v;
  for (auto& v : c) v = sum > 0 ? v / sum : 1.0 / n;
  return evidence(c, true);
}

}  // namespace

TEST_CASE("Adversarial evidence never makes the controller flip twice within the cooldown, flip while the "
          "estimate is favoured, purge while it is not, or oscillate",
          "[behaviour][property]") {
  rc::prop("controller contract under adversarial evidence", [] {
    const int n = *rc::gen::inRange(2, 7);
    const auto kind = *rc::gen::element(Adversary::alternating, Adversary::ambiguous, Adversary::drifting,
                                        Adversary::short_bursts, Adversary::random);
    std::mt19937 rng(*rc::gen::arbitrary<std::uint32_t>());
    ReorientationControllerParams<double> p;
    Controller c(n, p);
    std::optional<double> last_command;
    int flips = 0;
    for (int k = 0; k < 3000; ++k) {
      const double t = k * kDt;
      const auto e = adversarial(kind, n, k, rng, p.min_cycles);
      const auto d = c.step(input(e, t));
      if (d.command == Command::none) continue;
      if (last_command) RC_ASSERT(t - *last_command >= p.cooldown_s);
      last_command = t;
      const double c0 = e.confidence[0];
      double best_other = 0;
      for (int m = 1; m < n; ++m) best_other = std::max(best_other, e.confidence[static_cast<std::size_t>(m)]);
      if (d.command == Command::flip) {
        ++flips;
        RC_ASSERT(e.confidence[static_cast<std::size_t>(d.m)] > c0 + p.margin);  // never while the estimate is favoured
      } else {
        RC_ASSERT(c0 > best_other + p.margin);  // never purge while a twin is as likely
      }
    }
    // Evidence that never holds one twin for min_cycles cycles gives no flip at all.
    if (kind == Adversary::alternating || kind == Adversary::ambiguous || kind == Adversary::short_bursts)
      RC_ASSERT(flips == 0);
    // No oscillation: at most one flip per cooldown over the run.
    RC_ASSERT(flips <= static_cast<int>(3000 * kDt / p.cooldown_s) + 1);
  });
}
