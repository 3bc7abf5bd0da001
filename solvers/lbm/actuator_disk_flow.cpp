#include "solvers/lbm/actuator_disk_flow.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <sstream>

#include "solvers/lbm/lbm_error.hpp"
#include "solvers/lbm/vtk_writer.hpp"

namespace rotorcouple::lbm {

std::string to_string(DiskLoadMode mode) {
  switch (mode) {
    case DiskLoadMode::uniform_thrust:
      return "uniform_thrust";
    case DiskLoadMode::airload_map:
      return "airload_map";
    case DiskLoadMode::blade_element:
      return "blade_element";
  }
  return "unknown";
}

std::string to_string(RotorModel model) {
  switch (model) {
    case RotorModel::disk:
      return "disk";
    case RotorModel::actuator_line:
      return "actuator-line";
  }
  return "unknown";
}

std::string to_string(DomainBoundaries boundaries) {
  switch (boundaries) {
    case DomainBoundaries::free_air:
      return "free_air";
    case DomainBoundaries::wind_tunnel_no_slip:
      return "wind_tunnel_no_slip";
    case DomainBoundaries::wind_tunnel_free_slip:
      return "wind_tunnel_free_slip";
  }
  return "unknown";
}

namespace {

void bad_setting(const std::string& member, const std::string& value, const std::string& expected) {
  throw LbmInputError("", "DiskFlowSettings." + member, value, expected);
}

void validate(const DiskFlowSettings& s) {
  if (s.cells_per_radius < 4)
    bad_setting("cells_per_radius", std::to_string(s.cells_per_radius), "at least 4 cells");
  for (int a = 0; a < 3; ++a) {
    if (!(s.domain_R(a) >= 2.5) || !std::isfinite(s.domain_R(a)))
      bad_setting(std::string("domain_R.") + "xyz"[a], round_trip_text(s.domain_R(a)),
                  "an edge of at least 2.5 R (the disk and its spreading must fit)");
  }
  if (s.rotor_position_fraction) {
    for (int a = 0; a < 3; ++a) {
      const double f = (*s.rotor_position_fraction)(a);
      if (!(f > 0.0 && f < 1.0))
        bad_setting(std::string("rotor_position_fraction.") + "xyz"[a], round_trip_text(f),
                    "a fraction of the box edge in (0, 1)");
    }
  }
  if (!(s.kernel_width_cells >= 0.5 && s.kernel_width_cells <= 4.0))
    bad_setting("kernel_width_cells", round_trip_text(s.kernel_width_cells),
                "0.5 to 4 cells (1-2 usual)");
  if (!(s.reynolds_number >= 0.0) || !std::isfinite(s.reynolds_number))
    bad_setting("reynolds_number", round_trip_text(s.reynolds_number),
                ">= 0 (0: relaxation_time decides)");
  if (!(s.kernel_width_m >= 0.0))
    bad_setting("kernel_width_m", round_trip_text(s.kernel_width_m), ">= 0 (0: in cells)");
  if (!(s.edge_ramp_m >= 0.0))
    bad_setting("edge_ramp_m", round_trip_text(s.edge_ramp_m), ">= 0 (0: one cell)");
  if (s.sponge_cells < 0) bad_setting("sponge_cells", std::to_string(s.sponge_cells), ">= 0");
  if (!(s.sponge_strength > 0.0 && s.sponge_strength <= 1.0))
    bad_setting("sponge_strength", round_trip_text(s.sponge_strength), "0 < strength <= 1");
  if (!(s.steady_tolerance > 0.0))
    bad_setting("steady_tolerance", round_trip_text(s.steady_tolerance), "a tolerance > 0");
  if (s.steady_window_steps < 0)
    bad_setting("steady_window_steps", std::to_string(s.steady_window_steps), ">= 0 (0: auto)");
  if (s.sample_interval_steps < 1)
    bad_setting("sample_interval_steps", std::to_string(s.sample_interval_steps), ">= 1");
  if (s.max_steps < 1) bad_setting("max_steps", std::to_string(s.max_steps), ">= 1");
  if (s.load_update_interval_steps < 1)
    bad_setting("load_update_interval_steps", std::to_string(s.load_update_interval_steps), ">= 1");
  if (!(s.load_relaxation > 0.0 && s.load_relaxation <= 1.0))
    bad_setting("load_relaxation", round_trip_text(s.load_relaxation), "0 < relaxation <= 1");
  if (s.threads < 0) bad_setting("threads", std::to_string(s.threads), ">= 0 (0: default)");
  if (s.stationary_min_windows < 2)
    bad_setting("stationary_min_windows", std::to_string(s.stationary_min_windows), ">= 2 windows");
  if (!(s.error_field_weights.minCoeff() >= 0.0) || !(s.error_field_weights.maxCoeff() > 0.0))
    bad_setting("error_field_weights",
                round_trip_text(s.error_field_weights(0)) + ", " +
                    round_trip_text(s.error_field_weights(1)) + ", " +
                    round_trip_text(s.error_field_weights(2)),
                "weights >= 0, not all zero");
  if (s.progress_interval_steps < 1)
    bad_setting("progress_interval_steps", std::to_string(s.progress_interval_steps), ">= 1");
  if (s.rotor_model == RotorModel::actuator_line) {
    const ActuatorLineSettings& l = s.line;
    if (!(l.tip_cells_per_step > 0.0 && l.tip_cells_per_step <= 1.0))
      bad_setting("line.tip_cells_per_step", round_trip_text(l.tip_cells_per_step),
                  "0 < cells per step <= 1 (a blade point must not skip cells)");
    if (!(l.blade_speed_m_s > 0.0) || !std::isfinite(l.blade_speed_m_s))
      bad_setting("line.blade_speed_m_s", round_trip_text(l.blade_speed_m_s),
                  "the largest tip speed plus the wind, > 0 (m/s)");
    if (l.max_revolutions < 2)
      bad_setting("line.max_revolutions", std::to_string(l.max_revolutions),
                  ">= 2 (periodicity is judged between two revolutions)");
    if (l.average_revolutions < 1 || l.average_revolutions > l.max_revolutions)
      bad_setting("line.average_revolutions", std::to_string(l.average_revolutions),
                  "1 to max_revolutions");
    if (!(l.optimal_width_chords > 0.0) || !std::isfinite(l.optimal_width_chords))
      bad_setting("line.optimal_width_chords", round_trip_text(l.optimal_width_chords),
                  "the optimal Gaussian core in chords, > 0 (0.25: Martinez-Tossas et al. 2017)");
    if (!(l.correction_relaxation > 0.0 && l.correction_relaxation <= 1.0))
      bad_setting("line.correction_relaxation", round_trip_text(l.correction_relaxation),
                  "0 < relaxation <= 1 (the fraction of the new correction taken per step)");
    if (!(l.periodic_tolerance > 0.0))
      bad_setting("line.periodic_tolerance", round_trip_text(l.periodic_tolerance),
                  "a tolerance > 0");
    if (s.refinement.levels > 0)
      bad_setting("refinement.levels", std::to_string(s.refinement.levels),
                  "0 with actuator lines (lines on refined levels are not supported yet)");
    if (!s.bodies.empty())
      bad_setting("bodies", std::to_string(s.bodies.size()) + " bodies",
                  "none with actuator lines (not supported yet)");
  }
  if (s.refinement.levels < 0 || s.refinement.levels > 3)
    bad_setting("refinement.levels", std::to_string(s.refinement.levels),
                "0 (uniform lattice) to 3 refinement levels");
  if (s.refinement.levels > 0 && !s.bodies.empty())
    bad_setting(
        "refinement.levels", std::to_string(s.refinement.levels),
        "0 when solid bodies are given (bodies with grid refinement are not supported yet)");
  for (int a = 0; a < 3; ++a) {
    if (s.refinement.levels > 0 &&
        (!(s.refinement.region_R(a) > 0.0) || !std::isfinite(s.refinement.region_R(a))))
      bad_setting(std::string("refinement.region_R.") + "xyz"[a],
                  round_trip_text(s.refinement.region_R(a)),
                  "an edge > 0 (whether the region holds the disk is checked when the disk is "
                  "spread)");
  }
}

std::string region_text(const Eigen::Vector3d& region_R) {
  return "[" + round_trip_text(region_R.x()) + ", " + round_trip_text(region_R.y()) + ", " +
         round_trip_text(region_R.z()) + "] R";
}

// Boxes of the refined levels (DiskFlowRefinement): the finest region spans the hubs' bounding
// box [hub_lo, hub_hi] grown by region_R R / 2, the one of level l < L is that grown by
// 4 cells of level l; boxes[l - 1] lists the level-(l - 1) cells whose centres lie in the region
// of level l. Each must keep two cells from the faces of its level (RefinedLattice).
std::vector<CellBox> refinement_boxes(const DiskFlowRefinement& r, const Eigen::Vector3d& hub_lo_m,
                                      const Eigen::Vector3d& hub_hi_m, double R,
                                      const Eigen::Vector3d& origin_m, double dx, GridSize size) {
  std::vector<CellBox> boxes;
  const Eigen::Vector3d a0 = (hub_lo_m - 0.5 * R * r.region_R - origin_m) / dx;
  const Eigen::Vector3d b0 = (hub_hi_m + 0.5 * R * r.region_R - origin_m) / dx;
  for (int l = 1; l <= r.levels; ++l) {
    double grow = 0.0;  // level-0 cells
    for (int m = l; m < r.levels; ++m)
      grow += 4.0 * std::pow(0.5, m);
    // The region in coordinates of level l - 1 (RefinedLattice::level_coordinates).
    Eigen::Vector3d a = a0 - Eigen::Vector3d::Constant(grow);
    Eigen::Vector3d b = b0 + Eigen::Vector3d::Constant(grow);
    for (const CellBox& box : boxes) {
      for (int k = 0; k < 3; ++k) {
        a(k) = 2.0 * (a(k) - box.lo[static_cast<std::size_t>(k)]) + 0.5;
        b(k) = 2.0 * (b(k) - box.lo[static_cast<std::size_t>(k)]) + 0.5;
      }
    }
    CellBox box;
    for (int k = 0; k < 3; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      box.lo[uk] = static_cast<int>(std::ceil(a(k)));
      box.hi[uk] = static_cast<int>(std::floor(b(k))) + 1;
      if (box.lo[uk] < 2 || box.hi[uk] > size[k] - 2)
        throw LbmInputError(r.file, r.key("region_R"), region_text(r.region_R),
                            std::string("a refined region whose level ") + std::to_string(l) +
                                " stays 2 cells inside the box of level " + std::to_string(l - 1) +
                                " along " + "xyz"[k] + " (it spans cells " +
                                std::to_string(box.lo[uk]) + " to " + std::to_string(box.hi[uk]) +
                                " of " + std::to_string(size[k]) +
                                "): enlarge domain_R or shrink region_R");
    }
    boxes.push_back(box);
    size = {2 * (box.hi[0] - box.lo[0]), 2 * (box.hi[1] - box.lo[1]), 2 * (box.hi[2] - box.lo[2])};
  }
  return boxes;
}

double largest_radius(const std::vector<airloads::RotorGeometry>& rotors) {
  double r = 0.0;
  for (const auto& g : rotors)
    r = std::max(r, g.radius_m);
  return r;
}

// tau of the outer lattice for the Reynolds number V_ref R / nu_eff with V_ref = |V_inf| + v_h
// (the finite-volume solver's reference, fv/actuator_disk_flow.hpp): nu_eff = nu_lat dx^2 / dt
// with dt = u_lat dx / u_ref (units.hpp) gives nu_lat = (V_ref / u_ref) (R / dx) u_lat / Re.
double relaxation_time_for(const DiskFlowSettings& s, const UnitInputs& u) {
  const double v_ref = u.wind_speed_m_s + u.induced_velocity_m_s;
  const double u_ref = u.wind_speed_m_s + 2.0 * u.induced_velocity_m_s;
  if (!(u_ref > 0.0)) return s.relaxation_time;  // UnitConversion reports the missing scale
  const double tau =
      0.5 + 3.0 * (v_ref / u_ref) * s.cells_per_radius * u.max_lattice_velocity / s.reynolds_number;
  if (!(tau <= 2.0))
    bad_setting("reynolds_number", round_trip_text(s.reynolds_number),
                "a Reynolds number that gives a relaxation time <= 2 (it gives " +
                    round_trip_text(tau) + " at " + std::to_string(s.cells_per_radius) +
                    " cells per radius: a creeping flow)");
  return tau;
}

UnitConversion make_units(const DiskFlowSettings& s, const airloads::FlowConditions& c,
                          const std::vector<airloads::RotorGeometry>& rotors,
                          const std::vector<double>& thrust_estimate_N) {
  validate(s);
  if (rotors.empty()) throw LbmInputError("", "rotors", "none", "at least one rotor");
  if (thrust_estimate_N.size() != rotors.size()) {
    throw LbmInputError("", "thrust_estimate_N",
                        std::to_string(thrust_estimate_N.size()) + " values",
                        "one thrust estimate per rotor (" + std::to_string(rotors.size()) + ")");
  }
  UnitInputs u;
  u.radius_m = largest_radius(rotors);
  u.cells_per_radius = s.cells_per_radius;
  u.wind_speed_m_s = c.wind_m_s.norm();
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    if (!(rotors[n].radius_m > 0.0))
      throw LbmInputError("", "rotors[" + std::to_string(n) + "].radius_m",
                          round_trip_text(rotors[n].radius_m), "a radius > 0");
    u.induced_velocity_m_s = std::max(
        u.induced_velocity_m_s,
        UnitConversion::hover_induced_velocity_m_s(
            std::fabs(thrust_estimate_N[n]), rotors[n].disk_area_m2(), c.atmosphere.density_kg_m3));
  }
  u.max_lattice_velocity = s.max_lattice_velocity;
  if (s.rotor_model == RotorModel::actuator_line) {
    // dt = u_lat dx / u_ref, so a blade point at V moves V u_lat / u_ref cells per step: lower
    // the velocity scale until that is within the limit (the flow speeds then sit lower in the
    // lattice's velocity range, and more steps make a revolution).
    const double u_ref = u.wind_speed_m_s + 2.0 * u.induced_velocity_m_s;
    const double tip_cells = s.line.blade_speed_m_s * u.max_lattice_velocity / u_ref;
    if (u_ref > 0.0 && tip_cells > s.line.tip_cells_per_step)
      u.max_lattice_velocity *= s.line.tip_cells_per_step / tip_cells;
  }
  u.relaxation_time = s.reynolds_number > 0.0 ? relaxation_time_for(s, u) : s.relaxation_time;
  u.smagorinsky_constant = s.smagorinsky_constant;
  u.density_kg_m3 = c.atmosphere.density_kg_m3;
  u.speed_of_sound_m_s = c.atmosphere.speed_of_sound_m_s;
  u.kinematic_viscosity_m2_s = c.atmosphere.kinematic_viscosity_m2_s > 0.0
                                   ? c.atmosphere.kinematic_viscosity_m2_s
                                   : UnitInputs{}.kinematic_viscosity_m2_s;
  return UnitConversion(u);
}

bool same_geometry(const airloads::RotorGeometry& a, const airloads::RotorGeometry& b) {
  constexpr double tol = 1e-9;
  return std::fabs(a.radius_m - b.radius_m) <= tol * a.radius_m &&
         (a.position_m - b.position_m).norm() <= tol * a.radius_m &&
         std::fabs(a.shaft_tilt_forward_rad - b.shaft_tilt_forward_rad) <= tol &&
         std::fabs(a.shaft_tilt_lateral_rad - b.shaft_tilt_lateral_rad) <= tol &&
         a.rotation == b.rotation;
}

Vec3 to_vec3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// The disk's spreading on cells of size dx_l: a Gaussian of kernel_width_cells across the disk
// and a one-cell radial ramp at root and tip (airloads/actuator_disk.hpp), or the widths in
// metres the settings give.
airloads::DiskSpreading disk_spreading(const DiskFlowSettings& s,
                                       const airloads::RotorDiskState& st, double dx_l) {
  airloads::DiskSpreading spreading;
  spreading.width_m = s.kernel_width_m > 0.0 ? s.kernel_width_m : s.kernel_width_cells * dx_l;
  if (spreading.width_m < 0.5 * dx_l)
    bad_setting("kernel_width_m", round_trip_text(s.kernel_width_m),
                ">= half a cell of the level the disk is spread on (" +
                    round_trip_text(0.5 * dx_l) + " m): a thinner force layer is not resolved");
  spreading.ramp_m = s.edge_ramp_m > 0.0 ? s.edge_ramp_m : dx_l;
  spreading.root_m = st.grid.root_r_R() * st.geometry.radius_m;
  spreading.tip_m = st.grid.tip_r_R() * st.geometry.radius_m;
  return spreading;
}

}  // namespace

