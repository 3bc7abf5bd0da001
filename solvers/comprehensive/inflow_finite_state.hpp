#pragma once
// Finite-state (dynamic) inflow: the common machinery of the Pitt–Peters and Peters–He models.
//
// States y are grouped in independent blocks (Peters–He: cosine and sine states; Pitt–Peters: one
// block). Each block obeys
//     K ẏ + diag(V_k) L(X)^{-1} y = g,      (˙) = d/dτ, τ = Ωt,
// K the diagonal apparent mass, L(X) the influence matrix of the wake skew X = tan(χ/2), g the
// generalised forces of the loads, V_k = V_T or V (inflow_model.hpp MassFlow) per state, taken at
// the model's mass-flow mean inflow ν = c_m·y. The equations are used in the form
// L V^{-1} K ẏ + y = L V^{-1} g, so L is never inverted (the Pitt–Peters L is singular at χ = 90°):
//   steady:  y = L V^{-1} g, with ν = c_m·y solved by a scalar Newton iteration;
//   dynamic: SDIRK2 (Alexander's two-stage, L-stable, second order; Hairer & Wanner, Solving
//            ODEs II, §IV.6, γ = 1 - 1/√2) on the linear ODE with V and X frozen at the step's
//            predicted midpoint (implicit-Euler half step), which keeps second order. Each stage
//            solves (L + hγ K^{-1}V) z = rhs and sets y = L z, formed as rhs - hγ K^{-1}V z.
//            Rotating loads (BladeLoads::rotating) enter with the forcing at each stage's own time:
//            the lines at their azimuths of that time, the loads interpolated linearly between the
//            start and end of the step. Harmonic m of held loads would lag the blades by m dpsi/2,
//            which for the blade-passage harmonics of a two-bladed rotor (m = 8 at 72 steps:
//            40 deg) distorts the inflow at the blades. With a held mass flow (hold_mass_flow)
//            V and X are frozen at the predicted midpoint of a window of several steps instead
//            (second order in the window length: the exponential midpoint rule's argument).

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "solvers/comprehensive/inflow_model.hpp"

namespace rotorcouple::comprehensive {

namespace finite_state_kernels {

// Rows [0, W) of y = A x for column-major A (leading dimension lda, cols columns). Each y_i is
// the sum of four partial sums s_q over the columns j = lead + q mod 4 (lead = cols mod 4; the
// first lead columns go to s_0), each accumulated in column order, added as (s_0 + s_1) +
// (s_2 + s_3): four independent dependency chains, in an order fixed by cols alone (the
// fixed-size Eigen arrays are packets: two AVX-512 packets for W = 16).
template <int W>
inline void matvec_rows(const double* a, Eigen::Index lda, Eigen::Index cols, const double* x,
                        double* y) {
  using Rows = Eigen::Array<double, W, 1>;
  using Column = Eigen::Map<const Rows>;
  Rows s0 = Rows::Zero(), s1 = Rows::Zero(), s2 = Rows::Zero(), s3 = Rows::Zero();
  const Eigen::Index lead = cols % 4;
  for (Eigen::Index j = 0; j < lead; ++j)
    s0 += Column(a + j * lda) * x[j];
  for (Eigen::Index j = lead; j < cols; j += 4) {
    const double* c = a + j * lda;
    s0 += Column(c) * x[j];
    s1 += Column(c + lda) * x[j + 1];
    s2 += Column(c + 2 * lda) * x[j + 2];
    s3 += Column(c + 3 * lda) * x[j + 3];
  }
  Eigen::Map<Rows> out(y);
  out = (s0 + s1) + (s2 + s3);
}

// One row: out of line, since inlined into column_matvec's loop over the last rows GCC vectorises
// that loop across rows with other roundings.
[[gnu::noinline]] inline void matvec_row(const double* a, Eigen::Index lda, Eigen::Index cols,
                                         const double* x, double* y) {
  matvec_rows<1>(a, lda, cols, x, y);
}

}  // namespace finite_state_kernels

// y = A x for a small dense column-major A (rows × cols, leading dimension rows), the kernel of
// the finite-state models' products (Peters–He shape functions and projections, the stage
// inverses). Rows go sixteen, eight, four, then one at a time (finite_state_kernels::matvec_rows),
// a split fixed by the sizes, so the result does not depend on the alignment of the arrays
// (tests/comprehensive/test_inflow_column_matvec.cpp): a march repeats bit for bit. Eigen's general
// matrix-vector product splits its sums by alignment, and at these sizes its dispatch costs as
// much as the product. y must not overlap A or x.
inline void column_matvec(const double* a, Eigen::Index rows, Eigen::Index cols, const double* x,
                          double* y) {
  Eigen::Index i = 0;
  for (; i + 16 <= rows; i += 16)
    finite_state_kernels::matvec_rows<16>(a + i, rows, cols, x, y + i);
  if (i + 8 <= rows) {
    finite_state_kernels::matvec_rows<8>(a + i, rows, cols, x, y + i);
    i += 8;
  }
  if (i + 4 <= rows) {
    finite_state_kernels::matvec_rows<4>(a + i, rows, cols, x, y + i);
    i += 4;
  }
  for (; i < rows; ++i)
    finite_state_kernels::matvec_row(a + i, rows, cols, x, y + i);
}

class FiniteStateInflow : public InflowModel {
 public:
  enum class Dynamics {
    quasi_steady,  // advance() relaxes towards the steady solution for the loads (static model)
    dynamic,       // advance() integrates the ODEs
  };

