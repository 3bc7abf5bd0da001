// Uniformly loaded actuator disk in hover against momentum theory (label slow).
//
// 6 cells per radius, the default far-field box (12 R to the sides, 15 R below, 10 R above),
// effective Reynolds number 100: 48 x 48 x 44 cells. Measured (docs/fv.md): v_disk / v_h =
// 0.995; slipstream (stream tube of the disk's volume flux) radius 0.765 R at z = -R, 0.773 R at
// -2 R; centreline downwash 1.97 v_h at -3 R; wake momentum flux at -2 R = T within 1 %.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../disk_test_support.hpp"
#include "solvers/fv/actuator_disk_flow.hpp"

namespace rotorcouple::fv {
namespace {

TEST(FvHoverDisk, UniformLoadMatchesMomentumTheory) {
  const double radius = 1.0, thrust = 100.0, omega = 100.0, root = 0.05;
  const auto geometry = test::rectangular_rotor(radius, 4, 0.08, root);
  const auto grid = airloads::DiskGrid::uniform(root, 1.0, 20, 24);
  const auto state = test::disk_state(geometry, grid, omega, thrust);
  const auto conditions = test::sea_level();
  DiskFlowSettings s;
  s.cells_per_radius = 6;
  s.steady_tolerance = 1e-4;
  s.disk_steady_tolerance = 1e-4;
  s.max_iterations = 400;
  ActuatorDiskFlow flow(s, conditions, {geometry}, {thrust});
  const DiskFlowRun run = flow.run({state}, DiskLoadMode::uniform_thrust);
  RecordProperty("message", run.message);
  // SIMPLEC with the default relaxation reaches a 1e-4 residual drop in about 150 iterations.
  EXPECT_TRUE(run.converged) << run.message;

  const double rho = conditions.atmosphere.density_kg_m3;
  const double area = std::numbers::pi * radius * radius * (1.0 - root * root);
  const double v_h = std::sqrt(thrust / (2.0 * rho * area));
  const double v_disk = run.rotors[0].inflow_ratio_mean * omega * radius;
  RecordProperty("v_disk_over_v_h", std::to_string(v_disk / v_h));
  // Momentum theory (Leishman, "Principles of Helicopter Aerodynamics", 2nd ed., eq. 2.14):
  // v = sqrt(T / (2 rho A)). 3 %: the tolerance (kernel spreading and the viscous wake).
  EXPECT_NEAR(v_disk / v_h, 1.0, 0.03);
  EXPECT_NEAR(run.rotors[0].thrust_N, thrust, 1e-9 * thrust);

  // Far wake: once the pressure has recovered to ambient the wake's momentum flux is the thrust
  // (Leishman eq. 2.8), whatever viscosity does to its profile. 3 %: the entrainment cut-off of
  // wake_section (5 % of v_h) and the residual pressure at 2 R below the disk.
  const auto wake = test::wake_section(flow, -2.0 * radius, v_h);
  const double momentum_flux_N = rho * wake.volume_flux_m3_s * wake.velocity_m_s;
  RecordProperty("wake_momentum_over_thrust", std::to_string(momentum_flux_N / thrust));
  EXPECT_NEAR(momentum_flux_N / thrust, 1.0, 0.03);

  // Slipstream contraction: the stream tube carrying the disk's volume flux contracts to
  // R / sqrt(2) in the ideal far wake (Leishman eq. 2.13: w = 2 v). Measured one radius below
  // the disk, where the inviscid contraction is nearly complete and viscous spreading has not
  // yet widened the tube (it grows by 3 % per radius further down at this Reynolds number);
  // 10 %: the tolerance.
  const auto tube = test::stream_tube(flow, radius, -radius);
  RecordProperty("slipstream_radius_1R_over_R", std::to_string(tube.radius_m / radius));
  RecordProperty("slipstream_mean_velocity_1R_over_v_h",
                 std::to_string(tube.mean_velocity_m_s / v_h));
  EXPECT_NEAR(tube.radius_m / radius, 1.0 / std::numbers::sqrt2, 0.1 / std::numbers::sqrt2);
  // Far-wake velocity 2 v_h (Leishman eq. 2.13) on the centreline, within the 10 %.
  const double centre = -flow.velocity_m_s(Eigen::Vector3d(0.0, 0.0, -3.0 * radius))(2) / v_h;
  RecordProperty("centreline_downwash_3R_over_v_h", std::to_string(centre));
  EXPECT_NEAR(centre, 2.0, 0.2);
}

}  // namespace
}  // namespace rotorcouple::fv
