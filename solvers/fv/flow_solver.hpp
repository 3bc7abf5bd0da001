#pragma once
// Steady incompressible Navier-Stokes on a stretched Cartesian grid (docs/fv.md):
//
//   div u = 0,   div(u u) = -grad p + div(nu grad u) + f          (p kinematic: p/rho, f per mass)
//
// Finite volumes on a staggered (MAC) grid: pressure at cell centres, each velocity component on
// the cell faces normal to it (Harlow & Welch 1965), so pressure and velocity couple without
// interpolation (no checkerboard, no Rhie-Chow needed). Pressure-velocity coupling by SIMPLEC
// (Van Doormaal & Raithby 1984, Numer. Heat Transfer 7:147): each outer iteration assembles
// implicit momentum equations (first-order upwind implicit, second-order convection by deferred
// correction: central or a van Leer-limited TVD scheme, Ferziger & Peric 3rd ed. §5.6), relaxes
// and solves them with red-black Gauss-Seidel sweeps, then solves the pressure-correction Poisson
// equation by conjugate gradients preconditioned with an additive-correction multigrid V-cycle
// (pressure_multigrid.hpp) and corrects velocity and pressure.
// Under-relaxed implicit momentum acts as a local pseudo-time step, so steady state is reached
// in hundreds of outer iterations.
//
// Boundaries on the six faces of the box: velocity inlet, pressure outlet, far field (pressure
// boundary that lets a wake leave and entrains at free-stream total pressure), slip and no-slip
// walls; blocked cells (solid bodies) with zero velocity on their faces.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "solvers/fv/grid.hpp"
#include "solvers/fv/pressure_multigrid.hpp"

namespace rotorcouple::fv {

enum class BoundaryType { velocity_inlet, pressure_outlet, far_field, slip_wall, no_slip_wall };
enum class ConvectionScheme { upwind, central, tvd };
std::string to_string(ConvectionScheme scheme);  // "upwind", "central", "tvd"
enum class BoxFace { x_lo, x_hi, y_lo, y_hi, z_lo, z_hi };
inline constexpr int box_face_index(int axis, bool high) {
  return 2 * axis + (high ? 1 : 0);
}

struct Boundary {
  BoundaryType type = BoundaryType::far_field;
  // velocity_inlet: the inflow; no_slip_wall: the wall's own velocity; far_field: the free
  // stream that enters through it (and whose total pressure the entrained fluid carries).
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  // Optional position-dependent velocity for velocity_inlet and no_slip_wall (overrides
  // velocity_m_s; used by manufactured-solution tests and for sheared inflow).
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> profile;
  // pressure_outlet and far_field: the static pressure outside (Pa, gauge).
  double pressure_Pa = 0.0;
};

struct FlowSettings {
  double density_kg_m3 = 1.225;
  double kinematic_viscosity_m2_s = 1.5e-5;
  // Smagorinsky eddy viscosity nu_t = (C_s Delta)^2 |S| with Delta = cube root of the cell
  // volume (Smagorinsky 1963) added to the molecular value; 0 = laminar.
  double smagorinsky_constant = 0.0;
  ConvectionScheme convection = ConvectionScheme::tvd;
  double momentum_relaxation = 0.8;  // SIMPLEC: 0.7-0.9
  double pressure_relaxation = 1.0;  // SIMPLEC needs none; lower it (0.5-0.8) for hard starts
  int momentum_sweeps = 2;           // red-black Gauss-Seidel sweeps per component and iteration
  int pressure_max_iterations = 100;
  double pressure_tolerance = 1e-2;  // PCG relative residual per outer iteration
  // A speed above this (or a non-finite value) stops the run with DivergenceError.
  double divergence_speed_m_s = 1e3;
};

// Wall time of the phases of one outer iteration (`rotorcouple bench fv --profile`).
struct IterationProfile {
  // Momentum: coefficients, deferred correction and unrelaxed residual (one fused pass per
  // component), then the red-black Gauss-Seidel sweeps.
  double momentum_assembly_s = 0.0;
  double momentum_sweeps_s = 0.0;
  // Pressure correction: face coefficients, mass imbalance and the coarse multigrid operators;
  // the conjugate-gradient operator, dot products and updates; the V-cycles; the velocity and
  // pressure corrections.
  double pressure_assembly_s = 0.0;
  double multigrid_setup_s = 0.0;
  double cg_s = 0.0;
  double multigrid_cycles_s = 0.0;
  double correction_s = 0.0;
  // Ghost layers, far-field pressure, divergence check and eddy viscosity.
  double boundaries_s = 0.0;
  IterationProfile& operator+=(const IterationProfile& other);
  double total_s() const;
};

struct Residuals {
  std::int64_t iteration = 0;
  std::array<double, 3> momentum{};  // scaled: sum |r| / max over the first 5 iterations
  double continuity = 0.0;           // the same for the mass imbalance
  int pressure_iterations = 0;
  double momentum_seconds = 0.0;  // wall time of assembly and solve of the three components
  double pressure_seconds = 0.0;  // wall time of the pressure-correction solve
  IterationProfile profile;
  double max() const;
};

// Cells blocked by a solid body (x fastest), empty for none.
using SolidMask = std::vector<std::uint8_t>;

class FlowSolver {
 public:
  // boundaries in BoxFace order (x_lo, x_hi, y_lo, y_hi, z_lo, z_hi). Throws FvInputError on a
  // bad setting or a mask of the wrong size.
  FlowSolver(Grid grid, FlowSettings settings, std::array<Boundary, 6> boundaries,
             SolidMask solid = {});