  void advance(double dpsi_rad, const BladeLoads& loads) override;
  // Dynamic models: when the state and operating condition are those the last advance() started
  // from, and that advance was a single step (dpsi_rad <= max_substep_rad), the step is repeated
  // with its mass-flow parameters, influence matrices and factorisations (predicted at the
  // step's midpoint for the loads of that advance; a corrector's loads differ from them by O(h),
  // so V and X stay second-order accurate). Otherwise the same as advance().
  void advance_corrector(double dpsi_rad, const BladeLoads& loads) override;
  bool rotating_loads_supported() const noexcept override { return dynamics_ == Dynamics::dynamic; }
  // Held mass flow (InflowModel::hold_mass_flow): the window's midpoint ν is predicted like a
  // step's, by an implicit-Euler half window with V, X at the current state, and the stage
  // matrices at that ν are inverted once per step length h (Gauss–Jordan), so that
  // each SDIRK stage of the window's steps is a matrix-vector product (the substitutions of a
  // 20 × 20 LU are latency bound; the product vectorises).
  void hold_mass_flow(double window_rad, const BladeLoads& loads) override;
  void release_mass_flow() override { held_.valid = false; }
  void solve_steady(const BladeLoads& loads) override;
  double mean_induced_inflow_ratio() const override { return area_mean_.dot(y_); }
  MassFlow current_mass_flow() const override;

  std::size_t state_size() const noexcept override { return static_cast<std::size_t>(y_.size()); }
  void get_state(std::span<double> out) const override;
  void set_state(std::span<const double> state) override;
  void reset() override {
    y_.setZero();
    held_.valid = false;
  }

  Dynamics dynamics() const noexcept { return dynamics_; }
  const Eigen::VectorXd& states() const noexcept { return y_; }
  // The generalised forces g of the loads (the right-hand side above), size state_size().
  Eigen::VectorXd generalized_forces(const BladeLoads& loads) const;
  // The steady solution y = L V^{-1} g for the forces g (does not change the model's state).
  Eigen::VectorXd steady_states(const Eigen::VectorXd& forces) const;
  // The influence matrix of block b at wake skew X (for tests and documentation).
  Eigen::MatrixXd influence_matrix(std::size_t block, double tan_half_skew) const;
  const Eigen::VectorXd& apparent_mass() const noexcept { return mass_; }

 protected:
  FiniteStateInflow(Dynamics dynamics, const InflowOptions& options);

  // Declares the next block of `apparent_mass.size()` states; total_flow(k) true where the state
  // uses V_T. Called by the derived constructor, blocks in state order.
  void add_block(const Eigen::VectorXd& apparent_mass, const std::vector<bool>& total_flow);
  // ν for the mass flow = mass_mean·y; disk-area mean of λ_i = area_mean·y.
  void set_means(const Eigen::VectorXd& mass_mean, const Eigen::VectorXd& area_mean);

