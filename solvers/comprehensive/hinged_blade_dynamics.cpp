#include "solvers/comprehensive/hinged_blade_dynamics.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::comprehensive {
namespace {

void require_nonnegative(double value, const char* location, const char* unit) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw ComprehensiveInputError("", location, number_for_message(value),
                                  std::string("a finite number >= 0 (") + unit + ")");
}

// k x v for the shaft axis k.
Eigen::Vector3d k_cross(const Eigen::Vector3d& v) {
  return {-v.y(), v.x(), 0.0};
}

// 3-point Gauss-Legendre rule on [a, b]: exact for polynomials of degree <= 5.
template <typename Add>
void gauss3(double a, double b, Add add) {
  const double x[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double half = 0.5 * (b - a);
  const double mid = 0.5 * (b + a);
  for (int i = 0; i < 3; ++i)
    add(mid + half * x[i], half * w[i]);
}

}  // namespace

HingedBladeDynamics::HingedBladeDynamics(const RotorModelInput& input)
    : type_(input.hub.type),
      blades_(input.geometry.blades),
      lag_(input.hub.lag_hinge),
      radius_m_(input.geometry.radius_m),
      flap_offset_m_(input.hub.flap_hinge_offset_m),
      lag_offset_m_(input.hub.lag_hinge ? input.hub.lag_hinge_offset_m
                                        : input.hub.flap_hinge_offset_m),
      flap_spring_(input.hub.flap_spring_Nm_rad),
      flap_damper_(input.hub.flap_damper_Nm_s_rad),
      lag_spring_(input.hub.lag_spring_Nm_rad),
      lag_damper_(input.hub.lag_damper_Nm_s_rad),
      precone_rad_(input.hub.precone_rad),
      pitch_flap_ratio_(std::tan(input.hub.pitch_flap_delta3_rad)) {
  const HubProperties& hub = input.hub;
  if (!(radius_m_ > 0.0) || !std::isfinite(radius_m_))
    throw ComprehensiveInputError("", "/geometry/radius_m", number_for_message(radius_m_),
                                  "a radius > 0 (m)");
  if (blades_ < 1)
    throw ComprehensiveInputError("", "/geometry/blades", std::to_string(blades_),
                                  "at least 1 blade");
  require_nonnegative(hub.flap_hinge_offset_m, "/hub/flap_hinge_offset_m", "m");
  require_nonnegative(hub.flap_spring_Nm_rad, "/hub/flap_spring_Nm_rad", "N m/rad");
  require_nonnegative(hub.flap_damper_Nm_s_rad, "/hub/flap_damper_Nm_s_rad", "N m s/rad");
  require_nonnegative(hub.lag_spring_Nm_rad, "/hub/lag_spring_Nm_rad", "N m/rad");
  require_nonnegative(hub.lag_damper_Nm_s_rad, "/hub/lag_damper_Nm_s_rad", "N m s/rad");
  if (!std::isfinite(hub.precone_rad) || std::fabs(hub.precone_rad) >= 0.5 * std::numbers::pi)
    throw ComprehensiveInputError("", "/hub/precone_rad", number_for_message(hub.precone_rad),
                                  "a finite angle with |precone| < pi/2 (rad)");
  if (!std::isfinite(hub.pitch_flap_delta3_rad) ||
      std::fabs(hub.pitch_flap_delta3_rad) >= 0.5 * std::numbers::pi)
    throw ComprehensiveInputError("", "/hub/pitch_flap_delta3_rad",
                                  number_for_message(hub.pitch_flap_delta3_rad),
                                  "a finite angle with |delta_3| < pi/2 (rad)");
  if (flap_offset_m_ >= radius_m_)
    throw ComprehensiveInputError(
        "", "/hub/flap_hinge_offset_m", number_for_message(flap_offset_m_),
        "an offset below the rotor radius " + number_for_message(radius_m_) + " m");
  if (lag_) {
    require_nonnegative(hub.lag_hinge_offset_m, "/hub/lag_hinge_offset_m", "m");
    if (lag_offset_m_ < flap_offset_m_ || lag_offset_m_ >= radius_m_)
      throw ComprehensiveInputError(
          "", "/hub/lag_hinge_offset_m", number_for_message(lag_offset_m_),
          "an offset from the flap hinge offset " + number_for_message(flap_offset_m_) +
              " m up to the rotor radius (the lag hinge is outboard of the flap hinge)");
  }
  if (type_ == HubType::teetering) {
    if (blades_ != 2)
      throw ComprehensiveInputError("", "/geometry/blades", std::to_string(blades_),
                                    "2 blades for a teetering hub");
    if (flap_offset_m_ != 0.0)
      throw ComprehensiveInputError("", "/hub/flap_hinge_offset_m",
                                    number_for_message(flap_offset_m_),
                                    "0 for a teetering hub (the teeter hinge is on the shaft)");
    if (lag_)
      throw ComprehensiveInputError("", "/hub/lag_hinge", "true",
                                    "false for a teetering hub (no lag hinges)");
  }

  // Blade mass: uniform from the flap hinge to the tip.
  const BladeMassProperties& mass = input.mass;
  if (mass.mass_per_length_kg_m.has_value() == mass.lock_number.has_value())
    throw ComprehensiveInputError("", "/mass",
                                  mass.lock_number ? "both mass_per_length and lock_number"
                                                   : "neither mass_per_length nor lock_number",
                                  "exactly one of mass_per_length_kg_m and lock_number");
  const double length = radius_m_ - flap_offset_m_;
  if (mass.mass_per_length_kg_m) {
    const double m = *mass.mass_per_length_kg_m;
    if (!(m > 0.0) || !std::isfinite(m))
      throw ComprehensiveInputError("", "/mass/mass_per_length_kg_m", number_for_message(m),
                                    "a mass per length > 0 (kg/m)");
    mass_per_length_kg_m_ = m;
  } else {
    const double gamma = *mass.lock_number;
    if (!(gamma > 0.0) || !std::isfinite(gamma))
      throw ComprehensiveInputError("", "/mass/lock_number", number_for_message(gamma),
                                    "a Lock number > 0");
    if (!(mass.lock_lift_slope_per_rad > 0.0) || !std::isfinite(mass.lock_lift_slope_per_rad))
      throw ComprehensiveInputError("", "/mass/lock_lift_slope_per_rad",
                                    number_for_message(mass.lock_lift_slope_per_rad),
                                    "a lift slope > 0 (1/rad)");
    if (!(mass.lock_density_kg_m3 > 0.0) || !std::isfinite(mass.lock_density_kg_m3))
      throw ComprehensiveInputError("", "/mass/lock_density_kg_m3",
                                    number_for_message(mass.lock_density_kg_m3),
                                    "a density > 0 (kg/m^3)");
    // gamma = rho a c R^4 / I_beta with c the thrust-weighted chord sigma_e pi R / N_b.
    const double chord_m =
        input.geometry.thrust_weighted_solidity() * std::numbers::pi * radius_m_ / blades_;
    if (!(chord_m > 0.0))
      throw ComprehensiveInputError("", "/geometry/sections", number_for_message(chord_m),
                                    "blade sections with a chord > 0 (needed by the Lock number)");
    const double inertia = mass.lock_density_kg_m3 * mass.lock_lift_slope_per_rad * chord_m *
                           std::pow(radius_m_, 4) / gamma;
    mass_per_length_kg_m_ = 3.0 * inertia / (length * length * length);
  }
  flap_inertia_kg_m2_ = mass_per_length_kg_m_ * length * length * length / 3.0;

  // Mass points: exact Gauss rules on the rigid segments between the hinges and outboard.
  const double m = mass_per_length_kg_m_;
  auto add = [this, m](double r, double w) { mass_points_.push_back({r, m * w}); };
  if (lag_offset_m_ > flap_offset_m_) gauss3(flap_offset_m_, lag_offset_m_, add);
  gauss3(lag_offset_m_, radius_m_, add);

  per_blade_ = lag_ ? 2 : 1;
  coordinates_ = type_ == HubType::teetering ? 1 : per_blade_ * static_cast<std::size_t>(blades_);
}

