// The periodic-response machinery of the rotor model: blade symmetry, warm starts, the error when
// the motion does not settle, rotation sense, outputs, lag and teetering hubs, input checks.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "test_rotor_cases.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

FlightCondition forward_flight(const UniformRotor& rotor, double mu, double disk_angle_deg) {
  FlightCondition f = hover();
  f.free_stream_speed_m_s = mu * rotor.omega_rad_s * rotor.radius_m;
  f.disk_angle_of_attack_rad = deg(disk_angle_deg);
  return f;
}

// The uniform test rotor with a 0.2 R root cutout and a 5 % flap hinge offset, the rotor of the
// march and warm-start tests.
UniformRotor hinged_rotor() {
  UniformRotor rotor;
  rotor.root_cutout_r_R = 0.2;
  rotor.hub.flap_hinge_offset_m = 0.05 * rotor.radius_m;
  return rotor;
}

Controls cruise_controls() {
  Controls c;
  c.collective_rad = deg(9.0);
  c.cyclic_cos_rad = deg(1.5);
  c.cyclic_sin_rad = deg(-5.0);
  return c;
}

// Marching blade 1 alone (blade_symmetry) and marching every blade converge to the same periodic
// response of steady flight. They differ only in the time discretisation of the inflow forcing
// (blade 1's stage-4 loads against the other blades' stored stage-1 loads at the end of a step):
// 0.1 % in C_T, 1 % of the first flap harmonics (checked to converge together as the step
// shrinks).
TEST(RotorModel, BladeSymmetricMarchMatchesMarchingEveryBlade) {
  UniformRotor rotor = hinged_rotor();
  rotor.cd0 = 0.01;
  ComprehensiveSettings settings;
  settings.inflow_model = "peters-he";
  const RotorModel symmetric(rotor.input(), settings);
  settings.blade_symmetry = false;
  const RotorModel every_blade(rotor.input(), settings);
  const FlightCondition f = forward_flight(rotor, 0.25, 3.0);
  const RotorSolution a = symmetric.solve(cruise_controls(), f);
  const RotorSolution b = every_blade.solve(cruise_controls(), f);
  EXPECT_NEAR(a.CT / b.CT, 1.0, 1e-3);
  EXPECT_NEAR(a.CQ / b.CQ, 1.0, 1e-3);
  const double beta1 = std::hypot(b.flap_rad.cos1(), b.flap_rad.sin1());
  EXPECT_NEAR(a.flap_rad.cos1(), b.flap_rad.cos1(), 1e-2 * beta1);
  EXPECT_NEAR(a.flap_rad.sin1(), b.flap_rad.sin1(), 1e-2 * beta1);
  EXPECT_NEAR(a.flap_rad.mean(), b.flap_rad.mean(), 1e-2 * std::fabs(b.flap_rad.mean()));
  // In the full march every blade follows blade 1 a fraction of a revolution later.
  const std::size_t n = b.periodic_state.coordinates.size();
  ASSERT_EQ(n, 4u);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(a.periodic_state.coordinates[i], b.periodic_state.coordinates[i], 1e-2 * beta1);
}

// Warm start: from the periodic state of a solution, the same problem is periodic at once (one
// revolution, which closes on itself to the tolerance) and reproduces it; a small control change
// needs only a few revolutions (the trim loop's use).
TEST(RotorModel, WarmStartFromThePeriodicState) {
  UniformRotor rotor;
  ComprehensiveSettings settings;
  settings.inflow_model = "peters-he";
  const RotorModel model(rotor.input(), settings);
  const FlightCondition f = forward_flight(rotor, 0.2, 2.0);
  const RotorSolution cold = model.solve(cruise_controls(), f);
  SolveOptions options;
  options.initial_state = &cold.periodic_state;
  const RotorSolution again = model.solve(cruise_controls(), f, options);
  EXPECT_EQ(again.revolutions, 1);
  EXPECT_LT(again.periodic_residual, settings.periodic_tolerance);
  options.min_revolutions = 2;  // as a trim asks, so that its finite differences repeat two
  EXPECT_EQ(model.solve(cruise_controls(), f, options).revolutions, 2);
  options.min_revolutions = 1;
  EXPECT_NEAR(again.CT / cold.CT, 1.0, 1e-5);
  Controls nudged = cruise_controls();
  nudged.collective_rad += 1e-3;
  const RotorSolution warm = model.solve(nudged, f, options);
  EXPECT_LT(warm.revolutions, cold.revolutions);
  EXPECT_GT(warm.CT, cold.CT);

  RotorState wrong = cold.periodic_state;
  wrong.coordinates.pop_back();
  options.initial_state = &wrong;
  EXPECT_THROW(model.solve(cruise_controls(), f, options), ComprehensiveInputError);
}

