// Grid refinement (solvers/lbm/refinement.hpp) on longer runs (label slow): the shear wave's
// convergence over three resolutions, a fine box over most of the domain against a uniform fine
// lattice, and a uniformly loaded hover disk in a refined box against the uniform fine box
// (issue 16: within 1 % of the mean inflow ratio). Figures are printed for docs/lbm.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "solvers/lbm/actuator_disk_flow.hpp"
#include "solvers/lbm/refinement.hpp"
#include "tests/lbm/disk_test_support.hpp"

namespace rotorcouple::lbm {
namespace {

// Decaying shear wave u_x = U sin(k y) exp(-nu k^2 t) in a periodic box of L^3 level-0 cells
// (an exact Navier-Stokes solution, u . grad u = 0), tau 0.8 on level 0, diffusive scaling
// (U ~ 1/L), run for half its decay time.
struct ShearWave {
  int L = 16;
  double tau = 0.8;
  double U = 0.02;
  double k() const { return 2.0 * std::numbers::pi / L; }
  double nu() const { return (tau - 0.5) / 3.0; }
  double exact(double y0, double t0) const {
    return U * std::sin(k() * y0) * std::exp(-nu() * k() * k() * t0);
  }
  int steps() const { return static_cast<int>(std::lround(std::log(2.0) / (nu() * k() * k()))); }
};

RefinedConfig shear_config(const ShearWave& sw, std::vector<CellBox> boxes) {
  RefinedConfig c;
  c.coarse.size = {sw.L, sw.L, sw.L};
  c.coarse.relaxation_time = sw.tau;
  c.coarse.threads = 1;
  c.boxes = std::move(boxes);
  return c;
}

// u_x of every fluid cell of level `level` after sw.steps(), and the relative L2 error of all
// levels (volume-weighted) against the exact solution.
struct ShearResult {
  double l2_error = 0.0;
  std::vector<double> finest_ux;
};

ShearResult run_shear(const ShearWave& sw, std::vector<CellBox> boxes) {
  RefinedLattice lattice(shear_config(sw, std::move(boxes)));
  lattice.initialize([&](const Vec3& p) { return FlowSample{1.0, {sw.exact(p[1], 0.0), 0, 0}}; });
  lattice.step(sw.steps());
  ShearResult r;
  double err2 = 0.0, ref2 = 0.0, volume = 1.0;
  for (int l = 0; l < lattice.levels(); ++l) {
    const Solver& s = lattice.level(l);
    const GridSize& n = s.config().size;
    for (int z = 0; z < n.nz; ++z)
      for (int y = 0; y < n.ny; ++y)
        for (int x = 0; x < n.nx; ++x) {
          if (!s.is_fluid({x, y, z})) continue;
          const double exact = sw.exact(lattice.coarse_coordinates(l, {x, y, z})[1], sw.steps());
          const double u = s.cell_state({x, y, z}).velocity[0];
          err2 += volume * (u - exact) * (u - exact);
          ref2 += volume * exact * exact;
          if (l == lattice.levels() - 1) r.finest_ux.push_back(u);
        }
    volume /= 8.0;
  }
  r.l2_error = std::sqrt(err2 / ref2);
  return r;
}

TEST(LbmRefinementPhysics, ShearWaveConvergesOverThreeResolutions) {
  // Fine box over the middle half in x and y and 3/8 in z (refinement.hpp: the unrescaled
  // explosion is first order in the interface layer). Printed for docs/lbm.md; asserted: the
  // finest pair converges at least at first order (ratio >= 2 less 10 % for the asymptotic
  // range not being reached: 1.8) and the uniform lattice at second order (>= 3.5).
  std::vector<double> refined, uniform;
  for (int L : {16, 32, 64}) {
    const ShearWave sw{L, 0.8, 0.02 * 16.0 / L};
    refined.push_back(
        run_shear(sw, {{{L / 4, L / 4, L / 4}, {3 * L / 4, 3 * L / 4, 5 * L / 8}}}).l2_error);
    uniform.push_back(run_shear(sw, {}).l2_error);
  }
  std::printf(
      "shear wave L2 error refined %.3e %.3e %.3e (ratios %.2f %.2f), uniform %.3e %.3e "
      "%.3e (ratios %.2f %.2f)\n",
      refined[0], refined[1], refined[2], refined[0] / refined[1], refined[1] / refined[2],
      uniform[0], uniform[1], uniform[2], uniform[0] / uniform[1], uniform[1] / uniform[2]);
  EXPECT_GE(refined[1] / refined[2], 1.8);
  EXPECT_GE(uniform[1] / uniform[2], 3.5);
}

TEST(LbmRefinementPhysics, FineBoxOverMostOfTheBoxApproachesTheUniformFineLattice) {
  // Level-0 32^3 with the fine box over cells 2..30 on every axis (67 % of the volume, the
  // largest box the two-cell margin allows) against the uniform coarse 32^3 and the uniform
  // fine 64^3 lattice (tau_1, twice the steps), all compared as cell averages on the level-0
  // cells of the fine box. Measured (printed, docs/lbm.md "Grid refinement"): the largest
  // difference of u_x to the uniform fine lattice, in units of U, over the whole fine box and
  // over its interior (4 level-0 cells or more from the interface), for the refined and the
  // uniform coarse lattice. The unrescaled explosion's stress error at the interface
  // (refinement.hpp) makes the refined lattice differ from the uniform fine one by about 1 % of
  // U, more than the uniform coarse lattice does (0.08 %): at tau_0 = 0.8 and a smooth wave the
  // coarse lattice is already very accurate, and what refinement adds here is the interface
  // error. Asserted: that difference stays below 2 % of U everywhere in the box (the shear wave
  // test bounds its order).
  const ShearWave sw{32, 0.8, 0.01};
  RefinedLattice refined(shear_config(sw, {{{2, 2, 2}, {30, 30, 30}}}));
  RefinedLattice coarse(shear_config(sw, {}));
  for (RefinedLattice* r : {&refined, &coarse}) {
    r->initialize([&](const Vec3& p) { return FlowSample{1.0, {sw.exact(p[1], 0.0), 0, 0}}; });
    r->step(sw.steps());
  }
  SolverConfig fc;
  fc.size = {64, 64, 64};
  fc.relaxation_time = RefinedLattice::relaxation_time(sw.tau, 1);
  fc.threads = 1;
  auto fine = Solver::create(fc);
  // Fine cell c has its centre at c / 2 - 1/4 in level-0 coordinates.
  fine->initialize([&](const CellIndex& c) {
    return FlowSample{1.0, {sw.exact(0.5 * c[1] - 0.25, 0.0), 0.0, 0.0}};
  });
  fine->step(2 * sw.steps());
  double d_refined = 0.0, d_coarse = 0.0, d_refined_inside = 0.0, d_coarse_inside = 0.0;
  for (int z = 2; z < 30; ++z)
    for (int y = 2; y < 30; ++y)
      for (int x = 2; x < 30; ++x) {
        double avg = 0.0;
        for (int o = 0; o < 8; ++o)
          avg += 0.125 *
                 fine->cell_state({2 * x + (o & 1), 2 * y + ((o >> 1) & 1), 2 * z + ((o >> 2) & 1)})
                     .velocity[0];
        const Vec3 p{double(x), double(y), double(z)};  // the mean of the 8 fine cells
        const double dr = std::abs(refined.sample(p).velocity[0] - avg);
        const double dc = std::abs(coarse.sample(p).velocity[0] - avg);
        d_refined = std::max(d_refined, dr);
        d_coarse = std::max(d_coarse, dc);
        const bool inside = std::min({x, y, z}) >= 6 && std::max({x, y, z}) < 26;
        if (inside) d_refined_inside = std::max(d_refined_inside, dr);
        if (inside) d_coarse_inside = std::max(d_coarse_inside, dc);
      }
  std::printf(
      "fine box over 67 %% of 32^3: max |u - u_uniform_fine| in the box: refined %.3e U, "
      "uniform coarse %.3e U; 4 cells or more inside: refined %.3e U, uniform coarse "
      "%.3e U\n",
      d_refined / sw.U, d_coarse / sw.U, d_refined_inside / sw.U, d_coarse_inside / sw.U);
  EXPECT_LT(d_refined, 0.02 * sw.U);
}

// Uniformly loaded hover disk (the set-up of test_actuator_disk_physics.cpp: R = 1 m,
// Omega R = 100 m/s, v_h = 5 m/s, tau 0.505 at 16 cells per radius, C_s 0.1, 5 x 5 x 8 R,
// steady tolerance 1e-3).
// `levels` refinement levels over region_R x R around the hub; level 0 has 16 / 2^levels
// cells per radius, so the disk always sits on 16 cells per radius. The sponges keep their
// physical thickness (1 R) and damping per unit time (strength 1 - 0.8^(2^levels) per level-0
// step for 0.2 per fine step).
DiskFlowRun hover_run(int levels, const Eigen::Vector3d& region_R, double& wall_s,
                      double& inflow_ratio) {
  const airloads::RotorGeometry g = test::rectangular_rotor(1.0, 4, 0.08, 0.05);
  const airloads::DiskGrid grid = airloads::DiskGrid::uniform(0.05, 1.0, 20, 24);
  const double area = airloads::annulus_area(grid);
  const double T = 2.0 * 1.225 * area * 5.0 * 5.0;
  DiskFlowSettings s;
  s.cells_per_radius = 16 >> levels;
  s.domain_R = Eigen::Vector3d(5.0, 5.0, 8.0);
  // The same physical viscosity as the uniform box's tau = 0.505 at 16 cells per radius: the
  // lattice viscosity halves with the cell size under acoustic scaling, so level 0 takes
  // tau - 1/2 = 0.005 / 2^levels and the disk's level again 0.505.
  s.relaxation_time = 0.5 + 0.005 / (1 << levels);
  s.steady_tolerance = 1e-3;
  s.max_steps = 4000 >> levels;
  s.sponge_cells = s.cells_per_radius;
  s.sponge_strength = 1.0 - std::pow(0.8, 1 << levels);
  s.threads = 1;
  s.refinement.levels = levels;
  s.refinement.region_R = region_R;
  ActuatorDiskFlow flow(s, test::sea_level(), {g}, {T});
  const auto t0 = std::chrono::steady_clock::now();
  const DiskFlowRun run =
      flow.run({test::disk_state(g, grid, 100.0, T)}, DiskLoadMode::uniform_thrust);
  wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  inflow_ratio = run.rotors[0].inflow_ratio_mean;
  std::printf(
      "[hover, %d refinement levels] %s\n  %lld level-0 steps, %.1f s wall, %.1f MLUPS "
      "(real cell updates), %.0f cell updates per level-0 step, mean inflow %.4f m/s "
      "(momentum theory 5 m/s)\n",
      levels, run.message.c_str(), static_cast<long long>(run.steps), wall_s, run.mlups,
      flow.lattice().cell_updates_per_step(), inflow_ratio * 100.0);
  return run;
}

TEST(LbmRefinementPhysics, RefinedHoverDiskAgreesWithTheUniformFineBox) {
  // Issue 16's criterion: the mean inflow ratio of the refined box within 1 % of the uniform
  // box at the disk's resolution (16 cells per radius), fine region 2.5 x 2.5 x 1.5 R (the
  // interface 0.25 R outside the tip and 0.75 R below the disk). Measured (docs/lbm.md "Grid
  // refinement"): +0.10 %, the same with a 3 x 3 x 2 R region. With tau = 0.505 on level 0
  // (twice the physical viscosity on both levels) it was +1.00 %: the viscosity, not the
  // interface, made that difference.
  double wall_uniform = 0.0, wall_refined = 0.0, lambda_uniform = 0.0, lambda_refined = 0.0;
  const Eigen::Vector3d region(2.5, 2.5, 1.5);
  const DiskFlowRun uniform = hover_run(0, region, wall_uniform, lambda_uniform);
  const DiskFlowRun refined = hover_run(1, region, wall_refined, lambda_refined);
  ASSERT_TRUE(uniform.converged) << uniform.message;
  ASSERT_TRUE(refined.converged) << refined.message;
  std::printf(
      "  refined / uniform mean inflow ratio %.4f (%+.2f %%), wall time %.1f s / %.1f s "
      "(%.2f x)\n",
      lambda_refined / lambda_uniform, 100.0 * (lambda_refined / lambda_uniform - 1.0),
      wall_refined, wall_uniform, wall_refined / wall_uniform);
  EXPECT_NEAR(lambda_refined / lambda_uniform, 1.0, 0.01);
}

}  // namespace
}  // namespace rotorcouple::lbm