// One rotor's forced cells: everything that does not change between load updates.
struct ActuatorDiskFlow::RotorCells {
  airloads::DiskGrid grid;  // the exchange grid the stencils refer to
  int level = 0;            // refinement level of the cells
  std::vector<CellIndex> cells;
  std::vector<airloads::BilinearStencil> stencils;
  std::vector<double> volume_weight_m2;     // g(n) x edge factor x Delta x^3 [m^2]
  std::vector<Eigen::Vector3d> tangential;  // e_t at the cell's azimuth (case frame)
  Eigen::Vector3d thrust_axis = Eigen::Vector3d::UnitZ();
  std::vector<Vec3> sample_points;  // lattice coordinates of the grid points, i + n_r k
  double spread_area_m2 = 0.0;      // sum of volume weights: the discrete disk area
};

ActuatorDiskFlow::ActuatorDiskFlow(const DiskFlowSettings& settings,
                                   const airloads::FlowConditions& conditions,
                                   const std::vector<airloads::RotorGeometry>& rotors,
                                   const std::vector<double>& thrust_estimate_N)
    : settings_(settings),
      conditions_(conditions),
      geometry_(rotors),
      units_(make_units(settings, conditions, rotors, thrust_estimate_N)) {
  const double R = units_.inputs().radius_m;
  const double dx = units_.dx_m();
  // Box: domain_R x R plus the spread of the hub centres, rotors at rotor_position_fraction.
  Eigen::Vector3d lo = rotors.front().position_m;
  Eigen::Vector3d hi = lo;
  for (const auto& g : rotors) {
    lo = lo.cwiseMin(g.position_m);
    hi = hi.cwiseMax(g.position_m);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double wind = conditions.wind_m_s.norm();
  const Eigen::Vector3d w_hat =
      wind > 0.0 ? Eigen::Vector3d(conditions.wind_m_s / wind) : Eigen::Vector3d::Zero();
  Eigen::Vector3d fraction =
      settings.rotor_position_fraction.value_or(Eigen::Vector3d(0.5, 0.5, 0.6) - 0.1 * w_hat);
  GridSize size;
  for (int a = 0; a < 3; ++a) {
    const double edge_m = settings.domain_R(a) * R + (hi(a) - lo(a));
    const int n = std::max(8, static_cast<int>(std::ceil(edge_m / dx)));
    (a == 0 ? size.nx : (a == 1 ? size.ny : size.nz)) = n;
    // Cell centres at origin + i dx, i = 0 .. n-1: the box spans n dx from origin - dx/2.
    origin_m_(a) = centre(a) - fraction(a) * n * dx + 0.5 * dx;
  }

  SolverConfig config;
  config.size = size;
  config.precision = settings.precision;
  config.relaxation_time = units_.inputs().relaxation_time;
  config.smagorinsky_constant = settings.smagorinsky_constant;
  config.threads = settings.threads;
  const Vec3 inflow = to_vec3(conditions.wind_m_s * (units_.dt_s() / dx));
  const int sponge = settings.sponge_cells > 0 ? settings.sponge_cells
                                               : std::max(16, settings.cells_per_radius / 2);
  // The tunnel axis: the main wind direction, z (the shaft) in hover.
  int tunnel_axis = 2;
  if (wind > 0.0) w_hat.cwiseAbs().maxCoeff(&tunnel_axis);
  // A wind component below 10 % of |V| does not make a face an inlet: its faces stay open.
  constexpr double inlet_threshold = 0.1;
  for (int a = 0; a < 3; ++a) {
    const bool wall = settings.boundaries != DomainBoundaries::free_air && a != tunnel_axis;
    for (int side = 0; side < 2; ++side) {
      const auto face = static_cast<Face>(2 * a + side);
      FaceBoundary& fb = config.faces[static_cast<std::size_t>(2 * a + side)];
      if (wall) {
        fb.type = settings.boundaries == DomainBoundaries::wind_tunnel_no_slip
                      ? BoundaryType::NoSlip
                      : BoundaryType::FreeSlip;
        continue;
      }
      // Air enters through the min face when it moves towards +axis.
      const bool upstream = side == 0 ? w_hat(a) > inlet_threshold : w_hat(a) < -inlet_threshold;
      if (upstream) {
        fb.type = BoundaryType::VelocityInlet;
        fb.velocity = inflow;
      } else {
        fb.type = BoundaryType::Outflow;
      }
      // Every open face gets a sponge. Inlets: toward the free stream, to absorb the start-up
      // acoustics. Outflow faces: density only (pressure waves leave without reflecting, the
      // air keeps its own velocity). A velocity sponge toward the free stream on an outflow face
      // brakes whatever crosses it: below a hovering disk it stops the slipstream like a floor
      // (ground effect), on the sides and top it throttles the entrainment flow the disk draws
      // in; at 8 cells per radius in hover the mean disk inflow was 15 % below momentum theory
      // with velocity sponges on the outflow faces and 5 % below with density-only ones.
      SpongeLayer layer;
      layer.relax_velocity = upstream;
      layer.face = face;
      layer.thickness_cells = std::min(sponge, size[a] / 4);
      layer.strength = settings.sponge_strength;
      layer.density = 1.0;
      layer.velocity = inflow;
      config.sponges.push_back(layer);
    }
  }
  RefinedConfig refined;
  refined.coarse = config;
  refined.boxes = refinement_boxes(settings.refinement, lo, hi, R, origin_m_, dx, size);
  lattice_ = std::make_unique<RefinedLattice>(refined);
  add_bodies();
  lattice_->initialize([&](const Vec3&) { return FlowSample{1.0, inflow}; });
  rotor_cells_.resize(rotors.size());
  last_loads_.resize(rotors.size());
}

void ActuatorDiskFlow::add_bodies() {
  const std::string& location = settings_.bodies_location;
  const GridSize size = grid_size();
  for (std::size_t n = 0; n < settings_.bodies.size(); ++n) {
    const DiskFlowBody& body = settings_.bodies[n];
    const std::string index = std::to_string(n);
    const std::string where =
        location.starts_with('/') ? location + "/" + index : location + "[" + index + "]";
    if (!has_volume(body.shape_m)) {
      throw LbmInputError(settings_.bodies_file, where, describe(body.shape_m, "m"),
                          "a sphere with radius > 0, a box with upper > lower along every axis or "
                          "an ellipsoid with semi-axes > 0");
    }
    const int id =
        lattice_->add_solid(rescaled(body.shape_m, to_vec3(origin_m_), units_.dx_m()), body.wall);
    if (solver().object_cells(id) == 0) {
      throw LbmInputError(
          settings_.bodies_file, where, describe(body.shape_m, "m"),
          "a body that contains at least one lattice cell centre of its own (cells "
          "of " +
              round_trip_text(units_.dx_m()) + " m, a box of " + std::to_string(size.nx) + " x " +
              std::to_string(size.ny) + " x " + std::to_string(size.nz) + " cells from " +
              round_trip_text(origin_m_.x()) + ", " + round_trip_text(origin_m_.y()) + ", " +
              round_trip_text(origin_m_.z()) + " m; not inside an earlier body)");
    }
    body_ids_.push_back(id);
  }
}

ActuatorDiskFlow::~ActuatorDiskFlow() = default;

std::array<CellIndex, 2> ActuatorDiskFlow::disk_cell_range(const airloads::HubFrame& frame,
                                                           const airloads::RotorDiskState& st,
                                                           int level) const {
  const double dx_l = units_.dx_m() / (1 << level);
  const airloads::DiskSpreading spreading = disk_spreading(settings_, st, dx_l);
  // Bounding box of the spread annulus: along axis a a circle of radius r with normal n reaches
  // r sqrt(1 - n_a^2), the layer across it normal |n_a|; one cell more for the rounding.
  const Eigen::Vector3d n = frame.thrust_axis();
  const Vec3 c = lattice_->level_coordinates(level, to_vec3(lattice_coordinates(frame.origin_m)));
  std::array<CellIndex, 2> range{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double na = n(static_cast<Eigen::Index>(a));
    const double reach = (spreading.radial_extent_m() * std::sqrt(std::max(0.0, 1.0 - na * na)) +
                          spreading.normal_extent_m() * std::abs(na) + dx_l) /
                         dx_l;
    range[0][a] = static_cast<int>(std::floor(c[a] - reach));
    range[1][a] = static_cast<int>(std::ceil(c[a] + reach));
  }
  return range;
}

int ActuatorDiskFlow::disk_level(const airloads::HubFrame& frame,
                                 const airloads::RotorDiskState& st,
                                 const std::string& where) const {
  const int finest = lattice_->levels() - 1;
  for (int l = finest; l >= 0; --l) {
    const auto [lo, hi] = disk_cell_range(frame, st, l);
    const GridSize n = lattice_->level(l).grid().size();
    bool inside = true, touches_finer = l < finest;
    for (std::size_t a = 0; a < 3; ++a) {
      inside = inside && lo[a] >= 0 && hi[a] < n[static_cast<int>(a)];
      if (l < finest) {
        const CellBox& box = lattice_->config().boxes[static_cast<std::size_t>(l)];
        touches_finer = touches_finer && hi[a] >= box.lo[a] && lo[a] < box.hi[a];
      }
    }
    if (!inside && l > 0) continue;
    if (touches_finer) {
      throw LbmInputError(settings_.refinement.file, settings_.refinement.key("region_R"),
                          region_text(settings_.refinement.region_R),
                          "a refined region that holds the whole disk of " + where +
                              " and its spreading, or none of it");
    }
    return l;
  }
  return 0;
}

std::string to_string(InitialFlow initial) {
  return initial == InitialFlow::rest ? "rest" : "slipstream";
}

// Momentum theory's slipstream of a hovering disk (Leishman 2006, Sec. 2.2): the induced
// velocity along the axis is that of a semi-infinite vortex cylinder of uniform loading,
// w(s) = v_h (1 + s / sqrt(s^2 + R^2)) at a distance s below the disk (v_h at the disk, 2 v_h
// far below, 0 far above), uniform across a stream tube of radius R sqrt(v_h / w) that carries
// the disk's volume flux pi R^2 v_h at every height (0.71 R far below). Above the disk the tube
// is cut at 2 R. The air outside is at rest (no pressure field, sharp tube edge); the
// velocities of several rotors are added.
void ActuatorDiskFlow::initialize_slipstream(const std::vector<airloads::RotorDiskState>& rotors,
                                             const std::vector<double>& v_h) {
  const double dx = units_.dx_m();
  const double to_lattice = units_.dt_s() / dx;
  std::vector<airloads::HubFrame> frames;
  for (const auto& st : rotors)
    frames.push_back(st.hub_frame());
  lattice_->initialize([&](const Vec3& c) {
    const Eigen::Vector3d x = origin_m_ + dx * Eigen::Vector3d(c[0], c[1], c[2]);
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (std::size_t n = 0; n < rotors.size(); ++n) {
      const double R = rotors[n].geometry.radius_m;
      const Eigen::Vector3d e_z = frames[n].thrust_axis();
      const Eigen::Vector3d d = x - frames[n].origin_m;
      const double s = -d.dot(e_z);  // distance below the disk
      const double r = (d + s * e_z).norm();
      const double w = v_h[n] * (1.0 + s / std::sqrt(s * s + R * R));
      const double tube = std::min(2.0 * R, R * std::sqrt(v_h[n] / w));
      if (r < tube) u -= w * e_z;
    }
    return FlowSample{1.0, to_vec3(u * to_lattice)};
  });
}

Eigen::Vector3d ActuatorDiskFlow::lattice_coordinates(const Eigen::Vector3d& point_m) const {
  return (point_m - origin_m_) / units_.dx_m();
}

Eigen::Vector3d ActuatorDiskFlow::velocity_m_s(const Eigen::Vector3d& point_m) const {
  const FlowSample s = lattice_->sample(to_vec3(lattice_coordinates(point_m)));
  const double scale = units_.dx_m() / units_.dt_s();
  return Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]) * scale;
}

