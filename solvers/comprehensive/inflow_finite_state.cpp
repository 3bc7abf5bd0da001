#include "solvers/comprehensive/inflow_finite_state.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "solvers/comprehensive/inflow_momentum.hpp"

namespace rotorcouple::comprehensive {

namespace {
// Alexander's L-stable two-stage SDIRK: γ = 1 - 1/√2 (Hairer & Wanner II, Table IV.6.?; the
// root of γ² - 2γ + 1/2 = 0 in (0, 1)).
constexpr double kGamma = 0.29289321881345247560;

// y -= a x over n entries; restrict parameters (GCC, Clang) let the loop vectorise without a
// run-time overlap check.
inline void subtract_scaled(double* __restrict y, const double* __restrict x, double a,
                            Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i)
    y[i] -= x[i] * a;
}

// A key of a line of loads for project_cached: the bits of its first, middle and last entries,
// mixed so that lines that share one of them still differ (equal lines have equal keys; unequal
// lines are told apart by the full comparison).
std::uint64_t line_key(std::span<const double> f) {
  if (f.empty()) return 0;
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  return bits(f.front()) ^ std::rotl(bits(f[f.size() / 2]), 21) ^ std::rotl(bits(f.back()), 42);
}

// An SDIRK stage's right-hand side rhs = y0 + ratio (stage - y0) + hγ g / K over n states (no
// stage term when stage is null), restrict-qualified so that it vectorises.
void stage_right_side(Eigen::Index n, const double* __restrict y0, const double* __restrict stage,
                      double ratio, const double* __restrict g, const double* __restrict mass,
                      double hg, double* __restrict rhs) {
  if (stage == nullptr) {
    for (Eigen::Index k = 0; k < n; ++k)
      rhs[k] = y0[k] + hg * g[k] / mass[k];
    return;
  }
  for (Eigen::Index k = 0; k < n; ++k)
    rhs[k] = y0[k] + ratio * (stage[k] - y0[k]) + hg * g[k] / mass[k];
}

// Partial pivoting: the row at or below k with the largest |entry| of column k (the first one of
// equal magnitude).
inline Eigen::Index pivot_row(const double* column_k, Eigen::Index k, Eigen::Index n) {
  Eigen::Index p = k;
  double largest = std::fabs(column_k[k]);
  for (Eigen::Index i = k + 1; i < n; ++i) {
    const double v = std::fabs(column_k[i]);
    if (v > largest) {
      largest = v;
      p = i;
    }
  }
  return p;
}

// In-place LU with partial pivoting of a small dense matrix (column-major: the pivot search, the
// column scaling and the rank-1 update all run down contiguous columns). For the block sizes here
// (3 to ~60) this unblocked form is faster than a blocked library factorisation. The multipliers
// of step k are copied to `work` (size >= n), which the columns of the rank-1 update cannot
// overlap (subtract_scaled).
void lu_factor(Eigen::MatrixXd& a, std::vector<Eigen::Index>& pivots, Eigen::VectorXd& work) {
  const Eigen::Index n = a.rows();
  double* const m = a.data();
  double* const l = work.data();
  for (Eigen::Index k = 0; k < n; ++k) {
    double* const column_k = m + k * n;
    const Eigen::Index p = pivot_row(column_k, k, n);
    pivots[static_cast<std::size_t>(k)] = p;
    if (column_k[p] == 0.0) {
      throw ComprehensiveSolveError("finite-state inflow: singular step matrix (L + h K^-1 V)");
    }
    if (p != k) {
      for (Eigen::Index j = 0; j < n; ++j)
        std::swap(m[k + j * n], m[p + j * n]);
    }
    const double inv = 1.0 / column_k[k];
    const Eigen::Index below = n - k - 1;
    for (Eigen::Index i = 0; i < below; ++i) {
      column_k[k + 1 + i] *= inv;
      l[i] = column_k[k + 1 + i];
    }
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const double akj = m[k + j * n];
      if (akj != 0.0) subtract_scaled(m + j * n + k + 1, l, akj, below);
    }
  }
}

