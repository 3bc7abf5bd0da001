#include "airloads/actuator_disk.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

// ---- Spreading ---------------------------------------------------------------------------------

double disk_normal_kernel(double normal_m, double width_m) noexcept {
  const double x = normal_m / width_m;
  if (std::fabs(x) > 3.0) return 0.0;
  // erf(3/sqrt 2) = 0.99730...: the mass of the Gaussian inside +-3 w, so that the truncated
  // kernel integrates to one.
  static const double truncated_mass = std::erf(3.0 / std::numbers::sqrt2);
  return std::exp(-0.5 * x * x) / (std::sqrt(2.0 * std::numbers::pi) * width_m * truncated_mass);
}

double disk_radial_edge_factor(double r_m, double root_m, double tip_m, double ramp_m) noexcept {
  if (ramp_m <= 0.0) return (r_m >= root_m && r_m <= tip_m) ? 1.0 : 0.0;
  const double inner = std::clamp((r_m - root_m) / ramp_m + 0.5, 0.0, 1.0);
  const double outer = std::clamp((tip_m - r_m) / ramp_m + 0.5, 0.0, 1.0);
  return std::min(inner, outer);
}

double DiskSpreading::weight(const HubFrame::DiskCoordinates& d) const noexcept {
  const double edge = disk_radial_edge_factor(d.r_m, root_m, tip_m, ramp_m);
  if (edge <= 0.0) return 0.0;
  return edge * disk_normal_kernel(d.normal_m, width_m);
}

// ---- Disk load ---------------------------------------------------------------------------------

DiskLoad DiskLoad::zeros(const DiskGrid& grid) {
  require_nonempty(grid, "DiskLoad::zeros");
  const auto nr = static_cast<Eigen::Index>(grid.n_r());
  const auto np = static_cast<Eigen::Index>(grid.n_psi());
  return DiskLoad{grid, Eigen::ArrayXXd::Zero(nr, np), Eigen::ArrayXXd::Zero(nr, np)};
}

DiskLoad& DiskLoad::operator*=(double factor) {
  thrust_Pa *= factor;
  in_plane_Pa *= factor;
  return *this;
}

void DiskLoad::relax_towards(const DiskLoad& target, double relaxation) {
  require_same_grid(grid, target.grid, "DiskLoad::relax_towards");
  thrust_Pa += relaxation * (target.thrust_Pa - thrust_Pa);
  in_plane_Pa += relaxation * (target.in_plane_Pa - in_plane_Pa);
}

double disk_area_factor(int blades, double r_m) noexcept {
  return blades / (2.0 * std::numbers::pi * r_m);
}

DiskLoad uniform_disk_load(const DiskGrid& grid, double thrust_N, double radius_m) {
  DiskLoad load = DiskLoad::zeros(grid);
  const double area_m2 = annulus_area(grid) * radius_m * radius_m;
  load.thrust_Pa.setConstant(thrust_N / area_m2);
  return load;
}

namespace {

double inflow_angle(const RotorDiskState& state, Eigen::Index i, Eigen::Index k) {
  return std::atan2(state.motion.perpendicular_velocity_m_s.values(i, k),
                    state.motion.tangential_velocity_m_s.values(i, k));
}

}  // namespace

DiskLoad disk_load_from_airloads(const AirloadMap& airloads, const RotorDiskState& state,
                                 const AtmosphereState& atmosphere) {
  require_same_grid(airloads.grid, state.grid, "disk_load_from_airloads");
  DiskLoad load = DiskLoad::zeros(state.grid);
  const RotorGeometry& g = state.geometry;
  for (Eigen::Index i = 0; i < airloads.M2cn.rows(); ++i) {
    const double r_R = state.grid.r_R(static_cast<std::size_t>(i));
    const double chord = g.chord_m(r_R);
    const double factor = disk_area_factor(g.blades, r_R * g.radius_m);
    for (Eigen::Index k = 0; k < airloads.M2cn.cols(); ++k) {
      const MachScaledCoefficients c{airloads.M2cn(i, k), airloads.M2cc(i, k), airloads.M2cm(i, k)};
      const SectionForces f = section_forces_from_mach_scaled(
          c, state.motion.pitch_rad.values(i, k), inflow_angle(state, i, k),
          atmosphere.density_kg_m3, atmosphere.speed_of_sound_m_s, chord);
      load.thrust_Pa(i, k) = factor * f.thrust_N_per_m;
      load.in_plane_Pa(i, k) = factor * f.in_plane_N_per_m;
    }
  }
  return load;
}