std::string HingedBladeDynamics::coordinate_name(std::size_t index) const {
  if (type_ == HubType::teetering) return "teeter";
  const std::size_t blade = index / per_blade_ + 1;
  const bool is_lag = lag_ && index % per_blade_ == 1;
  return "blade " + std::to_string(blade) + (is_lag ? " lag" : " flap");
}

HingedBladeDynamics::Pose HingedBladeDynamics::pose(int blade, std::span<const double> q,
                                                    std::span<const double> dq) const {
  Pose p{};
  if (type_ == HubType::teetering) {
    const double sign = blade == 0 ? 1.0 : -1.0;
    p.flap = precone_rad_ + sign * q[0];
    p.flap_rate = dq.empty() ? 0.0 : sign * dq[0];
  } else {
    const std::size_t i = static_cast<std::size_t>(blade) * per_blade_;
    p.flap = q[i];
    p.flap_rate = dq.empty() ? 0.0 : dq[i];
    if (lag_) {
      p.lag = q[i + 1];
      p.lag_rate = dq.empty() ? 0.0 : dq[i + 1];
    }
  }
  p.cb = std::cos(p.flap);
  p.sb = std::sin(p.flap);
  // Without a lag hinge zeta = 0: its cos and sin are not evaluated (the march forms three
  // poses per blade and derivative evaluation).
  p.cz = lag_ ? std::cos(p.lag) : 1.0;
  p.sz = lag_ ? std::sin(p.lag) : 0.0;
  p.e1 = {p.cb, 0.0, p.sb};
  p.e3 = {-p.sb, 0.0, p.cb};
  p.span = p.cz * p.e1 - p.sz * unit_j_;
  p.forward = p.sz * p.e1 + p.cz * unit_j_;
  return p;
}

