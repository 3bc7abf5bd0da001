#include "solvers/fv/flow_solver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "solvers/fv/fv_error.hpp"

namespace rotorcouple::fv {

namespace {

constexpr int other_axis(int a, int b) {
  return 3 - a - b;
}

// Inflow angle (as the sine, u_n / |u|) over which a far-field face blends from the outflow to
// the entrainment pressure (update_boundary_pressure).
constexpr double far_field_blend = 0.2;

bool is_pressure_boundary(BoundaryType type) {
  return type == BoundaryType::pressure_outlet || type == BoundaryType::far_field;
}

// van Leer's limiter psi(r) = (r + |r|)/(1 + |r|) (van Leer 1974, J. Comput. Phys. 14:361):
// second order (psi(1) = 1) where the solution is smooth, monotone at extrema and jumps. Taken
// with r = numerator / denominator (denominator != 0) as
// psi = (numerator sgn(denominator) + |numerator|) / (|denominator| + |numerator|): one division
// instead of three in the hottest loop of the momentum assembly.
double van_leer(double numerator, double denominator) {
  const double n = std::abs(numerator);
  const double signed_n = denominator > 0.0 ? numerator : -numerator;
  return (signed_n + n) / (std::abs(denominator) + n);
}

}  // namespace

std::string to_string(ConvectionScheme scheme) {
  switch (scheme) {
    case ConvectionScheme::upwind:
      return "upwind";
    case ConvectionScheme::central:
      return "central";
    case ConvectionScheme::tvd:
      return "tvd";
  }
  return "?";
}

IterationProfile& IterationProfile::operator+=(const IterationProfile& other) {
  momentum_assembly_s += other.momentum_assembly_s;
  momentum_sweeps_s += other.momentum_sweeps_s;
  pressure_assembly_s += other.pressure_assembly_s;
  multigrid_setup_s += other.multigrid_setup_s;
  cg_s += other.cg_s;
  multigrid_cycles_s += other.multigrid_cycles_s;
  correction_s += other.correction_s;
  boundaries_s += other.boundaries_s;
  return *this;
}

double IterationProfile::total_s() const {
  return momentum_assembly_s + momentum_sweeps_s + pressure_assembly_s + multigrid_setup_s + cg_s +
         multigrid_cycles_s + correction_s + boundaries_s;
}

double Residuals::max() const {
  return std::max({momentum[0], momentum[1], momentum[2], continuity});
}

FlowSolver::FlowSolver(Grid grid, FlowSettings settings, std::array<Boundary, 6> boundaries,
                       SolidMask solid)
    : grid_(std::move(grid)),
      settings_(settings),
      boundaries_(std::move(boundaries)),
      solid_(std::move(solid)),
      nu_(settings.kinematic_viscosity_m2_s) {
  auto require = [](bool ok, const std::string& key, double value, const std::string& expected) {
    if (!ok) {
      throw FvInputError("", key, number_for_message(value), expected);
    }
  };
  require(settings_.density_kg_m3 > 0.0, "density_kg_m3", settings_.density_kg_m3, "> 0");
  require(settings_.kinematic_viscosity_m2_s > 0.0, "kinematic_viscosity_m2_s",
          settings_.kinematic_viscosity_m2_s, "> 0 (m^2/s)");
  require(settings_.smagorinsky_constant >= 0.0 && settings_.smagorinsky_constant < 1.0,
          "smagorinsky_constant", settings_.smagorinsky_constant, "in [0, 1) (0.1-0.2 typical)");
  require(settings_.momentum_relaxation > 0.0 && settings_.momentum_relaxation <= 1.0,
          "momentum_relaxation", settings_.momentum_relaxation, "in (0, 1]");
  require(settings_.pressure_relaxation > 0.0 && settings_.pressure_relaxation <= 1.0,
          "pressure_relaxation", settings_.pressure_relaxation, "in (0, 1]");
  require(settings_.momentum_sweeps >= 1, "momentum_sweeps", settings_.momentum_sweeps, ">= 1");
  require(settings_.pressure_max_iterations >= 1, "pressure_max_iterations",
          settings_.pressure_max_iterations, ">= 1");
  require(settings_.pressure_tolerance > 0.0 && settings_.pressure_tolerance < 1.0,
          "pressure_tolerance", settings_.pressure_tolerance, "in (0, 1)");
  require(settings_.divergence_speed_m_s > 0.0, "divergence_speed_m_s",
          settings_.divergence_speed_m_s, "> 0 (m/s)");
  if (!solid_.empty() && solid_.size() != grid_.cells()) {
    throw FvInputError("", "solid mask", std::to_string(solid_.size()) + " cells",
                       std::to_string(grid_.cells()) + " cells (" + grid_.describe() + ")");
  }
  for (int a = 0; a < 3; ++a) {
    if (grid_.n(a) < 1) {
      throw FvInputError("", "grid", grid_.describe(), ">= 1 cell along every axis");
    }
  }
  parallel_ = grid_.cells() >= 16384;
  setup_nodes();
  initialise(Eigen::Vector3d::Zero());
}

std::array<int, 3> FlowSolver::nodes(int component) const {
  std::array<int, 3> n{grid_.n(0), grid_.n(1), grid_.n(2)};
  n[static_cast<std::size_t>(component)] += 1;
  return n;
}

double FlowSolver::node_coordinate(int component, int axis, int i) const {
  return coordinate_[static_cast<std::size_t>(component)][static_cast<std::size_t>(axis)]
                    [static_cast<std::size_t>(i + 1)];
}

double FlowSolver::node_volume(int component, int i, int j, int k) const {
  const auto& w = width_[static_cast<std::size_t>(component)];
  return w[0][static_cast<std::size_t>(i + 1)] * w[1][static_cast<std::size_t>(j + 1)] *
         w[2][static_cast<std::size_t>(k + 1)];
}

bool FlowSolver::is_solid(int i, int j, int k) const {
  if (solid_.empty() || i < 0 || j < 0 || k < 0 || i >= grid_.n(0) || j >= grid_.n(1) ||
      k >= grid_.n(2)) {
    return false;
  }
  return solid_[cell_index(i, j, k)] != 0;
}

bool FlowSolver::on_blocked_face(int component, int i, int j, int k) const {
  std::array<int, 3> low{i, j, k};
  low[static_cast<std::size_t>(component)] -= 1;
  return is_solid(i, j, k) || is_solid(low[0], low[1], low[2]);
}

std::uint8_t FlowSolver::solid_wall_links(int c, const std::array<int, 3>& idx) const {
  // The transverse neighbour's control volume spans the cells at c-index idx[c] - 1 and idx[c]
  // (one of them outside the box at a boundary node); the face between the two control volumes
  // is a body surface when every one of those cells inside the box is blocked.
  std::uint8_t links = 0;
  for (int a = 0; a < 3; ++a) {
    if (a == c) {
      continue;
    }
    for (int high = 0; high < 2; ++high) {
      std::array<int, 3> nb = idx;
      nb[static_cast<std::size_t>(a)] += high != 0 ? 1 : -1;
      if (nb[static_cast<std::size_t>(a)] < 0 || nb[static_cast<std::size_t>(a)] >= grid_.n(a)) {
        continue;
      }
      int inside = 0;
      int blocked = 0;
      for (int side = -1; side <= 0; ++side) {
        std::array<int, 3> cell = nb;
        cell[static_cast<std::size_t>(c)] += side;
        if (cell[static_cast<std::size_t>(c)] < 0 ||
            cell[static_cast<std::size_t>(c)] >= grid_.n(c)) {
          continue;
        }
        ++inside;
        blocked += is_solid(cell[0], cell[1], cell[2]) ? 1 : 0;
      }
      if (inside > 0 && blocked == inside) {
        links = static_cast<std::uint8_t>(links | (1U << (2 * a + high)));
      }
    }
  }
  return links;
}

void FlowSolver::setup_nodes() {
  for (int c = 0; c < 4; ++c) {
    for (int a = 0; a < 3; ++a) {
      padded_[static_cast<std::size_t>(c)][static_cast<std::size_t>(a)] =
          grid_.n(a) + 2 + (a == c ? 1 : 0);
    }
  }
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    for (int a = 0; a < 3; ++a) {
      const auto as = static_cast<std::size_t>(a);
      const Axis& axis = grid_.axes[as];
      const int n = axis.cells();
      auto& coord = coordinate_[cs][as];
      auto& width = width_[cs][as];
      const int count = n + 2 + (a == c ? 1 : 0);
      coord.assign(static_cast<std::size_t>(count), 0.0);
      width.assign(static_cast<std::size_t>(count), 0.0);
      if (a == c) {
        for (int i = -1; i <= n + 1; ++i) {
          coord[static_cast<std::size_t>(i + 1)] = axis.face(std::clamp(i, 0, n));
        }
        for (int i = 0; i <= n; ++i) {
          const double left = i > 0 ? axis.centre(i - 1) : axis.face(0);
          const double right = i < n ? axis.centre(i) : axis.face(n);
          width[static_cast<std::size_t>(i + 1)] = right - left;
        }
      } else {
        coord[0] = axis.face(0);
        coord[static_cast<std::size_t>(n + 1)] = axis.face(n);
        for (int i = 0; i < n; ++i) {
          coord[static_cast<std::size_t>(i + 1)] = axis.centre(i);
          width[static_cast<std::size_t>(i + 1)] = axis.width(i);
        }
      }
    }
    // Geometric factors of the momentum assembly along every axis: 1/|x_{q+1} - x_q| per link
    // (index q + 1, q from -1) and the linear-interpolation weight (x_f - x_P)/(x_N - x_P) of
    // node i's low and high faces (index i + 1; x_f is the midpoint along c and the cell face
    // across it, where a boundary ghost sits on the face itself).
    for (int a = 0; a < 3; ++a) {
      const auto as = static_cast<std::size_t>(a);
      const auto& coord = coordinate_[cs][as];
      const std::size_t count = coord.size();
      auto& inverse = inverse_distance_[cs][as];
      inverse.assign(count, 0.0);
      for (std::size_t q = 0; q + 1 < count; ++q) {
        const double distance = std::abs(coord[q + 1] - coord[q]);
        inverse[q] = distance > 0.0 ? 1.0 / distance : 0.0;
      }
      const Axis& axis = grid_.axes[as];
      for (int side = 0; side < 2; ++side) {
        auto& weight = face_weight_[cs][as][static_cast<std::size_t>(side)];
        weight.assign(count, 0.0);
        const int s = side == 0 ? -1 : 1;
        for (int i = 0; i + 1 < static_cast<int>(count) - 1; ++i) {
          const double x_p = coord[static_cast<std::size_t>(i + 1)];
          const double x_n = coord[static_cast<std::size_t>(i + s + 1)];
          if (x_n == x_p) {
            continue;
          }
          const double x_f = a == c ? 0.5 * (x_p + x_n) : axis.face(i + side);
          weight[static_cast<std::size_t>(i + 1)] = (x_f - x_p) / (x_n - x_p);
        }
      }
    }
    for (int face = 0; face < 6; ++face) {
      const BoundaryType type = boundaries_[static_cast<std::size_t>(face)].type;
      GhostMode mode = GhostMode::zero_gradient;
      if (face / 2 == c) {
        // The component's own boundary nodes: fixed (walls, inlets) or solved (pressure
        // boundaries); for solved ones the mode says what enters through the boundary.
        mode = type == BoundaryType::far_field ? GhostMode::inflow_value
               : is_pressure_boundary(type)    ? GhostMode::zero_gradient
                                               : GhostMode::dirichlet;
      } else if (type == BoundaryType::velocity_inlet || type == BoundaryType::no_slip_wall) {
        mode = GhostMode::dirichlet;
      } else if (type == BoundaryType::far_field) {
        mode = GhostMode::inflow_value;
      }
      ghost_mode_[cs][static_cast<std::size_t>(face)] = mode;
    }
    const auto& pad = padded_[cs];
    const std::size_t size = static_cast<std::size_t>(pad[0]) * static_cast<std::size_t>(pad[1]) *
                             static_cast<std::size_t>(pad[2]);
    u_[cs].assign(size, 0.0);
    force_[cs].assign(size, 0.0);
    solved_[cs].assign(size, 0);
    wall_links_[cs].assign(solid_.empty() ? 0 : size, 0);
    fixed_value_[cs].assign(size, 0.0);
    a_p_[cs].assign(size, 1.0);
    for (auto& a : a_nb_[cs]) {
      a.assign(size, 0.0);
    }
    source_[cs].assign(size, 0.0);
    d_[cs].assign(size, 0.0);

    const std::array<int, 3> n = nodes(c);
    for (int k = 0; k < n[2]; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        for (int i = 0; i < n[0]; ++i) {
          const std::array<int, 3> idx{i, j, k};
          std::array<int, 3> left = idx;
          left[cs] -= 1;
          const bool touches_solid =
              is_solid(left[0], left[1], left[2]) || is_solid(idx[0], idx[1], idx[2]);
          const Eigen::Vector3d x{node_coordinate(c, 0, i), node_coordinate(c, 1, j),
                                  node_coordinate(c, 2, k)};
          bool solved = !touches_solid;
          double value = 0.0;
          if (idx[cs] == 0 || idx[cs] == n[cs] - 1) {
            const Boundary& b =
                boundaries_[static_cast<std::size_t>(box_face_index(c, idx[cs] != 0))];
            if (!is_pressure_boundary(b.type)) {
              solved = false;
              if (b.type != BoundaryType::slip_wall && !touches_solid) {
                value = (b.profile ? b.profile(x) : b.velocity_m_s)(c);
              }
            }
          }
          const std::size_t id = index(c, i, j, k);
          solved_[cs][id] = solved ? 1 : 0;
          fixed_value_[cs][id] = value;
          if (!solid_.empty() && solved) {
            wall_links_[cs][id] = solid_wall_links(c, idx);
          }
        }
      }
    }
    // Dirichlet and inflow ghosts on the transverse boundary faces.
    for (int a = 0; a < 3; ++a) {
      if (a == c) {
        continue;
      }
      for (int high = 0; high < 2; ++high) {
        const int face = box_face_index(a, high != 0);
        const Boundary& b = boundaries_[static_cast<std::size_t>(face)];
        const GhostMode mode = ghost_mode_[cs][static_cast<std::size_t>(face)];
        if (mode == GhostMode::zero_gradient) {
          continue;
        }
        const int g = high != 0 ? n[static_cast<std::size_t>(a)] : -1;
        const int b1 = other_axis(a, c);
        for (int q = 0; q < n[static_cast<std::size_t>(b1)]; ++q) {
          for (int m = 0; m < n[cs]; ++m) {
            std::array<int, 3> idx{};
            idx[static_cast<std::size_t>(a)] = g;
            idx[static_cast<std::size_t>(b1)] = q;
            idx[cs] = m;
            const Eigen::Vector3d x{node_coordinate(c, 0, idx[0]), node_coordinate(c, 1, idx[1]),
                                    node_coordinate(c, 2, idx[2])};
            const Eigen::Vector3d v =
                (mode == GhostMode::dirichlet && b.profile) ? b.profile(x) : b.velocity_m_s;
            fixed_value_[cs][index(c, idx[0], idx[1], idx[2])] = v(c);
          }
        }
      }
    }
  }
  const auto& pp = padded_[3];
  p_.assign(static_cast<std::size_t>(pp[0]) * static_cast<std::size_t>(pp[1]) *
                static_cast<std::size_t>(pp[2]),
            0.0);
  if (settings_.smagorinsky_constant > 0.0) {
    nu_t_.assign(grid_.cells(), 0.0);
  }
  pressure_reference_ = false;
  for (const Boundary& b : boundaries_) {
    pressure_reference_ = pressure_reference_ || is_pressure_boundary(b.type);
  }
  multigrid_.resize({grid_.n(0), grid_.n(1), grid_.n(2)}, parallel_);
  for (auto* v : {&rhs_, &cg_x_, &cg_r_, &cg_z_, &cg_q_, &cg_dir_}) {
    v->assign(grid_.cells(), 0.0);
  }
  p_correction_.assign(p_.size(), 0.0);
}

