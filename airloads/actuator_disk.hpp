#pragma once
// The actuator disk as a momentum source, independent of the flow solver (DESIGN.md §1.4):
// the built-in CFD solvers (solvers/lbm, later solvers/fv) spread it on their cells and feed it
// the air velocity they sample at the disk. docs/lbm.md "Actuator disk".
//
// Loads. The force the blades receive per unit disk area at (r, psi) is the time average over
// one revolution of N_b blades passing: N_b/(2 pi r) times the sectional force per span
// (DESIGN.md §1.4), split into
//   p_z  along the thrust axis (+ up),
//   p_x  in the disk plane, + opposing the rotation (the drag direction F_x of
//        section_aerodynamics.hpp), so the blade force per area is p_z e_z - p_x e_t.
// The fluid receives the opposite, -(p_z e_z - p_x e_t) per area (Newton's third law).
//
// Spreading. Per area becomes per volume through a Gaussian in the disk-normal distance n,
//   g(n) = exp(-n^2/(2 w^2)) / (sqrt(2 pi) w erf(3/sqrt 2))   for |n| <= 3 w, 0 beyond,
// (the truncated Gaussian renormalised so that it integrates to exactly one), and a radial edge
// factor that ramps linearly from 0 to 1 over one ramp width centred on the root and the tip
// radius: a cell whose centre lies half a ramp outside the annulus gets nothing, a cell half a
// ramp inside gets everything. The ramp keeps the total force of a disk that cuts through
// Cartesian cells at an arbitrary angle close to the continuous value (the staircase error of a
// hard edge is O(dx/R), the ramp's is much smaller, tests/airloads/test_actuator_disk.cpp).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "airloads/airfoil_table.hpp"
#include "airloads/airload_map.hpp"
#include "airloads/atmosphere.hpp"
#include "airloads/disk_grid.hpp"
#include "airloads/disk_tip_treatment.hpp"
#include "airloads/rotor_disk.hpp"
#include "airloads/section_aerodynamics.hpp"

namespace rotorcouple::airloads {

// ---- Spreading ---------------------------------------------------------------------------------

// The truncated, renormalised Gaussian g(n) above [1/m]; zero for |n| > 3 w. width_m > 0.
double disk_normal_kernel(double normal_m, double width_m) noexcept;
// Linear ramp of width ramp_m centred on root_m and on tip_m (ramp_m = 0: a hard edge).
double disk_radial_edge_factor(double r_m, double root_m, double tip_m, double ramp_m) noexcept;

struct DiskSpreading {
  double width_m = 0.0;  // Gaussian width w along the normal
  double ramp_m = 0.0;   // radial edge ramp width (normally one cell)
  double root_m = 0.0;   // inner edge of the loaded annulus
  double tip_m = 0.0;    // outer edge
  // Largest |n| and r that receive a force (for bounding boxes of candidate cells).
  double normal_extent_m() const { return 3.0 * width_m; }
  double radial_extent_m() const { return tip_m + 0.5 * ramp_m; }
  // g(n) times the edge factor [1/m]: multiply a force per area by it to get a force per volume.
  double weight(const HubFrame::DiskCoordinates& d) const noexcept;
};

// ---- Disk load ---------------------------------------------------------------------------------

// The force per disk area on the blades at every point of an exchange grid.
struct DiskLoad {
  DiskGrid grid;
  Eigen::ArrayXXd thrust_Pa;    // p_z, n_r x N_psi
  Eigen::ArrayXXd in_plane_Pa;  // p_x, + opposing the rotation

