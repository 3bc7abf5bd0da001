#pragma once
// The coupled run (DESIGN.md §1.1, issue 6) for any number of rotors:
//   cycle 0   trim with the comprehensive model's own inflow and loads (Δc = 0);
//   cycle n   build the CFD request from the trimmed solution (rotor_disk_state per rotor on its
//             exchange grid), run the CFD, form r = c_CFD − c_total per rotor, check the
//             convergence measures, then Δc^{n+1} = Δc^n + relaxed(r) through the accelerator
//             (acceleration.hpp) and retrim, starting from the last trim's unknowns and Jacobian;
//   stop      when every measure is met in a cycle (and that cycle's trim and CFD run both
//             converged: a CFD stopped by its step limit never ends the loop), or at the
//             cycle limit, which is reported as not converged.
// In inflow coupling (CouplingMode::inflow) the fixed point is on the inflow map instead: the
// CFD's λ(r, ψ) replaces the comprehensive inflow model (an ExternalInflow, map_is_total) and the
// accelerator relaxes the map; Δc stays zero.
//
// The accelerator works on all rotors' maps packed into one vector, each field scaled by
// coupling_airload_weights() and by the square root of its quadrature area
// (airloads::to_weighted_vector), so that its least squares minimise the disk L2 norm in which
// the M²c_n, M²c_c and M²c_m residuals count alike. The relative airload measure uses the same
// weighted norm.
//
// After every cycle: history.csv/json and the rotor maps (maps/) are rewritten, the restart is
// saved (restart_state.hpp) and the observer is told. Output directory layout: docs in
// cli/command_run.cpp's help and docs/coupler.md.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/cfd_adapter.hpp"
#include "airloads/airload_map.hpp"
#include "coupler/case.hpp"
#include "coupler/history.hpp"
#include "trim/trim_result.hpp"

namespace rotorcouple::coupler {

// Typical magnitudes of the three fields for a lifting section (cl ≈ 0.5, inflow angle
// ≈ 0.05 rad, cm ≈ 0.02 about the quarter chord): |M²c_n| : |M²c_c| : |M²c_m| ≈ 1 : 0.05 : 0.04
// of the same M², so the weights are their inverses relative to M²c_n: 1, 20, 25. The common
// factor M² cancels in the relative measure and in the least squares.
airloads::AirloadWeights coupling_airload_weights();

struct CoupledRunObserver {
  // A phase of a cycle starts: "trim" or "cfd".
  std::function<void(int cycle, int max_cycles, std::string_view phase)> phase;
  adapters::CfdProgressCallback cfd_progress;
  // A cycle is complete (its history, maps and restart are on disk).
  std::function<void(const CycleRecord& record, int max_cycles)> cycle_done;
  // Notes for the log ("resumed at cycle 3", "gnuplot not found: no PNG files").
  std::function<void(std::string_view message)> note;
};

struct CoupledRunOptions {
  std::filesystem::path output_dir;  // required
  bool resume = false;               // continue from output_dir/restart
  // The case file's text, hashed so that a resume checks it is the same case; read from
  // Case::file when empty.
  std::string case_text;
  bool write_plots = true;  // gnuplot scripts and data in output_dir/plots
  bool run_gnuplot = true;  // render them to PNG when gnuplot is installed
};

struct CoupledRunResult {
  bool converged = false;
  int cycles = 0;           // completed cycles (CFD runs)
  std::string stop_reason;  // "converged in cycle 4", "cycle limit (10) reached", ...
  std::vector<CycleRecord> history;
  nlohmann::json rotors = nlohmann::json::array();  // rotor_report_json of the last trim
  nlohmann::json trim = nlohmann::json::object();   // the last trim's summary
  double disk_angle_rad = 0.0;
  bool resumed = false;
  int resumed_at_cycle = 0;
  double wall_time_s = 0.0;  // of this invocation
  std::vector<std::filesystem::path> plot_images;
  // The CFD's last flow field for ParaView (/output/write_vtk; built-in solvers only).
  std::optional<std::filesystem::path> flow_field_file;
};

// Runs (or with options.resume continues) the coupled run of the case with `cfd`. Throws
// CaseError for a case the loop cannot run, RestartError for an unusable restart, and lets
// adapters::CfdError and trim failures through; the state of the last completed cycle stays on
// disk, so the run can be resumed after any failure.
CoupledRunResult run_coupled(const Case& c, adapters::CfdAdapter& cfd,
                             const CoupledRunOptions& options,
                             const CoupledRunObserver& observer = {});

// The trim block of the JSON output (solver, reason, iterations, targets ...), as `trim` prints.
nlohmann::json trim_summary_json(const trim::TrimResult& result);

}  // namespace rotorcouple::coupler
