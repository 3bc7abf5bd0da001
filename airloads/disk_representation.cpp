#include "airloads/disk_representation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>

#include "airloads/disk_field.hpp"
#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

namespace {

void require_resolved_order(const DiskGrid& grid, int max_order, const char* operation) {
  if (max_order < 0 || 2 * static_cast<std::size_t>(max_order) >= grid.n_psi())
    throw AirloadsInputError("", std::string(operation) + ": max_order", std::to_string(max_order),
                             "an order M >= 0 with 2M < N_psi = " + std::to_string(grid.n_psi()));
}

void require_finite_point(double r_R, double psi_rad, const char* operation) {
  if (!std::isfinite(r_R) || !std::isfinite(psi_rad))
    throw AirloadsInputError("", std::string(operation) + ": (r_R, psi_rad)",
                             "(" + round_trip_text(r_R) + ", " + round_trip_text(psi_rad) + ")",
                             "finite coordinates");
}

// Σ_m c_m cos mψ + s_m sin mψ.
double fourier_series(const auto& cosine, const auto& sine, double psi_rad) {
  double sum = cosine(0);
  for (Eigen::Index m = 1; m < cosine.size(); ++m) {
    const double angle = static_cast<double>(m) * psi_rad;
    sum += cosine(m) * std::cos(angle) + sine(m) * std::sin(angle);
  }
  return sum;
}

void require_same_shape(const Eigen::ArrayBase<auto>& cosine, const Eigen::ArrayBase<auto>& sine,
                        const char* what) {
  if (cosine.rows() != sine.rows() || cosine.cols() != sine.cols() || cosine.size() == 0)
    throw AirloadsInputError("", what,
                             "cosine " + std::to_string(cosine.rows()) + " × " +
                                 std::to_string(cosine.cols()) + ", sine " +
                                 std::to_string(sine.rows()) + " × " + std::to_string(sine.cols()),
                             "non-empty cosine and sine coefficients of the same shape");
}
}  // namespace

double bessel_j1_zero(int i) {
  if (i < 1)
    throw AirloadsInputError("", "bessel_j1_zero: i", std::to_string(i), "an index i >= 1");
  // McMahon (A&S 9.5.12) with ν = 1, μ = 4ν² = 4: j ≈ β - (μ-1)/(8β) - 4(μ-1)(7μ-31)/(3(8β)³),
  // β = (i + 1/4)π; already within 1e-3 of the zero for i = 1, so Newton converges quadratically
  // to the intended zero (the next step after one of 1e-14 x would be far below an ulp).
  const double beta = (static_cast<double>(i) + 0.25) * std::numbers::pi;
  const double mu = 4.0;
  double x = beta - (mu - 1.0) / (8.0 * beta) -
             4.0 * (mu - 1.0) * (7.0 * mu - 31.0) / (3.0 * std::pow(8.0 * beta, 3));
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double j1 = std::cyl_bessel_j(1.0, x);
    const double derivative = std::cyl_bessel_j(0.0, x) - j1 / x;
    const double step = j1 / derivative;
    x -= step;
    if (std::abs(step) <= 1e-14 * x) break;  // quadratic convergence: the next step is ~ulp
  }
  return x;
}

// ---- Linear-harmonic loading ------------------------------------------------------------------
LinearHarmonicLoading::LinearHarmonicLoading(Eigen::ArrayXd cosine, Eigen::ArrayXd sine)
    : cosine_(std::move(cosine)), sine_(std::move(sine)) {
  require_same_shape(cosine_, sine_, "LinearHarmonicLoading");
}

LinearHarmonicLoading LinearHarmonicLoading::fit(const DiskGrid& grid,
                                                 const Eigen::ArrayXXd& values, int max_order) {
  require_shape(grid, values, "LinearHarmonicLoading::fit");
  require_finite(values, "LinearHarmonicLoading::fit");
  require_resolved_order(grid, max_order, "LinearHarmonicLoading::fit");
  // min Σ_ik w_i (f_ik - L(ψ_k))² = W Σ_k (L(ψ_k) - g_k)² + const, with g_k the area-weighted
  // radial mean at ψ_k and W = Σ_i w_i: the fit is the truncated DFT of g (discrete
  // orthogonality of the harmonics on the uniform grid, 2M < N).
  const Eigen::ArrayXd w = moment_weights(grid);
  const Eigen::ArrayXXd radial_mean =
      (w.matrix().transpose() * values.matrix()).array() / w.sum();  // 1 × N
  FourierCoefficients c = periodic_fourier(radial_mean, max_order);
  return LinearHarmonicLoading(c.cosine.row(0).transpose(), c.sine.row(0).transpose());
}

