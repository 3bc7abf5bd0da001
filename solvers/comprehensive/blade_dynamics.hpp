#pragma once
// The structural side of the rotor model as a small multibody system (docs/comprehensive.md §3).
//
// The blade element code never sees hinges or modes: it asks a BladeDynamics for the motion of
// each blade section (position, velocity, orientation, pitch increment) from the generalized
// coordinates q and their rates, and hands back the section loads, which the dynamics turns into
// generalized forces by virtual work. A rigid blade on hinges (hinged_blade_dynamics.hpp) is one
// implementation; elastic modes or more bodies are another implementation of the same interface.
//
// Time is the azimuth psi = Omega t (rad): q' = dq/dpsi, q'' = d2q/dpsi2.
//
// Rotating azimuth frame of a blade (the frame of every vector here): i radial, pointing to the
// undeformed blade at its azimuth psi_b; j in the direction of rotation; k up along the shaft.
// The frame turns with the shaft at Omega about k; in it a counter-clockwise and a clockwise
// rotor look the same (the hub-frame mapping, with y mirrored for clockwise rotors, is the rotor
// model's job).

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>

#include "solvers/comprehensive/blade_elements.hpp"

namespace rotorcouple::comprehensive {

// Motion of one blade section (reference-axis point) in the rotating azimuth frame.
struct SectionMotion {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // p
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  // dp/dt relative to the rotating frame
  Eigen::Vector3d span = Eigen::Vector3d::UnitX();         // e_s, outward along the blade axis
  // e_t: perpendicular to the span in the section's rotation plane, towards the leading edge of
  // the unpitched section (the direction of rotation for an undeflected blade).
  Eigen::Vector3d forward = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // e_n = e_s x e_t, "up"
  double pitch_rad = 0.0;  // pitch increment from the motion (pitch-flap coupling, elastic twist)
};

// Load per unit span acting on a section, in the rotating azimuth frame: force at the reference
// axis and moment about it.
struct SectionLoad {
  Eigen::Vector3d force_N_per_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_Nm_per_m = Eigen::Vector3d::Zero();
};

// Hinge-like measures of one blade for the outputs (flap and lag harmonics, maps).
struct BladeAngles {
  double flap_rad = 0.0;           // beta, positive up
  double flap_rate_per_rad = 0.0;  // dbeta/dpsi
  double lag_rad = 0.0;            // zeta, positive against the rotation
  double lag_rate_per_rad = 0.0;   // dzeta/dpsi
};

class BladeDynamics {
 public:
  virtual ~BladeDynamics() = default;

  virtual int blade_count() const = 0;
  virtual std::size_t coordinate_count() const = 0;
  // "blade 1 flap", "teeter", ...
  virtual std::string coordinate_name(std::size_t index) const = 0;
  // Whether the motion has a lag degree of freedom (outputs lag harmonics only then).
  virtual bool has_lag() const = 0;
  // True when blade b owns the coordinates [b n, (b + 1) n), n = coordinates_per_blade(), and
  // every blade has the same equations of motion: the blades are coupled only through the air.
  // The periodic response of steady flight can then be computed for blade 1 alone (RotorModel,
  // ComprehensiveSettings::blade_symmetry). False for a teetering rotor (one shared coordinate).
  virtual bool independent_identical_blades() const = 0;
  virtual std::size_t coordinates_per_blade() const = 0;

  virtual BladeAngles blade_angles(int blade, std::span<const double> q,
                                   std::span<const double> dq) const = 0;

  // Motion of blade `blade` at the given stations (BladeStation::radius_m along the undeformed
  // blade). Omega makes the rates dimensional. out.size() == stations.size().
  virtual void section_motion(int blade, std::span<const double> q, std::span<const double> dq,
                              double omega_rad_s, std::span<const BladeStation> stations,
                              std::span<SectionMotion> out) const = 0;

  // Q_j += sum_k w_k (F_k . dp_k/dq_j + M_k . dtheta_k/dq_j): the virtual work of the section
  // loads (per span) over the element widths w_k = stations[k].width_m. Q has coordinate_count()
  // entries (N m per rad).
  virtual void add_generalized_forces(int blade, std::span<const double> q,
                                      std::span<const BladeStation> stations,
                                      std::span<const SectionLoad> loads,
                                      std::span<double> Q) const = 0;

  // q'' from the equations of motion M(q) q'' = f(q, q') + Q/Omega^2, where f holds the
  // centrifugal, Coriolis, spring and damper terms and Q the applied generalized forces.
  virtual void accelerations(std::span<const double> q, std::span<const double> dq,
                             double omega_rad_s, std::span<const double> Q,
                             std::span<double> ddq) const = 0;
  // The same for the coordinates of blade `blade` only, for independent_identical_blades(): ddq
  // has coordinate_count() entries, those of the other blades are left unspecified. The
  // blade-symmetric march needs blade 1's alone (RotorModel). Default: accelerations().
  virtual void blade_accelerations(int blade, std::span<const double> q, std::span<const double> dq,
                                   double omega_rad_s, std::span<const double> Q,
                                   std::span<double> ddq) const {
    static_cast<void>(blade);
    accelerations(q, dq, omega_rad_s, Q, ddq);
  }

  // A starting state with every blade at flap angle `coning_rad`, no lag, no rates.
  virtual void initial_state(double coning_rad, std::span<double> q,
                             std::span<double> dq) const = 0;

  // Flap inertia about the flap hinge of one blade (kg m^2): the I_beta of the Lock number.
  virtual double flap_inertia_kg_m2() const = 0;
  // Rotating flap frequency of the linearised blade at zero flap, per rev squared (for the
  // closed-form starting coning and for reports): nu_beta^2 = 1 + e S_beta/I_beta +
  // K_beta/(I_beta Omega^2) for a rigid hinged blade.
  virtual double flap_frequency_squared_per_rev2(double omega_rad_s) const = 0;
};

}  // namespace rotorcouple::comprehensive
