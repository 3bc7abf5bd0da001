#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "tests/trim/analytic_rotor.hpp"
#include "trim/butterworth_filter.hpp"
#include "trim/filtered_trim_problem.hpp"
#include "trim/trim_error.hpp"
#include "trim/trim_solver.hpp"

using namespace rotorcouple::trim;

namespace {
constexpr double pi = std::numbers::pi;

// The analytic second-order Butterworth response H(s) = w_c^2/(s^2 + sqrt(2) w_c s + w_c^2) at
// the bilinear-transform frequency w = 2 f_s tan(pi f/f_s), with the prewarped cutoff
// w_c = 2 f_s tan(pi f_c/f_s) (butterworth_filter.hpp).
std::complex<double> analytic_response(double f, double fc, double fs) {
  const double w = 2.0 * fs * std::tan(pi * f / fs);
  const double wc = 2.0 * fs * std::tan(pi * fc / fs);
  const std::complex<double> s(0.0, w);
  return wc * wc / (s * s + std::numbers::sqrt2 * wc * s + wc * wc);
}

// Amplitude and phase of the filter's steady output for a unit sinusoid sin(2 pi f t), measured
// by projecting the output on sin and cos over a whole number of periods after the transient.
std::complex<double> measured_response(ButterworthLowPass filter, double f, int settle, int periods,
                                       int samples_per_period) {
  const double fs = filter.sample_rate_hz();
  double in_phase = 0.0, quadrature = 0.0;
  const int window = periods * samples_per_period;
  for (int k = 0; k < settle + window; ++k) {
    const double phase = 2.0 * pi * f * k / fs;
    const double y = filter.filter(std::sin(phase));
    if (k >= settle) {
      in_phase += y * std::sin(phase);
      quadrature += y * std::cos(phase);
    }
  }
  // y = |H| sin(phase + arg H) = |H| (cos(arg H) sin + sin(arg H) cos).
  return {2.0 * in_phase / window, 2.0 * quadrature / window};
}
}  // namespace

