// TwinLikelihood (twin_likelihood.hpp): evidence that needs a positive match of the twin it supports —
// a twin's expected view confirms it, a view that matches no twin's expectation is never evidence,
// untrained tiles support nothing, a hall alike from the twins is ambiguous.
#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <rapidcheck/catch.h>

#include <random>
#include <vector>

#include "reorient/features/room_awareness/cylinder.hpp"
#include "reorient/features/room_awareness/room_awareness.hpp"
#include "reorient/features/room_awareness/twin_likelihood.hpp"
#include "synthetic_room.hpp"

using reorient::BackgroundModel;
using reorient::Cylinder;
using reorient::CylinderParams;
using reorient::PerceivedTiles;
using reorient::TwinLikelihood;
using reorient::TwinLikelihoodParams;
using reorient::TwinVerdict;

namespace {

Cylinder<double> wall(int columns = 24) {
  CylinderParams<double> p;
  p.columns = columns;
  return Cylinder<double>(p);
}

// Each tile learnt from `sightings` noisy views of its own histogram (so that it predicts).
BackgroundModel<double> trained_room(const Cylinder<double>& c, const std::vector<reorient::ColourHistogram<double>>& truth,
                                     std::mt19937& rng, int sightings = 10, double noise = 0.01) {
  BackgroundModel<double> model(c.tiles(), 50);
  for (int k = 0; k < sightings; ++k)
    for (int t = 0; t < c.tiles(); ++t) model.update(t, reorient::testing::noisy(truth[static_cast<std::size_t>(t)], noise, rng));
  return model;
}

std::vector<reorient::ColourHistogram<double>> random_truth(const Cylinder<double>& c, std::mt19937& rng) {
  std::vector<reorient::ColourHistogram<double>> out;
  for (int t = 0; t < c.tiles(); ++t) out.push_back(reorient::testing::random_histogram<double>(rng));
  return out;
}

// The camera really looks at `true_column`; the estimate labels the view around `label_column`.
PerceivedTiles<double> view(const Cylinder<double>& c, const std::vector<reorient::ColourHistogram<double>>& truth,
                            int true_column, int label_column, std::mt19937& rng, double noise = 0.02) {
  PerceivedTiles<double> out;
  for (int r = 0; r < c.rows(); ++r)
    for (int dc = -2; dc <= 2; ++dc)
      out.emplace_back(c.tile(r, label_column + dc),
                       reorient::testing::noisy(truth[static_cast<std::size_t>(c.tile(r, true_column + dc))], noise, rng));
  return out;
}

}  // namespace

TEST_CASE("The expected view of twin m confirms twin m and no other", "[room_awareness][twin_likelihood][property]") {
  rc::prop("confirmed(m) with c_m the largest confidence", [] {
    const int n = *rc::gen::element(2, 3, 4);
    const int m = *rc::gen::inRange(0, n);
    const int label = *rc::gen::inRange(0, 24);
    std::mt19937 rng(*rc::gen::arbitrary<std::uint32_t>());
    const auto c = wall(24);
    const auto truth = random_truth(c, rng);
    const auto model = trained_room(c, truth, rng);
    TwinLikelihood<double> tl(TwinLikelihoodParams<double>{}, n);
    for (int f = 0; f < 30; ++f) tl.observe(c, model, view(c, truth, label + m * (24 / n), label, rng));
    RC_ASSERT(tl.verdict() == TwinVerdict::confirmed);
    RC_ASSERT(tl.best() == m);
    RC_ASSERT(tl.evidence().available);
    RC_ASSERT(tl.evidence().most_confident() == m);
    RC_ASSERT(tl.evidence().confidence[static_cast<std::size_t>(m)] > 0.8);
  });
}

TEST_CASE("A view that matches no twin's expectation is never evidence", "[room_awareness][twin_likelihood][property]") {
  // Either content that is nowhere in the model (another hall), or the hall's own tiles from a
  // direction outside every twin's window (the estimate is off by more than the window and no twin fits).
  rc::prop("unknown: unavailable, neutral, no confidence near a threshold", [] {
    const int label = *rc::gen::inRange(0, 24);
    const bool foreign = *rc::gen::arbitrary<bool>();
    std::mt19937 rng(*rc::gen::arbitrary<std::uint32_t>());
    const auto c = wall(24);
    const auto truth = random_truth(c, rng);
    const auto elsewhere = random_truth(c, rng);
    const auto model = trained_room(c, truth, rng);
    // n = 2, w = 3: twin windows cover offsets −3 … 3 and 9 … 15; 6 lies outside both by 3 columns.
    TwinLikelihood<double> tl(TwinLikelihoodParams<double>{}, 2);
    for (int f = 0; f < 60; ++f) {
      tl.observe(c, model, foreign ? view(c, elsewhere, label, label, rng) : view(c, truth, label + 6, label, rng));
      RC_ASSERT(tl.verdict() == TwinVerdict::unknown);
      RC_ASSERT_FALSE(tl.evidence().available);
      for (const double v : tl.evidence().confidence) RC_ASSERT(v == 0.5);
    }
  });
}