// Solves with the factors of lu_factor; b is overwritten by the solution.
void lu_solve(const Eigen::MatrixXd& lu, const std::vector<Eigen::Index>& pivots,
              Eigen::VectorXd& b) {
  const Eigen::Index n = lu.rows();
  const double* const m = lu.data();
  double* const x = b.data();
  for (Eigen::Index k = 0; k < n; ++k)
    std::swap(x[k], x[pivots[static_cast<std::size_t>(k)]]);
  for (Eigen::Index j = 0; j < n; ++j)  // L y = P b, unit diagonal, column-oriented
    subtract_scaled(x + j + 1, m + j * n + j + 1, x[j], n - j - 1);
  for (Eigen::Index j = n - 1; j >= 0; --j) {  // U x = y
    x[j] /= m[j * n + j];
    subtract_scaled(x, m + j * n, x[j], j);
  }
}

// The inverse of a small dense matrix by Gauss–Jordan elimination with partial pivoting (Higham,
// Accuracy and Stability of Numerical Algorithms, 2nd ed. 2002, §14.4). Each elimination step is
// a rank-1 update of whole columns of [A | X], independent across the columns, so the loops
// vectorise; the substitutions with LU factors (lu_solve) wait on one another. `a` is
// overwritten; `work` (size >= n) holds the column of multipliers, which the updated columns
// cannot overlap (subtract_scaled).
void gauss_jordan_inverse(Eigen::MatrixXd& a, Eigen::MatrixXd& inverse, Eigen::VectorXd& work) {
  const Eigen::Index n = a.rows();
  inverse.setIdentity(n, n);
  double* const m = a.data();
  double* const x = inverse.data();
  double* const l = work.data();
  for (Eigen::Index k = 0; k < n; ++k) {
    double* const column_k = m + k * n;
    const Eigen::Index p = pivot_row(column_k, k, n);
    if (column_k[p] == 0.0) {
      throw ComprehensiveSolveError("finite-state inflow: singular step matrix (L + h K^-1 V)");
    }
    if (p != k) {
      for (Eigen::Index j = k; j < n; ++j)
        std::swap(m[k + j * n], m[p + j * n]);
      for (Eigen::Index j = 0; j < n; ++j)
        std::swap(x[k + j * n], x[p + j * n]);
    }
    // Row k divided by the pivot, then row i -= a_ik row k for every i != k (l_k = 0 leaves row
    // k, whose new entry is stored after the column's vector update: storing it first would make
    // the update's vector load wait on a scalar store it cannot forward from).
    const double inv = 1.0 / column_k[k];
    for (Eigen::Index i = 0; i < n; ++i)
      l[i] = column_k[i];
    l[k] = 0.0;
    for (Eigen::Index j = k + 1; j < n; ++j) {
      const double akj = m[k + j * n] * inv;
      subtract_scaled(m + j * n, l, akj, n);
      m[k + j * n] = akj;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double xkj = x[k + j * n] * inv;
      if (xkj == 0.0) continue;
      subtract_scaled(x + j * n, l, xkj, n);
      x[k + j * n] = xkj;
    }
  }
}
}  // namespace

FiniteStateInflow::FiniteStateInflow(Dynamics dynamics, const InflowOptions& options)
    : dynamics_(dynamics),
      relaxation_(options.relaxation),
      max_substep_rad_(options.max_substep_rad) {
  if (!std::isfinite(relaxation_) || relaxation_ <= 0.0 || relaxation_ > 1.0) {
    throw InflowInputError("", "relaxation", std::to_string(relaxation_), "a number in (0, 1]");
  }
  if (!std::isfinite(max_substep_rad_) || max_substep_rad_ <= 0.0) {
    throw InflowInputError("", "max_substep_rad", std::to_string(max_substep_rad_),
                           "an azimuth step > 0 (rad)");
  }
}

void FiniteStateInflow::add_block(const Eigen::VectorXd& apparent_mass,
                                  const std::vector<bool>& total_flow) {
  Block block;
  block.offset = y_.size();
  block.size = apparent_mass.size();
  block.total_flow.resize(block.size);
  for (Eigen::Index k = 0; k < block.size; ++k) {
    block.total_flow(k) = total_flow[static_cast<std::size_t>(k)] ? 1.0 : 0.0;
  }
  block.L.setZero(block.size, block.size);
  block.system.setZero(block.size, block.size);
  block.pivots.assign(static_cast<std::size_t>(block.size), 0);
  block.z.setZero(block.size);
  block.rhs.setZero(block.size);
  block.y0.setZero(block.size);
  block.stage.setZero(block.size);
  block.shift.setZero(block.size);
  block.multipliers.setZero(block.size);
  block.inverse.setZero(block.size, block.size);
  blocks_.push_back(std::move(block));

  const Eigen::Index n = y_.size() + apparent_mass.size();
  Eigen::VectorXd mass(n);
  mass << mass_, apparent_mass;
  mass_ = mass;
  y_.setZero(n);
  forces_.setZero(n);
  target_.setZero(n);
  half_.setZero(n);
  forces_half_.setZero(n);
  forces_gamma_.setZero(n);
  forces_end_.setZero(n);
}

