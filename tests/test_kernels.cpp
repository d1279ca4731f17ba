#include "revsph/kernels.hpp"

#include <doctest/doctest.h>

using namespace revsph;

namespace {

// Integral of W over its support by the midpoint rule in r:
// 2 pi r dr in 2D, 4 pi r^2 dr in 3D.
template <class Kernel>
double integral(const Kernel& kernel, int dimension) {
  const int n = 200000;
  const double dr = kernel.support / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    const double shell = dimension == 2 ? 2 * math::pi * r : 4 * math::pi * r * r;
    sum += kernel.value(r) * shell * dr;
  }
  return sum;
}

// (1/r) dW/dr against a central difference of W.
template <class Kernel>
double worst_gradient_error(const Kernel& kernel) {
  double worst = 0;
  const double h = kernel.support * 1e-6;
  for (int i = 1; i < 100; ++i) {
    const double r = kernel.support * i / 100.0;
    const double numeric = (kernel.value(r + h) - kernel.value(r - h)) / (2 * h) / r;
    const double scale = std::fabs(kernel.gradient_over_r(kernel.support * 0.5));
    worst = std::max(worst, std::fabs(numeric - kernel.gradient_over_r(r)) / scale);
  }
  return worst;
}

} // namespace

TEST_SUITE("kernels") {

TEST_CASE_TEMPLATE("kernels are normalised to 1 (tolerance 1e-8) and vanish at the support", Kernel, WendlandC2<2>,
                   WendlandC2<3>, CubicSpline<2>, CubicSpline<3>) {
  const int dimension = std::is_same_v<Kernel, WendlandC2<2>> || std::is_same_v<Kernel, CubicSpline<2>> ? 2 : 3;
  for (double support : {0.03, 1.0, 1500.0}) {
    Kernel kernel(support);
    CHECK(integral(kernel, dimension) == doctest::Approx(1.0).epsilon(1e-8));
    CHECK(std::fabs(kernel.value(support)) < 1e-12 * kernel.value(0.0));
    CHECK(kernel.value(0.0) > 0);
  }
}

TEST_CASE_TEMPLATE("(1/r) dW/dr matches the derivative of W (relative 1e-6)", Kernel, WendlandC2<2>, WendlandC2<3>,
                   CubicSpline<2>, CubicSpline<3>) {
  Kernel kernel(2.0);
  CHECK(worst_gradient_error(kernel) < 1e-6);
  CHECK(std::isfinite(kernel.gradient_over_r(0.0)));
}

TEST_CASE("Wendland C2 in 2D matches the closed form") {
  WendlandC2<2> kernel(3.0);
  const double q = 0.4, s = 1 - q;
  CHECK(kernel.value(1.2) == doctest::Approx(7.0 / (math::pi * 9.0) * s * s * s * s * (1 + 4 * q)).epsilon(1e-14));
  CHECK(kernel.gradient_over_r(1.2) == doctest::Approx(-140.0 / (math::pi * 81.0) * s * s * s).epsilon(1e-14));
}

} // TEST_SUITE
