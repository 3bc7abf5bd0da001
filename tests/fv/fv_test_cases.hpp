#pragma once
// Small flows with exact solutions for the finite-volume solver tests.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <numbers>

#include "solvers/fv/flow_solver.hpp"

namespace rotorcouple::fv::testing {

// Steady manufactured solution on the unit cube (Roache, "Code Verification by the Method of
// Manufactured Solutions", 2002): a divergence-free 3-D field whose normal component vanishes on
// the cube faces, u = A (sin kx cos ky cos kz, cos kx sin ky cos kz, -2 cos kx cos ky sin kz),
// k = pi, and p = P cos kx cos ky cos kz (kinematic). The body force per mass that makes it a
// solution is f = (u . grad) u + grad p - nu lap u, with lap u = -3 k^2 u.
struct ManufacturedFlow {
  double amplitude_m_s = 1.0;
  double pressure_m2_s2 = 0.5;
  double nu_m2_s = 0.1;
  double k = std::numbers::pi;

  Eigen::Vector3d velocity(const Eigen::Vector3d& x) const {
    const double sx = std::sin(k * x(0)), cx = std::cos(k * x(0));
    const double sy = std::sin(k * x(1)), cy = std::cos(k * x(1));
    const double sz = std::sin(k * x(2)), cz = std::cos(k * x(2));
    return amplitude_m_s * Eigen::Vector3d{sx * cy * cz, cx * sy * cz, -2.0 * cx * cy * sz};
  }
  double pressure(const Eigen::Vector3d& x) const {
    return pressure_m2_s2 * std::cos(k * x(0)) * std::cos(k * x(1)) * std::cos(k * x(2));
  }
  Eigen::Vector3d force_per_mass(const Eigen::Vector3d& x) const {
    const double sx = std::sin(k * x(0)), cx = std::cos(k * x(0));
    const double sy = std::sin(k * x(1)), cy = std::cos(k * x(1));
    const double sz = std::sin(k * x(2)), cz = std::cos(k * x(2));
    const double ak = amplitude_m_s * k;
    Eigen::Matrix3d grad;  // grad(c, a) = d u_c / d x_a
    grad << ak * cx * cy * cz, -ak * sx * sy * cz, -ak * sx * cy * sz,  //
        -ak * sx * sy * cz, ak * cx * cy * cz, -ak * cx * sy * sz,      //
        2.0 * ak * sx * cy * sz, 2.0 * ak * cx * sy * sz, -2.0 * ak * cx * cy * cz;
    const Eigen::Vector3d u = velocity(x);
    const double pk = pressure_m2_s2 * k;
    const Eigen::Vector3d grad_p{-pk * sx * cy * cz, -pk * cx * sy * cz, -pk * cx * cy * sz};
    return grad * u + grad_p + nu_m2_s * 3.0 * k * k * u;
  }
};

// Faces of a smoothly stretched axis on [0, 1]: x = xi + b sin(2 pi xi)/(2 pi), xi uniform, so
// the spacing varies by the factor (1 + b)/(1 - b) across the axis while the mapping stays
// smooth (second order survives; Ferziger & Peric §3.3.1).
inline Axis smoothly_stretched_unit_axis(int cells, double b) {
  std::vector<double> faces(static_cast<std::size_t>(cells) + 1);
  for (int i = 0; i <= cells; ++i) {
    const double xi = static_cast<double>(i) / cells;
    faces[static_cast<std::size_t>(i)] =
        xi + b * std::sin(2.0 * std::numbers::pi * xi) / (2.0 * std::numbers::pi);
  }
  faces.back() = 1.0;
  return Axis(faces, "test axis");
}

struct ManufacturedError {
  double velocity_rms = 0.0;
  std::int64_t iterations = 0;
  double residual = 0.0;
};

// Solves the manufactured flow on an n^3 grid (uniform or stretched) and returns the
// volume-weighted RMS velocity error over all velocity nodes.
inline ManufacturedError solve_manufactured(int n, bool stretched, ConvectionScheme scheme) {
  const ManufacturedFlow mms;
  Grid grid;
  for (auto& axis : grid.axes) {
    axis = stretched ? smoothly_stretched_unit_axis(n, 0.6) : Axis::uniform(0.0, 1.0, n);
  }
  FlowSettings settings;
  settings.density_kg_m3 = 1.0;
  settings.kinematic_viscosity_m2_s = mms.nu_m2_s;
  settings.convection = scheme;
  settings.momentum_sweeps = 3;
  settings.pressure_tolerance = 1e-4;
  std::array<Boundary, 6> walls;
  for (auto& wall : walls) {
    wall.type = BoundaryType::no_slip_wall;
    wall.profile = [mms](const Eigen::Vector3d& x) { return mms.velocity(x); };
  }
  FlowSolver solver(grid, settings, walls);
  for (int c = 0; c < 3; ++c) {
    const auto nodes = solver.nodes(c);
    for (int k = 0; k < nodes[2]; ++k) {
      for (int j = 0; j < nodes[1]; ++j) {
        for (int i = 0; i < nodes[0]; ++i) {
          const Eigen::Vector3d x{solver.node_coordinate(c, 0, i), solver.node_coordinate(c, 1, j),
                                  solver.node_coordinate(c, 2, k)};
          solver.body_force(c, i, j, k) = mms.force_per_mass(x)(c);
        }
      }
    }
  }
  const Residuals last = solver.run(4000, 1e-9);
  double sum = 0.0;
  double volume = 0.0;
  for (int c = 0; c < 3; ++c) {
    const auto nodes = solver.nodes(c);
    for (int k = 0; k < nodes[2]; ++k) {
      for (int j = 0; j < nodes[1]; ++j) {
        for (int i = 0; i < nodes[0]; ++i) {
          const Eigen::Vector3d x{solver.node_coordinate(c, 0, i), solver.node_coordinate(c, 1, j),
                                  solver.node_coordinate(c, 2, k)};
          const double dv = grid.volume(std::min(i, n - 1), std::min(j, n - 1), std::min(k, n - 1));
          const double e = solver.velocity(c, i, j, k) - mms.velocity(x)(c);
          sum += e * e * dv;
          volume += dv;
        }
      }
    }
  }
  return {std::sqrt(sum / volume), solver.iterations(), last.max()};
}

// Box faces of a plane channel along x between no-slip walls at z = 0 and z = H: open in x
// (pressure outlets at equal pressure, so only a body force drives the flow), slip walls in y.
inline std::array<Boundary, 6> channel_boundaries() {
  std::array<Boundary, 6> b;
  b[0].type = b[1].type = BoundaryType::pressure_outlet;
  b[2].type = b[3].type = BoundaryType::slip_wall;
  b[4].type = b[5].type = BoundaryType::no_slip_wall;
  return b;
}

// The same body force per volume at every node of velocity component c.
inline void set_uniform_body_force(FlowSolver& solver, int c, double force_N_m3) {
  const auto nodes = solver.nodes(c);
  for (int k = 0; k < nodes[2]; ++k)
    for (int j = 0; j < nodes[1]; ++j)
      for (int i = 0; i < nodes[0]; ++i)
        solver.body_force(c, i, j, k) = force_N_m3;
}

}  // namespace rotorcouple::fv::testing
