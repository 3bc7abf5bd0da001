#pragma once
// Derived key numbers of a case, for `rotorcouple check CASE.json` (DESIGN.md §5): per rotor the
// solidity, tip speed and Mach numbers, advance ratio, disk loading (when the trim has a thrust
// or CT target), Lock number, flap inertia and flap frequency.
//
// Lift-curve slope: the Lock number gamma = rho a c R^4 / I_beta (the ratio of aerodynamic to
// inertial flap moments; Leishman, Principles of Helicopter Aerodynamics, 2nd ed. 2006, Ch. 4)
// needs the blade's lift-curve slope a. It is taken from the rotor's own airfoil table, not 2 pi:
// the secant of cl between alpha = -2 deg and +2 deg at the Mach number of the 3/4-radius section
// in hover, M = 0.75 Omega R / a_sound, for the airfoil (blend) at r/R = 0.75. The chord c is the
// solidity-equivalent chord sigma pi R / N_b (the chord, for a rectangular blade).

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coupler/case.hpp"

namespace rotorcouple::coupler {

struct RotorSummary {
  std::string name;
  int blades = 0;
  double radius_m = 0.0;
  double root_cutout_m = 0.0;
  double omega_rad_s = 0.0;
  double rpm = 0.0;
  double solidity = 0.0;                  // N_b int c dr / (pi R^2), chord extended to the axis
  double thrust_weighted_solidity = 0.0;  // 3 int sigma(r) r^2 dr
  double tip_speed_m_s = 0.0;             // Omega R
  double tip_mach = 0.0;                  // Omega R / a
  double advancing_tip_mach = 0.0;        // (Omega R + V_inplane) / a
  double disk_area_m2 = 0.0;
  double advance_ratio = 0.0;             // mu = V_inplane / (Omega R)
  double freestream_inflow_ratio = 0.0;   // V component down through the disk / (Omega R)
  double disk_angle_of_attack_rad = 0.0;  // atan2(down-through component, in-plane component)
  double reference_chord_m = 0.0;         // sigma pi R / N_b
  double lift_slope_per_rad = 0.0;        // a, from the airfoil table (see above)
  double lift_slope_mach = 0.0;           // the Mach number a was taken at
  double lock_number = 0.0;
  bool lock_number_given = false;   // false: computed from mass_per_length_kg_m
  double flap_inertia_kg_m2 = 0.0;  // I_beta about the flap hinge
  // Rotating flap frequency nu_beta (per rev) of a blade with uniform mass:
  // nu^2 = 1 + (3/2) e/(R - e) + K_beta/(I_beta Omega^2) (Leishman 2006 Ch. 4; project formula
  // sheet §8; the hinge-offset term assumes uniform mass); teetering: nu^2 = 1 + K_beta/(2 I_beta
  // Omega^2).
  double flap_frequency_per_rev = 0.0;
  // From a CT or thrust_N target of this rotor, if the trim has one.
  std::optional<double> thrust_N;
  std::optional<double> thrust_coefficient;
  std::optional<double> thrust_coefficient_over_solidity;
  std::optional<double> disk_loading_N_m2;                 // T / A
  std::optional<double> ideal_hover_induced_velocity_m_s;  // sqrt(T / (2 rho A))
};

struct CaseSummary {
  std::string name;
  std::string description;
  std::string file;
  Atmosphere atmosphere;
  FlightCondition flight;
  std::vector<RotorSummary> rotors;
  std::string inflow;  // model name
  std::string trim;    // "newton: CT(main) = 0.00459 by collective(main)" or "none"
  std::string cfd;     // solver name
  // How the LBM represents the rotors: "disk", "actuator-line"; empty for other solvers.
  std::string cfd_rotor_model;
  std::string coupling;  // "delta-airloads, max 20 cycles, acceleration iqn-ils"
  std::string output_dir;
};

CaseSummary summarize(const Case& c);

// The rotor's lift-curve slope a (1/rad) at Mach number mach, as described above (secant over
// +-2 deg at r/R = 0.75).
double reference_lift_slope_per_rad(const RotorDefinition& rotor, double mach);

// Flap inertia I_beta about the flap hinge, from the Lock number (I = rho a c R^4 / gamma) or
// from the uniform mass per length (I = m (R - e)^3 / 3), with a and c as described above.
double flap_inertia_kg_m2(const RotorDefinition& rotor, const airloads::AtmosphereState& air);

// JSON form for `rotorcouple check --json` (keys as in RotorSummary, angles in degrees as
// "*_deg", optional values null when absent).
void to_json(nlohmann::json& json, const CaseSummary& summary);

// A few lines of text for a terminal.
std::string summary_text(const CaseSummary& summary);

}  // namespace rotorcouple::coupler