AirloadMap airloads_from_disk_load(const DiskLoad& load, const RotorDiskState& state,
                                   const AtmosphereState& atmosphere) {
  require_same_grid(load.grid, state.grid, "airloads_from_disk_load");
  AirloadMap map = AirloadMap::zeros(state.grid);
  const RotorGeometry& g = state.geometry;
  const double a = atmosphere.speed_of_sound_m_s;
  for (Eigen::Index i = 0; i < load.thrust_Pa.rows(); ++i) {
    const double r_R = state.grid.r_R(static_cast<std::size_t>(i));
    const double chord = g.chord_m(r_R);
    const double per_span = 1.0 / disk_area_factor(g.blades, r_R * g.radius_m);
    const double q_c = 0.5 * atmosphere.density_kg_m3 * a * a * chord;
    for (Eigen::Index k = 0; k < load.thrust_Pa.cols(); ++k) {
      const double fz = per_span * load.thrust_Pa(i, k);
      const double fx = per_span * load.in_plane_Pa(i, k);
      const double theta = state.motion.pitch_rad.values(i, k);
      // Inverse of F_z = N' cos(theta) - C' sin(theta), F_x = N' sin(theta) + C' cos(theta)
      // (a rotation by theta, section_aerodynamics.hpp).
      const double normal = fz * std::cos(theta) + fx * std::sin(theta);
      const double chordwise = -fz * std::sin(theta) + fx * std::cos(theta);
      map.M2cn(i, k) = normal / q_c;
      map.M2cc(i, k) = chordwise / q_c;
    }
  }
  return map;
}

DiskTotals integrate(const DiskLoad& load, double radius_m) {
  DiskTotals t;
  t.thrust_N = disk_integral(load.grid, load.thrust_Pa) * radius_m * radius_m;
  // Torque per area = p_x r: the in-plane force opposes the rotation at lever arm r.
  Eigen::ArrayXXd moment = load.in_plane_Pa;
  for (Eigen::Index i = 0; i < moment.rows(); ++i)
    moment.row(i) *= load.grid.r_R(static_cast<std::size_t>(i));
  t.torque_Nm = disk_integral(load.grid, moment) * radius_m * radius_m * radius_m;
  return t;
}

// ---- Blade element at the disk -----------------------------------------------------------------

BladeVelocities blade_velocities(const HubFrame& frame, double omega_rad_s, double r_m,
                                 double psi_rad, double flap_rad, double flap_rate_rad_s,
                                 const Eigen::Vector3d& air_velocity_m_s) noexcept {
  const Eigen::Vector3d e_r = frame.radial_axis(psi_rad);
  const Eigen::Vector3d e_t = frame.tangential_axis(psi_rad);
  const Eigen::Vector3d e_z = frame.thrust_axis();
  const double u_r = air_velocity_m_s.dot(e_r);
  const double u_t = air_velocity_m_s.dot(e_t);
  const double u_z = air_velocity_m_s.dot(e_z);
  BladeVelocities v;
  v.tangential_m_s = omega_rad_s * r_m - u_t;
  v.perpendicular_m_s = -u_z + flap_rad * u_r + r_m * flap_rate_rad_s;
  v.radial_m_s = u_r + flap_rad * u_z;
  return v;
}

