// OutlierMixture, the robust factor of the sensor models: a proper mixture of a uniform floor ε and an
// unnormalised Gaussian, bounded by log ε and 0, non-increasing in the residual, and refusing ε ∉ (0, 1].
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "reorient/belief/mcl/outlier_mixture.hpp"
#include "reorient/error.hpp"
#include "support/generators.hpp"

using namespace reorient;
using reorient::testing::scalar_in;

TEMPLATE_TEST_CASE("OutlierMixture is the log of a mixture with a uniform floor", "[belief][outlier_mixture]", float,
                   double) {
  using Scalar = TestType;
  const Scalar tol = std::is_same<Scalar, float>::value ? Scalar(1e-5) : Scalar(1e-12);
  rc::prop("log ε ≤ log f ≤ 0, and exp(log f) = ε + (1 − ε) exp(−½ m²)", [tol] {
    const Scalar eps = *scalar_in<Scalar>(Scalar(1e-4), Scalar(1));
    const Scalar m2 = *scalar_in<Scalar>(Scalar(0), Scalar(200));
    const OutlierMixture<Scalar> f(eps);
    const Scalar l = f(m2);
    RC_ASSERT(l >= f.log_floor());
    RC_ASSERT(l <= tol);
    const Scalar mixture = eps + (Scalar(1) - eps) * std::exp(Scalar(-0.5) * m2);
    RC_ASSERT(std::abs(std::exp(l) - mixture) <= tol * mixture * Scalar(10));
  });
  rc::prop("non-increasing in m²", [tol] {
    const OutlierMixture<Scalar> f(*scalar_in<Scalar>(Scalar(1e-4), Scalar(1)));
    const Scalar a = *scalar_in<Scalar>(Scalar(0), Scalar(50)), b = *scalar_in<Scalar>(Scalar(0), Scalar(50));
    RC_ASSERT(f(a < b ? a : b) >= f(a < b ? b : a) - tol);
  });
  const OutlierMixture<Scalar> f(Scalar(0.1));
  CHECK(f.outlier_probability() == Scalar(0.1));
  CHECK(f.log_floor() == std::log(Scalar(0.1)));
  CHECK(std::abs(f(Scalar(0))) <= tol);
  // A percept that nothing explains costs exactly log ε.
  CHECK(f(std::numeric_limits<Scalar>::infinity()) == f.log_floor());
  CHECK(f(std::numeric_limits<Scalar>::quiet_NaN()) == f.log_floor());
  // ε = 1 is the pure outlier model: every residual costs the same, log 1 = 0.
  CHECK(OutlierMixture<Scalar>(Scalar(1))(Scalar(7)) == Scalar(0));
}

TEST_CASE("OutlierMixture refuses an outlier probability outside (0, 1] naming it", "[belief][outlier_mixture]") {
  for (double eps : {0.0, -0.1, 1.5, std::nan("")}) {
    INFO("eps " << eps);
    CHECK_THROWS_AS(OutlierMixtured(eps), InvalidArgument);
    CHECK_THROWS_WITH(OutlierMixtured(eps), Catch::Contains("outlier_probability"));
  }
}