  const Grid& grid() const noexcept { return grid_; }
  const FlowSettings& settings() const noexcept { return settings_; }
  const std::array<Boundary, 6>& boundaries() const noexcept { return boundaries_; }
  const SolidMask& solid() const noexcept { return solid_; }

  // Fills the interior with a uniform velocity (e.g. the free stream) and zero pressure.
  void initialise(const Eigen::Vector3d& velocity_m_s);

  // One SIMPLEC outer iteration; throws DivergenceError if the flow blew up.
  Residuals iterate();
  // Iterates until Residuals::max() < tolerance or max_iterations; after_iteration (optional)
  // is called after every iteration and may return false to stop. Returns the last residuals.
  Residuals run(int max_iterations, double tolerance,
                const std::function<bool(const Residuals&)>& after_iteration = {});
  const std::vector<Residuals>& history() const noexcept { return history_; }
  std::int64_t iterations() const noexcept { return iteration_; }

  // ---- Staggered storage: component c on the faces normal to axis c ------------------------
  // Node counts of component c (no ghosts): n+1 along c, n along the others.
  std::array<int, 3> nodes(int component) const;
  // Node position of component c along `axis` for node index i (-1 and n along a transverse
  // axis are the boundary faces).
  double node_coordinate(int component, int axis, int i) const;
  // Volume of the control volume of node (i, j, k) of component c (half cells at boundaries).
  double node_volume(int component, int i, int j, int k) const;
  double velocity(int component, int i, int j, int k) const {
    return u_[static_cast<std::size_t>(component)][index(component, i, j, k)];
  }
  // Body force per unit volume (N/m^3) at the nodes of component c; zero until set.
  double& body_force(int component, int i, int j, int k) {
    return force_[static_cast<std::size_t>(component)][index(component, i, j, k)];
  }
  double body_force(int component, int i, int j, int k) const {
    return force_[static_cast<std::size_t>(component)][index(component, i, j, k)];
  }
  void clear_body_force();
  // Pressure at cell (i, j, k) (Pa, gauge).
  double pressure_Pa(int i, int j, int k) const {
    return settings_.density_kg_m3 * p_[index(3, i, j, k)];
  }
  // Velocity at a cell centre (average of the face values) and at any point (trilinear
  // interpolation of each component on its own node lattice, clamped to the domain).
  Eigen::Vector3d cell_velocity(int i, int j, int k) const;
  Eigen::Vector3d velocity_at(const Eigen::Vector3d& point_m) const;
  bool is_solid(int i, int j, int k) const;
  // Node (i, j, k) of component c lies on a face of a blocked cell (its velocity is held at 0).
  bool on_blocked_face(int component, int i, int j, int k) const;

