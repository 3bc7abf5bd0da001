#pragma once
// Timing of one periodic response for the `rotorcouple bench` command and for reports
// (DESIGN.md §4: performance is measured by programs that print figures, never by assertions).
//
// The case of issue 3: a 4-bladed articulated rotor (UH-60A-like: R = 8.178 m, c = 0.527 m,
// e/R = 0.0466, gamma = 8.19, Omega = 27 rad/s, linear twist -18 deg, root cutout 0.2 R; GENHEL
// values, tests/data/reference/uh60a_main_rotor_genhel_tm85890.csv) with 40 elements, 72 azimuth
// steps, Peters-He inflow (4 harmonics x 4 radial functions), tanh tip loss, the given airfoil
// table on the whole blade, at mu = advance_ratio with fixed controls.

#include <memory>

#include "airloads/airfoil_table.hpp"
#include "solvers/comprehensive/rotor_model.hpp"

namespace rotorcouple::comprehensive {

struct PeriodicResponseTiming {
  double cold_ms = 0.0;  // first response from the closed-form start (thread CPU time)
  int cold_revolutions = 0;
  double warm_ms = 0.0;  // mean of the warm-started responses (collective +-1e-3 rad)
  double warm_revolutions = 0.0;
  double per_revolution_ms = 0.0;  // warm_ms / warm_revolutions
  double CT = 0.0;                 // of the cold response, to show what was computed
  int warm_repetitions = 0;
  // A trim-like sequence of warm_repetitions responses, each warm-started from the previous one
  // (with its acceleration history, as the trim loop does), the three controls moved by a
  // pseudo-random step of up to +-1e-3 rad each (fixed seed): mean time and revolutions.
  double chain_ms = 0.0;
  double chain_revolutions = 0.0;
};

// The case above at `advance_ratio` (disk angle 4 deg in forward flight; collective 16 deg,
// cyclic proportional to mu): its rotor, settings (blade symmetry on), flight and controls.
struct BenchmarkCase {
  RotorModelInput input;
  ComprehensiveSettings settings;
  FlightCondition flight;
  Controls controls;
};
BenchmarkCase benchmark_case(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                             double advance_ratio = 0.3);

// Runs one cold and `warm_repetitions` warm-started periodic responses and returns their thread
// CPU times (CLOCK_THREAD_CPUTIME_ID: unaffected by other processes sharing the machine).
PeriodicResponseTiming time_periodic_response(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                                              double advance_ratio = 0.3, int warm_repetitions = 10,
                                              bool blade_symmetry = true);

// The same timing for any model at these controls and flight condition (rotorcouple bench
// comprehensive CASE.json: the case's first rotor).
PeriodicResponseTiming time_periodic_response(const RotorModel& model, const Controls& controls,
                                              const FlightCondition& flight,
                                              int warm_repetitions = 10);

// warm_ms of time_periodic_response: "one periodic response with loads" of the issue.
double benchmark_periodic_response_ms(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                                      double advance_ratio = 0.3, int warm_repetitions = 10);

}  // namespace rotorcouple::comprehensive
