#include "adapters/lbm_memory_adapter.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "adapters/flow_slice.hpp"
#include "airloads/input_error.hpp"
#include "airloads/text_file.hpp"
#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::adapters {
namespace {

constexpr const char* source = "lbm (memory adapter)";
constexpr const char* setup_format = "rotorcouple lbm adapter state";
constexpr int setup_version = 1;

// The free stream and the atmosphere the lattice was built for. The inlet faces, the sponge
// reference states and the time step all depend on them; a change of 1e-9 relative is
// rounding, anything larger is a different flow (a trimmed shaft angle, another atmosphere).
bool same_conditions(const airloads::FlowConditions& a, const airloads::FlowConditions& b) {
  const double scale = std::max({a.wind_m_s.norm(), b.wind_m_s.norm(), 1.0});
  const auto close = [](double x, double y) {
    return std::fabs(x - y) <= 1e-9 * std::max(std::fabs(x), std::fabs(y));
  };
  return (a.wind_m_s - b.wind_m_s).norm() <= 1e-9 * scale &&
         close(a.atmosphere.density_kg_m3, b.atmosphere.density_kg_m3) &&
         close(a.atmosphere.speed_of_sound_m_s, b.atmosphere.speed_of_sound_m_s) &&
         close(a.atmosphere.kinematic_viscosity_m2_s, b.atmosphere.kinematic_viscosity_m2_s);
}

std::string wind_text(const Eigen::Vector3d& w) {
  std::ostringstream out;
  out.precision(6);
  out << "(" << w.x() << ", " << w.y() << ", " << w.z() << ") m/s";
  return out.str();
}

CfdProgress to_cfd_progress(const lbm::DiskFlowProgress& p) {
  CfdProgress out;
  out.step = p.step;
  out.max_steps = p.max_steps;
  out.steady_measure = p.steady_measure;
  out.steady_tolerance = p.steady_tolerance;
  out.elapsed_s = p.elapsed_s;
  out.estimated_time_left_s = p.estimated_time_left_s;
  return out;
}

// Writes with `write` to a temporary name in the directory of `path` and renames it over
// `path`, so that a reader (a resumed run) sees either the old complete file or the new one.
template <class Write>
void write_atomically(const std::filesystem::path& path, Write&& write) {
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  try {
    write(temporary);
    std::filesystem::rename(temporary, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

// A disk load as JSON: stations, azimuth count and the two fields column-major (nlohmann
// writes doubles in their shortest round-trip form, so a load read back is bit-identical).
nlohmann::json disk_load_to_json(const airloads::DiskLoad& load) {
  if (load.grid.empty()) return nullptr;
  const auto values = [](const Eigen::ArrayXXd& a) {
    return std::vector<double>(a.data(), a.data() + a.size());
  };
  return {{"r_R",
           std::vector<double>(load.grid.r_R().data(), load.grid.r_R().data() + load.grid.n_r())},
          {"n_psi", load.grid.n_psi()},
          {"thrust_Pa", values(load.thrust_Pa)},
          {"in_plane_Pa", values(load.in_plane_Pa)}};
}

airloads::DiskLoad disk_load_from_json(const nlohmann::json& j, const std::string& pointer,
                                       const std::filesystem::path& file) {
  if (j.is_null()) return {};
  const auto bad = [&](const std::string& what) {
    return InputError(file.string(), pointer, j.dump().substr(0, 80),
                      what + " (the file is written by save_state; do not edit it)");
  };
  try {
    const std::vector<double> r_R = j.at("r_R").get<std::vector<double>>();
    const auto n_psi = j.at("n_psi").get<std::size_t>();
    airloads::DiskLoad load = airloads::DiskLoad::zeros(airloads::DiskGrid(r_R, n_psi));
    for (const char* field : {"thrust_Pa", "in_plane_Pa"}) {
      const std::vector<double> v = j.at(field).get<std::vector<double>>();
      Eigen::ArrayXXd& a = std::string(field) == "thrust_Pa" ? load.thrust_Pa : load.in_plane_Pa;
      if (v.size() != static_cast<std::size_t>(a.size()))
        throw bad(std::string(field) + " with " + std::to_string(a.size()) + " values");
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) throw bad(std::string(field) + " with finite values");
        a.data()[i] = v[i];
      }
    }
    return load;
  } catch (const nlohmann::json::exception&) {
    throw bad("an object with r_R, n_psi, thrust_Pa and in_plane_Pa");
  } catch (const airloads::AirloadsInputError&) {
    throw bad("a valid disk grid");
  }
}

nlohmann::json setup_to_json(const airloads::FlowConditions& flow,
                             const std::vector<std::string>& names,
                             const std::vector<double>& thrust_N, std::int64_t step,
                             const std::vector<airloads::DiskLoad>& loads) {
  const airloads::AtmosphereState& a = flow.atmosphere;
  nlohmann::json j;
  j["format"] = setup_format;
  j["format_version"] = setup_version;
  j["field_file"] = LbmMemoryAdapter::field_file_name;
  j["time_step"] = step;
  j["wind_m_s"] = {flow.wind_m_s.x(), flow.wind_m_s.y(), flow.wind_m_s.z()};
  j["atmosphere"] = {{"density_kg_m3", a.density_kg_m3},
                     {"pressure_Pa", a.pressure_Pa},
                     {"temperature_K", a.temperature_K},
                     {"speed_of_sound_m_s", a.speed_of_sound_m_s},
                     {"dynamic_viscosity_Pa_s", a.dynamic_viscosity_Pa_s},
                     {"kinematic_viscosity_m2_s", a.kinematic_viscosity_m2_s}};
  j["rotors"] = names;
  j["thrust_estimate_N"] = thrust_N;
  j["disk_loads"] = nlohmann::json::array();
  for (const airloads::DiskLoad& load : loads)
    j["disk_loads"].push_back(disk_load_to_json(load));
  return j;
}

// The number at `pointer` of the setup file, finite; InputError naming the file otherwise.
double setup_number(const nlohmann::json& j, const std::string& pointer,
                    const std::filesystem::path& file) {
  const nlohmann::json::json_pointer p(pointer);
  if (!j.contains(p) || !j.at(p).is_number() || !std::isfinite(j.at(p).get<double>()))
    throw InputError(file.string(), pointer, j.contains(p) ? j.at(p).dump() : "no value",
                     "a finite number (the file is written by save_state; do not edit it)");
  return j.at(p).get<double>();
}

}  // namespace

LbmMemoryAdapter::LbmMemoryAdapter(LbmAdapterSettings settings) : settings_(std::move(settings)) {}

LbmMemoryAdapter::~LbmMemoryAdapter() = default;

std::string LbmMemoryAdapter::name() const {
  return "lbm (memory)";
}

void LbmMemoryAdapter::build_flow(const CfdRequest& request, const Setup& setup) {
  std::vector<airloads::RotorGeometry> geometries;
  for (const airloads::RotorDiskState& r : request.rotors)
    geometries.push_back(r.geometry);
  flow_ = std::make_unique<lbm::ActuatorDiskFlow>(settings_.flow, setup.flow, geometries,
                                                  setup.thrust_estimate_N);
  setup_ = setup;
}

CfdResult LbmMemoryAdapter::run(const CfdRequest& request, const CfdProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  check_request(request, source);
  std::string note;

  if (pending_field_) {
    // Resumed run: rebuild the flow exactly as it was when the field was saved.
    if (setup_->rotor_names.size() != request.rotors.size())
      throw InputError((pending_field_->parent_path() / setup_file_name).string(), "/rotors",
                       std::to_string(setup_->rotor_names.size()) + " rotors",
                       std::to_string(request.rotors.size()) + " rotors, as in the case");
    for (std::size_t i = 0; i < request.rotors.size(); ++i)
      if (setup_->rotor_names[i] != request.rotors[i].geometry.name)
        throw InputError((pending_field_->parent_path() / setup_file_name).string(),
                         "/rotors/" + std::to_string(i), "\"" + setup_->rotor_names[i] + "\"",
                         "\"" + request.rotors[i].geometry.name + "\" (the case's rotor)");
    const Setup saved = *setup_;
    build_flow(request, saved);
    flow_->load_restart(*pending_field_);
    if (!saved.disk_loads.empty()) flow_->set_disk_loads(saved.disk_loads);
    note = "restarted from " + pending_field_->string() + "; ";
    pending_field_.reset();
  }
  if (flow_ && !same_conditions(setup_->flow, request.flow)) {
    note += "free stream changed from " + wind_text(setup_->flow.wind_m_s) + " to " +
            wind_text(request.flow.wind_m_s) + ": flow field rebuilt from rest; ";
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

  lbm::DiskFlowRun run;
  try {
    run = flow_->run(
        request.rotors, settings_.load_mode,
        progress ? std::function<void(const lbm::DiskFlowProgress&)>(
                       [&](const lbm::DiskFlowProgress& p) { progress(to_cfd_progress(p)); })
                 : std::function<void(const lbm::DiskFlowProgress&)>());
  } catch (const lbm::DivergenceError& e) {
    throw CfdError(source, e.what());
  }

  CfdResult result;
  result.rotors = std::move(run.rotors);
  result.diagnostics.steps = run.steps;
  result.diagnostics.residual = run.steady_measure;
  result.diagnostics.converged = run.converged;
  result.diagnostics.message = note + run.message;
  check_result(request, result, source);
  if (!request.work_dir.empty()) {
    // The slice through the rotor axis for the run's plots, between the first and the last
    // cell centre of the lattice (velocity_m_s interpolates between centres and rejects points
    // outside them); samples fall midway between centres.
    const double dx = flow_->units().dx_m();
    const lbm::GridSize n = flow_->grid_size();
    FlowSliceBox box;
    box.lo_m = flow_->origin_m();
    box.hi_m = box.lo_m + dx * Eigen::Vector3d(n.nx - 1, n.ny - 1, n.nz - 1);
    box.spacing_m = dx;
    std::vector<airloads::RotorGeometry> geometries;
    for (const airloads::RotorDiskState& r : request.rotors)
      geometries.push_back(r.geometry);
    std::filesystem::create_directories(request.work_dir);
    write_flow_slice(
        request.work_dir / flow_slice_file_name,
        [&](const Eigen::Vector3d& p) { return flow_->velocity_m_s(p); }, box, geometries);
  }
  result.diagnostics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void LbmMemoryAdapter::save_state(const std::filesystem::path& dir) const {
  if (!flow_) throw CfdError(source, "no flow field to save yet (save_state before the first run)");
  std::filesystem::create_directories(dir);
  write_atomically(dir / field_file_name,
                   [&](const std::filesystem::path& p) { flow_->save_restart(p); });
  const nlohmann::json setup =
      setup_to_json(setup_->flow, setup_->rotor_names, setup_->thrust_estimate_N,
                    flow_->solver().time_step(), flow_->disk_loads());
  // The setup file is renamed last: a state directory with a new setup file always has the
  // matching field file.
  airloads::write_text_file_atomically(dir / setup_file_name, setup.dump(2) + "\n");
}

void LbmMemoryAdapter::restore_state(const std::filesystem::path& dir) {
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
  if (j.contains("disk_loads")) {
    if (!j["disk_loads"].is_array() || j["disk_loads"].size() != setup.rotor_names.size())
      throw InputError(setup_path.string(), "/disk_loads", j["disk_loads"].dump().substr(0, 80),
                       "one entry (or null) per rotor");
    for (std::size_t i = 0; i < j["disk_loads"].size(); ++i)
      setup.disk_loads.push_back(
          disk_load_from_json(j["disk_loads"][i], "/disk_loads/" + std::to_string(i), setup_path));
  }
  std::error_code error;
  if (!std::filesystem::is_regular_file(field_path, error))
    throw InputError(
        field_path.string(), "", "no such file",
        "the lattice restart file written by save_state next to " + setup_path.string());
  flow_.reset();
  setup_ = setup;
  pending_field_ = field_path;
}

void LbmMemoryAdapter::write_vtk(const std::filesystem::path& path) const {
  if (!flow_) throw CfdError(source, "no flow field to write yet (write_vtk before the first run)");
  flow_->write_vti(path);
}

std::optional<std::filesystem::path> LbmMemoryAdapter::write_flow_field(
    const std::filesystem::path& dir) const {
  if (!flow_) return std::nullopt;
  const std::filesystem::path file = dir / "flow.vti";
  write_vtk(file);
  return file;
}

std::string LbmMemoryAdapter::describe() const {
  if (!flow_) return "";
  std::string text = flow_->units().describe();
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += flow_->describe_boundaries();
  if (!text.empty() && text.back() != '\n') text += '\n';
  for (const std::string& w : flow_->units().warnings())
    text += "warning: " + w + "\n";
  return text;
}

}  // namespace rotorcouple::adapters
