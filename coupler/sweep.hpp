#pragma once
// Parameter sweeps (issue 22): a case run over a grid of values of some of its JSON keys, for a
// CT-CQ polar, a power curve or a figure-of-merit curve, without a shell loop rewriting files.
//
// Each axis is a JSON pointer into the case and its values ("/trim/targets/0/value=0.001:0.006:6":
// six values from 0.001 to 0.006). The grid is every combination, the last axis varying fastest.
// Every point runs in its own folder <output>/point-NNN/ (the case it ran, case.json, and what it
// gave, result.json, both written atomically), its trim started from the last finished point's
// solution (warm start along the grid). A point that fails (a value the loader rejects, a CFD
// error) is marked and the sweep goes on; a point that does not converge is recorded as such.
// A sweep run again over the same output folder takes every point whose case.json is the same
// text as it would run and whose result.json exists (resume). The table of all points goes to
// <output>/sweep.csv and sweep.json, and a gnuplot script of CQ against CT (every rotor's rows) to
// <output>/plots/sweep.gp (rendered to sweep.png when gnuplot is installed).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace rotorcouple::coupler {

struct SweepAxis {
  std::string pointer;  // JSON pointer into the case, e.g. /trim/targets/0/value
  std::vector<double> values;
};

// "POINTER=A:B:N": N values evenly from A to B, both included (N = 1: A alone), each rounded to
// 12 significant digits; "POINTER=V": one value. Throws InputError (location "--set") naming the
// text and what was expected.
SweepAxis parse_sweep_axis(std::string_view text);

// Every combination of the axes' values, the last axis varying fastest.
std::vector<std::vector<double>> sweep_grid(const std::vector<SweepAxis>& axes);

// The case with each axis's key set to its value at this point. The pointer must name a number
// already in the case or a new key of an object that exists (InputError otherwise, naming it).
nlohmann::json case_at_point(const nlohmann::json& base, const std::vector<SweepAxis>& axes,
                             const std::vector<double>& values);

enum class SweepCommand { trim, run };

struct SweepOptions {
  SweepCommand command = SweepCommand::trim;
  std::filesystem::path output_dir;
  // Points at once. The grid is cut into this many contiguous chains, each warm-started along
  // itself, so a result depends on it only within the trim's tolerance.
  int jobs = 1;
  bool write_plots = true;
  bool run_gnuplot = true;
};

struct SweepPoint {
  std::vector<double> values;  // one per axis
  bool converged = false;
  bool failed = false;   // did not run to an answer (message says why)
  bool resumed = false;  // taken from an earlier sweep's folder
  std::string message;
  nlohmann::json rotors = nlohmann::json::array();  // rotor_report_json per rotor
  // The trim's unknowns at the answer (rad, the case's order): the next point's start.
  std::vector<double> unknowns_rad;
};

struct SweepResult {
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;  // in grid order
  std::vector<std::filesystem::path> plot_images;
};

using SweepProgress = std::function<void(std::size_t point, std::size_t points, const SweepPoint&)>;

// Runs the case file over the grid. Throws InputError for a case or axes that cannot run at all
// (the unmodified case is loaded first); failures of single points are recorded instead.
SweepResult run_sweep(const std::filesystem::path& case_file, const std::vector<SweepAxis>& axes,
                      const SweepOptions& options, const SweepProgress& progress = {});

// {"points": [{"values": {POINTER: VALUE}, "converged": BOOL, "failed": BOOL, "message": TEXT,
// "rotors": [...]}]} in grid order.
nlohmann::json sweep_json(const SweepResult& result);
// One row per point and rotor: the axes' values, converged, failed, controls, flapping, CT, CQ,
// CP, FM.
std::string sweep_csv(const SweepResult& result);

}  // namespace rotorcouple::coupler