std::string ActuatorDiskFlow::describe_boundaries() const {
  std::ostringstream s;
  const SolverConfig& c = solver().config();
  for (int f = 0; f < kFaces; ++f) {
    s << to_string(static_cast<Face>(f)) << ": "
      << to_string(c.faces[static_cast<std::size_t>(f)].type);
    for (const SpongeLayer& l : c.sponges) {
      if (static_cast<int>(l.face) == f)
        s << " + " << (l.relax_velocity ? "sponge" : "density-only sponge") << " "
          << l.thickness_cells << " cells, strength " << l.strength;
    }
    s << '\n';
  }
  for (std::size_t b = 0; b < body_ids_.size(); ++b) {
    const DiskFlowBody& body = settings_.bodies[b];
    s << "body " << b << ": " << describe(body.shape_m, "m") << ", "
      << solver().object_cells(body_ids_[b]) << " solid cells, "
      << (body.wall == SolidWall::InterpolatedBounceBack ? "interpolated" : "half-way")
      << " bounce-back\n";
  }
  for (int l = 1; l < lattice_->levels(); ++l) {
    const SolverConfig& lc = lattice_->level(l).config();
    const Vec3 lo = lattice_->coarse_coordinates(l, {0, 0, 0});
    const Eigen::Vector3d lo_m = origin_m_ + units_.dx_m() * Eigen::Vector3d(lo[0], lo[1], lo[2]);
    s << "refinement level " << l << ": " << lc.size.nx << " x " << lc.size.ny << " x "
      << lc.size.nz << " cells of " << units_.dx_m() / (1 << l) << " m from " << lo_m.x() << ", "
      << lo_m.y() << ", " << lo_m.z() << " m (cell centre), tau " << lc.relaxation_time << '\n';
  }
  return s.str();
}

