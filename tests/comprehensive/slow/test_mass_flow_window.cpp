// The periodic response with the Peters-He mass flow held over windows of steps
// (ComprehensiveSettings::mass_flow_window_steps, docs/comprehensive.md §5) tends to the
// per-step scheme's as the step shrinks, on the benchmark's UH-60A-like rotor at mu = 0.3
// (4 blades, 40 elements, Peters-He 4 x 4, tanh tip loss, NACA 0012 table).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "airloads/airfoil_io.hpp"
#include "airloads/atmosphere.hpp"
#include "airloads/tip_loss.hpp"
#include "solvers/comprehensive/rotor_model.hpp"

namespace rotorcouple::comprehensive {
namespace {

double window_case_deg(double d) {
  return d * std::numbers::pi / 180.0;
}

// C_T of the benchmark case (solvers/comprehensive/benchmark.cpp) at N_psi steps and a window of
// `window` steps, periodic to 1e-9 so that the comparison sees the time discretisation only.
double window_case_thrust(int steps, int window) {
  constexpr double radius_m = 8.178;
  constexpr double omega_rad_s = 27.0;
  RotorModelInput input;
  input.geometry.name = "uh60a-like";
  input.geometry.blades = 4;
  input.geometry.radius_m = radius_m;
  input.geometry.root_cutout_m = 0.2 * radius_m;
  input.geometry.sections = {{0.2, 0.527, 0.0, "airfoil"},
                             {1.0, 0.527, window_case_deg(-18.0 * 0.8), "airfoil"}};
  input.hub.flap_hinge_offset_m = 0.04659 * radius_m;
  input.mass.lock_number = 8.1936;
  input.mass.lock_lift_slope_per_rad = 5.73;
  input.omega_rad_s = omega_rad_s;
  input.airfoils["airfoil"] =
      std::make_shared<const airloads::AirfoilTable>(airloads::load_airfoil_table(
          std::string(ROTORCOUPLE_TEST_DATA_DIR) + "/reference/naca0012_mbdyn.c81"));
  input.tip_loss = airloads::TipLoss::from_name("tanh");

  ComprehensiveSettings settings;
  settings.azimuth_steps = steps;
  settings.radial_elements = 40;
  settings.inflow_model = "peters-he";
  settings.inflow_options.max_harmonic = 4;
  settings.inflow_options.radial_functions = 4;
  settings.periodic_tolerance = 1e-9;
  settings.mass_flow_window_steps = window;
  const RotorModel model(input, settings);

  const double mu = 0.3;
  FlightCondition flight;
  flight.atmosphere = airloads::isa_atmosphere(0.0);
  flight.free_stream_speed_m_s = mu * omega_rad_s * radius_m;
  flight.disk_angle_of_attack_rad = window_case_deg(4.0);
  Controls controls;
  controls.collective_rad = window_case_deg(16.0);
  controls.cyclic_sin_rad = window_case_deg(-20.0) * mu;
  controls.cyclic_cos_rad = window_case_deg(6.7) * mu;
  return model.solve(controls, flight).CT;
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
