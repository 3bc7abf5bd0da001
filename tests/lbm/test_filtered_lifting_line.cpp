// The filtered lifting line (solvers/lbm/filtered_lifting_line.hpp) against closed-form
// lifting-line results: Prandtl's uniform downwash of an elliptic loading, the horseshoe vortex
// of a uniform one, and the limits of the Gaussian core.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "solvers/lbm/filtered_lifting_line.hpp"

namespace rotorcouple::lbm {
namespace {

// A wing of span 2 (s from -1 to 1) cut into n equal elements: stations at the element centres.
struct Wing {
  std::vector<double> station, boundary;
};
Wing uniform_wing(std::size_t n) {
  Wing w;
  for (std::size_t k = 0; k <= n; ++k)
    w.boundary.push_back(-1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(n));
  for (std::size_t k = 0; k < n; ++k)
    w.station.push_back(0.5 * (w.boundary[k] + w.boundary[k + 1]));
  return w;
}

TEST(FilteredLiftingLine, EllipticLoadingGivesPrandtlsUniformDownwash) {
  // Γ = Γ0 sqrt(1 - s²) on a span b = 2: w = -Γ0 / (2 b) everywhere (Prandtl). Element
  // mean circulation, a core a quarter of the element width (at the nearest boundary the
  // Gaussian has fallen to e^-4 and the two neighbours' errors cancel): within 0.5 % of the
  // exact value inboard of |s| = 0.9, where the discrete sheet's end effects stay below that
  // (measured 0.04 %).
  const std::size_t n = 800;
  const Wing w = uniform_wing(n);
  const double gamma0 = 3.0;
  std::vector<double> circulation;
  for (std::size_t k = 0; k < n; ++k) {
    // The element's mean of Γ0 sqrt(1 - s²): the area of the circle segment over its width.
    auto area = [](double s) { return 0.5 * (s * std::sqrt(1.0 - s * s) + std::asin(s)); };
    circulation.push_back(gamma0 * (area(w.boundary[k + 1]) - area(w.boundary[k])) /
                          (w.boundary[k + 1] - w.boundary[k]));
  }
  const std::vector<double> core(n, 0.25 * 2.0 / n);
  const std::vector<double> u = filtered_induced_velocity(w.station, w.boundary, circulation, core);
  const double exact = -gamma0 / 4.0;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(w.station[i]) < 0.9) worst = std::max(worst, std::abs(u[i] / exact - 1.0));
  EXPECT_LT(worst, 5e-3);
}

TEST(FilteredLiftingLine, UniformLoadingIsAHorseshoeVortexWithGaussianCores) {
  // One element of circulation Γ between -1 and 1: two semi-infinite vortices, each inducing
  // -Γ / (4π d) (1 - exp(-d²/ε²)) at distance d, exactly (one term each, no discretisation).
  const double gamma = 2.0, eps = 0.3;
  const std::vector<double> station{0.0, 0.5, 0.95, 1.0};
  const std::vector<double> boundary{-1.0, 1.0};
  const std::vector<double> circulation{gamma};
  const std::vector<double> core(station.size(), eps);
  const std::vector<double> u = filtered_induced_velocity(station, boundary, circulation, core);
  for (std::size_t i = 0; i < station.size(); ++i) {
    auto vortex = [&](double d) {
      return d == 0.0 ? 0.0 : (1.0 - std::exp(-d * d / (eps * eps))) / d;
    };
    const double expected =
        -gamma / (4.0 * std::numbers::pi) * (vortex(station[i] + 1.0) - vortex(station[i] - 1.0));
    EXPECT_NEAR(u[i], expected, 1e-14) << i;
  }
  // Downwash inboard; at the tip vortex itself the filtered core induces nothing of its own.
  EXPECT_LT(u[0], 0.0);
  EXPECT_NEAR(u[3], -gamma / (4.0 * std::numbers::pi) * (1.0 - std::exp(-4.0 / (eps * eps))) / 2.0,
              1e-14);
}

TEST(FilteredLiftingLine, TheCorrectionIsTheOptimalMinusTheLatticeDownwash) {
  const Wing w = uniform_wing(200);
  std::vector<double> circulation;
  for (double s : w.station)
    circulation.push_back(1.0 - s * s);
  const std::vector<double> same(w.station.size(), 0.1);
  const std::vector<double> optimal(w.station.size(), 0.02);
  // Same cores: nothing to correct, exactly.
  for (double du : filtered_lifting_line_correction(w.station, w.boundary, circulation, same, 0.1))
    EXPECT_EQ(du, 0.0);
  // A lattice core far wider than the wing induces almost nothing: expanding the core,
  // u_les = -(1/(4π ε²)) Σ γ_k (s - b_k) = -∫Γ ds / (4π ε²) = -1.06e-5 for ∫Γ = 4/3, ε = 100. The
  // correction is then the optimal line's own downwash to that.
  const std::vector<double> du =
      filtered_lifting_line_correction(w.station, w.boundary, circulation, optimal, 100.0);
  const std::vector<double> u_opt =
      filtered_induced_velocity(w.station, w.boundary, circulation, optimal);
  for (std::size_t i = 0; i < du.size(); ++i)
    EXPECT_NEAR(du[i] - u_opt[i], 4.0 / 3.0 / (4.0 * std::numbers::pi * 1e4), 1e-8) << i;
  // An elliptic loading seen through a wide lattice core (0.2 of the half-span): the core hides
  // most of the tip vortices' downwash, so the correction adds downwash, most of it near the
  // tips (measured: -0.026 at the centre, -0.205 at s = 0.9; the last element, within one
  // optimal core of the tip, sits outboard of most of the trailed vorticity and sees upwash).
  std::vector<double> elliptic;
  for (double s : w.station)
    elliptic.push_back(std::sqrt(1.0 - s * s));
  const std::vector<double> du_elliptic =
      filtered_lifting_line_correction(w.station, w.boundary, elliptic, optimal, 0.2);
  const std::size_t centre = 100, near_tip = 189;  // s = 0.005 and s = 0.895
  EXPECT_LT(du_elliptic[centre], 0.0);
  EXPECT_LT(du_elliptic[near_tip], 5.0 * du_elliptic[centre]);
  EXPECT_NEAR(du_elliptic[near_tip], du_elliptic[w.station.size() - 1 - near_tip], 1e-14);
}

TEST(FilteredLiftingLine, MismatchedSizesAndBadCoresThrow) {
  const std::vector<double> station{0.0}, boundary{-1.0, 1.0}, circulation{1.0};
  EXPECT_THROW(filtered_induced_velocity(station, std::vector<double>{-1.0}, circulation,
                                         std::vector<double>{0.1}),
               std::invalid_argument);
  EXPECT_THROW(filtered_induced_velocity(station, boundary, circulation, std::vector<double>{0.0}),
               std::invalid_argument);
  EXPECT_THROW(filtered_induced_velocity(station, boundary, circulation, std::vector<double>{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rotorcouple::lbm
