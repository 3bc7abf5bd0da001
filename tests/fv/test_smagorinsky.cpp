// The Smagorinsky eddy-viscosity option (FlowSettings::smagorinsky_constant) against the closed
// form of plane Poiseuille flow with a mixing-length viscosity.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "fv_test_cases.hpp"
#include "solvers/fv/flow_solver.hpp"

namespace rotorcouple::fv {
namespace {

// Channel between no-slip walls at z = 0 and z = H driven by a body force per mass g along x.
// With nu_t = (C_s Delta)^2 |S| and the mean shear du/dz the only strain, |S| = sqrt(2 S_ij
// S_ij) = |du/dz|, so nu_eff = nu + l^2 |du/dz|, l = C_s Delta (Prandtl's mixing length in
// Smagorinsky's form, Pope, "Turbulent Flows", 2000, eq. 13.128). The momentum balance
// integrated from the centreline, y = z - H/2,
//   nu_eff du/dy = -g y,
// gives for y > 0 the shear magnitude q = |du/dy| as the positive root of l^2 q^2 + nu q = g y,
//   q(y) = (sqrt(nu^2 + 4 l^2 g y) - nu) / (2 l^2),
// and, with u(H/2) = 0 and A(y) = nu^2 + 4 l^2 g y,
//   u(y) = [ (A(H/2)^(3/2) - A(|y|)^(3/2)) / (6 l^2 g) - nu (H/2 - |y|) ] / (2 l^2).
struct MixingLengthChannel {
  double height_m = 0.1;
  double nu_m2_s = 1e-4;
  double g_m_s2 = 0.5;
  double cs = 0.17;
  double delta_m = 0.02;  // filter width, held fixed under refinement (see below)

  double length_m() const { return cs * delta_m; }
  double exact(double z_m) const {
    const double l2 = length_m() * length_m();
    const double y = std::abs(z_m - 0.5 * height_m);
    const auto a32 = [&](double yy) {
      return std::pow(nu_m2_s * nu_m2_s + 4.0 * l2 * g_m_s2 * yy, 1.5);
    };
    return ((a32(0.5 * height_m) - a32(y)) / (6.0 * l2 * g_m_s2) - nu_m2_s * (0.5 * height_m - y)) /
           (2.0 * l2);
  }
  double laminar_centre_m_s() const { return g_m_s2 * height_m * height_m / (8.0 * nu_m2_s); }
};

struct SmagorinskyError {
  double max_error_m_s = 0.0;
  double u_centre_m_s = 0.0;
  double residual = 0.0;
  std::int64_t iterations = 0;
};

// The solver's filter width is the cube root of the cell volume. To converge to one continuous
// problem (fixed mixing length) the refinement across the channel (dz = H/n) is paired with
// cells of dx = dy = sqrt(Delta^3 / dz) along the homogeneous directions, where the flow does not
// vary and their size does not enter the discrete solution otherwise.
SmagorinskyError solve_mixing_length_channel(const MixingLengthChannel& ch, int n) {
  const double dz = ch.height_m / n;
  const double dx = std::sqrt(ch.delta_m * ch.delta_m * ch.delta_m / dz);
  Grid grid;
  grid.axes[0] = Axis::uniform(0.0, 2.0 * dx, 2);
  grid.axes[1] = Axis::uniform(0.0, dx, 1);
  grid.axes[2] = Axis::uniform(0.0, ch.height_m, n);
  FlowSettings settings;
  settings.density_kg_m3 = 1.0;
  settings.kinematic_viscosity_m2_s = ch.nu_m2_s;
  settings.smagorinsky_constant = ch.cs;
  // The converged flow is parallel, so convection vanishes and the scheme does not enter the
  // solution; first-order upwind converges in ~1000 iterations where the deferred correction
  // of tvd (9000 at 8 cells, cell Reynolds number 300 along x) or central (not in 20000)
  // converges slowly through the transient's small x-variations at the open ends.
  settings.convection = ConvectionScheme::upwind;
  settings.momentum_relaxation = 0.95;
  settings.momentum_sweeps = 8;
  FlowSolver solver(grid, settings, testing::channel_boundaries());
  testing::set_uniform_body_force(solver, 0, ch.g_m_s2);
  const auto nodes = solver.nodes(0);
  const Residuals last = solver.run(20000, 1e-9);
  SmagorinskyError e;
  e.residual = last.max();
  e.iterations = solver.iterations();
  for (int k = 0; k < n; ++k) {
    const double z = grid.axes[2].centre(k);
    for (int i = 0; i < nodes[0]; ++i) {
      e.max_error_m_s =
          std::max(e.max_error_m_s, std::abs(solver.velocity(0, i, 0, k) - ch.exact(z)));
    }
  }
  e.u_centre_m_s = 0.5 * (solver.velocity(0, 0, 0, n / 2 - 1) + solver.velocity(0, 0, 0, n / 2));
  return e;
}

// The eddy viscosity dominates (nu_t / nu = l^2 q / nu = 4.9 at the wall; the centreline
// velocity is 0.22 of the laminar one), and the discrete solution converges to the closed form
// at second order: measured max errors 5.36 %, 1.47 %, 0.41 % of the centreline velocity at 8,
// 16, 32 cells (observed order 1.87, 1.86). The error ratio per halving is asserted >= 3.5 (an
// order >= 1.8: the one-sided gradient of |S| in the wall cells and the kink of |du/dz| at the
// centreline are local O(dz) errors of the viscosity that reach u at O(dz^2), slightly
// pre-asymptotic on these grids).
TEST(FvSmagorinsky, MixingLengthChannelConvergesToClosedForm) {
  const MixingLengthChannel ch;
  const SmagorinskyError coarse = solve_mixing_length_channel(ch, 8);
  const SmagorinskyError medium = solve_mixing_length_channel(ch, 16);
  const SmagorinskyError fine = solve_mixing_length_channel(ch, 32);
  for (const auto* e : {&coarse, &medium, &fine}) {
    ASSERT_LT(e->residual, 1e-9) << "after " << e->iterations << " iterations";
  }
  const double u_centre = ch.exact(0.5 * ch.height_m);
  const double order_1 = std::log2(coarse.max_error_m_s / medium.max_error_m_s);
  const double order_2 = std::log2(medium.max_error_m_s / fine.max_error_m_s);
  RecordProperty("errors_over_u_centre", std::to_string(coarse.max_error_m_s / u_centre) + " " +
                                             std::to_string(medium.max_error_m_s / u_centre) + " " +
                                             std::to_string(fine.max_error_m_s / u_centre));
  RecordProperty("observed_order", std::to_string(order_1) + " " + std::to_string(order_2));
  RecordProperty("iterations", std::to_string(coarse.iterations) + " " +
                                   std::to_string(medium.iterations) + " " +
                                   std::to_string(fine.iterations));
  // The option must change the flow at all: the closed form is far from the laminar parabola.
  EXPECT_LT(u_centre, 0.3 * ch.laminar_centre_m_s());
  EXPECT_GE(coarse.max_error_m_s / medium.max_error_m_s, 3.5);
  EXPECT_GE(medium.max_error_m_s / fine.max_error_m_s, 3.5);
  // 32 cells across: within 0.5 % of the centreline velocity everywhere.
  EXPECT_LT(fine.max_error_m_s, 5e-3 * u_centre);
}

}  // namespace
}  // namespace rotorcouple::fv
