// ActuatorDiskFlow::run_lines: the rotors as moving actuator lines (docs/actuator-lines.md).
// Each step: blade elements placed at their azimuth, air sampled there, loads from the airfoil
// tables, forces projected (actuator_line.hpp), one lattice step; the loads and the inflow are
// phase-averaged on the exchange grid revolution by revolution.
#include <omp.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "airloads/actuator_disk.hpp"
#include "airloads/disk_field.hpp"
#include "solvers/lbm/actuator_disk_flow.hpp"
#include "solvers/lbm/filtered_lifting_line.hpp"
#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::lbm {
namespace {

Vec3 as_vec3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Phase averages on one rotor's exchange grid: every sample at azimuth psi is deposited on the
// two bracketing grid azimuths with linear weights; a field is the weighted mean per point.
struct PhaseBins {
  explicit PhaseBins(const airloads::DiskGrid& g)
      : grid(g),
        weight(Eigen::ArrayXXd::Zero(static_cast<Eigen::Index>(g.n_r()),
                                     static_cast<Eigen::Index>(g.n_psi()))),
        M2cn(weight),
        M2cc(weight),
        M2cm(weight),
        lambda(weight) {}

  void add(std::size_t station, double psi_rad, const airloads::MachScaledCoefficients& c,
           double inflow_ratio) {
    const double n = static_cast<double>(grid.n_psi());
    double x = psi_rad / (2.0 * std::numbers::pi) * n;
    x -= n * std::floor(x / n);
    const auto k0 = std::min(static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(n) - 1);
    const Eigen::Index k1 = (k0 + 1) % static_cast<Eigen::Index>(n);
    const double w1 = x - static_cast<double>(k0);
    const auto i = static_cast<Eigen::Index>(station);
    for (const auto& [k, w] : {std::pair{k0, 1.0 - w1}, std::pair{k1, w1}}) {
      weight(i, k) += w;
      M2cn(i, k) += w * c.mach2_cn;
      M2cc(i, k) += w * c.mach2_cc;
      M2cm(i, k) += w * c.mach2_cm;
      lambda(i, k) += w * inflow_ratio;
    }
  }

  // The mean maps; an azimuth no blade passed near (a grid finer than the blades' step) takes
  // the periodic linear interpolation between the nearest azimuths that have samples.
  std::pair<airloads::AirloadMap, airloads::InflowMap> means() const {
    airloads::AirloadMap a = airloads::AirloadMap::zeros(grid);
    airloads::InflowMap l = airloads::InflowMap::zeros(grid);
    const Eigen::Index nr = weight.rows(), np = weight.cols();
    for (Eigen::Index i = 0; i < nr; ++i) {
      std::vector<Eigen::Index> known;
      for (Eigen::Index k = 0; k < np; ++k)
        if (weight(i, k) > 0.0) known.push_back(k);
      if (known.empty()) continue;
      for (Eigen::Index k = 0; k < np; ++k) {
        auto value = [&](Eigen::Index q, const Eigen::ArrayXXd& sum) {
          return sum(i, q) / weight(i, q);
        };
        auto fill = [&](const Eigen::ArrayXXd& sum) {
          if (weight(i, k) > 0.0) return value(k, sum);
          // Nearest known azimuths before and after k (periodic).
          auto after = std::upper_bound(known.begin(), known.end(), k);
          const Eigen::Index hi = after == known.end() ? known.front() + np : *after;
          const Eigen::Index lo = after == known.begin() ? known.back() - np : *(after - 1);
          const double t = static_cast<double>(k - lo) / static_cast<double>(hi - lo);
          return (1.0 - t) * value((lo + np) % np, sum) + t * value(hi % np, sum);
        };
        a.M2cn(i, k) = fill(M2cn);
        a.M2cc(i, k) = fill(M2cc);
        a.M2cm(i, k) = fill(M2cm);
        l.inflow_ratio(i, k) = fill(lambda);
      }
    }
    return {a, l};
  }