HingedBladeDynamics::PointKinematics HingedBladeDynamics::point(const Pose& ps, double r) const {
  PointKinematics k;
  const double e = flap_offset_m_;
  if (r < e) {
    // Part of the hub: rotates with the shaft only.
    k.p = {r, 0.0, 0.0};
    k.dp.setZero();
    k.J_flap.setZero();
    k.J_lag.setZero();
    k.h.setZero();
    k.span = &unit_i_;
    k.forward = &unit_j_;
    k.normal = &unit_k_;
    k.segment = 0;
    return k;
  }
  if (r < lag_offset_m_) {
    const double a = r - e;
    k.p = Eigen::Vector3d(e, 0.0, 0.0) + a * ps.e1;
    k.J_flap = a * ps.e3;
    k.J_lag.setZero();
    k.dp = k.J_flap * ps.flap_rate;
    k.h = -a * ps.flap_rate * ps.flap_rate * ps.e1;
    k.span = &ps.e1;
    k.forward = &unit_j_;
    k.normal = &ps.e3;
    k.segment = 1;
    return k;
  }
  const double d = lag_offset_m_ - e;
  const double rho = r - lag_offset_m_;
  const double arm = d + rho * ps.cz;  // distance of the point from the flap hinge axis
  k.p = Eigen::Vector3d(e, 0.0, 0.0) + d * ps.e1 + rho * ps.span;
  k.J_flap = arm * ps.e3;
  k.J_lag = -rho * ps.forward;
  k.dp = k.J_flap * ps.flap_rate + k.J_lag * ps.lag_rate;
  // p'' - J q'' = -arm b'^2 e1 - rho z'^2 e_s - 2 rho sin z z' b' e3 (docs/comprehensive.md §3).
  k.h = -arm * ps.flap_rate * ps.flap_rate * ps.e1 - rho * ps.lag_rate * ps.lag_rate * ps.span -
        2.0 * rho * ps.sz * ps.lag_rate * ps.flap_rate * ps.e3;
  k.span = &ps.span;
  k.forward = &ps.forward;
  k.normal = &ps.e3;
  k.segment = 2;
  return k;
}

BladeAngles HingedBladeDynamics::blade_angles(int blade, std::span<const double> q,
                                              std::span<const double> dq) const {
  const Pose p = pose(blade, q, dq);
  return {p.flap, p.flap_rate, p.lag, p.lag_rate};
}

