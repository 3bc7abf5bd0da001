#pragma once
// When the coupling has converged (DESIGN.md §1.1 step 4; issue 6): every measure of the case
// must be met in the same cycle. The measures are small strategies (as preCICE's convergence
// measures, src/cplscheme/impl), each reporting its value, its tolerance and whether it is met,
// so that the iteration table can show them all. Reaching the cycle limit is never convergence:
// the loop stops there and reports "not converged".

#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "coupler/case.hpp"

namespace rotorcouple::coupler {

// The figures of one completed cycle that the measures look at.
struct CycleMeasurements {
  int cycle = 0;
  // Largest change of any trimmed control (all rotors, collective and cyclics) since the last
  // cycle (rad); not defined in cycle 0, which has no previous cycle.
  bool has_previous_controls = false;
  double max_control_change_rad = 0.0;
  // Weighted disk L2 norms over all rotors (coupled_run.hpp for the weights): of the airload
  // residual c_CFD − c_total and of c_CFD.
  double airload_residual_norm = 0.0;
  double airload_cfd_norm = 0.0;
  // The same norm of the standard error of c_CFD's time average (sqrt of the sum over rotors of
  // |SE map|^2): the expected norm of c_CFD's sampling error. NaN when a rotor's CFD did not
  // report it.
  double airload_noise_norm = std::numeric_limits<double>::quiet_NaN();
  // Inflow coupling: disk L2 norms of λ_CFD − λ_used (the map the comprehensive model used in
  // this cycle) and of λ_CFD.
  double inflow_residual_norm = 0.0;
  double inflow_cfd_norm = 0.0;
  // Cycle averaging (cycle_averaging.hpp), once started: the samples in the window, whether they
  // are enough and free of a trend, and the norms of the window's scatter and of the standard
  // error of its mean.
  bool averaging_active = false;
  int averaged_samples = 0;
  bool averaging_enough_samples = false;
  bool averaging_trend = false;
  double averaging_scatter_norm = std::numeric_limits<double>::quiet_NaN();
  double averaged_standard_error_norm = std::numeric_limits<double>::quiet_NaN();
};

struct MeasureResult {
  std::string name;  // "controls", "airloads", "inflow"
  double value = 0.0;
  double tolerance = 0.0;  // what value was compared with (the noise floor if that is larger)
  bool met = false;
  // Airloads: the case's tolerance, the CFD's relative noise (NaN: not reported) and whether
  // the noise floor replaced the tolerance. Other measures: tolerance_requested = tolerance.
  double tolerance_requested = 0.0;
  double noise = std::numeric_limits<double>::quiet_NaN();
  bool noise_limited = false;
  // Airloads while the cycles are averaged: the samples in the mean (0: not averaging). The value
  // is then the relative standard error of the mean and `noise` the relative scatter of a cycle.
  int averaged_samples = 0;
};

class ConvergenceMeasure {
 public:
  virtual ~ConvergenceMeasure() = default;
  virtual MeasureResult measure(const CycleMeasurements& m) const = 0;
};

// max |Δθ| between cycles <= tolerance; never met in cycle 0 (no previous controls).
class ControlsChangeMeasure final : public ConvergenceMeasure {
 public:
  explicit ControlsChangeMeasure(double tolerance_rad) : tolerance_rad_(tolerance_rad) {}
  MeasureResult measure(const CycleMeasurements& m) const override;

 private:
  double tolerance_rad_;
};

// ‖c_CFD − c_total‖ / ‖c_CFD‖ <= max(tolerance, k ν) (relative, so it means the same for any
// rotor size and tip Mach number; a zero c_CFD counts as met only when the residual is zero
// too). ν = ‖SE(c_CFD)‖ / ‖c_CFD‖ is the relative standard error of the CFD's time average and
// k = noise_factor (2): at the fixed point of a loop fed by a noisy c_CFD the residual is about
// the difference of two cycles' independent sampling errors, of expected norm √2 ν, so a
// tolerance below that could be met only by chance; k = 2 leaves room for the estimate's own
// error (docs/coupler.md §2.1). A tolerance above k ν is unchanged. Like preCICE's relative
// convergence measure (src/cplscheme/impl/RelativeConvergenceMeasure), with the floor added.
//
// While the cycles are averaged (cycle_averaging.hpp) the residual of one cycle is the CFD's
// noise by construction; the measure is then the relative standard error of the window's mean,
// ‖SE‖ / ‖c_CFD‖ <= tolerance (no floor: the error of the mean falls with the samples), met only
// with at least min_samples samples and no trend in the window.
class RelativeAirloadMeasure final : public ConvergenceMeasure {
 public:
  explicit RelativeAirloadMeasure(double tolerance, double noise_factor = 2.0)
      : tolerance_(tolerance), noise_factor_(noise_factor) {}
  MeasureResult measure(const CycleMeasurements& m) const override;

 private:
  MeasureResult averaged(const CycleMeasurements& m) const;

  double tolerance_;
  double noise_factor_;
};

// ‖λ_CFD − λ_used‖ / ‖λ_CFD‖ <= tolerance: the inflow-coupling counterpart of the airload
// measure (with inflow coupling the model's loads are computed with the CFD's inflow, but its
// blade element evaluation differs from the CFD's in detail, so c_CFD − c_total need not vanish
// at the fixed point; the inflow change does).
class RelativeInflowMeasure final : public ConvergenceMeasure {
 public:
  explicit RelativeInflowMeasure(double tolerance) : tolerance_(tolerance) {}
  MeasureResult measure(const CycleMeasurements& m) const override;

 private:
  double tolerance_;
};

struct ConvergenceVerdict {
  std::vector<MeasureResult> measures;
  bool converged = false;  // every measure met
};

class ConvergenceCriteria {
 public:
  // The case's measures: controls change and, for delta-airload coupling, the relative airload
  // residual; for inflow coupling the relative inflow residual (same tolerance key).
  explicit ConvergenceCriteria(const CouplingSettings& settings);
  ConvergenceCriteria(std::vector<std::unique_ptr<ConvergenceMeasure>> measures);
  ConvergenceVerdict check(const CycleMeasurements& m) const;

 private:
  std::vector<std::unique_ptr<ConvergenceMeasure>> measures_;
};

}  // namespace rotorcouple::coupler
