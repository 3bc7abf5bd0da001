#include "airloads/rotor_loads.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

namespace {

void require_positive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0))
    throw AirloadsInputError("", std::string("integrate_rotor_loads: ") + name,
                             round_trip_text(value), "a finite number > 0");
}

void check_inputs(const AirloadMap& map, const RotorGeometry& geometry,
                  const OperatingConditions& conditions, const BladeAttitudeMaps& attitude) {
  map.validate();
  require_positive(conditions.density_kg_m3, "density_kg_m3");
  require_positive(conditions.speed_of_sound_m_s, "speed_of_sound_m_s");
  require_positive(conditions.omega_rad_s, "omega_rad_s");
  require_positive(geometry.radius_m, "geometry.radius_m");
  if (geometry.blades < 1)
    throw AirloadsInputError("", "integrate_rotor_loads: geometry.blades",
                             std::to_string(geometry.blades), "at least 1 blade");
  if (geometry.sections.empty())
    throw AirloadsInputError("", "integrate_rotor_loads: geometry.sections", "no sections",
                             "at least one blade section (the chord comes from it)");
  for (const auto* field : {&attitude.pitch_rad, &attitude.flap_rad}) {
    if (!field->has_value()) continue;
    const char* name = field == &attitude.pitch_rad ? "pitch_rad" : "flap_rad";
    require_same_grid(map.grid, (*field)->grid, std::string("integrate_rotor_loads: ") + name);
    require_shape((*field)->grid, (*field)->values, name);
    require_finite((*field)->values, name);
  }
}

double value_or_zero(const std::optional<DiskField>& field, Eigen::Index i, Eigen::Index k) {
  return field ? field->values(i, k) : 0.0;
}
}  // namespace

double section_force_scale_N_m(double density_kg_m3, double speed_of_sound_m_s, double chord_m) {
  return 0.5 * density_kg_m3 * speed_of_sound_m_s * speed_of_sound_m_s * chord_m;
}

double section_moment_scale_N(double density_kg_m3, double speed_of_sound_m_s, double chord_m) {
  return section_force_scale_N_m(density_kg_m3, speed_of_sound_m_s, chord_m) * chord_m;
}

RotorLoads integrate_rotor_loads(const AirloadMap& map, const RotorGeometry& geometry,
                                 const OperatingConditions& conditions,
                                 const BladeAttitudeMaps& attitude) {
  check_inputs(map, geometry, conditions, attitude);
  const DiskGrid& grid = map.grid;
  const auto n_r = static_cast<Eigen::Index>(grid.n_r());
  const auto n_psi = static_cast<Eigen::Index>(grid.n_psi());
  const double R = geometry.radius_m;
  const double s = geometry.rotation == RotationDirection::counter_clockwise ? 1.0 : -1.0;
  const Eigen::Vector3d e_z = Eigen::Vector3d::UnitZ();

  // Radial weights in metres: ∫ f dr = R Σ ω0 f, ∫ f r dr = R² Σ ω1 f (exact for f linear between
  // stations, disk_field.hpp).
  const Eigen::ArrayXd w_force = R * span_weights(grid);
  const Eigen::ArrayXd w_moment = R * R * moment_weights(grid);
  Eigen::ArrayXd force_scale(n_r), moment_scale(n_r);
  for (Eigen::Index i = 0; i < n_r; ++i) {
    const double chord = geometry.chord_m(grid.r_R()(i));
    force_scale(i) =
        section_force_scale_N_m(conditions.density_kg_m3, conditions.speed_of_sound_m_s, chord);
    moment_scale(i) =
        section_moment_scale_N(conditions.density_kg_m3, conditions.speed_of_sound_m_s, chord);
  }

  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (Eigen::Index k = 0; k < n_psi; ++k) {
    const double psi = grid.psi_rad(static_cast<std::size_t>(k));
    const Eigen::Vector3d e_r(std::cos(psi), s * std::sin(psi), 0.0);
    const Eigen::Vector3d e_psi(-std::sin(psi), s * std::cos(psi), 0.0);
    for (Eigen::Index i = 0; i < n_r; ++i) {
      const double theta = value_or_zero(attitude.pitch_rad, i, k);
      const double beta = value_or_zero(attitude.flap_rad, i, k);
      const Eigen::Vector3d e_s = std::cos(beta) * e_r + std::sin(beta) * e_z;
      const Eigen::Vector3d e_beta = std::cos(beta) * e_z - std::sin(beta) * e_r;
      const Eigen::Vector3d e_c = std::cos(theta) * e_psi + std::sin(theta) * e_beta;
      const Eigen::Vector3d e_n = std::cos(theta) * e_beta - std::sin(theta) * e_psi;

      const double normal_N_m = force_scale(i) * map.M2cn(i, k);
      const double chord_N_m = force_scale(i) * map.M2cc(i, k);
      const double pitching_N = moment_scale(i) * map.M2cm(i, k);
      const Eigen::Vector3d f = normal_N_m * e_n - chord_N_m * e_c;  // force per span

      force += w_force(i) * f;
      // r R e_s × f (position along the span) plus the section's own nose-up moment about
      // e_c × e_n.
      moment += w_moment(i) * e_s.cross(f) + w_force(i) * pitching_N * e_c.cross(e_n);
    }
  }
  // N_b blades, each at every azimuth once per revolution: N_b × azimuthal mean.
  const double per_azimuth = static_cast<double>(geometry.blades) / static_cast<double>(n_psi);
  force *= per_azimuth;
  moment *= per_azimuth;

  RotorLoads loads;
  loads.hub_force_N = force;
  loads.hub_moment_Nm = moment;
  loads.thrust_N = force.z();
  loads.torque_Nm =
      -s * moment.z();  // the air's moment about the rotation vector Ω s e_z, reversed
  loads.power_W = conditions.omega_rad_s * loads.torque_Nm;

  const double tip_speed = conditions.omega_rad_s * R;
  const double force_ref =
      conditions.density_kg_m3 * geometry.disk_area_m2() * tip_speed * tip_speed;
  loads.CT = loads.thrust_N / force_ref;
  loads.CQ = loads.torque_Nm / (force_ref * R);
  loads.CP = loads.power_W / (force_ref * tip_speed);
  loads.CH = force.x() / force_ref;
  loads.CY = force.y() / force_ref;
  loads.CMx = moment.x() / (force_ref * R);
  loads.CMy = moment.y() / (force_ref * R);
  return loads;
}

}  // namespace rotorcouple::airloads
