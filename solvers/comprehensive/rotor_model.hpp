#pragma once
// The lifting-line rotor model (docs/comprehensive.md): blade element aerodynamics at every
// element and azimuth step, blade dynamics (blade_dynamics.hpp), an inflow model
// (inflow_model.hpp) and delta airloads, marched revolution by revolution to the periodic
// response of trimmed (steady) flight.
//
// One RotorModel per rotor; rotors do not interfere with each other here. A RotorModel is
// immutable after construction; solve() is const and re-entrant (each call owns its work arrays),
// so one model can serve several threads.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "airloads/airload_map.hpp"
#include "airloads/disk_grid.hpp"
#include "solvers/comprehensive/blade_dynamics.hpp"
#include "solvers/comprehensive/blade_elements.hpp"
#include "solvers/comprehensive/comprehensive_error.hpp"
#include "solvers/comprehensive/rotor_model_input.hpp"
#include "solvers/comprehensive/rotor_solution.hpp"

namespace rotorcouple::comprehensive {

// The response did not become periodic within ComprehensiveSettings::max_revolutions (or blew
// up). Carries the residual of the last revolution so that a trim loop can report it.
class PeriodicResponseError : public ComprehensiveSolveError {
 public:
  PeriodicResponseError(int revolutions, double residual, double tolerance);
  int revolutions() const noexcept { return revolutions_; }
  double residual() const noexcept { return residual_; }
  double tolerance() const noexcept { return tolerance_; }

 private:
  int revolutions_;
  double residual_;
  double tolerance_;
};

struct SolveOptions {
  // Grid for the airload, inflow and section maps; no maps without it (a trim iteration needs
  // only the harmonics and loads).
  std::optional<airloads::DiskGrid> output_grid;
  // Delta airloads Delta c (M^2 c_n, M^2 c_c, M^2 c_m) added to the lifting-line loads of every
  // element at every step (bilinear interpolation, radially clamped, periodic in psi).
  const airloads::AirloadMap* delta_airloads = nullptr;
  // Warm start: the periodic_state of a previous solution of this model (sizes must match).
  // Without it the response starts from the closed-form hover coning and the inflow model's own
  // initial state.
  const RotorState* initial_state = nullptr;
  // > 0: march exactly this many revolutions and report the last one, without the periodicity
  // test (no PeriodicResponseError except for a motion that blows up). A trim's finite
  // differences use it with the starting state and revolution count of the unperturbed
  // evaluation, so that r(x + h) - r(x) is a smooth function of h instead of carrying the
  // periodic-tolerance noise of two independently converged marches (docs/trim.md §2.1).
  int fixed_revolutions = 0;
  // At least this many revolutions even when an earlier one already closes on itself (a warm
  // start on the periodic state closes in one). A trim asks for 2 at the points whose finite
  // differences repeat the march: with one revolution the repeat would hold the start fixed and
  // differentiate one revolution of the march, not the periodic response; from the second
  // revolution on each start is the acceleration's quasi-Newton step, which follows the
  // perturbed periodic state.
  int min_revolutions = 1;
};

class RotorModel {
 public:
  static constexpr int harmonic_order = 4;  // flap and lag harmonics reported

  // Validates input and settings (ComprehensiveInputError) and builds the rigid hinged-blade
  // dynamics (hinged_blade_dynamics.hpp) and the inflow model named in the settings.
  RotorModel(RotorModelInput input, ComprehensiveSettings settings);
  // Same with any other blade dynamics (elastic blades, more bodies).
  RotorModel(RotorModelInput input, ComprehensiveSettings settings,
             std::unique_ptr<const BladeDynamics> dynamics);
  ~RotorModel();
  RotorModel(RotorModel&&) noexcept;
  RotorModel& operator=(RotorModel&&) noexcept;

  // The periodic response at these controls and this flight condition. Throws
  // ComprehensiveInputError for invalid controls, flight condition or options and
  // PeriodicResponseError when the motion does not become periodic.
  RotorSolution solve(const Controls& controls, const FlightCondition& flight,
                      const SolveOptions& options = {}) const;

  const RotorModelInput& input() const;
  const ComprehensiveSettings& settings() const;
  const BladeDynamics& dynamics() const;
  const BladeStations& elements() const;

 private:
  friend class RotorMarch;  // marches the same blades and loads in time (rotor_march.hpp)
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotorcouple::comprehensive
