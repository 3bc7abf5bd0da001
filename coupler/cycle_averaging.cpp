#include "coupler/cycle_averaging.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coupler/acceleration.hpp"
#include "coupler/json_number.hpp"

namespace rotorcouple::coupler {
namespace {

// A trend is declared when the halves' means differ by more than this many standard errors of
// their difference. With few samples the standard error has few degrees of freedom (2 at m = 4),
// and when one mode of the map (the thrust level) dominates the norm the ratio is close to a
// Student t: P(|t_2| > 3) ≈ 0.1, P(|t_4| > 3) ≈ 0.04, where 2 would drop a good half one time in
// five.
constexpr double trend_standard_errors = 3.0;
// Fewest samples for a trend test (two per half).
constexpr int trend_min_samples = 4;

Eigen::VectorXd mean_of(const std::vector<Eigen::VectorXd>& v, std::size_t from, std::size_t to) {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(v.front().size());
  for (std::size_t i = from; i < to; ++i)
    m += v[i];
  return m / static_cast<double>(to - from);
}

// Σ over the samples in [from, to) of (x − mean)², per component.
Eigen::VectorXd squared_deviations(const std::vector<Eigen::VectorXd>& v, std::size_t from,
                                   std::size_t to) {
  const Eigen::VectorXd m = mean_of(v, from, to);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(m.size());
  for (std::size_t i = from; i < to; ++i)
    s += (v[i] - m).cwiseAbs2();
  return s;
}

}  // namespace

CycleAveraging::CycleAveraging(const CycleAveragingSettings& settings, double airload_tolerance)
    : settings_(settings), tolerance_(airload_tolerance) {}

void CycleAveraging::observe(int cycle, double residual_relative, const Eigen::VectorXd& image) {
  trend_found_ = false;
  if (!samples_.empty() && image.size() != samples_.front().size())
    throw std::invalid_argument("CycleAveraging: image of size " + std::to_string(image.size()) +
                                ", the window's are " + std::to_string(samples_.front().size()));
  if (!active() && settings_.start == AveragingStart::automatic && cycle >= 2 &&
      std::isfinite(previous_residual_) && residual_relative > previous_residual_ &&
      residual_relative < settings_.start_below * tolerance_)
    start_cycle_ = cycle;
  previous_residual_ = residual_relative;
  if (!active()) return;
  samples_.push_back(image);
  drop_older_half_if_trend();
}

void CycleAveraging::drop_older_half_if_trend() {
  const std::size_t m = samples_.size();
  if (static_cast<int>(m) < trend_min_samples) return;
  const std::size_t half = m / 2;
  const Eigen::VectorXd difference = mean_of(samples_, half, m) - mean_of(samples_, 0, half);
  // Pooled within-half variance: the trend itself does not inflate the yardstick.
  const Eigen::VectorXd pooled =
      (squared_deviations(samples_, 0, half) + squared_deviations(samples_, half, m)) /
      static_cast<double>(m - 2);
  const double se_difference = std::sqrt(
      pooled.sum() * (1.0 / static_cast<double>(half) + 1.0 / static_cast<double>(m - half)));
  if (difference.norm() <= trend_standard_errors * se_difference) return;
  trend_found_ = true;
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(half));
  dropped_ += static_cast<int>(half);
}

Eigen::VectorXd CycleAveraging::mean() const {
  if (samples_.empty()) throw std::logic_error("CycleAveraging::mean: no samples");
  return mean_of(samples_, 0, samples_.size());
}

double CycleAveraging::scatter_norm() const {
  if (samples_.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(squared_deviations(samples_, 0, samples_.size()).sum() /
                   static_cast<double>(samples_.size() - 1));
}

double CycleAveraging::standard_error_norm() const {
  return scatter_norm() / std::sqrt(static_cast<double>(samples_.size()));
}

nlohmann::json CycleAveraging::save() const {
  nlohmann::json samples = nlohmann::json::array();
  for (const Eigen::VectorXd& v : samples_)
    samples.push_back(vector_to_json(v));
  return {{"start_cycle", start_cycle_},
          {"previous_residual", number_or_null(previous_residual_)},
          {"dropped", dropped_},
          {"trend_found", trend_found_},
          {"samples", samples}};
}

void CycleAveraging::load(const nlohmann::json& state) {
  try {
    start_cycle_ = state.at("start_cycle").get<int>();
    previous_residual_ = number_from_json(state.at("previous_residual"));
    dropped_ = state.at("dropped").get<int>();
    trend_found_ = state.at("trend_found").get<bool>();
    samples_.clear();
    for (const auto& v : state.at("samples"))
      samples_.push_back(vector_from_json(v));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("cycle averaging state: ") + e.what());
  }
  for (const Eigen::VectorXd& v : samples_)
    if (v.size() != samples_.front().size())
      throw std::invalid_argument("cycle averaging state: samples of different sizes");
  if (start_cycle_ < 0 && !samples_.empty())
    throw std::invalid_argument("cycle averaging state: samples before the start");
}

}  // namespace rotorcouple::coupler