std::size_t ActuatorDiskFlow::forced_cells() const {
  std::size_t n = 0;
  for (int l = 0; l < lattice_->levels(); ++l)
    n += lattice_->level(l).forces().size();
  return n;
}

void ActuatorDiskFlow::save_restart(const std::filesystem::path& path) const {
  lattice_->save_restart(path);
}

void ActuatorDiskFlow::load_restart(const std::filesystem::path& path) {
  lattice_->load_restart(path);
}

void ActuatorDiskFlow::set_disk_loads(std::vector<airloads::DiskLoad> loads) {
  if (loads.size() != last_loads_.size())
    throw airloads::AirloadsInputError("", "disk loads", std::to_string(loads.size()) + " rotors",
                                       std::to_string(last_loads_.size()) + " rotors");
  last_loads_ = std::move(loads);
}

void ActuatorDiskFlow::write_vti(const std::filesystem::path& path) const {
  // Acoustic scaling: Delta x / Delta t and the pressure scale are the same on every level.
  for (int l = 0; l < lattice_->levels(); ++l) {
    VtkOptions o;
    o.spacing = units_.dx_m() / (1 << l);
    const Vec3 lo = lattice_->coarse_coordinates(l, {0, 0, 0});
    o.origin = to_vec3(origin_m_ + units_.dx_m() * Eigen::Vector3d(lo[0], lo[1], lo[2]));
    o.velocity_scale = units_.dx_m() / units_.dt_s();
    o.pressure_scale = units_.pressure_scale_Pa();
    lbm::write_vti(level_vti_path(path, l), lattice_->snapshot(l), o);
  }
}

