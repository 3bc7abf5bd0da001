#pragma once
// The Caradonna-Tung hover rotor (NASA TM-81232, 1981) for the rotor-model tests: the measured
// (pressure-integrated) C_T at 5, 8 and 12 deg collective and the measured tip Mach numbers, the
// rotor, and the annulus BEMT reference with Prandtl's tip loss. Data:
// tests/data/reference/caradonna_tung_1981_geometry.csv and _ct_measured.csv; NACA 0012 table
// tests/data/reference/naca0012_mbdyn.c81 (provenance in tests/data/reference/README.md).

#include <cmath>
#include <memory>
#include <string>

#include "airloads/airfoil_io.hpp"
#include "test_rotor_cases.hpp"

namespace rotorcouple::comprehensive::testing {

struct CaradonnaTungPoint {
  double collective_deg, rpm, tip_mach, CT;
  bool misprint_suspected = false;
};

// caradonna_tung_1981_ct_measured.csv, the rows with a tip Mach number (Figs. 3-5). The 5 deg,
// 2268 rpm value printed as 0.0200 is taken as 0.00200 (CT_interpreted) and flagged.
inline constexpr CaradonnaTungPoint caradonna_tung_measured[] = {
    {5, 1250, 0.434, 0.00213}, {5, 1750, 0.607, 0.00218},  {5, 2268, 0.794, 0.00200, true},
    {8, 1250, 0.439, 0.00459}, {8, 1750, 0.612, 0.00455},  {8, 2250, 0.794, 0.00462},
    {8, 2500, 0.877, 0.00473}, {12, 1250, 0.433, 0.00796}, {12, 1750, 0.610, 0.00807},
    {12, 2279, 0.794, 0.00792}};

inline std::shared_ptr<const airloads::AirfoilTable> naca0012_table() {
  static const std::shared_ptr<const airloads::AirfoilTable> table =
      std::make_shared<const airloads::AirfoilTable>(airloads::load_airfoil_table(
          std::string(ROTORCOUPLE_TEST_DATA_DIR) + "/reference/naca0012_mbdyn.c81"));
  return table;
}

inline constexpr double caradonna_tung_radius_m = 1.143;
inline constexpr double caradonna_tung_chord_m = 0.1905;      // R/6 (aspect ratio 6)
inline constexpr double caradonna_tung_root_cutout_m = 0.15;  // not stated in the report

// Two untwisted, untapered blades, R = 1.143 m, c = R/6 (geometry csv). The blades are
// cantilevered with 0.5 deg precone; modelled as articulated at the shaft with a Lock number of 5
// (the coning changes hover thrust by cos(beta) only: 0.01 % at 2.5 deg). The root cutout is not
// stated in the report; 0.15 m (0.13 R) as in examples/caradonna-tung (0.2 R changes C_T by
// 0.5 %).
inline RotorModelInput caradonna_tung_rotor(double rpm, const std::string& tip_loss) {
  RotorModelInput in;
  in.geometry.name = "caradonna-tung";
  in.geometry.blades = 2;
  in.geometry.radius_m = caradonna_tung_radius_m;
  in.geometry.root_cutout_m = caradonna_tung_root_cutout_m;
  const double root_r_R = caradonna_tung_root_cutout_m / caradonna_tung_radius_m;
  in.geometry.sections = {{root_r_R, caradonna_tung_chord_m, 0.0, "naca0012"},
                          {1.0, caradonna_tung_chord_m, 0.0, "naca0012"}};
  in.hub.precone_rad = deg(0.5);
  in.mass.lock_number = 5.0;
  in.omega_rad_s = rpm * 2.0 * pi / 60.0;
  in.airfoils["naca0012"] = naca0012_table();
  in.tip_loss = airloads::TipLoss::from_name(tip_loss);
  return in;
}

// Sea-level density and the speed of sound that gives the measured tip Mach number.
inline FlightCondition caradonna_tung_hover(const CaradonnaTungPoint& p) {
  FlightCondition f;
  const double tip_speed = p.rpm * 2.0 * pi / 60.0 * caradonna_tung_radius_m;
  f.atmosphere =
      airloads::atmosphere_from_density_and_speed_of_sound(1.225, tip_speed / p.tip_mach);
  return f;
}

inline double caradonna_tung_CT(const CaradonnaTungPoint& p, const ComprehensiveSettings& settings,
                                const std::string& tip_loss) {
  const RotorModel model(caradonna_tung_rotor(p.rpm, tip_loss), settings);
  Controls c;
  c.collective_rad = deg(p.collective_deg);
  return model.solve(c, caradonna_tung_hover(p)).CT;
}

// Annulus BEMT with Prandtl's tip loss in the momentum balance (formula sheet §2 and §3;
// Leishman 2006 §3.3): per annulus lambda = sqrt((sigma a/(16F))^2 + sigma a theta r/(8F)) -
// sigma a/(16F), F = (2/pi) acos(exp(-(N_b/2)(1 - r)/lambda)) iterated, dC_T = (sigma a/2)(theta
// r^2 - lambda r) dr from the root cutout to the tip. The lift slope a is the NACA 0012 table's at
// the annulus Mach number r M_tip (secant through 0 and 2 deg: the table is linear there), so that
// the reference sees the same airfoil as the lifting-line model. Midpoint rule on 2000 annuli.
inline double caradonna_tung_bemt_CT(const CaradonnaTungPoint& p) {
  const double sigma = 2.0 * caradonna_tung_chord_m / (pi * caradonna_tung_radius_m);
  const double theta = deg(p.collective_deg);
  const double root = caradonna_tung_root_cutout_m / caradonna_tung_radius_m;
  const airloads::AirfoilTable& table = *naca0012_table();
  constexpr int annuli = 2000;
  const double dr = (1.0 - root) / annuli;
  double ct = 0.0;
  for (int i = 0; i < annuli; ++i) {
    const double r = root + (i + 0.5) * dr;
    const double a = table.coefficients(deg(2.0), r * p.tip_mach).cl / deg(2.0);
    double F = 1.0, lambda = 0.0;
    for (int it = 0; it < 200; ++it) {
      const double A = sigma * a / (16.0 * F);
      const double next = std::sqrt(A * A + sigma * a * theta * r / (8.0 * F)) - A;
      constexpr double half_blades = 1.0;  // N_b/2
      F = (2.0 / pi) * std::acos(std::exp(-half_blades * (1.0 - r) / next));
      const bool settled = std::fabs(next - lambda) < 1e-14;
      lambda = next;
      if (settled) break;
    }
    ct += 0.5 * sigma * a * (theta * r * r - lambda * r) * dr;
  }
  return ct;
}

// The finite-state model of the asserted comparison: Peters-He with the blade-passage harmonics of
// a two-bladed rotor in hover (m = 0, 2, 4, 6, 8 carry its loading; 8 harmonics, 6 radial
// functions each), 72 steps, 40 uniform elements.
inline ComprehensiveSettings caradonna_tung_peters_he() {
  ComprehensiveSettings s;
  s.inflow_model = "peters-he";
  s.inflow_options.max_harmonic = 8;
  s.inflow_options.radial_functions = 6;
  return s;
}

}  // namespace rotorcouple::comprehensive::testing
