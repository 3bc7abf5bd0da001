// The time-domain march (rotor_march.hpp) against the periodic response of the same rotor: given
// at every element exactly the air the periodic solver's inflow model gives (free stream plus a
// prescribed uniform induced inflow), a march from the periodic state with the solver's own
// azimuth step must retrace the periodic revolution. Both integrate the same equations with the
// same RK4 step and loads (the march holds the air fixed in the hub frame over a step, which for
// a uniform free stream is exact), so they agree to the periodic residual.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "solvers/comprehensive/rotor_march.hpp"
#include "test_rotor_cases.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

// The air at blade azimuth psi_b in the blade's rotating frame: free stream V along the rotor
// x axis (aft, disk angle 0) plus the induced inflow lambda_i Omega R down the shaft.
Eigen::Vector3d blade_air(double V, double psi_b, double lambda_i, double tip_speed) {
  return {V * std::cos(psi_b), -V * std::sin(psi_b), -lambda_i * tip_speed};
}

std::vector<Eigen::Vector3d> air_of(const RotorMarch& march, double V, double lambda_i,
                                    double tip_speed) {
  std::vector<Eigen::Vector3d> air;
  for (const MarchBlade& b : march.blades())
    for (std::size_t e = 0; e < b.elements.size(); ++e)
      air.push_back(blade_air(V, b.azimuth_rad, lambda_i, tip_speed));
  return air;
}

TEST(RotorMarch, RetracesThePeriodicResponseInForwardFlight) {
  UniformRotor rotor;
  rotor.lock_number = 6.0;
  rotor.twist_rad = -0.08;
  rotor.blades = 3;
  const double lambda = 0.03;
  ComprehensiveSettings settings = prescribed_inflow(lambda);
  settings.blade_symmetry = false;  // blade 1 marched itself, as the march does
  // The periodic state closes to 1e-11 (the march starts from its end, the history is its start).
  settings.periodic_tolerance = 1e-11;
  settings.max_revolutions = 200;
  const RotorModel model(rotor.input(), settings);
  Controls c;
  c.collective_rad = 0.12;
  c.cyclic_cos_rad = 0.03;
  c.cyclic_sin_rad = -0.05;
  FlightCondition f = hover();
  const double tip_speed = rotor.omega_rad_s * rotor.radius_m;
  const double V = 0.25 * tip_speed;
  f.free_stream_speed_m_s = V;
  const RotorSolution s = model.solve(c, f);
  ASSERT_EQ(static_cast<int>(s.flap_history_rad.size()), settings.azimuth_steps);

  RotorMarch march(model, c, f, s.periodic_state);
  const int N = settings.azimuth_steps;
  const double dt = 2.0 * pi / N / rotor.omega_rad_s;
  double thrust_sum = 0.0, torque_sum = 0.0, largest_flap_error = 0.0;
  Eigen::Vector3d force_sum = Eigen::Vector3d::Zero(), moment_sum = Eigen::Vector3d::Zero();
  for (int k = 0; k < N; ++k) {
    largest_flap_error =
        std::max(largest_flap_error, std::fabs(march.blades()[0].angles.flap_rad -
                                               s.flap_history_rad[static_cast<std::size_t>(k)]));
    march.evaluate(air_of(march, V, lambda, tip_speed));
    thrust_sum += march.thrust_N();
    torque_sum += march.torque_Nm();
    force_sum += march.hub_force_N();
    moment_sum += march.hub_moment_Nm();
    march.advance(dt);
  }
  // Flap angles of order 0.05 rad: the periodic residual (1e-11) carried through a revolution.
  EXPECT_LT(largest_flap_error, 1e-10);
  EXPECT_NEAR(thrust_sum / N / s.thrust_N, 1.0, 1e-9);
  // The torque is a small difference of induced and propulsive parts (cd0 = 0): 1e-8.
  EXPECT_NEAR(torque_sum / N / s.torque_Nm, 1.0, 1e-8);
  // The in-plane hub loads (H, Y, roll and pitch moments: small differences of large loads)
  // against the periodic solution's, to 1e-8 of the thrust and of thrust x radius.
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(force_sum(a) / N, s.hub_force_N(a), 1e-8 * s.thrust_N) << a;
    EXPECT_NEAR(moment_sum(a) / N, s.hub_moment_Nm(a), 1e-8 * s.thrust_N * rotor.radius_m) << a;
  }
  EXPECT_NEAR(march.azimuth_rad(), 2.0 * pi, 1e-12);
  // Back at the periodic state after one revolution.
  const RotorState end = march.state();
  for (std::size_t i = 0; i < end.coordinates.size(); ++i)
    EXPECT_NEAR(end.coordinates[i], s.periodic_state.coordinates[i], 1e-10);
}

