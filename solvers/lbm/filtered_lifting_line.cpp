#include "solvers/lbm/filtered_lifting_line.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rotorcouple::lbm {

std::vector<double> filtered_induced_velocity(std::span<const double> station_m,
                                              std::span<const double> boundary_m,
                                              std::span<const double> circulation_m2_s,
                                              std::span<const double> core_width_m) {
  const std::size_t n = circulation_m2_s.size();
  if (boundary_m.size() != n + 1 || core_width_m.size() != station_m.size())
    throw std::invalid_argument(
        "filtered_induced_velocity: " + std::to_string(n) + " elements need " +
        std::to_string(n + 1) + " boundaries (got " + std::to_string(boundary_m.size()) +
        ") and one core width per station (got " + std::to_string(core_width_m.size()) + " for " +
        std::to_string(station_m.size()) + " stations)");
  // The trailed vortices: the jump in circulation at each boundary (eq 5.4-5.5).
  std::vector<double> gamma(n + 1);
  for (std::size_t k = 0; k <= n; ++k)
    gamma[k] = (k < n ? circulation_m2_s[k] : 0.0) - (k > 0 ? circulation_m2_s[k - 1] : 0.0);
  std::vector<double> u(station_m.size(), 0.0);
  for (std::size_t i = 0; i < station_m.size(); ++i) {
    const double eps = core_width_m[i];
    if (!(eps > 0.0))
      throw std::invalid_argument("filtered_induced_velocity: core width " + std::to_string(eps) +
                                  " m at station " + std::to_string(i) + " (expected > 0)");
    double sum = 0.0;
    for (std::size_t k = 0; k <= n; ++k) {
      const double d = station_m[i] - boundary_m[k];
      // (1 - e^(-d²/ε²)) / d -> d / ε² as d -> 0: the filtered vortex has no singularity.
      const double core = d == 0.0 ? 0.0 : -std::expm1(-d * d / (eps * eps)) / d;
      sum += gamma[k] * core;
    }
    u[i] = -sum / (4.0 * std::numbers::pi);
  }
  return u;
}

std::vector<double> filtered_lifting_line_correction(std::span<const double> station_m,
                                                     std::span<const double> boundary_m,
                                                     std::span<const double> circulation_m2_s,
                                                     std::span<const double> optimal_width_m,
                                                     double les_width_m) {
  const std::vector<double> les_width(station_m.size(), les_width_m);
  std::vector<double> u =
      filtered_induced_velocity(station_m, boundary_m, circulation_m2_s, optimal_width_m);
  const std::vector<double> les =
      filtered_induced_velocity(station_m, boundary_m, circulation_m2_s, les_width);
  for (std::size_t i = 0; i < u.size(); ++i)
    u[i] -= les[i];
  return u;
}

}  // namespace rotorcouple::lbm
