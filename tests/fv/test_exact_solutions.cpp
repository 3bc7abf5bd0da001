// Exact-solution checks of the finite-volume solver: plane Poiseuille flow driven by a body
// force, and second-order convergence of a 3-D manufactured solution on uniform and stretched
// grids.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fv_test_cases.hpp"
#include "solvers/fv/flow_solver.hpp"

namespace rotorcouple::fv {
namespace {

// Plane Poiseuille flow between no-slip walls at z = 0 and z = H, driven by a body force per
// mass g along x, open (pressure outlets at equal pressure) in x and slip walls in y:
// u(z) = g z (H - z)/(2 nu) (White, "Viscous Fluid Flow", 3rd ed., eq. 3-44 with the pressure
// gradient replaced by the body force). The second-order scheme differentiates a parabola exactly
// in the interior; at the wall the half-cell one-sided flux is exact only for the wall shear, so
// the discrete solution is the analytic one shifted by the constant c dz^2/4, c = g/(2 nu). The
// test checks that shift to round-off: it confirms the assembly, the wall treatment and the
// pressure boundaries together.
TEST(FvExactSolutions, PoiseuilleChannelWithBodyForce) {
  const double height = 0.1, nu = 1e-3, g = 0.02, rho = 1.2;
  const int nz = 16;
  Grid grid;
  grid.axes[0] = Axis::uniform(0.0, 0.2, 4);
  grid.axes[1] = Axis::uniform(0.0, 0.1, 2);
  grid.axes[2] = Axis::uniform(0.0, height, nz);
  FlowSettings settings;
  settings.density_kg_m3 = rho;
  settings.kinematic_viscosity_m2_s = nu;
  settings.momentum_sweeps = 4;
  FlowSolver solver(grid, settings, testing::channel_boundaries());
  testing::set_uniform_body_force(solver, 0, rho * g);
  const auto nodes = solver.nodes(0);
  const Residuals last = solver.run(20000, 1e-12);
  RecordProperty("iterations", std::to_string(solver.iterations()));
  ASSERT_LT(last.max(), 1e-12) << "after " << solver.iterations() << " iterations";
  const double c = g / (2.0 * nu);
  const double dz = height / nz;
  const double u_max = c * height * height / 4.0;
  for (int k = 0; k < nz; ++k) {
    const double z = grid.axes[2].centre(k);
    const double exact = c * z * (height - z);
    for (int i = 0; i < nodes[0]; ++i) {
      EXPECT_NEAR(solver.velocity(0, i, 0, k), exact + c * dz * dz / 4.0, 1e-9 * u_max)
          << "k = " << k << ", i = " << i;
    }
  }
  for (int k = 0; k < grid.n(2); ++k) {
    EXPECT_NEAR(solver.pressure_Pa(1, 0, k), 0.0, 1e-9 * rho * u_max * u_max);
    EXPECT_NEAR(solver.velocity(2, 1, 0, k), 0.0, 1e-9 * u_max);
  }
}

// Second order: halving the spacing must divide the RMS velocity error by about four. The
// threshold 3.5 allows the pre-asymptotic part of the error on these coarse grids (an observed
// order >= 1.8).
TEST(FvExactSolutions, ManufacturedSolutionConvergesAtSecondOrderOnUniformGrid) {
  const auto coarse = testing::solve_manufactured(8, false, ConvectionScheme::central);
  const auto fine = testing::solve_manufactured(16, false, ConvectionScheme::central);
  ASSERT_LT(coarse.residual, 1e-9);
  ASSERT_LT(fine.residual, 1e-9);
  const double ratio = coarse.velocity_rms / fine.velocity_rms;
  RecordProperty("error_ratio", std::to_string(ratio));
  RecordProperty("errors",
                 std::to_string(coarse.velocity_rms) + " -> " + std::to_string(fine.velocity_rms));
  EXPECT_GE(ratio, 3.5) << "errors " << coarse.velocity_rms << " -> " << fine.velocity_rms;
  EXPECT_LT(fine.velocity_rms, 0.01);  // 1 % of the amplitude at 16 cells per wavelength/2
}

TEST(FvExactSolutions, ManufacturedSolutionConvergesAtSecondOrderOnStretchedGrid) {
  const auto coarse = testing::solve_manufactured(8, true, ConvectionScheme::central);
  const auto fine = testing::solve_manufactured(16, true, ConvectionScheme::central);
  ASSERT_LT(coarse.residual, 1e-9);
  ASSERT_LT(fine.residual, 1e-9);
  const double ratio = coarse.velocity_rms / fine.velocity_rms;
  RecordProperty("error_ratio", std::to_string(ratio));
  RecordProperty("errors",
                 std::to_string(coarse.velocity_rms) + " -> " + std::to_string(fine.velocity_rms));
  EXPECT_GE(ratio, 3.5) << "errors " << coarse.velocity_rms << " -> " << fine.velocity_rms;
}

}  // namespace
}  // namespace rotorcouple::fv