BladeElementDisk::BladeElementDisk(const RotorDiskState& state, const AtmosphereState& atmosphere,
                                   const DiskTipTreatment& tip_treatment,
                                   const Eigen::Vector3d& wind_m_s)
    : frame_(state.hub_frame()),
      grid_(state.grid),
      motion_(state.motion),
      tip_loss_(state.tip_loss),
      tip_treatment_(tip_treatment),
      blades_(state.geometry.blades),
      radius_m_(state.geometry.radius_m),
      omega_rad_s_(state.omega_rad_s),
      density_kg_m3_(atmosphere.density_kg_m3),
      speed_of_sound_m_s_(atmosphere.speed_of_sound_m_s) {
  if (tip_treatment_.corrects_inflow()) {
    TipLossParameters p;
    p.prandtl_root_loss = tip_treatment_.root_loss;
    p.root_r_R = grid_.root_r_R();
    prandtl_ = TipLoss::from_name("prandtl", p);
    const Eigen::Vector3d e_z = frame_.thrust_axis();
    wind_climb_m_s_ = -wind_m_s.dot(e_z);
    wind_in_plane_m_s_ = (wind_m_s - wind_m_s.dot(e_z) * e_z).norm();
  }
  const RotorGeometry& g = state.geometry;
  std::vector<std::string> ids;  // airfoil id of tables_[n]
  auto table_index = [&](std::size_t section) {
    const std::string& id = g.sections[section].airfoil;
    const auto it = state.airfoils.find(id);
    if (it == state.airfoils.end()) {
      throw AirloadsInputError("", "/geometry/sections/" + std::to_string(section) + "/airfoil", id,
                               "an airfoil id with a table in the rotor's airfoil set");
    }
    for (std::size_t n = 0; n < ids.size(); ++n) {
      if (ids[n] == id) return n;
    }
    ids.push_back(id);
    tables_.push_back(it->second);
    return tables_.size() - 1;
  };
  if (g.sections.empty()) {
    throw AirloadsInputError("", "/geometry/sections", "no sections",
                             "at least one blade section with an airfoil");
  }
  for (std::size_t i = 0; i < grid_.n_r(); ++i) {
    const SectionProperties p = g.section_at(grid_.r_R(i));
    Station s;
    s.r_m = grid_.r_R(i) * radius_m_;
    s.chord_m = p.chord_m;
    s.inboard = table_index(p.inboard_section);
    s.outboard = s.inboard;
    if (p.outboard_weight > 0.0 && p.inboard_section + 1 < g.sections.size()) {
      const std::size_t outboard = table_index(p.inboard_section + 1);
      if (p.outboard_weight >= 1.0) {
        s.inboard = s.outboard = outboard;
      } else if (outboard != s.inboard) {
        s.outboard = outboard;
        s.outboard_weight = p.outboard_weight;
      }
    }
    stations_.push_back(s);
  }
}

AirfoilCoefficients BladeElementDisk::coefficients(std::size_t station, double alpha_rad,
                                                   double mach) const {
  const Station& s = stations_[station];
  AirfoilCoefficients c = tables_[s.inboard].coefficients(alpha_rad, mach);
  if (s.outboard_weight > 0.0) {
    // Linear blend of the coefficients of the two bracketing sections' tables, as the
    // comprehensive module does (rotor_geometry.hpp: "blended linearly between the two
    // stations' tables").
    const AirfoilCoefficients o = tables_[s.outboard].coefficients(alpha_rad, mach);
    const double w = s.outboard_weight;
    c.cl = (1.0 - w) * c.cl + w * o.cl;
    c.cd = (1.0 - w) * c.cd + w * o.cd;
    c.cm = (1.0 - w) * c.cm + w * o.cm;
  }
  return c;
}

double BladeElementDisk::tip_loss_factor(std::size_t station, double inflow_angle_rad) const {
  return tip_loss_.factor(grid_.r_R(station), inflow_angle_rad, blades_);
}

BladeElementDisk::PointResult BladeElementDisk::evaluate(
    std::size_t station, std::size_t azimuth, const Eigen::Vector3d& air_velocity_m_s) const {
  const auto i = static_cast<Eigen::Index>(station);
  const auto k = static_cast<Eigen::Index>(azimuth);
  const Motion m{motion_.pitch_rad.values(i, k), motion_.flap_rad.values(i, k),
                 motion_.flap_rate_rad_s.values(i, k)};
  return evaluate_motion(station, grid_.psi_rad(azimuth), m, air_velocity_m_s);
}

