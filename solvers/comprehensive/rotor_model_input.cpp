#include "solvers/comprehensive/rotor_model_input.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::comprehensive {
namespace {

void require(bool ok, const std::string& location, const std::string& value,
             const std::string& expected) {
  if (!ok) throw ComprehensiveInputError("", location, value, expected);
}

void require_finite(double value, const std::string& location, const std::string& unit) {
  require(std::isfinite(value), location, number_for_message(value),
          "a finite number (" + unit + ")");
}

}  // namespace

void validate(const RotorModelInput& input) {
  const airloads::RotorGeometry& g = input.geometry;
  require(g.blades >= 1, "/geometry/blades", std::to_string(g.blades), "at least 1 blade");
  require(g.radius_m > 0.0 && std::isfinite(g.radius_m), "/geometry/radius_m",
          number_for_message(g.radius_m), "a radius > 0 (m)");
  require(g.root_cutout_m >= 0.0 && g.root_cutout_m < g.radius_m, "/geometry/root_cutout_m",
          number_for_message(g.root_cutout_m), "a root cutout in [0, radius) (m)");
  require(!g.sections.empty(), "/geometry/sections", "no sections", "at least one blade section");
  for (std::size_t i = 0; i < g.sections.size(); ++i) {
    const std::string at = "/geometry/sections/" + std::to_string(i);
    const airloads::BladeSection& s = g.sections[i];
    require(s.chord_m > 0.0 && std::isfinite(s.chord_m), at + "/chord_m",
            number_for_message(s.chord_m), "a chord > 0 (m)");
    require_finite(s.twist_rad, at + "/twist_rad", "rad");
    require(i == 0 || s.r_R > g.sections[i - 1].r_R, at + "/r_R", number_for_message(s.r_R),
            "r_R greater than the previous section's");
    const auto it = input.airfoils.find(s.airfoil);
    require(it != input.airfoils.end() && it->second != nullptr, at + "/airfoil", s.airfoil,
            "an airfoil id with a table in the rotor's airfoil set");
  }
  require(input.omega_rad_s > 0.0 && std::isfinite(input.omega_rad_s), "/omega_rad_s",
          number_for_message(input.omega_rad_s), "a rotor speed > 0 (rad/s)");
}

void validate(const ComprehensiveSettings& s) {
  require(s.azimuth_steps >= 8, "/azimuth_steps", std::to_string(s.azimuth_steps),
          "at least 8 azimuth steps per revolution");
  require(s.radial_elements >= 1, "/radial_elements", std::to_string(s.radial_elements),
          "at least 1 radial element");
  require(s.periodic_tolerance > 0.0 && std::isfinite(s.periodic_tolerance), "/periodic_tolerance",
          number_for_message(s.periodic_tolerance), "a tolerance > 0 (rad)");
  require(s.max_revolutions >= 2, "/max_revolutions", std::to_string(s.max_revolutions),
          "at least 2 revolutions (periodicity compares two)");
  require(s.acceleration_depth >= 0 && s.acceleration_depth <= 10, "/acceleration_depth",
          std::to_string(s.acceleration_depth), "0 (plain march) to 10 revolutions");
  require(s.mass_flow_window_steps >= 1 && s.mass_flow_window_steps <= s.azimuth_steps,
          "/mass_flow_window_steps", std::to_string(s.mass_flow_window_steps),
          "1 (each step's own midpoint) to azimuth_steps steps");
}

void validate(const FlightCondition& f) {
  require(f.free_stream_speed_m_s >= 0.0 && std::isfinite(f.free_stream_speed_m_s),
          "/free_stream_speed_m_s", number_for_message(f.free_stream_speed_m_s),
          "a speed >= 0 (m/s)");
  require(std::isfinite(f.disk_angle_of_attack_rad) &&
              std::fabs(f.disk_angle_of_attack_rad) <= 0.5 * std::numbers::pi,
          "/disk_angle_of_attack_rad", number_for_message(f.disk_angle_of_attack_rad),
          "an angle in [-pi/2, pi/2] (rad)");
  require_finite(f.climb_speed_m_s, "/climb_speed_m_s", "m/s");
  require(f.atmosphere.density_kg_m3 > 0.0 && std::isfinite(f.atmosphere.density_kg_m3),
          "/atmosphere/density_kg_m3", number_for_message(f.atmosphere.density_kg_m3),
          "a density > 0 (kg/m^3)");
  require(f.atmosphere.speed_of_sound_m_s > 0.0 && std::isfinite(f.atmosphere.speed_of_sound_m_s),
          "/atmosphere/speed_of_sound_m_s", number_for_message(f.atmosphere.speed_of_sound_m_s),
          "a speed of sound > 0 (m/s)");
  for (int i = 0; i < 3; ++i)
    require_finite(f.hub_velocity_m_s[i], "/hub_velocity_m_s/" + std::to_string(i), "m/s");
}

void validate(const Controls& c) {
  require_finite(c.collective_rad, "/collective_rad", "rad");
  require_finite(c.cyclic_cos_rad, "/cyclic_cos_rad", "rad");
  require_finite(c.cyclic_sin_rad, "/cyclic_sin_rad", "rad");
}

}  // namespace rotorcouple::comprehensive
