// rotorcouple run CASE.json [--output DIR] [--resume] [--fixed-controls] [--json]
// The coupled run (DESIGN.md §1.1, §5): trim, CFD, delta airloads, retrim ... to convergence or
// the case's cycle limit (exit 1, "not converged"). With --fixed-controls the trim block is set
// aside, as in `trim --fixed-controls`: every cycle evaluates the rotors at the case's controls
// (rotors/*/controls, the flight's disk angle) with the current Δc, so that the coupled loads can
// be compared with a measurement at a known collective. Progress goes to stderr: a status line that
// updates in place when stderr is a terminal, plain log lines otherwise. Output directory
// (default: the case's output.dir): history.csv/json, maps/ (final c_CFD, c_total, Δc, inflow
// per rotor), cycles/cycle-NNN/ (what the CFD wrote), plots/ (gnuplot scripts, data, PNG),
// restart/ (what --resume continues from).
// With /coupling/mode "tight" there are no cycles: the blade dynamics are marched in time with
// the lattice's actuator lines (coupler/tight_coupling.hpp), trimmed while time-marching if the
// case has a trim block (and not --fixed-controls); one log line per revolution; DIR/tight holds
// time_history.csv, revolutions.csv, sectional_loads.csv, summary.json and restart/ (written
// every /coupling/tight/restart_interval_revolutions; --resume continues from it exactly).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>

#include "airloads/angle_units.hpp"
#include "airloads/text_file.hpp"
#include "cli/application.hpp"
#include "cli/commands.hpp"
#include "cli/text_format.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/restart_state.hpp"
#include "coupler/tight_coupling.hpp"

