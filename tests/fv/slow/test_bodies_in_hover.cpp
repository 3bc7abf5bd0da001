// Blocked-cell bodies in an actuator-disk flow (label slow): a hub sphere and a fuselage box
// under the uniformly loaded hover disk of FvHoverDisk.UniformLoadMatchesMomentumTheory.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../disk_test_support.hpp"
#include "solvers/fv/actuator_disk_flow.hpp"

namespace rotorcouple::fv {
namespace {

struct HoverBodyRun {
  DiskFlowRun run;
  double outboard_inflow_ratio = 0.0;
  std::size_t blocked_cells = 0;
  double max_blocked_speed_m_s = 0.0;  // largest |velocity| on a face of a blocked cell
  double applied_force_z_N = 0.0;      // body force on the fluid, summed over the node volumes
  double blocked_force_N = 0.0;        // the part of it on faces of blocked cells
};

HoverBodyRun run_hover_with_bodies(const std::vector<SolidBody>& bodies) {
  const double R = test::uniform_disk_radius_m, T = test::uniform_disk_thrust_N;
  const double root = test::uniform_disk_root_r_R;
  const auto geometry = test::rectangular_rotor(R, 4, 0.08, root);
  const auto grid = airloads::DiskGrid::uniform(root, 1.0, 20, 24);
  const auto state = test::disk_state(geometry, grid, test::uniform_disk_omega_rad_s, T);
  DiskFlowSettings s;
  s.cells_per_radius = 6;
  s.steady_tolerance = 1e-4;
  s.disk_steady_tolerance = 1e-4;
  s.max_iterations = 400;
  s.bodies = bodies;
  ActuatorDiskFlow flow(s, test::sea_level(), {geometry}, {T});
  HoverBodyRun out;
  out.run = flow.run({state}, DiskLoadMode::uniform_thrust);
  out.outboard_inflow_ratio = test::outboard_mean_inflow(out.run.rotors[0], 0.3);
  const FlowSolver& solver = flow.solver();
  for (int k = 0; k < solver.grid().n(2); ++k)
    for (int j = 0; j < solver.grid().n(1); ++j)
      for (int i = 0; i < solver.grid().n(0); ++i)
        out.blocked_cells += solver.is_solid(i, j, k) ? 1U : 0U;
  for (int c = 0; c < 3; ++c) {
    const auto n = solver.nodes(c);
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          if (solver.on_blocked_face(c, i, j, k)) {
            out.max_blocked_speed_m_s =
                std::max(out.max_blocked_speed_m_s, std::abs(solver.velocity(c, i, j, k)));
            out.blocked_force_N +=
                std::abs(solver.body_force(c, i, j, k)) * solver.node_volume(c, i, j, k);
          }
  }
  const auto nz = solver.nodes(2);
  for (int k = 0; k < nz[2]; ++k)
    for (int j = 0; j < nz[1]; ++j)
      for (int i = 0; i < nz[0]; ++i)
        out.applied_force_z_N += solver.body_force(2, i, j, k) * solver.node_volume(2, i, j, k);
  return out;
}

TEST(FvBodiesInHover, HubSphereAndFuselageBoxUnderTheDisk) {
  const double R = test::uniform_disk_radius_m;
  // A hub sphere of 0.15 R at the hub and a fuselage box 2 R long, 0.4 R wide and 0.35 R high
  // whose top lies 0.25 R below the disk (a conventional helicopter's proportions): at 6 cells/R
  // the staircase blocks 2 x 2 x 1 cells of the hub (the layer just above the disk plane's
  // nearest face) and 12 x 2 x 2 of the fuselage, 52 in all.
  const std::vector<SolidBody> bodies{SolidSphere{Eigen::Vector3d::Zero(), 0.15 * R},
                                      SolidBox{Eigen::Vector3d(-0.8 * R, -0.2 * R, -0.6 * R),
                                               Eigen::Vector3d(1.2 * R, 0.2 * R, -0.25 * R)}};
  const HoverBodyRun clean = run_hover_with_bodies({});
  const HoverBodyRun body = run_hover_with_bodies(bodies);
  RecordProperty("clean", clean.run.message);
  RecordProperty("with_bodies", body.run.message);
  RecordProperty("blocked_cells", std::to_string(body.blocked_cells));
  RecordProperty("outboard_inflow_clean", std::to_string(clean.outboard_inflow_ratio));
  RecordProperty("outboard_inflow_bodies", std::to_string(body.outboard_inflow_ratio));
  RecordProperty("mean_inflow_clean", std::to_string(clean.run.rotors[0].inflow_ratio_mean));
  RecordProperty("mean_inflow_bodies", std::to_string(body.run.rotors[0].inflow_ratio_mean));
  ASSERT_TRUE(clean.run.converged) << clean.run.message;
  ASSERT_TRUE(body.run.converged) << body.run.message;
  // No-slip, no penetration: every velocity node on a blocked face holds exactly zero.
  EXPECT_EQ(body.max_blocked_speed_m_s, 0.0);
  // The force nodes on blocked faces (inside the hub sphere) are dropped and the rest
  // renormalised: the force the fluid receives (down, -z, summed over the node volumes of the
  // solver's body-force field) is still the whole thrust, and none of it sits on a body.
  const double T = test::uniform_disk_thrust_N;
  RecordProperty("applied_force_z_N", std::to_string(body.applied_force_z_N));
  EXPECT_NEAR(body.applied_force_z_N, -T, 1e-9 * T);
  EXPECT_NEAR(clean.applied_force_z_N, -T, 1e-9 * T);
  EXPECT_EQ(body.blocked_force_N, 0.0);
  const double change = body.outboard_inflow_ratio / clean.outboard_inflow_ratio - 1.0;
  RecordProperty("outboard_inflow_change", std::to_string(change));
  // A body in the wake raises the pressure below the disk (the wake stagnates on its top) and
  // so reduces the inflow through the disk at the same thrust, as a partial ground plane does.
  // Measured: -1.2 % outboard of 0.3 R (clean 0.03384, with bodies 0.03343; the exchange-grid
  // mean over the whole annulus falls by 6.9 %, mostly the stations inside the hub sphere,
  // which sample its zero velocity). Asserted: a reduction, and a small one (under 5 %: the
  // fuselage lies under a quarter of the disk area).
  EXPECT_LT(change, 0.0);
  EXPECT_GT(change, -0.05);
  EXPECT_EQ(body.blocked_cells, 52U);
}

}  // namespace
}  // namespace rotorcouple::fv