  static DiskLoad zeros(const DiskGrid& grid);
  DiskLoad& operator*=(double factor);
  // this <- (1 - relaxation) this + relaxation target (same grid, else AirloadsInputError).
  void relax_towards(const DiskLoad& target, double relaxation);
};

// N_b / (2 pi r): from a sectional force per span to a force per disk area (r_m > 0).
double disk_area_factor(int blades, double r_m) noexcept;

// Uniform thrust T over the loaded annulus of the grid (p_z = T / (pi R^2 (r_tip^2 - r_root^2)),
// no torque), so that integrate() returns T exactly.
DiskLoad uniform_disk_load(const DiskGrid& grid, double thrust_N, double radius_m);
// From a prescribed airload map: F_z, F_x per span of M^2c_n, M^2c_c at the section pitch
// (state.motion.pitch_rad) and inflow angle atan2(U_P, U_T) of the state's motion maps
// (section_forces_from_mach_scaled), times N_b/(2 pi r). The map must be on state.grid.
DiskLoad disk_load_from_airloads(const AirloadMap& airloads, const RotorDiskState& state,
                                 const AtmosphereState& atmosphere);
// The inverse for a load that has no sectional origin (uniform thrust): N', C' from F_z, F_x at
// the section pitch, M^2c_m = 0.
AirloadMap airloads_from_disk_load(const DiskLoad& load, const RotorDiskState& state,
                                   const AtmosphereState& atmosphere);

struct DiskTotals {
  double thrust_N = 0.0;   // integral of p_z over the annulus
  double torque_Nm = 0.0;  // integral of p_x r over the annulus (> 0: absorbed by the rotor)
};
// Exact integrals of the piecewise-linear (in r) interpolant, disk_field.hpp quadrature.
DiskTotals integrate(const DiskLoad& load, double radius_m);

// ---- Blade element at the disk -----------------------------------------------------------------

// Section velocities of a blade at (r, psi) from the air velocity u there (case frame, m/s).
// Derivation (small flap angle beta, disk plane = hub plane, lag motion neglected): the blade
// axis is e_r cos(beta) + e_z sin(beta) ~ e_r + beta e_z, its normal n ~ e_z - beta e_r; the
// section moves with Omega r e_t + r beta_dot n. The relative wind w = u - (Omega r e_t +
// r beta_dot n) gives, with U_T + from leading to trailing edge and U_P + down through the blade
// plane (section_aerodynamics.hpp),
//   U_T = -w.e_t = Omega r - u.e_t,
//   U_P = -w.n   = -u.e_z + beta (u.e_r) + r beta_dot,
//   U_R =  w.(e_r + beta e_z) = u.e_r + beta (u.e_z).
struct BladeVelocities {
  double tangential_m_s = 0.0;
  double perpendicular_m_s = 0.0;
  double radial_m_s = 0.0;
};
BladeVelocities blade_velocities(const HubFrame& frame, double omega_rad_s, double r_m,
                                 double psi_rad, double flap_rad, double flap_rate_rad_s,
                                 const Eigen::Vector3d& air_velocity_m_s) noexcept;

// Blade-element evaluation of one rotor on its exchange grid: chord, airfoil blend and tip-loss
// factor per station are fixed at construction; pitch and flap come from state.motion. The tip
// and root treatment (disk_tip_treatment.hpp) is either the rotor's tip-loss factor on the lift
// or Prandtl's F on the inflow; the latter needs the free stream (case frame, m/s) to tell the
// induced part of the sampled velocity from the rest.
class BladeElementDisk {
 public:
  // Throws AirloadsInputError if a section names an airfoil that state.airfoils lacks.
  BladeElementDisk(const RotorDiskState& state, const AtmosphereState& atmosphere,
                   const DiskTipTreatment& tip_treatment = {},
                   const Eigen::Vector3d& wind_m_s = Eigen::Vector3d::Zero());

  struct PointResult {
    SectionAirloads airloads;  // loads after the tip treatment (lift factor or inflow)
    double thrust_Pa = 0.0;    // p_z = N_b/(2 pi r) F_z
    double in_plane_Pa = 0.0;  // p_x = N_b/(2 pi r) F_x
  };
  // At grid point (station i, azimuth k) from the air velocity sampled there (case frame).
  PointResult evaluate(std::size_t station, std::size_t azimuth,
                       const Eigen::Vector3d& air_velocity_m_s) const;
  // At station i and any azimuth psi (an actuator line's blade between the grid's azimuths):
  // pitch, flap and flap rate interpolated linearly in psi between the bracketing grid azimuths
  // (periodic).
  PointResult evaluate_at(std::size_t station, double psi_rad,
                          const Eigen::Vector3d& air_velocity_m_s) const;
  // The blade's pitch, flap and flap rate at station i and azimuth psi, as evaluate_at uses them.
  struct Motion {
    double pitch_rad = 0.0;
    double flap_rad = 0.0;
    double flap_rate_rad_s = 0.0;
  };
  Motion motion_at(std::size_t station, double psi_rad) const;
  // The whole grid: air_velocity(i + n_r k) is the velocity at (r_i, psi_k). Returns the load
  // and (through `airloads`, if not null) the c_CFD map.
  DiskLoad evaluate(const std::vector<Eigen::Vector3d>& air_velocity_m_s,
                    AirloadMap* airloads = nullptr) const;

  // Airfoil coefficients of station i, linearly blended between the two tables of the
  // bracketing sections (as the comprehensive module does).
  AirfoilCoefficients coefficients(std::size_t station, double alpha_rad, double mach) const;
  double tip_loss_factor(std::size_t station, double inflow_angle_rad) const;
  const DiskTipTreatment& tip_treatment() const { return tip_treatment_; }

 private:
  struct Station {
    double r_m = 0.0;
    double chord_m = 0.0;
    std::size_t inboard = 0;   // index into tables_
    std::size_t outboard = 0;  // blended with weight outboard_weight (0: inboard only)
    double outboard_weight = 0.0;
  };
  // prandtl_inflow: the U_P at which U_P = U_P,sampled + (1/F - 1) v_own (disk_tip_treatment.hpp)
  // holds at the section of `flow` (whose U_P is the sampled one).
  double blade_perpendicular_velocity(std::size_t station, SectionFlow flow) const;
  PointResult evaluate_motion(std::size_t station, double psi_rad, const Motion& motion,
                              const Eigen::Vector3d& air_velocity_m_s) const;
  HubFrame frame_;
  DiskGrid grid_;
  BladeMotionMaps motion_;
  TipLoss tip_loss_;
  DiskTipTreatment tip_treatment_;
  TipLoss prandtl_;              // prandtl_inflow: F with the root factor if asked for
  double wind_climb_m_s_ = 0.0;  // free stream along -e_z (+ climb)
  double wind_in_plane_m_s_ = 0.0;
  int blades_ = 0;
  double radius_m_ = 0.0;
  double omega_rad_s_ = 0.0;
  double density_kg_m3_ = 0.0;
  double speed_of_sound_m_s_ = 0.0;
  std::vector<AirfoilTable> tables_;  // the tables the sections use (indices stay valid on copy)
  std::vector<Station> stations_;
};

}  // namespace rotorcouple::airloads