BladeElementDisk::Motion BladeElementDisk::motion_at(std::size_t station, double psi_rad) const {
  const double n = static_cast<double>(grid_.n_psi());
  double x = psi_rad / (2.0 * std::numbers::pi) * n;  // in azimuth steps
  x -= n * std::floor(x / n);
  const auto k0 = std::min(static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(n) - 1);
  const Eigen::Index k1 = (k0 + 1) % static_cast<Eigen::Index>(n);
  const double w = x - static_cast<double>(k0);
  const auto i = static_cast<Eigen::Index>(station);
  auto at = [&](const DiskField& f) { return (1.0 - w) * f.values(i, k0) + w * f.values(i, k1); };
  return {at(motion_.pitch_rad), at(motion_.flap_rad), at(motion_.flap_rate_rad_s)};
}

BladeElementDisk::PointResult BladeElementDisk::evaluate_at(
    std::size_t station, double psi_rad, const Eigen::Vector3d& air_velocity_m_s) const {
  return evaluate_motion(station, psi_rad, motion_at(station, psi_rad), air_velocity_m_s);
}

BladeElementDisk::PointResult BladeElementDisk::evaluate_motion(
    std::size_t station, double psi_rad, const Motion& motion,
    const Eigen::Vector3d& air_velocity_m_s) const {
  const Station& s = stations_[station];
  const BladeVelocities v = blade_velocities(frame_, omega_rad_s_, s.r_m, psi_rad, motion.flap_rad,
                                             motion.flap_rate_rad_s, air_velocity_m_s);
  SectionFlow flow;
  flow.tangential_velocity_m_s = v.tangential_m_s;
  flow.perpendicular_velocity_m_s = v.perpendicular_m_s;
  flow.radial_velocity_m_s = v.radial_m_s;
  flow.pitch_rad = motion.pitch_rad;
  flow.chord_m = s.chord_m;
  flow.density_kg_m3 = density_kg_m3_;
  flow.speed_of_sound_m_s = speed_of_sound_m_s_;
  if (tip_treatment_.corrects_inflow())
    flow.perpendicular_velocity_m_s = blade_perpendicular_velocity(station, flow);
  const SectionKinematics kin = section_kinematics(flow);
  AirfoilCoefficients c = coefficients(station, kin.alpha_rad, kin.mach);
  // "lift-factor": the rotor's tip loss as a factor on the lift, as in the comprehensive module
  // (tip_loss.hpp). The inflow treatments have put the tip into U_P instead.
  if (tip_treatment_.model == DiskTipModel::lift_factor)
    c.cl *= tip_loss_factor(station, kin.inflow_angle_rad);
  PointResult out;
  out.airloads = section_airloads(kin, c);
  const double factor = disk_area_factor(blades_, s.r_m);
  out.thrust_Pa = factor * out.airloads.forces.thrust_N_per_m;
  out.in_plane_Pa = factor * out.airloads.forces.in_plane_N_per_m;
  return out;
}

