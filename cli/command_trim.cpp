// rotorcouple trim CASE.json [--fixed-controls] [--maps DIR] [--json]
// The comprehensive model and the trim alone (no CFD). Without a trim block, or with
// --fixed-controls, the rotors are evaluated at the controls the case gives (rotors/*/controls,
// the flight's disk angle); with one, the trim solver finds the controls. --maps DIR writes each
// rotor's airloads and inflow at the answer on its exchange grid (the grid a coupled run of the
// case would use): DIR/<rotor>_c_total.csv (M²c_n, M²c_c, M²c_m) and DIR/<rotor>_inflow.csv
// (total λ), in the disk-map CSV format of docs/maps.md.
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <ostream>

#include "airloads/angle_units.hpp"
#include "airloads/map_io.hpp"
#include "cli/application.hpp"
#include "cli/commands.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/rotor_report.hpp"
#include "coupler/rotor_trim.hpp"

namespace rotorcouple::cli {
namespace {
nlohmann::json trim_result_json(const trim::TrimResult& r) {
  nlohmann::json j;
  j["solver"] = r.solver;
  j["reason"] = r.reason;
  j["iterations"] = r.iterations;
  j["model_evaluations"] = r.model_evaluations;
  j["residual_norm"] = r.residual_norm;  // max |residual| / tolerance: converged when <= 1
  j["worst_target"] = r.worst_target;
  nlohmann::json targets = nlohmann::json::object();
  for (std::size_t k = 0; k < r.target_names.size(); ++k)
    targets[r.target_names[k]] = {{"achieved", r.achieved[static_cast<Eigen::Index>(k)]},
                                  {"residual", r.residual[static_cast<Eigen::Index>(k)]}};
  j["targets"] = targets;
  nlohmann::json bounds = nlohmann::json::array();
  for (const trim::ActiveBound& b : r.active_bounds)
    bounds.push_back({{"unknown", b.unknown}, {"upper", b.upper}, {"bound", b.bound}});
  j["active_bounds"] = bounds;
  return j;
}
nlohmann::json vector_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Free-flight trim: attitude and the balance at the trimmed point (docs/trim.md §6.2).
nlohmann::json vehicle_json(const coupler::VehicleAttitude& a, const coupler::VehicleBalance& b) {
  using airloads::deg_per_rad;
  return {{"pitch_deg", a.pitch_rad * deg_per_rad},
          {"roll_deg", a.roll_rad * deg_per_rad},
          {"force_N", vector_json(b.force_N)},
          {"moment_Nm", vector_json(b.moment_Nm)},
          {"rotor_force_N", vector_json(b.rotor_force_N)},
          {"weight_N", vector_json(b.weight_N)},
          {"drag_N", vector_json(b.drag_N)},
          {"tail_rotor_thrust_N", b.tail_rotor_thrust_N},
          {"tail_rotor_power_W", b.tail_rotor_power_W},
          {"total_power_W", b.total_power_W}};
}
}  // namespace

int run_trim(const Arguments& args, std::ostream& out, std::ostream& err) {
  const coupler::Case c = coupler::load_case(args.positional().at(0));
  const std::vector<comprehensive::RotorModel> models = coupler::make_rotor_models(c);
  const auto start = std::chrono::steady_clock::now();
  const std::optional<std::filesystem::path> maps_dir = args.option("maps");
  std::vector<airloads::DiskGrid> grids;
  if (maps_dir)
    for (std::size_t i = 0; i < c.rotors.size(); ++i)
      grids.push_back(coupler::exchange_grid(c, i));

  nlohmann::json result;
  result["case"] = c.name;
  result["rotors"] = nlohmann::json::array();
  std::vector<comprehensive::RotorSolution> solutions;
  bool converged = true;
  if (c.trim && !c.trim->targets.empty() && !args.flag("fixed-controls")) {
    coupler::RotorTrimInput input;
    input.output_grids = grids;
    coupler::RotorTrimOutcome outcome = coupler::solve_rotor_trim(c, models, input);
    converged = outcome.result.converged;
    result["trim"] = trim_result_json(outcome.result);
    result["disk_angle_deg"] = outcome.disk_angle_rad * 180.0 / std::numbers::pi;
    if (outcome.vehicle) result["vehicle"] = vehicle_json(outcome.attitude, *outcome.vehicle);
    solutions = std::move(outcome.rotors);
    if (!converged)
      err << "rotorcouple trim: not converged: " << outcome.result.reason << " (worst target "
          << outcome.result.worst_target << ")\n";
  } else {
    for (std::size_t i = 0; i < models.size(); ++i) {
      comprehensive::SolveOptions options;
      if (maps_dir) options.output_grid = grids[i];
      solutions.push_back(models[i].solve(coupler::rotor_controls(c.rotors[i]),
                                          coupler::rotor_flight_condition(c, i), options));
    }
  }
  if (maps_dir) {
    std::filesystem::create_directories(*maps_dir);
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      const std::string& name = c.rotors[i].geometry.name;
      airloads::write_airload_map_csv(*maps_dir / (name + "_c_total.csv"),
                                      solutions[i].total_airloads.value(), name);
      airloads::write_inflow_map_csv(*maps_dir / (name + "_inflow.csv"),
                                     solutions[i].inflow.value(), name);
    }
    result["maps_dir"] = std::filesystem::absolute(*maps_dir).string();
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result["converged"] = converged;
  result["wall_time_s"] = wall_s;

  std::string text;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    result["rotors"].push_back(coupler::rotor_report_json(c.rotors[i].geometry.name, solutions[i]));
    text += coupler::rotor_report_text(c.rotors[i].geometry.name, solutions[i]);
  }
  if (args.flag("json")) {
    out << result.dump(2) << "\n";
  } else {
    out << "case " << c.name << ": "
        << (result.contains("trim") ? (converged ? "trimmed" : "NOT trimmed") : "fixed controls");
    if (result.contains("trim"))
      out << " (" << result["trim"]["solver"].get<std::string>() << ", "
          << result["trim"]["model_evaluations"].get<long>() << " model evaluations)";
    out << ", " << wall_s << " s\n" << text;
    if (result.contains("vehicle"))
      out << "vehicle: pitch " << result["vehicle"]["pitch_deg"].get<double>() << " deg, roll "
          << result["vehicle"]["roll_deg"].get<double>() << " deg, tail-rotor thrust "
          << result["vehicle"]["tail_rotor_thrust_N"].get<double>() << " N, total power "
          << result["vehicle"]["total_power_W"].get<double>() << " W\n";
  }
  return converged ? exit_success : exit_not_converged;
}

}  // namespace rotorcouple::cli
