// The periodic response with the Peters-He mass flow held over windows of steps
// (ComprehensiveSettings::mass_flow_window_steps, docs/comprehensive.md §5) tends to the
// per-step scheme's as the step shrinks, on the benchmark's UH-60A-like rotor at mu = 0.3
// (4 blades, 40 elements, Peters-He 4 x 4, tanh tip loss, NACA 0012 table).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "airloads/airfoil_io.hpp"
#include "solvers/comprehensive/benchmark.hpp"
#include "solvers/comprehensive/rotor_model.hpp"

namespace rotorcouple::comprehensive {
namespace {

// C_T of the benchmark case (solvers/comprehensive/benchmark.hpp) at N_psi steps and a window of
// `window` steps, periodic to 1e-9 so that the comparison sees the time discretisation only.
double window_case_thrust(int steps, int window) {
  BenchmarkCase c =
      benchmark_case(std::make_shared<const airloads::AirfoilTable>(airloads::load_airfoil_table(
                         std::string(ROTORCOUPLE_TEST_DATA_DIR) + "/reference/naca0012_mbdyn.c81")),
                     0.3);
  c.settings.azimuth_steps = steps;
  c.settings.periodic_tolerance = 1e-9;
  c.settings.mass_flow_window_steps = window;
  const RotorModel model(c.input, c.settings);
  return model.solve(c.controls, c.flight).CT;
}

// Windows of 6 steps against each step's own midpoint: the difference in C_T falls by 3.5 from
// 144 to 288 steps (second order: 4 asymptotically; asserted > 3), and at the default 72 steps
// it is below a tenth of the time-discretisation error that the per-step scheme itself has there
// (measured: 2.7e-8 in C_T, 8.6e-6 relative, against 8.5e-7 between 72 and 288 steps).
TEST(MassFlowWindowSlow, PeriodicThrustTendsToThePerStepSchemes) {
  const double per_step_72 = window_case_thrust(72, 1);
  const double per_step_144 = window_case_thrust(144, 1);
  const double per_step_288 = window_case_thrust(288, 1);
  const double window_72 = window_case_thrust(72, 6);
  const double window_144 = window_case_thrust(144, 6);
  const double window_288 = window_case_thrust(288, 6);
  const double d144 = std::fabs(window_144 - per_step_144);
  const double d288 = std::fabs(window_288 - per_step_288);
  ASSERT_GT(d288, 0.0);
  EXPECT_GT(d144 / d288, 3.0) << d144 << " " << d288;
  EXPECT_LT(std::fabs(window_72 - per_step_72), 0.1 * std::fabs(per_step_72 - per_step_288))
      << window_72 << " " << per_step_72 << " " << per_step_288;
}

}  // namespace
}  // namespace rotorcouple::comprehensive