double BladeElementDisk::blade_perpendicular_velocity(std::size_t station, SectionFlow flow) const {
  // F = 0 at the tip (and the root) itself: the floor keeps 1/F finite there; the root solve then
  // drives the section to (almost) no load, which is the limit F -> 0.
  constexpr double min_factor = 1e-3;
  const Station& s = stations_[station];
  const double r_R = grid_.r_R(station);
  const double area_factor = disk_area_factor(blades_, s.r_m);
  const double up_sampled = flow.perpendicular_velocity_m_s;
  // The disk's edge deficit, replaced by the momentum inflow (edge-corrected only; 0 otherwise).
  const double edge_deficit = 1.0 - tip_treatment_.edge_response(r_R, grid_.tip_r_R());
  // h(U_P) = U_P - U_P,sampled - (1 - E + 1/F - 1) v_own(p_z(U_P)), with F from the helix angle of
  // the blade's own wake, phi_w = atan((V_n + v_own) / U_T): the trailed sheets descend with the
  // momentum value of the blade's load, not with the local velocity of the disk flow (which the
  // disk's own edge vortex turns into an upwash at the tip, docs/tip-treatment.md). More downwash
  // lowers the load, so v_own, phi_w and 1/F - 1 all fall: h grows monotonically and has one root.
  // (F from the section's own inflow angle would fall as U_P grows and give h several roots.)
  auto h = [&](double up) {
    flow.perpendicular_velocity_m_s = up;
    const SectionKinematics kin = section_kinematics(flow);
    const SectionAirloads a = section_airloads(kin, coefficients(station, kin.alpha_rad, kin.mach));
    const double v_own = momentum_induced_velocity(
        area_factor * a.forces.thrust_N_per_m, density_kg_m3_, wind_in_plane_m_s_, wind_climb_m_s_);
    const double wake_angle = std::atan2(wind_climb_m_s_ + v_own, flow.tangential_velocity_m_s);
    const double F = std::max(prandtl_.factor(r_R, wake_angle, blades_), min_factor);
    return up - up_sampled - (edge_deficit + 1.0 / F - 1.0) * v_own;
  };
  const double scale = std::max(std::fabs(flow.tangential_velocity_m_s), 1e-6);
  double a = up_sampled, ha = h(a);
  if (ha == 0.0) return a;
  // Bracket: step away from the sampled value against the sign of h, doubling the step.
  double step = (ha < 0.0 ? 1.0 : -1.0) * 0.01 * scale;
  double b = a + step, hb = h(b);
  for (int n = 0; n < 60 && (ha < 0.0) == (hb < 0.0); ++n) {
    a = b;
    ha = hb;
    step *= 2.0;
    b = a + step;
    hb = h(b);
  }
  if ((ha < 0.0) == (hb < 0.0)) return up_sampled;  // no sign change: leave the section as sampled
  // Illinois regula falsi (Dowell & Jarratt, BIT 11, 1971): superlinear, never leaves the bracket.
  int side = 0;
  for (int n = 0; n < 100; ++n) {
    const double c = (a * hb - b * ha) / (hb - ha);
    const double hc = h(c);
    if (std::fabs(hc) <= 1e-10 * scale || std::fabs(b - a) <= 1e-12 * scale) return c;
    if ((hc < 0.0) == (hb < 0.0)) {
      b = c;
      hb = hc;
      if (side == -1) ha *= 0.5;
      side = -1;
    } else {
      a = c;
      ha = hc;
      if (side == 1) hb *= 0.5;
      side = 1;
    }
  }
  return (a * hb - b * ha) / (hb - ha);
}

DiskLoad BladeElementDisk::evaluate(const std::vector<Eigen::Vector3d>& air_velocity_m_s,
                                    AirloadMap* airloads) const {
  const std::size_t nr = grid_.n_r();
  if (air_velocity_m_s.size() != grid_.size()) {
    throw AirloadsInputError(
        "", "air_velocity_m_s", std::to_string(air_velocity_m_s.size()),
        std::to_string(grid_.size()) + " velocities (" + grid_.describe() + ")");
  }
  DiskLoad load = DiskLoad::zeros(grid_);
  if (airloads != nullptr) *airloads = AirloadMap::zeros(grid_);
  for (std::size_t k = 0; k < grid_.n_psi(); ++k) {
    for (std::size_t i = 0; i < nr; ++i) {
      const PointResult p = evaluate(i, k, air_velocity_m_s[i + nr * k]);
      const auto ii = static_cast<Eigen::Index>(i);
      const auto kk = static_cast<Eigen::Index>(k);
      load.thrust_Pa(ii, kk) = p.thrust_Pa;
      load.in_plane_Pa(ii, kk) = p.in_plane_Pa;
      if (airloads != nullptr) {
        airloads->M2cn(ii, kk) = p.airloads.mach_scaled.mach2_cn;
        airloads->M2cc(ii, kk) = p.airloads.mach_scaled.mach2_cc;
        airloads->M2cm(ii, kk) = p.airloads.mach_scaled.mach2_cm;
      }
    }
  }
  return load;
}

}  // namespace rotorcouple::airloads
