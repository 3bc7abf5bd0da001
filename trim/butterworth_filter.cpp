#include "trim/butterworth_filter.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "airloads/input_error.hpp"
#include "trim/trim_error.hpp"

namespace rotorcouple::trim {
namespace {}  // namespace

ButterworthLowPass::ButterworthLowPass(double cutoff_hz, double sample_rate_hz)
    : cutoff_hz_(cutoff_hz), sample_rate_hz_(sample_rate_hz) {
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz))
    throw TrimInputError("", "/trim/filter/sample_rate_hz", significant_text(sample_rate_hz, 10),
                         "a sample rate > 0 (Hz; samples per revolution times the rotor "
                         "frequency, or 1/time step)");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz))
    throw TrimInputError("", "/trim/filter/cutoff_hz", significant_text(cutoff_hz, 10),
                         "a cutoff frequency in (0, " + significant_text(0.5 * sample_rate_hz, 10) +
                             ") Hz (below the Nyquist frequency)");
  const double K = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  const double K2 = K * K;
  const double D = 1.0 + std::numbers::sqrt2 * K + K2;
  b0_ = K2 / D;
  b1_ = 2.0 * K2 / D;
  b2_ = K2 / D;
  a1_ = 2.0 * (K2 - 1.0) / D;
  a2_ = (1.0 - std::numbers::sqrt2 * K + K2) / D;
}

void ButterworthLowPass::reset(double value) noexcept {
  // Steady state of the transposed direct form for constant input u and output y = u (the DC
  // gain is one): s2 = (b2 - a2) u, s1 = (b1 - a1) u + s2.
  s2_ = (b2_ - a2_) * value;
  s1_ = (b1_ - a1_) * value + s2_;
}

std::complex<double> ButterworthLowPass::frequency_response(double frequency_hz) const noexcept {
  const std::complex<double> z_inv =
      std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz / sample_rate_hz_);
  return (b0_ + z_inv * (b1_ + z_inv * b2_)) / (1.0 + z_inv * (a1_ + z_inv * a2_));
}

ResidualFilter::ResidualFilter(Eigen::Index channels, double cutoff_hz, double sample_rate_hz) {
  if (channels < 1)
    throw TrimInputError("", "/trim/filter", std::to_string(channels) + " channels",
                         "at least one channel");
  filters_.assign(static_cast<std::size_t>(channels),
                  ButterworthLowPass(cutoff_hz, sample_rate_hz));
}

Eigen::VectorXd ResidualFilter::filter(const Eigen::VectorXd& sample) {
  if (sample.size() != channels())
    throw std::invalid_argument("ResidualFilter: sample of size " + std::to_string(sample.size()) +
                                " for " + std::to_string(channels()) + " channels");
  Eigen::VectorXd out(sample.size());
  for (Eigen::Index i = 0; i < sample.size(); ++i) {
    ButterworthLowPass& f = filters_[static_cast<std::size_t>(i)];
    if (!primed_) f.reset(sample(i));
    out(i) = f.filter(sample(i));
  }
  primed_ = true;
  return out;
}

std::vector<std::array<double, 2>> ResidualFilter::state() const {
  std::vector<std::array<double, 2>> out;
  for (const ButterworthLowPass& f : filters_)
    out.push_back(f.state());
  return out;
}

void ResidualFilter::set_state(bool primed, const std::vector<std::array<double, 2>>& states) {
  if (states.size() != filters_.size())
    throw std::invalid_argument("ResidualFilter: state of " + std::to_string(states.size()) +
                                " channels for " + std::to_string(filters_.size()) + " channels");
  for (std::size_t i = 0; i < states.size(); ++i)
    filters_[i].set_state(states[i]);
  primed_ = primed;
}

}  // namespace rotorcouple::trim
