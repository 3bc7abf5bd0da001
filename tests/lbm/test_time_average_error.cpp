// Standard error of a time average (solvers/lbm/time_average_error.hpp) against the AR(1)
// process, whose autocorrelation time and variance of the mean are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>

#include "solvers/lbm/time_average_error.hpp"

namespace rotorcouple::lbm {
namespace {

// x_t = phi x_{t-1} + e_t, e_t ~ N(0, 1), started from its stationary distribution
// (variance 1 / (1 - phi^2)).
std::deque<Eigen::VectorXd> ar1(std::mt19937_64& rng, double phi, int n, double offset = 0.0) {
  std::normal_distribution<double> normal;
  std::deque<Eigen::VectorXd> out;
  double x = normal(rng) / std::sqrt(1.0 - phi * phi);
  for (int t = 0; t < n; ++t) {
    x = phi * x + normal(rng);
    out.push_back(Eigen::VectorXd::Constant(1, x + offset));
  }
  return out;
}

// Var(mean of N samples) of the stationary AR(1): sigma^2 / N (1 + 2 sum_t (1 - t/N) phi^t)
// (e.g. Priestley, Spectral Analysis and Time Series, 1981, eq. 5.3.6 for a correlated mean).
double exact_variance_of_mean(double phi, int n) {
  const double sigma2 = 1.0 / (1.0 - phi * phi);
  double sum = 1.0;
  for (int t = 1; t < n; ++t)
    sum += 2.0 * (1.0 - static_cast<double>(t) / n) * std::pow(phi, t);
  return sigma2 * sum / n;
}

TEST(LbmTimeAverageError, Ar1VarianceOfTheMeanAndAutocorrelationTime) {
  // phi = 0.9: tau_int = (1 + phi) / (2 (1 - phi)) = 9.5 samples. With N = 4000 and the
  // automatic window (M ~ 6 tau = 57) Sokal's estimate has a relative bias of about
  // -(2M + 1) / N = -3 % (the mean subtracted from every lag) and a relative standard deviation
  // of sqrt(2 (2M + 1) / N) = 24 % per realisation (Sokal 1996, eq. 3.19), 1.7 % for the mean of
  // 200 realisations: the average estimate must lie within -3 % - 3 x 1.7 % = -8 % and
  // +5 % of the exact value.
  const double phi = 0.9;
  const int n = 4000;
  const int realisations = 200;
  std::mt19937_64 rng(20261225);
  double se2_sum = 0.0, tau_sum = 0.0;
  int reliable = 0;
  for (int k = 0; k < realisations; ++k) {
    const MeanWithError e = mean_with_error(ar1(rng, phi, n));
    se2_sum += e.standard_error(0) * e.standard_error(0);
    tau_sum += e.tau.tau_int;
    reliable += e.tau.reliable ? 1 : 0;
  }
  const double ratio = se2_sum / realisations / exact_variance_of_mean(phi, n);
  EXPECT_GT(ratio, 0.92);
  EXPECT_LT(ratio, 1.05);
  EXPECT_NEAR(tau_sum / realisations / 9.5, 1.0, 0.06);
  EXPECT_EQ(reliable, realisations);  // the window (~57 lags) fits in N / 4 = 1000
}

TEST(LbmTimeAverageError, UncorrelatedSeriesHasTheTextbookError) {
  // White noise: tau_int = 1/2, SE = sigma / sqrt(N) (to the estimate's scatter, ~5 % here).
  std::mt19937_64 rng(7);
  const MeanWithError e = mean_with_error(ar1(rng, 0.0, 2000, 3.0));
  EXPECT_NEAR(e.mean(0), 3.0, 4.0 / std::sqrt(2000.0));
  EXPECT_NEAR(e.standard_error(0) * std::sqrt(2000.0), 1.0, 0.1);
  EXPECT_NEAR(e.tau.tau_int, 0.5, 0.1);
}

TEST(LbmTimeAverageError, RecordShorterThanItsCorrelationIsFlaggedUnreliable) {
  // A record that is one slow swing (here a straight ramp of 40 samples: its sample
  // autocorrelation falls only linearly) leaves no window M >= 6 tau_int within N / 4 = 10 lags.
  // (A short record of a slow random series can look uncorrelated instead: the estimate then
  // understates the error, a limit of any estimate from the record alone; the drift test and a
  // record of several windows are the guard, docs/lbm.md.)
  std::deque<Eigen::VectorXd> ramp;
  for (int t = 0; t < 40; ++t)
    ramp.push_back(Eigen::VectorXd::Constant(1, 1.0 + 0.01 * t));
  const MeanWithError e = mean_with_error(ramp);
  EXPECT_FALSE(e.tau.reliable);
  EXPECT_EQ(e.tau.window, 10);
  // Fewer than 4 samples: no estimate at all.
  std::deque<Eigen::VectorXd> three(3, Eigen::VectorXd::Ones(2));
  EXPECT_TRUE(std::isinf(mean_with_error(three).standard_error(1)));
}

TEST(LbmTimeAverageError, VectorSeriesWeightsTheTraceAutocovariance) {
  // Entry 0 correlated (phi 0.9, tau 9.5), entry 1 white noise. With weights (1, 0) the common
  // tau is entry 0's; entry 1's error is then overstated by sqrt(tau_0 / 0.5) (the documented
  // price of one tau per map), with weights (0, 1) it is entry 1's.
  std::mt19937_64 rng(11);
  const int n = 20000;
  std::deque<Eigen::VectorXd> a = ar1(rng, 0.9, n), b = ar1(rng, 0.0, n), both;
  for (int t = 0; t < n; ++t)
    both.push_back(
        (Eigen::VectorXd(2) << a[static_cast<std::size_t>(t)](0), b[static_cast<std::size_t>(t)](0))
            .finished());
  const MeanWithError first = mean_with_error(both, Eigen::Vector2d(1.0, 0.0));
  const MeanWithError second = mean_with_error(both, Eigen::Vector2d(0.0, 1.0));
  EXPECT_NEAR(first.tau.tau_int, 9.5, 1.0);
  EXPECT_NEAR(second.tau.tau_int, 0.5, 0.1);
  EXPECT_NEAR(first.standard_error(0), std::sqrt(exact_variance_of_mean(0.9, n)),
              0.1 * std::sqrt(exact_variance_of_mean(0.9, n)));
  EXPECT_THROW(mean_with_error(both, Eigen::Vector3d::Ones()), std::invalid_argument);
}

TEST(LbmBlockedSeries, BlocksKeepTheMeanAndTheError) {
  // 10 000 samples in at most 64 blocks: the blocks hold 256 samples each (9984 samples), their
  // mean is the mean of those samples, and the error from 39 block means agrees with the error
  // from the raw series to the scatter of a 39-block estimate (about 25 %).
  std::mt19937_64 rng(5);
  const std::deque<Eigen::VectorXd> raw = ar1(rng, 0.9, 10000, 2.0);
  BlockedSeries blocked(64);
  for (const Eigen::VectorXd& s : raw)
    blocked.push(s);
  EXPECT_EQ(blocked.block_length(), 256u);
  EXPECT_EQ(blocked.samples(), 39u * 256u);
  double sum = 0.0;
  for (std::size_t t = 0; t < blocked.samples(); ++t)
    sum += raw[t](0);
  const MeanWithError from_blocks = blocked.statistics();
  EXPECT_NEAR(from_blocks.mean(0), sum / static_cast<double>(blocked.samples()), 1e-12);
  const double exact = std::sqrt(exact_variance_of_mean(0.9, 9984));
  EXPECT_NEAR(from_blocks.standard_error(0), exact, 0.35 * exact);
  blocked.drop_older_half();
  EXPECT_EQ(blocked.samples(), 20u * 256u);
  EXPECT_THROW(blocked.push(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(BlockedSeries(7), std::invalid_argument);
}

TEST(LbmDriftTest, StationaryNoiseIsStationaryAndATrendIsNot) {
  // AR(1) noise of standard deviation 2.3 about 100 (relative scatter 2 %, far above a
  // tolerance of 1e-4, so only the statistical allowance can accept it; standard error of the
  // mean 0.22, allowance for the half difference 3 x 2 x 0.22 = 1.3): stationary. The same noise
  // on a ramp of 5e-3 per sample (half difference 5): not stationary.
  std::mt19937_64 rng(13);
  const std::deque<Eigen::VectorXd> noise = ar1(rng, 0.9, 2000, 100.0);
  BlockedSeries flat(128), ramp(128);
  for (std::size_t t = 0; t < noise.size(); ++t) {
    flat.push(noise[t]);
    ramp.push(noise[t] + Eigen::VectorXd::Constant(1, 5e-3 * static_cast<double>(t)));
  }
  const Eigen::VectorXd scale = Eigen::VectorXd::Constant(1, 1e-6);
  const DriftTest a = drift_test(flat, scale, 1e-4);
  EXPECT_TRUE(a.enough_samples);
  EXPECT_TRUE(a.stationary) << a.worst_ratio;
  EXPECT_LT(a.worst_ratio, 1.0);
  const DriftTest b = drift_test(ramp, scale, 1e-4);
  EXPECT_TRUE(b.enough_samples);
  EXPECT_FALSE(b.stationary) << b.worst_ratio;
  BlockedSeries few(128);
  for (int t = 0; t < 7; ++t)
    few.push(Eigen::VectorXd::Ones(1));
  EXPECT_FALSE(drift_test(few, scale, 1e-4).enough_samples);
}

}  // namespace
}  // namespace rotorcouple::lbm
