// The summary `rotorcouple check` prints: solidity, tip speed and Mach numbers, advance ratio,
// disk loading, Lock number, flap inertia and frequency, checked against hand calculations from
// the case data and the airfoil table's tabulated values.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "airloads/angle_units.hpp"
#include "coupler/case_summary.hpp"
#include "tests/coupler/coupler_test_support.hpp"

using namespace rotorcouple::coupler;

namespace {
using rotorcouple::coupler::test::data_dir;
using rotorcouple::coupler::test::source_dir;
constexpr double pi = std::numbers::pi;
using rotorcouple::airloads::rad_per_deg;

// cl of the NACA 0012 C81 table (examples/data/naca0012.c81, same numbers as
// tests/data/reference/naca0012_mbdyn.c81) at alpha = +2 deg: the table is antisymmetric in
// alpha there, so the +-2 deg secant is cl(2 deg)/(2 deg). Tabulated Mach numbers 0.3, 0.4, 0.5
// carry 0.220, 0.228, 0.247.
double naca0012_cl_2deg(double mach) {
  if (mach <= 0.4) return 0.220 + (mach - 0.3) / 0.1 * (0.228 - 0.220);
  return 0.228 + (mach - 0.4) / 0.1 * (0.247 - 0.228);
}
}  // namespace

TEST(CaseSummary, CaradonnaTungHover) {
  const Case c = load_case(source_dir / "examples/caradonna-tung/hover-8deg.json");
  const CaseSummary s = summarize(c);
  ASSERT_EQ(s.rotors.size(), 1u);
  const RotorSummary& r = s.rotors[0];
  const double R = 1.143, chord = 0.1905, omega = 1250.0 * 2.0 * pi / 60.0;
  // Rectangular blade: sigma = N c/(pi R) = 0.1061 (data file's derived value); exact quadrature.
  EXPECT_NEAR(r.solidity, 2.0 * chord / (pi * R), 1e-14);
  EXPECT_NEAR(r.solidity, 0.1061, 5e-5);
  EXPECT_NEAR(r.thrust_weighted_solidity, r.solidity, 1e-14);
  EXPECT_NEAR(r.tip_speed_m_s, omega * R, 1e-12);
  EXPECT_NEAR(r.tip_speed_m_s, 150.0, 0.5);  // "Omega R = 150 m/s" (TM-81232 Figs 14-16)
  // ISA + 0.89 K: a = sqrt(gamma R_air T); the tip Mach number printed with the data is 0.439.
  const double a = std::sqrt(1.4 * 287.05287 * (288.15 + 0.89));
  EXPECT_NEAR(r.tip_mach, omega * R / a, 1e-12);
  EXPECT_NEAR(r.tip_mach, 0.439, 1e-4);
  EXPECT_DOUBLE_EQ(r.advancing_tip_mach, r.tip_mach);  // hover
  EXPECT_DOUBLE_EQ(r.advance_ratio, 0.0);
  EXPECT_DOUBLE_EQ(r.freestream_inflow_ratio, 0.0);
  EXPECT_NEAR(r.disk_area_m2, pi * R * R, 1e-12);
  // Lift-curve slope from the table at the 3/4-radius Mach number (bilinear table interpolation
  // reproduces the linear interpolation in Mach between tabulated entries exactly).
  EXPECT_NEAR(r.lift_slope_mach, 0.75 * r.tip_mach, 1e-15);
  EXPECT_NEAR(r.lift_slope_per_rad, naca0012_cl_2deg(r.lift_slope_mach) / (2.0 * rad_per_deg),
              1e-10);
  EXPECT_TRUE(r.lock_number_given);
  EXPECT_DOUBLE_EQ(r.lock_number, 3.0);
  const double rho = c.atmosphere.state.density_kg_m3;
  const double inertia = rho * r.lift_slope_per_rad * chord * std::pow(R, 4) / 3.0;
  EXPECT_NEAR(r.flap_inertia_kg_m2, inertia, 1e-12 * inertia);
  // The example's flap spring was chosen for nu_beta = 3/rev (its description): nu^2 = 1 + K/(I
  // Omega^2) with no hinge offset; 0.01 covers rounding the spring to 1.15e5 N m/rad.
  EXPECT_NEAR(r.flap_frequency_per_rev, std::sqrt(1.0 + 115000.0 / (inertia * omega * omega)),
              1e-12);
  EXPECT_NEAR(r.flap_frequency_per_rev, 3.0, 0.01);
  // CT target 0.00459 -> T = CT rho A (Omega R)^2.
  ASSERT_TRUE(r.thrust_N.has_value());
  const double thrust = 0.00459 * rho * pi * R * R * std::pow(omega * R, 2);
  EXPECT_NEAR(*r.thrust_N, thrust, 1e-9 * thrust);
  EXPECT_NEAR(*r.thrust_coefficient, 0.00459, 1e-15);
  EXPECT_NEAR(*r.disk_loading_N_m2, thrust / (pi * R * R), 1e-9);
  EXPECT_NEAR(*r.thrust_coefficient_over_solidity, 0.00459 / r.solidity, 1e-15);
  EXPECT_NEAR(*r.ideal_hover_induced_velocity_m_s, std::sqrt(thrust / (2.0 * rho * pi * R * R)),
              1e-12);
}

