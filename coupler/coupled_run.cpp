#include "coupler/coupled_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "airloads/disk_field.hpp"
#include "airloads/rotor_loads.hpp"
#include "airloads/text_file.hpp"
#include "coupler/acceleration.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/convergence.hpp"
#include "coupler/cycle_averaging.hpp"
#include "coupler/plots.hpp"
#include "coupler/restart_state.hpp"
#include "coupler/rotor_report.hpp"
#include "coupler/rotor_trim.hpp"

namespace rotorcouple::coupler {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- packing for the accelerator ----------------------------------------------------------------

Eigen::VectorXd pack(const std::vector<airloads::AirloadMap>& maps,
                     const airloads::AirloadWeights& w) {
  Eigen::Index n = 0;
  for (const airloads::AirloadMap& m : maps)
    n += static_cast<Eigen::Index>(3 * m.grid.size());
  Eigen::VectorXd v(n);
  Eigen::Index at = 0;
  for (const airloads::AirloadMap& m : maps) {
    const Eigen::VectorXd part = airloads::to_weighted_vector(m, w);
    v.segment(at, part.size()) = part;
    at += part.size();
  }
  return v;
}

std::vector<airloads::AirloadMap> unpack(const Eigen::VectorXd& v,
                                         const std::vector<airloads::DiskGrid>& grids,
                                         const airloads::AirloadWeights& w) {
  std::vector<airloads::AirloadMap> maps;
  Eigen::Index at = 0;
  for (const airloads::DiskGrid& g : grids) {
    const auto n = static_cast<Eigen::Index>(3 * g.size());
    maps.push_back(airloads::airload_map_from_weighted_vector(g, v.segment(at, n), w));
    at += n;
  }
  return maps;
}

// Inflow maps weighted by the square root of the quadrature area, as the airload maps.
Eigen::VectorXd pack(const std::vector<airloads::InflowMap>& maps) {
  Eigen::Index n = 0;
  for (const airloads::InflowMap& m : maps)
    n += static_cast<Eigen::Index>(m.grid.size());
  Eigen::VectorXd v(n);
  Eigen::Index at = 0;
  for (const airloads::InflowMap& m : maps) {
    const Eigen::ArrayXXd weighted = m.inflow_ratio * airloads::sqrt_area_weights(m.grid);
    v.segment(at, weighted.size()) =
        Eigen::Map<const Eigen::VectorXd>(weighted.data(), weighted.size());
    at += weighted.size();
  }
  return v;
}

std::vector<airloads::InflowMap> unpack_inflow(const Eigen::VectorXd& v,
                                               const std::vector<airloads::DiskGrid>& grids) {
  std::vector<airloads::InflowMap> maps;
  Eigen::Index at = 0;
  for (const airloads::DiskGrid& g : grids) {
    airloads::InflowMap m = airloads::InflowMap::zeros(g);
    const Eigen::ArrayXXd w = airloads::sqrt_area_weights(g);
    m.inflow_ratio = Eigen::Map<const Eigen::ArrayXXd>(v.data() + at, w.rows(), w.cols()) / w;
    at += w.size();
    maps.push_back(std::move(m));
  }
  return maps;
}

// ---- the trim of one cycle
// ------------------------------------------------------------------------

struct CycleTrim {
  std::vector<comprehensive::RotorSolution> rotors;
  std::vector<comprehensive::Controls> controls;
  double disk_angle_rad = 0.0;
  bool converged = true;
  int iterations = 0;
  long evaluations = 0;
  std::optional<Eigen::VectorXd> unknowns;
  std::optional<Eigen::MatrixXd> jacobian;
  nlohmann::json summary = nlohmann::json::object();
};

CycleTrim trim_cycle(const Case& c, const std::vector<comprehensive::RotorModel>& models,
                     const std::vector<const airloads::AirloadMap*>& delta,
                     const RestartState& state, const std::vector<airloads::DiskGrid>& grids) {
  CycleTrim t;
  if (c.trim && !c.trim->targets.empty()) {
    RotorTrimInput in;
    in.delta_airloads = delta;
    in.initial_jacobian = state.trim_jacobian;
    in.initial_unknowns = state.trim_unknowns;
    in.output_grids = grids;
    RotorTrimOutcome o = solve_rotor_trim(c, models, in);
    t.rotors = std::move(o.rotors);
    t.controls = std::move(o.controls);
    t.disk_angle_rad = o.disk_angle_rad;
    t.converged = o.result.converged;
    t.iterations = o.result.iterations;
    t.evaluations = o.result.model_evaluations;
    t.unknowns = o.result.x;
    t.jacobian = o.result.jacobian;
    t.summary = trim_summary_json(o.result);
    return t;
  }
  // No trim: the rotors keep the case's controls; the loads still change with Δc.
  for (std::size_t i = 0; i < models.size(); ++i) {
    comprehensive::SolveOptions options;
    options.delta_airloads = i < delta.size() ? delta[i] : nullptr;
    options.output_grid = grids[i];
    t.rotors.push_back(
        models[i].solve(rotor_controls(c.rotors[i]), rotor_flight_condition(c, i), options));
    t.controls.push_back(t.rotors.back().controls);
    ++t.evaluations;
  }
  t.disk_angle_rad = c.flight.disk_angle_rad;
  return t;
}

// The case's comprehensive settings, with the inflow model replaced by `inflow` if given.
std::vector<comprehensive::RotorModel> rotor_models(
    const Case& c, const std::vector<airloads::InflowMap>* inflow) {
  std::vector<comprehensive::RotorModel> models;
  for (std::size_t i = 0; i < c.rotors.size(); ++i) {
    comprehensive::ComprehensiveSettings s = comprehensive_settings(c);
    if (inflow) {
      s.inflow_model = "external";
      s.inflow_options.map = inflow->at(i);
      s.inflow_options.map_is_total = true;
    } else if (c.comprehensive.inflow == InflowModel::external) {
      // Cycle 0 of inflow coupling with no model of its own: Glauert's uniform momentum inflow
      // gives the first CFD run its loads.
      s.inflow_model = "uniform";
    }
    models.emplace_back(rotor_model_input(c, i), std::move(s));
  }
  return models;
}

double max_control_change(const std::vector<comprehensive::Controls>& a,
                          const std::vector<comprehensive::Controls>& b, double disk_a,
                          double disk_b) {
  double change = std::abs(disk_a - disk_b);
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    change = std::max({change, std::abs(a[i].collective_rad - b[i].collective_rad),
                       std::abs(a[i].cyclic_cos_rad - b[i].cyclic_cos_rad),
                       std::abs(a[i].cyclic_sin_rad - b[i].cyclic_sin_rad)});
  return change;
}

std::string cycle_dir_name(int cycle) {
  char name[32];
  std::snprintf(name, sizeof name, "cycle-%03d", cycle);
  return name;
}

CoupledRunResult result_from(const RestartState& s) {
  CoupledRunResult r;
  r.converged = s.converged;
  r.cycles = s.completed_cycles;
  r.history = s.history;
  r.rotors = s.final_rotors;
  r.trim = s.final_trim;
  r.disk_angle_rad = s.disk_angle_rad;
  if (s.converged)
    r.stop_reason = "converged in cycle " + std::to_string(s.completed_cycles - 1);
  else if (s.finished)
    r.stop_reason =
        "cycle limit (" + std::to_string(s.completed_cycles) + " cycles) reached: not converged";
  else
    r.stop_reason = "interrupted after " + std::to_string(s.completed_cycles) + " cycles";
  return r;
}

void note(const CoupledRunObserver& o, const std::string& message) {
  if (o.note) o.note(message);
}

}  // namespace