  airloads::DiskGrid grid;
  Eigen::ArrayXXd weight, M2cn, M2cc, M2cm, lambda;
};

// One revolution's phase averages and means of one rotor.
struct Revolution {
  airloads::AirloadMap airloads;
  airloads::InflowMap inflow;
  double thrust_N = 0.0;
  double torque_Nm = 0.0;
};

// The filtered lifting-line state of one blade: the previous step's circulation and lift
// directions, and the relaxed correction (m/s along the lift direction) per station.
struct BladeWake {
  std::vector<double> circulation_m2_s, correction_m_s;
  std::vector<Eigen::Vector3d> lift_axis;
};

// Everything run_lines tracks of one rotor.
struct LineRotor {
  const airloads::RotorDiskState* state = nullptr;
  airloads::RotorDiskState line_state;  // the state with the line's tip-loss choice
  std::unique_ptr<airloads::BladeElementDisk> blade_element;
  airloads::HubFrame frame;
  std::vector<double> span_width_m;  // per station: the Voronoi interval of the stations
  std::vector<double> chord_m;
  // Span positions of the stations and of the element boundaries (m from the hub), the optimal
  // cores (filtered_lifting_line.hpp), one wake state per blade.
  std::vector<double> station_m, boundary_m, optimal_width_m;
  std::vector<BladeWake> wakes;
  std::vector<Revolution> revolutions;
  PhaseBins bins;
  double thrust_sum_N = 0.0, torque_sum_Nm = 0.0;
  std::int64_t samples = 0;
  double latest_thrust_N = 0.0, latest_lambda = 0.0;

  explicit LineRotor(const airloads::RotorDiskState& st)
      : state(&st), line_state(st), bins(st.grid) {}
};

// The station intervals: from the root station to midway to the next, between midpoints, and
// from the last midpoint to the tip station, so that the elements tile the loaded span.
std::vector<double> span_widths_m(const airloads::DiskGrid& grid, double radius_m) {
  const std::size_t n = grid.n_r();
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = i == 0 ? grid.r_R(0) : 0.5 * (grid.r_R(i - 1) + grid.r_R(i));
    const double hi = i + 1 == n ? grid.r_R(n - 1) : 0.5 * (grid.r_R(i) + grid.r_R(i + 1));
    w[i] = (hi - lo) * radius_m;
  }
  return w;
}

// Which rotor and station an actuator point is, at which azimuth, with the blade-plane normal and
// the direction of motion there (case frame).
struct ElementPlace {
  std::size_t rotor = 0;
  std::size_t blade = 0;
  std::size_t station = 0;
  double psi_rad = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d tangential = Eigen::Vector3d::UnitY();
};

// The mean of revolutions [first, first + count).
Revolution mean_of(const std::vector<Revolution>& revolutions, std::size_t first,
                   std::size_t count) {
  Revolution m{airloads::AirloadMap::zeros(revolutions[first].airloads.grid),
               airloads::InflowMap::zeros(revolutions[first].inflow.grid)};
  const double w = 1.0 / static_cast<double>(count);
  for (std::size_t q = first; q < first + count; ++q) {
    m.airloads += revolutions[q].airloads * w;
    m.inflow += revolutions[q].inflow * w;
    m.thrust_N += revolutions[q].thrust_N * w;
    m.torque_Nm += revolutions[q].torque_Nm * w;
  }
  return m;
}

// Relative change of the revolution means from the previous revolution: the thrust and the
// c_CFD map (coupler-weighted L2 norm).
double periodic_change(const Revolution& now, const Revolution& before,
                       const Eigen::Vector3d& field_weights, double thrust_scale_N) {
  const airloads::AirloadWeights w{field_weights(0), field_weights(1), field_weights(2)};
  const double map_norm = airloads::l2_norm(now.airloads, w);
  const double map_change =
      map_norm > 0.0 ? airloads::l2_norm(now.airloads - before.airloads, w) / map_norm : 0.0;
  const double thrust_change =
      std::abs(now.thrust_N - before.thrust_N) / std::max(std::abs(now.thrust_N), thrust_scale_N);
  return std::max(map_change, thrust_change);
}

}  // namespace

