#pragma once
// Shared fixtures of the inflow-model tests: radial stations and blade-load lines in the form
// InflowModel takes (solvers/comprehensive/inflow_model.hpp).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "solvers/comprehensive/inflow_model.hpp"

namespace rotorcouple::comprehensive::inflow_testing {

// Element midpoints r and widths dr on [0, 1].
struct Stations {
  std::vector<double> r, dr;
};

// n equal midpoint elements on [0, 1]: the midpoint rule integrates r exactly.
inline Stations midpoint_stations(int n) {
  Stations s;
  for (int i = 0; i < n; ++i) {
    s.r.push_back((i + 0.5) / n);
    s.dr.push_back(1.0 / n);
  }
  return s;
}

// Section thrust dC_T/dr per blade, f, on lines at azimuths psi, each standing for `weight`
// blades (N_b/N_psi for a revolution average).
struct Loads {
  std::vector<double> psi, f;
  double weight = 1.0;
  BladeLoads view() const { return {psi, f, weight}; }
};

// Largest |a_i - b_i| of two state vectors of the same length.
inline double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

// Gauss–Legendre nodes and weights on [-1, 1] (Newton on P_n; Golub–Welsch not needed here).
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1.0, p2 = 0.0;
      for (int j = 0; j < n; ++j) {
        const double p3 = p2;
        p2 = p1;
        p1 = ((2.0 * j + 1.0) * z * p2 - j * p3) / (j + 1.0);
      }
      dp = n * (z * p1 - p2) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

}  // namespace rotorcouple::comprehensive::inflow_testing