namespace rotorcouple::cli {
namespace {
using airloads::deg_per_rad;
using Clock = std::chrono::steady_clock;

// The iteration table (one row per cycle and rotor, as preCICE's iterations file).
// "airload res" is compared with "tolerance"; a tolerance marked * is the noise floor
// (noise_factor x "CFD noise", the relative standard error of c_CFD: convergence.hpp). "CFD" is
// how the CFD's run ended: steady, stationary (an unsteady time average) or NOT converged.
// "avgN" under relax: the cycles are averaged (coupler/cycle_averaging.hpp), the next Δc is the
// mean of N cycles' corrections, "airload res" is the relative standard error of that mean and
// "CFD noise" the relative scatter of one cycle's correction.
std::string table_header() {
  return "cycle  rotor        collective  cyc cos  cyc sin  CT         airload res  tolerance   "
         "CFD noise  ctrl chg  CFD steps  CFD         CFD s    trim s  overhead s  relax    "
         "conv\n";
}

std::string cfd_state(const coupler::CycleRecord& r) {
  if (!r.cfd_converged) return "NOT conv.";
  return r.cfd_stationary ? "stationary" : "steady";
}

std::string table_rows(const coupler::CycleRecord& r) {
  std::string out;
  const coupler::MeasureResult* controls = r.measure("controls");
  const coupler::MeasureResult* airloads = r.measure("airloads");
  if (!airloads) airloads = r.measure("inflow");
  for (std::size_t i = 0; i < r.rotors.size(); ++i) {
    const coupler::RotorCycleRecord& rr = r.rotors[i];
    char line[320];
    const std::string tolerance = i == 0 && airloads ? printf_text("%.3e", airloads->tolerance) +
                                                           (airloads->noise_limited ? "*" : " ")
                                                     : std::string("-");
    const double noise = i == 0 && airloads ? airloads->noise : rr.cfd_airload_noise_relative;
    // One averaged sample has no standard error yet: "-".
    const double value = i == 0 && airloads ? airloads->value : rr.airload_residual_relative;
    std::snprintf(
        line, sizeof line, "%5d  %-12.12s %10.4f %8.4f %8.4f  %.7f  %11s  %-10s  %9s  %8s  ",
        r.cycle, rr.name.c_str(), rr.collective_rad * deg_per_rad, rr.cyclic_cos_rad * deg_per_rad,
        rr.cyclic_sin_rad * deg_per_rad, rr.CT,
        std::isfinite(value) ? printf_text("%.3e", value).c_str() : "-", tolerance.c_str(),
        std::isfinite(noise) ? printf_text("%.2e", noise).c_str() : "-",
        controls && std::isfinite(controls->value)
            ? printf_text("%.4f", controls->value * deg_per_rad).c_str()
            : "-");
    out += line;
    if (i == 0) {
      std::snprintf(line, sizeof line, "%9lld  %-10s  %7.2f  %6.2f  %10.3f  %-7s  %s\n",
                    static_cast<long long>(r.cfd_steps), cfd_state(r).c_str(), r.cfd_wall_s,
                    r.trim_wall_s, r.coupler_overhead_s,
                    r.averaged_samples > 0 ? ("avg" + std::to_string(r.averaged_samples)).c_str()
                    : std::isfinite(r.relaxation)
                        ? printf_text("%.3f", r.relaxation).c_str()
                        : (r.acceleration_columns > 0
                               ? ("QN" + std::to_string(r.acceleration_columns)).c_str()
                               : "-"),
                    r.converged ? "yes" : "no");
      out += line;
    } else {
      out += "\n";
    }
  }
  return out;
}

std::string rotor_summary(const nlohmann::json& r) {
  auto num = [&](const nlohmann::json& v, const char* fmt) {
    return v.is_number() ? printf_text(fmt, v.get<double>()) : std::string("-");
  };
  const auto& c = r.at("controls_deg");
  const auto& f = r.at("flap_deg");
  return "rotor " + r.at("name").get<std::string>() + ": theta0 " +
         num(c.at("collective"), "%.3f") + " deg, theta1c " + num(c.at("cyclic_cos"), "%.3f") +
         " deg, theta1s " + num(c.at("cyclic_sin"), "%.3f") + " deg | beta0 " +
         num(f.at("coning"), "%.3f") + " deg, beta1c " + num(f.at("cos"), "%.3f") +
         " deg, beta1s " + num(f.at("sin"), "%.3f") + " deg\n  CT " + num(r.at("CT"), "%.6f") +
         "  CQ " + num(r.at("CQ"), "%.7f") + "  FM " + num(r.at("FM"), "%.3f") + "  thrust " +
         num(r.at("thrust_N"), "%.1f") + " N  power " + num(r.at("power_W"), "%.1f") + " W\n";
}

// Progress on stderr: in place on a terminal, log lines otherwise.
class RunProgress {
 public:
  RunProgress(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}

  coupler::CoupledRunObserver observer() {
    coupler::CoupledRunObserver o;
    o.phase = [this](int cycle, int max_cycles, std::string_view phase) {
      cycle_ = cycle;
      max_cycles_ = max_cycles;
      if (phase == "trim") cycle_start_ = Clock::now();
      if (terminal_)
        status("cycle " + std::to_string(cycle + 1) + " of " + std::to_string(max_cycles) + ": " +
               std::string(phase) + time_left());
      else
        err_ << "rotorcouple run: cycle " << cycle << " (" << cycle + 1 << " of " << max_cycles
             << "): " << phase << "\n";
    };
    o.cfd_progress = [this](const adapters::CfdProgress& p) {
      if (!terminal_) return;
      const auto now = Clock::now();
      if (now - last_status_ < std::chrono::milliseconds(200)) return;
      std::string s = "cycle " + std::to_string(cycle_ + 1) + " of " + std::to_string(max_cycles_) +
                      ": CFD step " + std::to_string(p.step);
      if (p.max_steps > 0) s += "/" + std::to_string(p.max_steps);
      if (p.steady_tolerance > 0.0)
        s += ", steady " + printf_text("%.2e", p.steady_measure) + " (to " +
             printf_text("%.0e", p.steady_tolerance) + ")";
      s += ", " + duration_text(p.elapsed_s) + time_left();
      status(s);
    };
    o.cycle_done = [this](const coupler::CycleRecord& r, int max_cycles) {
      completed_wall_s_ += r.cycle_wall_s;
      ++completed_;
      max_cycles_ = max_cycles;
      clear();
      if (!header_written_) {
        err_ << table_header();
        header_written_ = true;
      }
      err_ << table_rows(r);
      if (!r.cfd_message.empty() && !terminal_)
        err_ << "rotorcouple run: cycle " << r.cycle << ": CFD: " << r.cfd_message << "\n";
    };
    o.note = [this](std::string_view message) {
      clear();
      err_ << "rotorcouple run: " << message << "\n";
    };
    return o;
  }

