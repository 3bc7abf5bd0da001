// Rigid hinged blades (solvers/comprehensive/hinged_blade_dynamics.hpp): rotating natural
// frequencies, virtual work of section loads, kinematics and input checks.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "solvers/comprehensive/hinged_blade_dynamics.hpp"
#include "test_rotor_cases.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

// Linearised in-vacuo equations at q = q_eq, q' = 0: q'' = -K (q - q_eq) - C q', from central
// differences of accelerations(); returns the stiffness matrix K (per rev^2).
std::vector<double> stiffness(const BladeDynamics& d, double omega, std::vector<double> q0) {
  const std::size_t n = d.coordinate_count();
  std::vector<double> K(n * n), dq(n, 0.0), Q(n, 0.0), plus(n), minus(n);
  const double h = 1e-6;
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<double> q = q0;
    q[j] = q0[j] + h;
    d.accelerations(q, dq, omega, Q, plus);
    q[j] = q0[j] - h;
    d.accelerations(q, dq, omega, Q, minus);
    for (std::size_t i = 0; i < n; ++i)
      K[i * n + j] = -(plus[i] - minus[i]) / (2.0 * h);
  }
  return K;
}

// Rotating flap frequency of a uniform blade hinged at e (Johnson, Helicopter Theory 1980,
// §9.2; formula sheet §8): nu_beta^2 = 1 + (3/2) e/(1 - e). The model integrates the blade's
// mass exactly (Gauss rule), so the linearisation reproduces it to the finite-difference error
// (1e-9); 0.5 % is the requirement.
TEST(BladeDynamics, RotatingFlapFrequencyWithHingeOffset) {
  for (const double e : {0.0, 0.04659, 0.1}) {
    UniformRotor rotor;
    rotor.hub.flap_hinge_offset_m = e * rotor.radius_m;
    const HingedBladeDynamics d(rotor.input());
    const std::vector<double> K = stiffness(d, rotor.omega_rad_s, std::vector<double>(4, 0.0));
    const double nu2 = 1.0 + 1.5 * e / (1.0 - e);
    EXPECT_NEAR(K[0] / nu2, 1.0, 5e-3) << "e/R " << e;
    EXPECT_NEAR(d.flap_frequency_squared_per_rev2(rotor.omega_rad_s) / nu2, 1.0, 1e-12);
    // Blades are independent: no coupling between blade 1 and blade 2.
    EXPECT_NEAR(K[1], 0.0, 1e-9);
  }
}

