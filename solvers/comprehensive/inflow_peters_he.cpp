#include "solvers/comprehensive/inflow_peters_he.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

namespace rotorcouple::comprehensive {

namespace {

// k!! with (-1)!! = 0!! = 1; long double keeps the ratios exact to double precision for the
// orders allowed here (n <= 25: 50!! ≈ 5e32).
long double double_factorial(int k) {
  long double value = 1.0L;
  for (int i = k; i > 1; i -= 2)
    value *= static_cast<long double>(i);
  return value;
}

long double h_long(int m, int n) {
  return double_factorial(n + m - 1) * double_factorial(n - m - 1) /
         (double_factorial(n + m) * double_factorial(n - m));
}

void check_state_index(int m, int n) {
  if (m < 0 || n <= m || (n + m) % 2 == 0) {
    throw InflowInputError("", "Peters-He state (m, n)",
                           "(" + std::to_string(m) + ", " + std::to_string(n) + ")",
                           "n > m >= 0 with n + m odd");
  }
}

constexpr int kMaxPolynomialOrder = 25;

// g += scale (p a) entry by entry over n entries (restrict: the loop vectorises).
void add_scaled_products(Eigen::Index n, double scale, const double* __restrict p,
                         const double* __restrict a, double* __restrict g) {
  for (Eigen::Index i = 0; i < n; ++i)
    g[i] += scale * (p[i] * a[i]);
}

}  // namespace

double peters_he_h(int m, int n) {
  check_state_index(m, n);
  return static_cast<double>(h_long(m, n));
}

double peters_he_k(int m, int n) {
  // (π/2)^{(-1)^{n+m}} H_n^m; n + m is odd for every state, so K = (2/π) H.
  return 2.0 / std::numbers::pi * peters_he_h(m, n);
}

namespace {

// Γ_{jn}^{rm} of valid states with H_n^m = h_mn and H_j^r = h_rj given (peters_he_gamma; the
// constructor takes the H of each state once instead of once per entry).
double gamma_of_states(int r, int j, int m, int n, long double h_rj, long double h_mn) {
  const long double hh = std::sqrt(h_mn * h_rj);
  const long double nn = static_cast<long double>(n);
  const long double jj = static_cast<long double>(j);
  if ((r + m) % 2 == 0) {
    // n + j is even here, so (n + j - 2r)/2 is an integer.
    const int half = (n + j - 2 * r) / 2;
    const long double sign = (std::abs(half) % 2 == 0) ? 1.0L : -1.0L;
    const long double value = sign * 2.0L * std::sqrt((2.0L * nn + 1.0L) * (2.0L * jj + 1.0L)) /
                              (hh * (nn + jj) * (nn + jj + 2.0L) * ((nn - jj) * (nn - jj) - 1.0L));
    return static_cast<double>(value);
  }
  if (std::abs(j - n) != 1) return 0.0;
  const long double sgn = r > m ? 1.0L : -1.0L;
  const long double half_pi = std::numbers::pi_v<long double> / 2.0L;
  return static_cast<double>(half_pi * sgn /
                             (hh * std::sqrt((2.0L * nn + 1.0L) * (2.0L * jj + 1.0L))));
}

}  // namespace

double peters_he_gamma(int r, int j, int m, int n) {
  check_state_index(r, j);
  check_state_index(m, n);
  return gamma_of_states(r, j, m, n, h_long(r, j), h_long(m, n));
}

// ---- RadialShapeFunction ------------------------------------------------------------------------

RadialShapeFunction::RadialShapeFunction(int m, int n) : m_(m), n_(n) {
  check_state_index(m, n);
  const long double scale = std::sqrt((2.0L * n + 1.0L) * h_long(m, n));
  for (int q = m; q <= n - 1; q += 2) {
    const long double sign = ((q - m) / 2) % 2 == 0 ? 1.0L : -1.0L;
    const long double c =
        scale * sign * double_factorial(n + q) /
        (double_factorial(q - m) * double_factorial(q + m) * double_factorial(n - q - 1));
    coefficients_.push_back(static_cast<double>(c));
  }
}

double RadialShapeFunction::operator()(double r_R) const {
  // r^m Σ_k c_k (r²)^k by Horner's rule in r².
  const double r2 = r_R * r_R;
  double sum = 0.0;
  for (auto it = coefficients_.rbegin(); it != coefficients_.rend(); ++it)
    sum = sum * r2 + *it;
  double power = 1.0;
  for (int k = 0; k < m_; ++k)
    power *= r_R;
  return power * sum;
}

double RadialShapeFunction::area_moment() const {
  // ∫_0^1 r^{m+2k} r dr = 1/(m + 2k + 2).
  double sum = 0.0;
  for (std::size_t k = 0; k < coefficients_.size(); ++k) {
    sum += coefficients_[k] / static_cast<double>(m_ + 2 * static_cast<int>(k) + 2);
  }
  return sum;
}

// ---- PetersHeInflow -----------------------------------------------------------------------------

PetersHeInflow::PetersHeInflow(const InflowOptions& options)
    : FiniteStateInflow(Dynamics::dynamic, options),
      max_harmonic_(options.max_harmonic),
      radial_functions_(options.radial_functions) {
  if (max_harmonic_ < 0 || radial_functions_ < 1 ||
      max_harmonic_ + 2 * radial_functions_ - 1 > kMaxPolynomialOrder) {
    throw InflowInputError(
        "", "peters-he max_harmonic/radial_functions",
        std::to_string(max_harmonic_) + "/" + std::to_string(radial_functions_),
        "max_harmonic >= 0, radial_functions >= 1 and max_harmonic + 2 radial_functions - 1 <= " +
            std::to_string(kMaxPolynomialOrder));
  }
  for (int sine = 0; sine <= 1; ++sine) {
    for (int m = sine; m <= max_harmonic_; ++m) {
      for (int k = 0; k < radial_functions_; ++k) {
        indices_.push_back({m, m + 1 + 2 * k, sine == 1});
        shapes_.emplace_back(m, m + 1 + 2 * k);
      }
    }
  }
  const auto n_states = static_cast<Eigen::Index>(indices_.size());
  const bool momentum = options.peters_he_mass_flow == PetersHeMassFlow::axisymmetric_momentum;
  Eigen::VectorXd mass_mean = Eigen::VectorXd::Zero(n_states);
  Eigen::VectorXd area_mean = Eigen::VectorXd::Zero(n_states);
  for (Eigen::Index s = 0; s < n_states; ++s) {
    const StateIndex& id = indices_[static_cast<std::size_t>(s)];
    if (id.m != 0) continue;
    // Disk-area mean of λ_i: (1/π) ∫∫ φ_n^0 α r dr dψ = 2 α ∫ φ r dr.
    area_mean(s) = 2.0 * shapes_[static_cast<std::size_t>(s)].area_moment();
    // Peters & He (1991) take the uniform component √3 α_1^0 as the mean.
    if (!momentum && id.n == 1) mass_mean(s) = shapes_[static_cast<std::size_t>(s)](0.0);
  }
  if (momentum) mass_mean = area_mean;
  set_means(mass_mean, area_mean);

  // Blocks: cosine (m >= 0) then sine (m >= 1); Γ and the powers of X precomputed per entry.
  std::vector<long double> h(static_cast<std::size_t>(n_states));
  for (std::size_t s = 0; s < h.size(); ++s)
    h[s] = h_long(indices_[s].m, indices_[s].n);
  Eigen::Index offset = 0;
  for (int sine = 0; sine <= 1; ++sine) {
    Eigen::Index size = 0;
    while (offset + size < n_states &&
           indices_[static_cast<std::size_t>(offset + size)].sine == (sine == 1)) {
      ++size;
    }
    if (size == 0) continue;
    InfluenceBlock block;
    block.sine = sine == 1;
    Eigen::VectorXd mass(size);
    std::vector<bool> total_flow(static_cast<std::size_t>(size));
    for (Eigen::Index row = 0; row < size; ++row) {
      const StateIndex& a = indices_[static_cast<std::size_t>(offset + row)];
      mass(row) = peters_he_k(a.m, a.n);
      total_flow[static_cast<std::size_t>(row)] = a.m == 0 && (momentum || a.n == 1);
      for (Eigen::Index col = 0; col < size; ++col) {
        const StateIndex& b = indices_[static_cast<std::size_t>(offset + col)];
        const double gamma =
            gamma_of_states(a.m, a.n, b.m, b.n, h[static_cast<std::size_t>(offset + row)],
                            h[static_cast<std::size_t>(offset + col)]);
        if (gamma == 0.0) continue;
        block.entries.push_back({row, col, a.m * (max_harmonic_ + 1) + b.m, gamma});
      }
    }
    add_block(mass, total_flow);
    influence_.push_back(std::move(block));
    offset += size;
  }
  cosine_states_ = static_cast<Eigen::Index>(max_harmonic_ + 1) * radial_functions_;
  trig_.setZero(n_states);
  coefficients_.setZero(cosine_states_);
  projection_.setZero(cosine_states_);
  pair_coefficient_.assign(static_cast<std::size_t>((max_harmonic_ + 1) * (max_harmonic_ + 1)),
                           0.0);
}

int PetersHeInflow::state_position(int m, int n, bool sine) const {
  for (std::size_t s = 0; s < indices_.size(); ++s) {
    if (indices_[s].m == m && indices_[s].n == n && indices_[s].sine == sine) {
      return static_cast<int>(s);
    }
  }
  return -1;
}

void PetersHeInflow::on_stations_changed() {
  FiniteStateInflow::on_stations_changed();
  const std::vector<double>& r = station_r_R();
  const std::vector<double>& dr = station_dr_R();
  const auto n_r = static_cast<Eigen::Index>(r.size());
  // The cosine states' shape functions: the sine state β_n^m shares α_n^m's φ_n^m.
  const Eigen::Index n_shapes = cosine_states_;
  station_shape_.resize(n_r, n_shapes);
  station_weights_.resize(n_shapes, n_r);
  for (Eigen::Index s = 0; s < n_shapes; ++s) {
    const RadialShapeFunction& phi = shapes_[static_cast<std::size_t>(s)];
    // τ_n^0 = ½ Σ f φ Δr, τ_n^{mc,ms} = Σ f φ {cos, sin} Δr (header: L̂ = π f).
    const double factor = phi.harmonic() == 0 ? 0.5 : 1.0;
    for (Eigen::Index i = 0; i < n_r; ++i) {
      station_shape_(i, s) = phi(r[static_cast<std::size_t>(i)]);
      station_weights_(s, i) = factor * station_shape_(i, s) * dr[static_cast<std::size_t>(i)];
    }
  }
}

void PetersHeInflow::fill_trig(double psi_rad, double* out) const {
  fill_trig(std::cos(psi_rad), std::sin(psi_rad), out);
}

void PetersHeInflow::fill_trig(double c1, double s1, double* out) const {
  // cos m psi and sin m psi by the angle-addition recurrence, each written to its states as it is
  // formed (state order: cosine states m = 0..M, then sine states m = 1..M, radial_functions
  // each), the recurrence in registers.
  const auto per_harmonic = static_cast<std::size_t>(radial_functions_);
  double* cos_states = out;
  double* sin_states = out + (static_cast<std::size_t>(max_harmonic_) + 1) * per_harmonic;
  std::fill_n(cos_states, per_harmonic, 1.0);
  double c = 1.0, s = 0.0;
  for (int m = 1; m <= max_harmonic_; ++m) {
    const double c_next = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = c_next;
    cos_states += per_harmonic;
    std::fill_n(cos_states, per_harmonic, c);
    std::fill_n(sin_states, per_harmonic, s);
    sin_states += per_harmonic;
  }
}

void PetersHeInflow::assemble_influence(std::size_t block, double tan_half_skew,
                                        Eigen::MatrixXd& L) const {
  const InfluenceBlock& b = influence_[block];
  // Powers X^0 .. X^{2M}, then c_{rm}(X) per harmonic pair (header: X^m for r = 0, otherwise
  // X^{|m-r|} ± (-1)^{min(r,m)} X^{m+r}, + for cosine and - for sine states).
  std::array<double, 2 * kMaxPolynomialOrder + 1> powers{};
  powers[0] = 1.0;
  for (int k = 1; k <= 2 * max_harmonic_; ++k)
    powers[k] = powers[k - 1] * tan_half_skew;
  for (int r = 0; r <= max_harmonic_; ++r) {
    for (int m = 0; m <= max_harmonic_; ++m) {
      double c = powers[static_cast<std::size_t>(r == 0 ? m : std::abs(m - r))];
      if (r != 0) {
        const double parity = (std::min(r, m) % 2 == 0) ? 1.0 : -1.0;
        c += (b.sine ? -parity : parity) * powers[static_cast<std::size_t>(m + r)];
      }
      pair_coefficient_[static_cast<std::size_t>(r * (max_harmonic_ + 1) + m)] = c;
    }
  }
  L.setZero();
  for (const InfluenceEntry& e : b.entries) {
    L(e.row, e.col) = pair_coefficient_[static_cast<std::size_t>(e.pair)] * e.gamma;
  }
}

void PetersHeInflow::compute_forces(const BladeLoads& loads, Eigen::VectorXd& g) const {
  g.setZero();
  for (std::size_t line = 0; line < loads.azimuth_rad.size(); ++line) {
    project_line(loads.thrust_per_span.subspan(line * n_stations(), n_stations()), projection_);
    fill_trig(loads.azimuth_rad[line], trig_.data());
    add_line_forces(projection_, trig_, loads.blades_per_line, g);  // g = ½ τ
  }
}

void PetersHeInflow::project_line(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p) const {
  // One value per shape function (the cosine states; the sine states share them). p is a column
  // of the caller's projection store (contiguous, not overlapping f).
  column_matvec(station_weights_.data(), station_weights_.rows(),
                static_cast<Eigen::Index>(f.size()), f.data(), p.data());
}

void PetersHeInflow::azimuth_factors(double cos_psi, double sin_psi,
                                     Eigen::Ref<Eigen::VectorXd> a) const {
  fill_trig(cos_psi, sin_psi, a.data());
}

void PetersHeInflow::add_line_forces(const Eigen::Ref<const Eigen::VectorXd>& p,
                                     const Eigen::Ref<const Eigen::VectorXd>& a,
                                     double blades_per_line, Eigen::VectorXd& g) const {
  // g = ½ τ, as in compute_forces. Cosine state s takes shape s; the sine states (from
  // cosine_states_ on, m = 1..M) take the shapes of the cosine states m = 1..M (from R on).
  const double scale = 0.5 * blades_per_line;
  const Eigen::Index n_c = cosine_states_;
  const Eigen::Index n_s = g.size() - n_c;
  const Eigen::Index r = radial_functions_;
  add_scaled_products(n_c, scale, p.data(), a.data(), g.data());
  add_scaled_products(n_s, scale, p.data() + r, a.data() + n_c, g.data() + n_c);
}

double PetersHeInflow::induced_inflow_ratio(double r_R, double psi_rad) const {
  fill_trig(psi_rad, trig_.data());
  double sum = 0.0;
  for (std::size_t s = 0; s < indices_.size(); ++s) {
    const auto k = static_cast<Eigen::Index>(s);
    sum += y_(k) * trig_(k) * shapes_[s](r_R);
  }
  return sum;
}

void PetersHeInflow::induced_inflow_on_stations(double psi_rad, std::span<double> out) const {
  if (out.size() != n_stations()) InflowModel::induced_inflow_on_stations(psi_rad, out);  // throws
  fill_trig(psi_rad, trig_.data());
  // Per shape function: α cos mψ + β sin mψ (m >= 1), α for m = 0.
  const Eigen::Index n_c = cosine_states_;
  const Eigen::Index n_s = y_.size() - n_c;
  const Eigen::Index r = radial_functions_;
  coefficients_ = y_.head(n_c).cwiseProduct(trig_.head(n_c));
  coefficients_.segment(r, n_s) += y_.tail(n_s).cwiseProduct(trig_.tail(n_s));
  column_matvec(station_shape_.data(), station_shape_.rows(), station_shape_.cols(),
                coefficients_.data(), out.data());
}

}  // namespace rotorcouple::comprehensive
