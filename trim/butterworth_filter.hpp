#pragma once
// Second-order Butterworth low-pass filter for noisy residuals (docs/trim.md §3.4): an unsteady
// CFD returns loads that fluctuate from one sample (time step or revolution) to the next; the
// trim should see their running mean, not the fluctuation.
//
// Design. Analog prototype H(s) = w_c^2/(s^2 + sqrt(2) w_c s + w_c^2) (maximally flat,
// |H(j w)|^2 = 1/(1 + (w/w_c)^4)), discretised by the bilinear transform
// s = (2/T)(1 - z^-1)/(1 + z^-1) with prewarping w_c = (2/T) tan(pi f_c T), T = 1/f_s
// (Oppenheim & Schafer, Discrete-Time Signal Processing, 3rd ed. 2010, §7.2). With
// K = tan(pi f_c/f_s):
//
//   H(z) = (b0 + b1 z^-1 + b2 z^-2)/(1 + a1 z^-1 + a2 z^-2),
//   b0 = b2 = K^2/D, b1 = 2 K^2/D, a1 = 2 (K^2 - 1)/D, a2 = (1 - sqrt(2) K + K^2)/D,
//   D = 1 + sqrt(2) K + K^2.
//
// Cutoff definition: f_c is the -3 dB frequency, |H| = 1/sqrt(2), of the discrete filter itself
// (prewarping makes it exact, not only of the prototype). The discrete response at frequency f
// is the prototype's at the warped frequency, H_d(e^{j 2 pi f T}) = H((2j/T) tan(pi f T)): unit
// gain at DC, a zero at Nyquist, 90 deg phase lag at f_c.

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <vector>

namespace rotorcouple::trim {

class ButterworthLowPass {
 public:
  // Throws TrimInputError unless sample_rate_hz > 0 and 0 < cutoff_hz < sample_rate_hz/2.
  ButterworthLowPass(double cutoff_hz, double sample_rate_hz);

  // One sample in, one filtered sample out (direct form II transposed).
  double filter(double input) noexcept {
    const double output = b0_ * input + s1_;
    s1_ = b1_ * input - a1_ * output + s2_;
    s2_ = b2_ * input - a2_ * output;
    return output;
  }
  // The state of a filter that has seen `value` forever: the next output for input `value` is
  // `value` (no start-up transient from zero).
  void reset(double value = 0.0) noexcept;

  // Response of the discrete filter at frequency f (Hz), from its coefficients.
  std::complex<double> frequency_response(double frequency_hz) const noexcept;

  // The two delay states (s1, s2), for a restart that continues the filter exactly.
  std::array<double, 2> state() const noexcept { return {s1_, s2_}; }
  void set_state(const std::array<double, 2>& state) noexcept {
    s1_ = state[0];
    s2_ = state[1];
  }

  double cutoff_hz() const noexcept { return cutoff_hz_; }
  double sample_rate_hz() const noexcept { return sample_rate_hz_; }
  Eigen::Vector3d numerator() const noexcept { return {b0_, b1_, b2_}; }    // b0, b1, b2
  Eigen::Vector3d denominator() const noexcept { return {1.0, a1_, a2_}; }  // 1, a1, a2

 private:
  double cutoff_hz_;
  double sample_rate_hz_;
  double b0_ = 0.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double s1_ = 0.0, s2_ = 0.0;
};

// One ButterworthLowPass per channel (one per target, say), for use inside a coupling or trim
// loop: call filter() once per sample with the current residual vector. The first sample after
// construction or reset() primes every channel at that value, so a loop that starts from a
// converged state does not see the filter's step response.
class ResidualFilter {
 public:
  ResidualFilter(Eigen::Index channels, double cutoff_hz, double sample_rate_hz);
  // Throws std::invalid_argument if the size differs from the number of channels.
  Eigen::VectorXd filter(const Eigen::VectorXd& sample);
  void reset() noexcept { primed_ = false; }
  // Whether a sample has been seen since construction or reset(), and every channel's delay
  // states: with set_state a restarted loop continues the filters exactly.
  bool primed() const noexcept { return primed_; }
  std::vector<std::array<double, 2>> state() const;
  // Throws std::invalid_argument if the size differs from the number of channels.
  void set_state(bool primed, const std::vector<std::array<double, 2>>& states);
  Eigen::Index channels() const noexcept { return static_cast<Eigen::Index>(filters_.size()); }
  const ButterworthLowPass& design() const { return filters_.front(); }

 private:
  std::vector<ButterworthLowPass> filters_;
  bool primed_ = false;
};

}  // namespace rotorcouple::trim