void FlowSolver::initialise(const Eigen::Vector3d& velocity_m_s) {
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    for (std::size_t id = 0; id < u_[cs].size(); ++id) {
      u_[cs][id] = solved_[cs][id] ? velocity_m_s(c) : fixed_value_[cs][id];
    }
  }
  std::fill(p_.begin(), p_.end(), 0.0);
  apply_fixed_values();
  update_ghosts();
  update_boundary_pressure();
  history_.clear();
  iteration_ = 0;
  residual_scale_.fill(0.0);
}

void FlowSolver::clear_body_force() {
  for (auto& f : force_) {
    std::fill(f.begin(), f.end(), 0.0);
  }
}

void FlowSolver::apply_fixed_values() {
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const std::array<int, 3> n = nodes(c);
    for (int k = 0; k < n[2]; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t id = index(c, i, j, k);
          if (!solved_[cs][id]) {
            u_[cs][id] = fixed_value_[cs][id];
          }
        }
      }
    }
  }
}

void FlowSolver::update_ghosts() {
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const std::array<int, 3> n = nodes(c);
    for (int a = 0; a < 3; ++a) {
      const auto as = static_cast<std::size_t>(a);
      const int b1 = other_axis(a, c == a ? (a + 1) % 3 : c);
      const int b0 = 3 - a - b1;
      for (int high = 0; high < 2; ++high) {
        const int face = box_face_index(a, high != 0);
        const GhostMode mode = ghost_mode_[cs][static_cast<std::size_t>(face)];
        // Ghost layer just outside the nodes along a; for a == c it sits beyond the boundary
        // node and carries what enters through a pressure boundary.
        const int g = high != 0 ? n[as] : -1;
        const int inner = high != 0 ? n[as] - 1 : 0;
        if (a == c && mode == GhostMode::dirichlet) {
          continue;
        }
        for (int q = 0; q < n[static_cast<std::size_t>(b1)]; ++q) {
          for (int m = 0; m < n[static_cast<std::size_t>(b0)]; ++m) {
            std::array<int, 3> idx{};
            idx[as] = g;
            idx[static_cast<std::size_t>(b1)] = q;
            idx[static_cast<std::size_t>(b0)] = m;
            const std::size_t ghost = index(c, idx[0], idx[1], idx[2]);
            idx[as] = inner;
            const std::size_t interior = index(c, idx[0], idx[1], idx[2]);
            if (mode == GhostMode::zero_gradient) {
              u_[cs][ghost] = u_[cs][interior];
            } else if (a == c) {
              u_[cs][ghost] = boundaries_[static_cast<std::size_t>(face)].velocity_m_s(c);
            } else {
              u_[cs][ghost] = fixed_value_[cs][ghost];
            }
          }
        }
      }
    }
  }
}

