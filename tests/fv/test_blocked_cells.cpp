// Blocked cells (solid bodies, FlowSolver's SolidMask) against exact solutions: plane Poiseuille
// flow in a channel whose walls are layers of blocked cells instead of the box faces.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "solvers/fv/flow_solver.hpp"
#include "solvers/fv/fv_error.hpp"
#include "solvers/fv/solid_body.hpp"

namespace rotorcouple::fv {
namespace {

// A body-force-driven channel: flow along axis `flow`, walls normal to axis `across` made of
// `layers` blocked cells on each side of `fluid_cells` open cells, periodic-like (pressure
// outlets at equal pressure) along `flow`, slip walls along the third axis. The box faces
// normal to `across` are slip walls: only the blocked cells hold the fluid.
struct BlockedChannel {
  int flow = 0;
  int across = 2;
  int fluid_cells = 16;
  int layers = 2;
  double height_m = 0.1;  // between the blocked faces
  double nu_m2_s = 1e-3;
  double g_m_s2 = 0.02;  // body force per mass along `flow`
  double rho_kg_m3 = 1.2;

  double dz() const { return height_m / fluid_cells; }
};

FlowSolver make_blocked_channel(const BlockedChannel& ch) {
  const int third = 3 - ch.flow - ch.across;
  const double dz = ch.dz();
  Grid grid;
  grid.axes[static_cast<std::size_t>(ch.flow)] = Axis::uniform(0.0, 0.2, 4);
  grid.axes[static_cast<std::size_t>(third)] = Axis::uniform(0.0, 0.1, 2);
  const int n_across = ch.fluid_cells + 2 * ch.layers;
  grid.axes[static_cast<std::size_t>(ch.across)] =
      Axis::uniform(-ch.layers * dz, ch.height_m + ch.layers * dz, n_across);
  SolidMask solid(grid.cells(), 0);
  for (int k = 0; k < grid.n(2); ++k) {
    for (int j = 0; j < grid.n(1); ++j) {
      for (int i = 0; i < grid.n(0); ++i) {
        const std::array<int, 3> idx{i, j, k};
        const int q = idx[static_cast<std::size_t>(ch.across)];
        if (q < ch.layers || q >= ch.layers + ch.fluid_cells) {
          solid[(static_cast<std::size_t>(k) * static_cast<std::size_t>(grid.n(1)) +
                 static_cast<std::size_t>(j)) *
                    static_cast<std::size_t>(grid.n(0)) +
                static_cast<std::size_t>(i)] = 1;
        }
      }
    }
  }
  FlowSettings settings;
  settings.density_kg_m3 = ch.rho_kg_m3;
  settings.kinematic_viscosity_m2_s = ch.nu_m2_s;
  settings.momentum_sweeps = 4;
  std::array<Boundary, 6> b;
  for (int a = 0; a < 3; ++a) {
    const BoundaryType type =
        a == ch.flow ? BoundaryType::pressure_outlet : BoundaryType::slip_wall;
    b[static_cast<std::size_t>(box_face_index(a, false))].type = type;
    b[static_cast<std::size_t>(box_face_index(a, true))].type = type;
  }
  FlowSolver solver(std::move(grid), settings, b, solid);
  // The body force acts everywhere, also in the blocked cells: they must hold it.
  const auto nodes = solver.nodes(ch.flow);
  for (int k = 0; k < nodes[2]; ++k) {
    for (int j = 0; j < nodes[1]; ++j) {
      for (int i = 0; i < nodes[0]; ++i) {
        solver.body_force(ch.flow, i, j, k) = ch.rho_kg_m3 * ch.g_m_s2;
      }
    }
  }
  return solver;
}

// The exact profile between the blocked faces at z = 0 and H is u(z) = c z (H - z), c = g/(2 nu)
// (White, "Viscous Fluid Flow", 3rd ed., eq. 3-44 with the body force for the pressure
// gradient). The second-order scheme is exact for a parabola in the interior; the no-slip flux
// through the body face, half a cell from the first node, is one-sided, which shifts the whole
// discrete profile by the constant c dz^2/4 (the same as at a no-slip box face,
// FvExactSolutions.PoiseuilleChannelWithBodyForce). So the discrete solution is
// c z (H - z) + c dz^2/4 to the solver's round-off (1e-9 of u_max after a 1e-12 residual drop).
// Placing the wall at the centres of the first blocked cells instead (the zero node inside the
// body used as a neighbour at a full cell's distance: the code before this test) widens the
// channel by one cell: c (z + dz/2)(H + dz/2 - z), measured 2 dz/H u_max = 12.5 % of u_max off
// everywhere at 16 cells.
void check_blocked_channel(const BlockedChannel& ch) {
  FlowSolver solver = make_blocked_channel(ch);
  const Residuals last = solver.run(40000, 1e-12);
  ::testing::Test::RecordProperty("iterations", std::to_string(solver.iterations()));
  ASSERT_LT(last.max(), 1e-12) << "after " << solver.iterations() << " iterations";
  const Grid& grid = solver.grid();
  const double c = ch.g_m_s2 / (2.0 * ch.nu_m2_s);
  const double dz = ch.dz();
  const double u_max = c * ch.height_m * ch.height_m / 4.0;
  const auto nodes = solver.nodes(ch.flow);
  const Axis& across = grid.axes[static_cast<std::size_t>(ch.across)];
  const int third = 3 - ch.flow - ch.across;
  // Volume flux per unit width through every flow-normal plane of nodes (third index 0).
  std::vector<double> flux(static_cast<std::size_t>(nodes[static_cast<std::size_t>(ch.flow)]), 0.0);
  for (int k = 0; k < nodes[2]; ++k) {
    for (int j = 0; j < nodes[1]; ++j) {
      for (int i = 0; i < nodes[0]; ++i) {
        const std::array<int, 3> idx{i, j, k};
        const double u = solver.velocity(ch.flow, i, j, k);
        if (solver.on_blocked_face(ch.flow, i, j, k)) {
          // Faces of blocked cells carry no velocity, whatever the body force there.
          EXPECT_EQ(u, 0.0) << "blocked node " << i << ", " << j << ", " << k;
          continue;
        }
        const double z = across.centre(idx[static_cast<std::size_t>(ch.across)]);
        EXPECT_NEAR(u, c * z * (ch.height_m - z) + c * dz * dz / 4.0, 1e-9 * u_max)
            << "node " << i << ", " << j << ", " << k;
        if (idx[static_cast<std::size_t>(third)] == 0) {
          flux[static_cast<std::size_t>(idx[static_cast<std::size_t>(ch.flow)])] += u * dz;
        }
      }
    }
  }
  // Mass: the cross-channel velocity vanishes everywhere (no flux into or out of the bodies)
  // and the flux through every plane is the midpoint sum of the shifted parabola,
  // c H^3/6 + c dz^2 H/12 (midpoint rule of a parabola) + c dz^2 H/4 (the shift).
  const auto cross_nodes = solver.nodes(ch.across);
  for (int k = 0; k < cross_nodes[2]; ++k) {
    for (int j = 0; j < cross_nodes[1]; ++j) {
      for (int i = 0; i < cross_nodes[0]; ++i) {
        EXPECT_NEAR(solver.velocity(ch.across, i, j, k), 0.0, 1e-9 * u_max);
      }
    }
  }
  const double h = ch.height_m;
  const double expected_flux = c * h * h * h / 6.0 + c * dz * dz * h / 3.0;
  for (std::size_t q = 0; q < flux.size(); ++q) {
    EXPECT_NEAR(flux[q], expected_flux, 1e-9 * u_max * h) << "plane " << q;
  }
}

TEST(FvBlockedCells, PoiseuilleBetweenBlockedLayersNormalToZ) {
  check_blocked_channel(BlockedChannel{});
}

TEST(FvBlockedCells, PoiseuilleBetweenBlockedLayersNormalToY) {
  BlockedChannel ch;
  ch.across = 1;
  check_blocked_channel(ch);
}

TEST(FvBlockedCells, PoiseuilleAlongZBetweenBlockedLayersNormalToX) {
  BlockedChannel ch;
  ch.flow = 2;
  ch.across = 0;
  ch.layers = 1;
  check_blocked_channel(ch);
}

// solid_mask blocks exactly the cells whose centres lie inside a body (a sphere and a box on a
// unit grid of 10^3 cells: the centres (i + 0.5) h), and names a body that blocks nothing.
TEST(FvSolidBodies, MaskBlocksTheCellCentresInsideAndNamesABodyThatBlocksNothing) {
  Grid grid;
  for (auto& axis : grid.axes)
    axis = Axis::uniform(0.0, 1.0, 10);
  // Sphere about a cell corner with radius 0.1: the 8 cells around (0.5, 0.5, 0.5) have centres
  // at distance sqrt(3) 0.05 = 0.087; the next ones at 0.166. Box [0.04, 0.26] x [0.04, 0.16] x
  // [0.74, 0.96]: centres 0.05, 0.15, 0.25 (3) x 0.05, 0.15 (2) x 0.75, 0.85, 0.95 (3) = 18
  // cells.
  const std::vector<SolidBody> bodies{
      SolidSphere{Eigen::Vector3d(0.5, 0.5, 0.5), 0.1},
      SolidBox{Eigen::Vector3d(0.04, 0.04, 0.74), Eigen::Vector3d(0.26, 0.16, 0.96)}};
  const SolidMask mask = solid_mask(grid, bodies);
  ASSERT_EQ(mask.size(), grid.cells());
  std::size_t blocked = 0;
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 10; ++i) {
        const bool inside =
            contains(bodies[0], grid.centre(i, j, k)) || contains(bodies[1], grid.centre(i, j, k));
        EXPECT_EQ(mask[static_cast<std::size_t>((k * 10 + j) * 10 + i)] != 0, inside);
        blocked += inside ? 1U : 0U;
      }
    }
  }
  EXPECT_EQ(blocked, 8U + 18U);
  EXPECT_TRUE(solid_mask(grid, {}).empty());
  try {
    // Between cell centres: inside the domain but smaller than the cells.
    solid_mask(grid, {bodies[0], SolidSphere{Eigen::Vector3d(0.1, 0.1, 0.1), 0.04}}, "bodies");
    ADD_FAILURE() << "a sphere between cell centres was accepted";
  } catch (const FvInputError& e) {
    EXPECT_EQ(e.location(), "bodies[1]");
    EXPECT_NE(e.value().find("sphere"), std::string::npos) << e.value();
  }
  EXPECT_THROW(
      solid_mask(grid, {SolidBox{Eigen::Vector3d(0.5, 0.1, 0.1), Eigen::Vector3d(0.4, 0.9, 0.9)}}),
      FvInputError);
  // An ellipsoid about the cell centre (0.55, 0.45, 0.25) with semi-axes (0.21, 0.11, 0.05): on
  // the row y = 0.45 the centres 0.35 .. 0.75 ((0.2/0.21)^2 = 0.91 <= 1), on y = 0.35 and 0.55
  // ((0.1/0.11)^2 = 0.83) only x = 0.55 (0.83 + (0.1/0.21)^2 = 1.05 > 1), one layer in z: 7.
  const SolidMask ellipsoid = solid_mask(
      grid, {SolidEllipsoid{Eigen::Vector3d(0.55, 0.45, 0.25), Eigen::Vector3d(0.21, 0.11, 0.05)}});
  EXPECT_EQ(std::count(ellipsoid.begin(), ellipsoid.end(), 1), 7);
  EXPECT_THROW(solid_mask(grid, {SolidEllipsoid{Eigen::Vector3d(0.5, 0.5, 0.5),
                                                Eigen::Vector3d(0.2, 0.0, 0.2)}}),
               FvInputError);
}

}  // namespace
}  // namespace rotorcouple::fv
