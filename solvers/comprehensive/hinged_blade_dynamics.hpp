#pragma once
// Rigid blades on hinges (docs/comprehensive.md §3): a flap hinge at offset e_beta with spring
// and damper, an optional lag hinge at e_zeta >= e_beta with spring and damper, precone and
// pitch-flap coupling delta_3; hub types articulated, hingeless (the offset-hinge-plus-spring
// equivalent of a cantilevered blade) and teetering (two blades on one teeter hinge at the shaft).
//
// Kinematics are exact (no small-angle approximation). In the rotating azimuth frame (i, j, k) of
// blade_dynamics.hpp, flap beta turns the blade about -j and lag zeta about the flapped normal:
//   e1 = cos b i + sin b k,  e3 = -sin b i + cos b k        (after flap)
//   e_s = cos z e1 - sin z j,  e_t = sin z e1 + cos z j,  e_n = e3   (after lag)
//   p(r) = e_beta i + (e_zeta - e_beta) e1 + (r - e_zeta) e_s       (outboard of the lag hinge)
// The equations of motion are d'Alembert's principle in generalized coordinates,
//   sum_m dm J^T (J q'' + h + 2 k x p' + k x (k x p)) = Q/Omega^2 + Q_spring/Omega^2,
// with J = dp/dq and h = p'' - J q'' (the velocity-product terms), evaluated on Gauss points along
// the blade (exact for the uniform blade: the integrands are polynomials of degree <= 2 in r).
// For a uniform blade this gives the textbook rotating flap frequency
// nu_beta^2 = 1 + (3/2) e/(1 - e) + K_beta/(I_beta Omega^2) (Johnson 1980, §9.2) and lag
// frequency nu_zeta^2 = (3/2) e/(1 - e) + K_zeta/(I_zeta Omega^2) for coincident hinges.
// Gravity is neglected (it is of order g/(Omega^2 R) ~ 1e-3 of the centrifugal terms).
// Teetering: blade 1 flaps by beta_p + q, blade 2 by beta_p - q about the shaft axis (no
// undersling); the flap spring and damper act on q.

#include <array>
#include <vector>

#include "solvers/comprehensive/blade_dynamics.hpp"
#include "solvers/comprehensive/rotor_model_input.hpp"

namespace rotorcouple::comprehensive {

class HingedBladeDynamics final : public BladeDynamics {
 public:
  // Validates the hub and mass (ComprehensiveInputError with "/hub/..." or "/mass/..."
  // locations): teetering needs 2 blades, no offset and no lag hinge; e_zeta >= e_beta; offsets
  // below the radius; springs and dampers >= 0; exactly one of mass per length and Lock number.
  explicit HingedBladeDynamics(const RotorModelInput& input);

  int blade_count() const override { return blades_; }
  std::size_t coordinate_count() const override { return coordinates_; }
  std::string coordinate_name(std::size_t index) const override;
  bool has_lag() const override { return lag_; }
  bool independent_identical_blades() const override { return type_ != HubType::teetering; }
  std::size_t coordinates_per_blade() const override { return per_blade_; }

  BladeAngles blade_angles(int blade, std::span<const double> q,
                           std::span<const double> dq) const override;
  void section_motion(int blade, std::span<const double> q, std::span<const double> dq,
                      double omega_rad_s, std::span<const BladeStation> stations,
                      std::span<SectionMotion> out) const override;
  void add_generalized_forces(int blade, std::span<const double> q,
                              std::span<const BladeStation> stations,
                              std::span<const SectionLoad> loads,
                              std::span<double> Q) const override;
  void accelerations(std::span<const double> q, std::span<const double> dq, double omega_rad_s,
                     std::span<const double> Q, std::span<double> ddq) const override;
  void blade_accelerations(int blade, std::span<const double> q, std::span<const double> dq,
                           double omega_rad_s, std::span<const double> Q,
                           std::span<double> ddq) const override;
  void initial_state(double coning_rad, std::span<double> q, std::span<double> dq) const override;
  double flap_inertia_kg_m2() const override { return flap_inertia_kg_m2_; }
  double flap_frequency_squared_per_rev2(double omega_rad_s) const override;

  double mass_per_length_kg_m() const { return mass_per_length_kg_m_; }

 private:
  struct MassPoint {
    double radius_m;
    double mass_kg;
  };
  // Hinge angles of one blade and the trigonometry shared by its sections.
  struct Pose {
    double flap, lag, flap_rate, lag_rate;  // rad, rad/rad
    double cb, sb, cz, sz;
    Eigen::Vector3d e1, e3, span, forward;
  };
  // Empty dq: rates taken as zero (for the virtual work, which needs the angles only).
  Pose pose(int blade, std::span<const double> q, std::span<const double> dq) const;
  // Position, dp/dpsi, the two columns of J (flap, lag), h and the section frame at radius r.
  struct PointKinematics {
    Eigen::Vector3d p, dp, J_flap, J_lag, h;
    const Eigen::Vector3d* span;
    const Eigen::Vector3d* forward;
    const Eigen::Vector3d* normal;
    int segment;  // 0 hub (inboard of the flap hinge), 1 between hinges, 2 outboard of the lag
                  // hinge
  };
  PointKinematics point(const Pose& pose, double radius_m) const;
  // Blade-level inertial terms in hinge space: mass matrix (flap, lag) and generalized inertial
  // force -sum dm J^T (h + 2 k x p' + k x (k x p)).
  void hinge_inertia(const Pose& pose, double mass[2][2], double force[2]) const;
  // ddq of articulated/hingeless blade b (its flap and lag entries).
  void own_accelerations(int b, std::span<const double> q, std::span<const double> dq,
                         double omega_rad_s, std::span<const double> Q,
                         std::span<double> ddq) const;

  HubType type_;
  int blades_;
  bool lag_;
  std::size_t coordinates_;
  std::size_t per_blade_;  // coordinates per blade (articulated/hingeless)
  double radius_m_;
  double flap_offset_m_;
  double lag_offset_m_;
  double flap_spring_, flap_damper_, lag_spring_, lag_damper_;
  double precone_rad_;
  double pitch_flap_ratio_;  // tan(delta_3)
  double mass_per_length_kg_m_;
  double flap_inertia_kg_m2_;
  std::vector<MassPoint> mass_points_;
  Eigen::Vector3d unit_j_ = Eigen::Vector3d::UnitY();
  Eigen::Vector3d unit_i_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d unit_k_ = Eigen::Vector3d::UnitZ();
};

}  // namespace rotorcouple::comprehensive
