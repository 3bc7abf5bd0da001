#include "coupler/restart_state.hpp"

#include <cstdint>
#include <cstdio>

#include "airloads/map_io.hpp"
#include "airloads/text_file.hpp"
#include "coupler/acceleration.hpp"

namespace rotorcouple::coupler {
namespace fs = std::filesystem;
namespace {

constexpr const char* state_file = "state.json";
constexpr int format_version = 1;

fs::path tmp_dir(const fs::path& output_dir) {
  return output_dir / "restart.tmp";
}
fs::path old_dir(const fs::path& output_dir) {
  return output_dir / "restart.old";
}

// The complete restart to read: restart/ normally, restart.old/ after a kill between the two
// renames of save_restart.
std::optional<fs::path> complete_restart(const fs::path& output_dir) {
  for (const fs::path& d : {restart_dir(output_dir), old_dir(output_dir)})
    if (fs::exists(d / state_file)) return d;
  return std::nullopt;
}

nlohmann::json controls_json(const comprehensive::Controls& c) {
  return {c.collective_rad, c.cyclic_cos_rad, c.cyclic_sin_rad};
}
comprehensive::Controls controls_from(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

}  // namespace

std::string case_hash(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a offset basis and prime (64 bit)
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

fs::path restart_dir(const fs::path& output_dir) {
  return output_dir / "restart";
}

std::optional<fs::path> restart_cfd_dir(const fs::path& output_dir) {
  const std::optional<fs::path> d = complete_restart(output_dir);
  if (!d || !fs::exists(*d / "cfd")) return std::nullopt;
  return *d / "cfd";
}

nlohmann::json to_json(const RestartState& s) {
  nlohmann::json j;
  j["format"] = "rotorcouple restart";
  j["format_version"] = format_version;
  j["case_hash"] = s.case_hash;
  j["case_file"] = s.case_file;
  j["completed_cycles"] = s.completed_cycles;
  j["finished"] = s.finished;
  j["converged"] = s.converged;
  j["delta_airloads"] = nlohmann::json::array();
  for (const airloads::AirloadMap& m : s.delta_airloads)
    j["delta_airloads"].push_back(airloads::airload_map_to_json(m, ""));
  j["coupling_inflow"] = nlohmann::json::array();
  for (const airloads::InflowMap& m : s.coupling_inflow)
    j["coupling_inflow"].push_back(airloads::inflow_map_to_json(m, ""));
  j["controls_rad"] = nlohmann::json::array();
  for (const comprehensive::Controls& c : s.controls)
    j["controls_rad"].push_back(controls_json(c));
  j["disk_angle_rad"] = s.disk_angle_rad;
  j["trim_unknowns"] = s.trim_unknowns ? vector_to_json(*s.trim_unknowns) : nlohmann::json();
  j["trim_jacobian"] = s.trim_jacobian ? matrix_to_json(*s.trim_jacobian) : nlohmann::json();
  j["acceleration"] = s.acceleration;
  j["averaging"] = s.averaging;
  j["history"] = history_to_json(s.history);
  j["final_rotors"] = s.final_rotors;
  j["final_trim"] = s.final_trim;
  return j;
}

RestartState restart_state_from_json(const nlohmann::json& j) {
  if (j.at("format").get<std::string>() != "rotorcouple restart" ||
      j.at("format_version").get<int>() != format_version)
    throw std::invalid_argument("not a rotorcouple restart of format version " +
                                std::to_string(format_version));
  RestartState s;
  s.case_hash = j.at("case_hash").get<std::string>();
  s.case_file = j.at("case_file").get<std::string>();
  s.completed_cycles = j.at("completed_cycles").get<int>();
  s.finished = j.at("finished").get<bool>();
  s.converged = j.at("converged").get<bool>();
  for (const auto& m : j.at("delta_airloads"))
    s.delta_airloads.push_back(airloads::airload_map_from_json(m).map);
  for (const auto& m : j.at("coupling_inflow"))
    s.coupling_inflow.push_back(airloads::inflow_map_from_json(m).map);
  for (const auto& c : j.at("controls_rad"))
    s.controls.push_back(controls_from(c));
  s.disk_angle_rad = j.at("disk_angle_rad").get<double>();
  if (!j.at("trim_unknowns").is_null()) s.trim_unknowns = vector_from_json(j.at("trim_unknowns"));
  if (!j.at("trim_jacobian").is_null()) s.trim_jacobian = matrix_from_json(j.at("trim_jacobian"));
  s.acceleration = j.at("acceleration");
  s.averaging = j.value("averaging", nlohmann::json());
  s.history = history_from_json(j.at("history"));
  s.final_rotors = j.at("final_rotors");
  s.final_trim = j.at("final_trim");
  return s;
}

void save_restart(const fs::path& output_dir, const RestartState& state,
                  const adapters::CfdAdapter& cfd) {
  const fs::path tmp = tmp_dir(output_dir), current = restart_dir(output_dir),
                 old = old_dir(output_dir);
  fs::remove_all(tmp);  // left by a run killed while writing it
  fs::create_directories(tmp);
  cfd.save_state(tmp / "cfd");
  // state.json last: a directory with it is complete.
  airloads::write_text_file_atomically(tmp / state_file, to_json(state).dump() + "\n");
  if (fs::exists(current)) {
    fs::remove_all(old);
    fs::rename(current, old);
  }
  fs::rename(tmp, current);
  fs::remove_all(old);
}

RestartState load_restart(const fs::path& output_dir, std::string_view expected_case_hash) {
  const std::optional<fs::path> dir = complete_restart(output_dir);
  if (!dir)
    throw RestartError((restart_dir(output_dir) / state_file).string(), "", "no restart",
                       "the output directory of an earlier run of this case (run it without "
                       "--resume first, or give its --output directory)");
  const fs::path file = *dir / state_file;
  RestartState s;
  try {
    s = restart_state_from_json(nlohmann::json::parse(airloads::read_text_file(file)));
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw RestartError(file.string(), "", e.what(), "a restart written by rotorcouple run");
  }
  if (s.case_hash != expected_case_hash)
    throw RestartError(file.string(), "/case_hash",
                       "\"" + s.case_hash + "\" (case " + s.case_file + ")",
                       "\"" + std::string(expected_case_hash) +
                           "\": the restart was written for a different case file (or the file "
                           "has changed since); run without --resume to start afresh, or use "
                           "another --output directory");
  return s;
}

void remove_restart(const fs::path& output_dir) {
  for (const fs::path& d : {restart_dir(output_dir), tmp_dir(output_dir), old_dir(output_dir)})
    fs::remove_all(d);
}

}  // namespace rotorcouple::coupler
