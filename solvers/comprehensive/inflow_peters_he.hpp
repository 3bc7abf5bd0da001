#pragma once
// Peters–He finite-state (generalised dynamic wake) inflow: D.A. Peters, D.D. Boyd, C.J. He,
// J. AHS 34(4), 1989; D.A. Peters & C.J. He, J. AHS 36(3), 1991 and J. Aircraft 32(2), 1995.
// docs/inflow-models.md §6 has the derivation of the normalisations and what was verified.
//
//   λ_i(r, ψ) = Σ_m Σ_n φ_n^m(r) [α_n^m cos mψ + β_n^m sin mψ],  n = m+1, m+3, ...
//   φ_n^m(r)  = sqrt((2n+1) H_n^m) Σ_{q=m,m+2,..,n-1} r^q (-1)^{(q-m)/2} (n+q)!!
//                                        / [(q-m)!! (q+m)!! (n-q-1)!!],
//   H_n^m     = (n+m-1)!! (n-m-1)!! / [(n+m)!! (n-m)!!],        ((-1)!! = 0!! = 1)
// φ_n^m = P̄_n^m(ν)/ν, ν = sqrt(1 - r²), P̄ the associated Legendre functions normalised to
// ∫_0^1 P̄² dν = 1, hence the orthogonality  ∫_0^1 φ_n^m φ_j^m sqrt(1 - r²) r dr = δ_nj.
//
//   [K] {α̇} + [V] [L^c]^{-1} {α} = ½ {τ^c},   [K] {β̇} + [V] [L^s]^{-1} {β} = ½ {τ^s},
//   K_n^m = (2/π) H_n^m   (n + m odd),
//   τ_n^0  = (1/2π) Σ_q ∫ L̂_q φ_n^0 dr,   τ_n^{mc,ms} = (1/π) Σ_q ∫ L̂_q φ_n^m {cos, sin}(mψ_q) dr,
//   L̂_q = L_q/(ρ Ω² R³) = π f_q  (f the section thrust of inflow_model.hpp, so τ_1^0 = (√3/2) C_T),
//   [L^c]_{jn}^{0m} = X^m Γ_{jn}^{0m},
//   [L^c]_{jn}^{rm} = [X^{|m-r|} + (-1)^{min(r,m)} X^{m+r}] Γ_{jn}^{rm}   (r >= 1),
//   [L^s]_{jn}^{rm} = [X^{|m-r|} - (-1)^{min(r,m)} X^{m+r}] Γ_{jn}^{rm},
//   Γ_{jn}^{rm} = (-1)^{(n+j-2r)/2} 2 sqrt((2n+1)(2j+1))
//                 / [sqrt(H_n^m H_j^r) (n+j)(n+j+2)((n-j)² - 1)]           r + m even,
//               = (π/2) sgn(r - m) / [sqrt(H_n^m H_j^r) sqrt((2n+1)(2j+1))]  r + m odd, |j-n| = 1,
//               = 0                                                          otherwise.
// (r, j) indexes the row (response) state, (m, n) the column (forcing) state. ψ = 0 is downstream
// and X = tan(χ/2) >= 0 in forward flight. Both Γ forms were verified against a direct quadrature
// of the linearised actuator-disk flow (tests/comprehensive/test_inflow_actuator_disk_oracle.cpp).
//
// State vector: the cosine states α (m = 0..M, then n), then the sine states β (m = 1..M).

#include <Eigen/Core>
#include <vector>

#include "solvers/comprehensive/inflow_finite_state.hpp"

namespace rotorcouple::comprehensive {

// H_n^m and K_n^m = (π/2)^{(-1)^{n+m}} H_n^m; n > m >= 0.
double peters_he_h(int m, int n);
double peters_he_k(int m, int n);
// Γ_{jn}^{rm}: row state (r, j), column state (m, n), each with n + m odd.
double peters_he_gamma(int r, int j, int m, int n);

// φ_n^m(r) as r^m times a polynomial in r² (coefficients of r^{m+2k}).
class RadialShapeFunction {
 public:
  RadialShapeFunction(int m, int n);  // n > m >= 0, n + m odd
  int harmonic() const noexcept { return m_; }
  int index() const noexcept { return n_; }
  double operator()(double r_R) const;
  // ∫_0^1 φ r dr (exact, from the coefficients).
  double area_moment() const;
  const std::vector<double>& coefficients() const noexcept { return coefficients_; }

