#pragma once
// Averaging of the delta-airload iteration over cycles, for a CFD whose result is a time average
// of an unsteady wake (docs/coupler.md §2.3).
//
// Each cycle gives G^n = Δc^n + (c_CFD^n − c_total^n) = c_CFD^n − c_LL^n, the correction that the
// plain iteration would take next. When c_CFD carries a sampling error larger than the coupling
// tolerance, no accelerator can bring the residual below it: every cycle draws a new error, and a
// quasi-Newton step amplifies it (docs/coupler.md §2.2). The measured remedy is stochastic
// approximation with iterate averaging (Robbins & Monro, Ann. Math. Stat. 22, 1951; Polyak &
// Juditsky, SIAM J. Control Optim. 30, 1992): once the loop has reached its noise, the next
// iterate is the mean of the images gathered since, Δc^{n+1} = (1/m) Σ G^j (the plain iteration
// with the gain 1/m). Its error falls as s/√m, s the cycle-to-cycle scatter of G, which is the
// CFD's real noise (it includes the slow wake transients that one averaging window does not
// see); the convergence test then asks that this standard error of the mean is within the
// tolerance and that the window shows no trend.
//
// Start ("auto"): the first cycle n >= 2 whose airload residual exceeds the one before while it
// is below `start_below` times the tolerance. A deterministic fixed-point iteration near its
// solution shrinks the residual every cycle (IQN-ILS superlinearly); growth there means that the
// residual is the CFD's noise. "never": the accelerator runs to the end, as before.
//
// The samples are assumed independent from cycle to cycle (each cycle's CFD average spans at
// least one window of 2 R of travel); the trend test guards against what that assumption hides:
// the means of the window's older and newer halves must agree within 2 standard errors of their
// difference, otherwise the older half is dropped (it belongs to an earlier state of the wake).

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "coupler/case.hpp"

namespace rotorcouple::coupler {

class CycleAveraging {
 public:
  CycleAveraging(const CycleAveragingSettings& settings, double airload_tolerance);

  // The image G^n of cycle n and its relative airload residual ‖r^n‖ / ‖c_CFD^n‖. Starts the
  // averaging when the start rule fires; once active, adds G^n to the window (and applies the
  // trend test). All images of one run must have the same size (std::invalid_argument).
  void observe(int cycle, double residual_relative, const Eigen::VectorXd& image);

  bool active() const noexcept { return start_cycle_ >= 0; }
  int start_cycle() const noexcept { return start_cycle_; }  // -1: not started
  int samples() const noexcept { return static_cast<int>(samples_.size()); }
  // Older samples dropped by the trend test since the start.
  int dropped() const noexcept { return dropped_; }
  bool enough_samples() const noexcept { return samples() >= settings_.min_samples; }

  // The next iterate while active: the mean of the window.
  Eigen::VectorXd mean() const;
  // Euclidean norm (the packed vectors are weighted: the coupling's disk L2 norm) of the
  // per-component sample standard deviation s (the scatter of one cycle) and of the standard
  // error of the mean s/√m. NaN with fewer than 2 samples.
  double scatter_norm() const;
  double standard_error_norm() const;
  // Whether the last observe() found a trend (and dropped the older half).
  bool trend_found() const noexcept { return trend_found_; }

  nlohmann::json save() const;
  // Restores what save() wrote (std::invalid_argument when malformed).
  void load(const nlohmann::json& state);

 private:
  void drop_older_half_if_trend();

  CycleAveragingSettings settings_;
  double tolerance_;
  int start_cycle_ = -1;
  double previous_residual_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::VectorXd> samples_;
  int dropped_ = 0;
  bool trend_found_ = false;
};

}  // namespace rotorcouple::coupler
