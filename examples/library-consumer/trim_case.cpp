// trim_case CASE.json: loads a rotorcouple case, trims its rotors with the comprehensive model
// (the lifting line alone, as `rotorcouple trim`) and prints each rotor's controls and thrust
// coefficient. A bad case prints the loader's message (file, JSON pointer, value, expected) and
// exits 2, as the rotorcouple program does.
#include <cstdio>
#include <exception>
#include <numbers>

#include "airloads/input_error.hpp"
#include "coupler/case.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/rotor_trim.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: trim_case CASE.json\n");
    return 2;
  }
  using namespace rotorcouple;
  try {
    const coupler::Case c = coupler::load_case(argv[1]);
    if (!c.trim) {
      std::fprintf(stderr, "%s: the case has no trim block\n", argv[1]);
      return 2;
    }
    const std::vector<comprehensive::RotorModel> models = coupler::make_rotor_models(c);
    const coupler::RotorTrimOutcome outcome = coupler::solve_rotor_trim(c, models);
    constexpr double deg = 180.0 / std::numbers::pi;
    for (std::size_t i = 0; i < c.rotors.size(); ++i) {
      const comprehensive::RotorSolution& s = outcome.rotors[i];
      std::printf("%s: collective %.4f deg, cyclic cos %.4f deg, cyclic sin %.4f deg, CT %.7f\n",
                  c.rotors[i].geometry.name.c_str(), s.controls.collective_rad * deg,
                  s.controls.cyclic_cos_rad * deg, s.controls.cyclic_sin_rad * deg, s.CT);
    }
    std::printf("trim %s\n", outcome.result.converged ? "converged" : "NOT converged");
    return outcome.result.converged ? 0 : 1;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
