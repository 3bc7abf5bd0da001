#include "coupler/history.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "airloads/angle_units.hpp"
#include "airloads/disk_grid.hpp"
#include "airloads/input_error.hpp"
#include "airloads/map_io.hpp"
#include "airloads/text_file.hpp"
#include "coupler/json_number.hpp"

namespace rotorcouple::coupler {
namespace {
using airloads::deg_per_rad;

// A convergence measure that is not defined in cycle 0 is +infinity in memory and null in the
// file (coupler/json_number.hpp).
std::string csv_number(double v) {
  return std::isfinite(v) ? round_trip_text(v) : std::string("nan");
}
// Angles are written in degrees (as everywhere a user reads them) and also in radians: x·(180/π)
// converted back may differ from x in the last bit, and a resumed run's history must be exact.
nlohmann::json rotor_json(const RotorCycleRecord& r) {
  nlohmann::json j;
  j["name"] = r.name;
  j["controls_deg"] = {{"collective", r.collective_rad * deg_per_rad},
                       {"cyclic_cos", r.cyclic_cos_rad * deg_per_rad},
                       {"cyclic_sin", r.cyclic_sin_rad * deg_per_rad}};
  j["flap_deg"] = {{"coning", r.coning_rad * deg_per_rad},
                   {"cos", r.flap_cos_rad * deg_per_rad},
                   {"sin", r.flap_sin_rad * deg_per_rad}};
  j["controls_rad"] = {r.collective_rad, r.cyclic_cos_rad, r.cyclic_sin_rad};
  j["flap_rad"] = {r.coning_rad, r.flap_cos_rad, r.flap_sin_rad};
  j["CT"] = r.CT;
  j["CQ"] = r.CQ;
  j["CP"] = r.CP;
  j["FM"] = number_or_null(r.FM);
  j["thrust_N"] = r.thrust_N;
  j["torque_Nm"] = r.torque_Nm;
  j["power_W"] = r.power_W;
  j["cfd"] = {{"CT", r.cfd_CT},
              {"thrust_N", r.cfd_thrust_N},
              {"torque_Nm", r.cfd_torque_Nm},
              {"inflow_ratio_mean", r.cfd_inflow_ratio_mean}};
  j["exchange_grid"] = {{"CT_total", number_or_null(r.exchange_total_CT)},
                        {"CT_cfd", number_or_null(r.exchange_cfd_CT)}};
  j["residual"] = {{"airload_l2", r.airload_residual_l2},
                   {"airload_max", r.airload_residual_max},
                   {"cfd_airload_l2", r.airload_cfd_l2},
                   {"airload_relative", number_or_null(r.airload_residual_relative)},
                   {"inflow_relative", number_or_null(r.inflow_residual_relative)}};
  j["cfd"]["airload_noise_relative"] = number_or_null(r.cfd_airload_noise_relative);
  j["cfd"]["CT_standard_error"] = number_or_null(r.cfd_CT_standard_error);
  return j;
}

RotorCycleRecord rotor_from_json(const nlohmann::json& j) {
  RotorCycleRecord r;
  r.name = j.at("name").get<std::string>();
  const auto& c = j.at("controls_rad");
  r.collective_rad = c.at(0).get<double>();
  r.cyclic_cos_rad = c.at(1).get<double>();
  r.cyclic_sin_rad = c.at(2).get<double>();
  const auto& f = j.at("flap_rad");
  r.coning_rad = f.at(0).get<double>();
  r.flap_cos_rad = f.at(1).get<double>();
  r.flap_sin_rad = f.at(2).get<double>();
  r.CT = j.at("CT").get<double>();
  r.CQ = j.at("CQ").get<double>();
  r.CP = j.at("CP").get<double>();
  r.FM = number_from_json(j.at("FM"));
  r.thrust_N = j.at("thrust_N").get<double>();
  r.torque_Nm = j.at("torque_Nm").get<double>();
  r.power_W = j.at("power_W").get<double>();
  const auto& cfd = j.at("cfd");
  r.cfd_CT = cfd.at("CT").get<double>();
  r.cfd_thrust_N = cfd.at("thrust_N").get<double>();
  r.cfd_torque_Nm = cfd.at("torque_Nm").get<double>();
  r.cfd_inflow_ratio_mean = cfd.at("inflow_ratio_mean").get<double>();
  // Histories written before the CFD reported its statistical error have none: NaN.
  r.cfd_airload_noise_relative =
      number_from_json(cfd.value("airload_noise_relative", nlohmann::json()));
  r.cfd_CT_standard_error = number_from_json(cfd.value("CT_standard_error", nlohmann::json()));
  // Histories written before the exchange-grid integrals were recorded have none: NaN.
  if (const auto e = j.find("exchange_grid"); e != j.end()) {
    r.exchange_total_CT = number_from_json(e->at("CT_total"));
    r.exchange_cfd_CT = number_from_json(e->at("CT_cfd"));
  } else {
    r.exchange_total_CT = r.exchange_cfd_CT = std::numeric_limits<double>::quiet_NaN();
  }
  const auto& res = j.at("residual");
  r.airload_residual_l2 = res.at("airload_l2").get<double>();
  r.airload_residual_max = res.at("airload_max").get<double>();
  r.airload_cfd_l2 = res.at("cfd_airload_l2").get<double>();
  r.airload_residual_relative =
      number_from_json(res.at("airload_relative"), std::numeric_limits<double>::infinity());
  r.inflow_residual_relative =
      number_from_json(res.at("inflow_relative"), std::numeric_limits<double>::infinity());
  return r;
}
}  // namespace

RotorCycleRecord RotorCycleRecord::of(const std::string& rotor_name,
                                      const comprehensive::RotorSolution& s) {
  RotorCycleRecord r;
  r.name = rotor_name;
  r.collective_rad = s.controls.collective_rad;
  r.cyclic_cos_rad = s.controls.cyclic_cos_rad;
  r.cyclic_sin_rad = s.controls.cyclic_sin_rad;
  r.coning_rad = s.flap_rad.mean();
  r.flap_cos_rad = s.flap_rad.cos1();
  r.flap_sin_rad = s.flap_rad.sin1();
  r.CT = s.CT;
  r.CQ = s.CQ;
  r.CP = s.CP;
  r.FM = s.FM;
  r.thrust_N = s.thrust_N;
  r.torque_Nm = s.torque_Nm;
  r.power_W = s.power_W;
  return r;
}

const MeasureResult* CycleRecord::measure(std::string_view measure_name) const {
  for (const MeasureResult& m : measures)
    if (m.name == measure_name) return &m;
  return nullptr;
}

nlohmann::json to_json(const CycleRecord& r) {
  nlohmann::json j;
  j["cycle"] = r.cycle;
  j["converged"] = r.converged;
  j["disk_angle_deg"] = r.disk_angle_rad * deg_per_rad;
  j["disk_angle_rad"] = r.disk_angle_rad;
  j["rotors"] = nlohmann::json::array();
  for (const RotorCycleRecord& rotor : r.rotors)
    j["rotors"].push_back(rotor_json(rotor));
  nlohmann::json measures = nlohmann::json::array();
  for (const MeasureResult& m : r.measures)
    measures.push_back({{"name", m.name},
                        {"value", number_or_null(m.value)},
                        {"tolerance", m.tolerance},
                        {"met", m.met},
                        {"tolerance_requested", m.tolerance_requested},
                        {"noise", number_or_null(m.noise)},
                        {"noise_limited", m.noise_limited},
                        {"averaged_samples", m.averaged_samples}});
  j["measures"] = measures;
  j["trim"] = {{"converged", r.trim_converged},
               {"iterations", r.trim_iterations},
               {"model_evaluations", r.trim_evaluations},
               {"wall_time_s", r.trim_wall_s}};
  j["cfd"] = {{"steps", r.cfd_steps},         {"residual", number_or_null(r.cfd_residual)},
              {"converged", r.cfd_converged}, {"stationary", r.cfd_stationary},
              {"wall_time_s", r.cfd_wall_s},  {"message", r.cfd_message}};
  j["acceleration"] = {{"method", r.acceleration},
                       {"relaxation", number_or_null(r.relaxation)},
                       {"columns", r.acceleration_columns},
                       {"averaged_samples", r.averaged_samples}};
  j["coupler_overhead_s"] = r.coupler_overhead_s;
  j["cycle_wall_time_s"] = r.cycle_wall_s;
  return j;
}

CycleRecord cycle_record_from_json(const nlohmann::json& j) {
  CycleRecord r;
  r.cycle = j.at("cycle").get<int>();
  r.converged = j.at("converged").get<bool>();
  r.disk_angle_rad = j.at("disk_angle_rad").get<double>();
  for (const auto& rotor : j.at("rotors"))
    r.rotors.push_back(rotor_from_json(rotor));
  for (const auto& m : j.at("measures")) {
    // Histories written before the noise floor existed: the tolerance was the requested one.
    const double tolerance = m.at("tolerance").get<double>();
    r.measures.push_back({m.at("name").get<std::string>(),
                          number_from_json(m.at("value"), std::numeric_limits<double>::infinity()),
                          tolerance, m.at("met").get<bool>(),
                          m.value("tolerance_requested", tolerance),
                          number_from_json(m.value("noise", nlohmann::json())),
                          m.value("noise_limited", false), m.value("averaged_samples", 0)});
  }
  const auto& trim = j.at("trim");
  r.trim_converged = trim.at("converged").get<bool>();
  r.trim_iterations = trim.at("iterations").get<int>();
  r.trim_evaluations = trim.at("model_evaluations").get<long>();
  r.trim_wall_s = trim.at("wall_time_s").get<double>();
  const auto& cfd = j.at("cfd");
  r.cfd_steps = cfd.at("steps").get<std::int64_t>();
  r.cfd_residual = number_from_json(cfd.at("residual"));
  r.cfd_converged = cfd.at("converged").get<bool>();
  r.cfd_stationary = cfd.value("stationary", false);
  r.cfd_wall_s = cfd.at("wall_time_s").get<double>();
  r.cfd_message = cfd.at("message").get<std::string>();
  const auto& acc = j.at("acceleration");
  r.acceleration = acc.at("method").get<std::string>();
  r.relaxation = number_from_json(acc.at("relaxation"));
  r.acceleration_columns = acc.at("columns").get<int>();
  r.averaged_samples = acc.value("averaged_samples", 0);
  r.coupler_overhead_s = j.at("coupler_overhead_s").get<double>();
  r.cycle_wall_s = j.at("cycle_wall_time_s").get<double>();
  return r;
}

nlohmann::json history_to_json(const std::vector<CycleRecord>& history) {
  nlohmann::json j = nlohmann::json::array();
  for (const CycleRecord& r : history)
    j.push_back(to_json(r));
  return j;
}

std::vector<CycleRecord> history_from_json(const nlohmann::json& j) {
  std::vector<CycleRecord> out;
  for (const auto& r : j)
    out.push_back(cycle_record_from_json(r));
  return out;
}

std::string history_csv(const std::vector<CycleRecord>& history) {
  std::ostringstream os;
  os << "cycle,rotor,collective_deg,cyclic_cos_deg,cyclic_sin_deg,coning_deg,flap_cos_deg,"
        "flap_sin_deg,CT,CQ,CP,FM,thrust_N,torque_Nm,power_W,cfd_CT,cfd_thrust_N,cfd_torque_Nm,"
        "airload_residual_l2,airload_residual_relative,inflow_residual_relative,"
        "max_control_change_deg,converged,trim_evaluations,trim_wall_s,cfd_steps,cfd_residual,"
        "cfd_wall_s,relaxation,acceleration_columns,coupler_overhead_s,cycle_wall_s,"
        "exchange_total_CT,exchange_cfd_CT,cfd_stationary,cfd_airload_noise_relative,"
        "cfd_CT_standard_error,airload_tolerance,airload_noise_limited,averaged_samples\n";
  for (const CycleRecord& c : history) {
    const MeasureResult* controls = c.measure("controls");
    const double change_deg =
        controls ? controls->value * deg_per_rad : std::numeric_limits<double>::quiet_NaN();
    const MeasureResult* airloads = c.measure("airloads");
    for (const RotorCycleRecord& r : c.rotors) {
      os << c.cycle << ',' << r.name;
      for (double v : {r.collective_rad * deg_per_rad,
                       r.cyclic_cos_rad * deg_per_rad,
                       r.cyclic_sin_rad * deg_per_rad,
                       r.coning_rad * deg_per_rad,
                       r.flap_cos_rad * deg_per_rad,
                       r.flap_sin_rad * deg_per_rad,
                       r.CT,
                       r.CQ,
                       r.CP,
                       r.FM,
                       r.thrust_N,
                       r.torque_Nm,
                       r.power_W,
                       r.cfd_CT,
                       r.cfd_thrust_N,
                       r.cfd_torque_Nm,
                       r.airload_residual_l2,
                       r.airload_residual_relative,
                       r.inflow_residual_relative,
                       change_deg})
        os << ',' << csv_number(v);
      os << ',' << (c.converged ? 1 : 0) << ',' << c.trim_evaluations << ','
         << csv_number(c.trim_wall_s) << ',' << c.cfd_steps << ',' << csv_number(c.cfd_residual)
         << ',' << csv_number(c.cfd_wall_s) << ',' << csv_number(c.relaxation) << ','
         << c.acceleration_columns << ',' << csv_number(c.coupler_overhead_s) << ','
         << csv_number(c.cycle_wall_s) << ',' << csv_number(r.exchange_total_CT) << ','
         << csv_number(r.exchange_cfd_CT) << ',' << (c.cfd_stationary ? 1 : 0) << ','
         << csv_number(r.cfd_airload_noise_relative) << ',' << csv_number(r.cfd_CT_standard_error)
         << ',' << csv_number(airloads ? airloads->tolerance : std::nan("")) << ','
         << (airloads && airloads->noise_limited ? 1 : 0) << ',' << c.averaged_samples << '\n';
    }
  }
  return os.str();
}

void write_history(const std::filesystem::path& dir, const std::vector<CycleRecord>& history) {
  std::filesystem::create_directories(dir);
  airloads::write_text_file_atomically(dir / "history.csv", history_csv(history));
  nlohmann::json j = {{"format", "rotorcouple coupling history"},
                      {"format_version", 1},
                      {"cycles", history.size()},
                      {"history", history_to_json(history)}};
  airloads::write_text_file_atomically(dir / "history.json", j.dump(1) + "\n");
}

void write_rotor_maps(const std::filesystem::path& dir, const RotorMaps& m) {
  std::filesystem::create_directories(dir);
  airloads::write_airload_map_csv(dir / (m.rotor + "_c_cfd.csv"), m.c_cfd, m.rotor);
  airloads::write_airload_map_csv(dir / (m.rotor + "_c_total.csv"), m.c_total, m.rotor);
  airloads::write_airload_map_csv(dir / (m.rotor + "_delta_c.csv"), m.delta_c, m.rotor);
  airloads::write_inflow_map_csv(dir / (m.rotor + "_inflow_cfd.csv"), m.inflow_cfd, m.rotor);
  airloads::write_inflow_map_csv(dir / (m.rotor + "_inflow_model.csv"), m.inflow_model, m.rotor);
}

}  // namespace rotorcouple::coupler