// A trim-like chain of responses, each warm-started from the previous one's periodic state at
// controls moved by ~1e-3 rad: the state carries the secant pairs of the revolution map's
// acceleration, so each response begins with a quasi-Newton step instead of a plain one. The
// responses are those of cold starts at the same controls (periodic tolerance 1e-6 rad; relative
// 1e-5 on C_T, 1e-6 rad on the flap harmonics), and the chain needs fewer revolutions than the
// same chain with the pairs dropped.
TEST(RotorModel, WarmStartCarriesTheAccelerationHistory) {
  const UniformRotor rotor = hinged_rotor();
  ComprehensiveSettings settings;
  settings.inflow_model = "peters-he";
  settings.azimuth_steps = 36;
  settings.radial_elements = 12;
  const RotorModel model(rotor.input(), settings);
  const FlightCondition f = forward_flight(rotor, 0.3, 4.0);
  const RotorSolution cold = model.solve(cruise_controls(), f);
  ASSERT_TRUE(cold.periodic_state.acceleration_history != nullptr);
  RotorState with = cold.periodic_state, without = cold.periodic_state;
  without.acceleration_history.reset();
  Controls c = cruise_controls();
  int revolutions_with = 0, revolutions_without = 0;
  const double steps[6][3] = {{1.0, -0.5, 0.3},  {-0.4, 0.8, 0.6}, {0.7, 0.2, -0.9},
                              {-0.6, -0.7, 0.1}, {0.3, 0.9, -0.4}, {0.5, -0.3, 0.8}};
  for (const auto& step : steps) {
    c.collective_rad += 1e-3 * step[0];
    c.cyclic_cos_rad += 1e-3 * step[1];
    c.cyclic_sin_rad += 1e-3 * step[2];
    SolveOptions options;
    options.initial_state = &with;
    const RotorSolution a = model.solve(c, f, options);
    options.initial_state = &without;
    const RotorSolution b = model.solve(c, f, options);
    const RotorSolution reference = model.solve(c, f);
    EXPECT_NEAR(a.CT / reference.CT, 1.0, 1e-5);
    EXPECT_NEAR(a.flap_rad.cos1(), reference.flap_rad.cos1(), 1e-6);
    EXPECT_NEAR(a.flap_rad.sin1(), reference.flap_rad.sin1(), 1e-6);
    EXPECT_NEAR(b.CT / reference.CT, 1.0, 1e-5);
    revolutions_with += a.revolutions;
    revolutions_without += b.revolutions;
    with = a.periodic_state;
    without = b.periodic_state;
    without.acceleration_history.reset();
  }
  EXPECT_LT(revolutions_with, revolutions_without);
  std::printf("  chain of 6 warm starts: %d revolutions with the carried history, %d without\n",
              revolutions_with, revolutions_without);
}

// Anderson acceleration of the revolution map changes how the periodic state is reached, not the
// state: with and without it the responses agree to the periodic tolerance (1e-6 rad on the
// coordinates, relative 1e-5 on C_T is ~10x that), and the accelerated cold start needs fewer
// revolutions. A march of fixed revolutions from the same start repeats the accelerated march
// exactly (the trim's finite differences and its final maps rely on it, docs/trim.md §2.1).
TEST(RotorModel, AcceleratedMarchReachesThePlainMarchsPeriodicState) {
  const UniformRotor rotor = hinged_rotor();
  ComprehensiveSettings settings;
  settings.inflow_model = "peters-he";
  const RotorModel accelerated(rotor.input(), settings);
  settings.acceleration_depth = 0;
  const RotorModel plain(rotor.input(), settings);
  const FlightCondition f = forward_flight(rotor, 0.3, 4.0);
  const RotorSolution a = accelerated.solve(cruise_controls(), f);
  const RotorSolution p = plain.solve(cruise_controls(), f);
  EXPECT_NEAR(a.CT / p.CT, 1.0, 1e-5);
  EXPECT_NEAR(a.flap_rad.cos1(), p.flap_rad.cos1(), 1e-5);
  EXPECT_NEAR(a.flap_rad.sin1(), p.flap_rad.sin1(), 1e-5);
  EXPECT_LT(a.revolutions, p.revolutions);
  EXPECT_LT(a.periodic_residual, settings.periodic_tolerance);

  SolveOptions options;
  options.fixed_revolutions = a.revolutions;
  const RotorSolution repeated = accelerated.solve(cruise_controls(), f, options);
  EXPECT_EQ(repeated.CT, a.CT);
  EXPECT_EQ(repeated.periodic_state.inflow_states, a.periodic_state.inflow_states);
}