void FiniteStateInflow::set_means(const Eigen::VectorXd& mass_mean,
                                  const Eigen::VectorXd& area_mean) {
  mass_mean_ = mass_mean;
  area_mean_ = area_mean;
}

MassFlow FiniteStateInflow::current_mass_flow() const {
  return mass_flow(operating_condition(), mass_flow_mean(y_));
}

void FiniteStateInflow::get_state(std::span<double> out) const {
  check_state_size(out.size());
  Eigen::Map<Eigen::VectorXd>(out.data(), y_.size()) = y_;
}

void FiniteStateInflow::set_state(std::span<const double> state) {
  check_state_size(state.size());
  y_ = Eigen::Map<const Eigen::VectorXd>(state.data(), y_.size());
}

Eigen::VectorXd FiniteStateInflow::generalized_forces(const BladeLoads& loads) const {
  check_loads(loads);
  Eigen::VectorXd g(y_.size());
  compute_forces(loads, g);
  return g;
}

Eigen::MatrixXd FiniteStateInflow::influence_matrix(std::size_t block, double tan_half_skew) const {
  const Eigen::Index n = blocks_.at(block).size;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  assemble_influence(block, tan_half_skew, L);
  return L;
}

void FiniteStateInflow::steady_at(double nu, const Eigen::VectorXd& g, Eigen::VectorXd& y) const {
  const MassFlow flow = mass_flow(operating_condition(), nu);
  for (Block& b : blocks_) {
    assemble_influence(static_cast<std::size_t>(&b - blocks_.data()), flow.tan_half_skew, b.L);
    // V^{-1} g per state: V_T where total_flow = 1, V elsewhere.
    for (Eigen::Index k = 0; k < b.size; ++k) {
      const double v = b.total_flow(k) > 0.5 ? flow.total : flow.perturbation;
      b.rhs(k) = g(b.offset + k) / v;
    }
    y.segment(b.offset, b.size).noalias() = b.L * b.rhs;
  }
}

Eigen::VectorXd FiniteStateInflow::steady_states(const Eigen::VectorXd& forces) const {
  if (forces.size() != y_.size()) {
    throw InflowInputError("", "generalised forces", std::to_string(forces.size()) + " values",
                           std::to_string(y_.size()) + " values");
  }
  Eigen::VectorXd y(y_.size());
  steady_into(forces, y);
  return y;
}

void FiniteStateInflow::steady_into(const Eigen::VectorXd& forces, Eigen::VectorXd& y) const {
  if (forces.isZero(0.0)) {
    y.setZero();
    return;
  }
  const OperatingCondition& c = operating_condition();
  // Initial mean from Glauert with the "hover-equivalent thrust" 2 c_m·L(0) g, which is the rotor
  // C_T for Pitt–Peters (so that thrust-only forcing starts at the answer).
  double q = 0.0;
  for (Block& b : blocks_) {
    assemble_influence(static_cast<std::size_t>(&b - blocks_.data()), 0.0, b.L);
    b.rhs = forces.segment(b.offset, b.size);
    b.z.noalias() = b.L * b.rhs;
    q += mass_mean_.segment(b.offset, b.size).dot(b.z);
  }
  double nu = 0.0;
  try {
    nu = glauert_inflow_ratio(2.0 * q, c.advance_ratio, c.freestream_inflow_ratio) -
         c.freestream_inflow_ratio;
  } catch (const ComprehensiveSolveError&) {
    nu = std::sqrt(std::fabs(q));
  }
  // Newton on F(ν) = ν - c_m·y(ν) with a central-difference slope; F is smooth where the mass
  // flow is positive, and the Glauert start is within a few per cent of the root.
  auto residual = [&](double trial) {
    steady_at(trial, forces, y);
    return trial - mass_flow_mean(y);
  };
  double f = residual(nu);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double delta = 1e-7 * std::max(std::fabs(nu), 1e-4);
    const double slope = (residual(nu + delta) - residual(nu - delta)) / (2.0 * delta);
    double step = f / slope;
    double trial = nu - step;
    double f_trial = residual(trial);
    for (int halving = 0; halving < 30 && !(std::fabs(f_trial) < std::fabs(f)); ++halving) {
      step *= 0.5;
      trial = nu - step;
      f_trial = residual(trial);
    }
    nu = trial;
    f = f_trial;
    if (std::fabs(step) <= 1e-15 + 1e-13 * std::fabs(nu) || f == 0.0) {
      steady_at(nu, forces, y);
      return;
    }
  }
  throw ComprehensiveSolveError(std::string(name()) +
                                ": steady inflow iteration did not converge (mean inflow " +
                                std::to_string(nu) +
                                "; momentum theory fails in descent through the "
                                "vortex-ring state)");
}