std::filesystem::path ActuatorDiskFlow::level_vti_path(const std::filesystem::path& path,
                                                       int level) {
  if (level == 0) return path;
  std::filesystem::path p = path;
  p.replace_extension();
  p += ".level" + std::to_string(level) + path.extension().string();
  return p;
}

namespace {

// Everything run() tracks of one rotor.
struct RotorRun {
  const airloads::RotorDiskState* state = nullptr;
  std::unique_ptr<airloads::BladeElementDisk> blade_element;
  airloads::DiskLoad applied;     // the load on the fluid now (relaxed, before the ramp factor)
  airloads::DiskLoad evaluated;   // the latest blade-element (or prescribed) load
  airloads::AirloadMap airloads;  // c_CFD of `evaluated`
  airloads::InflowMap inflow;
  double area_m2 = 0.0;              // pi R^2 (for CT)
  double annulus_R2 = 0.0;           // annulus area in r_R units (for the mean inflow)
  std::vector<Eigen::Vector3d> air;  // sampled air velocity at the grid points
};

// Packed sample of one rotor: [M2cn; M2cc; M2cm; lambda; thrust; torque; mean lambda].
constexpr Eigen::Index packed_scalars = 3;

// Weights of the packed entries in the c_CFD map's trace autocovariance: the three fields by
// `field`, the inflow map and the scalars not at all (they get their own estimates).
Eigen::VectorXd packed_map_weights(Eigen::Index m, const Eigen::Vector3d& field) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(4 * m + packed_scalars);
  for (int f = 0; f < 3; ++f)
    w.segment(f * m, m).setConstant(field(f));
  return w;
}

// Standard error of packed entry i alone (its own autocorrelation time).
double entry_standard_error(const std::deque<Eigen::VectorXd>& samples, Eigen::Index i) {
  std::deque<Eigen::VectorXd> series;
  for (const Eigen::VectorXd& s : samples)
    series.push_back(Eigen::VectorXd::Constant(1, s(i)));
  return mean_with_error(series).standard_error(0);
}

// Largest standard error of the mean of the record's quantities relative to max(|mean|, scale).
double relative_error(const BlockedSeries& series, const Eigen::VectorXd& scales) {
  const MeanWithError e = series.statistics();
  if (e.samples < 4) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < e.mean.size(); ++i)
    worst = std::max(worst, e.standard_error(i) / std::max(std::abs(e.mean(i)), scales(i)));
  return worst;
}

// Drift of the c_CFD map over a record: the mean of the newer half of the samples minus that of
// the older half, in the field-weighted norm relative to the mean map's, and what may be allowed:
// the tolerance, or the drift's statistical error (z = 3 standard errors of the difference,
// 2 x the record mean's: drift_test) when that is larger. The integrals the steady-state
// detector watches can settle while the load still moves along the span (a contracting wake
// shifts it between root and tip): the coupler uses the map, so the map must have settled too.
struct MapDrift {
  double relative = 0.0;
  double allowed = 0.0;
  bool settled() const { return relative <= allowed; }
};

MapDrift map_drift(const std::deque<Eigen::VectorXd>& samples, Eigen::Index m,
                   const Eigen::Vector3d& field, double tolerance) {
  MapDrift out;
  if (samples.size() < 2) return out;
  const Eigen::VectorXd w = packed_map_weights(m, field);
  const std::size_t half = samples.size() / 2;
  Eigen::VectorXd older = Eigen::VectorXd::Zero(w.size()), newer = older;
  for (std::size_t k = 0; k < half; ++k) {
    older += samples[k];
    newer += samples[samples.size() - half + k];
  }
  const MeanWithError e = mean_with_error(samples, w);
  const double norm = e.mean.cwiseProduct(w).norm();
  if (!(norm > 0.0)) return out;
  out.relative = (newer - older).cwiseProduct(w).norm() / static_cast<double>(half) / norm;
  const double noise = samples.size() >= 4 ? e.standard_error.cwiseProduct(w).norm() / norm : 0.0;
  out.allowed = std::max(tolerance, 3.0 * 2.0 * noise);
  return out;
}

// The time average of one rotor's packed samples and its standard error.
struct PackedAverage {
  Eigen::VectorXd mean;
  airloads::TimeAverageError error;
};

PackedAverage packed_average(const std::deque<Eigen::VectorXd>& samples, std::size_t block_length,
                             const airloads::DiskGrid& grid, const Eigen::Vector3d& field) {
  const auto m = static_cast<Eigen::Index>(grid.size());
  const auto nr = static_cast<Eigen::Index>(grid.n_r());
  const auto np = static_cast<Eigen::Index>(grid.n_psi());
  const MeanWithError all = mean_with_error(samples, packed_map_weights(m, field));
  PackedAverage out;
  out.mean = all.mean;
  airloads::TimeAverageError& e = out.error;
  e.airloads = airloads::AirloadMap::zeros(grid);
  // Fewer than 4 samples give infinite errors; a map needs finite numbers: report the scatter-
  // free case as unreliable zeros instead (the caller's record is too short to say more).
  const bool known = samples.size() >= 4;
  if (known) {
    e.airloads.M2cn = all.standard_error.segment(0, m).reshaped(nr, np).array();
    e.airloads.M2cc = all.standard_error.segment(m, m).reshaped(nr, np).array();
    e.airloads.M2cm = all.standard_error.segment(2 * m, m).reshaped(nr, np).array();
    e.thrust_N = entry_standard_error(samples, 4 * m);
    e.torque_Nm = entry_standard_error(samples, 4 * m + 1);
    e.inflow_ratio_mean = entry_standard_error(samples, 4 * m + 2);
  }
  e.samples = static_cast<double>(samples.size() * block_length);
  e.autocorrelation_time_samples = all.tau.tau_int * static_cast<double>(block_length);
  e.reliable = known && all.tau.reliable;
  return out;
}

}  // namespace

void ActuatorDiskFlow::check_rotor_states(const std::vector<airloads::RotorDiskState>& rotors,
                                          const std::string& caller) const {
  if (rotors.size() != geometry_.size())
    throw LbmInputError("", "rotors", std::to_string(rotors.size()) + " rotor states",
                        std::to_string(geometry_.size()) + " (as at construction)");
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    const std::string where = "rotors[" + std::to_string(n) + "]";
    airloads::validate(rotors[n], caller + " " + where);
    if (!same_geometry(rotors[n].geometry, geometry_[n]))
      throw LbmInputError("", where + ".geometry", rotors[n].geometry.name,
                          "the radius, hub position, shaft tilts and rotation the flow was built "
                          "with (rotor '" +
                              geometry_[n].name + "')");
  }
}

