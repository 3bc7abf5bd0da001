#include "solvers/comprehensive/benchmark.hpp"

#include <time.h>

#include <numbers>
#include <random>
#include <utility>

#include "airloads/atmosphere.hpp"
#include "airloads/tip_loss.hpp"
#include "solvers/comprehensive/rotor_model.hpp"

namespace rotorcouple::comprehensive {
namespace {

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double deg(double d) {
  return d * std::numbers::pi / 180.0;
}

}  // namespace

BenchmarkCase benchmark_case(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                             double advance_ratio) {
  // UH-60A GENHEL parameters (tests/data/reference/uh60a_main_rotor_genhel_tm85890.csv).
  constexpr double radius_m = 8.178;
  constexpr double omega_rad_s = 27.0;
  BenchmarkCase c;
  RotorModelInput& input = c.input;
  input.geometry.name = "uh60a-like";
  input.geometry.blades = 4;
  input.geometry.radius_m = radius_m;
  input.geometry.root_cutout_m = 0.2 * radius_m;
  // -18 deg per radius of linear twist, zero at the root cutout.
  input.geometry.sections = {{0.2, 0.527, 0.0, "airfoil"},
                             {1.0, 0.527, deg(-18.0 * 0.8), "airfoil"}};
  input.hub.flap_hinge_offset_m = 0.04659 * radius_m;
  input.mass.lock_number = 8.1936;
  input.mass.lock_lift_slope_per_rad = 5.73;
  input.omega_rad_s = omega_rad_s;
  input.airfoils["airfoil"] = std::move(airfoil);
  input.tip_loss = airloads::TipLoss::from_name("tanh");

  c.settings.azimuth_steps = 72;
  c.settings.radial_elements = 40;
  c.settings.inflow_model = "peters-he";
  c.settings.inflow_options.max_harmonic = 4;
  c.settings.inflow_options.radial_functions = 4;
  c.settings.blade_symmetry = true;

  c.flight.atmosphere = airloads::isa_atmosphere(0.0);
  c.flight.free_stream_speed_m_s = advance_ratio * omega_rad_s * radius_m;
  c.flight.disk_angle_of_attack_rad = advance_ratio > 0.0 ? deg(4.0) : 0.0;
  c.controls.collective_rad = deg(16.0);
  c.controls.cyclic_sin_rad = deg(-20.0) * advance_ratio;
  c.controls.cyclic_cos_rad = deg(6.7) * advance_ratio;
  return c;
}

PeriodicResponseTiming time_periodic_response(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                                              double advance_ratio, int warm_repetitions,
                                              bool blade_symmetry) {
  BenchmarkCase c = benchmark_case(std::move(airfoil), advance_ratio);
  c.settings.blade_symmetry = blade_symmetry;
  const RotorModel model(c.input, c.settings);
  return time_periodic_response(model, c.controls, c.flight, warm_repetitions);
}

PeriodicResponseTiming time_periodic_response(const RotorModel& model, const Controls& controls,
                                              const FlightCondition& flight, int warm_repetitions) {
  PeriodicResponseTiming timing;
  timing.warm_repetitions = warm_repetitions;
  double t0 = thread_cpu_ms();
  const RotorSolution cold = model.solve(controls, flight);
  timing.cold_ms = thread_cpu_ms() - t0;
  timing.cold_revolutions = cold.revolutions;
  timing.CT = cold.CT;

  SolveOptions options;
  options.initial_state = &cold.periodic_state;
  Controls perturbed = controls;
  int revolutions = 0;
  t0 = thread_cpu_ms();
  for (int i = 0; i < warm_repetitions; ++i) {
    perturbed.collective_rad = controls.collective_rad + (i % 2 == 0 ? 1e-3 : -1e-3);
    revolutions += model.solve(perturbed, flight, options).revolutions;
  }
  const double total = thread_cpu_ms() - t0;
  if (warm_repetitions > 0) {
    timing.warm_ms = total / warm_repetitions;
    timing.warm_revolutions = static_cast<double>(revolutions) / warm_repetitions;
    timing.per_revolution_ms = total / revolutions;
  }

  // Trim-like chain: every response starts from the previous one's periodic state.
  std::minstd_rand generator(1);  // fully specified by the standard: the same steps everywhere
  const auto step = [&generator] {
    const double u = static_cast<double>(generator() - std::minstd_rand::min()) /
                     static_cast<double>(std::minstd_rand::max() - std::minstd_rand::min());
    return 1e-3 * (2.0 * u - 1.0);
  };
  Controls walk = controls;
  RotorState state = cold.periodic_state;
  revolutions = 0;
  t0 = thread_cpu_ms();
  for (int i = 0; i < warm_repetitions; ++i) {
    walk.collective_rad += step();
    walk.cyclic_cos_rad += step();
    walk.cyclic_sin_rad += step();
    SolveOptions chained;
    chained.initial_state = &state;
    chained.min_revolutions = 2;  // as the trim asks (coupler/rotor_trim.cpp)
    RotorSolution s = model.solve(walk, flight, chained);
    revolutions += s.revolutions;
    state = std::move(s.periodic_state);
  }
  const double chain_total = thread_cpu_ms() - t0;
  if (warm_repetitions > 0) {
    timing.chain_ms = chain_total / warm_repetitions;
    timing.chain_revolutions = static_cast<double>(revolutions) / warm_repetitions;
  }
  return timing;
}

double benchmark_periodic_response_ms(std::shared_ptr<const airloads::AirfoilTable> airfoil,
                                      double advance_ratio, int warm_repetitions) {
  return time_periodic_response(std::move(airfoil), advance_ratio, warm_repetitions).warm_ms;
}

}  // namespace rotorcouple::comprehensive
