#include "solvers/lbm/time_average_error.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace rotorcouple::lbm {
namespace {

// Sokal's automatic window over a lazily computed autocovariance gamma(t), t = 0..max_lag.
AutocorrelationTime automatic_window(const std::function<double(int)>& gamma, int max_lag,
                                     double c) {
  AutocorrelationTime out;
  const double g0 = gamma(0);
  if (!(g0 > 0.0) || max_lag < 1) {
    out.reliable = g0 == 0.0;  // a constant series: no error at all
    return out;
  }
  double tau = 0.5;
  for (int m = 1; m <= max_lag; ++m) {
    tau += gamma(m) / g0;
    out.window = m;
    if (static_cast<double>(m) >= c * tau) {
      out.reliable = true;
      break;
    }
  }
  // Anticorrelated sums may fall below 1/2 (or even below 0 with noise): keep the uncorrelated
  // value as the floor, which never understates the error of a positively correlated series.
  out.tau_int = std::max(tau, 0.5);
  return out;
}

}  // namespace

AutocorrelationTime integrated_autocorrelation_time(const Eigen::VectorXd& gamma, int max_lag,
                                                    double c) {
  if (max_lag < 0 || gamma.size() <= max_lag)
    throw std::invalid_argument("integrated_autocorrelation_time: " + std::to_string(gamma.size()) +
                                " autocovariances for max_lag " + std::to_string(max_lag));
  return automatic_window([&](int t) { return gamma(t); }, max_lag, c);
}

MeanWithError mean_with_error(const std::deque<Eigen::VectorXd>& samples,
                              const Eigen::VectorXd& weights) {
  MeanWithError out;
  out.samples = samples.size();
  if (samples.empty()) return out;
  const Eigen::Index p = samples.front().size();
  if (weights.size() != 0 && weights.size() != p)
    throw std::invalid_argument("mean_with_error: " + std::to_string(weights.size()) +
                                " weights for samples of length " + std::to_string(p));
  const auto n = static_cast<double>(samples.size());
  out.mean = Eigen::VectorXd::Zero(p);
  for (const Eigen::VectorXd& s : samples)
    out.mean += s;
  out.mean /= n;
  if (samples.size() < 4) {
    out.standard_error = Eigen::VectorXd::Constant(p, std::numeric_limits<double>::infinity());
    return out;
  }
  // Weighted deviations; the per-entry variance (1/N, two-pass) and the trace autocovariance.
  std::vector<Eigen::VectorXd> dev;
  dev.reserve(samples.size());
  Eigen::VectorXd variance = Eigen::VectorXd::Zero(p);
  for (const Eigen::VectorXd& s : samples) {
    dev.push_back(s - out.mean);
    variance += dev.back().cwiseAbs2();
    if (weights.size() != 0) dev.back().array() *= weights.array();
  }
  variance /= n;
  const auto gamma = [&](int t) {
    double sum = 0.0;
    for (std::size_t s = 0; s + static_cast<std::size_t>(t) < dev.size(); ++s)
      sum += dev[s].dot(dev[s + static_cast<std::size_t>(t)]);
    return sum / n;
  };
  out.tau = automatic_window(gamma, static_cast<int>(samples.size() / 4), 6.0);
  out.standard_error = (2.0 * out.tau.tau_int * variance / n).cwiseSqrt();
  return out;
}

BlockedSeries::BlockedSeries(std::size_t capacity) : capacity_(capacity) {
  if (capacity_ < 8 || capacity_ % 2 != 0)
    throw std::invalid_argument("BlockedSeries: capacity " + std::to_string(capacity_) +
                                ", expected an even number >= 8");
}

void BlockedSeries::push(const Eigen::VectorXd& sample) {
  const Eigen::Index p = blocks_.empty() ? partial_sum_.size() : blocks_.front().size();
  if ((partial_count_ > 0 || !blocks_.empty()) && sample.size() != p)
    throw std::invalid_argument("BlockedSeries: sample of length " + std::to_string(sample.size()) +
                                ", expected " + std::to_string(p));
  if (partial_count_ == 0)
    partial_sum_ = sample;
  else
    partial_sum_ += sample;
  if (++partial_count_ < block_length_) return;
  blocks_.push_back(partial_sum_ / static_cast<double>(block_length_));
  partial_count_ = 0;
  if (blocks_.size() == capacity_) merge_pairs();
}

void BlockedSeries::merge_pairs() {
  std::deque<Eigen::VectorXd> merged;
  for (std::size_t b = 0; b + 1 < blocks_.size(); b += 2)
    merged.push_back(0.5 * (blocks_[b] + blocks_[b + 1]));
  blocks_ = std::move(merged);
  block_length_ *= 2;
}

void BlockedSeries::clear() {
  blocks_.clear();
  partial_count_ = 0;
  block_length_ = 1;
}

void BlockedSeries::drop_older_half() {
  const std::size_t drop = blocks_.size() / 2;
  blocks_.erase(blocks_.begin(), blocks_.begin() + static_cast<std::ptrdiff_t>(drop));
}

DriftTest drift_test(const BlockedSeries& series, const Eigen::VectorXd& scales, double tolerance,
                     double z) {
  DriftTest out;
  const std::deque<Eigen::VectorXd>& b = series.blocks();
  if (b.size() < 8) return out;
  out.enough_samples = true;
  const MeanWithError all = series.statistics();
  const std::size_t half = b.size() / 2;
  Eigen::VectorXd older = Eigen::VectorXd::Zero(all.mean.size());
  Eigen::VectorXd newer = older;
  for (std::size_t k = 0; k < half; ++k) {
    older += b[k];
    newer += b[b.size() - half + k];
  }
  const Eigen::VectorXd drift = (newer - older) / static_cast<double>(half);
  for (Eigen::Index i = 0; i < drift.size(); ++i) {
    const double scale = std::max(std::abs(all.mean(i)), i < scales.size() ? scales(i) : 0.0);
    // Each half has about twice the variance of the whole mean: Var(d) = 2 x 2 Var(mean).
    const double allowed = std::max(z * 2.0 * all.standard_error(i), tolerance * scale);
    const double ratio = allowed > 0.0
                             ? std::abs(drift(i)) / allowed
                             : (drift(i) == 0.0 ? 0.0 : std::numeric_limits<double>::infinity());
    out.worst_ratio = std::max(out.worst_ratio, ratio);
  }
  out.stationary = all.tau.reliable && out.worst_ratio <= 1.0;
  return out;
}

}  // namespace rotorcouple::lbm
