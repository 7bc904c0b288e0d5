// The sensor model's camera deviation against the simulated world's: a ground point moved by
// pitched_ground_point (the model's tilt) lands where sim::reproject puts it for a torso pitched alike.
#include <rapidcheck/catch.h>
#include <catch2/catch.hpp>

#include <cmath>

#include "reorient/belief/mcl/camera_deviation.hpp"
#include "reorient/belief/mcl/spl_percepts.hpp"
#include "reorient/sim/true_camera.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::scalar_in;

TEST_CASE("the sensor model's pitched ground point follows the simulated torso pitch", "[sim][camera_deviation]") {
  const CameraMount<double> mount{};
  // Both turn the robot about the ground point below it; the model's camera stands on that point, the
  // NAO's 6 cm ahead of the neck: the two agree to a tenth of the motion.
  const double h = mount.neck_height + mount.up;
  rc::prop("within 10 % of the displacement plus 2 cm, ranges 0.5–4 m ahead, pitch within ±0.1 rad", [&] {
    const double range = *scalar_in(0.5, 4.0), bearing = *scalar_in(-0.6, 0.6), pitch = *scalar_in(-0.1, 0.1);
    const Eigen::Vector2d p(range * std::cos(bearing), range * std::sin(bearing));
    SplPercepts<double> z;
    LinePointPercept<double> lp;
    lp.position = p;
    z.line_points.push_back(lp);
    sim::TorsoSway sway;
    sway.pitch = pitch;
    sim::reproject(z, sim::true_extrinsics(mount, sim::CameraOffsets{}, sway, 0.0, 0.0), head_extrinsics(mount, 0.0, 0.0));
    RC_PRE(z.line_points.size() == 1u);  // the world drops a point seen above the horizon
    const Eigen::Vector2d world = z.line_points.front().position;
    // The model's sign of the pitch is its own; one of the two turns is the world's.
    const Eigen::Vector2d a = pitched_ground_point(p, pitch, h), b = pitched_ground_point(p, -pitch, h);
    const double error = std::min((a - world).norm(), (b - world).norm());
    RC_ASSERT(error <= 0.1 * (world - p).norm() + 0.02);
  });
}
