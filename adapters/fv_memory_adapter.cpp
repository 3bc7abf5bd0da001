#include "adapters/fv_memory_adapter.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "airloads/input_error.hpp"
#include "airloads/text_file.hpp"
#include "solvers/fv/fv_error.hpp"

namespace rotorcouple::adapters {
namespace {

constexpr const char* source = "fv (memory adapter)";
constexpr const char* setup_format = "rotorcouple fv adapter state";
constexpr int setup_version = 1;

// The free stream and atmosphere the flow was built for (inlet faces and viscosity depend on
// them); a relative change above 1e-9 is a different flow.
bool same_conditions(const airloads::FlowConditions& a, const airloads::FlowConditions& b) {
  const double scale = std::max({a.wind_m_s.norm(), b.wind_m_s.norm(), 1.0});
  const auto close = [](double x, double y) {
    return std::fabs(x - y) <= 1e-9 * std::max(std::fabs(x), std::fabs(y));
  };
  return (a.wind_m_s - b.wind_m_s).norm() <= 1e-9 * scale &&
         close(a.atmosphere.density_kg_m3, b.atmosphere.density_kg_m3) &&
         close(a.atmosphere.speed_of_sound_m_s, b.atmosphere.speed_of_sound_m_s);
}

std::string wind_text(const Eigen::Vector3d& w) {
  std::ostringstream out;
  out.precision(6);
  out << "(" << w.x() << ", " << w.y() << ", " << w.z() << ") m/s";
  return out.str();
}

double setup_number(const nlohmann::json& j, const std::string& pointer,
                    const std::filesystem::path& file) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p) || !j.at(p).is_number() || !std::isfinite(j.at(p).get<double>()))
    throw InputError(file.string(), pointer, j.contains(p) ? j.at(p).dump() : "no value",
                     "a finite number (the file is written by save_state; do not edit it)");
  return j.at(p).get<double>();
}

}  // namespace

FvMemoryAdapter::FvMemoryAdapter(FvAdapterSettings settings) : settings_(std::move(settings)) {}

FvMemoryAdapter::~FvMemoryAdapter() = default;

std::string FvMemoryAdapter::name() const {
  return "fv (memory)";
}

void FvMemoryAdapter::build_flow(const CfdRequest& request, const Setup& setup) {
  std::vector<airloads::RotorGeometry> geometries;
  for (const airloads::RotorDiskState& r : request.rotors)
    geometries.push_back(r.geometry);
  flow_ = std::make_unique<fv::ActuatorDiskFlow>(settings_.flow, setup.flow, geometries,
                                                 setup.thrust_estimate_N);
  setup_ = setup;
}