void FlowSolver::update_boundary_pressure() {
  const double rho = settings_.density_kg_m3;
  for (int a = 0; a < 3; ++a) {
    const auto as = static_cast<std::size_t>(a);
    const int b1 = (a + 1) % 3;
    const int b2 = (a + 2) % 3;
    for (int high = 0; high < 2; ++high) {
      const Boundary& b = boundaries_[static_cast<std::size_t>(box_face_index(a, high != 0))];
      if (!is_pressure_boundary(b.type)) {
        continue;
      }
      const int n = grid_.n(a);
      for (int q = 0; q < grid_.n(b2); ++q) {
        for (int m = 0; m < grid_.n(b1); ++m) {
          std::array<int, 3> cell{};
          cell[as] = high != 0 ? n - 1 : 0;
          cell[static_cast<std::size_t>(b1)] = m;
          cell[static_cast<std::size_t>(b2)] = q;
          std::array<int, 3> face_node = cell;
          face_node[as] = high != 0 ? n : 0;
          std::array<int, 3> ghost = cell;
          ghost[as] = high != 0 ? n : -1;
          const double un = velocity(a, face_node[0], face_node[1], face_node[2]);
          const double outward = high != 0 ? un : -un;
          double p = b.pressure_Pa / rho;
          if (b.type == BoundaryType::far_field && outward < 0.0) {
            // Entrained fluid arrives with the free stream's total pressure (Bernoulli along a
            // streamline from the far field): p = p_inf + (|U_inf|^2 - |u|^2)/2; outflow leaves
            // at p_inf. The switch is blended over inflow angles up to asin(0.2) ~ 12 deg to the
            // face (theta = 1 for steeper inflow): a hard switch makes faces whose flow is nearly
            // tangential flip between the two values every iteration and stalls the residuals
            // (measured: a plateau at 1e-5 instead of convergence to 1e-6, docs/fv.md).
            Eigen::Vector3d u = cell_velocity(cell[0], cell[1], cell[2]);
            u(a) = un;
            const double speed = u.norm();
            const double theta =
                speed > 0.0 ? std::clamp(-outward / (far_field_blend * speed), 0.0, 1.0) : 1.0;
            p += 0.5 * theta * (b.velocity_m_s.squaredNorm() - u.squaredNorm());
          }
          p_[index(3, ghost[0], ghost[1], ghost[2])] = p;
        }
      }
    }
  }
}