// Feeds cycle m.cycle's image G to the cycle averaging, says when it starts or drops a trend,
// and copies its state into the measurements the airload measure reads.
void observe_averaging(CycleAveraging& averaging, const Eigen::VectorXd& g, CycleMeasurements& m,
                       const CoupledRunObserver& observer) {
  const int n = m.cycle;
  averaging.observe(n,
                    m.airload_cfd_norm > 0.0 ? m.airload_residual_norm / m.airload_cfd_norm
                                             : std::numeric_limits<double>::infinity(),
                    g);
  if (averaging.start_cycle() == n)
    note(observer, "cycle " + std::to_string(n) +
                       ": the airload residual grew at the CFD's noise; from here the "
                       "corrections of the cycles are averaged");
  if (averaging.trend_found())
    note(observer, "cycle " + std::to_string(n) +
                       ": the averaged corrections show a trend; the older half is dropped");
  m.averaging_active = averaging.active();
  m.averaged_samples = averaging.samples();
  m.averaging_enough_samples = averaging.enough_samples();
  m.averaging_trend = averaging.trend_found();
  m.averaging_scatter_norm = averaging.scatter_norm();
  m.averaged_standard_error_norm = averaging.standard_error_norm();
}

airloads::AirloadWeights coupling_airload_weights() {
  return {1.0, 20.0, 25.0};
}