void HingedBladeDynamics::section_motion(int blade, std::span<const double> q,
                                         std::span<const double> dq, double omega_rad_s,
                                         std::span<const BladeStation> stations,
                                         std::span<SectionMotion> out) const {
  const Pose ps = pose(blade, q, dq);
  // Kinematic pitch-flap coupling: theta -= tan(delta_3) (beta - beta_p).
  const double pitch = -pitch_flap_ratio_ * (ps.flap - precone_rad_);
  const double e = flap_offset_m_;
  const double d = lag_offset_m_ - e;
  const Eigen::Vector3d hinge(e, 0.0, 0.0);
  // Outboard of the lag hinge (point()): p = e i + d e1 + rho e_s,
  // dp/dpsi = (d + rho cos z) b' e3 - rho z' e_t.
  const Eigen::Vector3d lag_hinge = hinge + d * ps.e1;
  const Eigen::Vector3d flap_velocity = omega_rad_s * ps.flap_rate * ps.e3;
  const Eigen::Vector3d lag_velocity = -omega_rad_s * ps.lag_rate * ps.forward;
  for (std::size_t n = 0; n < stations.size(); ++n) {
    const double r = stations[n].radius_m;
    SectionMotion& m = out[n];
    if (r >= lag_offset_m_) {
      const double rho = r - lag_offset_m_;
      m.position_m = lag_hinge + rho * ps.span;
      m.velocity_m_s = (d + rho * ps.cz) * flap_velocity + rho * lag_velocity;
      m.span = ps.span;
      m.forward = ps.forward;
      m.normal = ps.e3;
      m.pitch_rad = pitch;
    } else {
      const PointKinematics k = point(ps, r);
      m.position_m = k.p;
      m.velocity_m_s = omega_rad_s * k.dp;
      m.span = *k.span;
      m.forward = *k.forward;
      m.normal = *k.normal;
      m.pitch_rad = k.segment == 0 ? 0.0 : pitch;
    }
  }
}

void HingedBladeDynamics::add_generalized_forces(int blade, std::span<const double> q,
                                                 std::span<const BladeStation> stations,
                                                 std::span<const SectionLoad> loads,
                                                 std::span<double> Q) const {
  const Pose ps = pose(blade, q, {});  // angles only: no rates
  double q_flap = 0.0;
  double q_lag = 0.0;
  // Virtual work: dp/dbeta = arm e3, dp/dzeta = -rho e_t (outboard of the lag hinge); the
  // rotation Jacobians are -j for flap and -e3 for lag (flap turns the section about -j, lag
  // about the flapped normal, see the header).
  const double d = lag_offset_m_ - flap_offset_m_;
  for (std::size_t n = 0; n < stations.size(); ++n) {
    const double r = stations[n].radius_m;
    if (r < flap_offset_m_) continue;  // hub: no virtual displacement
    const double w = stations[n].width_m;
    const SectionLoad& l = loads[n];
    const double f_normal = l.force_N_per_m.dot(ps.e3);
    const double m_flap = -l.moment_Nm_per_m.y();
    if (r >= lag_offset_m_) {
      const double rho = r - lag_offset_m_;
      q_flap += w * ((d + rho * ps.cz) * f_normal + m_flap);
      q_lag += w * (-rho * l.force_N_per_m.dot(ps.forward) - l.moment_Nm_per_m.dot(ps.e3));
    } else {
      q_flap += w * ((r - flap_offset_m_) * f_normal + m_flap);
    }
  }
  if (type_ == HubType::teetering) {
    Q[0] += blade == 0 ? q_flap : -q_flap;
    return;
  }
  const std::size_t i = static_cast<std::size_t>(blade) * per_blade_;
  Q[i] += q_flap;
  if (lag_) Q[i + 1] += q_lag;
}

void HingedBladeDynamics::hinge_inertia(const Pose& ps, double mass[2][2], double force[2]) const {
  mass[0][0] = mass[0][1] = mass[1][0] = mass[1][1] = 0.0;
  force[0] = force[1] = 0.0;
  for (const MassPoint& mp : mass_points_) {
    const PointKinematics k = point(ps, mp.radius_m);
    // Inertial acceleration/Omega^2 without the J q'' part: h + 2 k x p' + k x (k x p).
    const Eigen::Vector3d a = k.h + 2.0 * k_cross(k.dp) + k_cross(k_cross(k.p));
    mass[0][0] += mp.mass_kg * k.J_flap.squaredNorm();
    force[0] -= mp.mass_kg * k.J_flap.dot(a);
    if (lag_ && k.segment == 2) {
      const double coupling = mp.mass_kg * k.J_flap.dot(k.J_lag);
      mass[0][1] += coupling;
      mass[1][0] += coupling;
      mass[1][1] += mp.mass_kg * k.J_lag.squaredNorm();
      force[1] -= mp.mass_kg * k.J_lag.dot(a);
    }
  }
}