void FiniteStateInflow::solve_steady(const BladeLoads& loads) {
  check_loads(loads);
  compute_forces(loads, forces_);
  steady_into(forces_, y_);
}

void FiniteStateInflow::advance(double dpsi_rad, const BladeLoads& loads) {
  if (!std::isfinite(dpsi_rad) || dpsi_rad < 0.0) {
    throw InflowInputError("", "advance dpsi_rad", std::to_string(dpsi_rad),
                           "an azimuth step >= 0 (rad)");
  }
  check_loads(loads);
  last_step_.valid = false;
  const bool rotating = loads.rotating && dynamics_ == Dynamics::dynamic;
  if (!rotating) compute_forces(loads, forces_);
  if (dynamics_ == Dynamics::quasi_steady) {
    steady_into(forces_, target_);
    y_ += relaxation_ * (target_ - y_);
    return;
  }
  if (dpsi_rad == 0.0) return;
  const int substeps =
      std::max(static_cast<int>(std::ceil(dpsi_rad / max_substep_rad_ - 1e-12)), 1);
  const double h = dpsi_rad / substeps;
  // A single step leaves its influence matrices and factors in the blocks: advance_corrector()
  // can repeat it from the same start with other loads.
  last_step_.start = y_;
  last_step_.dpsi_rad = dpsi_rad;
  last_step_.condition = operating_condition();
  last_step_.valid = substeps == 1;
  last_step_.factors = false;
  if (!rotating) {
    for (int s = 0; s < substeps; ++s)
      step(h, forces_, forces_, forces_);
    return;
  }
  // Rotating loads: project each line once, then form the forces at the stage times with the
  // lines at their azimuths of that time (and the loads interpolated in time).
  // A single step keeps the lines' azimuth factors at its stage times for its corrector, and a
  // step under a held mass flow needs no forces at its midpoint.
  prepare_rotating(loads);
  const Eigen::Index keep = substeps == 1 ? 0 : -1;
  for (int s = 0; s < substeps; ++s) {
    const double t = h * s;
    if (!held_mass_flow_applies()) rotating_forces(loads, t + 0.5 * h, dpsi_rad, forces_half_);
    rotating_forces(loads, t + kGamma * h, dpsi_rad, forces_gamma_, keep);
    rotating_forces(loads, t + h, dpsi_rad, forces_end_, keep < 0 ? keep : 1);
    step(h, forces_half_, forces_gamma_, forces_end_);
  }
  if (keep == 0) {
    last_step_.factors = true;
    last_step_.azimuths.assign(loads.azimuth_rad.begin(), loads.azimuth_rad.end());
  }
}