  // Restart support: the raw state (velocity components and pressure, with ghost layers) and the
  // iteration count. set_state throws FvInputError if the sizes do not fit this grid.
  std::vector<double> state() const;
  void set_state(const std::vector<double>& values, std::int64_t iteration);

 private:
  enum class GhostMode : std::uint8_t { dirichlet, zero_gradient, inflow_value };

  std::size_t index(int component, int i, int j, int k) const {
    const auto& p = padded_[static_cast<std::size_t>(component)];
    return (static_cast<std::size_t>(k + 1) * static_cast<std::size_t>(p[1]) +
            static_cast<std::size_t>(j + 1)) *
               static_cast<std::size_t>(p[0]) +
           static_cast<std::size_t>(i + 1);
  }
  std::size_t cell_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(grid_.n(1)) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(grid_.n(0)) +
           static_cast<std::size_t>(i);
  }
  void setup_nodes();
  std::uint8_t solid_wall_links(int component, const std::array<int, 3>& node) const;
  void apply_fixed_values();
  void update_ghosts();
  void update_boundary_pressure();
  void update_eddy_viscosity();
  double assemble_momentum(int component);
  void solve_momentum(int component);
  int solve_pressure_correction(double& continuity_sum, IterationProfile& profile);
  void check_divergence() const;

  Grid grid_;
  FlowSettings settings_;
  std::array<Boundary, 6> boundaries_;
  SolidMask solid_;
  double nu_ = 0.0;  // molecular kinematic viscosity
  // Threads only pay off above a few thousand cells (fork/join costs more on tiny test grids).
  bool parallel_ = false;

  // Per component c (0-2) and the pressure (3): padded node counts.
  std::array<std::array<int, 3>, 4> padded_{};
  // coordinate_[c][axis][i + 1], width_[c][axis][i + 1] for node index i in [-1, n_nodes].
  std::array<std::array<std::vector<double>, 3>, 3> coordinate_;
  std::array<std::array<std::vector<double>, 3>, 3> width_;
  std::array<std::array<GhostMode, 6>, 3> ghost_mode_{};
  // Momentum-assembly geometry (setup_nodes): inverse node distances per link and the
  // interpolation weights of each node's low [0] and high [1] faces, per component and axis.
  std::array<std::array<std::vector<double>, 3>, 3> inverse_distance_;
  std::array<std::array<std::array<std::vector<double>, 2>, 3>, 3> face_weight_;

  std::array<std::vector<double>, 3> u_;      // velocity components (padded)
  std::array<std::vector<double>, 3> force_;  // body force per volume (padded)
  std::array<std::vector<std::uint8_t>, 3> solved_;
  // Per solved node of component c, bit `link` (2 a + high, a != c) set where the neighbour
  // across that transverse face lies wholly in blocked cells: the face is a no-slip wall of a
  // body, half a cell from the node (empty without blocked cells).
  std::array<std::vector<std::uint8_t>, 3> wall_links_;
  std::array<std::vector<double>, 3> fixed_value_;
  std::vector<double> p_;     // kinematic pressure (padded cells; ghosts hold boundary values)
  std::vector<double> nu_t_;  // eddy viscosity per cell (unpadded), empty when laminar
  // Momentum coefficients of the component being solved: a_P, six neighbours, source.
  std::array<std::vector<double>, 3> a_p_;
  std::array<std::array<std::vector<double>, 6>, 3> a_nb_;
  std::array<std::vector<double>, 3> source_;
  std::array<std::vector<double>, 3> d_;  // SIMPLEC velocity-correction coefficient * area
  // Pressure-correction system on the unpadded cells (x fastest): the operator lives in the
  // multigrid's fine level; right-hand side and conjugate-gradient vectors; the solution p'
  // copied to the padded layout (zero ghosts: p' = 0 outside) for the velocity correction.
  PressureMultigrid multigrid_;
  bool pressure_reference_ = false;  // some face is a pressure boundary (else p up to a constant)
  std::vector<double> rhs_, cg_x_, cg_r_, cg_z_, cg_q_, cg_dir_;
  std::vector<double> p_correction_;
  std::array<double, 4> residual_scale_{};
  std::vector<Residuals> history_;
  std::int64_t iteration_ = 0;
};

}  // namespace rotorcouple::fv