double LinearHarmonicLoading::evaluate(double r_R, double psi_rad) const {
  require_finite_point(r_R, psi_rad, "LinearHarmonicLoading::evaluate");
  return fourier_series(cosine_, sine_, psi_rad);
}

Eigen::ArrayXXd LinearHarmonicLoading::sample(const DiskGrid& grid) const {
  require_nonempty(grid, "LinearHarmonicLoading::sample");
  Eigen::ArrayXXd out(static_cast<Eigen::Index>(grid.n_r()),
                      static_cast<Eigen::Index>(grid.n_psi()));
  for (std::size_t k = 0; k < grid.n_psi(); ++k)
    out.col(static_cast<Eigen::Index>(k))
        .setConstant(fourier_series(cosine_, sine_, grid.psi_rad(k)));
  return out;
}

// ---- Linear inflow ----------------------------------------------------------------------------
LinearInflow LinearInflow::fit(const InflowMap& map) {
  map.validate();
  if (map.grid.n_psi() < 3)
    throw AirloadsInputError("", "LinearInflow::fit: n_psi", std::to_string(map.grid.n_psi()),
                             "at least 3 azimuths (to resolve r sin ψ and r cos ψ)");
  // Normal equations G x = b of the weighted least squares on the basis {1, r sin ψ, r cos ψ};
  // on a uniform ψ grid G is diagonal, but solving the 3 × 3 system keeps the fit exact without
  // relying on it.
  const Eigen::ArrayXd w = moment_weights(map.grid);
  Eigen::Matrix3d gram = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < map.grid.n_psi(); ++k) {
    const double psi = map.grid.psi_rad(k);
    for (Eigen::Index i = 0; i < map.grid.r_R().size(); ++i) {
      const double r = map.grid.r_R()(i);
      const Eigen::Vector3d phi(1.0, r * std::sin(psi), r * std::cos(psi));
      gram += w(i) * phi * phi.transpose();
      rhs += w(i) * phi * map.inflow_ratio(i, static_cast<Eigen::Index>(k));
    }
  }
  const Eigen::Vector3d x = gram.ldlt().solve(rhs);
  return LinearInflow{x(0), x(1), x(2)};
}

double LinearInflow::evaluate(double r_R, double psi_rad) const {
  require_finite_point(r_R, psi_rad, "LinearInflow::evaluate");
  return lambda0 + lambda_s * r_R * std::sin(psi_rad) + lambda_c * r_R * std::cos(psi_rad);
}

InflowMap LinearInflow::sample(const DiskGrid& grid) const {
  InflowMap map = InflowMap::zeros(grid);
  for (std::size_t k = 0; k < grid.n_psi(); ++k)
    for (Eigen::Index i = 0; i < grid.r_R().size(); ++i)
      map.inflow_ratio(i, static_cast<Eigen::Index>(k)) = evaluate(grid.r_R()(i), grid.psi_rad(k));
  return map;
}

// ---- Bessel–Fourier loading -------------------------------------------------------------------
namespace {
Eigen::ArrayXd j1_zeros(Eigen::Index count) {
  Eigen::ArrayXd zeros(count);
  for (Eigen::Index i = 0; i < count; ++i)
    zeros(i) = bessel_j1_zero(static_cast<int>(i) + 1);
  return zeros;
}
}  // namespace

BesselFourierLoading::BesselFourierLoading(Eigen::ArrayXXd cosine, Eigen::ArrayXXd sine)
    : cosine_(std::move(cosine)), sine_(std::move(sine)) {
  require_same_shape(cosine_, sine_, "BesselFourierLoading");
  zeros_ = j1_zeros(cosine_.rows());
}

double BesselFourierLoading::radial_function(int i, double r_R) {
  return std::cyl_bessel_j(1.0, bessel_j1_zero(i) * r_R);
}