// A response that cannot settle within max_revolutions is an error that carries the residual.
TEST(RotorModel, UnsettledResponseThrowsWithResidual) {
  UniformRotor rotor;
  ComprehensiveSettings settings = prescribed_inflow(0.03);
  settings.max_revolutions = 2;
  settings.periodic_tolerance = 1e-12;
  const RotorModel model(rotor.input(), settings);
  try {
    model.solve(cruise_controls(), forward_flight(rotor, 0.2, 0.0));
    FAIL() << "no PeriodicResponseError";
  } catch (const PeriodicResponseError& error) {
    EXPECT_EQ(error.revolutions(), 2);
    EXPECT_GT(error.residual(), error.tolerance());
    EXPECT_NE(std::string(error.what()).find("not periodic after 2 revolutions"),
              std::string::npos);
  }
}

// A clockwise rotor is the mirror image of a counter-clockwise one in the hub frame's y: same
// thrust, torque and flapping; side force, roll moment and yaw moment change sign (DESIGN.md §3,
// airloads::RotorLoads).
TEST(RotorModel, ClockwiseRotorMirrorsTheHubFrame) {
  UniformRotor rotor;
  rotor.cd0 = 0.01;
  rotor.hub.flap_hinge_offset_m = 0.05 * rotor.radius_m;
  RotorModelInput ccw = rotor.input();
  RotorModelInput cw = ccw;
  cw.geometry.rotation = airloads::RotationDirection::clockwise;
  const ComprehensiveSettings settings = prescribed_inflow(0.03);
  const FlightCondition f = forward_flight(rotor, 0.2, 0.0);
  const RotorSolution a = RotorModel(ccw, settings).solve(cruise_controls(), f);
  const RotorSolution b = RotorModel(cw, settings).solve(cruise_controls(), f);
  const double tol = 1e-10;
  EXPECT_NEAR(b.CT, a.CT, tol * a.CT);
  EXPECT_NEAR(b.torque_Nm, a.torque_Nm, tol * a.torque_Nm);
  EXPECT_NEAR(b.flap_rad.cos1(), a.flap_rad.cos1(), 1e-12);
  EXPECT_NEAR(b.hub_force_N.x(), a.hub_force_N.x(), tol * a.thrust_N);
  EXPECT_NEAR(b.hub_force_N.y(), -a.hub_force_N.y(), tol * a.thrust_N);
  EXPECT_NEAR(b.hub_moment_Nm.x(), -a.hub_moment_Nm.x(), tol * a.thrust_N * rotor.radius_m);
  EXPECT_NEAR(b.hub_moment_Nm.y(), a.hub_moment_Nm.y(), tol * a.thrust_N * rotor.radius_m);
  EXPECT_NEAR(b.hub_moment_Nm.z(), -a.hub_moment_Nm.z(), tol * a.thrust_N * rotor.radius_m);
  // The yaw moment of the air on a counter-clockwise rotor opposes its rotation: M_z = -Q.
  EXPECT_NEAR(a.hub_moment_Nm.z(), -a.torque_Nm, 1e-9 * a.torque_Nm);
}