  void clear() {
    if (terminal_ && shown_) {
      err_ << "\r\033[K" << std::flush;
      shown_ = false;
    }
  }

 private:
  // At most the remaining cycles at the mean cycle time so far (the run may converge sooner).
  std::string time_left() const {
    if (completed_ == 0) return "";
    const double mean = completed_wall_s_ / completed_;
    const double in_cycle = std::chrono::duration<double>(Clock::now() - cycle_start_).count();
    const double left = mean * (max_cycles_ - cycle_) - in_cycle;
    return ", at most " + duration_text(std::max(left, 0.0)) + " left";
  }
  void status(const std::string& s) {
    err_ << "\r\033[K" << s << std::flush;
    shown_ = true;
    last_status_ = Clock::now();
  }

  std::ostream& err_;
  bool terminal_;
  bool shown_ = false;
  bool header_written_ = false;
  int cycle_ = 0;
  int max_cycles_ = 0;
  int completed_ = 0;
  double completed_wall_s_ = 0.0;
  Clock::time_point cycle_start_ = Clock::now();
  Clock::time_point last_status_{};
};

// /coupling/mode "tight": the blades marched with the lattice's actuator lines
// (coupler/tight_coupling.hpp). One log line per revolution; outputs in DIR/tight.
int run_tight(const coupler::Case& c, const std::filesystem::path& output_dir, bool json,
              bool fixed_controls, bool resume, std::string case_text, std::ostream& out,
              std::ostream& err) {
  coupler::TightRunOptions options;
  options.output_dir = output_dir;
  options.resume = resume;
  options.case_text = std::move(case_text);
  coupler::TightRunObserver observer;
  observer.revolution_done = [&err](const coupler::TightRevolution& rev, int max_revolutions) {
    err << "revolution " << rev.revolution << "/" << max_revolutions << "  t "
        << printf_text("%.4f", rev.time_s) << " s";
    for (const coupler::TightRotorRevolution& r : rev.rotors)
      err << "  CT " << printf_text("%.6f", r.CT) << "  beta0 "
          << printf_text("%.3f", r.flap_mean_deg) << " deg";
    err << "  change " << (std::isfinite(rev.change) ? printf_text("%.2e", rev.change) : "-");
    if (!std::isnan(rev.trim_residual))
      err << "  trim residual " << printf_text("%.2f", rev.trim_residual) << " (collective "
          << printf_text("%.3f", rev.rotors.front().collective_deg) << " deg)";
    err << "\n";
  };
  coupler::TightRunResult r;
  try {
    r = coupler::run_tight(c, options, observer);
  } catch (...) {
    err << "rotorcouple run: the state of the last completed revolution is in "
        << (output_dir / "tight" / "restart").string() << " (continue with --resume)\n";
    throw;
  }
  nlohmann::json j;
  j["case"] = c.name;
  j["coupling_mode"] = "tight";
  j["converged"] = r.converged;
  j["fixed_controls"] = fixed_controls;
  if (!r.trim.empty()) {
    j["trim"] = r.trim;
    j["start_trim"] = r.start_trim;
  }
  j["stop_reason"] = r.stop_reason;
  j["revolutions"] = r.revolutions;
  j["steps"] = r.steps;
  j["steps_per_revolution"] = r.steps_per_revolution;
  j["time_step_s"] = r.time_step_s;
  j["wall_time_s"] = r.wall_time_s;
  j["seconds_per_revolution"] = r.seconds_per_revolution;
  j["mlups"] = r.mlups;
  j["rotors"] = r.rotors;
  j["output_dir"] = output_dir.string();
  j["resumed"] = r.resumed;
  if (r.resumed) j["resumed_at_revolution"] = r.resumed_at_revolution;
  j["files"] = nlohmann::json::array();
  for (const auto& f : r.files)
    j["files"].push_back(f.string());
  if (json) {
    out << j.dump(2) << "\n";
  } else {
    out << "case " << c.name << ": tight coupling with the lattice's actuator lines"
        << (r.trim.empty() ? ", fixed controls (no trim)" : ", trimmed while time-marching") << ": "
        << (r.converged ? "converged" : "NOT converged") << " (" << r.stop_reason << ")\n"
        << r.lattice_description << "\n\n";
    for (const auto& rotor : r.rotors) {
      out << "rotor " << rotor["name"].get<std::string>() << ": CT "
          << printf_text("%.6f", rotor["CT"].get<double>()) << ", CQ "
          << printf_text("%.7f", rotor["CQ"].get<double>());
      if (!rotor["FM"].is_null()) out << ", FM " << printf_text("%.3f", rotor["FM"].get<double>());
      out << ", collective " << printf_text("%.3f", rotor["collective_deg"].get<double>())
          << " deg, coning " << printf_text("%.3f", rotor["flap_mean_deg"].get<double>())
          << " deg\n";
    }
    out << r.revolutions << " revolutions of " << r.steps_per_revolution << " steps, "
        << duration_text(r.wall_time_s) << " (" << printf_text("%.1f", r.seconds_per_revolution)
        << " s per revolution, " << printf_text("%.0f", r.mlups) << " MLUPS)\n"
        << "output: " << (output_dir / "tight").string() << "\n";
  }
  if (!r.converged) err << "rotorcouple run: not converged: " << r.stop_reason << "\n";
  return r.converged ? exit_success : exit_not_converged;
}

}  // namespace

int run_run(const Arguments& args, std::ostream& out, std::ostream& err) {
  const std::filesystem::path case_path = args.positional().at(0);
  coupler::Case c = coupler::load_case(case_path);
  const bool fixed_controls = args.flag("fixed-controls");
  if (fixed_controls) c.trim.reset();
  if (c.coupling.mode == coupler::CouplingMode::tight) {
    const std::filesystem::path dir =
        args.option("output") ? std::filesystem::absolute(*args.option("output")) : c.output.dir;
    // As for the loose run: a restart of the trimmed run is another run than one at fixed
    // controls, the hash says which.
    std::string case_text = airloads::read_text_file(case_path);
    if (fixed_controls) case_text += "\n[rotorcouple run --fixed-controls]\n";
    return run_tight(c, dir, args.flag("json"), fixed_controls, args.flag("resume"),
                     std::move(case_text), out, err);
  }
  coupler::CoupledRunOptions options;
  options.output_dir =
      args.option("output") ? std::filesystem::absolute(*args.option("output")) : c.output.dir;
  // Everything the run writes goes under --output, the file adapter's exchange folder
  // (default <output dir>/cfd-exchange) included: make_cfd_adapter reads it from the case.
  c.output.dir = options.output_dir;
  options.resume = args.flag("resume");
  options.case_text = airloads::read_text_file(case_path);
  // A restart of the trimmed run is another run than one at fixed controls: the hash says which.
  if (fixed_controls) options.case_text += "\n[rotorcouple run --fixed-controls]\n";
  // A resume without a usable restart is bad input: say so before the CFD is set up.
  if (options.resume)
    (void)coupler::load_restart(options.output_dir, coupler::case_hash(options.case_text));
  const std::unique_ptr<adapters::CfdAdapter> cfd = coupler::make_cfd_adapter(c);

  const bool terminal = &err == &std::cerr && isatty(STDERR_FILENO) != 0;
  RunProgress progress(err, terminal);
  coupler::CoupledRunResult r;
  try {
    r = coupler::run_coupled(c, *cfd, options, progress.observer());
  } catch (...) {
    progress.clear();
    err << "rotorcouple run: the state of the last completed cycle is in "
        << (options.output_dir / "restart").string() << " (continue with --resume)\n";
    throw;
  }
  progress.clear();

  nlohmann::json j;
  j["case"] = c.name;
  j["converged"] = r.converged;
  j["fixed_controls"] = fixed_controls;
  j["cycles"] = r.cycles;
  j["stop_reason"] = r.stop_reason;
  j["rotors"] = r.rotors;
  j["trim"] = r.trim;
  j["disk_angle_deg"] = r.disk_angle_rad * deg_per_rad;
  j["cfd"] = cfd->name();
  j["coupling_mode"] = coupler::to_string(c.coupling.mode);
  j["acceleration"] = coupler::to_string(c.coupling.acceleration.method);
  j["output_dir"] = options.output_dir.string();
  j["resumed"] = r.resumed;
  if (r.resumed) j["resumed_at_cycle"] = r.resumed_at_cycle;
  j["wall_time_s"] = r.wall_time_s;
  j["history"] = coupler::history_to_json(r.history);
  j["plots"] = nlohmann::json::array();
  for (const auto& p : r.plot_images)
    j["plots"].push_back(p.string());
  if (r.flow_field_file) j["flow_field_vtk"] = r.flow_field_file->string();

  if (args.flag("json")) {
    out << j.dump(2) << "\n";
  } else {
    out << "case " << c.name << ": coupled run with " << cfd->name() << ", "
        << coupler::to_string(c.coupling.acceleration.method)
        << (fixed_controls ? ", fixed controls (no trim)" : "") << ": "
        << (r.converged ? "converged" : "NOT converged") << " (" << r.stop_reason << ")\n\n"
        << table_header();
    double cfd_s = 0.0, overhead_s = 0.0, cycle_s = 0.0;
    for (const coupler::CycleRecord& record : r.history) {
      out << table_rows(record);
      cfd_s += record.cfd_wall_s;
      overhead_s += record.coupler_overhead_s;
      cycle_s += record.cycle_wall_s;
    }
    out << "\n";
    for (const auto& rotor : r.rotors)
      out << rotor_summary(rotor);
    if (!r.history.empty()) {
      // Like with like (coupler/history.hpp): both maps integrated by one rule on the exchange
      // grid, next to each side's own integral, whose quadratures differ near the tip.
      for (const coupler::RotorCycleRecord& rr : r.history.back().rotors)
        out << "rotor " << rr.name << ": CT on the exchange grid: c_total "
            << printf_text("%.6f", rr.exchange_total_CT) << ", c_CFD "
            << printf_text("%.6f", rr.exchange_cfd_CT) << " (own integrals: model "
            << printf_text("%.6f", rr.CT) << ", CFD " << printf_text("%.6f", rr.cfd_CT) << ")\n";
    }
    const double n = std::max<double>(1.0, static_cast<double>(r.history.size()));
    out << "\n"
        << r.cycles << " cycles, " << duration_text(cycle_s) << " in all (per cycle "
        << printf_text("%.1f", cycle_s / n) << " s: CFD " << printf_text("%.1f", cfd_s / n)
        << " s, coupler overhead " << printf_text("%.3f", overhead_s / n) << " s)\n"
        << "output: " << options.output_dir.string() << "\n";
    if (r.flow_field_file) out << "flow field (ParaView): " << r.flow_field_file->string() << "\n";
  }
  if (!r.converged) err << "rotorcouple run: not converged: " << r.stop_reason << "\n";
  return r.converged ? exit_success : exit_not_converged;
}

}  // namespace rotorcouple::cli
