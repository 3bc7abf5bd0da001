// Bounce-back bodies in the LBM actuator-disk flow (label slow): a hub sphere and a fuselage box
// under the uniformly loaded hover disk of
// ActuatorDiskPhysics.HoverUniformDiskMatchesMomentumTheory, the configuration of the finite-volume
// test FvBodiesInHover.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "solvers/lbm/actuator_disk_flow.hpp"
#include "tests/lbm/disk_test_support.hpp"

namespace rotorcouple::lbm::bodies_in_hover {
namespace {

constexpr double kR = 1.0;
constexpr double kOmega = 100.0;  // tip speed 100 m/s
constexpr double kVh = 5.0;       // hover induced velocity of momentum theory, lambda_h = 0.05

struct HoverBodyRun {
  DiskFlowRun run;
  double outboard_inflow_ratio = 0.0;
  double applied_force_z_N = 0.0;  // the solver's disk force on the fluid, summed over cells
  double body_speed_m_s = 0.0;     // |velocity| sampled at the fuselage's centre
};

HoverBodyRun run_hover(const std::vector<DiskFlowBody>& bodies, double thrust_N) {
  const airloads::RotorGeometry g = test::rectangular_rotor(kR, 4, 0.08, 0.05);
  const airloads::DiskGrid grid = airloads::DiskGrid::uniform(0.05, 1.0, 20, 24);
  DiskFlowSettings s;  // default kernel (0.75 cells) and sponges (16 cells, strength 0.2)
  s.cells_per_radius = 12;
  s.domain_R = Eigen::Vector3d(5.0, 5.0, 8.0);
  s.relaxation_time = 0.505;
  s.steady_tolerance = 1e-3;
  s.max_steps = 4000;
  s.threads = 1;
  s.bodies = bodies;
  ActuatorDiskFlow flow(s, test::sea_level(), {g}, {thrust_N});
  HoverBodyRun out;
  out.run = flow.run({test::disk_state(g, grid, kOmega, thrust_N)}, DiskLoadMode::uniform_thrust);
  std::printf("  %s (%lld steps, %.1f s, %zu forced cells)\n", out.run.message.c_str(),
              static_cast<long long>(out.run.steps), out.run.wall_time_s, flow.forced_cells());
  out.outboard_inflow_ratio = test::outboard_mean_inflow(out.run.rotors[0], 0.3);
  for (const CellForce& f : flow.solver().forces())
    out.applied_force_z_N += flow.units().cell_force_to_physical(f.force[2]);
  out.body_speed_m_s = flow.velocity_m_s(Eigen::Vector3d(0.2 * kR, 0.0, -0.425 * kR)).norm();
  return out;
}

TEST(LbmBodiesInHover, HubSphereAndFuselageBoxUnderTheDisk) {
  const airloads::DiskGrid grid = airloads::DiskGrid::uniform(0.05, 1.0, 20, 24);
  const double disk_area_m2 = airloads::annulus_area(grid) * kR * kR;
  const double T = 2.0 * 1.225 * disk_area_m2 * kVh * kVh;  // v_h = sqrt(T/(2 rho A)) = 5 m/s
  // A hub sphere of 0.15 R at the hub and a fuselage box 2 R long, 0.4 R wide and 0.35 R high
  // whose top lies 0.25 R below the disk (a conventional helicopter's proportions), as in
  // FvBodiesInHover; staircase walls (the default).
  const std::vector<DiskFlowBody> bodies{
      DiskFlowBody{Sphere{{0.0, 0.0, 0.0}, 0.15 * kR}},
      DiskFlowBody{Box{{-0.8 * kR, -0.2 * kR, -0.6 * kR}, {1.2 * kR, 0.2 * kR, -0.25 * kR}}}};
  const HoverBodyRun clean = run_hover({}, T);
  const HoverBodyRun body = run_hover(bodies, T);
  ASSERT_TRUE(clean.run.converged) << clean.run.message;
  ASSERT_TRUE(body.run.converged) << body.run.message;
  // The disk cells inside the hub sphere are dropped and the others renormalised: the fluid
  // still receives the whole thrust, down the shaft (rounding only).
  EXPECT_NEAR(body.applied_force_z_N, -T, 1e-9 * T);
  EXPECT_NEAR(clean.applied_force_z_N, -T, 1e-9 * T);
  // The air inside a body is at rest.
  EXPECT_EQ(body.body_speed_m_s, 0.0);
  ASSERT_EQ(body.run.body_force_N.size(), 2u);
  const Eigen::Vector3d hub = body.run.body_force_N[0], fuselage = body.run.body_force_N[1];
  std::printf(
      "  T = %.2f N; force on the hub (%.3f, %.3f, %.3f) N, on the fuselage (%.3f, %.3f, "
      "%.3f) N: download %.2f %% of T\n",
      T, hub.x(), hub.y(), hub.z(), fuselage.x(), fuselage.y(), fuselage.z(),
      -100.0 * fuselage.z() / T);
  // Download against an estimate from momentum theory's wake. Along the axis of a uniformly
  // loaded disk the vortex cylinder gives w(s) = v_h (1 + s / sqrt(s^2 + R^2)) at a depth s
  // (Leishman 2006, Sec. 2.2) and, by Bernoulli from the total head p0 + T/A (T/A = 2 rho v_h^2),
  // the static pressure p - p0 = rho (2 v_h^2 - w^2 / 2). On the box, 0.25 R to 0.6 R deep with
  // its plan area under the disk 1.78 R x 0.4 R = 0.227 of the disk area:
  //  - drag C_D q A_plan with the dynamic pressure at its top, q = rho w^2 / 2 = 0.772 rho v_h^2:
  //    D / T = C_D (0.772 / 2) 0.227 = 0.0877 C_D;
  //  - the fall of the static pressure from its top to its bottom in the accelerating wake,
  //    (1.228 - 0.859) rho v_h^2: D / T = (0.369 / 2) 0.227 = 0.042.
  // C_D of a flat plate normal to the stream is 1.2 for an aspect ratio of 5 and 2.0 for a
  // two-dimensional one (Hoerner 1965, Fluid-Dynamic Drag, Sec. 3); the box's Reynolds number
  // here is below 200 (w 0.4 R / nu with the lattice viscosity) and it stands in a jet it partly
  // blocks. Asserted: a download (force down) within the estimate for 1.0 <= C_D <= 2.5, i.e.
  // 13 % to 26 % of T (measured: 21.3 %, C_D = 1.95).
  const double download_fraction = -fuselage.z() / T;
  EXPECT_GT(download_fraction, 0.0877 * 1.0 + 0.042);
  EXPECT_LT(download_fraction, 0.0877 * 2.5 + 0.042);
  // The hub sphere sits in the disk plane: the disk's pressure jump T/A acts across it, less
  // where its cells took the dropped force, so it is lifted by less than T/A pi r_hub^2.
  const double hub_jump_N = T / disk_area_m2 * std::numbers::pi * 0.15 * 0.15 * kR * kR;
  EXPECT_GT(hub.z(), 0.0);
  EXPECT_LT(hub.z(), hub_jump_N);
  // Symmetric about the x-z plane: no side force on either body beyond rounding of the lattice.
  EXPECT_LT(std::abs(fuselage.y()), 1e-6 * T);
  EXPECT_LT(std::abs(hub.y()), 1e-6 * T);
  // A body in the wake raises the pressure below the disk (the wake stagnates on its top) and so
  // reduces the inflow through the disk at the same thrust, as a partial ground plane does.
  // Measured: -4.1 % outboard of 0.3 R (the FV: -1.2 % at 6 cells/R and Re 100). Asserted: a
  // reduction, smaller than the 23 % that stopping the air over the fuselage's footprint alone
  // would give, with a margin: under 15 %.
  const double change = body.outboard_inflow_ratio / clean.outboard_inflow_ratio - 1.0;
  std::printf(
      "  inflow outboard of 0.3 R: clean %.5f, with bodies %.5f (%+.2f %%); exchange-grid "
      "mean %.5f -> %.5f\n",
      clean.outboard_inflow_ratio, body.outboard_inflow_ratio, 100.0 * change,
      clean.run.rotors[0].inflow_ratio_mean, body.run.rotors[0].inflow_ratio_mean);
  EXPECT_LT(change, 0.0);
  EXPECT_GT(change, -0.15);
}

}  // namespace
}  // namespace rotorcouple::lbm::bodies_in_hover