// The maps on a requested grid: attitude and velocities follow their definitions.
TEST(RotorModel, SectionMapsOnTheRequestedGrid) {
  UniformRotor rotor;
  rotor.twist_rad = deg(-8.0);
  rotor.root_cutout_r_R = 0.2;
  const double lambda_i = 0.03;
  const RotorModel model(rotor.input(), prescribed_inflow(lambda_i));
  const Controls c = cruise_controls();
  const double mu = 0.2;
  const FlightCondition f = forward_flight(rotor, mu, 4.0);
  SolveOptions options;
  options.output_grid = airloads::DiskGrid::uniform(0.2, 1.0, 9, 36);  // 36 divides 72 steps
  const RotorSolution s = model.solve(c, f, options);
  const airloads::DiskGrid& g = *options.output_grid;
  ASSERT_TRUE(s.sections && s.inflow && s.induced_inflow && s.total_airloads);
  EXPECT_EQ(s.total_airloads->grid, g);
  const double tip_speed = rotor.omega_rad_s * rotor.radius_m;
  const double lambda_inf =
      f.free_stream_speed_m_s * std::sin(f.disk_angle_of_attack_rad) / tip_speed;
  EXPECT_NEAR(s.free_stream_inflow_ratio, lambda_inf, 1e-14);
  for (Eigen::Index k = 0; k < 36; ++k) {
    const double psi = g.psi_rad(static_cast<std::size_t>(k));
    for (Eigen::Index i = 0; i < 9; ++i) {
      const double r = g.r_R()(i);
      // No pitch-flap coupling: theta = theta_0 + theta_tw(r) + theta_1c cos + theta_1s sin.
      const double theta = c.collective_rad + rotor.twist_rad * r +
                           c.cyclic_cos_rad * std::cos(psi) + c.cyclic_sin_rad * std::sin(psi);
      EXPECT_NEAR(s.sections->pitch_rad.values(i, k), theta, 1e-12);
      EXPECT_NEAR(s.induced_inflow->inflow_ratio(i, k), lambda_i, 1e-12);
      EXPECT_NEAR(s.inflow->inflow_ratio(i, k), lambda_i + lambda_inf, 1e-12);
      // The flap map is blade 1's flap angle at that azimuth (grid azimuths are integration steps).
      EXPECT_DOUBLE_EQ(s.sections->flap_rad.values(i, k), s.flap_history_rad[2 * k]);
    }
  }
  // U_T = Omega r cos(beta) + V cos(alpha) sin(psi): advancing side at psi = 90 deg (k = 9).
  const double beta = s.flap_history_rad[18];
  EXPECT_NEAR(s.sections->tangential_velocity_m_s.values(8, 9),
              tip_speed * (std::cos(beta) + mu * std::cos(f.disk_angle_of_attack_rad)),
              1e-9 * tip_speed);
  EXPECT_GT(s.sections->mach.values(8, 9), s.sections->mach.values(8, 27));
}

// A lag hinge with a damper: the drag lags the blade back (zeta_0 > 0, positive against the
// rotation) by about the drag moment over the centrifugal stiffness, Johnson 1980 §9.3:
// zeta_0 = -Q_aero/(I Omega^2 nu_zeta^2) with the lead-lag moment of the in-plane forces.
TEST(RotorModel, LagHingeLagsTheBladeBack) {
  UniformRotor rotor;
  rotor.cd0 = 0.012;
  const double e = 0.06 * rotor.radius_m;
  rotor.hub.flap_hinge_offset_m = e;
  rotor.hub.lag_hinge = true;
  rotor.hub.lag_hinge_offset_m = e;
  RotorModelInput input = rotor.input();
  ComprehensiveSettings settings = prescribed_inflow(0.04);
  settings.max_revolutions = 200;
  {
    const RotorModel probe(input, settings);
    const double I = probe.dynamics().flap_inertia_kg_m2();
    input.hub.lag_damper_Nm_s_rad = 0.3 * I * rotor.omega_rad_s;  // 15 % critical
  }
  const RotorModel model(input, settings);
  Controls c;
  c.collective_rad = deg(8.0);
  const RotorSolution s = model.solve(c, hover());
  ASSERT_FALSE(s.lag_rad.cosine.empty());
  EXPECT_GT(s.lag_rad.mean(), 0.0);
  // Lag moment balance about the hinge: sum over the outboard blade of (r - e) F_x equals
  // e S Omega^2 sin(zeta) (nu_zeta^2 = (3/2) e/(R - e) for the uniform blade). The in-plane
  // forces' moment about the hinge is Q/N_b minus e times the in-plane shear; with the shear
  // ~ Q/(N_b r_eff) that is Q/N_b (1 - e/r_eff), r_eff ~ 0.75 R: 10 %.
  const double I = model.dynamics().flap_inertia_kg_m2();
  const double nu2 = 1.5 * e / (rotor.radius_m - e);
  const double zeta0 = s.torque_Nm / rotor.blades * (1.0 - e / (0.75 * rotor.radius_m)) /
                       (I * rotor.omega_rad_s * rotor.omega_rad_s * nu2);
  EXPECT_NEAR(s.lag_rad.mean() / zeta0, 1.0, 0.1);
}