void FiniteStateInflow::prepare_rotating(const BladeLoads& loads) {
  const Eigen::Index n_p = line_projection_size();
  const auto lines = static_cast<Eigen::Index>(loads.azimuth_rad.size());
  if (start_projection_.rows() != n_p || start_projection_.cols() != lines ||
      cached_loads_.rows() != static_cast<Eigen::Index>(n_stations())) {
    start_projection_.resize(n_p, lines);
    end_projection_.resize(n_p, lines);
    line_projection_.resize(n_p);
    line_factors_.resize(azimuth_factor_size());
    step_factors_.resize(azimuth_factor_size(), 2 * lines);
    last_step_.factors = false;
    cached_loads_.resize(static_cast<Eigen::Index>(n_stations()), 3 * lines);
    cached_projections_.resize(n_p, 3 * lines);
    cached_keys_.assign(static_cast<std::size_t>(3 * lines), 0);
    cached_count_ = 0;
    cached_next_ = 0;
  }
  const std::size_t n_r = n_stations();
  const bool has_end = !loads.thrust_per_span_end.empty();
  for (Eigen::Index b = 0; b < lines; ++b) {
    const std::size_t at = static_cast<std::size_t>(b) * n_r;
    project_cached(loads.thrust_per_span.subspan(at, n_r), start_projection_.col(b));
    if (has_end) project_cached(loads.thrust_per_span_end.subspan(at, n_r), end_projection_.col(b));
  }
  if (!std::equal(loads.azimuth_rad.begin(), loads.azimuth_rad.end(), line_azimuths_.begin(),
                  line_azimuths_.end())) {
    line_azimuths_.assign(loads.azimuth_rad.begin(), loads.azimuth_rad.end());
    line_cos_.resize(line_azimuths_.size());
    line_sin_.resize(line_azimuths_.size());
    for (std::size_t b = 0; b < line_azimuths_.size(); ++b) {
      const double psi = line_azimuths_[b];
      const double c = std::cos(psi);
      const double s = std::sin(psi);
      line_cos_[b] = c;
      line_sin_[b] = s;
    }
  }
}

std::pair<double, double> FiniteStateInflow::time_rotation(double t) {
  for (const TimeRotation& r : time_rotations_) {
    if (r.t == t) return {r.cos_t, r.sin_t};
  }
  TimeRotation& r = time_rotations_[time_rotation_next_];
  time_rotation_next_ = (time_rotation_next_ + 1) % time_rotations_.size();
  r = {t, std::cos(t), std::sin(t)};
  return {r.cos_t, r.sin_t};
}

void FiniteStateInflow::project_cached(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p) {
  const std::uint64_t key = line_key(f);
  const std::size_t bytes = f.size() * sizeof(double);
  for (Eigen::Index j = 0; j < cached_count_; ++j) {
    if (cached_keys_[static_cast<std::size_t>(j)] == key &&
        std::memcmp(f.data(), cached_loads_.col(j).data(), bytes) == 0) {
      p = cached_projections_.col(j);
      return;
    }
  }
  project_line(f, p);
  const Eigen::Index j = cached_next_;
  cached_loads_.col(j) =
      Eigen::Map<const Eigen::VectorXd>(f.data(), static_cast<Eigen::Index>(f.size()));
  cached_projections_.col(j) = p;
  cached_keys_[static_cast<std::size_t>(j)] = key;
  cached_next_ = (j + 1) % cached_loads_.cols();
  cached_count_ = std::min(cached_count_ + 1, cached_loads_.cols());
}

void FiniteStateInflow::rotating_forces(const BladeLoads& loads, double t, double dpsi,
                                        Eigen::VectorXd& g, Eigen::Index slot, bool reuse) {
  g.setZero();
  const bool has_end = !loads.thrust_per_span_end.empty();
  const double w = has_end ? t / dpsi : 0.0;
  const Eigen::Index lines = start_projection_.cols();
  // Line b at ψ_b + t: cos and sin by angle addition from those of ψ_b and t.
  const auto [cos_t, sin_t] = time_rotation(t);
  for (Eigen::Index b = 0; b < lines; ++b) {
    const auto line = static_cast<std::size_t>(b);
    const double cos_psi = line_cos_[line] * cos_t - line_sin_[line] * sin_t;
    const double sin_psi = line_sin_[line] * cos_t + line_cos_[line] * sin_t;
    if (has_end) {
      line_projection_ = (1.0 - w) * start_projection_.col(b) + w * end_projection_.col(b);
    }
    // Held loads: the start projection itself (a contiguous column, no copy).
    const Eigen::Ref<const Eigen::VectorXd> projection =
        has_end ? Eigen::Ref<const Eigen::VectorXd>(line_projection_)
                : Eigen::Ref<const Eigen::VectorXd>(start_projection_.col(b));
    if (slot < 0) {
      azimuth_factors(cos_psi, sin_psi, line_factors_);
      add_line_forces(projection, line_factors_, loads.blades_per_line, g);
      continue;
    }
    auto column = step_factors_.col(slot * lines + b);
    if (!reuse) azimuth_factors(cos_psi, sin_psi, column);
    add_line_forces(projection, column, loads.blades_per_line, g);
  }
}