void FlowSolver::update_eddy_viscosity() {
  if (nu_t_.empty()) {
    return;
  }
  const double cs2 = settings_.smagorinsky_constant * settings_.smagorinsky_constant;
  const int nx = grid_.n(0), ny = grid_.n(1), nz = grid_.n(2);
#pragma omp parallel for schedule(static) if (parallel_)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::array<int, 3> idx{i, j, k};
        Eigen::Matrix3d g = Eigen::Matrix3d::Zero();  // g(c, a) = d u_c / d x_a
        for (int c = 0; c < 3; ++c) {
          for (int a = 0; a < 3; ++a) {
            const Axis& axis = grid_.axes[static_cast<std::size_t>(a)];
            std::array<int, 3> lo = idx, hi = idx;
            if (a == c) {
              hi[static_cast<std::size_t>(a)] += 1;
              g(c, a) = (velocity(c, hi[0], hi[1], hi[2]) - velocity(c, lo[0], lo[1], lo[2])) /
                        axis.width(idx[static_cast<std::size_t>(a)]);
            } else {
              const int il = std::max(idx[static_cast<std::size_t>(a)] - 1, 0);
              const int ih = std::min(idx[static_cast<std::size_t>(a)] + 1, axis.cells() - 1);
              if (il == ih) {
                continue;
              }
              lo[static_cast<std::size_t>(a)] = il;
              hi[static_cast<std::size_t>(a)] = ih;
              g(c, a) =
                  (cell_velocity(hi[0], hi[1], hi[2])(c) - cell_velocity(lo[0], lo[1], lo[2])(c)) /
                  (axis.centre(ih) - axis.centre(il));
            }
          }
        }
        const Eigen::Matrix3d s = 0.5 * (g + g.transpose());
        const double delta = std::cbrt(grid_.volume(i, j, k));
        nu_t_[cell_index(i, j, k)] =
            cs2 * delta * delta * std::sqrt(2.0 * (s.array() * s.array()).sum());
      }
    }
  }
}

