#include "solvers/fv/actuator_disk_flow.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "solvers/fv/fv_error.hpp"
#include "solvers/fv/restart_file.hpp"
#include "solvers/fv/vtk_writer.hpp"

namespace rotorcouple::fv {

std::string to_string(DiskLoadMode mode) {
  switch (mode) {
    case DiskLoadMode::uniform_thrust:
      return "uniform_thrust";
    case DiskLoadMode::airload_map:
      return "airload_map";
    case DiskLoadMode::blade_element:
      return "blade_element";
  }
  return "?";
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
  return "?";
}

// Force nodes of one rotor: for each velocity component, the staggered nodes inside the
// spreading kernel with their weight (per-area -> per-volume factor), the bilinear stencil on the
// exchange grid and the thrust and tangential directions' component.
struct ActuatorDiskFlow::RotorNodes {
  struct Node {
    int component = 0;
    std::array<int, 3> index{};
    double weight_1_m = 0.0;
    airloads::BilinearStencil stencil;
    double thrust_component = 0.0;
    double tangential_component = 0.0;
  };
  airloads::DiskGrid grid;
  std::vector<Node> nodes;
  std::vector<Eigen::Vector3d> sample_points;  // (r_i, psi_k) on the disk, i + n_r k
  std::array<double, 3> normalisation{1.0, 1.0, 1.0};
};

namespace {

void bad_setting(const std::string& key, double value, const std::string& expected) {
  throw FvInputError("", "DiskFlowSettings::" + key, number_for_message(value), expected);
}

void check_settings(const DiskFlowSettings& s) {
  if (s.cells_per_radius < 2) bad_setting("cells_per_radius", s.cells_per_radius, ">= 2");
  for (int a = 0; a < 3; ++a) {
    if (!(s.domain_lo_R(a) < s.fine_lo_R(a) && s.fine_lo_R(a) < s.fine_hi_R(a) &&
          s.fine_hi_R(a) < s.domain_hi_R(a))) {
      bad_setting("fine_lo_R/fine_hi_R/domain_lo_R/domain_hi_R", s.fine_lo_R(a),
                  "domain_lo < fine_lo < fine_hi < domain_hi along every axis");
    }
  }
  if (!(s.growth_ratio >= 1.0 && s.growth_ratio <= 1.5))
    bad_setting("growth_ratio", s.growth_ratio, "in [1, 1.5]");
  if (!(s.reynolds_number > 0.0)) bad_setting("reynolds_number", s.reynolds_number, "> 0");
  if (!(s.momentum_relaxation > 0.0 && s.momentum_relaxation <= 1.0))
    bad_setting("momentum_relaxation", s.momentum_relaxation, "in (0, 1] (0.8-0.95 usual)");
  if (s.momentum_sweeps < 1) bad_setting("momentum_sweeps", s.momentum_sweeps, ">= 1");
  if (!(s.pressure_tolerance > 0.0 && s.pressure_tolerance < 1.0))
    bad_setting("pressure_tolerance", s.pressure_tolerance, "in (0, 1)");
  if (!(s.kernel_width_cells >= 0.5 && s.kernel_width_cells <= 4.0))
    bad_setting("kernel_width_cells", s.kernel_width_cells, "in [0.5, 4] (1-2 usual)");
  if (!(s.kernel_width_m >= 0.0))
    bad_setting("kernel_width_m", s.kernel_width_m, ">= 0 (0: kernel_width_cells decides)");
  if (!(s.edge_ramp_m >= 0.0)) bad_setting("edge_ramp_m", s.edge_ramp_m, ">= 0 (0: one cell)");
  if (!(s.steady_tolerance > 0.0)) bad_setting("steady_tolerance", s.steady_tolerance, "> 0");
  if (!(s.disk_steady_tolerance > 0.0))
    bad_setting("disk_steady_tolerance", s.disk_steady_tolerance, "> 0");
  if (s.steady_window < 1) bad_setting("steady_window", s.steady_window, ">= 1");
  if (s.max_iterations < 1)
    bad_setting("max_iterations", static_cast<double>(s.max_iterations), ">= 1");
  if (s.load_update_interval < 1)
    bad_setting("load_update_interval", s.load_update_interval, ">= 1");
  if (!(s.load_relaxation > 0.0 && s.load_relaxation <= 1.0))
    bad_setting("load_relaxation", s.load_relaxation, "in (0, 1]");
  if (s.threads < 0) bad_setting("threads", s.threads, ">= 0");
  if (s.disk_band_cells_per_radius < 0 ||
      (s.disk_band_cells_per_radius > 0 && s.disk_band_cells_per_radius <= s.cells_per_radius))
    bad_setting("disk_band_cells_per_radius", s.disk_band_cells_per_radius,
                "0 (no band) or more than cells_per_radius");
  if (!(s.disk_band_half_width_R > 0.0))
    bad_setting("disk_band_half_width_R", s.disk_band_half_width_R, "> 0");
}

bool same_geometry(const airloads::RotorGeometry& a, const airloads::RotorGeometry& b) {
  constexpr double tol = 1e-9;
  return std::fabs(a.radius_m - b.radius_m) <= tol * a.radius_m &&
         (a.position_m - b.position_m).norm() <= tol * a.radius_m &&
         std::fabs(a.shaft_tilt_forward_rad - b.shaft_tilt_forward_rad) <= tol &&
         std::fabs(a.shaft_tilt_lateral_rad - b.shaft_tilt_lateral_rad) <= tol &&
         a.rotation == b.rotation;
}

struct RotorRun {
  const airloads::RotorDiskState* state = nullptr;
  std::unique_ptr<airloads::BladeElementDisk> blade_element;
  airloads::DiskLoad applied;
  airloads::DiskLoad evaluated;
  airloads::AirloadMap airloads;
  airloads::InflowMap inflow;
  std::vector<Eigen::Vector3d> air;
};

}  // namespace

ActuatorDiskFlow::ActuatorDiskFlow(const DiskFlowSettings& settings,
                                   const airloads::FlowConditions& conditions,
                                   const std::vector<airloads::RotorGeometry>& rotors,
                                   const std::vector<double>& thrust_estimate_N)
    : settings_(settings), conditions_(conditions), geometry_(rotors) {
  check_settings(settings_);
  if (rotors.empty() || thrust_estimate_N.size() != rotors.size()) {
    throw FvInputError("", "rotors",
                       std::to_string(rotors.size()) + " rotors, " +
                           std::to_string(thrust_estimate_N.size()) + " thrusts",
                       "at least one rotor and one thrust estimate per rotor");
  }
  if (settings_.threads > 0) {
    omp_set_num_threads(settings_.threads);
  }
  const double rho = conditions_.atmosphere.density_kg_m3;
  double radius = 0.0;
  double v_h = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    radius = std::max(radius, rotors[n].radius_m);
    centre += rotors[n].position_m / static_cast<double>(rotors.size());
    const double t = std::abs(thrust_estimate_N[n]);
    v_h = std::max(v_h, std::sqrt(t / (2.0 * rho * rotors[n].disk_area_m2())));
  }
  const Eigen::Vector3d wind = conditions_.wind_m_s;
  reference_velocity_m_s_ = wind.norm() + v_h;
  if (!(reference_velocity_m_s_ > 0.0)) {
    throw FvInputError("", "thrust_estimate_N", "0 with no wind",
                       "a thrust estimate > 0 or a wind: the viscosity is U_ref R / Re");
  }
  const double h = radius / settings_.cells_per_radius;
  // Refinement bands across the disks, on the grid axis closest to each disk's normal.
  std::array<std::vector<AxisBand>, 3> bands;
  disk_normal_spacing_m_ = h;
  if (settings_.disk_band_cells_per_radius > 0) {
    const double h_band = radius / settings_.disk_band_cells_per_radius;
    disk_normal_spacing_m_ = h_band;
    for (const airloads::RotorGeometry& g : rotors) {
      const airloads::HubFrame frame = airloads::HubFrame::of(g);
      Eigen::Index a = 0;
      const Eigen::Vector3d normal = frame.thrust_axis();
      normal.cwiseAbs().maxCoeff(&a);
      // A disk tilted by theta from the band axis spans +-R sin(theta) along it.
      const double tilt_extent = g.radius_m * std::sqrt(std::max(0.0, 1.0 - normal(a) * normal(a)));
      bands[static_cast<std::size_t>(a)].push_back(
          {frame.origin_m(a), settings_.disk_band_half_width_R * radius + tilt_extent, h_band});
    }
  }
  if (settings_.kernel_width_m > 0.0 && settings_.kernel_width_m < 0.5 * disk_normal_spacing_m_) {
    bad_setting("kernel_width_m", settings_.kernel_width_m,
                ">= half a cell across the disk (" +
                    number_for_message(0.5 * disk_normal_spacing_m_) +
                    " m at this grid): a thinner force layer is not resolved");
  }
  Grid grid;
  for (int a = 0; a < 3; ++a) {
    grid.axes[static_cast<std::size_t>(a)] = Axis::stretched(
        centre(a) + settings_.domain_lo_R(a) * radius,
        centre(a) + settings_.domain_hi_R(a) * radius, centre(a) + settings_.fine_lo_R(a) * radius,
        centre(a) + settings_.fine_hi_R(a) * radius, h, settings_.growth_ratio,
        bands[static_cast<std::size_t>(a)]);
  }
  std::array<Boundary, 6> boundaries;
  int main_axis = 2;
  if (wind.norm() > 0.0) {
    wind.cwiseAbs().maxCoeff(&main_axis);
  }
  for (int a = 0; a < 3; ++a) {
    for (int high = 0; high < 2; ++high) {
      Boundary& b = boundaries[static_cast<std::size_t>(box_face_index(a, high != 0))];
      b.velocity_m_s = wind;
      const double inward = high != 0 ? -wind(a) : wind(a);  // wind component into the box
      if (settings_.boundaries != DomainBoundaries::free_air && a != main_axis) {
        b.type = settings_.boundaries == DomainBoundaries::wind_tunnel_no_slip
                     ? BoundaryType::no_slip_wall
                     : BoundaryType::slip_wall;
        b.velocity_m_s = Eigen::Vector3d::Zero();
      } else if (inward > 1e-3 * wind.norm() && inward > 0.0) {
        b.type = BoundaryType::velocity_inlet;
      } else {
        b.type = BoundaryType::far_field;
      }
    }
  }
  FlowSettings fs;
  fs.density_kg_m3 = rho;
  fs.kinematic_viscosity_m2_s = reference_velocity_m_s_ * radius / settings_.reynolds_number;
  fs.smagorinsky_constant = settings_.smagorinsky_constant;
  fs.convection = settings_.convection;
  fs.momentum_relaxation = settings_.momentum_relaxation;
  fs.pressure_relaxation = settings_.pressure_relaxation;
  fs.momentum_sweeps = settings_.momentum_sweeps;
  fs.pressure_tolerance = settings_.pressure_tolerance;
  fs.divergence_speed_m_s = 50.0 * reference_velocity_m_s_;
  SolidMask solid =
      solid_mask(grid, settings_.bodies, settings_.bodies_location, settings_.bodies_file);
  solver_ = std::make_unique<FlowSolver>(std::move(grid), fs, boundaries, std::move(solid));
  solver_->initialise(settings_.boundaries == DomainBoundaries::free_air || main_axis != 2 ? wind
                                                                                           : wind);
  rotor_nodes_.resize(rotors.size());
  last_loads_.resize(rotors.size());
}

