#pragma once
// Tight coupling (/coupling/mode "tight", docs/tight-coupling.md): the comprehensive model's
// blade dynamics marched in time together with the lattice's actuator lines, exchanging the air
// at the blade elements and their loads every lattice step (or every k steps), as the LBM/Dymore
// coupling of ../shared/papers/000_9c1a5f47ecbe5e62.txt §2 and the ARCS/LBM coupling of
// 001_56bf191942366a1d.txt do.
//
// Scheme (conventional serial staggered, stated because its stability depends on it): at step
// n the blades stand where the march has them at t_n;
//   1. the lattice samples the air at every element (its line sampling: kernel, point or chord
//      disk) in the field of t_n, plus the filtered lifting-line correction of the kernel's
//      smoothing from the previous step's circulation (lbm/filtered_lifting_line.hpp);
//   2. the comprehensive model evaluates the blade-element loads at t_n in that air;
//   3. the lattice receives the opposite of those loads through the kernel and steps to t_{n+1};
//   4. the blade dynamics step from t_n to t_{n+1} (RK4) with the air held.
// The loads reach the fluid one step after they were formed from its velocity, and the blade
// sees air one step old: explicit, first order in the coupling, stable while the air's response
// to a load change within one step is small against the free stream (it is: the blade moves
// half a cell per step). Exchanging every k steps holds the air and loads over k steps.
//
// Starting point: the comprehensive model's periodic response at the case's controls with its
// own inflow model; the lattice starts from rest (or the free stream), the loads given to it
// ramped up over the first revolution. The march ends when the thrust and torque averaged over
// average_revolutions revolutions change less than periodic_tolerance from the average before
// (converged), or at max_revolutions (not converged, never counted as converged).
//
// Trim while time-marching (the case's /trim block, as 001 trims its UAV): the march starts from
// the comprehensive model's trim; each exchange the target quantities (CT, thrust, the
// multiblade first flap harmonics) pass a second-order Butterworth low-pass filter
// (trim/butterworth_filter.hpp, cutoff filter_cutoff_per_rev); every trim_interval_revolutions
// revolutions while a filtered target is outside its tolerance the rotor controls take a Newton
// step with the comprehensive trim's Jacobian (scaled residuals, the case's bounds and step
// limit), and the periodicity windows restart. Converged: periodic after the last update and
// every filtered target within its tolerance. `rotorcouple run --fixed-controls` marches at the
// case's controls instead.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "coupler/case.hpp"

namespace rotorcouple::coupler {

// One rotor's means over one revolution of the march.
struct TightRotorRevolution {
  double thrust_N = 0.0;
  double torque_Nm = 0.0;
  double power_W = 0.0;
  double CT = 0.0;  // T / (rho A (Omega R)^2)
  double CQ = 0.0;  // Q / (rho A (Omega R)^2 R)
  // Blade 1 flapping over the revolution: beta_0 + beta_1c cos psi + beta_1s sin psi.
  double flap_mean_deg = 0.0;
  double flap_cos_deg = 0.0;
  double flap_sin_deg = 0.0;
  double collective_deg = 0.0;  // the controls during the revolution (at its end)
  double cyclic_cos_deg = 0.0;
  double cyclic_sin_deg = 0.0;
};

struct TightRevolution {
  int revolution = 0;   // 1, 2, ...
  double time_s = 0.0;  // at its end
  std::vector<TightRotorRevolution> rotors;
  // The periodicity measure after this revolution (+inf until enough revolutions exist since
  // the start and the last control update).
  double change = 0.0;
  // Trim while time-marching: max |filtered target - value| / tolerance at its end (NaN: no
  // trim).
  double trim_residual = std::numeric_limits<double>::quiet_NaN();
};

struct TightRunOptions {
  std::filesystem::path output_dir;  // required
  // Continue from output_dir/tight/restart (written every restart_interval_revolutions
  // revolutions and after the last): the lattice, every
  // march's state, the lifting-line correction, the filter and trim state and the history, so
  // that the resumed run continues exactly as the uninterrupted one would.
  bool resume = false;
  // The case file's text, hashed so that a resume checks it is the same case; read from
  // Case::file when empty.
  std::string case_text;
};

struct TightRunObserver {
  std::function<void(const TightRevolution& revolution, int max_revolutions)> revolution_done;
  std::function<void(std::string_view message)> note;
};

struct TightRunResult {
  bool converged = false;
  std::string stop_reason;
  int revolutions = 0;
  std::int64_t steps = 0;
  std::int64_t steps_per_revolution = 0;
  double time_step_s = 0.0;
  double wall_time_s = 0.0;
  double seconds_per_revolution = 0.0;  // wall time per revolution of the march
  double mlups = 0.0;                   // lattice cell updates per second, millions
  std::vector<TightRevolution> history;
  // Per rotor: the means over the last average_revolutions revolutions (name, CT, CQ, FM in
  // hover, thrust, power, flapping, controls) as `run --json` prints them.
  nlohmann::json rotors = nlohmann::json::array();
  std::string lattice_description;  // units, boundaries
  // Trim while time-marching: whether the filtered targets hold at the end, and its summary
  // (targets with their filtered values, control updates); the comprehensive trim it started
  // from as `trim` prints it. Empty objects without a trim.
  bool trimmed = false;
  nlohmann::json trim = nlohmann::json::object();
  nlohmann::json start_trim = nlohmann::json::object();
  std::vector<std::filesystem::path> files;  // written into output_dir/tight
  bool resumed = false;
  int resumed_at_revolution = 0;
};

// Runs (or with options.resume continues) the tight coupling of the case (Case::coupling.mode ==
// tight, /cfd/solver "lbm" with actuator lines; a trim block as check_trim in tight_coupling.cpp
// admits). Throws CaseError for a case it cannot run, RestartError for an unusable restart, and
// lets the solvers' errors through; the outputs and the restart of every completed revolution
// stay on disk.
TightRunResult run_tight(const Case& c, const TightRunOptions& options,
                         const TightRunObserver& observer = {});

}  // namespace rotorcouple::coupler