void HingedBladeDynamics::accelerations(std::span<const double> q, std::span<const double> dq,
                                        double omega_rad_s, std::span<const double> Q,
                                        std::span<double> ddq) const {
  const double omega2 = omega_rad_s * omega_rad_s;
  double mass[2][2];
  double force[2];
  if (type_ == HubType::teetering) {
    // Both blades in the teeter coordinate: blade 1 flap = beta_p + q, blade 2 = beta_p - q.
    double total_mass = 0.0;
    double total_force = 0.0;
    for (int b = 0; b < 2; ++b) {
      hinge_inertia(pose(b, q, dq), mass, force);
      total_mass += mass[0][0];
      total_force += b == 0 ? force[0] : -force[0];
    }
    const double spring = -flap_spring_ * q[0] - flap_damper_ * omega_rad_s * dq[0];
    ddq[0] = (total_force + (Q[0] + spring) / omega2) / total_mass;
    return;
  }
  for (int b = 0; b < blades_; ++b)
    own_accelerations(b, q, dq, omega_rad_s, Q, ddq);
}

void HingedBladeDynamics::blade_accelerations(int blade, std::span<const double> q,
                                              std::span<const double> dq, double omega_rad_s,
                                              std::span<const double> Q,
                                              std::span<double> ddq) const {
  if (type_ == HubType::teetering) {  // one shared coordinate
    accelerations(q, dq, omega_rad_s, Q, ddq);
    return;
  }
  own_accelerations(blade, q, dq, omega_rad_s, Q, ddq);
}

void HingedBladeDynamics::own_accelerations(int b, std::span<const double> q,
                                            std::span<const double> dq, double omega_rad_s,
                                            std::span<const double> Q,
                                            std::span<double> ddq) const {
  const double omega2 = omega_rad_s * omega_rad_s;
  double mass[2][2];
  double force[2];
  const std::size_t i = static_cast<std::size_t>(b) * per_blade_;
  const Pose ps = pose(b, q, dq);
  hinge_inertia(ps, mass, force);
  const double flap_moment =
      Q[i] - flap_spring_ * (ps.flap - precone_rad_) - flap_damper_ * omega_rad_s * ps.flap_rate;
  const double f0 = force[0] + flap_moment / omega2;
  if (!lag_) {
    ddq[i] = f0 / mass[0][0];
    return;
  }
  const double lag_moment =
      Q[i + 1] - lag_spring_ * ps.lag - lag_damper_ * omega_rad_s * ps.lag_rate;
  const double f1 = force[1] + lag_moment / omega2;
  const double det = mass[0][0] * mass[1][1] - mass[0][1] * mass[1][0];
  ddq[i] = (mass[1][1] * f0 - mass[0][1] * f1) / det;
  ddq[i + 1] = (mass[0][0] * f1 - mass[1][0] * f0) / det;
}

void HingedBladeDynamics::initial_state(double coning_rad, std::span<double> q,
                                        std::span<double> dq) const {
  for (std::size_t i = 0; i < coordinates_; ++i) {
    q[i] = 0.0;
    dq[i] = 0.0;
  }
  if (type_ == HubType::teetering) return;  // the coning is the fixed precone
  for (int b = 0; b < blades_; ++b)
    q[static_cast<std::size_t>(b) * per_blade_] = coning_rad;
}

double HingedBladeDynamics::flap_frequency_squared_per_rev2(double omega_rad_s) const {
  // nu^2 = 1 + e S_beta/I_beta + K_beta/(I_beta Omega^2), uniform blade from the hinge.
  const double length = radius_m_ - flap_offset_m_;
  const double first_moment = mass_per_length_kg_m_ * length * length / 2.0;
  const double inertia = flap_inertia_kg_m2_ * (type_ == HubType::teetering ? 2.0 : 1.0);
  const double spring = flap_spring_ / (omega_rad_s * omega_rad_s);
  return 1.0 + flap_offset_m_ * first_moment / flap_inertia_kg_m2_ + spring / inertia;
}

}  // namespace rotorcouple::comprehensive
