#include "solvers/comprehensive/inflow_pitt_peters.hpp"

#include <cmath>
#include <numbers>

namespace rotorcouple::comprehensive {

Eigen::Matrix3d pitt_peters_l_matrix(double tan_half_skew, PittPetersLMatrix constants) {
  constexpr double pi = std::numbers::pi;
  const double X = tan_half_skew;
  // Pitt–Peters (Peters 2009 Eq. 11) or the Galerkin constants of the 3-state Peters–He model.
  const bool pp = constants == PittPetersLMatrix::pitt_peters_1981;
  const double mean = pp ? 0.5 : 9.0 / 16.0;
  const double cyclic = pp ? 2.0 : 75.0 / 32.0;
  const double skew = (pp ? 15.0 * pi / 64.0 : 3.0 * pi / 8.0) * X;
  Eigen::Matrix3d L;
  L << mean, 0.0, -skew,                 //
      0.0, cyclic * (1.0 + X * X), 0.0,  //
      skew, 0.0, cyclic * (1.0 - X * X);
  return L;
}

Eigen::Vector3d pitt_peters_apparent_mass() {
  constexpr double pi = std::numbers::pi;
  return {8.0 / (3.0 * pi), 16.0 / (45.0 * pi), 16.0 / (45.0 * pi)};
}

PittPetersInflow::PittPetersInflow(Dynamics dynamics, const InflowOptions& options)
    : FiniteStateInflow(dynamics, options), constants_(options.pitt_peters_l_matrix) {
  // One block {ν_0, ν_s, ν_c}; V_T on the mean state (momentum theory), V on the cyclic states.
  add_block(pitt_peters_apparent_mass(), {true, false, false});
  set_means(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(1.0, 0.0, 0.0));
}

void PittPetersInflow::assemble_influence(std::size_t, double tan_half_skew,
                                          Eigen::MatrixXd& L) const {
  L = pitt_peters_l_matrix(tan_half_skew, constants_);
}

void PittPetersInflow::compute_forces(const BladeLoads& loads, Eigen::VectorXd& g) const {
  const RotorLoadCoefficients c = load_coefficients(loads);
  g(0) = c.thrust;
  g(1) = c.roll_moment;    // -C_L in Peters' notation
  g(2) = -c.pitch_moment;  // -C_M
}

void PittPetersInflow::project_line(std::span<const double> f,
                                    Eigen::Ref<Eigen::VectorXd> p) const {
  // Thrust Σ f Δr and first moment Σ f r Δr of the line (inflow_model.hpp, top of file).
  const std::vector<double>& r = station_r_R();
  const std::vector<double>& dr = station_dr_R();
  double thrust = 0.0, moment = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    thrust += f[i] * dr[i];
    moment += f[i] * r[i] * dr[i];
  }
  p(0) = thrust;
  p(1) = moment;
}

void PittPetersInflow::azimuth_factors(double cos_psi, double sin_psi,
                                       Eigen::Ref<Eigen::VectorXd> a) const {
  a(0) = sin_psi;
  a(1) = cos_psi;
}

void PittPetersInflow::add_line_forces(const Eigen::Ref<const Eigen::VectorXd>& p,
                                       const Eigen::Ref<const Eigen::VectorXd>& a,
                                       double blades_per_line, Eigen::VectorXd& g) const {
  // {C_T, C_Mx, -C_My} as in compute_forces: C_Mx = Σ f r sin ψ Δr, -C_My = Σ f r cos ψ Δr
  // (a = sin ψ, cos ψ).
  g(0) += blades_per_line * p(0);
  g(1) += blades_per_line * p(1) * a(0);
  g(2) += blades_per_line * p(1) * a(1);
}

double PittPetersInflow::induced_inflow_ratio(double r_R, double psi_rad) const {
  return y_(0) + r_R * (y_(1) * std::sin(psi_rad) + y_(2) * std::cos(psi_rad));
}

void PittPetersInflow::induced_inflow_on_stations(double psi_rad, std::span<double> out) const {
  if (out.size() != n_stations()) InflowModel::induced_inflow_on_stations(psi_rad, out);  // throws
  const double gradient = y_(1) * std::sin(psi_rad) + y_(2) * std::cos(psi_rad);
  const std::vector<double>& r = station_r_R();
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = y_(0) + gradient * r[i];
}

}  // namespace rotorcouple::comprehensive