BesselFourierLoading BesselFourierLoading::fit(const DiskGrid& grid, const Eigen::ArrayXXd& values,
                                               int radial_terms, int max_order) {
  require_shape(grid, values, "BesselFourierLoading::fit");
  require_finite(values, "BesselFourierLoading::fit");
  require_resolved_order(grid, max_order, "BesselFourierLoading::fit");
  const auto n_r = static_cast<Eigen::Index>(grid.n_r());
  if (radial_terms < 1 || radial_terms > n_r)
    throw AirloadsInputError("", "BesselFourierLoading::fit: radial_terms",
                             std::to_string(radial_terms),
                             "between 1 and the number of stations (" + std::to_string(n_r) + ")");
  // The weighted objective separates by harmonic (discrete orthogonality in ψ, 2M < N):
  //   Σ_ik w_i (f_ik - g_ik)² = N Σ_i w_i [(c0_i - A0_i)² + ½ Σ_m (cm_i - Am_i)² + (sm_i - Bm_i)²]
  //                             + (the part of f above order M, untouched by the fit),
  // with cm_i, sm_i the DFT coefficients of f at station i and Am_i = Σ_n a_nm J_1(j_n r_i). So
  // each harmonic's radial profile is fitted by weighted least squares on the J_1 functions: one
  // QR factorisation of the weighted radial basis, solved for all harmonics at once.
  const Eigen::ArrayXd zeros = j1_zeros(radial_terms);
  const Eigen::ArrayXd sqrt_w = moment_weights(grid).sqrt();
  Eigen::MatrixXd basis(n_r, radial_terms);
  for (Eigen::Index i = 0; i < n_r; ++i)
    for (Eigen::Index n = 0; n < radial_terms; ++n)
      basis(i, n) = sqrt_w(i) * std::cyl_bessel_j(1.0, zeros(n) * grid.r_R()(i));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  if (qr.rank() < radial_terms)
    throw AirloadsInputError(
        "", "BesselFourierLoading::fit: radial_terms", std::to_string(radial_terms),
        "at most " + std::to_string(qr.rank()) + " radial functions, the rank the stations of " +
            grid.describe() + " resolve");
  const FourierCoefficients c = periodic_fourier(values, max_order);
  const Eigen::MatrixXd weighted_cos = (c.cosine.colwise() * sqrt_w).matrix();
  const Eigen::MatrixXd weighted_sin = (c.sine.colwise() * sqrt_w).matrix();
  Eigen::ArrayXXd a = qr.solve(weighted_cos).array();
  Eigen::ArrayXXd b = qr.solve(weighted_sin).array();
  b.col(0).setZero();
  return BesselFourierLoading(std::move(a), std::move(b));
}

double BesselFourierLoading::evaluate(double r_R, double psi_rad) const {
  require_finite_point(r_R, psi_rad, "BesselFourierLoading::evaluate");
  if (r_R < 0.0)
    throw AirloadsInputError("", "BesselFourierLoading::evaluate: r_R", round_trip_text(r_R),
                             "a radius r/R >= 0");
  if (r_R > 1.0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index n = 0; n < cosine_.rows(); ++n)
    sum += std::cyl_bessel_j(1.0, zeros_(n) * r_R) *
           fourier_series(cosine_.row(n), sine_.row(n), psi_rad);
  return sum;
}

Eigen::ArrayXXd BesselFourierLoading::sample(const DiskGrid& grid) const {
  require_nonempty(grid, "BesselFourierLoading::sample");
  const auto n_r = static_cast<Eigen::Index>(grid.n_r());
  const auto n_psi = static_cast<Eigen::Index>(grid.n_psi());
  // Radial functions once per station, harmonics once per azimuth: (n_r × I)(I × N).
  Eigen::MatrixXd radial(n_r, cosine_.rows());
  for (Eigen::Index i = 0; i < n_r; ++i)
    for (Eigen::Index n = 0; n < cosine_.rows(); ++n)
      radial(i, n) = std::cyl_bessel_j(1.0, zeros_(n) * grid.r_R()(i));
  Eigen::MatrixXd angular(cosine_.rows(), n_psi);
  for (Eigen::Index k = 0; k < n_psi; ++k)
    for (Eigen::Index n = 0; n < cosine_.rows(); ++n)
      angular(n, k) =
          fourier_series(cosine_.row(n), sine_.row(n), grid.psi_rad(static_cast<std::size_t>(k)));
  return (radial * angular).array();
}

}  // namespace rotorcouple::airloads