TEST_CASE("Untrained tiles support no twin: a contradicted estimate is not a confirmed twin",
          "[room_awareness][twin_likelihood]") {
  // Kidnapped onto its twin, the robot faces the half it never trained; its estimate expects the
  // trained half. Only the half of the wall of columns 0 … 11 is trained.
  std::mt19937 rng(7);
  const auto c = wall(24);
  const auto truth = random_truth(c, rng);
  BackgroundModel<double> model(c.tiles(), 50);
  for (int k = 0; k < 10; ++k)
    for (int t = 0; t < c.tiles(); ++t)
      if (c.column_of(t) < 12) model.update(t, reorient::testing::noisy(truth[static_cast<std::size_t>(t)], 0.01, rng));
  TwinLikelihoodParams<double> p;
  p.pause_training.emplace();
  TwinLikelihood<double> tl(p, 2);
  // The estimate labels the view at column 5 (trained); the camera really looks at 17 (untrained).
  for (int f = 0; f < 60; ++f) tl.observe(c, model, view(c, truth, 17, 5, rng));
  CHECK(tl.verdict() == TwinVerdict::unknown);
  CHECK_FALSE(tl.evidence().available);
  CHECK(tl.log_ratios()[0] < -p.confirm);  // the estimate's trained expectation is contradicted
  CHECK(tl.log_ratios()[1] < p.confirm);   // and the twin's untrained tiles confirm nothing
  CHECK(tl.contradicted());
  CHECK(tl.refuses(model, 5, truth[17], reorient::PoseTrust::behaviour));  // so the wrong view is not learnt
  // Turned towards the trained half (the camera at 7, labelled at 19 by the estimate): twin 1 confirmed.
  for (int f = 0; f < 60; ++f) tl.observe(c, model, view(c, truth, 7, 19, rng));
  CHECK(tl.verdict() == TwinVerdict::confirmed);
  CHECK(tl.best() == 1);
  CHECK(tl.contradicted());  // the estimate itself stays wrong until the flip: still no training
}

TEST_CASE("A hall alike from the twins is ambiguous, never confirmed", "[room_awareness][twin_likelihood]") {
  std::mt19937 rng(11);
  const auto c = wall(24);
  auto truth = random_truth(c, rng);
  for (int t = 0; t < c.tiles(); ++t)  // tile and its 2-fold twin hold the same content
    if (c.column_of(t) >= 12) truth[static_cast<std::size_t>(t)] = truth[static_cast<std::size_t>(c.rotate_tile(t, 1, 2))];
  const auto model = trained_room(c, truth, rng);
  TwinLikelihood<double> tl(TwinLikelihoodParams<double>{}, 2);
  for (int f = 0; f < 60; ++f) {
    tl.observe(c, model, view(c, truth, 4, 4, rng));
    CHECK(tl.verdict() != TwinVerdict::confirmed);
  }
  CHECK(tl.verdict() == TwinVerdict::ambiguous);
  CHECK(tl.contrast() < tl.params().confirm);
  CHECK(tl.evidence().available);
  CHECK(tl.evidence().confidence[0] < 0.7);
  CHECK(tl.evidence().confidence[1] < 0.7);
}

TEST_CASE("The log-ratios follow a relabel and restart after a reset", "[room_awareness][twin_likelihood]") {
  std::mt19937 rng(3);
  const auto c = wall(24);
  const auto truth = random_truth(c, rng);
  const auto model = trained_room(c, truth, rng);
  TwinLikelihood<double> tl(TwinLikelihoodParams<double>{}, 2);
  for (int f = 0; f < 30; ++f) tl.observe(c, model, view(c, truth, 15, 3, rng));
  REQUIRE(tl.best() == 1);
  const auto before = tl.log_ratios();
  tl.relabel(1);  // the estimate moved onto that twin
  CHECK(tl.log_ratios()[0] == before[1]);
  CHECK(tl.log_ratios()[1] == before[0]);
  CHECK(tl.best() == 0);
  tl.reset();
  CHECK(tl.verdict() == TwinVerdict::unknown);
  CHECK(tl.log_ratios()[0] == 0.0);
}

TEST_CASE("With the gate, the view confidences need a confirmed twin", "[room_awareness][twin_likelihood]") {
  std::mt19937 rng(5);
  const auto c = wall(26);
  const reorient::SymmetryGroupd group{2, Eigen::Vector2d::Zero()};
  reorient::RoomAwarenessParams<double> p;
  TwinLikelihoodParams<double> tp;
  tp.gate.emplace();
  p.components.set(tp);
  reorient::RoomAwareness<double> feature(group, p);
  // Nothing trained: the likelihood knows nothing, so the view confidences stay closed too.
  reorient::CameraView<double> view_of_estimate;
  view_of_estimate.center = Eigen::Vector3d(0.5, 0, 0.5);
  const auto cam = reorient::CameraMotion<double>::stationary(view_of_estimate);
  const auto& e = feature.update(view(c, random_truth(c, rng), 3, 3, rng), cam, reorient::Pose2d(), false);
  CHECK_FALSE(e.available);
  const auto* tl = feature.component<TwinLikelihood<double>>();
  REQUIRE(tl);
  CHECK(tl->verdict() == TwinVerdict::unknown);
  CHECK(feature.evidences().size() == 2);  // the view confidences and the likelihood's own
}

TEST_CASE("Bad twin-likelihood parameters name the field", "[room_awareness][twin_likelihood]") {
  TwinLikelihoodParams<double> p;
  p.noise = 0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("noise"));
  p = {};
  p.novelty = 1;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("novelty"));
  // A window wider than the twins' spacing is clamped, not overlapping: n = 4 on 24 columns leaves
  // w = 2, so a view 3 columns off the estimate is in no twin's window.
  p = {};
  p.window_columns = 100;
  std::mt19937 rng(1);
  const auto c = wall(24);
  const auto truth = random_truth(c, rng);
  const auto model = trained_room(c, truth, rng);
  TwinLikelihood<double> tl(p, 4);
  for (int f = 0; f < 60; ++f) tl.observe(c, model, view(c, truth, 11, 8, rng));
  CHECK(tl.verdict() == TwinVerdict::unknown);
}