// The same frequency measured from the free response: a small initial flap, no air, integrated
// with RK4 at 720 steps per revolution; the period from the zero crossings of beta. RK4's phase
// error at this step is 1e-9 per cycle, the crossing interpolation O(h^2) ~ 1e-6: 0.5 %.
TEST(BladeDynamics, FreeFlapResponseOscillatesAtTheRotatingFrequency) {
  UniformRotor rotor;
  const double e = 0.08;
  rotor.hub.flap_hinge_offset_m = e * rotor.radius_m;
  const HingedBladeDynamics d(rotor.input());
  const std::size_t n = d.coordinate_count();
  std::vector<double> y(2 * n, 0.0), k1(2 * n), k2(2 * n), k3(2 * n), k4(2 * n), t(2 * n),
      Q(n, 0.0);
  y[0] = 1e-3;
  auto f = [&](const std::vector<double>& s, std::vector<double>& ds) {
    std::span<const double> q(s.data(), n), dq(s.data() + n, n);
    std::copy(dq.begin(), dq.end(), ds.begin());
    d.accelerations(q, dq, rotor.omega_rad_s, Q, std::span<double>(ds.data() + n, n));
  };
  const double h = 2.0 * pi / 720.0;
  std::vector<double> crossings;
  for (int step = 0; step < 720 * 6; ++step) {
    f(y, k1);
    for (std::size_t i = 0; i < y.size(); ++i)
      t[i] = y[i] + 0.5 * h * k1[i];
    f(t, k2);
    for (std::size_t i = 0; i < y.size(); ++i)
      t[i] = y[i] + 0.5 * h * k2[i];
    f(t, k3);
    for (std::size_t i = 0; i < y.size(); ++i)
      t[i] = y[i] + h * k3[i];
    f(t, k4);
    const double before = y[0];
    for (std::size_t i = 0; i < y.size(); ++i)
      y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if (before > 0.0 && y[0] <= 0.0) crossings.push_back(h * (step + before / (before - y[0])));
  }
  ASSERT_GE(crossings.size(), 4u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double nu = 2.0 * pi / period;
  EXPECT_NEAR(nu / std::sqrt(1.0 + 1.5 * e / (1.0 - e)), 1.0, 5e-3);
}

// A hinge spring adds K_beta/(I_beta Omega^2) to nu_beta^2 (Johnson 1980, §9.2), and precone is
// the spring's zero: the blade's static flap in vacuum is beta_p nu_s^2/nu^2 with
// nu_s^2 = K/(I Omega^2) (the centrifugal term pulls it towards the rotor plane).
TEST(BladeDynamics, FlapSpringAndPreconeOfAHinglessBlade) {
  UniformRotor rotor;
  const double e = 0.1;
  rotor.hub.type = HubType::hingeless;
  rotor.hub.flap_hinge_offset_m = e * rotor.radius_m;
  rotor.hub.precone_rad = deg(2.5);
  const HingedBladeDynamics probe(rotor.input());
  const double I = probe.flap_inertia_kg_m2();
  const double nu_s2 = 0.3;
  rotor.hub.flap_spring_Nm_rad = nu_s2 * I * rotor.omega_rad_s * rotor.omega_rad_s;
  const HingedBladeDynamics d(rotor.input());
  const double nu2 = 1.0 + 1.5 * e / (1.0 - e) + nu_s2;
  const std::vector<double> K = stiffness(d, rotor.omega_rad_s, std::vector<double>(4, 0.0));
  EXPECT_NEAR(K[0] / nu2, 1.0, 1e-6);
  // Static equilibrium in vacuum: q'' = 0 at beta = beta_p nu_s^2/nu^2 (small-angle: the
  // centrifugal moment is sin(b)cos(b) + e' sin(b), 0.1 % off its linearisation at 1.2 deg).
  const double beta_eq = rotor.hub.precone_rad * nu_s2 / nu2;
  std::vector<double> q(4, beta_eq), dq(4, 0.0), Q(4, 0.0), ddq(4);
  d.accelerations(q, dq, rotor.omega_rad_s, Q, ddq);
  EXPECT_NEAR(ddq[0], 0.0, 1e-3 * nu2 * beta_eq);
}

// Lag frequency with coincident flap and lag hinges at e: nu_zeta^2 = (3/2) e/(1 - e) (Johnson
// 1980, §9.3), plus K_zeta/(I_zeta Omega^2) with a lag spring; flap and lag are uncoupled at
// zero deflection.
TEST(BladeDynamics, RotatingLagFrequency) {
  UniformRotor rotor;
  const double e = 0.05;
  rotor.hub.flap_hinge_offset_m = e * rotor.radius_m;
  rotor.hub.lag_hinge = true;
  rotor.hub.lag_hinge_offset_m = e * rotor.radius_m;
  const HingedBladeDynamics probe(rotor.input());
  const double I = probe.flap_inertia_kg_m2();  // = I_zeta for coincident hinges
  rotor.hub.lag_spring_Nm_rad = 0.04 * I * rotor.omega_rad_s * rotor.omega_rad_s;
  const HingedBladeDynamics d(rotor.input());
  ASSERT_EQ(d.coordinate_count(), 8u);
  const std::vector<double> K = stiffness(d, rotor.omega_rad_s, std::vector<double>(8, 0.0));
  EXPECT_NEAR(K[1 * 8 + 1] / (1.5 * e / (1.0 - e) + 0.04), 1.0, 1e-6);
  EXPECT_NEAR(K[0] / (1.0 + 1.5 * e / (1.0 - e)), 1.0, 1e-6);
  EXPECT_NEAR(K[0 * 8 + 1], 0.0, 1e-8);
  EXPECT_EQ(d.coordinate_name(1), "blade 1 lag");
  EXPECT_EQ(d.coordinate_name(2), "blade 2 flap");
}

// One blade's accelerations (the blade-symmetric march's) are those of the whole rotor's
// equations for that blade: bit for bit, the same arithmetic. A teetering rotor's one shared
// coordinate comes from the whole system.
TEST(BladeDynamics, OneBladesAccelerationsAreTheRotorsForThatBlade) {
  UniformRotor rotor;
  rotor.hub.flap_hinge_offset_m = 0.05 * rotor.radius_m;
  rotor.hub.lag_hinge = true;
  rotor.hub.lag_hinge_offset_m = 0.08 * rotor.radius_m;
  rotor.hub.lag_spring_Nm_rad = 1e3;
  const HingedBladeDynamics d(rotor.input());
  const std::size_t n = d.coordinate_count();
  ASSERT_EQ(n, 8u);
  std::vector<double> q(n), dq(n), Q(n), all(n), one(n);
  for (std::size_t i = 0; i < n; ++i) {
    q[i] = 0.01 * static_cast<double>(i + 1) - 0.03;
    dq[i] = 0.002 * static_cast<double>(i) - 0.005;
    Q[i] = 50.0 * static_cast<double>(i % 3) - 40.0;
  }
  d.accelerations(q, dq, rotor.omega_rad_s, Q, all);
  for (int b = 0; b < rotor.blades; ++b) {
    d.blade_accelerations(b, q, dq, rotor.omega_rad_s, Q, one);
    const std::size_t i = static_cast<std::size_t>(b) * d.coordinates_per_blade();
    EXPECT_EQ(one[i], all[i]) << "blade " << b << " flap";
    EXPECT_EQ(one[i + 1], all[i + 1]) << "blade " << b << " lag";
  }
  UniformRotor teeter;
  teeter.blades = 2;
  teeter.hub.type = HubType::teetering;
  const HingedBladeDynamics t(teeter.input());
  const std::vector<double> tq{0.02}, tdq{-0.01}, tQ{30.0};
  std::vector<double> t_all(1), t_one(1);
  t.accelerations(tq, tdq, teeter.omega_rad_s, tQ, t_all);
  t.blade_accelerations(1, tq, tdq, teeter.omega_rad_s, tQ, t_one);
  EXPECT_EQ(t_one[0], t_all[0]);
}

// A teetering rotor has one coordinate; its natural frequency is 1/rev whatever the precone
// (both blades' centrifugal moments about the teeter axis add up to 2 I cos(2 beta_p) q).
TEST(BladeDynamics, TeeteringRotorFlapsAtOnePerRev) {
  UniformRotor rotor;
  rotor.blades = 2;
  rotor.hub.type = HubType::teetering;
  rotor.hub.precone_rad = deg(2.0);
  const HingedBladeDynamics d(rotor.input());
  ASSERT_EQ(d.coordinate_count(), 1u);
  EXPECT_FALSE(d.independent_identical_blades());
  const std::vector<double> K = stiffness(d, rotor.omega_rad_s, {0.0});
  EXPECT_NEAR(K[0], std::cos(2.0 * rotor.hub.precone_rad), 1e-6);
  // The blades flap in opposition about the coning: beta_1 = beta_p + q, beta_2 = beta_p - q.
  const std::vector<double> q{0.01}, dq{0.0};
  EXPECT_NEAR(d.blade_angles(0, q, dq).flap_rad, rotor.hub.precone_rad + 0.01, 1e-15);
  EXPECT_NEAR(d.blade_angles(1, q, dq).flap_rad, rotor.hub.precone_rad - 0.01, 1e-15);
}

// Virtual work: a uniform normal load p (N/m) on a blade hinged at e gives the flap moment
// int_e^R p (r - e) dr = p (R - e)^2/2 exactly for midpoint elements (the integrand is linear),
// and a pitching moment M' (about the span) adds nothing to the flap coordinate when there is no
// lag. On a teetering rotor the two blades' moments enter with opposite signs.
TEST(BladeDynamics, GeneralizedForcesAreTheVirtualWorkOfTheSectionLoads) {
  UniformRotor rotor;
  const double e = 0.05 * rotor.radius_m;
  rotor.hub.flap_hinge_offset_m = e;
  const RotorModelInput input = rotor.input();
  const HingedBladeDynamics d(input);
  const AirfoilLookups airfoils = make_airfoil_lookups(input.airfoils);
  const BladeStations elements = make_blade_elements(input, airfoils, 40, ElementSpacing::cosine);
  const std::vector<double> q{0.05, 0.0, 0.0, 0.0}, dq(4, 0.0);
  std::vector<SectionMotion> motion(elements.size());
  d.section_motion(0, q, dq, rotor.omega_rad_s, elements.stations, motion);
  std::vector<SectionLoad> loads(elements.size());
  const double p = 120.0;
  for (std::size_t k = 0; k < loads.size(); ++k) {
    loads[k].force_N_per_m = p * motion[k].normal;
    loads[k].moment_Nm_per_m = 7.0 * motion[k].span;
  }
  std::vector<double> Q(4, 0.0);
  d.add_generalized_forces(0, q, elements.stations, loads, Q);
  const double R = rotor.radius_m;
  // Elements inboard of the hinge (none here: no root cutout but e > 0) carry load to the hub
  // directly; the split element is integrated by its midpoint (error ~ width^2).
  EXPECT_NEAR(Q[0] / (p * (R - e) * (R - e) / 2.0), 1.0, 2e-3);
  EXPECT_DOUBLE_EQ(Q[1], 0.0);
}

// Kinematics: a section of a flapped blade sits at e i + (r - e)(cos b i + sin b k) and moves
// with (r - e) beta_dot along the flapped normal.
TEST(BladeDynamics, SectionPositionAndVelocityOfAFlappedBlade) {
  UniformRotor rotor;
  const double e = 0.3;
  rotor.hub.flap_hinge_offset_m = e;
  const RotorModelInput input = rotor.input();
  const HingedBladeDynamics d(input);
  BladeStation s;
  s.radius_m = 4.0;
  const std::vector<BladeStation> stations{s};
  const double beta = 0.1, rate = 0.02;  // rate per rad of azimuth
  const std::vector<double> q{beta, 0, 0, 0}, dq{rate, 0, 0, 0};
  std::vector<SectionMotion> m(1);
  d.section_motion(0, q, dq, rotor.omega_rad_s, stations, m);
  EXPECT_NEAR(m[0].position_m.x(), e + (4.0 - e) * std::cos(beta), 1e-14);
  EXPECT_NEAR(m[0].position_m.z(), (4.0 - e) * std::sin(beta), 1e-14);
  EXPECT_NEAR(m[0].velocity_m_s.z(), rotor.omega_rad_s * rate * (4.0 - e) * std::cos(beta), 1e-12);
  EXPECT_NEAR(m[0].normal.dot(m[0].span), 0.0, 1e-15);
  EXPECT_NEAR(m[0].span.cross(m[0].forward).dot(m[0].normal), 1.0, 1e-15);
}

TEST(BladeDynamics, RejectsInconsistentHubs) {
  UniformRotor rotor;
  rotor.hub.type = HubType::teetering;  // with 4 blades
  EXPECT_THROW(HingedBladeDynamics{rotor.input()}, ComprehensiveInputError);
  rotor.blades = 2;
  rotor.hub.flap_hinge_offset_m = 0.1;
  try {
    const HingedBladeDynamics d(rotor.input());
    FAIL() << "teetering hub with a hinge offset accepted";
  } catch (const ComprehensiveInputError& error) {
    EXPECT_EQ(error.location(), "/hub/flap_hinge_offset_m");
    EXPECT_EQ(error.value(), "0.1");
  }
  UniformRotor lagging;
  lagging.hub.flap_hinge_offset_m = 0.5;
  lagging.hub.lag_hinge = true;
  lagging.hub.lag_hinge_offset_m = 0.2;  // inboard of the flap hinge
  EXPECT_THROW(HingedBladeDynamics{lagging.input()}, ComprehensiveInputError);
  UniformRotor massless;
  RotorModelInput in = massless.input();
  in.mass.mass_per_length_kg_m = 10.0;  // and a Lock number: ambiguous
  EXPECT_THROW(HingedBladeDynamics{in}, ComprehensiveInputError);
}

// gamma = rho a c R^4/I_beta: the mass the model derives from a Lock number gives that Lock
// number back, and a mass per length gives I_beta = m (R - e)^3/3.
TEST(BladeDynamics, LockNumberAndMassPerLengthDefineTheFlapInertia) {
  UniformRotor rotor;
  rotor.lock_number = 6.5;
  rotor.hub.flap_hinge_offset_m = 0.2;
  const RotorModelInput in = rotor.input();
  const HingedBladeDynamics d(in);
  const double chord = in.geometry.sections[0].chord_m;
  EXPECT_NEAR(
      1.225 * rotor.lift_slope * chord * std::pow(rotor.radius_m, 4) / d.flap_inertia_kg_m2(), 6.5,
      1e-12);
  RotorModelInput by_mass = in;
  by_mass.mass.lock_number.reset();
  by_mass.mass.mass_per_length_kg_m = 9.0;
  const HingedBladeDynamics m(by_mass);
  EXPECT_NEAR(m.flap_inertia_kg_m2(), 9.0 * std::pow(rotor.radius_m - 0.2, 3) / 3.0, 1e-10);
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
