// examples/spl_nao/config/thesis.yaml is the thesis' pipeline and nothing else: every key it sets has
// the thesis' value (with the section it comes from), and everything it does not set is a default the
// thesis shares or does not specify.
#include <catch2/catch.hpp>

#include "reorient/config/robot_config.hpp"
#include "reorient/features/room_awareness/training_guard.hpp"
#include "reorient/features/room_awareness/twin_aware_motion.hpp"
#include "reorient/features/room_awareness/twin_contrast_monitor.hpp"
#include "reorient/features/room_awareness/twin_likelihood.hpp"

using reorient::RobotConfig;

TEST_CASE("thesis.yaml holds the thesis' value of every option", "[config][thesis_mode]") {
  const RobotConfig c = reorient::load_robot_config(REORIENT_SOURCE_DIR "/examples/spl_nao/config/thesis.yaml");
  const auto& ra = c.room_awareness;
  CHECK(ra.cylinder.radius == 4.0);                                        // §3.4.1, Fig. 3.7
  CHECK(ra.cylinder.rows == 2);                                            // §3.4.1
  CHECK(ra.cylinder.columns == 26);                                        // §3.4.1, Fig. 4.16
  CHECK(ra.filter.particles == 100);                                       // §4.2, Fig. 4.9
  CHECK(ra.filter.distance.kind == reorient::ViewDistanceKind::ssd);       // eq. 3.21, §4.3
  CHECK(ra.filter.distance.unseen == reorient::UnseenTiles::empty);        // §3.4.3, eq. 3.23
  CHECK(ra.filter.motion.model == reorient::ViewMotionModel::about_camera);  // F^R, eq. 3.26–3.31, §4.3
  CHECK(ra.filter.motion.alpha == 0.02);                                   // §4.2.3, §4.3
  CHECK(ra.filter.motion.alpha_per_radian == 0.0);                         // §4.2.3: α constant
  CHECK(ra.filter.motion.alpha_per_metre == 0.0);                          // §4.2.3: α constant
  CHECK(ra.filter.resample_rate == 0.02);                                  // §4.2.5.1, §4.3
  CHECK(ra.filter.injection);                                              // §4.2.5.3, §4.3
  CHECK(ra.filter.injection_rate == 0.01);                                 // §3.5.4
  CHECK(ra.confidence.measure == reorient::ConfidenceMeasure::counts);     // §3.6, §3.6.1
  CHECK(c.controller.injection_gate == reorient::InjectionGateKind::goal_confidences);  // §3.6.2
  // None of our additions: F^R about the estimated camera only, every trusted view learnt (§3.4.3),
  // the view confidences the only evidence, training whatever the evidence says (§4.3).
  CHECK(ra.components.empty());
  CHECK_FALSE(c.controller.ambiguity_pause);

  // Nothing else differs from the library default: exactly the thesis-mode keys above change.
  RobotConfig expected;
  expected.room_awareness.filter.distance.unseen = reorient::UnseenTiles::empty;
  expected.room_awareness.filter.motion.alpha_per_radian = 0.0;
  expected.room_awareness.filter.motion.alpha_per_metre = 0.0;
  expected.room_awareness.confidence.measure = reorient::ConfidenceMeasure::counts;
  expected.controller.injection_gate = reorient::InjectionGateKind::goal_confidences;
  CHECK(c == expected);
  // ... and each of them is a real change of the default, so the default is not the thesis.
  const RobotConfig defaults;
  CHECK(defaults.room_awareness.filter.distance.unseen != reorient::UnseenTiles::empty);
  CHECK(defaults.room_awareness.filter.motion.alpha_per_radian > 0.0);
  CHECK(defaults.room_awareness.filter.motion.alpha_per_metre > 0.0);
  CHECK(defaults.room_awareness.confidence.measure == reorient::ConfidenceMeasure::weights);
  CHECK(defaults.controller.injection_gate == reorient::InjectionGateKind::evidence);
}