double FlowSolver::assemble_momentum(int c) {
  const auto cs = static_cast<std::size_t>(c);
  const std::array<int, 3> n = nodes(c);
  const auto& pad = padded_[cs];
  const std::array<std::ptrdiff_t, 3> stride{1, pad[0],
                                             static_cast<std::ptrdiff_t>(pad[0]) * pad[1]};
  const auto& ppad = padded_[3];
  const std::array<std::ptrdiff_t, 3> pstride{1, ppad[0],
                                              static_cast<std::ptrdiff_t>(ppad[0]) * ppad[1]};
  const double alpha = settings_.momentum_relaxation;
  const double inv_rho = 1.0 / settings_.density_kg_m3;
  const ConvectionScheme scheme = settings_.convection;
  const auto& coord = coordinate_[cs];
  const auto& inverse_distance = inverse_distance_[cs];
  const auto& face_weight = face_weight_[cs];
  const auto& width = width_[cs];
  const Axis& axis_c = grid_.axes[cs];
  std::vector<double>& phi = u_[cs];
  const bool has_walls = !wall_links_[cs].empty();
  double residual_sum = 0.0;

  // Viscosity at a node of component c: molecular plus the mean eddy viscosity of the cells it
  // touches.
  auto node_viscosity = [&](const std::array<int, 3>& idx) {
    if (nu_t_.empty()) {
      return nu_;
    }
    std::array<int, 3> cell = idx;
    for (int a = 0; a < 3; ++a) {
      cell[static_cast<std::size_t>(a)] =
          std::clamp(cell[static_cast<std::size_t>(a)], 0, grid_.n(a) - 1);
    }
    double sum = nu_t_[cell_index(cell[0], cell[1], cell[2])];
    cell[cs] = std::clamp(idx[cs] - 1, 0, grid_.n(c) - 1);
    sum += nu_t_[cell_index(cell[0], cell[1], cell[2])];
    return nu_ + 0.5 * sum;
  };

#pragma omp parallel for schedule(static) reduction(+ : residual_sum) if (parallel_)
  for (int k = 0; k < n[2]; ++k) {
    for (int j = 0; j < n[1]; ++j) {
      for (int i = 0; i < n[0]; ++i) {
        const std::array<int, 3> idx{i, j, k};
        const std::size_t id = index(c, i, j, k);
        if (!solved_[cs][id]) {
          a_p_[cs][id] = 1.0;
          for (auto& a : a_nb_[cs]) {
            a[id] = 0.0;
          }
          source_[cs][id] = fixed_value_[cs][id];
          d_[cs][id] = 0.0;
          continue;
        }
        std::array<double, 3> w{};
        for (int a = 0; a < 3; ++a) {
          w[static_cast<std::size_t>(a)] =
              width[static_cast<std::size_t>(a)]
                   [static_cast<std::size_t>(idx[static_cast<std::size_t>(a)] + 1)];
        }
        const double volume = w[0] * w[1] * w[2];
        const double nu_p = node_viscosity(idx);
        const double phi_p = phi[id];
        double a_p = 0.0;
        double net_outflow = 0.0;
        double neighbours = 0.0;  // sum a_nb phi_nb
        double sum_nb = 0.0;
        double b = force_[cs][id] * inv_rho * volume;
        // Pressure force on the control volume: (p_left - p_right) times its cross-section.
        {
          std::array<int, 3> left = idx;
          left[cs] -= 1;
          const std::size_t pl = index(3, left[0], left[1], left[2]);
          const std::size_t pr = pl + static_cast<std::size_t>(pstride[cs]);
          b += (p_[pl] - p_[pr]) * volume / w[cs];
        }
        for (int a = 0; a < 3; ++a) {
          const auto as = static_cast<std::size_t>(a);
          const double area = volume / w[as];
          const int n_a = n[as];
          const int b3 = other_axis(a, c);
          for (int s = -1; s <= 1; s += 2) {
            const int link = 2 * a + (s > 0 ? 1 : 0);
            const int nb = idx[as] + s;
            const std::size_t id_nb =
                static_cast<std::size_t>(static_cast<std::ptrdiff_t>(id) + s * stride[as]);
            // Outward volume flux through this face of the control volume.
            double flux = 0.0;
            bool real_neighbour = nb >= 0 && nb < n_a;
            bool dirichlet_ghost = false;
            if (a == c) {
              flux = real_neighbour ? 0.5 * s * (phi_p + phi[id_nb]) * area : s * phi_p * area;
            } else {
              const auto& ua = u_[as];
              std::array<int, 3> m = idx;
              m[as] = idx[as] + (s > 0 ? 1 : 0);
              double sum = 0.0;
              const int ic = idx[cs];
              if (ic - 1 >= 0) {
                m[cs] = ic - 1;
                sum += ua[index(a, m[0], m[1], m[2])] * (axis_c.face(ic) - axis_c.centre(ic - 1));
              }
              if (ic < grid_.n(c)) {
                m[cs] = ic;
                sum += ua[index(a, m[0], m[1], m[2])] * (axis_c.centre(ic) - axis_c.face(ic));
              }
              flux = s * sum * w[static_cast<std::size_t>(b3)];
              if (!real_neighbour) {
                dirichlet_ghost =
                    ghost_mode_[cs][static_cast<std::size_t>(box_face_index(a, s > 0))] ==
                    GhostMode::dirichlet;
              }
            }
            double diffusion = 0.0;
            double phi_high = 0.0;
            bool high_order = false;
            const auto link_index = static_cast<std::size_t>(std::min(idx[as], nb) + 1);
            if (has_walls && (wall_links_[cs][id] >> link) & 1U) {
              // No-slip face of a blocked body, half a cell away: one-sided wall flux
              // nu A u_P / (w/2), the same as at a no-slip box face (the neighbour holds 0).
              diffusion = nu_p * area * 2.0 / w[as];
            } else if (real_neighbour || dirichlet_ghost) {
              std::array<int, 3> nb_idx = idx;
              nb_idx[as] = nb;
              const double nu_f = real_neighbour ? 0.5 * (nu_p + node_viscosity(nb_idx)) : nu_p;
              diffusion = nu_f * area * inverse_distance[as][link_index];
              if (scheme != ConvectionScheme::upwind) {
                // Linear interpolation to the face (the ghost of a Dirichlet boundary sits on
                // the face itself, weight 1).
                const double lambda =
                    face_weight[as][s > 0 ? 1 : 0][static_cast<std::size_t>(idx[as] + 1)];
                const double phi_c = phi_p + lambda * (phi[id_nb] - phi_p);
                phi_high = phi_c;
                high_order = true;
                if (scheme == ConvectionScheme::tvd && real_neighbour) {
                  // Upwind-biased limited value: phi_U + psi(r) (phi_central - phi_U), r the
                  // ratio of the upstream to the local gradient (second order where smooth).
                  const bool out = flux > 0.0;
                  const int iu = out ? idx[as] : nb;
                  const int id_ = out ? nb : idx[as];
                  const int iuu = out ? idx[as] - s : nb + s;
                  if (iuu >= 0 && iuu < n_a) {
                    const auto upos = [&](int q) {
                      return static_cast<std::size_t>(static_cast<std::ptrdiff_t>(id) +
                                                      (q - idx[as]) * stride[as]);
                    };
                    const double fu = phi[upos(iu)], fd = phi[upos(id_)], fuu = phi[upos(iuu)];
                    const double xu = coord[as][static_cast<std::size_t>(iu + 1)];
                    const double xd = coord[as][static_cast<std::size_t>(id_ + 1)];
                    const double xuu = coord[as][static_cast<std::size_t>(iuu + 1)];
                    if (std::abs(fd - fu) > 1e-300) {
                      // r = ((fu - fuu) / (xu - xuu)) / ((fd - fu) / (xd - xu))
                      phi_high = fu + van_leer((fu - fuu) * (xd - xu), (fd - fu) * (xu - xuu)) *
                                          (phi_c - fu);
                    } else {
                      phi_high = fu;
                    }
                  }
                }
              }
            }
            const double a_nb = diffusion + std::max(-flux, 0.0);
            a_p += a_nb;
            net_outflow += flux;
            a_nb_[cs][static_cast<std::size_t>(link)][id] = a_nb;
            neighbours += a_nb * phi[id_nb];
            sum_nb += a_nb;
            if (high_order) {
              const double phi_up = flux > 0.0 ? phi_p : phi[id_nb];
              b -= flux * (phi_high - phi_up);
            }
          }
        }
        // Unrelaxed residual of the current field (neighbours and sum_nb summed in the face loop),
        // then under-relaxation (Patankar 1980 §4.2-4.3).
        // Upwind convection in conservative form gives a_P = sum a_nb + sum F (net outflow of
        // the control volume). The net outflow vanishes with continuity; while it is negative
        // during the iteration it would make a_P < sum a_nb, so it only counts when positive
        // (Patankar 1980 §5.2-5.3: keeps the equations diagonally dominant, same converged
        // solution).
        a_p = std::max(a_p + std::max(net_outflow, 0.0), 1e-30);
        residual_sum += std::abs(b + neighbours - a_p * phi_p);
        const double a_relaxed = a_p / alpha;
        a_p_[cs][id] = a_relaxed;
        source_[cs][id] = b + (a_relaxed - a_p) * phi_p;
        // SIMPLEC: the velocity correction neglects the neighbours' corrections consistently,
        // d = A / (a_P/alpha - sum a_nb); fall back to SIMPLE's A / (a_P/alpha) where the
        // difference is not safely positive (net inflow during the transient).
        const double denominator = std::max(a_relaxed - sum_nb, 0.1 * a_relaxed);
        d_[cs][id] = (volume / w[cs]) / denominator;
      }
    }
  }
  return residual_sum;
}

