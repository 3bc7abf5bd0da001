#include "coupler/case_summary.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "airloads/angle_units.hpp"

namespace rotorcouple::coupler {

namespace {

using airloads::rad_per_deg;

// The shaft (hub z) axis in the case frame: tilted forward by tau about y (towards -x, as a
// nose-down pitch), then to starboard by phi about x (towards +y).
Eigen::Vector3d shaft_axis(const airloads::RotorGeometry& g) {
  const double tau = g.shaft_tilt_forward_rad;
  const double phi = g.shaft_tilt_lateral_rad;
  return {-std::sin(tau) * std::cos(phi), std::sin(phi), std::cos(tau) * std::cos(phi)};
}

double reference_chord_m(const airloads::RotorGeometry& g) {
  return g.solidity() * std::numbers::pi * g.radius_m / g.blades;
}

std::optional<double> thrust_target_N(const Case& c, std::size_t rotor_index) {
  if (!c.trim) return std::nullopt;
  const RotorDefinition& r = c.rotors[rotor_index];
  const double rho = c.atmosphere.state.density_kg_m3;
  for (const TrimTarget& t : c.trim->targets) {
    if (t.rotor != rotor_index) continue;
    if (t.quantity == TrimQuantity::thrust) return t.value;
    if (t.quantity == TrimQuantity::thrust_coefficient)
      return t.value * rho * r.geometry.disk_area_m2() * r.tip_speed_m_s() * r.tip_speed_m_s();
  }
  return std::nullopt;
}

RotorSummary summarize_rotor(const Case& c, std::size_t index) {
  const RotorDefinition& rotor = c.rotors[index];
  const airloads::RotorGeometry& g = rotor.geometry;
  const airloads::AtmosphereState& air = c.atmosphere.state;
  RotorSummary s;
  s.name = g.name;
  s.blades = g.blades;
  s.radius_m = g.radius_m;
  s.root_cutout_m = g.root_cutout_m;
  s.omega_rad_s = rotor.omega_rad_s;
  s.rpm = rotor.omega_rad_s * 60.0 / (2.0 * std::numbers::pi);
  s.solidity = g.solidity();
  s.thrust_weighted_solidity = g.thrust_weighted_solidity();
  s.tip_speed_m_s = rotor.tip_speed_m_s();
  s.tip_mach = s.tip_speed_m_s / air.speed_of_sound_m_s;
  s.disk_area_m2 = g.disk_area_m2();

  // Free stream split into the part in the disk plane and the part along the shaft.
  const Eigen::Vector3d wind = c.flight.wind_m_s();
  const Eigen::Vector3d axis = shaft_axis(g);
  const double along_shaft = wind.dot(axis);  // > 0: flow up through the disk
  const double in_plane = (wind - along_shaft * axis).norm();
  s.advance_ratio = in_plane / s.tip_speed_m_s;
  s.freestream_inflow_ratio = -along_shaft / s.tip_speed_m_s + 0.0;  // + 0.0: no "-0" in hover
  s.disk_angle_of_attack_rad = c.flight.speed_m_s > 0.0 ? std::atan2(-along_shaft, in_plane) : 0.0;
  s.advancing_tip_mach = (s.tip_speed_m_s + in_plane) / air.speed_of_sound_m_s;

  s.reference_chord_m = reference_chord_m(g);
  s.lift_slope_mach = 0.75 * s.tip_mach;
  s.lift_slope_per_rad = reference_lift_slope_per_rad(rotor, s.lift_slope_mach);
  s.flap_inertia_kg_m2 = flap_inertia_kg_m2(rotor, air);
  s.lock_number_given = rotor.blade_mass.input == BladeMassInput::lock_number;
  s.lock_number = s.lock_number_given
                      ? rotor.blade_mass.lock_number
                      : air.density_kg_m3 * s.lift_slope_per_rad * s.reference_chord_m *
                            std::pow(g.radius_m, 4) / s.flap_inertia_kg_m2;

  const double spring =
      rotor.hub.flap_spring_Nm_rad / (s.flap_inertia_kg_m2 * s.omega_rad_s * s.omega_rad_s);
  if (rotor.hub.type == HubType::teetering) {
    s.flap_frequency_per_rev = std::sqrt(1.0 + 0.5 * spring);
  } else {
    const double e = rotor.hub.flap_hinge_offset_m;
    s.flap_frequency_per_rev = std::sqrt(1.0 + 1.5 * e / (g.radius_m - e) + spring);
  }

  if (const auto thrust = thrust_target_N(c, index)) {
    s.thrust_N = *thrust;
    s.thrust_coefficient =
        *thrust / (air.density_kg_m3 * s.disk_area_m2 * s.tip_speed_m_s * s.tip_speed_m_s);
    s.thrust_coefficient_over_solidity = *s.thrust_coefficient / s.solidity;
    s.disk_loading_N_m2 = *thrust / s.disk_area_m2;
    // Momentum theory in hover: v_h = sqrt(T / (2 rho A)) (Leishman 2006 Eq. 2.15).
    if (*thrust > 0.0)
      s.ideal_hover_induced_velocity_m_s =
          std::sqrt(*thrust / (2.0 * air.density_kg_m3 * s.disk_area_m2));
  }
  return s;
}

std::string fixed(double x, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << x;
  return out.str();
}

std::string significant(double x, int digits = 4) {
  std::ostringstream out;
  out.precision(digits);
  out << x;
  return out.str();
}

std::string describe_trim(const Case& c) {
  if (!c.trim) return "none (controls as given)";
  auto rotor_suffix = [&c](const std::optional<std::size_t>& r) {
    return r ? "(" + c.rotors[*r].geometry.name + ")" : std::string();
  };
  std::string text = std::string(to_string(c.trim->solver)) + ": ";
  for (std::size_t i = 0; i < c.trim->targets.size(); ++i) {
    const TrimTarget& t = c.trim->targets[i];
    const bool angle = t.quantity == TrimQuantity::flap_cos || t.quantity == TrimQuantity::flap_sin;
    text += (i > 0 ? ", " : "") + std::string(to_string(t.quantity)) + rotor_suffix(t.rotor) +
            " = " + significant(angle ? t.value / rad_per_deg : t.value, 6);
  }
  text += " by ";
  for (std::size_t i = 0; i < c.trim->unknowns.size(); ++i) {
    const TrimUnknown& u = c.trim->unknowns[i];
    text += (i > 0 ? ", " : "") + std::string(to_string(u.control)) + rotor_suffix(u.rotor);
  }
  if (c.trim->objective == TrimObjective::minimum_power) text += " (minimum power)";
  return text;
}

std::string describe_coupling(const Case& c) {
  if (c.cfd.solver == CfdSolver::none) return "none (no CFD)";
  if (c.coupling.mode == CouplingMode::tight) {
    const TightCouplingSettings& t = c.coupling.tight;
    return "tight (blades marched with the lattice), exchange every " +
           std::to_string(t.exchange_interval_steps) + " step(s), at most " +
           std::to_string(t.max_revolutions) + " revolutions" +
           (c.trim && !c.trim->targets.empty()
                ? ", trimmed while marching (update every " +
                      std::to_string(t.trim_interval_revolutions) + " revolutions)"
                : std::string());
  }
  return std::string(to_string(c.coupling.mode)) + ", at most " +
         std::to_string(c.coupling.max_cycles) + " cycles, acceleration " +
         std::string(to_string(c.coupling.acceleration.method));
}

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

double reference_lift_slope_per_rad(const RotorDefinition& rotor, double mach) {
  const airloads::SectionProperties p = rotor.geometry.section_at(0.75);
  const double step = 2.0 * rad_per_deg;
  auto slope = [&](std::size_t section) {
    const airloads::AirfoilTable& table =
        rotor.airfoils.at(rotor.geometry.sections[section].airfoil);
    return (table.coefficients(step, mach).cl - table.coefficients(-step, mach).cl) / (2.0 * step);
  };
  const std::size_t inboard = p.inboard_section;
  if (p.outboard_weight == 0.0 || inboard + 1 >= rotor.geometry.sections.size())
    return slope(p.outboard_weight == 0.0 ? inboard : rotor.geometry.sections.size() - 1);
  return (1.0 - p.outboard_weight) * slope(inboard) + p.outboard_weight * slope(inboard + 1);
}

double flap_inertia_kg_m2(const RotorDefinition& rotor, const airloads::AtmosphereState& air) {
  const airloads::RotorGeometry& g = rotor.geometry;
  if (rotor.blade_mass.input == BladeMassInput::mass_per_length) {
    const double span = g.radius_m - rotor.hub.flap_hinge_offset_m;
    return rotor.blade_mass.mass_per_length_kg_m * span * span * span / 3.0;
  }
  const double a =
      reference_lift_slope_per_rad(rotor, 0.75 * rotor.tip_speed_m_s() / air.speed_of_sound_m_s);
  return air.density_kg_m3 * a * reference_chord_m(g) * std::pow(g.radius_m, 4) /
         rotor.blade_mass.lock_number;
}

CaseSummary summarize(const Case& c) {
  CaseSummary s;
  s.name = c.name;
  s.description = c.description;
  s.file = c.file.string();
  s.atmosphere = c.atmosphere;
  s.flight = c.flight;
  for (std::size_t i = 0; i < c.rotors.size(); ++i)
    s.rotors.push_back(summarize_rotor(c, i));
  s.inflow = std::string(to_string(c.comprehensive.inflow));
  s.trim = describe_trim(c);
  s.cfd = std::string(to_string(c.cfd.solver));
  if (c.cfd.solver == CfdSolver::lbm && c.cfd.lbm)
    s.cfd_rotor_model =
        c.cfd.lbm->rotor_model == LbmRotorModel::actuator_line ? "actuator-line" : "disk";
  s.coupling = describe_coupling(c);
  s.output_dir = c.output.dir.string();
  return s;
}

void to_json(nlohmann::json& json, const CaseSummary& s) {
  const airloads::AtmosphereState& air = s.atmosphere.state;
  json = nlohmann::json::object();
  json["name"] = s.name;
  json["description"] = s.description;
  json["file"] = s.file;
  json["atmosphere"] = {
      {"input", to_string(s.atmosphere.input)},
      {"density_kg_m3", air.density_kg_m3},
      {"pressure_Pa", air.pressure_Pa},
      {"temperature_K", air.temperature_K},
      {"speed_of_sound_m_s", air.speed_of_sound_m_s},
      {"dynamic_viscosity_Pa_s", air.dynamic_viscosity_Pa_s},
      {"kinematic_viscosity_m2_s", air.kinematic_viscosity_m2_s},
  };
  json["flight"] = {{"speed_m_s", s.flight.speed_m_s},
                    {"disk_angle_deg", s.flight.disk_angle_rad / rad_per_deg}};
  nlohmann::json rotors = nlohmann::json::array();
  for (const RotorSummary& r : s.rotors) {
    rotors.push_back({
        {"name", r.name},
        {"blades", r.blades},
        {"radius_m", r.radius_m},
        {"root_cutout_m", r.root_cutout_m},
        {"omega_rad_s", r.omega_rad_s},
        {"rpm", r.rpm},
        {"solidity", r.solidity},
        {"thrust_weighted_solidity", r.thrust_weighted_solidity},
        {"tip_speed_m_s", r.tip_speed_m_s},
        {"tip_mach", r.tip_mach},
        {"advancing_tip_mach", r.advancing_tip_mach},
        {"disk_area_m2", r.disk_area_m2},
        {"advance_ratio", r.advance_ratio},
        {"freestream_inflow_ratio", r.freestream_inflow_ratio},
        {"disk_angle_of_attack_deg", r.disk_angle_of_attack_rad / rad_per_deg},
        {"reference_chord_m", r.reference_chord_m},
        {"lift_slope_per_rad", r.lift_slope_per_rad},
        {"lift_slope_mach", r.lift_slope_mach},
        {"lock_number", r.lock_number},
        {"lock_number_source",
         r.lock_number_given ? "given" : "computed from mass_per_length_kg_m"},
        {"flap_inertia_kg_m2", r.flap_inertia_kg_m2},
        {"flap_frequency_per_rev", r.flap_frequency_per_rev},
        {"thrust_N", optional_json(r.thrust_N)},
        {"CT", optional_json(r.thrust_coefficient)},
        {"CT_over_solidity", optional_json(r.thrust_coefficient_over_solidity)},
        {"disk_loading_N_m2", optional_json(r.disk_loading_N_m2)},
        {"ideal_hover_induced_velocity_m_s", optional_json(r.ideal_hover_induced_velocity_m_s)},
    });
  }
  json["rotors"] = std::move(rotors);
  json["inflow"] = s.inflow;
  json["trim"] = s.trim;
  json["cfd"] = s.cfd;
  if (!s.cfd_rotor_model.empty()) json["cfd_rotor_model"] = s.cfd_rotor_model;
  json["coupling"] = s.coupling;
  json["output_dir"] = s.output_dir;
}

std::string summary_text(const CaseSummary& s) {
  const airloads::AtmosphereState& air = s.atmosphere.state;
  std::ostringstream out;
  out << "case " << s.name << " (" << s.file << ")\n";
  if (!s.description.empty()) {
    // About one line; the full text is in the file and in the JSON form.
    std::string line = s.description;
    if (line.size() > 100) {
      // Cut at a blank, so never inside a UTF-8 character.
      const std::size_t space = line.rfind(' ', 100);
      if (space != std::string::npos) line = line.substr(0, space) + " ...";
    }
    out << "  " << line << "\n";
  }
  out << "atmosphere: ";
  if (s.atmosphere.input == AtmosphereInput::isa)
    out << "ISA, altitude " << significant(s.atmosphere.altitude_m) << " m, dT "
        << significant(s.atmosphere.temperature_offset_K) << " K";
  else
    out << "given density and speed of sound";
  out << ": rho " << significant(air.density_kg_m3, 5) << " kg/m^3, a "
      << significant(air.speed_of_sound_m_s, 5) << " m/s, T " << significant(air.temperature_K, 5)
      << " K\n";
  out << "flight: V " << significant(s.flight.speed_m_s) << " m/s, disk angle "
      << significant(s.flight.disk_angle_rad / rad_per_deg) << " deg\n";
  for (const RotorSummary& r : s.rotors) {
    out << "rotor " << r.name << ": " << r.blades << " blades, R " << significant(r.radius_m)
        << " m, root cutout " << significant(r.root_cutout_m) << " m, Omega "
        << significant(r.omega_rad_s) << " rad/s (" << significant(r.rpm) << " rpm)\n";
    out << "  solidity " << fixed(r.solidity, 4) << " (thrust-weighted "
        << fixed(r.thrust_weighted_solidity, 4) << "), disk area " << significant(r.disk_area_m2)
        << " m^2\n";
    out << "  tip speed " << significant(r.tip_speed_m_s) << " m/s, tip Mach "
        << fixed(r.tip_mach, 3) << " (advancing " << fixed(r.advancing_tip_mach, 3)
        << "), advance ratio " << fixed(r.advance_ratio, 3) << ", free-stream inflow ratio "
        << fixed(r.freestream_inflow_ratio, 4) << "\n";
    out << "  Lock number " << significant(r.lock_number, 4)
        << (r.lock_number_given ? " (given)" : " (from mass per length)") << ", lift-curve slope "
        << significant(r.lift_slope_per_rad, 4) << "/rad (airfoil table, +-2 deg at M "
        << fixed(r.lift_slope_mach, 3) << "), flap inertia " << significant(r.flap_inertia_kg_m2, 4)
        << " kg m^2, flap frequency " << fixed(r.flap_frequency_per_rev, 3) << "/rev\n";
    if (r.thrust_N) {
      out << "  thrust target " << significant(*r.thrust_N, 5) << " N (CT "
          << significant(*r.thrust_coefficient, 4) << ", CT/sigma "
          << fixed(*r.thrust_coefficient_over_solidity, 4) << "), disk loading "
          << significant(*r.disk_loading_N_m2, 4) << " N/m^2";
      if (r.ideal_hover_induced_velocity_m_s)
        out << ", ideal hover induced velocity "
            << significant(*r.ideal_hover_induced_velocity_m_s, 4) << " m/s";
      out << "\n";
    } else {
      out << "  disk loading: no thrust or CT target\n";
    }
  }
  out << "inflow: " << s.inflow << "\n";
  out << "trim: " << s.trim << "\n";
  out << "cfd: " << s.cfd
      << (s.cfd_rotor_model == "actuator-line" ? " (one actuator line per blade)" : "")
      << "; coupling: " << s.coupling << "\n";
  out << "output: " << s.output_dir << "\n";
  return out.str();
}

}  // namespace rotorcouple::coupler