 private:
  int m_;
  int n_;
  std::vector<double> coefficients_;
};

class PetersHeInflow : public FiniteStateInflow {
 public:
  struct StateIndex {
    int m = 0;          // harmonic
    int n = 1;          // radial index
    bool sine = false;  // β_n^m (true) or α_n^m (false)
  };

  // Throws InflowInputError unless 0 <= max_harmonic, 1 <= radial_functions and the highest
  // polynomial order max_harmonic + 2 radial_functions - 1 <= 25 (beyond that the monomial form of
  // φ loses digits to cancellation).
  explicit PetersHeInflow(const InflowOptions& options = {});
  std::string_view name() const noexcept override { return "peters-he"; }

  double induced_inflow_ratio(double r_R, double psi_rad) const override;
  void induced_inflow_on_stations(double psi_rad, std::span<double> out) const override;

  int max_harmonic() const noexcept { return max_harmonic_; }
  int radial_functions() const noexcept { return radial_functions_; }
  const std::vector<StateIndex>& state_indices() const noexcept { return indices_; }
  const std::vector<RadialShapeFunction>& shape_functions() const noexcept { return shapes_; }
  // Position of (m, n, sine) in the state vector, or -1 if not a state of this truncation.
  int state_position(int m, int n, bool sine) const;

 protected:
  void on_stations_changed() override;
  void assemble_influence(std::size_t block, double tan_half_skew,
                          Eigen::MatrixXd& L) const override;
  void compute_forces(const BladeLoads& loads, Eigen::VectorXd& g) const override;
  Eigen::Index line_projection_size() const override { return station_weights_.rows(); }
  void project_line(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p) const override;
  Eigen::Index azimuth_factor_size() const override { return trig_.size(); }
  void azimuth_factors(double cos_psi, double sin_psi,
                       Eigen::Ref<Eigen::VectorXd> a) const override;
  void add_line_forces(const Eigen::Ref<const Eigen::VectorXd>& p,
                       const Eigen::Ref<const Eigen::VectorXd>& a, double blades_per_line,
                       Eigen::VectorXd& g) const override;

 private:
  // The non-zero entries of a block's L = c_{rm}(X) Γ (about half of the r + m odd Γ vanish),
  // c_{rm} the X-polynomial of the (row harmonic r, column harmonic m) pair.
  struct InfluenceEntry {
    Eigen::Index row = 0, col = 0;
    int pair = 0;  // index of (r, m) in the coefficient table
    double gamma = 0.0;
  };
  struct InfluenceBlock {
    bool sine = false;
    std::vector<InfluenceEntry> entries;
  };
  // cos(mψ) or sin(mψ) of every state into out (size n_states).
  void fill_trig(double psi_rad, double* out) const;
  // The same from cos psi and sin psi.
  void fill_trig(double cos_psi, double sin_psi, double* out) const;

  int max_harmonic_;
  int radial_functions_;
  std::vector<StateIndex> indices_;
  std::vector<RadialShapeFunction> shapes_;
  std::vector<InfluenceBlock> influence_;
  // The shape functions at the stations, one per (m, n): those of the cosine states, which the
  // sine states share (β_n^m and α_n^m both go with φ_n^m).
  Eigen::Index cosine_states_ = 0;  // (M + 1) × radial_functions
  Eigen::MatrixXd station_shape_;   // φ_s(r_i): n_stations × cosine_states_
  // φ_s(r_i) Δr_i × (1/2 for m = 0): cosine_states_ × n_stations, one station per column, so that
  // the projection W^T f is a column_matvec (vectorised across the shapes).
  Eigen::MatrixXd station_weights_;
  mutable Eigen::VectorXd trig_;                  // work: cos/sin(m ψ) per state
  mutable Eigen::VectorXd coefficients_;          // work: Σ state × trig per shape function
  mutable Eigen::VectorXd projection_;            // work: W^T f of one blade
  mutable std::vector<double> pair_coefficient_;  // work: c_{rm}(X), (M+1)² entries
};

}  // namespace rotorcouple::comprehensive