TEST(CaseSummary, Uh60aForwardFlight) {
  const Case c = load_case(source_dir / "examples/uh60a/forward-flight-mu0.3.json");
  const RotorSummary r = summarize(c).rotors.at(0);
  const double R = 8.178, omega = 27.0, V = 66.33, tilt = 3.0 * rad_per_deg;
  // GENHEL lists sigma = 0.0821 for c = 0.527 m (Table 1 via the data file).
  EXPECT_NEAR(r.solidity, 4.0 * 0.527 / (pi * R), 1e-14);
  EXPECT_NEAR(r.solidity, 0.0821, 1e-4);
  // Level fuselage, shaft 3 deg forward: the disk sees alpha = 3 deg, mu = V cos(alpha)/(Omega R)
  // = 0.3 (the speed was rounded to 0.01 m/s: |d mu| < 5e-5).
  EXPECT_NEAR(r.advance_ratio, V * std::cos(tilt) / (omega * R), 1e-12);
  EXPECT_NEAR(r.advance_ratio, 0.3, 1e-4);
  EXPECT_NEAR(r.freestream_inflow_ratio, V * std::sin(tilt) / (omega * R), 1e-12);
  EXPECT_NEAR(r.disk_angle_of_attack_rad, tilt, 1e-12);
  const double a = c.atmosphere.state.speed_of_sound_m_s;
  EXPECT_NEAR(a, 340.294, 1e-3);  // ISA sea level (analytic_check_values.csv)
  EXPECT_NEAR(r.advancing_tip_mach, (omega * R + V * std::cos(tilt)) / a, 1e-12);
  // Articulated, e = 0.381 m, no spring: nu^2 = 1 + (3/2) e/(R - e) (uniform blade).
  const double e = 0.381;
  EXPECT_NEAR(r.flap_frequency_per_rev, std::sqrt(1.0 + 1.5 * e / (R - e)), 1e-12);
  EXPECT_DOUBLE_EQ(r.lock_number, 8.1936);
  // Thrust target 72951 N (16400 lb): CT = T/(rho A (Omega R)^2) = 0.00581.
  EXPECT_NEAR(*r.thrust_coefficient, 72951.0 / (1.225 * pi * R * R * std::pow(omega * R, 2)), 1e-7);
  EXPECT_NEAR(*r.thrust_coefficient, 0.00581, 1e-5);
}

