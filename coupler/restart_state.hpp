#pragma once
// Restart of a coupled run (issue 6): after every completed cycle the coupler saves everything
// the next cycle depends on, so that `rotorcouple run CASE --resume` continues and a run killed
// at any moment (even kill -9) ends with the same result as an uninterrupted one.
//
// Layout under the output directory:
//   restart/state.json   cycle index, case hash, Δc (or the coupling inflow) per rotor, last
//                        controls, trim unknowns and Jacobian, accelerator state, history
//   restart/cfd/         the adapter's own state (CfdAdapter::save_state)
// A new state is written completely into restart.tmp/, then restart/ becomes restart.old/,
// restart.tmp/ becomes restart/ and restart.old/ is removed: a kill at any point leaves either
// restart/ or (between the two renames) restart.old/ complete, and load_restart takes whichever
// is there. Numbers are written with round-trip precision, so the resumed state is bit-identical.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adapters/cfd_adapter.hpp"
#include "airloads/airload_map.hpp"
#include "airloads/input_error.hpp"
#include "coupler/history.hpp"
#include "solvers/comprehensive/rotor_model_input.hpp"

namespace rotorcouple::coupler {

// A restart that cannot be used: missing, unreadable, written for another case or by another
// method. Names the file and says what to do.
class RestartError : public InputError {
 public:
  using InputError::InputError;
};

struct RestartState {
  std::string case_hash;     // case_hash() of the case file's text
  std::string case_file;     // for the message when the hash differs
  int completed_cycles = 0;  // the next cycle to run
  bool finished = false;     // converged, or the cycle limit was reached
  bool converged = false;
  // What the next cycle's trim uses: Δc per rotor (delta-airload coupling) or the inflow map
  // per rotor (inflow coupling).
  std::vector<airloads::AirloadMap> delta_airloads;
  std::vector<airloads::InflowMap> coupling_inflow;
  // Of the last completed cycle: controls per rotor and disk angle (for the controls measure),
  // the trim's unknowns and Jacobian (the next trim's start).
  std::vector<comprehensive::Controls> controls;
  double disk_angle_rad = 0.0;
  std::optional<Eigen::VectorXd> trim_unknowns;
  std::optional<Eigen::MatrixXd> trim_jacobian;
  nlohmann::json acceleration;  // Acceleration::save()
  nlohmann::json averaging;     // CycleAveraging::save(); null in inflow coupling
  std::vector<CycleRecord> history;
  // The run's result as of the last cycle: rotor reports (rotor_report_json) and the trim block.
  nlohmann::json final_rotors = nlohmann::json::array();
  nlohmann::json final_trim = nlohmann::json::object();
};

// FNV-1a 64-bit of the text, as 16 hex digits: enough to tell two case files apart (not a
// security measure).
std::string case_hash(std::string_view text);

std::filesystem::path restart_dir(const std::filesystem::path& output_dir);
// The adapter's state of the last completed cycle, if a restart exists.
std::optional<std::filesystem::path> restart_cfd_dir(const std::filesystem::path& output_dir);

// Saves `state` and the adapter's state atomically as described above.
void save_restart(const std::filesystem::path& output_dir, const RestartState& state,
                  const adapters::CfdAdapter& cfd);

// Loads the restart under output_dir: RestartError if there is none, if it is unreadable, or if
// its case hash differs from `expected_case_hash` (the message names both files).
RestartState load_restart(const std::filesystem::path& output_dir,
                          std::string_view expected_case_hash);

// Removes restart/, restart.tmp/ and restart.old/ (a fresh run must not resume an old one).
void remove_restart(const std::filesystem::path& output_dir);

nlohmann::json to_json(const RestartState& state);
RestartState restart_state_from_json(const nlohmann::json& j);

}  // namespace rotorcouple::coupler