TEST(ButterworthLowPass, FrequencyResponseMatchesTheAnalyticSecondOrderResponse) {
  // f_s = 1 Hz (one sample per revolution, say), f_c = 0.05. Test frequencies f = f_s/N with an
  // integer N samples per period, so the projection window holds whole periods exactly.
  // Tolerance 1e-10: the transient decays like r^k with the pole radius r = sqrt(a2) = 0.80 here,
  // so after 400 settling samples it is ~1e-39 of its start; what is left is round-off of the
  // sums over ~1e4 samples (~1e-13).
  const double fs = 1.0, fc = 0.05;
  const ButterworthLowPass filter(fc, fs);
  ASSERT_LT(std::sqrt(filter.denominator()(2)), 0.81);
  for (int samples_per_period : {200, 40, 20, 10, 5, 3}) {
    const double f = fs / samples_per_period;
    const std::complex<double> expected = analytic_response(f, fc, fs);
    const std::complex<double> measured = measured_response(filter, f, 400, 50, samples_per_period);
    EXPECT_NEAR(std::abs(measured), std::abs(expected), 1e-10) << "f = " << f;
    EXPECT_NEAR(std::arg(measured), std::arg(expected), 1e-9) << "f = " << f;
    // The filter's own transfer function is the same response.
    EXPECT_NEAR(std::abs(filter.frequency_response(f) - expected), 0.0, 1e-13) << "f = " << f;
  }
  // At the cutoff: -3 dB and 90 deg lag, exact because of the prewarping.
  EXPECT_NEAR(std::abs(filter.frequency_response(fc)), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(std::arg(filter.frequency_response(fc)), -0.5 * pi, 1e-13);
  // Maximally flat magnitude, |H|^2 = 1/(1 + (w/w_c)^4), at the warped frequency.
  for (double f : {0.01, 0.1, 0.3}) {
    const double ratio = std::tan(pi * f / fs) / std::tan(pi * fc / fs);
    EXPECT_NEAR(std::norm(filter.frequency_response(f)), 1.0 / (1.0 + std::pow(ratio, 4)), 1e-13);
  }
  // A zero at Nyquist.
  EXPECT_NEAR(std::abs(filter.frequency_response(0.5 * fs)), 0.0, 1e-14);
}

TEST(ButterworthLowPass, UnitDcGain) {
  ButterworthLowPass filter(0.02, 1.0);
  const Eigen::Vector3d b = filter.numerator(), a = filter.denominator();
  EXPECT_NEAR(b.sum() / a.sum(), 1.0, 1e-13);
  EXPECT_NEAR(std::abs(filter.frequency_response(0.0)), 1.0, 1e-13);
  // A step from a zero state settles on the step (pole radius 0.91: 1e-14 after ~350 samples).
  double y = 0.0;
  for (int k = 0; k < 2000; ++k)
    y = filter.filter(3.5);
  EXPECT_NEAR(y, 3.5, 1e-12);
  // Primed at a value: no transient, up to the round-off of the state sums (a few ulp).
  filter.reset(-1.25);
  for (int k = 0; k < 5; ++k)
    EXPECT_NEAR(filter.filter(-1.25), -1.25, 4e-15);
}

TEST(ButterworthLowPass, RejectsACutoffAboveNyquist) {
  EXPECT_THROW(ButterworthLowPass(0.5, 1.0), TrimInputError);
  EXPECT_THROW(ButterworthLowPass(0.0, 1.0), TrimInputError);
  EXPECT_THROW(ButterworthLowPass(0.1, -1.0), TrimInputError);
}

TEST(ResidualFilter, FiltersEachChannelAndPrimesOnTheFirstSample) {
  ResidualFilter filter(2, 0.05, 1.0);
  const Eigen::Vector2d first(0.3, -2.0);
  EXPECT_LT((filter.filter(first) - first).cwiseAbs().maxCoeff(), 1e-15);
  // Channel 0 gets a sinusoid at f_s/5 on top of its mean: after settling, the output deviates
  // from the mean by |H(f_s/5)| times the amplitude.
  const double amplitude = 1e-2;
  double largest = 0.0;
  for (int k = 1; k < 2000; ++k) {
    const Eigen::Vector2d y =
        filter.filter(Eigen::Vector2d(0.3 + amplitude * std::sin(2.0 * pi * k / 5.0), -2.0));
    if (k > 400) largest = std::max(largest, std::fabs(y(0) - 0.3));
    EXPECT_NEAR(y(1), -2.0, 1e-14);
  }
  const double gain = std::abs(analytic_response(0.2, 0.05, 1.0));
  // The sampled peak of a sinusoid at 5 samples per period is within cos(pi/5) of its amplitude.
  EXPECT_LE(largest, gain * amplitude * (1.0 + 1e-9));
  EXPECT_GE(largest, gain * amplitude * std::cos(pi / 5.0) * (1.0 - 1e-9));
  EXPECT_THROW((void)filter.filter(Eigen::Vector3d::Zero()), std::invalid_argument);
}

// A filter restored from another's state continues it exactly (a restarted tight coupling).
TEST(ResidualFilter, ARestoredStateContinuesTheFilterExactly) {
  ResidualFilter a(2, 0.05, 1.0), b(2, 0.05, 1.0);
  for (int k = 0; k < 37; ++k)
    (void)a.filter(Eigen::Vector2d(std::sin(0.3 * k), std::cos(0.7 * k)));
  b.set_state(a.primed(), a.state());
  for (int k = 37; k < 60; ++k) {
    const Eigen::Vector2d x(std::sin(0.3 * k), std::cos(0.7 * k));
    const Eigen::VectorXd ya = a.filter(x), yb = b.filter(x);
    EXPECT_EQ(ya(0), yb(0));
    EXPECT_EQ(ya(1), yb(1));
  }
  EXPECT_THROW(b.set_state(true, {{0.0, 0.0}}), std::invalid_argument);
}

TEST(FilteredTrimProblem, NewtonTrimsANoisyModelThroughTheFilter) {
  // The analytic rotor with a fluctuation on every achieved quantity that changes from sample to
  // sample (an unsteady CFD's blade-passage content, here at f_s/4), of 1e-4 in scaled units.
  // Unfiltered, the finite-difference Jacobian would see noise/h = 1e-4/1.7e-4 ~ 0.6 per rad on
  // slopes of O(1): useless. Filtered with f_c = f_s/50 over 200 samples per evaluation, the
  // fluctuation is attenuated to |H(f_s/4)| = 4e-3 (plus a transient of 1e-8), ~4e-7 scaled.
  using namespace rotorcouple::trim::test;
  const AnalyticRotor rotor;
  long sample = 0;
  const double noise = 1e-4;
  FunctionTrimProblem noisy(wind_tunnel_definition(trimmed_CT), [&](const Eigen::VectorXd& x) {
    ModelOutput out = wind_tunnel_output(rotor, x);
    const double fluctuation = noise * std::sin(0.5 * pi * static_cast<double>(sample) + 0.3);
    ++sample;
    out.achieved(0) += trimmed_CT * fluctuation;  // CT is scaled by trimmed_CT
    out.achieved(1) += fluctuation;
    out.achieved(2) -= fluctuation;
    return out;
  });
  const double fs = 1.0, fc = 0.02;
  const double attenuation = std::abs(analytic_response(0.25, fc, fs));
  ASSERT_LT(attenuation, 5e-3);
  FilteredTrimProblem filtered(noisy, fc, fs, 200);

  TrimOptions options;
  options.tolerance = 1e-5;  // the noise floor after filtering is ~4e-7; 1e-5 is well above it
  const TrimResult r = make_trim_solver("newton")->solve(filtered, options);
  EXPECT_TRUE(r.converged) << r.reason;
  EXPECT_EQ(noisy.evaluations(), 200 * filtered.evaluations());
  EXPECT_EQ(r.model_evaluations, filtered.evaluations());
  // The true (noise-free) residual at the trim is within tolerance plus the filtered noise.
  FunctionTrimProblem clean(wind_tunnel_definition(trimmed_CT),
                            [&](const Eigen::VectorXd& x) { return wind_tunnel_output(rotor, x); });
  EXPECT_LT(clean.evaluate(r.x).residual_norm(), options.tolerance + 2.0 * attenuation * noise);
  EXPECT_LT((r.x - rotor.exact_root(trimmed_CT)).cwiseAbs().maxCoeff(), 1e-4);
}
