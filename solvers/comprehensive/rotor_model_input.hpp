#pragma once
// Inputs of the lifting-line rotor model (docs/comprehensive.md §1): the rotor (geometry, hub,
// blade mass, speed, airfoils, tip loss), the flight condition, the controls and the numerical
// settings. These are the module's own structs: the coupler maps the case file onto them
// (dependencies point one way, airloads <- solvers <- coupler, DESIGN.md §2).
//
// Units: SI and radians. Frames and signs: DESIGN.md §3 (hub frame x aft, y starboard, z up;
// azimuth psi = 0 aft, growing in the direction of rotation; flap positive up, lag positive
// against the rotation, pitch positive nose-up).

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "airloads/airfoil_table.hpp"
#include "airloads/atmosphere.hpp"
#include "airloads/rotor_geometry.hpp"
#include "airloads/tip_loss.hpp"
#include "solvers/comprehensive/comprehensive_error.hpp"
#include "solvers/comprehensive/inflow_model.hpp"

namespace rotorcouple::comprehensive {

enum class HubType {
  articulated,  // flap (and optionally lag) hinge per blade, with optional springs and dampers
  hingeless,    // the "offset hinge plus spring" equivalent of a cantilevered blade
  teetering     // two blades on one teeter hinge at the shaft: beta_2 - beta_p = -(beta_1 - beta_p)
};

// Hub and hinges. Offsets are distances from the shaft axis along the undeformed blade.
struct HubProperties {
  HubType type = HubType::articulated;
  double flap_hinge_offset_m = 0.0;    // e_beta (must be 0 for teetering)
  double flap_spring_Nm_rad = 0.0;     // K_beta: moment -K_beta (beta - beta_p) (teeter: -K q)
  double flap_damper_Nm_s_rad = 0.0;   // C_beta: moment -C_beta beta_dot
  double precone_rad = 0.0;            // beta_p: spring-free flap angle; teetering: fixed coning
  double pitch_flap_delta3_rad = 0.0;  // delta_3: theta -= tan(delta_3) (beta - beta_p)
  bool lag_hinge = false;              // adds one lag degree of freedom per blade
  double lag_hinge_offset_m = 0.0;     // e_zeta >= e_beta (the lag hinge is outboard)
  double lag_spring_Nm_rad = 0.0;      // K_zeta: moment -K_zeta zeta
  double lag_damper_Nm_s_rad = 0.0;    // C_zeta: moment -C_zeta zeta_dot
};

// Uniform blade mass from the flap hinge to the tip, given either directly or through a Lock
// number gamma = rho a c R^4 / I_beta (Lock 1927; Johnson, Helicopter Theory 1980, §5.3), with
// I_beta the flap inertia about the flap hinge. The Lock number refers to a stated lift slope a,
// chord c (the thrust-weighted chord, sigma_e pi R / N_b, i.e. the chord of a rectangular blade)
// and density rho (normally the case atmosphere's): the mass is a structural property, so it is
// fixed once from these and does not change with the flight condition.
struct BladeMassProperties {
  std::optional<double> mass_per_length_kg_m;  // uniform m from e_beta to R
  std::optional<double> lock_number;           // gamma (exactly one of the two must be given)
  double lock_lift_slope_per_rad = 6.283185307179586;  // a in gamma (default 2 pi)
  double lock_density_kg_m3 = 1.225;                   // rho in gamma (default ISA sea level)
};

struct RotorModelInput {
  airloads::RotorGeometry geometry;
  HubProperties hub;
  BladeMassProperties mass;
  double omega_rad_s = 0.0;  // rotor speed, > 0; the sense is geometry.rotation
  // Every airfoil id used by geometry.sections must be here.
  std::map<std::string, std::shared_ptr<const airloads::AirfoilTable>> airfoils;
  airloads::TipLoss tip_loss;  // lift factor on the lifting-line lift (tip_loss.hpp)
};

// The air seen by the hub. The free stream of speed V meets the disk at the disk angle of attack
// alpha (positive nose-down, i.e. the free stream passes down through the disk), so
// mu = V cos alpha/(Omega R) and the free-stream inflow ratio is (V sin alpha + V_c)/(Omega R)
// (DESIGN.md §3), with V_c an axial climb speed along the shaft.
struct FlightCondition {
  double free_stream_speed_m_s = 0.0;     // V >= 0 (no sideslip: the free stream comes from ahead)
  double disk_angle_of_attack_rad = 0.0;  // alpha, positive nose-down
  double climb_speed_m_s = 0.0;           // V_c along the shaft, positive up (air flows down)
  airloads::AtmosphereState atmosphere{};
  // Hub translation in addition to the flight speed, hub frame (constant: no inertial effect).
  // Hub angular motion is not modelled yet (it would add gyroscopic terms to the blade dynamics).
  double hub_velocity_m_s[3] = {0.0, 0.0, 0.0};
};

// theta(r, psi) = theta_0 + theta_tw(r) + theta_1c cos psi + theta_1s sin psi (DESIGN.md §3).
struct Controls {
  double collective_rad = 0.0;  // theta_0
  double cyclic_cos_rad = 0.0;  // theta_1c
  double cyclic_sin_rad = 0.0;  // theta_1s
};

enum class ElementSpacing {
  uniform,  // equal widths from the root cutout to the tip
  cosine    // boundaries r_i = r_0 + (1 - r_0)(1 - cos(pi i/N))/2: fine at root and tip
};

struct ComprehensiveSettings {
  int azimuth_steps = 72;    // N_psi steps per revolution (the time step is 2 pi/N_psi)
  int radial_elements = 40;  // blade elements between the root cutout and the tip
  ElementSpacing spacing = ElementSpacing::uniform;
  std::string inflow_model = "peters-he";  // name for make_inflow_model
  InflowOptions inflow_options{};          // options of that model (inflow_model.hpp)
  // Periodicity: the reported revolution closes on itself, max |z(psi0 + 2 pi) - z(psi0)| below
  // this tolerance over z = the coordinates (rad) and their rates q' = dq/dpsi, the inflow states
  // and, in the blade-symmetric march, blade 1's stored inflow forcing (the residual of the
  // one-revolution map at the revolution's start).
  double periodic_tolerance = 1e-6;
  int max_revolutions = 60;
  // Anderson acceleration of the one-revolution map (anderson_acceleration.hpp): the start of
  // each revolution is extrapolated from the last `acceleration_depth` + 1 revolutions instead
  // of taking the end of the last one. 0 marches plainly. The periodic solution is the same; the
  // test above then also requires the reported revolution to close on itself. A warm start
  // continues with the secant pairs of the response it came from
  // (RotorState::acceleration_history).
  int acceleration_depth = 8;
  // Finite-state dynamic inflow: the mass-flow parameters and wake skew (V, X) are frozen over
  // windows of this many azimuth steps, at each window's predicted midpoint
  // (InflowModel::hold_mass_flow; docs/comprehensive.md §5), instead of at each step's own
  // midpoint (1). Second order in the window length, so the periodic response tends to the same
  // solution as the step shrinks; the steps of a window share one factorisation. A window is
  // never longer than 30 deg (N_psi/12 steps; the N_b/rev variation of the mean inflow of a
  // 4-bladed rotor has a 90 deg period).
  int mass_flow_window_steps = 6;
  // Steady periodic flight with identical blades (each on its own hinges): blade b at azimuth
  // psi moves as blade 1 did at psi + 2 pi b/N_b, so only blade 1 is integrated and the other
  // blades' loads (which drive the inflow) are blade 1's at their azimuths, the most recent ones
  // computed. Converges to the same periodic response as integrating every blade, at 1/N_b of the
  // cost. Used when the dynamics allows it and azimuth_steps is a multiple of N_b.
  bool blade_symmetry = true;
  // Delta airloads drive the blades and the totals; by default the inflow model is forced by the
  // lifting-line loads alone (docs/comprehensive.md §6). true forces it with c_LL + delta c.
  bool delta_airloads_force_inflow = false;
};

// Throws ComprehensiveInputError (file "", location = member path such as
// "/hub/flap_hinge_offset_m", the value, what was expected) for invalid input. The location is a
// JSON-pointer-like path relative to the rotor so that a caller can prefix its own pointer.
void validate(const RotorModelInput& input);
void validate(const ComprehensiveSettings& settings);
void validate(const FlightCondition& flight);
void validate(const Controls& controls);

}  // namespace rotorcouple::comprehensive