nlohmann::json trim_summary_json(const trim::TrimResult& r) {
  nlohmann::json j;
  j["solver"] = r.solver;
  j["converged"] = r.converged;
  j["reason"] = r.reason;
  j["iterations"] = r.iterations;
  j["model_evaluations"] = r.model_evaluations;
  j["residual_norm"] = std::isfinite(r.residual_norm) ? nlohmann::json(r.residual_norm) : nullptr;
  j["worst_target"] = r.worst_target;
  nlohmann::json targets = nlohmann::json::object();
  for (std::size_t k = 0; k < r.target_names.size(); ++k)
    targets[r.target_names[k]] = {{"achieved", r.achieved[static_cast<Eigen::Index>(k)]},
                                  {"residual", r.residual[static_cast<Eigen::Index>(k)]}};
  j["targets"] = targets;
  return j;
}

CoupledRunResult run_coupled(const Case& c, adapters::CfdAdapter& cfd,
                             const CoupledRunOptions& options, const CoupledRunObserver& observer) {
  const auto start = Clock::now();
  if (options.output_dir.empty())
    throw CaseError(c.file.string(), "/output/dir", "\"\"", "an output directory for the run");
  if (c.comprehensive.inflow == InflowModel::external &&
      c.coupling.mode == CouplingMode::delta_airloads)
    throw CaseError(c.file.string(), "/comprehensive/inflow", "\"external\"",
                    "an inflow model of the comprehensive module for delta-airload coupling "
                    "(\"external\" takes the CFD's map: coupling mode \"inflow\")");
  const fs::path& out = options.output_dir;
  fs::create_directories(out);
  const std::string hash =
      case_hash(options.case_text.empty() ? airloads::read_text_file(c.file) : options.case_text);
  const bool inflow_mode = c.coupling.mode == CouplingMode::inflow;
  const int max_cycles = c.coupling.max_cycles;
  const airloads::AirloadWeights weights = coupling_airload_weights();
  const ConvergenceCriteria criteria(c.coupling);
  std::unique_ptr<Acceleration> acceleration = make_acceleration(c.coupling.acceleration);
  CycleAveraging averaging(c.coupling.averaging, c.coupling.airload_relative_tolerance);

  std::vector<airloads::DiskGrid> grids;
  for (std::size_t i = 0; i < c.rotors.size(); ++i)
    grids.push_back(exchange_grid(c, i));

  RestartState state;
  CoupledRunResult result;
  if (options.resume) {
    state = load_restart(out, hash);
    result.resumed = true;
    result.resumed_at_cycle = state.completed_cycles;
    if (state.finished) {
      note(observer, "the run in " + out.string() + " had finished after " +
                         std::to_string(state.completed_cycles) + " cycles: nothing to resume");
      CoupledRunResult done = result_from(state);
      done.resumed = true;
      done.resumed_at_cycle = state.completed_cycles;
      done.wall_time_s = seconds_since(start);
      return done;
    }
    acceleration->load(state.acceleration);
    if (!state.averaging.is_null()) averaging.load(state.averaging);
    if (const auto dir = restart_cfd_dir(out)) cfd.restore_state(*dir);
    note(observer, "resuming at cycle " + std::to_string(state.completed_cycles) + " of " +
                       std::to_string(max_cycles) + " from " + restart_dir(out).string());
  } else {
    remove_restart(out);
    for (const char* f : {"history.csv", "history.json"})
      fs::remove(out / f);
    state.case_hash = hash;
    state.case_file = c.file.string();
    for (const airloads::DiskGrid& g : grids)
      state.delta_airloads.push_back(airloads::AirloadMap::zeros(g));
  }

  const std::vector<comprehensive::RotorModel> own_models = rotor_models(c, nullptr);

  double pending_write_s = 0.0;  // the last cycle's restart and file writes
  for (int n = state.completed_cycles; n < max_cycles; ++n) {
    const auto cycle_start = Clock::now();
    CycleRecord record;
    record.cycle = n;
    record.acceleration = std::string(acceleration->name());

    // 1. Trim with Δc^n (delta airloads) or with the CFD's inflow of the last cycle.
    if (observer.phase) observer.phase(n, max_cycles, "trim");
    const bool use_cfd_inflow = inflow_mode && !state.coupling_inflow.empty();
    std::vector<comprehensive::RotorModel> inflow_models;
    if (use_cfd_inflow) inflow_models = rotor_models(c, &state.coupling_inflow);
    const std::vector<comprehensive::RotorModel>& models =
        use_cfd_inflow ? inflow_models : own_models;
    std::vector<const airloads::AirloadMap*> delta;
    if (!inflow_mode && n > 0)
      for (const airloads::AirloadMap& m : state.delta_airloads)
        delta.push_back(&m);
    auto t = Clock::now();
    CycleTrim trimmed = trim_cycle(c, models, delta, state, grids);
    record.trim_wall_s = seconds_since(t);
    record.trim_converged = trimmed.converged;
    record.trim_iterations = trimmed.iterations;
    record.trim_evaluations = trimmed.evaluations;
    record.disk_angle_rad = trimmed.disk_angle_rad;
    if (!trimmed.converged)
      note(observer, "cycle " + std::to_string(n) + ": the trim did not converge (" +
                         trimmed.summary.value("reason", std::string("?")) + ")");

    // 2. The CFD with these controls and motions, restarting from its last field.
    adapters::CfdRequest request;
    request.cycle = n;
    request.flow = flow_conditions(c, trimmed.disk_angle_rad);
    for (std::size_t i = 0; i < c.rotors.size(); ++i)
      request.rotors.push_back(rotor_disk_state(c, i, trimmed.rotors[i], grids[i]));
    request.work_dir = out / "cycles" / cycle_dir_name(n);
    fs::create_directories(request.work_dir);
    request.restart_from = restart_cfd_dir(out);
    if (observer.phase) observer.phase(n, max_cycles, "cfd");
    t = Clock::now();
    const adapters::CfdResult cfd_result = cfd.run(request, observer.cfd_progress);
    record.cfd_wall_s = seconds_since(t);
    adapters::check_result(request, cfd_result, cfd.name());
    record.cfd_steps = cfd_result.diagnostics.steps;
    record.cfd_residual = cfd_result.diagnostics.residual;
    record.cfd_converged = cfd_result.diagnostics.converged;
    record.cfd_stationary = cfd_result.diagnostics.stationary;
    record.cfd_message = cfd_result.diagnostics.message;

    // 3. Residuals and convergence.
    CycleMeasurements m;
    m.cycle = n;
    m.has_previous_controls = n > 0 && !state.controls.empty();
    if (m.has_previous_controls)
      m.max_control_change_rad = max_control_change(trimmed.controls, state.controls,
                                                    trimmed.disk_angle_rad, state.disk_angle_rad);
    std::vector<airloads::AirloadMap> residuals;
    std::vector<RotorMaps> maps;
    double r2 = 0.0, c2 = 0.0, lr2 = 0.0, lc2 = 0.0;
    double noise2 = 0.0;  // NaN once a rotor's CFD reports no standard error
    for (std::size_t i = 0; i < c.rotors.size(); ++i) {
      const std::string& name = c.rotors[i].geometry.name;
      const comprehensive::RotorSolution& s = trimmed.rotors[i];
      const airloads::RotorDiskResult& d = cfd_result.rotors[i];
      const airloads::AirloadMap& c_total = *s.total_airloads;
      residuals.push_back(d.airloads - c_total);
      const airloads::InflowMap& inflow_used =
          use_cfd_inflow ? state.coupling_inflow[i] : *s.inflow;
      RotorCycleRecord rr = RotorCycleRecord::of(name, s);
      rr.cfd_CT = d.CT;
      rr.cfd_thrust_N = d.thrust_N;
      rr.cfd_torque_Nm = d.torque_Nm;
      rr.cfd_inflow_ratio_mean = d.inflow_ratio_mean;
      // Both maps' CT by one quadrature on the exchange grid (history.hpp): what the airload
      // residual compares, integrated.
      const airloads::RotorDiskState& sent = request.rotors[i];
      const airloads::OperatingConditions conditions{request.flow.atmosphere.density_kg_m3,
                                                     request.flow.atmosphere.speed_of_sound_m_s,
                                                     sent.omega_rad_s};
      const airloads::BladeAttitudeMaps attitude{sent.motion.pitch_rad, sent.motion.flap_rad};
      rr.exchange_total_CT =
          airloads::integrate_rotor_loads(c_total, sent.geometry, conditions, attitude).CT;
      rr.exchange_cfd_CT =
          airloads::integrate_rotor_loads(d.airloads, sent.geometry, conditions, attitude).CT;
      rr.airload_residual_l2 = airloads::l2_norm(residuals.back(), weights);
      rr.airload_cfd_l2 = airloads::l2_norm(d.airloads, weights);
      rr.airload_residual_max = airloads::max_abs(residuals.back(), weights);
      rr.airload_residual_relative = rr.airload_cfd_l2 > 0.0
                                         ? rr.airload_residual_l2 / rr.airload_cfd_l2
                                         : std::numeric_limits<double>::infinity();
      // The sampling error of c_CFD in the same norm (convergence.hpp: the noise floor).
      if (d.standard_error) {
        const double noise = airloads::l2_norm(d.standard_error->airloads, weights);
        rr.cfd_airload_noise_relative = rr.airload_cfd_l2 > 0.0 ? noise / rr.airload_cfd_l2 : 0.0;
        rr.cfd_CT_standard_error = d.standard_error->CT;
        noise2 += noise * noise;
      } else {
        noise2 = std::numeric_limits<double>::quiet_NaN();
      }
      const double inflow_residual = airloads::l2_norm(d.inflow - inflow_used);
      const double inflow_norm = airloads::l2_norm(d.inflow);
      rr.inflow_residual_relative = inflow_norm > 0.0 ? inflow_residual / inflow_norm
                                                      : std::numeric_limits<double>::infinity();
      r2 += rr.airload_residual_l2 * rr.airload_residual_l2;
      c2 += rr.airload_cfd_l2 * rr.airload_cfd_l2;
      lr2 += inflow_residual * inflow_residual;
      lc2 += inflow_norm * inflow_norm;
      record.rotors.push_back(rr);
      maps.push_back({name, d.airloads, c_total,
                      inflow_mode ? airloads::AirloadMap::zeros(grids[i]) : state.delta_airloads[i],
                      d.inflow, inflow_used});
    }
    m.airload_residual_norm = std::sqrt(r2);
    m.airload_cfd_norm = std::sqrt(c2);
    m.airload_noise_norm = std::sqrt(noise2);
    m.inflow_residual_norm = std::sqrt(lr2);
    m.inflow_cfd_norm = std::sqrt(lc2);
    // The plain iteration's image G^n = Δc^n + r^n, for the cycle averaging.
    const Eigen::VectorXd x = inflow_mode ? Eigen::VectorXd() : pack(state.delta_airloads, weights);
    const Eigen::VectorXd g = inflow_mode ? Eigen::VectorXd() : x + pack(residuals, weights);
    if (!inflow_mode) observe_averaging(averaging, g, m, observer);
    const ConvergenceVerdict verdict = criteria.check(m);
    record.measures = verdict.measures;
    record.averaged_samples = m.averaged_samples;
    // A CFD run stopped by its step limit returned loads that were still changing: a cycle on
    // them cannot count as converged, whatever the residuals say (issue 5: never silent).
    record.converged = verdict.converged && trimmed.converged && record.cfd_converged;
    const bool finished = record.converged || n + 1 >= max_cycles;

    // 4. The next iterate: Δc^{n+1} = Δc^n + relaxed(c_CFD − c_total), or the next inflow map.
    if (!finished) {
      if (inflow_mode) {
        std::vector<airloads::InflowMap> used, returned;
        for (std::size_t i = 0; i < c.rotors.size(); ++i) {
          used.push_back(maps[i].inflow_model);
          returned.push_back(cfd_result.rotors[i].inflow);
        }
        state.coupling_inflow =
            unpack_inflow(acceleration->next(pack(used), pack(returned)), grids);
        record.relaxation = acceleration->last_relaxation();
        record.acceleration_columns = acceleration->columns_used();
      } else if (averaging.active()) {
        // Δc^{n+1} = (1/m) Σ G^j over the window (cycle_averaging.hpp): the accelerator rests.
        state.delta_airloads = unpack(averaging.mean(), grids, weights);
        record.relaxation = std::numeric_limits<double>::quiet_NaN();
      } else {
        state.delta_airloads = unpack(acceleration->next(x, g), grids, weights);
        record.relaxation = acceleration->last_relaxation();
        record.acceleration_columns = acceleration->columns_used();
      }
    } else {
      record.relaxation = std::numeric_limits<double>::quiet_NaN();
    }

    // 5. Everything the next cycle needs, atomically; then history, maps and plot data.
    state.completed_cycles = n + 1;
    state.finished = finished;
    state.converged = record.converged;
    state.controls = trimmed.controls;
    state.disk_angle_rad = trimmed.disk_angle_rad;
    state.trim_unknowns = trimmed.unknowns;
    state.trim_jacobian = trimmed.jacobian;
    state.acceleration = acceleration->save();
    if (!inflow_mode) state.averaging = averaging.save();
    state.final_rotors = nlohmann::json::array();
    for (std::size_t i = 0; i < c.rotors.size(); ++i)
      state.final_rotors.push_back(rotor_report_json(c.rotors[i].geometry.name, trimmed.rotors[i]));
    state.final_trim = trimmed.summary;
    // The writes below are counted in the next cycle's overhead, so that every record is final
    // when it is saved (the restart's history and history.json are the same).
    record.cycle_wall_s = seconds_since(cycle_start) + pending_write_s;
    record.coupler_overhead_s = record.cycle_wall_s - record.trim_wall_s - record.cfd_wall_s;
    state.history.push_back(record);
    const auto writes_start = Clock::now();
    save_restart(out, state, cfd);
    for (const RotorMaps& rm : maps)
      write_rotor_maps(out / "maps", rm);
    if (options.write_plots)
      write_plot_data(out / "plots", state.history, maps, request.work_dir / "flow_slice.dat");
    write_history(out, state.history);
    pending_write_s = seconds_since(writes_start);
    if (observer.cycle_done) observer.cycle_done(record, max_cycles);
    if (finished) break;
  }

  CoupledRunResult final_result = result_from(state);
  final_result.resumed = result.resumed;
  final_result.resumed_at_cycle = result.resumed_at_cycle;
  if (options.write_plots && options.run_gnuplot) {
    const PlotRun plots = render_plots(out / "plots");
    final_result.plot_images = plots.images;
    if (!plots.note.empty()) note(observer, plots.note);
  }
  if (c.output.write_vtk) final_result.flow_field_file = cfd.write_flow_field(out);
  final_result.wall_time_s = seconds_since(start);
  return final_result;
}

}  // namespace rotorcouple::coupler