DiskFlowRun ActuatorDiskFlow::run_lines(
    const std::vector<airloads::RotorDiskState>& rotors,
    const std::function<void(const DiskFlowProgress&)>& progress) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (settings_.rotor_model != RotorModel::actuator_line)
    throw LbmInputError("", "DiskFlowSettings.rotor_model", to_string(settings_.rotor_model),
                        "actuator-line for run_lines (a disk flow runs with run())");
  check_rotor_states(rotors, "ActuatorDiskFlow::run_lines");
  const ActuatorLineSettings& ls = settings_.line;
  const airloads::AtmosphereState& atm = conditions_.atmosphere;
  const double dx = units_.dx_m(), dt = units_.dt_s();
  const double velocity_scale = dx / dt;
  // Lines take the rotor's tip-loss factor on the lift (or none), as the papers' lines do: the
  // disk's inflow corrections stand in for tip vortices that a line resolves (in part) itself.
  airloads::DiskTipTreatment lift_factor;
  lift_factor.model = airloads::DiskTipModel::lift_factor;

  std::vector<LineRotor> lr;
  lr.reserve(rotors.size());
  double largest_omega = 0.0, thrust_scale_N = 0.0;
  for (const airloads::RotorDiskState& st : rotors) {
    LineRotor& r = lr.emplace_back(st);
    if (!ls.tip_loss) r.line_state.tip_loss = airloads::TipLoss();
    r.blade_element = std::make_unique<airloads::BladeElementDisk>(r.line_state, atm, lift_factor,
                                                                   conditions_.wind_m_s);
    r.frame = st.hub_frame();
    r.span_width_m = span_widths_m(st.grid, st.geometry.radius_m);
    const std::size_t n_r = st.grid.n_r();
    r.boundary_m.push_back(st.grid.r_R(0) * st.geometry.radius_m);
    for (std::size_t i = 0; i < n_r; ++i) {
      r.chord_m.push_back(st.geometry.chord_m(st.grid.r_R(i)));
      r.station_m.push_back(st.grid.r_R(i) * st.geometry.radius_m);
      r.boundary_m.push_back(r.boundary_m.back() + r.span_width_m[i]);
      r.optimal_width_m.push_back(ls.optimal_width_chords * r.chord_m.back());
    }
    r.wakes.assign(static_cast<std::size_t>(st.geometry.blades),
                   BladeWake{std::vector<double>(n_r, 0.0), std::vector<double>(n_r, 0.0),
                             std::vector<Eigen::Vector3d>(n_r, r.frame.thrust_axis())});
    largest_omega = std::max(largest_omega, st.omega_rad_s);
    const double tip = st.tip_speed_m_s();
    thrust_scale_N =
        std::max(thrust_scale_N, 1e-4 * atm.density_kg_m3 * st.geometry.disk_area_m2() * tip * tip);
  }
  // A revolution of the fastest rotor sets the bookkeeping; every rotor turns at least once in it.
  const auto steps_per_revolution =
      static_cast<std::int64_t>(std::ceil(2.0 * std::numbers::pi / (largest_omega * dt)));
  const std::int64_t max_steps = std::min<std::int64_t>(
      settings_.max_steps, static_cast<std::int64_t>(ls.max_revolutions) * steps_per_revolution);
  // From rest the loads ramp up over the first revolution (no impulsive start).
  const bool fresh = lattice_->time_step() == 0;
  const Solver& solver = lattice_->level(0);
  const GridSize size = solver.grid().size();

  // The core of the line's trailed vorticity on the lattice (filtered_lifting_line.hpp): the
  // kernel's width in the plane normal to the span.
  const double les_core_m = dx * (ls.kernel.type == ProjectionKernelType::anisotropic_gaussian
                                      ? std::sqrt(ls.kernel.chord_width * ls.kernel.thickness_width)
                                      : ls.kernel.width);
  // The relaxed correction of every blade from its circulation of the step before.
  auto update_corrections = [&] {
    for (LineRotor& r : lr)
      for (BladeWake& w : r.wakes) {
        const std::vector<double> target = filtered_lifting_line_correction(
            r.station_m, r.boundary_m, w.circulation_m2_s, r.optimal_width_m, les_core_m);
        for (std::size_t i = 0; i < target.size(); ++i)
          w.correction_m_s[i] += ls.correction_relaxation * (target[i] - w.correction_m_s[i]);
      }
  };

  std::vector<ActuatorPoint> points;
  KernelStencil stencil;  // rebuilt every step in the same storage
  const int line_threads =
      solver.config().threads > 0 ? solver.config().threads : omp_get_max_threads();
  std::vector<CellForce> forces;
  std::vector<ElementPlace> places;
  auto place = [&](double time_s) {
    points.clear();
    places.clear();
    for (std::size_t n = 0; n < lr.size(); ++n) {
      const LineRotor& r = lr[n];
      const airloads::RotorDiskState& st = *r.state;
      const airloads::HubFrame& f = r.frame;
      const Eigen::Vector3d e_z = f.thrust_axis();
      for (int b = 0; b < st.geometry.blades; ++b) {
        const double psi = st.geometry.azimuth_phase_rad + st.omega_rad_s * time_s +
                           2.0 * std::numbers::pi * b / st.geometry.blades;
        const Eigen::Vector3d e_r = f.radial_axis(psi), e_t = f.tangential_axis(psi);
        for (std::size_t i = 0; i < st.grid.n_r(); ++i) {
          const airloads::BladeElementDisk::Motion m = r.blade_element->motion_at(i, psi);
          const double radius = st.grid.r_R(i) * st.geometry.radius_m;
          // Small flap angle, as blade_velocities: span e_r + beta e_z, normal e_z - beta e_r.
          const Eigen::Vector3d span = (e_r + m.flap_rad * e_z).normalized();
          const Eigen::Vector3d normal = (e_z - m.flap_rad * e_r).normalized();
          // Leading edge along the motion, raised by the pitch.
          const Eigen::Vector3d leading =
              std::cos(m.pitch_rad) * e_t + std::sin(m.pitch_rad) * normal;
          ActuatorPoint p;
          p.position =
              as_vec3(lattice_coordinates(f.point_m(radius, psi) + radius * m.flap_rad * e_z));
          p.span_axis = as_vec3(span);
          p.chord_axis = as_vec3(-leading);
          p.thickness_axis = as_vec3(span.cross(-leading));
          p.span_width = r.span_width_m[i] / dx;
          p.chord = r.chord_m[i] / dx;
          points.push_back(p);
          places.push_back({n, static_cast<std::size_t>(b), i, psi, normal, e_t});
        }
      }
    }
  };

  DiskFlowRun result;
  std::int64_t steps = 0;
  double measure = std::numeric_limits<double>::infinity();
  bool converged = false;
  std::int64_t next_progress = settings_.progress_interval_steps;
  std::int64_t revolution_start = 0;
  while (steps < max_steps) {
    const double time_s = static_cast<double>(lattice_->time_step()) * dt;
    place(time_s);
    rebuild_kernel_stencil(points, ls.kernel, size, stencil, line_threads);
    const std::vector<Vec3> u = sample_velocities(solver, points, stencil, ls.sampling);
    const double ramp =
        fresh ? std::min(1.0, static_cast<double>(steps + 1) / steps_per_revolution) : 1.0;
    for (LineRotor& r : lr)
      r.latest_thrust_N = 0.0;
    if (ls.filtered_lifting_line) update_corrections();
    for (std::size_t p = 0; p < points.size(); ++p) {
      const ElementPlace& e_place = places[p];
      LineRotor& r = lr[e_place.rotor];
      BladeWake& wake = r.wakes[e_place.blade];
      const std::size_t i = e_place.station;
      const double psi = e_place.psi_rad;
      const Eigen::Vector3d air = Eigen::Vector3d(u[p][0], u[p][1], u[p][2]) * velocity_scale;
      const Eigen::Vector3d corrected =
          ls.filtered_lifting_line
              ? Eigen::Vector3d(air + wake.correction_m_s[i] * wake.lift_axis[i])
              : air;
      const airloads::BladeElementDisk::PointResult e =
          r.blade_element->evaluate_at(i, psi, corrected);
      if (ls.filtered_lifting_line) {
        // Γ = L' / (ρ U) of the load the fluid receives (ramped), and the lift direction:
        // normal to the relative wind in the section plane, tilted back by the inflow angle.
        const double speed_m_s = e.airloads.mach * atm.speed_of_sound_m_s;
        wake.circulation_m2_s[i] = speed_m_s > 0.0 ? ramp * e.airloads.forces.lift_N_per_m /
                                                         (atm.density_kg_m3 * speed_m_s)
                                                   : 0.0;
        const double phi = e.airloads.inflow_angle_rad;
        wake.lift_axis[i] = std::cos(phi) * e_place.normal - std::sin(phi) * e_place.tangential;
      }
      const Eigen::Vector3d e_z = r.frame.thrust_axis();
      // The air's force on the element [N]: F_z along the blade-plane normal, F_x against the
      // motion; the fluid receives its opposite.
      const Eigen::Vector3d on_blade_N =
          r.span_width_m[i] * (e.airloads.forces.thrust_N_per_m * e_place.normal -
                               e.airloads.forces.in_plane_N_per_m * e_place.tangential);
      for (int a = 0; a < 3; ++a)
        points[p].force[static_cast<std::size_t>(a)] =
            -ramp * units_.cell_force_to_lattice(on_blade_N(a));
      const double lambda = -air.dot(e_z) / r.state->tip_speed_m_s();
      r.bins.add(i, psi, e.airloads.mach_scaled, lambda);
      const double thrust_N = on_blade_N.dot(e_z);
      r.thrust_sum_N += thrust_N;
      r.torque_sum_Nm += r.state->grid.r_R(i) * r.state->geometry.radius_m * r.span_width_m[i] *
                         e.airloads.forces.in_plane_N_per_m;
      r.latest_thrust_N += thrust_N;
    }
    for (LineRotor& r : lr)
      ++r.samples;
    lattice_->set_forces(0, project_forces(points, stencil));
    lattice_->step(1);
    ++steps;

    if (steps - revolution_start >= steps_per_revolution) {
      // A revolution is complete. The measure: the change of the mean over the last
      // average_revolutions revolutions from the mean over the ones before them (a hover wake is
      // not exactly periodic: the averaged loads settle where single revolutions do not).
      const auto window = static_cast<std::size_t>(ls.average_revolutions);
      // The ramp's revolution is not part of the periodic state.
      const std::size_t skip = fresh ? 1 : 0;
      double change = 0.0;
      for (LineRotor& r : lr) {
        Revolution rev;
        std::tie(rev.airloads, rev.inflow) = r.bins.means();
        rev.thrust_N = r.thrust_sum_N / static_cast<double>(r.samples);
        rev.torque_Nm = r.torque_sum_Nm / static_cast<double>(r.samples);
        r.bins = PhaseBins(r.state->grid);
        r.thrust_sum_N = r.torque_sum_Nm = 0.0;
        r.samples = 0;
        r.latest_lambda = airloads::disk_integral(r.state->grid, rev.inflow.inflow_ratio) /
                          airloads::annulus_area(r.state->grid);
        r.revolutions.push_back(std::move(rev));
        const std::size_t have = r.revolutions.size();
        change = have >= skip + 2 * window
                     ? std::max(change,
                                periodic_change(mean_of(r.revolutions, have - window, window),
                                                mean_of(r.revolutions, have - 2 * window, window),
                                                settings_.error_field_weights, thrust_scale_N))
                     : std::numeric_limits<double>::infinity();
      }
      revolution_start = steps;
      measure = change;
      if (measure <= ls.periodic_tolerance) {
        converged = true;
        break;
      }
    }
    if (progress && steps >= next_progress) {
      next_progress += settings_.progress_interval_steps;
      DiskFlowProgress p;
      p.step = steps;
      p.max_steps = max_steps;
      p.steady_measure = measure;
      p.steady_tolerance = ls.periodic_tolerance;
      p.elapsed_s = std::chrono::duration<double>(clock::now() - start).count();
      p.mlups = p.elapsed_s > 0.0 ? lattice_->cell_updates_per_step() * static_cast<double>(steps) /
                                        p.elapsed_s / 1e6
                                  : 0.0;
      for (const LineRotor& r : lr) {
        p.thrust_N.push_back(r.latest_thrust_N);
        p.inflow_ratio_mean.push_back(r.latest_lambda);
      }
      progress(p);
    }
  }
  lattice_->check_divergence();

  // The phase averages of the last average_revolutions complete revolutions.
  for (const LineRotor& r : lr) {
    const airloads::RotorDiskState& st = *r.state;
    airloads::RotorDiskResult out;
    const std::size_t have = r.revolutions.size();
    const std::size_t use =
        std::min<std::size_t>(have, static_cast<std::size_t>(ls.average_revolutions));
    if (use == 0)
      throw LbmInputError(
          "", "DiskFlowSettings.max_steps", std::to_string(settings_.max_steps),
          "enough steps for one revolution (" + std::to_string(steps_per_revolution) + " steps)");
    const Revolution mean = mean_of(r.revolutions, have - use, use);
    out.airloads = mean.airloads;
    out.inflow = mean.inflow;
    out.thrust_N = mean.thrust_N;
    out.torque_Nm = mean.torque_Nm;
    airloads::set_derived_means(out, st, atm.density_kg_m3);
    result.rotors.push_back(std::move(out));
  }
  result.steps = steps;
  result.converged = converged;
  result.averaging_steps = static_cast<std::int64_t>(ls.average_revolutions) * steps_per_revolution;
  result.steady_measure = measure;
  result.wall_time_s = std::chrono::duration<double>(clock::now() - start).count();
  result.mlups = result.wall_time_s > 0.0
                     ? lattice_->cell_updates_per_step() * static_cast<double>(steps) /
                           result.wall_time_s / 1e6
                     : 0.0;
  const int revolutions = static_cast<int>(lr.front().revolutions.size());
  result.message = (converged ? "periodic after " : "not periodic after ") +
                   std::to_string(revolutions) + " revolutions (" +
                   std::to_string(steps_per_revolution) + " steps each): change " +
                   significant_text(measure, 3) + " (tolerance " +
                   significant_text(ls.periodic_tolerance, 3) + ")";
  return result;
}

