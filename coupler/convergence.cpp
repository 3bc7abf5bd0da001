#include "coupler/convergence.hpp"

#include <cmath>
#include <limits>

namespace rotorcouple::coupler {
namespace {
double relative(double residual, double reference) {
  if (reference > 0.0) return residual / reference;
  return residual == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}
}  // namespace

MeasureResult ControlsChangeMeasure::measure(const CycleMeasurements& m) const {
  MeasureResult r{"controls", m.max_control_change_rad, tolerance_rad_, false, tolerance_rad_};
  if (!m.has_previous_controls) {
    r.value = std::numeric_limits<double>::infinity();
    return r;
  }
  r.met = m.max_control_change_rad <= tolerance_rad_;
  return r;
}

MeasureResult RelativeAirloadMeasure::measure(const CycleMeasurements& m) const {
  if (m.averaging_active) return averaged(m);
  MeasureResult r{"airloads", relative(m.airload_residual_norm, m.airload_cfd_norm), tolerance_,
                  false, tolerance_};
  if (std::isfinite(m.airload_noise_norm) && m.airload_cfd_norm > 0.0) {
    r.noise = m.airload_noise_norm / m.airload_cfd_norm;
    if (noise_factor_ * r.noise > tolerance_) {
      r.tolerance = noise_factor_ * r.noise;
      r.noise_limited = true;
    }
  }
  r.met = r.value <= r.tolerance;
  return r;
}

MeasureResult RelativeAirloadMeasure::averaged(const CycleMeasurements& m) const {
  MeasureResult r{"airloads", std::numeric_limits<double>::infinity(), tolerance_, false,
                  tolerance_};
  r.averaged_samples = m.averaged_samples;
  if (std::isfinite(m.averaged_standard_error_norm))
    r.value = relative(m.averaged_standard_error_norm, m.airload_cfd_norm);
  if (std::isfinite(m.averaging_scatter_norm))
    r.noise = relative(m.averaging_scatter_norm, m.airload_cfd_norm);
  r.met = m.averaging_enough_samples && !m.averaging_trend && r.value <= tolerance_;
  return r;
}

MeasureResult RelativeInflowMeasure::measure(const CycleMeasurements& m) const {
  MeasureResult r{"inflow", relative(m.inflow_residual_norm, m.inflow_cfd_norm), tolerance_, false,
                  tolerance_};
  r.met = r.value <= tolerance_;
  return r;
}

ConvergenceCriteria::ConvergenceCriteria(const CouplingSettings& settings) {
  measures_.push_back(std::make_unique<ControlsChangeMeasure>(settings.controls_tolerance_rad));
  if (settings.mode == CouplingMode::inflow)
    measures_.push_back(
        std::make_unique<RelativeInflowMeasure>(settings.airload_relative_tolerance));
  else
    measures_.push_back(std::make_unique<RelativeAirloadMeasure>(
        settings.airload_relative_tolerance, settings.noise_factor));
}

ConvergenceCriteria::ConvergenceCriteria(std::vector<std::unique_ptr<ConvergenceMeasure>> measures)
    : measures_(std::move(measures)) {}

ConvergenceVerdict ConvergenceCriteria::check(const CycleMeasurements& m) const {
  ConvergenceVerdict v;
  v.converged = !measures_.empty();
  for (const auto& measure : measures_) {
    v.measures.push_back(measure->measure(m));
    v.converged = v.converged && v.measures.back().met;
  }
  return v;
}

}  // namespace rotorcouple::coupler
