#pragma once
// Pitt–Peters three-state inflow (Pitt & Peters, Vertica 5(1), 1981), in the form of Peters,
// "How dynamic inflow survives in the competitive world of rotorcraft aerodynamics", J. AHS 54,
// 011001 (2009), Eqs. (7)–(11), with the mass-flow matrix diag(V_T, V, V) of Peters & HaQuang,
// J. AHS 33(4), 1988, so that the steady mean inflow is Glauert's momentum theory:
//     [M] {ν̇_0, ν̇_s, ν̇_c} + diag(V_T, V, V) [L]^{-1} {ν_0, ν_s, ν_c} = {C_T, C_Mx, -C_My},
//     λ_i(r, ψ) = ν_0 + ν_s r sin ψ + ν_c r cos ψ,
//     [M] = diag(8/(3π), 16/(45π), 16/(45π)),
//     [L] = | 1/2         0           -15πX/64  |
//           | 0           2(1 + X²)   0         |      X = tan(χ/2),
//           | 15πX/64     0           2(1 - X²) |
// C_Mx, C_My the hub-frame roll and pitch moments of inflow_model.hpp (Peters' {-C_L, -C_M}).
// Steady response to thrust alone: ν_c/ν_0 = L_31/L_11 = (15π/32) tan(χ/2) (formula sheet §4).
//
// State: {ν_0, ν_s, ν_c}. "pitt-peters-static" is the steady solution of the same equations,
// "pitt-peters" integrates them (inflow_finite_state.hpp).
//
// PittPetersLMatrix::peters_he_galerkin replaces the constants by those of the 3-state
// Peters–He model ((m, n) = (0,1), (1,2)) written in these variables:
//     L = | 9/16     0               -3πX/8         |
//         | 0        (75/32)(1 + X²)  0             |
//         | 3πX/8    0               (75/32)(1 - X²)|
// with the same [M] (docs/inflow-models.md §6.5 derives it; the tests use it as the oracle of the
// Peters–He truncation).

#include <Eigen/Core>

#include "solvers/comprehensive/inflow_finite_state.hpp"

namespace rotorcouple::comprehensive {

// [L] of the model for X = tan(χ/2), state order {ν_0, ν_s, ν_c}.
Eigen::Matrix3d pitt_peters_l_matrix(
    double tan_half_skew, PittPetersLMatrix constants = PittPetersLMatrix::pitt_peters_1981);
// [M] = diag(8/(3π), 16/(45π), 16/(45π)).
Eigen::Vector3d pitt_peters_apparent_mass();

class PittPetersInflow : public FiniteStateInflow {
 public:
  PittPetersInflow(Dynamics dynamics, const InflowOptions& options = {});
  std::string_view name() const noexcept override {
    return dynamics() == Dynamics::dynamic ? "pitt-peters" : "pitt-peters-static";
  }

  double induced_inflow_ratio(double r_R, double psi_rad) const override;
  void induced_inflow_on_stations(double psi_rad, std::span<double> out) const override;

 protected:
  void assemble_influence(std::size_t block, double tan_half_skew,
                          Eigen::MatrixXd& L) const override;
  void compute_forces(const BladeLoads& loads, Eigen::VectorXd& g) const override;
  Eigen::Index line_projection_size() const override { return 2; }
  void project_line(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p) const override;
  Eigen::Index azimuth_factor_size() const override { return 2; }
  void azimuth_factors(double cos_psi, double sin_psi,
                       Eigen::Ref<Eigen::VectorXd> a) const override;
  void add_line_forces(const Eigen::Ref<const Eigen::VectorXd>& p,
                       const Eigen::Ref<const Eigen::VectorXd>& a, double blades_per_line,
                       Eigen::VectorXd& g) const override;

 private:
  PittPetersLMatrix constants_;
};

}  // namespace rotorcouple::comprehensive
