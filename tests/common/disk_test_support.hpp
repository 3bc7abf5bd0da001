#pragma once
// Rotor states for the actuator-disk flow tests of every CFD solver (tests/lbm, tests/fv): a
// rectangular rotor with a uniform exchange grid, zero blade motion (pitch = collective + twist),
// and a linear NACA-0012-like airfoil.

#include <cmath>
#include <numbers>
#include <string>

#include "airloads/actuator_disk.hpp"
#include "airloads/rotor_disk.hpp"

namespace rotorcouple::test {

inline airloads::RotorGeometry rectangular_rotor(double radius_m, int blades, double chord_m,
                                                 double root_r_R = 0.1) {
  airloads::RotorGeometry g;
  g.name = "test rotor";
  g.blades = blades;
  g.radius_m = radius_m;
  g.root_cutout_m = root_r_R * radius_m;
  g.sections = {{root_r_R, chord_m, 0.0, "linear"}, {1.0, chord_m, 0.0, "linear"}};
  return g;
}

// cl = 2 pi alpha (|alpha| < 12 deg, flat beyond), cd = 0.01, cm = 0, Mach independent.
inline airloads::AirfoilTable linear_airfoil() {
  airloads::AirfoilTable t;
  t.name = "linear";
  const double stall = 12.0;
  t.cl.alpha_deg = {-180.0, -stall, stall, 180.0};
  t.cl.mach = {0.0};
  const double cl_stall = 2.0 * std::numbers::pi * stall * std::numbers::pi / 180.0;
  t.cl.values = {0.0, -cl_stall, cl_stall, 0.0};
  t.cd.alpha_deg = {-180.0, 180.0};
  t.cd.mach = {0.0};
  t.cd.values = {0.01, 0.01};
  t.cm.alpha_deg = {-180.0, 180.0};
  t.cm.mach = {0.0};
  t.cm.values = {0.0, 0.0};
  return t;
}

inline airloads::DiskField constant_field(const airloads::DiskGrid& grid, double value) {
  return airloads::DiskField{
      grid, Eigen::ArrayXXd::Constant(static_cast<Eigen::Index>(grid.n_r()),
                                      static_cast<Eigen::Index>(grid.n_psi()), value)};
}

// A state that passes airloads::validate: pitch = collective + twist, no flap, U_T = Omega r,
// U_P = uniform lambda Omega R.
inline airloads::RotorDiskState disk_state(const airloads::RotorGeometry& g,
                                           const airloads::DiskGrid& grid, double omega_rad_s,
                                           double thrust_N, double collective_rad = 0.1,
                                           double lambda = 0.05) {
  airloads::RotorDiskState s;
  s.geometry = g;
  s.airfoils.emplace("linear", linear_airfoil());
  s.omega_rad_s = omega_rad_s;
  s.collective_rad = collective_rad;
  s.thrust_N = thrust_N;
  s.grid = grid;
  const auto nr = static_cast<Eigen::Index>(grid.n_r());
  s.motion.pitch_rad = constant_field(grid, collective_rad);
  for (Eigen::Index i = 0; i < nr; ++i)
    s.motion.pitch_rad.values.row(i) += g.twist_rad(grid.r_R(static_cast<std::size_t>(i)));
  s.motion.flap_rad = constant_field(grid, 0.0);
  s.motion.flap_rate_rad_s = constant_field(grid, 0.0);
  s.motion.lag_rad = constant_field(grid, 0.0);
  s.motion.tangential_velocity_m_s = constant_field(grid, 0.0);
  for (Eigen::Index i = 0; i < nr; ++i)
    s.motion.tangential_velocity_m_s.values.row(i) =
        omega_rad_s * g.radius_m * grid.r_R(static_cast<std::size_t>(i));
  s.motion.perpendicular_velocity_m_s = constant_field(grid, lambda * omega_rad_s * g.radius_m);
  s.motion.radial_velocity_m_s = constant_field(grid, 0.0);
  s.total_airloads = airloads::AirloadMap::zeros(grid);
  s.inflow = airloads::InflowMap::zeros(grid);
  s.inflow.inflow_ratio.setConstant(lambda);
  return s;
}

// The test oracle for forward flight: Glauert's momentum inflow of a level disk (alpha = 0),
// lambda = C_T / (2 sqrt(mu^2 + lambda^2)) (Leishman 2006, Eq. 2.128), by damped fixed-point
// iteration. Written here rather than taken from the comprehensive module so that the CFD tests
// check against an independent statement of the theory.
inline double glauert_inflow(double mu, double CT) {
  double lambda = std::sqrt(CT / 2.0);
  for (int n = 0; n < 200; ++n)
    lambda = 0.5 * lambda + 0.5 * CT / (2.0 * std::sqrt(mu * mu + lambda * lambda));
  return lambda;
}

// Area-weighted mean inflow ratio over the loaded annulus [root, tip] of a rotor, from the flow
// field itself: the disk-normal air velocity (+ down through the disk) at n_r x n_psi midpoints
// in r and psi of the disk plane, weighted by r dr dpsi, over the tip speed. Glauert's and
// momentum theory's inflow is this area mean. The exchange-grid mean (inflow_ratio_mean: 20
// stations, 24 azimuths) is a coarse quadrature of it, and for a disk edge-on to the wind a
// biased one: its psi = 0 and psi = pi rays lie on the wind axis, i.e. in the downstream wake
// of the root cutout's own trailing vortex pair, whose upwash between the two vortices is
// strong (in linear theory of this disk, 24 azimuths give 0.92 of the 144-azimuth mean outboard,
// docs/fv.md "Forward flight"). Flow: any solver with velocity_m_s(case-frame point).
template <class Flow>
double area_mean_inflow_ratio(const Flow& flow, const airloads::RotorGeometry& geometry,
                              double root_r_R, double tip_speed_m_s, int n_r = 190,
                              int n_psi = 144) {
  const airloads::HubFrame frame = airloads::HubFrame::of(geometry);
  const Eigen::Vector3d axis = frame.thrust_axis();
  double sum = 0.0, weight = 0.0;
  for (int i = 0; i < n_r; ++i) {
    const double r = geometry.radius_m * (root_r_R + (1.0 - root_r_R) * (i + 0.5) / n_r);
    for (int k = 0; k < n_psi; ++k) {
      const double psi = 2.0 * std::numbers::pi * (k + 0.5) / n_psi;
      sum -= flow.velocity_m_s(frame.point_m(r, psi)).dot(axis) * r;
      weight += r;
    }
  }
  return sum / weight / tip_speed_m_s;
}

// Blade-element momentum theory in hover: per station the annulus momentum balance
// p_z(r) = 2 rho v(r)^2 (Leishman, "Principles of Helicopter Aerodynamics", 2nd ed., §3.4)
// solved for the induced velocity v by bisection, with the blade-element load of the same
// BladeElementDisk the CFD uses. Returns CT.
inline double bemt_thrust_coefficient(const airloads::RotorDiskState& st,
                                      const airloads::AtmosphereState& atm) {
  // The rotor's tip loss as a lift factor: annulus momentum with the same loss the comprehensive
  // model applies (the inflow treatments of docs/tip-treatment.md are the CFD's, not BEMT's).
  const airloads::BladeElementDisk be(
      st, atm, airloads::DiskTipTreatment{airloads::DiskTipModel::lift_factor});
  const airloads::DiskGrid& grid = st.grid;
  const double tip = st.tip_speed_m_s();
  const double rho = atm.density_kg_m3;
  airloads::DiskLoad load = airloads::DiskLoad::zeros(grid);
  for (std::size_t i = 0; i < grid.n_r(); ++i) {
    double lo = 0.0, hi = 0.3 * tip;
    for (int it = 0; it < 60; ++it) {
      const double v = 0.5 * (lo + hi);
      const double pz = be.evaluate(i, 0, Eigen::Vector3d(0.0, 0.0, -v)).thrust_Pa;
      (pz > 2.0 * rho * v * v ? lo : hi) = v;
    }
    load.thrust_Pa.row(static_cast<Eigen::Index>(i))
        .setConstant(be.evaluate(i, 0, Eigen::Vector3d(0.0, 0.0, -0.5 * (lo + hi))).thrust_Pa);
  }
  const double radius = st.geometry.radius_m;
  return airloads::integrate(load, radius).thrust_N /
         (rho * std::numbers::pi * radius * radius * tip * tip);
}

inline airloads::FlowConditions sea_level(
    const Eigen::Vector3d& wind_m_s = Eigen::Vector3d::Zero()) {
  airloads::FlowConditions c;
  c.atmosphere = airloads::atmosphere_from_density_and_speed_of_sound(1.225, 340.3);
  c.wind_m_s = wind_m_s;
  return c;
}

// Area mean of the exchange-grid inflow over the stations from r_min_R outward (weights r dr on
// the uniform grid): the disk away from the hub, whose sampling points inside a hub body see the
// air at rest (the bodies-in-hover tests of both solvers).
inline double outboard_mean_inflow(const airloads::RotorDiskResult& result, double r_min_R) {
  const airloads::DiskGrid& grid = result.inflow.grid;
  double sum = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < grid.n_r(); ++i) {
    const double r = grid.r_R(i);
    if (r < r_min_R) continue;
    sum += r * result.inflow.inflow_ratio.row(static_cast<Eigen::Index>(i)).mean();
    weight += r;
  }
  return sum / weight;
}

}  // namespace rotorcouple::test
