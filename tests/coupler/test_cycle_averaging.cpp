// The averaging of the coupling's corrections over cycles (coupler/cycle_averaging.hpp): when it
// starts, the mean and its standard error (exact sample statistics), the trend test, the restart
// state, and the point of it all: on a noisy contraction the averaged iterate's error falls as
// s/√m, where the plain iterate's stays at the noise.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "coupler/convergence.hpp"
#include "coupler/cycle_averaging.hpp"

namespace rotorcouple::coupler {
namespace {

constexpr double tolerance = 1e-3;

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v)
    out(i++) = x;
  return out;
}

TEST(CycleAveraging, StartsAtTheFirstGrowthOfTheResidualFromCycleTwoBelowTheLimit) {
  const CycleAveragingSettings settings;  // auto, below 20 tolerances, 3 samples
  CycleAveraging a(settings, tolerance);
  a.observe(0, 0.3, vec({1.0}));
  a.observe(1, 0.5, vec({1.0}));  // growth in cycle 1: the accelerator's first steps, not noise
  EXPECT_FALSE(a.active());
  a.observe(2, 0.1, vec({1.0}));   // falling
  a.observe(3, 0.03, vec({1.0}));  // grows? no: falling
  a.observe(4, 0.04, vec({1.0}));  // grows, but above 20 x 1e-3
  EXPECT_FALSE(a.active());
  a.observe(5, 0.01, vec({1.0}));
  a.observe(6, 0.012, vec({2.0}));  // grows below 2e-2: starts with this cycle's image
  EXPECT_TRUE(a.active());
  EXPECT_EQ(a.start_cycle(), 6);
  EXPECT_EQ(a.samples(), 1);
  EXPECT_EQ(a.mean(), vec({2.0}));
  // Once started it stays on whatever the residual does.
  a.observe(7, 0.001, vec({4.0}));
  EXPECT_EQ(a.samples(), 2);
  EXPECT_EQ(a.mean(), vec({3.0}));

  CycleAveragingSettings never = settings;
  never.start = AveragingStart::never;
  CycleAveraging b(never, tolerance);
  for (int n = 0; n < 10; ++n)
    b.observe(n, n % 2 ? 0.002 : 0.001, vec({1.0}));
  EXPECT_FALSE(b.active());
  EXPECT_EQ(b.samples(), 0);
}

TEST(CycleAveraging, MeanScatterAndStandardErrorAreTheSampleStatistics) {
  CycleAveraging a(CycleAveragingSettings{}, tolerance);
  a.observe(2, 0.001, vec({0.0, 0.0}));
  a.observe(3, 0.002, vec({1.0, 2.0}));  // starts here
  EXPECT_TRUE(std::isnan(a.scatter_norm()));
  a.observe(4, 0.002, vec({3.0, 2.0}));
  a.observe(5, 0.002, vec({2.0, 8.0}));
  // Samples (1,2), (3,2), (2,8): means (2, 4); squared deviations (2, 24), over m − 1 = 2:
  // variances (1, 12), scatter norm √13, standard error √(13/3).
  EXPECT_EQ(a.samples(), 3);
  EXPECT_TRUE(a.mean().isApprox(vec({2.0, 4.0}), 1e-15));
  EXPECT_NEAR(a.scatter_norm(), std::sqrt(13.0), 1e-14);
  EXPECT_NEAR(a.standard_error_norm(), std::sqrt(13.0 / 3.0), 1e-14);
  EXPECT_TRUE(a.enough_samples());
  EXPECT_THROW(a.observe(6, 0.002, vec({1.0})), std::invalid_argument);
}

TEST(CycleAveraging, ATrendDropsTheOlderHalfAndStationaryNoiseKeepsEverything) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const Eigen::Index n = 200;  // a map of 200 entries
  auto noisy = [&](double level) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i)
      v(i) = level + 0.01 * normal(rng);
    return v;
  };
  // Stationary: twenty cycles of the same mean, no trend found, nothing dropped.
  CycleAveraging stationary(CycleAveragingSettings{}, tolerance);
  stationary.observe(1, 0.01, noisy(1.0));
  stationary.observe(2, 0.015, noisy(1.0));  // starts
  for (int k = 3; k < 22; ++k) {
    stationary.observe(k, 0.01, noisy(1.0));
    EXPECT_FALSE(stationary.trend_found()) << "cycle " << k;
  }
  EXPECT_EQ(stationary.samples(), 20);
  EXPECT_EQ(stationary.dropped(), 0);
  // The mean's error: 0.01 / √20 per entry, so its norm about √200 x 0.01 / √20 = 0.0316.
  EXPECT_NEAR(stationary.standard_error_norm(), 0.01 * std::sqrt(200.0 / 20.0), 0.004);
  EXPECT_LT((stationary.mean().array() - 1.0).matrix().norm(), 0.05);

  // A step of three noise standard deviations after three cycles (the wake went into another
  // state): found once the newer half holds the new state, then the older half goes and the
  // mean follows the new level. (The test's yardstick is three standard errors of the halves'
  // difference, so that two or three samples per half do not throw away good data by chance.)
  CycleAveraging step(CycleAveragingSettings{}, tolerance);
  step.observe(1, 0.01, noisy(1.0));
  step.observe(2, 0.015, noisy(1.0));  // starts
  step.observe(3, 0.01, noisy(1.0));
  step.observe(4, 0.01, noisy(1.0));
  EXPECT_FALSE(step.trend_found());
  int found_at = -1;
  for (int k = 5; k < 9 && found_at < 0; ++k) {
    step.observe(k, 0.01, noisy(1.03));
    if (step.trend_found()) found_at = k;
  }
  ASSERT_GE(found_at, 5);
  EXPECT_LE(found_at, 7);  // by the sixth sample, when each half holds one state
  EXPECT_GT(step.dropped(), 0);
  step.observe(found_at + 1, 0.01, noisy(1.03));
  step.observe(found_at + 2, 0.01, noisy(1.03));
  EXPECT_NEAR(step.mean().mean(), 1.03, 0.006);
}

