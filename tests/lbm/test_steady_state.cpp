// Steady-state detection from synthetic signals (solvers/lbm/steady_state.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solvers/lbm/steady_state.hpp"

namespace rotorcouple::lbm {
namespace {

Eigen::VectorXd v2(double a, double b) {
  return (Eigen::VectorXd(2) << a, b).finished();
}

TEST(LbmMovingWindow, MeanAndStandardDeviationOfTheLastSamples) {
  MovingWindow w(4);
  for (double x : {100.0, 1.0, 2.0, 3.0, 4.0})
    w.push(Eigen::VectorXd::Constant(1, x));
  EXPECT_TRUE(w.full());
  EXPECT_DOUBLE_EQ(w.mean()(0), 2.5);  // 100 has left the window
  EXPECT_NEAR(w.standard_deviation()(0), std::sqrt(1.25), 1e-15);
  EXPECT_DOUBLE_EQ(w.half_difference()(0), 2.0);  // (3 + 4)/2 - (1 + 2)/2
  EXPECT_THROW(w.push(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  w.clear();
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(w.mean().size(), 0);
}

TEST(LbmSteadyState, DecayingOscillationBecomesSteady) {
  // x(t) = 1 + 0.5 exp(-t/50) sin(t): std/mean over a 40-sample window falls below 1e-3 once
  // the envelope 0.5 exp(-t/50) / sqrt(2) < 1e-3, i.e. t > 50 ln(354) = 293.
  SteadyStateDetector d(40, 1e-3, v2(1e-6, 1e-6));
  int steady_at = -1;
  for (int t = 0; t < 1000; ++t) {
    const double x = 1.0 + 0.5 * std::exp(-t / 50.0) * std::sin(t);
    d.add(v2(x, -2.0 * x));
    if (t < 39) {
      EXPECT_EQ(d.measure(), std::numeric_limits<double>::infinity());
    }
    if (d.steady()) {
      steady_at = t;
      break;
    }
  }
  EXPECT_GT(steady_at, 250);
  EXPECT_LT(steady_at, 340);
}

TEST(LbmSteadyState, SlowDriftIsNotSteady) {
  // A linear creep of 1e-4 per sample has a tiny scatter over a window of 20 (std 5.8e-4) but a
  // half-window drift of 1e-3: with tolerance 8e-4 only the drift term rejects it.
  SteadyStateDetector d(20, 8e-4, v2(1e-6, 1e-6));
  for (int t = 0; t < 100; ++t)
    d.add(v2(1.0 + 1e-4 * t, 1.0));
  EXPECT_GT(d.measure(), 8e-4);
  EXPECT_FALSE(d.steady());
  EXPECT_LT(d.window().standard_deviation()(0) / d.window().mean()(0), 8e-4);
}

TEST(LbmSteadyState, QuantityNearZeroUsesItsScale) {
  // The second quantity fluctuates around zero by 1e-6: against its scale 1e-2 that is steady.
  SteadyStateDetector d(10, 1e-3, v2(1e-6, 1e-2));
  for (int t = 0; t < 10; ++t)
    d.add(v2(5.0, (t % 2 ? 1e-6 : -1e-6)));
  EXPECT_TRUE(d.steady());
  EXPECT_NEAR(d.measure(), 1e-4, 1e-12);
  d.reset();
  EXPECT_FALSE(d.steady());
}

TEST(LbmSteadyState, BadArguments) {
  EXPECT_THROW(SteadyStateDetector(1, 1e-3, v2(1, 1)), std::invalid_argument);
  EXPECT_THROW(SteadyStateDetector(5, 0.0, v2(1, 1)), std::invalid_argument);
  EXPECT_THROW(SteadyStateDetector(5, 1e-3, v2(1, 0)), std::invalid_argument);
  SteadyStateDetector d(5, 1e-3, v2(1, 1));
  EXPECT_THROW(d.add(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(LbmConvergenceEstimate, ExtrapolatesAnExponentialDecayToTheTolerance) {
  // measure = 0.1 exp(-t/200): reaches 1e-3 at t = 200 ln(100) = 921.0.
  ConvergenceEstimate e(16);
  EXPECT_TRUE(std::isnan(e.steps_left(1e-3)));
  e.add(0.0, std::numeric_limits<double>::infinity());  // window not full yet: ignored
  for (int t = 0; t <= 300; t += 20)
    e.add(t, 0.1 * std::exp(-t / 200.0));
  EXPECT_NEAR(e.steps_left(1e-3), 200.0 * std::log(100.0) - 300.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.steps_left(1.0), 0.0);  // already below
  // A measure that grows gives no estimate.
  ConvergenceEstimate rising(8);
  for (int t = 0; t < 8; ++t)
    rising.add(t, 1e-2 * (1.0 + t));
  EXPECT_TRUE(std::isnan(rising.steps_left(1e-3)));
  EXPECT_THROW(ConvergenceEstimate(3), std::invalid_argument);
}

}  // namespace
}  // namespace rotorcouple::lbm