bool FiniteStateInflow::held_mass_flow_applies() const {
  const OperatingCondition& c = operating_condition();
  return held_.valid && c.advance_ratio == held_.condition.advance_ratio &&
         c.freestream_inflow_ratio == held_.condition.freestream_inflow_ratio;
}

double FiniteStateInflow::predict_midpoint(double span, const Eigen::VectorXd& g) {
  // Implicit Euler over span/2 with V, X at the start: accurate to O(span²), enough to freeze V
  // and X at the midpoint without losing second order. Blocks without weight in the mass-flow
  // mean are skipped (their half_ entries are not read).
  held_.factored_h = 0.0;  // the blocks' factors are overwritten
  const MassFlow flow = mass_flow(operating_condition(), mass_flow_mean(y_));
  for (Block& b : blocks_) {
    if (mass_mean_.segment(b.offset, b.size).isZero(0.0)) continue;
    assemble_influence(static_cast<std::size_t>(&b - blocks_.data()), flow.tan_half_skew, b.L);
    b.system = b.L;
    for (Eigen::Index k = 0; k < b.size; ++k) {
      const double v = b.total_flow(k) > 0.5 ? flow.total : flow.perturbation;
      const double inv_mass = 1.0 / mass_(b.offset + k);
      b.shift(k) = 0.5 * span * v * inv_mass;
      b.system(k, k) += b.shift(k);
      b.rhs(k) = y_(b.offset + k) + 0.5 * span * g(b.offset + k) * inv_mass;
    }
    lu_factor(b.system, b.pivots, b.multipliers);
    b.z = b.rhs;
    lu_solve(b.system, b.pivots, b.z);
    // L z = (L + D) z - D z = rhs - D z: no product with L.
    half_.segment(b.offset, b.size) = b.rhs - b.shift.cwiseProduct(b.z);
  }
  return mass_flow_mean(half_);
}

void FiniteStateInflow::factor_stages(double h, const MassFlow& flow, bool invert) {
  // SDIRK2 on K ẏ + V L^{-1} y = g with V, X frozen. With y = L z each stage is
  // (L + hγ K^{-1}V) z = rhs; one factorisation per block serves both stages.
  const double hg = h * kGamma;
  for (Block& b : blocks_) {
    assemble_influence(static_cast<std::size_t>(&b - blocks_.data()), flow.tan_half_skew, b.L);
    b.system = b.L;
    for (Eigen::Index k = 0; k < b.size; ++k) {
      const double v = b.total_flow(k) > 0.5 ? flow.total : flow.perturbation;
      b.shift(k) = hg * v / mass_(b.offset + k);
      b.system(k, k) += b.shift(k);
    }
    if (invert) {
      gauss_jordan_inverse(b.system, b.inverse, b.multipliers);
    } else {
      lu_factor(b.system, b.pivots, b.multipliers);
    }
  }
}

void FiniteStateInflow::step(double h, const Eigen::VectorXd& g_half,
                             const Eigen::VectorXd& g_gamma, const Eigen::VectorXd& g_end) {
  const OperatingCondition& c = operating_condition();
  if (held_mass_flow_applies()) {
    // Held mass flow: the window's factors and inverses serve every step of length h.
    if (held_.factored_h != h) {
      factor_stages(h, held_.flow, true);
      held_.factored_h = h;
    }
    stages(h, g_gamma, g_end);
    return;
  }
  // V, X at the step's midpoint, predicted from the start with the forces at the midpoint.
  const MassFlow flow = mass_flow(c, predict_midpoint(h, g_half));
  factor_stages(h, flow, false);
  stages(h, g_gamma, g_end);
}