ActuatorDiskFlow::~ActuatorDiskFlow() = default;

double ActuatorDiskFlow::kernel_width_m() const {
  return settings_.kernel_width_m > 0.0 ? settings_.kernel_width_m
                                        : settings_.kernel_width_cells * disk_normal_spacing_m_;
}

std::string ActuatorDiskFlow::describe_boundaries() const {
  static const char* faces[6] = {"x-min", "x-max", "y-min", "y-max", "z-min", "z-max"};
  std::ostringstream out;
  for (int f = 0; f < 6; ++f) {
    const Boundary& b = solver_->boundaries()[static_cast<std::size_t>(f)];
    out << faces[f] << ": ";
    switch (b.type) {
      case BoundaryType::velocity_inlet:
        out << "velocity inlet (" << b.velocity_m_s.transpose() << ") m/s";
        break;
      case BoundaryType::pressure_outlet:
        out << "pressure outlet";
        break;
      case BoundaryType::far_field:
        out << "far field (pressure boundary, entrains at free-stream total pressure)";
        break;
      case BoundaryType::slip_wall:
        out << "slip wall";
        break;
      case BoundaryType::no_slip_wall:
        out << "no-slip wall";
        break;
    }
    out << "\n";
  }
  return out.str();
}

Eigen::Vector3d ActuatorDiskFlow::velocity_m_s(const Eigen::Vector3d& point_m) const {
  return solver_->velocity_at(point_m);
}

