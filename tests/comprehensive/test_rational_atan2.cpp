// The inline atan2 of the blade-element kernel (solvers/comprehensive/rational_atan2.hpp)
// against std::atan2.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "solvers/comprehensive/rational_atan2.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

// The stated bound: 2 ulp at pi (4.4e-16 rad) absolute. Both functions round, so the bound
// covers the reference's own half ulp as well as this one's reflections (pi - r, pi/2 - r each
// round once) and the rational core.
constexpr double atan2_bound_rad = 4.5e-16;

void expect_atan2_matches(double y, double x) {
  const double expected = std::atan2(y, x);
  const double got = rational_atan2(y, x);
  ASSERT_NEAR(got, expected, atan2_bound_rad) << "atan2(" << y << ", " << x << ")";
  // Small angles: relative accuracy too (phi near 0 at the tip in hover).
  if (std::fabs(expected) < 1e-3) {
    ASSERT_NEAR(got, expected, 4.0 * std::numeric_limits<double>::epsilon() * std::fabs(expected))
        << "atan2(" << y << ", " << x << ")";
  }
}

TEST(RationalAtan2, MatchesStdAtan2OverEveryQuadrantAndMagnitude) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> decade(-300.0, 300.0);
  std::uniform_real_distribution<double> scale(-10.0, 10.0);
  for (int i = 0; i < 200000; ++i) {
    // Uniform in angle (every octant and the 0.66 switch of the reduction equally often) ...
    const double a = angle(rng);
    const double r = std::pow(10.0, scale(rng));
    expect_atan2_matches(r * std::sin(a), r * std::cos(a));
    // ... and log-uniform ratios |y/x| from 1e-300 to 1e300 with random signs.
    const double ratio = std::pow(10.0, decade(rng));
    const double sy = (i & 1) ? 1.0 : -1.0;
    const double sx = (i & 2) ? 1.0 : -1.0;
    expect_atan2_matches(sy * ratio, sx * 1.0);
  }
}

TEST(RationalAtan2, AxesDiagonalsAndTheReductionSwitch) {
  const std::vector<double> signs = {1.0, -1.0};
  for (const double sy : signs) {
    for (const double sx : signs) {
      expect_atan2_matches(sy * 0.0, sx * 1.0);  // on the x axis (+-0 and +-pi)
      expect_atan2_matches(sy * 1.0, sx * 0.0);  // on the y axis (+-pi/2)
      expect_atan2_matches(sy * 3.0, sx * 3.0);  // diagonals (+-pi/4, +-3 pi/4)
      // The switch of the reduction at a/b = 0.66 and its neighbours.
      for (const double t : {0.66, std::nextafter(0.66, 0.0), std::nextafter(0.66, 1.0)}) {
        expect_atan2_matches(sy * t, sx * 1.0);
        expect_atan2_matches(sy * 1.0, sx * t);
      }
      // Either side of the diagonal.
      expect_atan2_matches(sy * std::nextafter(1.0, 2.0), sx * 1.0);
      expect_atan2_matches(sy * std::nextafter(1.0, 0.0), sx * 1.0);
      // Subnormal and huge magnitudes.
      expect_atan2_matches(sy * 4.9e-324, sx * 1.0);
      expect_atan2_matches(sy * 1e308, sx * 1e-308);
    }
  }
  EXPECT_EQ(rational_atan2(0.0, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(rational_atan2(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(rational_atan2(1.0, std::nan(""))));
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
