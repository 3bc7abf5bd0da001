#pragma once
// The coupling history (issue 6): one record per completed cycle with, per rotor, the trimmed
// controls, flapping, CT, CQ, CP, FM, thrust, torque, power, the CFD's thrust and the residual
// norms; per cycle the convergence measures, the CFD's steps, residual and wall time, the trim's
// evaluations and wall time and the coupler's own overhead. Written after every cycle as
// history.csv (one row per cycle and rotor, for spreadsheets and gnuplot) and history.json (the
// same records, as in `rotorcouple run --json`), both atomically; the final maps (c_CFD,
// c_total, Δc and both inflow maps) as CSV per rotor (airloads/map_io.hpp).

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "airloads/airload_map.hpp"
#include "coupler/convergence.hpp"
#include "solvers/comprehensive/rotor_solution.hpp"

namespace rotorcouple::coupler {

struct RotorCycleRecord {
  std::string name;
  // Of the comprehensive model's trimmed solution (c_total = c_LL + Δc).
  double collective_rad = 0.0, cyclic_cos_rad = 0.0, cyclic_sin_rad = 0.0;
  double coning_rad = 0.0, flap_cos_rad = 0.0, flap_sin_rad = 0.0;
  double CT = 0.0, CQ = 0.0, CP = 0.0, FM = 0.0;  // FM NaN when undefined
  double thrust_N = 0.0, torque_Nm = 0.0, power_W = 0.0;
  // What the CFD returned for this rotor.
  double cfd_CT = 0.0, cfd_thrust_N = 0.0, cfd_torque_Nm = 0.0, cfd_inflow_ratio_mean = 0.0;
  // CT of c_total and of c_CFD, both integrated on the exchange grid by one rule
  // (airloads::integrate_rotor_loads with the request's pitch and flap maps). CT above is the
  // comprehensive model's own integral over its element midpoints (the trim's target) and cfd_CT
  // the CFD's own integral: each differs from these by its quadrature, which near the tip, where
  // tip loss takes the load to zero, is worth 0.5-3 % on coarse grids. These two compare like
  // with like: at convergence they differ by no more than the airload residual allows.
  double exchange_total_CT = 0.0, exchange_cfd_CT = 0.0;
  // Weighted disk norms (coupled_run.hpp) of r = c_CFD − c_total and of c_CFD, and the largest
  // weighted |r| at a grid point; relative = residual_l2 / cfd_l2.
  double airload_residual_l2 = 0.0, airload_cfd_l2 = 0.0, airload_residual_max = 0.0;
  double airload_residual_relative = 0.0;
  // The CFD's statistical error (RotorDiskResult::standard_error): the weighted norm of the
  // standard-error map over that of c_CFD, and the standard error of cfd_CT. NaN: not reported.
  double cfd_airload_noise_relative = std::numeric_limits<double>::quiet_NaN();
  double cfd_CT_standard_error = std::numeric_limits<double>::quiet_NaN();
  // ‖λ_CFD − λ_model‖ / ‖λ_CFD‖ (λ_model: the total inflow the comprehensive model used).
  double inflow_residual_relative = 0.0;

  static RotorCycleRecord of(const std::string& name, const comprehensive::RotorSolution& s);
};

struct CycleRecord {
  int cycle = 0;
  std::vector<RotorCycleRecord> rotors;
  double disk_angle_rad = 0.0;
  std::vector<MeasureResult> measures;  // the convergence measures of this cycle
  bool converged = false;               // every measure met and the trim converged

  bool trim_converged = false;
  int trim_iterations = 0;
  long trim_evaluations = 0;
  double trim_wall_s = 0.0;

  std::int64_t cfd_steps = 0;
  double cfd_residual = 0.0;
  bool cfd_converged = false;
  bool cfd_stationary = false;  // a statistically stationary (unsteady) time average
  double cfd_wall_s = 0.0;      // as measured around CfdAdapter::run
  std::string cfd_message;

  std::string acceleration;  // method name
  double relaxation = 0.0;   // factor applied to this cycle's residual (NaN: a quasi-Newton step)
  int acceleration_columns = 0;
  // Cycles in the averaged correction (coupler/cycle_averaging.hpp; 0: not averaging). While
  // averaging, the next Δc is their mean and relaxation is NaN.
  int averaged_samples = 0;

  // The coupler's own time in this cycle (everything but the trim and the CFD): packing,
  // acceleration, request building and the previous cycle's restart, history, map and plot-data
  // writes (counted here so that a record is final when it is saved).
  double coupler_overhead_s = 0.0;
  double cycle_wall_s = 0.0;

  // The measure named `name`, or nullptr.
  const MeasureResult* measure(std::string_view name) const;
};

// {"cycle", "converged", "rotors": [{"name", "controls_deg": {...}, "flap_deg": {...}, "CT", ...,
//  "cfd": {...}, "residual": {...}}], "measures": {...}, "trim": {...}, "cfd": {...}, ...}.
nlohmann::json to_json(const CycleRecord& record);
// Exact inverse of to_json (throws nlohmann::json::exception on a malformed record).
CycleRecord cycle_record_from_json(const nlohmann::json& j);
nlohmann::json history_to_json(const std::vector<CycleRecord>& history);
std::vector<CycleRecord> history_from_json(const nlohmann::json& j);

// One header line and one row per cycle and rotor.
std::string history_csv(const std::vector<CycleRecord>& history);

// Writes dir/history.csv and dir/history.json atomically (dir is created if needed).
void write_history(const std::filesystem::path& dir, const std::vector<CycleRecord>& history);

// The maps of one rotor after a cycle, written as dir/<rotor>_c_cfd.csv, _c_total.csv,
// _delta_c.csv, _inflow_cfd.csv and _inflow_model.csv (atomically; dir is created).
struct RotorMaps {
  std::string rotor;
  airloads::AirloadMap c_cfd;
  airloads::AirloadMap c_total;
  airloads::AirloadMap delta_c;
  airloads::InflowMap inflow_cfd;
  airloads::InflowMap inflow_model;
};
void write_rotor_maps(const std::filesystem::path& dir, const RotorMaps& maps);

}  // namespace rotorcouple::coupler