DiskFlowRun ActuatorDiskFlow::run(const std::vector<airloads::RotorDiskState>& rotors,
                                  DiskLoadMode mode,
                                  const std::function<void(const DiskFlowProgress&)>& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  check_rotor_states(rotors, "ActuatorDiskFlow::run");
  const airloads::AtmosphereState& atm = conditions_.atmosphere;
  const double dx = units_.dx_m();
  std::vector<RotorRun> rr(rotors.size());
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    const airloads::RotorDiskState& st = rotors[n];
    const std::string where = "rotors[" + std::to_string(n) + "]";
    RotorCells& rc = rotor_cells_[n];
    if (!rc.grid.approx_equal(st.grid) || rc.cells.empty()) {
      // Spread over the loaded annulus of the exchange grid.
      const airloads::HubFrame frame = st.hub_frame();
      // On the finest level whose box holds the whole disk (and its spreading).
      const int level = disk_level(frame, st, where);
      const double dx_l = dx / (1 << level);
      const airloads::DiskSpreading spreading = disk_spreading(settings_, st, dx_l);
      rc = RotorCells{};
      rc.grid = st.grid;
      rc.level = level;
      rc.thrust_axis = frame.thrust_axis();
      const Solver& cells = lattice_->level(level);
      const GridSize size = cells.grid().size();
      const auto [lo, hi] = disk_cell_range(frame, st, level);
      const double volume = dx_l * dx_l * dx_l;
      for (int k = lo[2]; k <= hi[2]; ++k) {
        for (int j = lo[1]; j <= hi[1]; ++j) {
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const Vec3 p0 = lattice_->coarse_coordinates(level, {i, j, k});
            const Eigen::Vector3d x = origin_m_ + dx * Eigen::Vector3d(p0[0], p0[1], p0[2]);
            const airloads::HubFrame::DiskCoordinates d = frame.disk_coordinates(x);
            const double w = spreading.weight(d);
            if (w <= 0.0) continue;
            if (!(i >= 0 && j >= 0 && k >= 0 && i < size.nx && j < size.ny && k < size.nz)) {
              throw LbmInputError("", where + ".geometry.position_m", st.geometry.name,
                                  "a disk that lies inside the flow box (enlarge domain_R or "
                                  "move rotor_position_fraction)");
            }
            // A body's cell takes no force (a solid has no momentum to receive); the others
            // are renormalised below.
            if (!cells.is_fluid({i, j, k})) continue;
            rc.cells.push_back({i, j, k});
            rc.stencils.push_back(
                airloads::bilinear_stencil(st.grid, d.r_m / st.geometry.radius_m, d.psi_rad));
            rc.volume_weight_m2.push_back(w * volume);
            rc.tangential.push_back(frame.tangential_axis(d.psi_rad));
            rc.spread_area_m2 += w * volume;
          }
        }
      }
      if (rc.cells.empty()) {
        throw LbmInputError("", where + ".grid", st.grid.describe(),
                            "a loaded annulus wider than a cell, outside the solid bodies (no "
                            "fluid cell centre lies in it)");
      }
      // Rescale the weights so that they sum to the annulus area exactly: then a uniform load
      // puts exactly T into the fluid whatever the tilt and the position of the disk relative
      // to the cells (the raw sum is within 0.5 %, tests/airloads/test_actuator_disk.cpp), and
      // with the cells inside bodies dropped.
      const double annulus_m2 = std::numbers::pi * (spreading.tip_m * spreading.tip_m -
                                                    spreading.root_m * spreading.root_m);
      for (double& w : rc.volume_weight_m2)
        w *= annulus_m2 / rc.spread_area_m2;
      for (std::size_t kk = 0; kk < st.grid.n_psi(); ++kk) {
        for (std::size_t ii = 0; ii < st.grid.n_r(); ++ii) {
          const Eigen::Vector3d p =
              frame.point_m(st.grid.r_R(ii) * st.geometry.radius_m, st.grid.psi_rad(kk));
          rc.sample_points.push_back(to_vec3(lattice_coordinates(p)));
        }
      }
    }
    RotorRun& r = rr[n];
    r.state = &st;
    r.area_m2 = st.geometry.disk_area_m2();
    r.annulus_R2 = airloads::annulus_area(st.grid);
    r.inflow = airloads::InflowMap::zeros(st.grid);
    r.air.assign(st.grid.size(), Eigen::Vector3d::Zero());
  }

  // Sampling of the disk: air velocity at every grid point, inflow map.
  const double velocity_scale = dx / units_.dt_s();
  auto sample_disk = [&](std::size_t n) {
    RotorRun& r = rr[n];
    const RotorCells& rc = rotor_cells_[n];
    const airloads::HubFrame frame = r.state->hub_frame();
    const double tip_speed = r.state->tip_speed_m_s();
    const std::size_t nr = r.state->grid.n_r();
    for (std::size_t p = 0; p < rc.sample_points.size(); ++p) {
      const FlowSample s = lattice_->sample(rc.sample_points[p]);
      r.air[p] = Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]) * velocity_scale;
      r.inflow.inflow_ratio(static_cast<Eigen::Index>(p % nr), static_cast<Eigen::Index>(p / nr)) =
          -r.air[p].dot(frame.thrust_axis()) / tip_speed;
    }
  };

  // Initial loads. A blade-element load computed in the initial field (no earlier or prescribed
  // load known) is no thrust estimate for a slipstream start: in still air it is far too large.
  bool loads_known = true;
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    RotorRun& r = rr[n];
    const airloads::RotorDiskState& st = *r.state;
    switch (mode) {
      case DiskLoadMode::uniform_thrust:
        r.evaluated = airloads::uniform_disk_load(st.grid, st.thrust_N, st.geometry.radius_m);
        r.airloads = airloads::airloads_from_disk_load(r.evaluated, st, atm);
        break;
      case DiskLoadMode::airload_map:
        r.evaluated = airloads::disk_load_from_airloads(st.total_airloads, st, atm);
        r.airloads = st.total_airloads;
        break;
      case DiskLoadMode::blade_element:
        r.blade_element = std::make_unique<airloads::BladeElementDisk>(
            st, atm, settings_.tip_treatment, conditions_.wind_m_s);
        sample_disk(n);
        r.evaluated = r.blade_element->evaluate(r.air, &r.airloads);
        break;
    }
    r.applied = r.evaluated;
    if (mode == DiskLoadMode::blade_element) {
      // Start from the previous cycle's load, or from the comprehensive model's c_total: a
      // blade-element load evaluated in still air would be far too large at the start.
      if (last_loads_[n].grid.approx_equal(st.grid) && last_loads_[n].thrust_Pa.size() > 0) {
        r.applied = last_loads_[n];
      } else if ((st.total_airloads.M2cn.abs() > 0.0).any()) {
        r.applied = airloads::disk_load_from_airloads(st.total_airloads, st, atm);
      } else {
        loads_known = false;
        if (lattice_->time_step() == 0) {
          // Fresh field, no loads known: blade elements in the comprehensive model's inflow
          // (lambda map, + down) instead of the still air of the initial field.
          const Eigen::Vector3d e_z = st.hub_frame().thrust_axis();
          const Eigen::Vector3d wind = conditions_.wind_m_s;
          std::vector<Eigen::Vector3d> air(st.grid.size());
          const std::size_t nr = st.grid.n_r();
          for (std::size_t p = 0; p < air.size(); ++p) {
            const double lambda = st.inflow.inflow_ratio(static_cast<Eigen::Index>(p % nr),
                                                         static_cast<Eigen::Index>(p / nr));
            air[p] = wind - wind.dot(e_z) * e_z - lambda * st.tip_speed_m_s() * e_z;
          }
          r.applied = r.blade_element->evaluate(air);
        }
      }
    }
  }

  // A fresh field in hover starts from the rotors' slipstreams, with the loads at full strength.
  bool slipstream_start = false;
  if (lattice_->time_step() == 0 && settings_.initial_flow == InitialFlow::slipstream &&
      loads_known) {
    std::vector<double> v_h(rotors.size(), 0.0);
    for (std::size_t n = 0; n < rotors.size(); ++n) {
      const double T = airloads::integrate(rr[n].applied, rotors[n].geometry.radius_m).thrust_N;
      v_h[n] = std::sqrt(std::max(T, 0.0) / (2.0 * atm.density_kg_m3 * rr[n].area_m2));
    }
    const double v_min = *std::min_element(v_h.begin(), v_h.end());
    if (v_min > 0.0 && conditions_.wind_m_s.norm() < 0.1 * v_min) {
      initialize_slipstream(rotors, v_h);
      slipstream_start = true;
    }
  }

  const bool fresh = lattice_->time_step() == 0 && !slipstream_start;
  const std::int64_t window_steps =
      settings_.steady_window_steps > 0
          ? settings_.steady_window_steps
          : static_cast<std::int64_t>(
                std::ceil(2.0 * settings_.cells_per_radius / settings_.max_lattice_velocity));
  const std::int64_t ramp_steps =
      fresh ? (settings_.startup_ramp_steps >= 0 ? settings_.startup_ramp_steps : window_steps) : 0;
  const auto window_samples = static_cast<std::size_t>(
      std::max<std::int64_t>(2, window_steps / settings_.sample_interval_steps));

  // Steady-state detector on (thrust, mean inflow) of every rotor; a quantity near zero is
  // measured against C_T = 1e-4 resp. lambda = 1e-3 (scales far below any working rotor's).
  Eigen::VectorXd scales(2 * static_cast<Eigen::Index>(rotors.size()));
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    const double tip = rr[n].state->tip_speed_m_s();
    scales(static_cast<Eigen::Index>(2 * n)) = 1e-4 * atm.density_kg_m3 * rr[n].area_m2 * tip * tip;
    scales(static_cast<Eigen::Index>(2 * n + 1)) = 1e-3;
  }
  SteadyStateDetector detector(window_samples, settings_.steady_tolerance, scales);
  ConvergenceEstimate eta(window_samples);
  // Time averages of the returned maps over the same window, per rotor packed as
  // [M2cn; M2cc; M2cm; lambda; thrust; torque].
  std::vector<MovingWindow> averages(rotors.size(), MovingWindow(window_samples));
  // The record a stationary (unsteady) flow is averaged over: every sample since the run (or
  // its ramp) started, as block means, minus the older halves dropped while it still drifted.
  std::vector<BlockedSeries> record(rotors.size(), BlockedSeries(128));
  BlockedSeries record_q(128);  // the detector's quantities, blocked alike
  // Whether every rotor's c_CFD map shows no drift beyond its allowance (MapDrift) over the
  // steady-state window (stationary_record = false) or the stationary record; the worst ratio
  // of drift to allowance is kept for the message.
  double map_drift_ratio = 0.0;
  auto maps_settled = [&](bool stationary_record) {
    map_drift_ratio = 0.0;
    bool settled = true;
    for (std::size_t n = 0; n < rotors.size(); ++n) {
      const MapDrift d = map_drift(stationary_record ? record[n].blocks() : averages[n].samples(),
                                   static_cast<Eigen::Index>(rotors[n].grid.size()),
                                   settings_.error_field_weights, settings_.steady_tolerance);
      if (d.allowed > 0.0) map_drift_ratio = std::max(map_drift_ratio, d.relative / d.allowed);
      settled = settled && d.settled();
    }
    return settled;
  };
  auto drop_record_half = [&] {
    record_q.drop_older_half();
    for (BlockedSeries& b : record)
      b.drop_older_half();
  };
  MovingWindow body_forces(window_samples);  // [F_x, F_y, F_z] of every body, lattice units
  auto sample_body_forces = [&] {
    Eigen::VectorXd f(3 * static_cast<Eigen::Index>(body_ids_.size()));
    for (std::size_t b = 0; b < body_ids_.size(); ++b) {
      const Vec3 m = solver().object_force(body_ids_[b]);
      for (int a = 0; a < 3; ++a)
        f(static_cast<Eigen::Index>(3 * b) + a) = m[static_cast<std::size_t>(a)];
    }
    body_forces.push(f);
  };

  // Per level: a force F [N] on a cell of level l is 4^l times the level-0 lattice value of F
  // (F dt_l^2 / (rho dx_l^4), dt_l = dt / 2^l, dx_l = dx / 2^l).
  std::vector<std::vector<CellForce>> forces(static_cast<std::size_t>(lattice_->levels()));
  auto apply_loads = [&](double ramp) {
    for (auto& f : forces)
      f.clear();
    for (std::size_t n = 0; n < rotors.size(); ++n) {
      const RotorCells& rc = rotor_cells_[n];
      const double level_scale = static_cast<double>(1 << (2 * rc.level));
      const airloads::DiskLoad& load = rr[n].applied;
      for (std::size_t c = 0; c < rc.cells.size(); ++c) {
        const double pz = rc.stencils[c].apply(load.thrust_Pa);
        const double px = rc.stencils[c].apply(load.in_plane_Pa);
        // Force on the fluid = -(force on the blades) = -(p_z e_z - p_x e_t) per area.
        const Eigen::Vector3d f_N =
            ramp * rc.volume_weight_m2[c] * (px * rc.tangential[c] - pz * rc.thrust_axis);
        CellForce cf;
        cf.cell = rc.cells[c];
        for (int a = 0; a < 3; ++a)
          cf.force[static_cast<std::size_t>(a)] =
              level_scale * units_.cell_force_to_lattice(f_N(a));
        forces[static_cast<std::size_t>(rc.level)].push_back(cf);
      }
    }
    for (int l = 0; l < lattice_->levels(); ++l)
      lattice_->set_forces(l, forces[static_cast<std::size_t>(l)]);
  };

  auto ramp_factor = [&](std::int64_t steps_done) {
    if (ramp_steps <= 0) return 1.0;
    return std::min(1.0, static_cast<double>(steps_done) / static_cast<double>(ramp_steps));
  };
  apply_loads(ramp_factor(0));

  DiskFlowRun result;
  const std::int64_t chunk =
      std::gcd(settings_.sample_interval_steps, mode == DiskLoadMode::blade_element
                                                    ? settings_.load_update_interval_steps
                                                    : settings_.sample_interval_steps);
  const double cells = lattice_->cell_updates_per_step();  // MLUPS: real cell updates
  std::int64_t steps = 0;
  bool converged = false;
  bool stationary = false;
  bool ramp_done = ramp_steps <= 0;
  double measure = std::numeric_limits<double>::infinity();
  std::int64_t next_progress = settings_.progress_interval_steps;
  while (steps < settings_.max_steps) {
    const auto n_steps = static_cast<int>(std::min(chunk, settings_.max_steps - steps));
    lattice_->step(n_steps);  // divergence checks at the interval only
    steps += n_steps;
    const bool sample_now = steps % settings_.sample_interval_steps == 0;
    const bool update_now =
        mode == DiskLoadMode::blade_element && steps % settings_.load_update_interval_steps == 0;
    if (sample_now || update_now) {
      for (std::size_t n = 0; n < rotors.size(); ++n) {
        RotorRun& r = rr[n];
        sample_disk(n);
        if (r.blade_element) r.evaluated = r.blade_element->evaluate(r.air, &r.airloads);
        if (update_now) r.applied.relax_towards(r.evaluated, settings_.load_relaxation);
      }
    }
    if (update_now || !ramp_done) apply_loads(ramp_factor(steps));
    if (!ramp_done && steps >= ramp_steps) {
      ramp_done = true;
      detector.reset();  // the ramp is not part of the steady state
      eta.clear();
      for (auto& a : averages)
        a.clear();
      for (BlockedSeries& b : record)
        b.clear();
      record_q.clear();
      body_forces.clear();
    }
    if (sample_now) {
      Eigen::VectorXd q(scales.size());
      for (std::size_t n = 0; n < rotors.size(); ++n) {
        RotorRun& r = rr[n];
        const airloads::DiskTotals t = airloads::integrate(r.evaluated, r.state->geometry.radius_m);
        const double lambda_mean =
            airloads::disk_integral(r.state->grid, r.inflow.inflow_ratio) / r.annulus_R2;
        q(static_cast<Eigen::Index>(2 * n)) = t.thrust_N;
        q(static_cast<Eigen::Index>(2 * n + 1)) = lambda_mean;
        const Eigen::Index m = static_cast<Eigen::Index>(r.state->grid.size());
        Eigen::VectorXd packed(4 * m + packed_scalars);
        packed.segment(0, m) = r.airloads.M2cn.reshaped();
        packed.segment(m, m) = r.airloads.M2cc.reshaped();
        packed.segment(2 * m, m) = r.airloads.M2cm.reshaped();
        packed.segment(3 * m, m) = r.inflow.inflow_ratio.reshaped();
        packed(4 * m) = t.thrust_N;
        packed(4 * m + 1) = t.torque_Nm;
        packed(4 * m + 2) = lambda_mean;
        averages[n].push(packed);
        record[n].push(packed);
      }
      sample_body_forces();
      detector.add(q);
      record_q.push(q);
      measure = detector.measure();
      if (ramp_done) eta.add(static_cast<double>(steps), measure);
      if (ramp_done && detector.steady() && maps_settled(false)) {
        converged = true;
        break;
      }
      // Not steady: an unsteady wake. Forget the older half of a record that still drifts; stop
      // once a long stationary record knows its mean to the tolerance.
      const DriftTest drift = drift_test(record_q, scales, settings_.steady_tolerance);
      if (record_q.samples() >= 2 * window_samples && !drift.stationary) drop_record_half();
      if (ramp_done && drift.stationary &&
          record_q.samples() >=
              static_cast<std::size_t>(settings_.stationary_min_windows) * window_samples &&
          relative_error(record_q, scales) < settings_.steady_tolerance && maps_settled(true)) {
        converged = true;
        stationary = true;
        break;
      }
    }
    if (progress && steps >= next_progress) {
      next_progress += settings_.progress_interval_steps;
      DiskFlowProgress p;
      p.step = steps;
      p.max_steps = settings_.max_steps;
      p.steady_measure = measure;
      p.steady_tolerance = settings_.steady_tolerance;
      p.elapsed_s = std::chrono::duration<double>(clock::now() - start).count();
      p.mlups = p.elapsed_s > 0.0 ? cells * static_cast<double>(steps) / p.elapsed_s / 1e6 : 0.0;
      const double left = eta.steps_left(settings_.steady_tolerance);
      if (std::isfinite(left)) {
        p.estimated_steps_left = std::min(left, static_cast<double>(settings_.max_steps - steps));
        p.estimated_time_left_s = p.estimated_steps_left * p.elapsed_s / static_cast<double>(steps);
      }
      const Eigen::VectorXd latest = detector.window().size() > 0
                                         ? detector.window().mean()
                                         : Eigen::VectorXd::Zero(scales.size());
      for (std::size_t n = 0; n < rotors.size(); ++n) {
        p.thrust_N.push_back(latest(static_cast<Eigen::Index>(2 * n)));
        p.inflow_ratio_mean.push_back(latest(static_cast<Eigen::Index>(2 * n + 1)));
      }
      progress(p);
    }
  }

  // The periodic divergence checks left the last few steps unchecked.
  lattice_->check_divergence();

  // At the step limit a flow that is not steady but shows no drift beyond its statistical error
  // is a valid time average (its error says how good), not a failure.
  const DriftTest final_drift = drift_test(record_q, scales, settings_.steady_tolerance);
  if (!converged && ramp_done && final_drift.stationary && maps_settled(true)) {
    converged = true;
    stationary = true;
  }

  // Time-averaged results over the last window (what was sampled of it if the run stopped
  // before a full window).
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    RotorRun& r = rr[n];
    const airloads::RotorDiskState& st = *r.state;
    if (averages[n].size() == 0) {
      // No sample yet (max_steps below the sample interval): take the current state.
      sample_disk(n);
      const airloads::DiskTotals t = airloads::integrate(r.evaluated, st.geometry.radius_m);
      const Eigen::Index m = static_cast<Eigen::Index>(st.grid.size());
      Eigen::VectorXd packed(4 * m + packed_scalars);
      packed << r.airloads.M2cn.reshaped(), r.airloads.M2cc.reshaped(), r.airloads.M2cm.reshaped(),
          r.inflow.inflow_ratio.reshaped(), t.thrust_N, t.torque_Nm,
          airloads::disk_integral(st.grid, r.inflow.inflow_ratio) / r.annulus_R2;
      averages[n].push(packed);
    }
    // Steady: the last window; stationary: the whole stationary record (its complete blocks).
    const PackedAverage average =
        stationary
            ? packed_average(record[n].blocks(), record[n].block_length(), st.grid,
                             settings_.error_field_weights)
            : packed_average(averages[n].samples(), 1, st.grid, settings_.error_field_weights);
    const Eigen::VectorXd& mean = average.mean;
    const auto nr = static_cast<Eigen::Index>(st.grid.n_r());
    const auto np = static_cast<Eigen::Index>(st.grid.n_psi());
    const Eigen::Index m = nr * np;
    airloads::RotorDiskResult out;
    out.airloads = airloads::AirloadMap::zeros(st.grid);
    out.airloads.M2cn = mean.segment(0, m).reshaped(nr, np).array();
    out.airloads.M2cc = mean.segment(m, m).reshaped(nr, np).array();
    out.airloads.M2cm = mean.segment(2 * m, m).reshaped(nr, np).array();
    out.inflow = airloads::InflowMap::zeros(st.grid);
    out.inflow.inflow_ratio = mean.segment(3 * m, m).reshaped(nr, np).array();
    out.thrust_N = mean(4 * m);
    out.torque_Nm = mean(4 * m + 1);
    const double tip = st.tip_speed_m_s();
    out.CT = out.thrust_N / (atm.density_kg_m3 * r.area_m2 * tip * tip);
    out.inflow_ratio_mean =
        airloads::disk_integral(st.grid, out.inflow.inflow_ratio) / r.annulus_R2;
    out.standard_error = average.error;
    out.standard_error->CT = average.error.thrust_N / (atm.density_kg_m3 * r.area_m2 * tip * tip);
    result.rotors.push_back(std::move(out));
    last_loads_[n] = r.applied;
  }
  if (body_forces.size() == 0) sample_body_forces();
  const Eigen::VectorXd body_mean = body_forces.mean();
  for (std::size_t b = 0; b < body_ids_.size(); ++b) {
    Eigen::Vector3d f_N;
    for (int a = 0; a < 3; ++a)
      f_N(a) = units_.cell_force_to_physical(body_mean(static_cast<Eigen::Index>(3 * b) + a));
    result.body_force_N.push_back(f_N);
  }
  result.steps = steps;
  result.converged = converged;
  result.stationary = stationary;
  result.averaging_steps =
      settings_.sample_interval_steps *
      static_cast<std::int64_t>(stationary ? record_q.samples() : averages.front().size());
  result.steady_measure = measure;
  result.wall_time_s = std::chrono::duration<double>(clock::now() - start).count();
  result.mlups = result.wall_time_s > 0.0
                     ? cells * static_cast<double>(steps) / result.wall_time_s / 1e6
                     : 0.0;
  std::ostringstream msg;
  if (stationary) {
    const airloads::TimeAverageError& e = *result.rotors.front().standard_error;
    msg << "statistically stationary after " << steps << " steps"
        << (steps >= settings_.max_steps ? " (step limit max_steps reached)" : "")
        << ", not steady: disk thrust and mean inflow vary by " << measure << " (tolerance "
        << settings_.steady_tolerance << "); averaged over the last " << result.averaging_steps
        << " steps, drift of the disk quantities " << final_drift.worst_ratio
        << " and of the c_CFD map " << map_drift_ratio
        << " of their allowance; standard error of the mean thrust "
        << e.thrust_N / std::max(std::abs(result.rotors.front().thrust_N), 1e-300)
        << " (relative), autocorrelation time " << e.autocorrelation_time_samples << " samples";
  } else if (converged) {
    msg << "steady after " << steps << " steps: disk thrust and mean inflow vary by " << measure
        << " (std/|mean| over " << window_samples << " samples of "
        << settings_.sample_interval_steps << " steps) < tolerance " << settings_.steady_tolerance
        << ", c_CFD map drift " << map_drift_ratio << " of its allowance";
  } else {
    msg << "not converged: step limit max_steps = " << settings_.max_steps
        << " reached; steady-state measure " << measure << " (tolerance "
        << settings_.steady_tolerance << ")"
        << (std::isfinite(measure) ? "" : ", the averaging window was never full")
        << ". Results are the average of the last " << averages.front().size() << " samples"
        << (final_drift.enough_samples ? "; the record still drifts (disk quantities " +
                                             round_trip_text(final_drift.worst_ratio) +
                                             ", c_CFD map " + round_trip_text(map_drift_ratio) +
                                             " of the drift their statistical error allows)"
                                       : "");
  }
  result.message = msg.str();
  return result;
}

}  // namespace rotorcouple::lbm
