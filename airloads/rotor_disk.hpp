#pragma once
// One rotor as a CFD actuator disk sees it in one coupling cycle, and what the CFD gives back
// (DESIGN.md §1.1, §1.4). Shared by the built-in CFD solvers (solvers/lbm, solvers/fv), the
// adapters and the coupler; the file adapter writes the same content as request.json and reads
// result.json (docs/file-adapter.md), so an external CFD needs none of these headers.
//
// Frames (DESIGN.md §3): the case (vehicle) frame and each rotor's hub frame have x aft,
// y starboard, z up; the hub frame is the case frame turned by the rotor's shaft tilts.

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "airloads/airfoil_table.hpp"
#include "airloads/airload_map.hpp"
#include "airloads/atmosphere.hpp"
#include "airloads/disk_field.hpp"
#include "airloads/rotor_geometry.hpp"
#include "airloads/tip_loss.hpp"

namespace rotorcouple::airloads {

// The air the rotors sit in: the free stream relative to the vehicle (case frame), e.g.
// V (cos a, 0, -sin a) for a disk angle a (nose-down positive), and the atmosphere.
struct FlowConditions {
  AtmosphereState atmosphere{};
  Eigen::Vector3d wind_m_s = Eigen::Vector3d::Zero();
};

// Where a rotor's hub frame sits in the case frame and which way its blades turn.
struct HubFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  // Columns: the hub x (aft), y (starboard) and z (up the shaft) axes in case-frame components,
  // axes = R_y(-tau) R_x(-phi) for the forward tilt tau and the lateral tilt phi of the shaft
  // (the same z axis as coupler/case_summary.cpp).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  // +1 counter-clockwise seen from above (psi turns from hub x towards hub y), -1 clockwise.
  int rotation_sign = 1;

  static HubFrame of(const RotorGeometry& geometry);

  // Unit vectors in the case frame at azimuth psi (DESIGN.md §3: psi = 0 aft, growing in the
  // direction of rotation): radial (outward along the blade), tangential (the direction the
  // blade moves) and thrust (up the shaft).
  Eigen::Vector3d radial_axis(double psi_rad) const;
  Eigen::Vector3d tangential_axis(double psi_rad) const;
  Eigen::Vector3d thrust_axis() const { return axes.col(2); }
  // The point of the disk plane at radius r and azimuth psi, case frame.
  Eigen::Vector3d point_m(double r_m, double psi_rad) const;
  // A case-frame point in disk coordinates: radius in the disk plane, azimuth in [0, 2 pi),
  // and signed distance along the thrust axis.
  struct DiskCoordinates {
    double r_m = 0.0;
    double psi_rad = 0.0;
    double normal_m = 0.0;
  };
  DiskCoordinates disk_coordinates(const Eigen::Vector3d& point_m) const;
};

// Blade pitch and motion on the exchange grid, as the comprehensive model computed them for the
// trimmed (periodic) revolution of blade 1, plus the section velocities it used (for reference
// and for checks: a CFD evaluates its own velocities). Signs as airloads/section_aerodynamics.hpp.
struct BladeMotionMaps {
  DiskField pitch_rad;                   // theta: collective + twist + cyclic + pitch-flap coupling
  DiskField flap_rad;                    // beta, + up
  DiskField flap_rate_rad_s;             // d beta / dt
  DiskField lag_rad;                     // zeta, + against the rotation (zero without a lag hinge)
  DiskField tangential_velocity_m_s;     // U_T
  DiskField perpendicular_velocity_m_s;  // U_P, + down through the disk
  DiskField radial_velocity_m_s;         // U_R, + outward
};

// Everything a CFD disk needs of one rotor in one cycle.
struct RotorDiskState {
  RotorGeometry geometry;  // blades, radius, sections, position, shaft tilts, azimuth phase
  std::map<std::string, AirfoilTable> airfoils;  // by the ids the sections name
  TipLoss tip_loss;
  double omega_rad_s = 0.0;
  double collective_rad = 0.0;  // theta_0 (at the blade root, twist added on top)
  double cyclic_cos_rad = 0.0;  // theta_1c
  double cyclic_sin_rad = 0.0;  // theta_1s
  double coning_rad = 0.0;      // beta_0
  double flap_cos_rad = 0.0;    // beta_1c
  double flap_sin_rad = 0.0;    // beta_1s
  double thrust_N = 0.0;        // of the comprehensive model's total loads c_total
  DiskGrid grid;                // the exchange grid; every map below and in the result is on it
  BladeMotionMaps motion;
  AirloadMap total_airloads;  // c_total = c_LL + delta c of this cycle
  InflowMap inflow;           // the comprehensive model's total lambda (free stream + induced)

  HubFrame hub_frame() const { return HubFrame::of(geometry); }
  double tip_speed_m_s() const { return omega_rad_s * geometry.radius_m; }
};

// The statistical error of a time-averaged CFD result (docs/coupler.md §2.1): the standard
// error of the mean over the averaging window of an unsteady, statistically stationary flow
// (solvers/lbm/time_average_error.hpp for the estimator). A steady solver reports zeros: its
// result has no sampling error (its iteration error is what its residual tolerance bounds).
struct TimeAverageError {
  AirloadMap airloads;  // standard error of every entry of c_CFD (M^2 c_n, M^2 c_c, M^2 c_m)
  double thrust_N = 0.0;
  double torque_Nm = 0.0;
  double CT = 0.0;
  double inflow_ratio_mean = 0.0;
  // Of the averaged series: samples in the average and the integrated autocorrelation time of
  // the c_CFD map in those samples (0.5: uncorrelated); reliable = false when the estimator's
  // window did not fit the record (the errors are then lower bounds).
  double samples = 0.0;
  double autocorrelation_time_samples = 0.5;
  bool reliable = true;
};

// What the CFD returns for one rotor.
struct RotorDiskResult {
  AirloadMap airloads;  // c_CFD on the request's grid
  InflowMap inflow;     // lambda the CFD sees at the disk (free stream + induced), + down
  double thrust_N = 0.0;
  double torque_Nm = 0.0;          // absorbed by the rotor (> 0 in normal operation)
  double CT = 0.0;                 // thrust_N / (rho A (Omega R)^2)
  double inflow_ratio_mean = 0.0;  // area-weighted mean of lambda over the loaded annulus
  // Absent: the CFD did not say (an external code that does not report it).
  std::optional<TimeAverageError> standard_error;
};

// Throw AirloadsInputError naming `source` (a file or "memory adapter") and the offending member
// unless every map is on state.grid with finite values, the geometry is valid and Omega > 0.
void validate(const RotorDiskState& state, std::string_view source);
// The same for a result against the grid of its request: a different grid is an error, never a
// silent resample.
void validate(const RotorDiskResult& result, const DiskGrid& request_grid, std::string_view source);
// Sets result.CT from result.thrust_N and result.inflow_ratio_mean (the annulus area mean) from
// result.inflow, for the rotor of `state` in air of density_kg_m3.
void set_derived_means(RotorDiskResult& result, const RotorDiskState& state, double density_kg_m3);

}  // namespace rotorcouple::airloads
