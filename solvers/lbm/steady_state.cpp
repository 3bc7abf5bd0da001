#include "solvers/lbm/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotorcouple::lbm {

MovingWindow::MovingWindow(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ < 1) throw std::invalid_argument("MovingWindow: capacity must be at least 1");
}

void MovingWindow::push(const Eigen::VectorXd& sample) {
  if (!samples_.empty() && samples_.front().size() != sample.size()) {
    throw std::invalid_argument("MovingWindow: sample of length " + std::to_string(sample.size()) +
                                ", expected " + std::to_string(samples_.front().size()));
  }
  if (samples_.size() == capacity_) samples_.pop_front();
  samples_.push_back(sample);
}

void MovingWindow::clear() {
  samples_.clear();
}

Eigen::VectorXd MovingWindow::mean() const {
  if (samples_.empty()) return {};
  Eigen::VectorXd m = Eigen::VectorXd::Zero(samples_.front().size());
  for (const Eigen::VectorXd& s : samples_)
    m += s;
  return m / static_cast<double>(samples_.size());
}

Eigen::VectorXd MovingWindow::standard_deviation() const {
  if (samples_.empty()) return {};
  const Eigen::VectorXd m = mean();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.size());
  // Two-pass (deviations from the mean) rather than E[x^2] - E[x]^2: the deviations are many
  // orders of magnitude below the mean near steady state and would cancel away.
  for (const Eigen::VectorXd& s : samples_)
    v += (s - m).cwiseAbs2();
  return (v / static_cast<double>(samples_.size())).cwiseSqrt();
}

Eigen::VectorXd MovingWindow::half_difference() const {
  if (samples_.size() < 2) return {};
  const std::size_t half = samples_.size() / 2;
  Eigen::VectorXd older = Eigen::VectorXd::Zero(samples_.front().size());
  Eigen::VectorXd newer = older;
  for (std::size_t n = 0; n < half; ++n)
    older += samples_[n];
  for (std::size_t n = samples_.size() - half; n < samples_.size(); ++n)
    newer += samples_[n];
  return (newer - older) / static_cast<double>(half);
}

SteadyStateDetector::SteadyStateDetector(std::size_t window_samples, double tolerance,
                                         Eigen::VectorXd scales)
    : window_(window_samples), tolerance_(tolerance), scales_(std::move(scales)) {
  if (window_samples < 2)
    throw std::invalid_argument("SteadyStateDetector: the window needs at least 2 samples");
  if (!(tolerance > 0.0)) throw std::invalid_argument("SteadyStateDetector: tolerance must be > 0");
  for (Eigen::Index i = 0; i < scales_.size(); ++i) {
    if (!(scales_(i) > 0.0) || !std::isfinite(scales_(i)))
      throw std::invalid_argument("SteadyStateDetector: scale " + std::to_string(i) +
                                  " must be finite and > 0");
  }
}

void SteadyStateDetector::add(const Eigen::VectorXd& quantities) {
  if (quantities.size() != scales_.size()) {
    throw std::invalid_argument("SteadyStateDetector: " + std::to_string(quantities.size()) +
                                " quantities, expected " + std::to_string(scales_.size()));
  }
  window_.push(quantities);
}

double SteadyStateDetector::measure() const {
  if (!window_.full()) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd m = window_.mean();
  const Eigen::VectorXd s = window_.standard_deviation();
  const Eigen::VectorXd d = window_.half_difference();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double v = std::max(s(i), std::abs(d(i))) / std::max(std::abs(m(i)), scales_(i));
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, v);
  }
  return worst;
}

ConvergenceEstimate::ConvergenceEstimate(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ < 4) throw std::invalid_argument("ConvergenceEstimate: capacity must be >= 4");
}

void ConvergenceEstimate::add(double step, double measure) {
  if (!(measure > 0.0) || !std::isfinite(measure) || !std::isfinite(step)) return;
  if (points_.size() == capacity_) points_.pop_front();
  points_.emplace_back(step, std::log(measure));
}

double ConvergenceEstimate::steps_left(double tolerance) const {
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  if (points_.size() < 4 || !(tolerance > 0.0)) return none;
  const auto n = static_cast<double>(points_.size());
  double st = 0.0, sl = 0.0;
  for (const auto& [t, l] : points_) {
    st += t;
    sl += l;
  }
  const double tm = st / n, lm = sl / n;
  double stt = 0.0, stl = 0.0;
  for (const auto& [t, l] : points_) {
    stt += (t - tm) * (t - tm);
    stl += (t - tm) * (l - lm);
  }
  if (!(stt > 0.0)) return none;
  const double slope = stl / stt;  // d log(measure) / d step
  if (!(slope < 0.0)) return none;
  // From the fitted line at the latest step, not from the latest (noisy) point.
  const double t_last = points_.back().first;
  const double l_last = lm + slope * (t_last - tm);
  return std::max(0.0, (std::log(tolerance) - l_last) / slope);
}

}  // namespace rotorcouple::lbm