CfdResult FvMemoryAdapter::run(const CfdRequest& request, const CfdProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  check_request(request, source);
  std::string note;
  if (pending_field_) {
    const std::string setup_file = (pending_field_->parent_path() / setup_file_name).string();
    if (setup_->rotor_names.size() != request.rotors.size())
      throw InputError(setup_file, "/rotors",
                       std::to_string(setup_->rotor_names.size()) + " rotors",
                       std::to_string(request.rotors.size()) + " rotors, as in the case");
    for (std::size_t i = 0; i < request.rotors.size(); ++i)
      if (setup_->rotor_names[i] != request.rotors[i].geometry.name)
        throw InputError(setup_file, "/rotors/" + std::to_string(i),
                         "\"" + setup_->rotor_names[i] + "\"",
                         "\"" + request.rotors[i].geometry.name + "\" (the case's rotor)");
    const Setup saved = *setup_;
    build_flow(request, saved);
    flow_->load_restart(*pending_field_);
    note = "restarted from " + pending_field_->string() + "; ";
    pending_field_.reset();
  }
  if (flow_ && !same_conditions(setup_->flow, request.flow)) {
    note += "free stream changed from " + wind_text(setup_->flow.wind_m_s) + " to " +
            wind_text(request.flow.wind_m_s) + ": flow field rebuilt; ";
    flow_.reset();
  }
  if (!flow_) {
    Setup setup;
    setup.flow = request.flow;
    for (const airloads::RotorDiskState& r : request.rotors) {
      setup.rotor_names.push_back(r.geometry.name);
      setup.thrust_estimate_N.push_back(r.thrust_N);
    }
    build_flow(request, setup);
  }
  fv::DiskFlowRun run;
  try {
    run = flow_->run(request.rotors, settings_.load_mode,
                     progress ? std::function<void(const fv::DiskFlowProgress&)>(
                                    [&](const fv::DiskFlowProgress& p) {
                                      CfdProgress out;
                                      out.step = p.iteration;
                                      out.max_steps = p.max_iterations;
                                      out.steady_measure = p.residual;
                                      out.steady_tolerance = p.steady_tolerance;
                                      out.elapsed_s = p.elapsed_s;
                                      progress(out);
                                    })
                              : std::function<void(const fv::DiskFlowProgress&)>());
  } catch (const fv::DivergenceError& e) {
    throw CfdError(source, e.what());
  }
  CfdResult result;
  result.rotors = std::move(run.rotors);
  result.diagnostics.steps = run.steps;
  result.diagnostics.residual = run.residual;
  result.diagnostics.converged = run.converged;
  result.diagnostics.message = note + run.message;
  check_result(request, result, source);
  result.diagnostics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void FvMemoryAdapter::save_state(const std::filesystem::path& dir) const {
  if (!flow_) throw CfdError(source, "no flow field to save yet (save_state before the first run)");
  std::filesystem::create_directories(dir);
  flow_->save_restart(dir / field_file_name);  // written to a temporary name and renamed
  const airloads::AtmosphereState& a = setup_->flow.atmosphere;
  nlohmann::json j;
  j["format"] = setup_format;
  j["format_version"] = setup_version;
  j["field_file"] = field_file_name;
  j["iteration"] = flow_->solver().iterations();
  j["wind_m_s"] = {setup_->flow.wind_m_s.x(), setup_->flow.wind_m_s.y(), setup_->flow.wind_m_s.z()};
  j["atmosphere"] = {{"density_kg_m3", a.density_kg_m3},
                     {"pressure_Pa", a.pressure_Pa},
                     {"temperature_K", a.temperature_K},
                     {"speed_of_sound_m_s", a.speed_of_sound_m_s},
                     {"dynamic_viscosity_Pa_s", a.dynamic_viscosity_Pa_s},
                     {"kinematic_viscosity_m2_s", a.kinematic_viscosity_m2_s}};
  j["rotors"] = setup_->rotor_names;
  j["thrust_estimate_N"] = setup_->thrust_estimate_N;
  // Renamed last: a state directory with a new setup file always has the matching field file.
  airloads::write_text_file_atomically(dir / setup_file_name, j.dump(2) + "\n");
}

void FvMemoryAdapter::restore_state(const std::filesystem::path& dir) {
  const std::filesystem::path setup_path = dir / setup_file_name;
  const std::filesystem::path field_path = dir / field_file_name;
  const std::string text = airloads::read_text_file(setup_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(setup_path.string(), "byte " + std::to_string(e.byte), "invalid JSON",
                     "the JSON file written by save_state");
  }
  if (!j.is_object() || j.value("format", std::string()) != setup_format)
    throw InputError(setup_path.string(), "/format",
                     j.is_object() && j.contains("format") ? j["format"].dump() : "no value",
                     std::string("\"") + setup_format + "\"");
  if (j.value("format_version", 0) != setup_version)
    throw InputError(setup_path.string(), "/format_version",
                     j.contains("format_version") ? j["format_version"].dump() : "no value",
                     std::to_string(setup_version));
  Setup setup;
  for (int a = 0; a < 3; ++a)
    setup.flow.wind_m_s(a) = setup_number(j, "/wind_m_s/" + std::to_string(a), setup_path);
  airloads::AtmosphereState& atm = setup.flow.atmosphere;
  atm.density_kg_m3 = setup_number(j, "/atmosphere/density_kg_m3", setup_path);
  atm.pressure_Pa = setup_number(j, "/atmosphere/pressure_Pa", setup_path);
  atm.temperature_K = setup_number(j, "/atmosphere/temperature_K", setup_path);
  atm.speed_of_sound_m_s = setup_number(j, "/atmosphere/speed_of_sound_m_s", setup_path);
  atm.dynamic_viscosity_Pa_s = setup_number(j, "/atmosphere/dynamic_viscosity_Pa_s", setup_path);
  atm.kinematic_viscosity_m2_s =
      setup_number(j, "/atmosphere/kinematic_viscosity_m2_s", setup_path);
  if (!j.contains("rotors") || !j["rotors"].is_array() || j["rotors"].empty() ||
      !j.contains("thrust_estimate_N") || !j["thrust_estimate_N"].is_array() ||
      j["thrust_estimate_N"].size() != j["rotors"].size())
    throw InputError(setup_path.string(), "/rotors",
                     j.contains("rotors") ? j["rotors"].dump() : "no value",
                     "one rotor name per entry of thrust_estimate_N, at least one");
  for (std::size_t i = 0; i < j["rotors"].size(); ++i) {
    if (!j["rotors"][i].is_string())
      throw InputError(setup_path.string(), "/rotors/" + std::to_string(i), j["rotors"][i].dump(),
                       "a rotor name");
    setup.rotor_names.push_back(j["rotors"][i].get<std::string>());
    setup.thrust_estimate_N.push_back(
        setup_number(j, "/thrust_estimate_N/" + std::to_string(i), setup_path));
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(field_path, error))
    throw InputError(
        field_path.string(), "", "no such file",
        "the finite-volume restart file written by save_state next to " + setup_path.string());
  flow_.reset();
  setup_ = setup;
  pending_field_ = field_path;
}

void FvMemoryAdapter::write_vtk(const std::filesystem::path& path) const {
  if (!flow_) throw CfdError(source, "no flow field to write yet (write_vtk before the first run)");
  flow_->write_vtr(path);
}

std::optional<std::filesystem::path> FvMemoryAdapter::write_flow_field(
    const std::filesystem::path& dir) const {
  if (!flow_) return std::nullopt;
  const std::filesystem::path file = dir / "flow.vtr";
  write_vtk(file);
  return file;
}

std::string FvMemoryAdapter::describe() const {
  if (!flow_) return "";
  std::ostringstream out;
  out.precision(4);
  out << "grid: " << flow_->grid().describe() << "\n"
      << "viscosity: " << flow_->kinematic_viscosity_m2_s()
      << " m^2/s (Re = " << flow_->settings().reynolds_number
      << " on U_ref = " << flow_->reference_velocity_m_s() << " m/s and R)\n"
      << flow_->describe_boundaries();
  return out.str();
}

}  // namespace rotorcouple::adapters