  // Forgets the cached line projections (project_cached); overrides call it first.
  void on_stations_changed() override {
    cached_count_ = 0;
    cached_next_ = 0;
  }

  // Fills L (block_size × block_size) of block b for the wake skew X.
  virtual void assemble_influence(std::size_t block, double tan_half_skew,
                                  Eigen::MatrixXd& L) const = 0;
  // Writes the generalised forces of the loads (already checked) into g (size state_size()).
  virtual void compute_forces(const BladeLoads& loads, Eigen::VectorXd& g) const = 0;
  // The same forces split for rotating loads (BladeLoads::rotating), whose azimuths change
  // during a step while their radial distribution does not: the azimuth-independent projection
  // p of one line's loads f (size line_projection_size()), the azimuth factors a of a line at the
  // azimuth ψ given by its cos ψ and sin ψ (size azimuth_factor_size(); Peters–He: cos or sin mψ
  // per state), and g += (forces of a line with projection p and azimuth factors a standing for
  // blades_per_line blades). Summed over the lines at their azimuths this is compute_forces. The
  // factors are separate so that a corrector reuses its predictor's (same lines, same stage
  // times); cos ψ and sin ψ are given so that a line at ψ_b + t is turned from ψ_b by angle
  // addition with t (the same values to rounding, |Δ| <= 1e-15, without a sin/cos per line and
  // stage time).
  virtual Eigen::Index line_projection_size() const = 0;
  virtual void project_line(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p) const = 0;
  virtual Eigen::Index azimuth_factor_size() const = 0;
  virtual void azimuth_factors(double cos_psi, double sin_psi,
                               Eigen::Ref<Eigen::VectorXd> a) const = 0;
  virtual void add_line_forces(const Eigen::Ref<const Eigen::VectorXd>& p,
                               const Eigen::Ref<const Eigen::VectorXd>& a, double blades_per_line,
                               Eigen::VectorXd& g) const = 0;

  Eigen::VectorXd y_;

 private:
  struct Block {
    Eigen::Index offset = 0;
    Eigen::Index size = 0;
    Eigen::VectorXd total_flow;  // 1 where V_T applies, 0 where V applies
    // Work arrays of the time step (sized once, reused: advance() does not allocate).
    Eigen::MatrixXd L;
    Eigen::MatrixXd system;  // (L + c K^{-1}V), overwritten by its LU factors
    std::vector<Eigen::Index> pivots;
    Eigen::VectorXd z, rhs, y0, stage;
    Eigen::VectorXd shift;        // the diagonal D of the factorised system L + D (D = c K^{-1}V)
    Eigen::VectorXd multipliers;  // work of the factorisation
    Eigen::MatrixXd inverse;      // (L + D)^{-1} while a held mass flow's inverse is current
  };