void FiniteStateInflow::hold_mass_flow(double window_rad, const BladeLoads& loads) {
  if (!std::isfinite(window_rad) || window_rad <= 0.0) {
    throw InflowInputError("", "hold_mass_flow window_rad", std::to_string(window_rad),
                           "an azimuth window > 0 (rad)");
  }
  check_loads(loads);
  if (dynamics_ != Dynamics::dynamic) return;
  // The forces of the window's start loads at its midpoint time (the blades turned through
  // half the window if the loads rotate), as a step's predictor takes them.
  if (loads.rotating) {
    prepare_rotating(loads);
    rotating_forces(loads, 0.5 * window_rad, window_rad, forces_half_);
  } else {
    compute_forces(loads, forces_half_);
  }
  const double nu = predict_midpoint(window_rad, forces_half_);
  held_.valid = true;
  held_.condition = operating_condition();
  held_.flow = mass_flow(held_.condition, nu);
  held_.factored_h = 0.0;
}

void FiniteStateInflow::stages(double h, const Eigen::VectorXd& g_gamma,
                               const Eigen::VectorXd& g_end) {
  // Stage 1 rhs = y0 + hγ K^{-1}g(t + γh), stage 2 rhs = y0 + ((1-γ)/γ)(Y1 - y0) + hγ
  // K^{-1}g(t + h) (k1 = (Y1 - y0)/(hγ)); the result is the last stage.
  const double hg = h * kGamma;
  const double ratio = (1.0 - kGamma) / kGamma;
  // z = (L + D)^{-1} rhs: by the held mass flow's explicit inverse, else by the LU factors.
  const bool by_inverse = held_.valid && held_.factored_h == h;
  const auto solve_stage = [by_inverse](Block& b) {
    if (by_inverse) {
      column_matvec(b.inverse.data(), b.size, b.size, b.rhs.data(), b.z.data());
    } else {
      b.z = b.rhs;
      lu_solve(b.system, b.pivots, b.z);
    }
  };
  for (Block& b : blocks_) {
    b.y0 = y_.segment(b.offset, b.size);
    const double* const mass = mass_.data() + b.offset;
    stage_right_side(b.size, b.y0.data(), nullptr, 0.0, g_gamma.data() + b.offset, mass, hg,
                     b.rhs.data());
    solve_stage(b);
    // Y = L z = (L + D) z - D z = rhs - D z (D = hγ K^{-1}V, the system's diagonal shift): the
    // same stage value without the product with L.
    b.stage = b.rhs - b.shift.cwiseProduct(b.z);  // Y1
    stage_right_side(b.size, b.y0.data(), b.stage.data(), ratio, g_end.data() + b.offset, mass, hg,
                     b.rhs.data());
    solve_stage(b);
    y_.segment(b.offset, b.size) = b.rhs - b.shift.cwiseProduct(b.z);
  }
}

void FiniteStateInflow::advance_corrector(double dpsi_rad, const BladeLoads& loads) {
  // Reusable: a single-step dynamic advance over the same dpsi from the same state and operating
  // condition (the blocks still hold its influence matrices and factors).
  const OperatingCondition& c = operating_condition();
  const bool reusable = dynamics_ == Dynamics::dynamic && last_step_.valid &&
                        dpsi_rad == last_step_.dpsi_rad && y_ == last_step_.start &&
                        c.advance_ratio == last_step_.condition.advance_ratio &&
                        c.freestream_inflow_ratio == last_step_.condition.freestream_inflow_ratio;
  if (!reusable) {
    advance(dpsi_rad, loads);
    return;
  }
  check_loads(loads);
  if (loads.rotating) {
    prepare_rotating(loads);
    // The predictor's azimuth factors serve when its lines started at the same azimuths (its
    // stage times t + γh and t + h are the corrector's: one step, h = dpsi).
    const bool same_lines =
        last_step_.factors && std::equal(loads.azimuth_rad.begin(), loads.azimuth_rad.end(),
                                         last_step_.azimuths.begin(), last_step_.azimuths.end());
    rotating_forces(loads, kGamma * dpsi_rad, dpsi_rad, forces_gamma_, same_lines ? 0 : -1,
                    same_lines);
    rotating_forces(loads, dpsi_rad, dpsi_rad, forces_end_, same_lines ? 1 : -1, same_lines);
    stages(dpsi_rad, forces_gamma_, forces_end_);
  } else {
    compute_forces(loads, forces_);
    stages(dpsi_rad, forces_, forces_);
  }
}

}  // namespace rotorcouple::comprehensive
