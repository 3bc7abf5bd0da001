#pragma once
// Steady-state detection of the actuator-disk flow (docs/lbm.md "Steady state"): disk-mean
// quantities (thrust, mean inflow of every rotor) are sampled every few steps into a moving
// window; the flow counts as steady when, for every quantity, both the standard deviation over
// a full window and the drift (mean of the newer half minus mean of the older half) are below
// tolerance x |mean| (a quantity whose mean is ~0 is measured against the scale given for it
// instead). The drift term matters: a flow that still creeps towards its steady state (a hover
// wake whose starting vortex is still leaving) has a small scatter but a steady trend. The maps
// returned to the coupler are averaged over the same window (MovingWindow of packed vectors), so
// that an unsteady wake still gives time-averaged loads.

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <utility>
#include <vector>

namespace rotorcouple::lbm {

// The last `capacity` vectors pushed (all of one length), with their mean and standard
// deviation per entry.
class MovingWindow {
 public:
  explicit MovingWindow(std::size_t capacity = 1);
  void push(const Eigen::VectorXd& sample);  // std::invalid_argument on a length change
  void clear();
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return samples_.size(); }
  bool full() const { return samples_.size() == capacity_; }
  Eigen::VectorXd mean() const;                // empty vector when no sample
  Eigen::VectorXd standard_deviation() const;  // population std (1/n)
  // Mean of the newer half minus mean of the older half (n/2 samples each; the middle sample
  // of an odd count is left out): a drift that the standard deviation alone would miss.
  Eigen::VectorXd half_difference() const;  // empty vector below 2 samples
  const std::deque<Eigen::VectorXd>& samples() const { return samples_; }  // oldest first

 private:
  std::size_t capacity_;
  std::deque<Eigen::VectorXd> samples_;
};

class SteadyStateDetector {
 public:
  // window_samples >= 2; tolerance > 0; scales: one entry per quantity, the smallest |mean|
  // that the std is compared with (guards quantities that are ~0, e.g. the inflow of a rotor
  // in edgewise flight; use a typical magnitude of the quantity times a small factor).
  SteadyStateDetector(std::size_t window_samples, double tolerance, Eigen::VectorXd scales);

  void add(const Eigen::VectorXd& quantities);
  void reset() { window_.clear(); }
  // max over quantities of max(std, |drift|) / max(|mean|, scale); +infinity until the window
  // is full.
  double measure() const;
  bool steady() const { return window_.full() && measure() < tolerance_; }
  double tolerance() const { return tolerance_; }
  const MovingWindow& window() const { return window_; }

 private:
  MovingWindow window_;
  double tolerance_;
  Eigen::VectorXd scales_;
};

// Estimated steps until the steady-state measure falls below the tolerance, for the progress
// display: the measure of a flow settling toward its steady state decays roughly exponentially
// (the slowest mode of the start-up transient), so log(measure) is fitted by least squares
// against the step over the last `capacity` points and extrapolated to log(tolerance).
class ConvergenceEstimate {
 public:
  explicit ConvergenceEstimate(std::size_t capacity = 32);
  // Non-finite or non-positive measures (window not yet full) are ignored.
  void add(double step, double measure);
  void clear() { points_.clear(); }
  // Steps still needed (>= 0); NaN while fewer than 4 points are known or while the measure
  // does not decrease (no estimate).
  double steps_left(double tolerance) const;

 private:
  std::size_t capacity_;
  std::deque<std::pair<double, double>> points_;  // (step, log measure)
};

}  // namespace rotorcouple::lbm