  double mass_flow_mean(const Eigen::VectorXd& y) const { return mass_mean_.dot(y); }
  // y = L V^{-1} g at the mean inflow nu (ν enters V and X).
  void steady_at(double nu, const Eigen::VectorXd& g, Eigen::VectorXd& y) const;
  void steady_into(const Eigen::VectorXd& forces, Eigen::VectorXd& y) const;
  // One SDIRK2 step of size h with the forces at the predicted midpoint (g_half) and at the
  // stage times t + γh (g_gamma) and t + h (g_end); with a held mass flow g_half is not used.
  void step(double h, const Eigen::VectorXd& g_half, const Eigen::VectorXd& g_gamma,
            const Eigen::VectorXd& g_end);
  // Implicit-Euler step of length span/2 from y_ with V, X at y_ and the forces g into half_
  // (only the blocks that carry the mass-flow mean); returns the mass-flow mean of half_.
  double predict_midpoint(double span, const Eigen::VectorXd& g);
  // Factorises the stage matrices L(X) + hγ K^{-1}V of every block for the mass flow `flow`, or
  // with `invert` forms their inverses instead (Block::inverse, by Gauss–Jordan elimination).
  void factor_stages(double h, const MassFlow& flow, bool invert);
  // The two SDIRK2 stages with the factors and influence matrices held in the blocks.
  void stages(double h, const Eigen::VectorXd& g_gamma, const Eigen::VectorXd& g_end);
  // Projections of the lines of rotating loads into start_projection_ / end_projection_.
  void prepare_rotating(const BladeLoads& loads);
  // project_line through a cache of the last few lines: a predictor-corrector step projects the
  // same start lines twice, and a blade-symmetric march hands the other blades' stored lines of
  // one step's end again as the next step's start. Equal loads (bit for bit) give the identical
  // projection; a key of three entries per line rules most cached lines out without reading them.
  void project_cached(std::span<const double> f, Eigen::Ref<Eigen::VectorXd> p);
  // Forces of rotating loads (projected into start_projection_, end_projection_) a time t into
  // an advance of length dpsi. With slot >= 0 the lines' azimuth factors at that time are kept in
  // columns [slot * lines, (slot + 1) * lines) of step_factors_ (reuse false) or taken from there
  // (reuse true: the same azimuths and time as when they were kept).
  void rotating_forces(const BladeLoads& loads, double t, double dpsi, Eigen::VectorXd& g,
                       Eigen::Index slot = -1, bool reuse = false);
  // cos t and sin t of a time t into an advance, from the last few times asked for (a march asks
  // for the same γh, h and half window at every step).
  std::pair<double, double> time_rotation(double t);
  // True when step() will use the held mass flow (its g_half is then not needed).
  bool held_mass_flow_applies() const;

  Dynamics dynamics_;
  double relaxation_;
  double max_substep_rad_;
  mutable std::vector<Block> blocks_;  // mutable: work arrays of const evaluations
  Eigen::VectorXd mass_;               // K of all states
  Eigen::VectorXd mass_mean_;          // c_m
  Eigen::VectorXd area_mean_;          // c_a
  Eigen::VectorXd forces_;             // work: g of the current advance()
  Eigen::VectorXd target_;             // work: quasi-steady target
  Eigen::VectorXd half_;               // work: predicted midpoint
  // Work of rotating loads: per-line projections at the start and end of the step, the forces
  // at the three times of a step, one interpolated projection.
  Eigen::MatrixXd start_projection_, end_projection_;
  Eigen::MatrixXd cached_loads_, cached_projections_;  // one line per column
  std::vector<std::uint64_t> cached_keys_;             // line_key of each cached line
  Eigen::Index cached_count_ = 0, cached_next_ = 0;
  Eigen::VectorXd forces_half_, forces_gamma_, forces_end_, line_projection_, line_factors_;
  // cos and sin of the rotating lines' start azimuths (prepare_rotating), for the azimuths in
  // line_azimuths_; the last times of time_rotation with their cos and sin.
  std::vector<double> line_azimuths_, line_cos_, line_sin_;
  struct TimeRotation {
    double t = 0.0, cos_t = 1.0, sin_t = 0.0;
  };
  std::array<TimeRotation, 4> time_rotations_{};
  std::size_t time_rotation_next_ = 0;
  // The azimuth factors of the lines at the last single-step advance's stage times t + γh (slot
  // 0) and t + h (slot 1), for its corrector: one line per column.
  Eigen::MatrixXd step_factors_;
  // The last advance(), for advance_corrector().
  struct LastStep {
    bool valid = false;
    double dpsi_rad = 0.0;
    Eigen::VectorXd start;
    OperatingCondition condition{};
    bool factors = false;          // step_factors_ hold this step's azimuth factors
    std::vector<double> azimuths;  // the rotating lines' start azimuths (when factors)
  } last_step_;
  // The held mass flow (hold_mass_flow) and the step length its stage matrices were inverted
  // for (0: not yet; any factorisation of the blocks in between resets it).
  struct HeldMassFlow {
    bool valid = false;
    MassFlow flow{};
    OperatingCondition condition{};
    double factored_h = 0.0;
  } held_;
};

}  // namespace rotorcouple::comprehensive
