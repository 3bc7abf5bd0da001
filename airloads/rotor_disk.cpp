#include "airloads/rotor_disk.hpp"

#include <cmath>
#include <numbers>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

HubFrame HubFrame::of(const RotorGeometry& geometry) {
  const double tau = geometry.shaft_tilt_forward_rad;
  const double phi = geometry.shaft_tilt_lateral_rad;
  Eigen::Matrix3d tilt_forward;  // R_y(-tau): turns z towards -x (nose-down)
  tilt_forward << std::cos(tau), 0.0, -std::sin(tau), 0.0, 1.0, 0.0, std::sin(tau), 0.0,
      std::cos(tau);
  Eigen::Matrix3d tilt_lateral;  // R_x(-phi): turns z towards +y (starboard)
  tilt_lateral << 1.0, 0.0, 0.0, 0.0, std::cos(phi), std::sin(phi), 0.0, -std::sin(phi),
      std::cos(phi);
  HubFrame frame;
  frame.origin_m = geometry.position_m;
  frame.axes = tilt_forward * tilt_lateral;
  frame.rotation_sign = geometry.rotation == RotationDirection::counter_clockwise ? 1 : -1;
  return frame;
}

Eigen::Vector3d HubFrame::radial_axis(double psi_rad) const {
  return std::cos(psi_rad) * axes.col(0) + rotation_sign * std::sin(psi_rad) * axes.col(1);
}

Eigen::Vector3d HubFrame::tangential_axis(double psi_rad) const {
  return -std::sin(psi_rad) * axes.col(0) + rotation_sign * std::cos(psi_rad) * axes.col(1);
}

Eigen::Vector3d HubFrame::point_m(double r_m, double psi_rad) const {
  return origin_m + r_m * radial_axis(psi_rad);
}

HubFrame::DiskCoordinates HubFrame::disk_coordinates(const Eigen::Vector3d& point_m) const {
  const Eigen::Vector3d local = axes.transpose() * (point_m - origin_m);
  DiskCoordinates d;
  d.r_m = std::hypot(local.x(), local.y());
  double psi = std::atan2(rotation_sign * local.y(), local.x());
  if (psi < 0.0) psi += 2.0 * std::numbers::pi;
  d.psi_rad = psi;
  d.normal_m = local.z();
  return d;
}

namespace {

void require_field_on(const DiskField& field, const DiskGrid& grid, std::string_view name,
                      std::string_view source) {
  if (!field.grid.approx_equal(grid))
    throw AirloadsInputError(std::string(source), std::string(name), field.grid.describe(),
                             "the exchange grid " + grid.describe());
  require_shape(grid, field.values, name);
  require_finite(field.values, name);
}

void require_map_on(const DiskGrid& map_grid, const DiskGrid& grid, std::string_view name,
                    std::string_view source) {
  if (!map_grid.approx_equal(grid))
    throw AirloadsInputError(std::string(source), std::string(name), map_grid.describe(),
                             "the exchange grid " + grid.describe());
}

void require_finite_number(double value, std::string_view name, std::string_view source) {
  if (!std::isfinite(value))
    throw AirloadsInputError(std::string(source), std::string(name), number_for_message(value),
                             "a finite number");
}

}  // namespace

void validate(const RotorDiskState& state, std::string_view source) {
  require_nonempty(state.grid, std::string(source) + ": rotor disk state");
  if (!(state.omega_rad_s > 0.0) || !std::isfinite(state.omega_rad_s))
    throw AirloadsInputError(std::string(source), "omega_rad_s",
                             number_for_message(state.omega_rad_s), "a finite number > 0");
  if (state.geometry.blades < 1 || !(state.geometry.radius_m > 0.0))
    throw AirloadsInputError(std::string(source), "geometry",
                             std::to_string(state.geometry.blades) + " blades, radius " +
                                 number_for_message(state.geometry.radius_m) + " m",
                             "at least one blade and a radius > 0");
  for (const auto& [name, value] : {std::pair{"collective_rad", state.collective_rad},
                                    {"cyclic_cos_rad", state.cyclic_cos_rad},
                                    {"cyclic_sin_rad", state.cyclic_sin_rad},
                                    {"coning_rad", state.coning_rad},
                                    {"flap_cos_rad", state.flap_cos_rad},
                                    {"flap_sin_rad", state.flap_sin_rad},
                                    {"thrust_N", state.thrust_N}})
    require_finite_number(value, name, source);
  const BladeMotionMaps& m = state.motion;
  require_field_on(m.pitch_rad, state.grid, "motion.pitch_rad", source);
  require_field_on(m.flap_rad, state.grid, "motion.flap_rad", source);
  require_field_on(m.flap_rate_rad_s, state.grid, "motion.flap_rate_rad_s", source);
  require_field_on(m.lag_rad, state.grid, "motion.lag_rad", source);
  require_field_on(m.tangential_velocity_m_s, state.grid, "motion.tangential_velocity_m_s", source);
  require_field_on(m.perpendicular_velocity_m_s, state.grid, "motion.perpendicular_velocity_m_s",
                   source);
  require_field_on(m.radial_velocity_m_s, state.grid, "motion.radial_velocity_m_s", source);
  require_map_on(state.total_airloads.grid, state.grid, "total_airloads", source);
  state.total_airloads.validate();
  require_map_on(state.inflow.grid, state.grid, "inflow", source);
  state.inflow.validate();
}

void validate(const RotorDiskResult& result, const DiskGrid& request_grid,
              std::string_view source) {
  require_map_on(result.airloads.grid, request_grid, "airloads", source);
  result.airloads.validate();
  require_map_on(result.inflow.grid, request_grid, "inflow", source);
  result.inflow.validate();
  for (const auto& [name, value] : {std::pair{"thrust_N", result.thrust_N},
                                    {"torque_Nm", result.torque_Nm},
                                    {"CT", result.CT},
                                    {"inflow_ratio_mean", result.inflow_ratio_mean}})
    require_finite_number(value, name, source);
  if (const auto& e = result.standard_error) {
    require_map_on(e->airloads.grid, request_grid, "standard_error.airloads", source);
    e->airloads.validate();
    for (const auto& [name, value] : {std::pair{"standard_error.thrust_N", e->thrust_N},
                                      {"standard_error.torque_Nm", e->torque_Nm},
                                      {"standard_error.CT", e->CT},
                                      {"standard_error.inflow_ratio_mean", e->inflow_ratio_mean}})
      require_finite_number(value, name, source);
  }
}

void set_derived_means(RotorDiskResult& result, const RotorDiskState& state, double density_kg_m3) {
  const double tip = state.tip_speed_m_s();
  result.CT = result.thrust_N / (density_kg_m3 * state.geometry.disk_area_m2() * tip * tip);
  result.inflow_ratio_mean =
      disk_integral(state.grid, result.inflow.inflow_ratio) / annulus_area(state.grid);
}

}  // namespace rotorcouple::airloads