void FlowSolver::solve_momentum(int c) {
  const auto cs = static_cast<std::size_t>(c);
  const std::array<int, 3> n = nodes(c);
  const auto& pad = padded_[cs];
  const std::array<std::ptrdiff_t, 3> stride{1, pad[0],
                                             static_cast<std::ptrdiff_t>(pad[0]) * pad[1]};
  std::vector<double>& phi = u_[cs];
  const auto& a_p = a_p_[cs];
  const auto& a_nb = a_nb_[cs];
  const auto& src = source_[cs];
  const int sweeps = settings_.momentum_sweeps;
  // One thread team for all sweeps of the component (no fork per half-sweep). Fixed nodes need
  // no test: their equations are a_P = 1, a_nb = 0, source = the fixed value.
#pragma omp parallel if (parallel_)
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    for (int colour = 0; colour < 2; ++colour) {
      // Red-black ordering: nodes of one colour only see the other colour, so each half-sweep
      // is parallel and the result does not depend on the thread count.
#pragma omp for schedule(static)
      for (int k = 0; k < n[2]; ++k) {
        for (int j = 0; j < n[1]; ++j) {
          const int i0 = (j + k + colour) & 1;
          for (int i = i0; i < n[0]; i += 2) {
            const std::size_t id = index(c, i, j, k);
            const std::ptrdiff_t sid = static_cast<std::ptrdiff_t>(id);
            const double sum = a_nb[0][id] * phi[static_cast<std::size_t>(sid - stride[0])] +
                               a_nb[1][id] * phi[static_cast<std::size_t>(sid + stride[0])] +
                               a_nb[2][id] * phi[static_cast<std::size_t>(sid - stride[1])] +
                               a_nb[3][id] * phi[static_cast<std::size_t>(sid + stride[1])] +
                               a_nb[4][id] * phi[static_cast<std::size_t>(sid - stride[2])] +
                               a_nb[5][id] * phi[static_cast<std::size_t>(sid + stride[2])];
            phi[id] = (sum + src[id]) / a_p[id];
          }
        }
      }
    }
  }
}