DiskFlowRun ActuatorDiskFlow::run(const std::vector<airloads::RotorDiskState>& rotors,
                                  DiskLoadMode mode,
                                  const std::function<void(const DiskFlowProgress&)>& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (rotors.size() != geometry_.size()) {
    throw FvInputError("", "rotors", std::to_string(rotors.size()) + " rotor states",
                       std::to_string(geometry_.size()) + " (as at construction)");
  }
  const airloads::AtmosphereState& atm = conditions_.atmosphere;
  double radius = 0.0;
  for (const auto& g : geometry_)
    radius = std::max(radius, g.radius_m);
  const double spacing = radius / settings_.cells_per_radius;
  std::vector<RotorRun> rr(rotors.size());
  for (std::size_t n = 0; n < rotors.size(); ++n) {
    const airloads::RotorDiskState& st = rotors[n];
    const std::string where = "rotors[" + std::to_string(n) + "]";
    airloads::validate(st, "fv::ActuatorDiskFlow::run " + where);
    if (!same_geometry(st.geometry, geometry_[n])) {
      throw FvInputError("", where + ".geometry", st.geometry.name,
                         "the radius, hub position, shaft tilts and rotation the flow was built "
                         "with (rotor '" +
                             geometry_[n].name + "')");
    }
    RotorNodes& rn = rotor_nodes_[n];
    if (!rn.grid.approx_equal(st.grid) || rn.nodes.empty()) {
      const airloads::HubFrame frame = st.hub_frame();
      airloads::DiskSpreading spreading;
      spreading.width_m = kernel_width_m();
      spreading.ramp_m = settings_.edge_ramp_m > 0.0 ? settings_.edge_ramp_m : spacing;
      spreading.root_m = st.grid.root_r_R() * st.geometry.radius_m;
      spreading.tip_m = st.grid.tip_r_R() * st.geometry.radius_m;
      rn = RotorNodes{};
      rn.grid = st.grid;
      const double reach = spreading.radial_extent_m() + spreading.normal_extent_m() + spacing;
      std::array<double, 3> area{};
      for (int c = 0; c < 3; ++c) {
        const auto nodes = solver_->nodes(c);
        std::array<std::pair<int, int>, 3> range{};
        for (int a = 0; a < 3; ++a) {
          int lo = nodes[static_cast<std::size_t>(a)], hi = -1;
          for (int i = 0; i < nodes[static_cast<std::size_t>(a)]; ++i) {
            const double x = solver_->node_coordinate(c, a, i);
            if (std::abs(x - frame.origin_m(a)) <= reach) {
              lo = std::min(lo, i);
              hi = std::max(hi, i);
            }
          }
          range[static_cast<std::size_t>(a)] = {lo, hi};
        }
        for (int k = range[2].first; k <= range[2].second; ++k) {
          for (int j = range[1].first; j <= range[1].second; ++j) {
            for (int i = range[0].first; i <= range[0].second; ++i) {
              const Eigen::Vector3d x{solver_->node_coordinate(c, 0, i),
                                      solver_->node_coordinate(c, 1, j),
                                      solver_->node_coordinate(c, 2, k)};
              const airloads::HubFrame::DiskCoordinates d = frame.disk_coordinates(x);
              const double w = spreading.weight(d);
              if (w <= 0.0 || solver_->on_blocked_face(c, i, j, k)) continue;
              RotorNodes::Node node;
              node.component = c;
              node.index = {i, j, k};
              node.weight_1_m = w;
              node.stencil =
                  airloads::bilinear_stencil(st.grid, d.r_m / st.geometry.radius_m, d.psi_rad);
              node.thrust_component = frame.thrust_axis()(c);
              node.tangential_component = frame.tangential_axis(d.psi_rad)(c);
              area[static_cast<std::size_t>(c)] += w * solver_->node_volume(c, i, j, k);
              rn.nodes.push_back(node);
            }
          }
        }
      }
      // The discrete volume integral of the kernel approximates the annulus area to O(h^2)
      // (ramp and Gaussian resolved by one cell); rescale so that every component carries
      // exactly the integrated load of the exchange grid.
      const double exact = std::numbers::pi * (spreading.tip_m * spreading.tip_m -
                                               spreading.root_m * spreading.root_m);
      for (std::size_t c = 0; c < 3; ++c) {
        rn.normalisation[c] = area[c] > 0.0 ? exact / area[c] : 1.0;
      }
      for (std::size_t kk = 0; kk < st.grid.n_psi(); ++kk) {
        for (std::size_t ii = 0; ii < st.grid.n_r(); ++ii) {
          rn.sample_points.push_back(
              frame.point_m(st.grid.r_R(ii) * st.geometry.radius_m, st.grid.psi_rad(kk)));
        }
      }
    }
    RotorRun& r = rr[n];
    r.state = &st;
    r.inflow = airloads::InflowMap::zeros(st.grid);
    r.air.assign(st.grid.size(), Eigen::Vector3d::Zero());
  }

  auto sample_disk = [&](std::size_t n) {
    RotorRun& r = rr[n];
    const RotorNodes& rn = rotor_nodes_[n];
    const Eigen::Vector3d axis = r.state->hub_frame().thrust_axis();
    const double tip_speed = r.state->tip_speed_m_s();
    const std::size_t nr = r.state->grid.n_r();
    for (std::size_t p = 0; p < rn.sample_points.size(); ++p) {
      r.air[p] = solver_->velocity_at(rn.sample_points[p]);
      r.inflow.inflow_ratio(static_cast<Eigen::Index>(p % nr), static_cast<Eigen::Index>(p / nr)) =
          -r.air[p].dot(axis) / tip_speed;
    }
  };
  // Body force of all rotors from their applied loads: the fluid receives -(p_z e_z - p_x e_t)
  // per disk area (airloads/actuator_disk.hpp), spread by the kernel weight.
  auto apply_forces = [&]() {
    solver_->clear_body_force();
    for (std::size_t n = 0; n < rr.size(); ++n) {
      const RotorNodes& rn = rotor_nodes_[n];
      const airloads::DiskLoad& load = rr[n].applied;
      for (const RotorNodes::Node& node : rn.nodes) {
        const double pz = node.stencil.apply(load.thrust_Pa);
        const double px = node.stencil.apply(load.in_plane_Pa);
        solver_->body_force(node.component, node.index[0], node.index[1], node.index[2]) -=
            rn.normalisation[static_cast<std::size_t>(node.component)] * node.weight_1_m *
            (pz * node.thrust_component - px * node.tangential_component);
      }
    }
  };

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
    const airloads::DiskLoad& last = last_loads_[n];
    if (mode == DiskLoadMode::blade_element && last.grid.approx_equal(st.grid) &&
        !last.grid.empty()) {
      r.applied = last;  // continue from the previous cycle's relaxed load
      r.applied.relax_towards(r.evaluated, settings_.load_relaxation);
    } else {
      r.applied = r.evaluated;
    }
  }
  apply_forces();

  DiskFlowRun result;
  const std::size_t first_history = solver_->history().size();
  Residuals last;
  double load_change = 0.0;
  bool converged = false;
  std::int64_t it = 0;
  // Inflow maps of the last steady_window + 1 iterations (ring buffer) for the disk criterion.
  const auto window = static_cast<std::size_t>(settings_.steady_window);
  std::vector<std::vector<Eigen::ArrayXXd>> inflow_history(rr.size());
  double disk_change = std::numeric_limits<double>::infinity();
  for (; it < settings_.max_iterations; ++it) {
    if (mode == DiskLoadMode::blade_element && it > 0 && it % settings_.load_update_interval == 0) {
      load_change = 0.0;
      for (std::size_t n = 0; n < rr.size(); ++n) {
        RotorRun& r = rr[n];
        sample_disk(n);
        r.evaluated = r.blade_element->evaluate(r.air, &r.airloads);
        const double scale = std::max(r.evaluated.thrust_Pa.abs().maxCoeff(), 1e-30);
        load_change = std::max(
            load_change, (r.evaluated.thrust_Pa - r.applied.thrust_Pa).abs().maxCoeff() / scale);
        r.applied.relax_towards(r.evaluated, settings_.load_relaxation);
      }
      apply_forces();
    }
    last = solver_->iterate();
    disk_change = 0.0;
    for (std::size_t n = 0; n < rr.size(); ++n) {
      sample_disk(n);
      auto& h = inflow_history[n];
      h.push_back(rr[n].inflow.inflow_ratio);
      if (h.size() > window + 1) h.erase(h.begin());
      const double scale = std::max(h.back().abs().maxCoeff(), 1e-12);
      disk_change = h.size() <= window
                        ? std::numeric_limits<double>::infinity()
                        : std::max(disk_change, (h.back() - h.front()).abs().maxCoeff() / scale);
    }
    const bool loads_steady =
        mode != DiskLoadMode::blade_element ||
        (it >= settings_.load_update_interval && load_change < settings_.steady_tolerance);
    if (progress && (it + 1) % settings_.progress_interval == 0) {
      DiskFlowProgress p;
      p.iteration = it + 1;
      p.max_iterations = settings_.max_iterations;
      p.residual = last.max();
      p.steady_tolerance = settings_.steady_tolerance;
      p.elapsed_s = std::chrono::duration<double>(clock::now() - start).count();
      for (std::size_t n = 0; n < rr.size(); ++n) {
        sample_disk(n);
        p.thrust_N.push_back(
            airloads::integrate(rr[n].applied, rr[n].state->geometry.radius_m).thrust_N);
        p.inflow_ratio_mean.push_back(
            airloads::disk_integral(rr[n].state->grid, rr[n].inflow.inflow_ratio) /
            airloads::annulus_area(rr[n].state->grid));
      }
      progress(p);
    }
    if (solver_->iterations() > 5 && last.max() < settings_.steady_tolerance && loads_steady &&
        disk_change < settings_.disk_steady_tolerance) {
      converged = true;
      ++it;
      break;
    }
  }

  for (std::size_t n = 0; n < rr.size(); ++n) {
    RotorRun& r = rr[n];
    const airloads::RotorDiskState& st = *r.state;
    sample_disk(n);
    if (mode == DiskLoadMode::blade_element) {
      r.evaluated = r.blade_element->evaluate(r.air, &r.airloads);
    }
    const airloads::DiskTotals t = airloads::integrate(r.evaluated, st.geometry.radius_m);
    airloads::RotorDiskResult out;
    out.airloads = r.airloads;
    out.inflow = r.inflow;
    out.thrust_N = t.thrust_N;
    out.torque_Nm = t.torque_Nm;
    airloads::set_derived_means(out, st, atm.density_kg_m3);
    result.rotors.push_back(std::move(out));
    last_loads_[n] = r.applied;
  }
  result.steps = it;
  result.converged = converged;
  result.residual = last.max();
  result.wall_time_s = std::chrono::duration<double>(clock::now() - start).count();
  result.seconds_per_cell_iteration =
      it > 0 ? result.wall_time_s / (static_cast<double>(solver_->grid().cells()) * it) : 0.0;
  result.history.assign(solver_->history().begin() + static_cast<std::ptrdiff_t>(first_history),
                        solver_->history().end());
  std::ostringstream msg;
  msg.precision(3);
  msg << (converged ? "steady after " : "not steady after ") << it << " iterations (residual "
      << last.max() << ", tolerance " << settings_.steady_tolerance << "; inflow change "
      << disk_change << " over " << settings_.steady_window << " iterations, tolerance "
      << settings_.disk_steady_tolerance << "; " << solver_->grid().cells() << " cells, "
      << result.wall_time_s << " s)";
  result.message = msg.str();
  return result;
}

void ActuatorDiskFlow::save_restart(const std::filesystem::path& path) const {
  RestartHeader header;
  header.cells = {grid().n(0), grid().n(1), grid().n(2)};
  header.iteration = solver_->iterations();
  header.grid_checksum = grid_checksum(grid());
  const std::vector<double> state = solver_->state();
  write_restart_file(path, header, state);
}

void ActuatorDiskFlow::load_restart(const std::filesystem::path& path) {
  RestartHeader expected;
  expected.cells = {grid().n(0), grid().n(1), grid().n(2)};
  expected.grid_checksum = grid_checksum(grid());
  std::int64_t iteration = 0;
  const std::vector<double> state = read_restart_file(path, expected, iteration);
  try {
    solver_->set_state(state, iteration);
  } catch (const FvInputError& e) {
    throw FvInputError(path.string(), "payload", e.value(), e.expected());
  }
}

void ActuatorDiskFlow::write_vtr(const std::filesystem::path& path) const {
  fv::write_vtr(path, *solver_);
}

}  // namespace rotorcouple::fv