TEST(CaseSummary, LockNumberFromMassPerLength) {
  const Case c = load_case(data_dir / "cases/full.json");
  const CaseSummary s = summarize(c);
  const RotorSummary& front = s.rotors.at(0);
  // Uniform 10 kg/m from the hinge (e = 0.25 m) to the tip (R = 5 m): I = m (R - e)^3 / 3.
  const double inertia = 10.0 * std::pow(5.0 - 0.25, 3) / 3.0;
  EXPECT_NEAR(front.flap_inertia_kg_m2, inertia, 1e-12);
  EXPECT_FALSE(front.lock_number_given);
  // Omega R = 200 m/s, a = 340 m/s: the slope is read at M = 0.75 * 200/340.
  EXPECT_NEAR(front.lift_slope_mach, 0.75 * 200.0 / 340.0, 1e-15);
  const double slope = naca0012_cl_2deg(front.lift_slope_mach) / (2.0 * rad_per_deg);
  EXPECT_NEAR(front.lift_slope_per_rad, slope, 1e-10);
  // gamma = rho a c R^4 / I with c the solidity-equivalent chord sigma pi R / N_b.
  const double chord = front.solidity * pi * 5.0 / 4.0;
  EXPECT_NEAR(front.reference_chord_m, chord, 1e-15);
  EXPECT_NEAR(front.lock_number, 1.2 * slope * chord * std::pow(5.0, 4) / inertia, 1e-10);
  // Flap frequency with hinge offset and spring: nu^2 = 1 + 1.5 e/(R - e) + K/(I Omega^2).
  EXPECT_NEAR(front.flap_frequency_per_rev,
              std::sqrt(1.0 + 1.5 * 0.25 / 4.75 + 1000.0 / (inertia * 1600.0)), 1e-12);
  // The rear rotor is teetering without a spring: nu = 1.
  EXPECT_DOUBLE_EQ(s.rotors.at(1).flap_frequency_per_rev, 1.0);
  // Its shaft is canted 5 deg to starboard; the wind V (cos 4, 0, -sin 4) deg splits into a part
  // along the shaft (0, sin 5, cos 5) and the rest in the disk plane.
  const double along = -30.0 * std::sin(4.0 * rad_per_deg) * std::cos(5.0 * rad_per_deg);
  const double tip = 500.0 * 2.0 * pi / 60.0 * 3.0;
  EXPECT_NEAR(s.rotors[1].freestream_inflow_ratio, -along / tip, 1e-12);
  EXPECT_NEAR(s.rotors[1].advance_ratio, std::sqrt(900.0 - along * along) / tip, 1e-12);
  // Thrust target of the rear rotor, CT target of the front one.
  EXPECT_DOUBLE_EQ(*s.rotors[1].thrust_N, 4000.0);
  EXPECT_NEAR(*front.thrust_N, 0.006 * 1.2 * pi * 25.0 * 200.0 * 200.0, 1e-8);
}

TEST(CaseSummary, JsonAndTextForms) {
  const Case c = load_case(source_dir / "examples/caradonna-tung/hover-8deg.json");
  nlohmann::json j;
  to_json(j, summarize(c));
  EXPECT_EQ(j["name"], "caradonna-tung-8deg");
  ASSERT_EQ(j["rotors"].size(), 1u);
  EXPECT_NEAR(j["rotors"][0]["tip_mach"].get<double>(), 0.439, 1e-4);
  EXPECT_NEAR(j["rotors"][0]["CT"].get<double>(), 0.00459, 1e-15);
  EXPECT_EQ(j["rotors"][0]["lock_number_source"], "given");
  EXPECT_EQ(j["trim"], "newton: CT(main) = 0.00459 by collective(main)");
  const std::string text = summary_text(summarize(c));
  EXPECT_NE(text.find("tip Mach 0.439"), std::string::npos) << text;
  EXPECT_NE(text.find("solidity 0.1061"), std::string::npos) << text;
  EXPECT_NE(text.find("Lock number 3 (given)"), std::string::npos) << text;

  // Without a thrust target the disk loading is null, not a number.
  const Case no_trim = load_case(data_dir / "cases/inflow_coupling.json");
  nlohmann::json k;
  to_json(k, summarize(no_trim));
  EXPECT_TRUE(k["rotors"][0]["thrust_N"].is_null());
  EXPECT_TRUE(k["rotors"][0]["disk_loading_N_m2"].is_null());
  EXPECT_NE(summary_text(summarize(no_trim)).find("disk loading: no thrust or CT target"),
            std::string::npos);
}

TEST(CaseSummary, TheLbmRotorModelIsNamed) {
  nlohmann::json disk, lines;
  to_json(disk, summarize(load_case(source_dir / "examples/caradonna-tung/coupled.json")));
  EXPECT_EQ(disk["cfd"], "lbm");
  EXPECT_EQ(disk["cfd_rotor_model"], "disk");
  const Case l = load_case(source_dir / "examples/actuator-line/caradonna-tung-8deg.json");
  to_json(lines, summarize(l));
  EXPECT_EQ(lines["cfd_rotor_model"], "actuator-line");
  EXPECT_NE(summary_text(summarize(l)).find("cfd: lbm (one actuator line per blade)"),
            std::string::npos);
  // Other solvers have no rotor model.
  nlohmann::json none;
  to_json(none, summarize(load_case(source_dir / "examples/actuator-disk/hover-uniform-fv.json")));
  EXPECT_FALSE(none.contains("cfd_rotor_model"));
}
