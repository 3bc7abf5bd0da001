#pragma once
// The rotor model marched in time with the air at its blade elements given from outside: the
// comprehensive side of a tight (every time step) coupling with a CFD that resolves the blades,
// e.g. the lattice's actuator lines (coupler/tight_coupling.hpp, docs/tight-coupling.md).
//
// The blade dynamics, the blade-element loads and the airfoil tables are those of RotorModel
// (docs/comprehensive.md); the inflow model is not used: the air each element sees is what the
// CFD sampled there. One step of the staggered scheme:
//   1. blades() — the motion of every element at t (no loads needed for it);
//   2. evaluate(air) — the loads at t in the air sampled at those positions;
//   3. advance(dt) — the blade dynamics from t to t + dt by classical RK4, the air held
//      (zero-order hold) over the step while the blades move through it.
// Over a step the air is held fixed in the non-rotating hub frame (a uniform free stream stays
// exact while the blade turns through the RK4 stages).
// Time is t (s); the azimuth of blade 1 is psi_0 + Omega t (blade b at + 2 pi b / N_b).
//
// Frames: every vector is in the blade's rotating azimuth frame of blade_dynamics.hpp (i radial
// towards the undeformed blade, j in the direction of rotation, k up the shaft), the same for a
// clockwise and a counter-clockwise rotor; the caller maps it to its own frame with the blade's
// azimuth.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "solvers/comprehensive/blade_dynamics.hpp"
#include "solvers/comprehensive/rotor_model_input.hpp"
#include "solvers/comprehensive/rotor_solution.hpp"

namespace rotorcouple::comprehensive {

class RotorModel;

// One blade element at the current time.
struct MarchElement {
  SectionMotion motion;  // position (m, from the hub), velocity, span/forward/normal axes
  SectionLoad load;      // of the air on the section, per span (after evaluate())
  double r_R = 0.0;
  double width_m = 0.0;
  double chord_m = 0.0;
  // theta: controls at the blade's azimuth + built-in twist + the motion's pitch increment; the
  // section's chord is turned by it from the forward axis towards the normal (leading edge up).
  double pitch_rad = 0.0;
  double lift_N_per_m = 0.0;      // L' normal to the relative wind (with the tip loss)
  double speed_m_s = 0.0;         // |relative wind| in the section plane, sqrt(U_T^2 + U_P^2)
  double inflow_angle_rad = 0.0;  // phi = atan2(U_P, U_T)
};

struct MarchBlade {
  double azimuth_rad = 0.0;
  BladeAngles angles;
  std::vector<MarchElement> elements;  // the model's blade elements, root to tip
};

class RotorMarch {
 public:
  // Starts from `start` (the periodic_state of a solution of `model`, whose sizes it must have:
  // ComprehensiveInputError otherwise) at blade 1 azimuth start_azimuth_rad. The model must
  // outlive the march. Controls and flight are validated as RotorModel::solve does.
  RotorMarch(const RotorModel& model, const Controls& controls, const FlightCondition& flight,
             const RotorState& start, double start_azimuth_rad = 0.0);
  ~RotorMarch();
  RotorMarch(RotorMarch&&) noexcept;
  RotorMarch& operator=(RotorMarch&&) noexcept;

  int blade_count() const;
  std::size_t elements_per_blade() const;
  double time_s() const;
  double azimuth_rad() const;  // of blade 1, psi_0 + Omega t
  const Controls& controls() const;
  // New controls from the next evaluate() on (a trim while time-marching).
  void set_controls(const Controls& controls);

  // Every blade's elements at the current time; loads as of the last evaluate() at this time
  // (zero before it).
  const std::vector<MarchBlade>& blades() const;

  // The loads at the current time in this air: hub-relative air velocity at every element
  // (blade b's elements at [b n, (b + 1) n), n = elements_per_blade()), in each blade's rotating
  // azimuth frame, m/s. ComprehensiveInputError for a wrong size or a non-finite value.
  void evaluate(std::span<const Eigen::Vector3d> air_m_s);

  // Of the last evaluate(): thrust along the shaft (N) and shaft torque (N m, positive when the
  // air resists the rotation, i.e. the power the shaft must deliver / Omega).
  double thrust_N() const;
  double torque_Nm() const;
  // Of the last evaluate(): the air's force on the rotor and its moment about the hub centre, in
  // the hub frame (x aft, y starboard, z up: RotorSolution::hub_force_N's frame, y mirrored
  // from the rotor frame for a clockwise rotor).
  const Eigen::Vector3d& hub_force_N() const;
  const Eigen::Vector3d& hub_moment_Nm() const;

  // The blade dynamics from t to t + dt_s with the last evaluate()'s air held. Needs an evaluate()
  // at the current time (std::logic_error otherwise); throws ComprehensiveSolveError if the
  // motion blows up (a non-finite state).
  void advance(double dt_s);

  // The current coordinates and rates (d/dpsi), as a RotorState without inflow states.
  RotorState state() const;
  // Continues from a state() taken at time_s (a restart): the same coordinates, rates and time,
  // so the march goes on exactly as the one it was taken from. ComprehensiveInputError for a
  // state of the wrong size.
  void restore(const RotorState& state, double time_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotorcouple::comprehensive