int FlowSolver::solve_pressure_correction(double& continuity_sum, IterationProfile& profile) {
  const double t_start = omp_get_wtime();
  const int nx = grid_.n(0), ny = grid_.n(1), nz = grid_.n(2);
  const std::size_t cells = grid_.cells();
  // Face coefficients A d of the pressure-correction equation, per cell and face, read from the
  // staggered arrays: (M p')_P = sum_f A_f d_f (p'_P - p'_nb), p'_nb = 0 outside the domain
  // (pressure boundaries: p' = 0 there; walls and inlets have d = 0). Written straight into the
  // multigrid's fine level (low faces; the high face of a cell is its neighbour's low face).
  std::array<double*, 3> low{multigrid_.low(0).data(), multigrid_.low(1).data(),
                             multigrid_.low(2).data()};
  double* diag = multigrid_.diagonal().data();
  double* rhs = rhs_.data();
  std::array<std::size_t, 3> normal_stride{};  // stride of component a's array along a
  for (std::size_t a = 0; a < 3; ++a) {
    const auto& pad = padded_[a];
    normal_stride[a] = a == 0 ? 1
                       : a == 1
                           ? static_cast<std::size_t>(pad[0])
                           : static_cast<std::size_t>(pad[0]) * static_cast<std::size_t>(pad[1]);
  }
  const auto& wx = grid_.axes[0];
  const auto& wy = grid_.axes[1];
  const auto& wz = grid_.axes[2];
  double continuity = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : continuity) if (parallel_)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const std::size_t cell = cell_index(i, j, k);
        const std::array<int, 3> idx{i, j, k};
        const std::array<double, 3> area{wy.width(j) * wz.width(k), wx.width(i) * wz.width(k),
                                         wx.width(i) * wy.width(j)};
        double imbalance = 0.0;
        double dsum = 0.0;
        for (std::size_t a = 0; a < 3; ++a) {
          const int ia = static_cast<int>(a);
          const std::size_t lo = index(ia, i, j, k);
          const std::size_t hi = lo + normal_stride[a];
          imbalance += (u_[a][hi] - u_[a][lo]) * area[a];
          const double c_lo = solved_[a][lo] ? d_[a][lo] * area[a] : 0.0;
          const double c_hi = solved_[a][hi] ? d_[a][hi] * area[a] : 0.0;
          low[a][cell] = idx[a] > 0 ? c_lo : 0.0;
          dsum += c_lo + c_hi;
        }
        diag[cell] = dsum;
        rhs[cell] = dsum > 0.0 ? -imbalance : 0.0;
        continuity += std::abs(imbalance);
      }
    }
  }
  continuity_sum = continuity;
  if (!pressure_reference_) {
    // Closed box: the pressure is fixed only up to a constant; make the system consistent by
    // removing the mean imbalance (it vanishes as the boundary fluxes balance).
    double sum = 0.0;
    double count = 0.0;
    for (std::size_t cell = 0; cell < cells; ++cell) {
      if (diag[cell] > 0.0) {
        sum += rhs[cell];
        count += 1.0;
      }
    }
    const double mean = count > 0.0 ? sum / count : 0.0;
    for (std::size_t cell = 0; cell < cells; ++cell) {
      if (diag[cell] > 0.0) {
        rhs[cell] -= mean;
      }
    }
  }
  const double t_setup = omp_get_wtime();
  multigrid_.coarsen();
  const double t_built = omp_get_wtime();
  profile.pressure_assembly_s = t_setup - t_start;
  profile.multigrid_setup_s = t_built - t_setup;

  // Conjugate gradients preconditioned with one multigrid V-cycle (Saad, "Iterative Methods for
  // Sparse Linear Systems", 2nd ed., Alg. 9.1), the vector updates fused with the dot products
  // that follow them (one pass and one barrier each).
  std::vector<double>& x = cg_x_;
  std::vector<double>& r = cg_r_;
  std::vector<double>& z = cg_z_;
  std::vector<double>& q = cg_q_;
  std::vector<double>& dir = cg_dir_;
  double cycle_seconds = 0.0;
  auto precondition = [&]() {
    const double t_cycle = omp_get_wtime();
    multigrid_.apply(r, z);
    cycle_seconds += omp_get_wtime() - t_cycle;
  };
  double rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rr) if (parallel_)
  for (std::size_t id = 0; id < cells; ++id) {
    x[id] = 0.0;
    r[id] = rhs[id];
    rr += rhs[id] * rhs[id];
  }
  const double r0 = std::sqrt(rr);
  int iterations = 0;
  if (r0 > 0.0) {
    precondition();
    double rz = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rz) if (parallel_)
    for (std::size_t id = 0; id < cells; ++id) {
      dir[id] = z[id];
      rz += r[id] * z[id];
    }
    for (; iterations < settings_.pressure_max_iterations; ++iterations) {
      const double dq = multigrid_.multiply(dir, q);
      if (!(dq > 0.0)) {
        break;
      }
      const double alpha = rz / dq;
      rr = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rr) if (parallel_)
      for (std::size_t id = 0; id < cells; ++id) {
        x[id] += alpha * dir[id];
        r[id] -= alpha * q[id];
        rr += r[id] * r[id];
      }
      if (std::sqrt(rr) <= settings_.pressure_tolerance * r0) {
        ++iterations;
        break;
      }
      precondition();
      double rz_new = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : rz_new) if (parallel_)
      for (std::size_t id = 0; id < cells; ++id) {
        rz_new += r[id] * z[id];
      }
      const double beta = rz_new / rz;
      rz = rz_new;
#pragma omp parallel for schedule(static) if (parallel_)
      for (std::size_t id = 0; id < cells; ++id) {
        dir[id] = z[id] + beta * dir[id];
      }
    }
  }
  const double t_solved = omp_get_wtime();
  profile.multigrid_cycles_s = cycle_seconds;
  profile.cg_s = t_solved - t_built - cycle_seconds;

  // Pressure update and p' in the padded layout (ghosts stay 0: p' = 0 outside).
  const double alpha_p = settings_.pressure_relaxation;
#pragma omp parallel for schedule(static) if (parallel_)
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      const std::size_t row = index(3, 0, j, k);
      const std::size_t cell_row = cell_index(0, j, k);
      for (int i = 0; i < nx; ++i) {
        const double correction = x[cell_row + static_cast<std::size_t>(i)];
        p_correction_[row + static_cast<std::size_t>(i)] = correction;
        p_[row + static_cast<std::size_t>(i)] += alpha_p * correction;
      }
    }
  }
  if (!pressure_reference_) {
    double mean = 0.0;
    double count = 0.0;
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          if (diag[cell_index(i, j, k)] > 0.0) {
            mean += p_[index(3, i, j, k)];
            count += 1.0;
          }
        }
      }
    }
    if (count > 0.0) {
      mean /= count;
      for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < ny; ++j) {
          for (int i = 0; i < nx; ++i) {
            p_[index(3, i, j, k)] -= mean;
          }
        }
      }
    }
  }
  // Velocity corrections u' = d (p'_left - p'_right).
  const auto& pp = padded_[3];
  const std::array<std::size_t, 3> pstride{
      1, static_cast<std::size_t>(pp[0]),
      static_cast<std::size_t>(pp[0]) * static_cast<std::size_t>(pp[1])};
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const std::array<int, 3> n = nodes(c);
    const std::size_t st = pstride[cs];
#pragma omp parallel for schedule(static) if (parallel_)
    for (int k = 0; k < n[2]; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        for (int i = 0; i < n[0]; ++i) {
          const std::size_t id = index(c, i, j, k);
          if (!solved_[cs][id]) {
            continue;
          }
          std::array<int, 3> left{i, j, k};
          left[cs] -= 1;
          const std::size_t pl = index(3, left[0], left[1], left[2]);
          u_[cs][id] += d_[cs][id] * (p_correction_[pl] - p_correction_[pl + st]);
        }
      }
    }
  }
  profile.correction_s = omp_get_wtime() - t_solved;
  return iterations;
}

