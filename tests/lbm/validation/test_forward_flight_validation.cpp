// Forward-flight validation of the LBM actuator disk in (nearly) free air, issue 5's "mean
// inflow within 5 % of Glauert" at mu = 0.1, 0.2, 0.3 (label validation, built with
// -DROTORCOUPLE_VALIDATION_TESTS=ON, Release, minutes each; not in CI).
//
// Why a separate study: the slow test (tests/lbm/slow/test_actuator_disk_physics.cpp) runs
// 16 cells/R in a 5 R cross-section, whose open faces hold the ambient pressure like an open-jet
// tunnel and add about 6 % downwash at mu = 0.3; that offsets the discretisation error of the
// disk source (Gaussian layer ~1.8 w/R, one-cell tip ramp ~0.35 dx/R in linear theory,
// docs/lbm.md "Forward flight"), so passing there is not a free-air result. Here both errors
// are made small on their own: 32 cells/R (layer w = 0.75 cells = 0.023 R, ramp 0.031 R: linear
// theory of this discrete disk about -5 %... -4 %) and a 10 R cross-section, where the open-jet
// estimate of docs/lbm.md (about 7 % at 5 R, 3 % at 7.5 R, falling like (R/H)^2) is under 2 %.
// The reference is the fine area mean of the disk-normal velocity over the loaded annulus from
// the field (test::area_mean_inflow_ratio), the quantity Glauert's inflow is; the exchange-grid
// mean is printed beside it.
//
// Measured 2026-12-13, one thread on the shared machine (load average 4-7), 26.2 M cells,
// double precision, area mean against Glauert (exchange-grid mean in brackets):
//   mu 0.1: +3.12 % (+2.72 %), 3090 steps, 1431 s wall;
//   mu 0.2: -3.68 % (-4.57 %), 2660 steps, 1030 s wall;
//   mu 0.3: -4.88 % (-6.01 %), 2510 steps,  884 s wall (698 CPU s).
// mu = 0.3 passes by 0.1 %: it sits where linear theory of this discrete disk puts it, so the
// margin is the source's discretisation, not noise (the run is deterministic).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "solvers/lbm/actuator_disk_flow.hpp"
#include "tests/lbm/disk_test_support.hpp"

namespace rotorcouple::lbm {
namespace forward_flight_validation {
namespace {

constexpr double kRadius_m = 1.0;
constexpr double kOmega = 100.0;  // tip speed 100 m/s
constexpr double kVh = 5.0;       // hover induced velocity of the load: lambda_h = 0.05

void expect_glauert_in_free_air(double mu) {
  const airloads::RotorGeometry g = test::rectangular_rotor(kRadius_m, 4, 0.08, 0.05);
  const airloads::DiskGrid grid = airloads::DiskGrid::uniform(0.05, 1.0, 20, 24);
  const double area = airloads::annulus_area(grid) * kRadius_m * kRadius_m;
  const double T = 2.0 * 1.225 * area * kVh * kVh;
  const double tip_m_s = kOmega * kRadius_m;
  const double CT = T / (1.225 * area * tip_m_s * tip_m_s);
  DiskFlowSettings s;
  s.cells_per_radius = 32;
  s.domain_R = Eigen::Vector3d(8.0, 10.0, 10.0);  // 8 R along the wind, 10 R across and high
  s.relaxation_time = 0.505;
  s.steady_tolerance = 1e-3;
  s.max_steps = 12000;
  const auto start = std::chrono::steady_clock::now();
  ActuatorDiskFlow flow(s, test::sea_level(Eigen::Vector3d(mu * tip_m_s, 0.0, 0.0)), {g}, {T});
  const DiskFlowRun run =
      flow.run({test::disk_state(g, grid, kOmega, T)}, DiskLoadMode::uniform_thrust);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(run.converged) << run.message;
  const double expected = test::glauert_inflow(mu, CT);
  const double area_mean = test::area_mean_inflow_ratio(flow, g, 0.05, tip_m_s);
  std::printf(
      "[forward flight mu %.2f, 32 cells/R, 8 x 10 x 10 R, %lld cells] %lld steps, %.0f s wall, "
      "%.0f MLUPS\n  area mean %.5f (%+.2f %% of Glauert %.5f), exchange-grid mean %.5f "
      "(%+.2f %%)\n",
      mu, static_cast<long long>(flow.grid_size().cells()), static_cast<long long>(run.steps),
      wall_s, run.mlups, area_mean, 100.0 * (area_mean / expected - 1.0), expected,
      run.rotors[0].inflow_ratio_mean, 100.0 * (run.rotors[0].inflow_ratio_mean / expected - 1.0));
  // Issue 5's tolerance: the discretisation (about -4 to -5 % in linear theory at this
  // resolution) and the residual open-jet effect of the 10 R box (under +2 %) are each smaller.
  EXPECT_NEAR(area_mean / expected, 1.0, 0.05);
}

TEST(LbmForwardFlightValidation, Mu030WithinFivePercentOfGlauertAt32CellsPerRadius) {
  expect_glauert_in_free_air(0.3);
}
TEST(LbmForwardFlightValidation, Mu020WithinFivePercentOfGlauertAt32CellsPerRadius) {
  expect_glauert_in_free_air(0.2);
}
TEST(LbmForwardFlightValidation, Mu010WithinFivePercentOfGlauertAt32CellsPerRadius) {
  expect_glauert_in_free_air(0.1);
}

}  // namespace
}  // namespace forward_flight_validation
}  // namespace rotorcouple::lbm