std::vector<Eigen::Vector3d> ActuatorDiskFlow::sample_line_elements(
    std::span<const LineElement> elements) {
  if (settings_.rotor_model != RotorModel::actuator_line)
    throw LbmInputError("", "DiskFlowSettings.rotor_model", to_string(settings_.rotor_model),
                        "actuator-line for lines driven from outside");
  const double dx = units_.dx_m();
  line_points_.resize(elements.size());
  for (std::size_t n = 0; n < elements.size(); ++n) {
    const LineElement& e = elements[n];
    ActuatorPoint& p = line_points_[n];
    p.position = as_vec3(lattice_coordinates(e.position_m));
    p.chord_axis = as_vec3(e.chord_axis);
    p.thickness_axis = as_vec3(e.thickness_axis);
    p.span_axis = as_vec3(e.span_axis);
    p.span_width = e.span_width_m / dx;
    p.chord = e.chord_m / dx;
    p.force = Vec3{};
  }
  const Solver& solver = lattice_->level(0);
  const int threads = solver.config().threads > 0 ? solver.config().threads : omp_get_max_threads();
  rebuild_kernel_stencil(line_points_, settings_.line.kernel, solver.grid().size(), line_stencil_,
                         threads);
  const std::vector<Vec3> u =
      sample_velocities(solver, line_points_, line_stencil_, settings_.line.sampling);
  const double velocity_scale = dx / units_.dt_s();
  std::vector<Eigen::Vector3d> out(u.size());
  for (std::size_t n = 0; n < u.size(); ++n)
    out[n] = Eigen::Vector3d(u[n][0], u[n][1], u[n][2]) * velocity_scale;
  return out;
}

void ActuatorDiskFlow::step_line_elements(std::span<const Eigen::Vector3d> force_on_blade_N) {
  set_line_element_forces(force_on_blade_N);
  lattice_->step(1);
}

void ActuatorDiskFlow::set_line_element_forces(std::span<const Eigen::Vector3d> force_on_blade_N) {
  if (force_on_blade_N.size() != line_points_.size() ||
      line_stencil_.points() != line_points_.size())
    throw LbmInputError("", "step_line_elements",
                        std::to_string(force_on_blade_N.size()) + " forces",
                        std::to_string(line_points_.size()) +
                            " (one per element of the last sample_line_elements)");
  for (std::size_t n = 0; n < line_points_.size(); ++n)
    for (int a = 0; a < 3; ++a)
      line_points_[n].force[static_cast<std::size_t>(a)] =
          -units_.cell_force_to_lattice(force_on_blade_N[n](a));
  lattice_->set_forces(0, project_forces(line_points_, line_stencil_));
}

std::int64_t ActuatorDiskFlow::time_step() const {
  return lattice_->time_step();
}

void ActuatorDiskFlow::check_divergence() const {
  lattice_->check_divergence();
}

}  // namespace rotorcouple::lbm