void FlowSolver::check_divergence() const {
  const double limit = settings_.divergence_speed_m_s;
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const std::array<int, 3> n = nodes(c);
    for (int k = 0; k < n[2]; ++k) {
      for (int j = 0; j < n[1]; ++j) {
        for (int i = 0; i < n[0]; ++i) {
          const double value = u_[cs][index(c, i, j, k)];
          if (!std::isfinite(value) || std::abs(value) > limit) {
            std::array<int, 3> cell{std::min(i, grid_.n(0) - 1), std::min(j, grid_.n(1) - 1),
                                    std::min(k, grid_.n(2) - 1)};
            const Eigen::Vector3d x = grid_.centre(cell[0], cell[1], cell[2]);
            throw DivergenceError(iteration_, cell, {x(0), x(1), x(2)}, std::abs(value), limit);
          }
        }
      }
    }
  }
}

Residuals FlowSolver::iterate() {
  ++iteration_;
  Residuals res;
  res.iteration = iteration_;
  std::array<double, 4> raw{};
  const double t0 = omp_get_wtime();
  for (int c = 0; c < 3; ++c) {
    const double t_assembly = omp_get_wtime();
    raw[static_cast<std::size_t>(c)] = assemble_momentum(c);
    const double t_sweeps = omp_get_wtime();
    solve_momentum(c);
    res.profile.momentum_assembly_s += t_sweeps - t_assembly;
    res.profile.momentum_sweeps_s += omp_get_wtime() - t_sweeps;
  }
  const double t1 = omp_get_wtime();
  double continuity = 0.0;
  res.pressure_iterations = solve_pressure_correction(continuity, res.profile);
  const double t2 = omp_get_wtime();
  res.momentum_seconds = t1 - t0;
  res.pressure_seconds = t2 - t1;
  raw[3] = continuity;
  update_ghosts();
  update_boundary_pressure();
  check_divergence();
  update_eddy_viscosity();
  res.profile.boundaries_s = omp_get_wtime() - t2;
  // Scaled residuals: each raw sum over the maximum of the first five iterations (the usual
  // normalisation of commercial SIMPLE codes, e.g. the Fluent user's guide §"Scaled Residuals").
  for (std::size_t q = 0; q < 4; ++q) {
    if (iteration_ <= 5) {
      residual_scale_[q] = std::max(residual_scale_[q], raw[q]);
    }
    const double scale = residual_scale_[q] > 0.0 ? residual_scale_[q] : 1.0;
    const double scaled = raw[q] > 0.0 ? raw[q] / scale : 0.0;
    if (q < 3) {
      res.momentum[q] = scaled;
    } else {
      res.continuity = scaled;
    }
  }
  history_.push_back(res);
  return res;
}

Residuals FlowSolver::run(int max_iterations, double tolerance,
                          const std::function<bool(const Residuals&)>& after_iteration) {
  Residuals last;
  for (int it = 0; it < max_iterations; ++it) {
    last = iterate();
    if (after_iteration && !after_iteration(last)) {
      break;
    }
    if (iteration_ > 5 && last.max() < tolerance) {
      break;
    }
  }
  return last;
}

Eigen::Vector3d FlowSolver::cell_velocity(int i, int j, int k) const {
  return {0.5 * (velocity(0, i, j, k) + velocity(0, i + 1, j, k)),
          0.5 * (velocity(1, i, j, k) + velocity(1, i, j + 1, k)),
          0.5 * (velocity(2, i, j, k) + velocity(2, i, j, k + 1))};
}

Eigen::Vector3d FlowSolver::velocity_at(const Eigen::Vector3d& point_m) const {
  Eigen::Vector3d result;
  for (int c = 0; c < 3; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    std::array<int, 3> lo{};
    std::array<double, 3> t{};
    const std::array<int, 3> n = nodes(c);
    for (int a = 0; a < 3; ++a) {
      const auto as = static_cast<std::size_t>(a);
      const auto& coord = coordinate_[cs][as];
      // Usable nodes: -1 .. n along a transverse axis (boundary faces), 0 .. n-1 along c.
      const int first = a == c ? 0 : -1;
      const int last = a == c ? n[as] - 1 : n[as];
      const auto begin = coord.begin() + (first + 1);
      const auto end = coord.begin() + (last + 2);
      const double x = std::clamp(point_m(a), *begin, *(end - 1));
      int i = static_cast<int>(std::upper_bound(begin, end, x) - coord.begin()) - 2;
      i = std::clamp(i, first, last - 1);
      const double x0 = coord[static_cast<std::size_t>(i + 1)];
      const double x1 = coord[static_cast<std::size_t>(i + 2)];
      lo[as] = i;
      t[as] = x1 > x0 ? (x - x0) / (x1 - x0) : 0.0;
    }
    double sum = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      double weight = 1.0;
      std::array<int, 3> idx{};
      for (int a = 0; a < 3; ++a) {
        const auto as = static_cast<std::size_t>(a);
        const int bit = (corner >> a) & 1;
        idx[as] = lo[as] + bit;
        weight *= bit ? t[as] : 1.0 - t[as];
      }
      sum += weight * velocity(c, idx[0], idx[1], idx[2]);
    }
    result(c) = sum;
  }
  return result;
}

std::vector<double> FlowSolver::state() const {
  std::vector<double> values;
  values.reserve(u_[0].size() + u_[1].size() + u_[2].size() + p_.size());
  for (const auto& u : u_) {
    values.insert(values.end(), u.begin(), u.end());
  }
  values.insert(values.end(), p_.begin(), p_.end());
  return values;
}

void FlowSolver::set_state(const std::vector<double>& values, std::int64_t iteration) {
  const std::size_t expected = u_[0].size() + u_[1].size() + u_[2].size() + p_.size();
  if (values.size() != expected) {
    throw FvInputError("", "state", std::to_string(values.size()) + " values",
                       std::to_string(expected) + " values for " + grid_.describe());
  }
  auto it = values.begin();
  for (auto& u : u_) {
    std::copy(it, it + static_cast<std::ptrdiff_t>(u.size()), u.begin());
    it += static_cast<std::ptrdiff_t>(u.size());
  }
  std::copy(it, values.end(), p_.begin());
  apply_fixed_values();
  update_ghosts();
  update_boundary_pressure();
  update_eddy_viscosity();
  iteration_ = iteration;
  history_.clear();
  residual_scale_.fill(0.0);
}

}  // namespace rotorcouple::fv