TEST(CycleAveraging, SaveThenLoadContinuesBitForBit) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  auto sample = [&] { return vec({1.0 + normal(rng), -2.0 + normal(rng), 0.5 * normal(rng)}); };
  CycleAveraging a(CycleAveragingSettings{}, tolerance);
  a.observe(1, 0.01, sample());
  a.observe(2, 0.015, sample());
  a.observe(3, 0.01, sample());
  CycleAveraging b(CycleAveragingSettings{}, tolerance);
  b.load(nlohmann::json::parse(a.save().dump()));
  for (int k = 4; k < 9; ++k) {
    const Eigen::VectorXd s = sample();
    a.observe(k, 0.01, s);
    b.observe(k, 0.01, s);
    EXPECT_EQ(a.mean(), b.mean());
    EXPECT_EQ(a.standard_error_norm(), b.standard_error_norm());
    EXPECT_EQ(a.trend_found(), b.trend_found());
  }
  // Before the start the state still carries the last residual.
  CycleAveraging c(CycleAveragingSettings{}, tolerance), d(CycleAveragingSettings{}, tolerance);
  c.observe(2, 0.01, vec({1.0}));
  d.load(c.save());
  c.observe(3, 0.011, vec({5.0}));
  d.observe(3, 0.011, vec({5.0}));
  EXPECT_TRUE(d.active());
  EXPECT_EQ(c.mean(), d.mean());
  EXPECT_THROW(d.load(nlohmann::json::object()), std::invalid_argument);
}

TEST(CycleAveraging, OnANoisyContractionTheAveragedIterateBeatsThePlainOne) {
  // G(x) = A x + b + σ ξ with a contraction A (spectral radius 0.3, the weak dependence of
  // c_CFD − c_LL on Δc near the fixed point) and fresh noise ξ each cycle: the plain iterate
  // x^{k+1} = G(x^k) keeps an error of about σ √n / √(1 − 0.3²) in norm; the averaged one falls
  // as s/√m. With σ = 0.01 on 50 entries and m = 40, the expected error norms are 0.074 and
  // about 0.012 (the contraction adds (1 − 0.3)⁻¹ to the mean's error).
  const Eigen::Index n = 50;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  const Eigen::MatrixXd A = 0.3 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  const Eigen::VectorXd x_star = (Eigen::MatrixXd::Identity(n, n) - A).lu().solve(b);
  auto G = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g = A * x + b;
    for (Eigen::Index i = 0; i < n; ++i)
      g(i) += 0.01 * normal(rng);
    return g;
  };
  Eigen::VectorXd plain = Eigen::VectorXd::Zero(n), averaged = plain;
  CycleAveraging a(CycleAveragingSettings{}, 1e-2);
  for (int k = 0; k < 45; ++k) {
    plain = G(plain);
    const Eigen::VectorXd g = G(averaged);
    const double residual = (g - averaged).norm() / g.norm();
    a.observe(k, residual, g);
    averaged = a.active() ? a.mean() : g;
  }
  ASSERT_TRUE(a.active());
  EXPECT_GE(a.samples(), 30);
  const double plain_error = (plain - x_star).norm(), averaged_error = (averaged - x_star).norm();
  EXPECT_GT(plain_error, 0.04);
  EXPECT_LT(averaged_error, 0.03);
  // The reported standard error (of G's mean, not of x's: the contraction is not known to the
  // averaging) is of the size of the actual error.
  EXPECT_NEAR(a.standard_error_norm(), 0.01 * std::sqrt(50.0 / a.samples()), 0.004);
}

TEST(CouplerAirloadMeasure, WhileAveragingTheStandardErrorOfTheMeanIsMeasured) {
  const RelativeAirloadMeasure measure(5e-3, 2.0);
  CycleMeasurements m;
  m.airload_cfd_norm = 2.0;
  m.airload_residual_norm = 2.0 * 3e-2;  // one cycle's residual: noise, not looked at
  m.averaging_active = true;
  m.averaged_samples = 4;
  m.averaging_enough_samples = true;
  m.averaging_scatter_norm = 2.0 * 8e-3;
  m.averaged_standard_error_norm = 2.0 * 4e-3;
  const MeasureResult met = measure.measure(m);
  EXPECT_TRUE(met.met);
  EXPECT_DOUBLE_EQ(met.value, 4e-3);
  EXPECT_DOUBLE_EQ(met.noise, 8e-3);
  EXPECT_DOUBLE_EQ(met.tolerance, 5e-3);
  EXPECT_FALSE(met.noise_limited);
  EXPECT_EQ(met.averaged_samples, 4);
  // Too few samples, a trend, or an error above the tolerance: not met.
  m.averaging_enough_samples = false;
  EXPECT_FALSE(measure.measure(m).met);
  m.averaging_enough_samples = true;
  m.averaging_trend = true;
  EXPECT_FALSE(measure.measure(m).met);
  m.averaging_trend = false;
  m.averaged_standard_error_norm = 2.0 * 6e-3;
  EXPECT_FALSE(measure.measure(m).met);
  // Not averaging: the residual itself, as before.
  m.averaging_active = false;
  EXPECT_DOUBLE_EQ(measure.measure(m).value, 3e-2);
}

}  // namespace
}  // namespace rotorcouple::coupler
