#pragma once
// Statistical error of a time average (docs/lbm.md "Statistical error of the time average").
//
// An unsteady but statistically stationary disk flow (the hover wake at 24 cells per radius and
// more) gives loads that fluctuate about a mean; the coupler gets their time average, whose
// error is the standard error of the mean of a correlated series:
//
//   Var(mean) = 2 tau_int Gamma(0) / N,   tau_int = 1/2 + sum_{t>=1} rho(t),
//
// with Gamma the autocovariance, rho = Gamma / Gamma(0) and N the number of samples. tau_int is
// estimated with Sokal's automatic window: the sum runs to the smallest M with
// M >= c tau_int(M), c = 6 (A. D. Sokal, "Monte Carlo methods in statistical mechanics:
// foundations and new algorithms", Cargese lectures 1996, §3.3, eqs. 3.19-3.21; N. Madras and
// A. D. Sokal, J. Stat. Phys. 50, 109 (1988)). If no such M below N / 4 exists the window is too
// short for the series' correlation and the estimate is flagged unreliable (it is then taken at
// M = N / 4, a lower bound).
//
// Long runs keep their samples as block means (BlockedSeries): neighbouring blocks are merged
// when the store is full, as in the blocking method of H. Flyvbjerg and H. G. Petersen,
// J. Chem. Phys. 91, 461 (1989). The block means of a stationary series are a stationary series
// with the same mean, so the estimator above applies to them unchanged (their tau_int is smaller
// by about the block length), and memory stays bounded however long the run averages.

#include <Eigen/Core>
#include <cstddef>
#include <deque>

namespace rotorcouple::lbm {

struct AutocorrelationTime {
  double tau_int = 0.5;   // integrated autocorrelation time, in samples (0.5: uncorrelated)
  int window = 0;         // M, the lags summed
  bool reliable = false;  // the automatic window fitted in N / 4 lags
};

// Sokal's estimate from an autocovariance function gamma[0..] (gamma[0] > 0); c the window
// factor. gamma must hold at least max_lag + 1 values; the window is searched up to max_lag.
AutocorrelationTime integrated_autocorrelation_time(const Eigen::VectorXd& gamma, int max_lag,
                                                    double c = 6.0);

struct MeanWithError {
  Eigen::VectorXd mean;            // per entry
  Eigen::VectorXd standard_error;  // per entry: sqrt(2 tau_int sigma_i^2 / N)
  AutocorrelationTime tau;         // of the series (see mean_with_error)
  std::size_t samples = 0;         // N (block means if blocked)
};

// The samples' mean and its standard error. For one entry tau_int is that entry's; for a vector
// series one tau_int is estimated from the trace autocovariance sum_i Gamma_i(t) (entries
// weighted by `weights`, or 1 if empty), so that sum_i w_i^2 SE_i^2 is the estimate of
// E |w (mean - true mean)|^2 with each entry's tau_int weighted by its variance: the quantity a
// weighted L2 norm of the error needs. Fewer than 4 samples: standard errors are +infinity.
MeanWithError mean_with_error(const std::deque<Eigen::VectorXd>& samples,
                              const Eigen::VectorXd& weights = {});

// A vector series stored as up to `capacity` block means of equal length (capacity even, >= 8).
class BlockedSeries {
 public:
  explicit BlockedSeries(std::size_t capacity = 128);
  void push(const Eigen::VectorXd& sample);  // std::invalid_argument on a length change
  void clear();
  // Forgets the older half of the complete blocks (a transient at the start of the record).
  void drop_older_half();
  std::size_t block_length() const { return block_length_; }
  const std::deque<Eigen::VectorXd>& blocks() const { return blocks_; }  // complete blocks
  // Samples in the complete blocks (the partial block is not counted in any statistic).
  std::size_t samples() const { return blocks_.size() * block_length_; }
  MeanWithError statistics(const Eigen::VectorXd& weights = {}) const {
    return mean_with_error(blocks_, weights);
  }

 private:
  void merge_pairs();

  std::size_t capacity_;
  std::size_t block_length_ = 1;
  std::deque<Eigen::VectorXd> blocks_;
  Eigen::VectorXd partial_sum_;
  std::size_t partial_count_ = 0;
};

// Whether a record shows no drift beyond its statistical error: for every entry the mean of the
// newer half of the blocks minus that of the older half is within z standard errors of that
// difference (2 SE of the whole record's mean, the halves being about independent when
// tau_int << N / 2) or within `tolerance` of max(|mean|, scale_i). Needs at least 8 blocks.
struct DriftTest {
  bool enough_samples = false;
  bool stationary = false;
  double worst_ratio = 0.0;  // max_i |drift_i| / allowed_i (<= 1: stationary)
};
DriftTest drift_test(const BlockedSeries& series, const Eigen::VectorXd& scales, double tolerance,
                     double z = 3.0);

}  // namespace rotorcouple::lbm