// A teetering rotor flaps as one body: blade 1's flap is beta_p + q with q odd in psi, so the
// coning is the precone; the first harmonics follow Johnson's solution with beta_0 = beta_p
// (2 % as for the articulated rotor).
TEST(RotorModel, TeeteringRotorFlapsAboutItsPrecone) {
  UniformRotor rotor;
  rotor.blades = 2;
  rotor.lock_number = 6.0;
  rotor.twist_rad = -0.08;
  rotor.hub.type = HubType::teetering;
  rotor.hub.precone_rad = deg(2.0);
  const double lambda = 0.02;
  const RotorModel model(rotor.input(), prescribed_inflow(lambda));
  Controls c;
  c.collective_rad = 0.12;
  c.cyclic_cos_rad = 0.04;
  c.cyclic_sin_rad = -0.05;
  const double mu = 0.2;
  const RotorSolution s = model.solve(c, forward_flight(rotor, mu, 0.0));
  EXPECT_NEAR(s.flap_rad.mean(), rotor.hub.precone_rad, 1e-6);
  const double beta1c = -((8.0 / 3.0) * mu * c.collective_rad + 2.0 * mu * rotor.twist_rad -
                          2.0 * mu * lambda + (1.0 + 1.5 * mu * mu) * c.cyclic_sin_rad) /
                        (1.0 - 0.5 * mu * mu);
  const double beta1s =
      c.cyclic_cos_rad - (4.0 / 3.0) * mu * rotor.hub.precone_rad / (1.0 + 0.5 * mu * mu);
  EXPECT_NEAR(s.flap_rad.cos1() / beta1c, 1.0, 2e-2);
  EXPECT_NEAR(s.flap_rad.sin1() / beta1s, 1.0, 2e-2);
  EXPECT_EQ(s.periodic_state.coordinates.size(), 1u);
}

TEST(RotorModel, RejectsBadInput) {
  UniformRotor rotor;
  ComprehensiveSettings settings;
  settings.inflow_model = "vortex-lattice";
  EXPECT_THROW(RotorModel(rotor.input(), settings), InflowInputError);
  // The model must refuse the input with a ComprehensiveInputError at `location` naming `value`.
  const auto expect_rejected = [](const RotorModelInput& in, const ComprehensiveSettings& s,
                                  const std::string& location, const std::string& value) {
    try {
      const RotorModel model(in, s);
      ADD_FAILURE() << location << " = " << value << " accepted";
    } catch (const ComprehensiveInputError& error) {
      EXPECT_EQ(error.location(), location);
      EXPECT_EQ(error.value(), value);
    }
  };
  settings = ComprehensiveSettings{};
  settings.azimuth_steps = 4;
  expect_rejected(rotor.input(), settings, "/azimuth_steps", "4");
  settings = ComprehensiveSettings{};
  settings.mass_flow_window_steps = 0;
  expect_rejected(rotor.input(), settings, "/mass_flow_window_steps", "0");
  RotorModelInput in = rotor.input();
  in.geometry.sections[1].airfoil = "sc1095";
  expect_rejected(in, ComprehensiveSettings{}, "/geometry/sections/1/airfoil", "sc1095");
  const RotorModel model(rotor.input(), prescribed_inflow(0.02));
  FlightCondition f = hover();
  f.atmosphere.density_kg_m3 = -1.0;
  EXPECT_THROW(model.solve(Controls{}, f), ComprehensiveInputError);
  Controls c;
  c.collective_rad = std::nan("");
  EXPECT_THROW(model.solve(c, hover()), ComprehensiveInputError);
}

// One input-error type for the module, and numerical failure kept apart from it: a caller that
// backs off on ComprehensiveSolveError (the trim, the model's own inflow start-up) cannot swallow
// bad input, which reaches the CLI as exit 2 (numerical failure: exit 1).
TEST(RotorModel, InputAndNumericalErrorsAreDistinctTypes) {
  static_assert(std::is_same_v<InflowInputError, ComprehensiveInputError>);
  static_assert(std::is_base_of_v<InputError, ComprehensiveInputError>);
  static_assert(std::is_base_of_v<ComprehensiveSolveError, PeriodicResponseError>);
  static_assert(!std::is_base_of_v<InputError, ComprehensiveSolveError>);
  // A bad inflow option is the module's input error, also when the inflow model throws it.
  UniformRotor rotor;
  ComprehensiveSettings settings;
  settings.inflow_model = "uniform";
  settings.inflow_options.relaxation = 2.0;
  EXPECT_THROW(RotorModel(rotor.input(), settings), ComprehensiveInputError);
}

// The figure of merit compares with ideal hover power: defined in hover, NaN in forward flight.
TEST(RotorModel, FigureOfMeritOnlyInHover) {
  UniformRotor rotor;
  rotor.cd0 = 0.01;
  const RotorModel model(rotor.input(), prescribed_inflow(0.03));
  Controls c;
  c.collective_rad = deg(8.0);
  const RotorSolution h = model.solve(c, hover());
  EXPECT_TRUE(std::isfinite(h.FM));
  EXPECT_NEAR(h.FM, std::pow(h.CT, 1.5) / (std::sqrt(2.0) * h.CQ), 1e-12);
  EXPECT_TRUE(std::isnan(model.solve(cruise_controls(), forward_flight(rotor, 0.2, 2.0)).FM));
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