// The blade frame is the same for both directions of rotation: a clockwise rotor in the same
// blade-frame air marches exactly as the counter-clockwise one (its mirror image).
TEST(RotorMarch, ClockwiseRotorMarchesAsItsMirrorImage) {
  UniformRotor rotor;
  rotor.blades = 2;
  const double lambda = 0.04;
  ComprehensiveSettings settings = prescribed_inflow(lambda);
  settings.blade_symmetry = false;
  RotorModelInput ccw_input = rotor.input();
  RotorModelInput cw_input = rotor.input();
  cw_input.geometry.rotation = airloads::RotationDirection::clockwise;
  const RotorModel ccw(ccw_input, settings), cw(cw_input, settings);
  Controls c;
  c.collective_rad = 0.1;
  c.cyclic_sin_rad = -0.02;
  FlightCondition f = hover();
  const double tip_speed = rotor.omega_rad_s * rotor.radius_m;
  f.free_stream_speed_m_s = 0.2 * tip_speed;
  const RotorSolution s = ccw.solve(c, f);
  RotorMarch a(ccw, c, f, s.periodic_state), b(cw, c, f, s.periodic_state);
  const double dt = 0.01 / rotor.omega_rad_s;
  for (int k = 0; k < 50; ++k) {
    a.evaluate(air_of(a, f.free_stream_speed_m_s, lambda, tip_speed));
    b.evaluate(air_of(b, f.free_stream_speed_m_s, lambda, tip_speed));
    ASSERT_DOUBLE_EQ(a.thrust_N(), b.thrust_N());
    // The hub frame mirrors y: H and the pitch moment alike, Y and the roll moment opposite.
    EXPECT_DOUBLE_EQ(a.hub_force_N().x(), b.hub_force_N().x());
    EXPECT_DOUBLE_EQ(a.hub_force_N().y(), -b.hub_force_N().y());
    EXPECT_DOUBLE_EQ(a.hub_moment_Nm().x(), -b.hub_moment_Nm().x());
    EXPECT_DOUBLE_EQ(a.hub_moment_Nm().y(), b.hub_moment_Nm().y());
    a.advance(dt);
    b.advance(dt);
  }
  EXPECT_DOUBLE_EQ(a.blades()[1].angles.flap_rad, b.blades()[1].angles.flap_rad);
}

// A march restored from another's state() at the same time continues it exactly.
TEST(RotorMarch, ARestoredMarchContinuesExactly) {
  UniformRotor rotor;
  rotor.blades = 2;
  const double lambda = 0.04;
  ComprehensiveSettings settings = prescribed_inflow(lambda);
  const RotorModel model(rotor.input(), settings);
  Controls c;
  c.collective_rad = 0.1;
  c.cyclic_cos_rad = 0.02;
  FlightCondition f = hover();
  const double tip_speed = rotor.omega_rad_s * rotor.radius_m;
  f.free_stream_speed_m_s = 0.2 * tip_speed;
  const RotorSolution s = model.solve(c, f);
  RotorMarch a(model, c, f, s.periodic_state, 0.3);
  const double dt = 0.01 / rotor.omega_rad_s;
  for (int k = 0; k < 30; ++k) {
    a.evaluate(air_of(a, f.free_stream_speed_m_s, lambda, tip_speed));
    a.advance(dt);
  }
  RotorMarch b(model, c, f, s.periodic_state, 0.3);
  b.restore(a.state(), a.time_s());
  EXPECT_EQ(b.azimuth_rad(), a.azimuth_rad());
  for (int k = 0; k < 30; ++k) {
    a.evaluate(air_of(a, f.free_stream_speed_m_s, lambda, tip_speed));
    b.evaluate(air_of(b, f.free_stream_speed_m_s, lambda, tip_speed));
    ASSERT_EQ(a.thrust_N(), b.thrust_N()) << k;
    a.advance(dt);
    b.advance(dt);
  }
  EXPECT_EQ(a.blades()[1].angles.flap_rad, b.blades()[1].angles.flap_rad);
  RotorState wrong = a.state();
  wrong.coordinate_rates.pop_back();
  EXPECT_THROW(b.restore(wrong, 0.0), ComprehensiveInputError);
}

TEST(RotorMarch, RejectsWrongAirAndAdvanceWithoutLoads) {
  UniformRotor rotor;
  ComprehensiveSettings settings = prescribed_inflow(0.05);
  const RotorModel model(rotor.input(), settings);
  Controls c;
  c.collective_rad = 0.1;
  const RotorSolution s = model.solve(c, hover());
  RotorMarch march(model, c, hover(), s.periodic_state);
  EXPECT_EQ(march.blade_count(), rotor.blades);
  EXPECT_THROW(march.advance(1e-3), std::logic_error);
  EXPECT_THROW(march.evaluate(std::vector<Eigen::Vector3d>(3)), ComprehensiveInputError);
  std::vector<Eigen::Vector3d> air(
      static_cast<std::size_t>(rotor.blades) * march.elements_per_blade(), Eigen::Vector3d::Zero());
  air[5].z() = std::nan("");
  EXPECT_THROW(march.evaluate(air), ComprehensiveInputError);
  RotorState wrong = s.periodic_state;
  wrong.coordinates.pop_back();
  EXPECT_THROW(RotorMarch(model, c, hover(), wrong), ComprehensiveInputError);
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
