// Non-reflecting outflow at oblique incidence (issue 5: "a pressure pulse leaving through the
// outflow boundary reflects less than 5 % of its amplitude"). The unit test in
// tests/lbm/test_boundaries.cpp checks a plane wave at normal incidence (0.6 % with an 8-cell
// sponge of strength 0.5). Here a cylindrical pulse (a box of 64 x 64 cells, one cell deep and
// periodic in z) meets the sponge + zero-gradient outflow faces at every angle of incidence: 0 deg
// in front of a face centre, 45 deg toward a corner, and once more while a mean flow carries it
// out of the box, as the rotor wake leaves the LBM box.
//
// How the reflection is measured: the same pulse runs in the test box and in a reference box
// three times as wide, whose faces are so far away that nothing they return reaches the probes
// within the measuring window. Inside the window the two runs differ only by what the test box's
// faces sent back, so at a probe
//   reflected = max_t |rho_test(t) - rho_reference(t)|,  incident = max_t |rho_reference(t) - 1|.
// That separates the reflected wave from the incident one even where both overlap in time
// (oblique incidence near a corner), which a single run cannot do. The probes sit two cells in
// front of the sponges, where the reflection is largest (it has not spread yet).
//
// Measured with this method (tau = 0.51, pulse sigma = 2.5 cells, reflected / incident):
//   sponge 8 cells, strength 0.5 (the default until 2026-12): face 6.2 %, corner 13.7 %;
//     with U = 0.08: downstream 4.4 %, upstream 9.2 %, corner 12.2 %
//   sponge 8 cells, strength 0.2: face 6.8 %, corner 11.4 %; U = 0.08: 6.5, 7.6, 10.3 %
//   sponge 12 cells, strength 0.2: face 3.1 %, corner 4.9 %; U = 0.08: 2.8, 4.0, 4.8 %
//   sponge 16 cells, strength 0.2 (SpongeLayer defaults): face 3.3 %, corner 4.3 %;
//     with U = 0.08: downstream 2.9 %, upstream 4.0 %, corner 4.0 %
//   sponge 16 cells, strength 0.3: face 3.5 %, corner 5.2 %
//   sponge 24 cells, strength 0.1 (96-cell box): face 2.0 %, corner 2.3 %
// The 8-cell layer meets 5 % for plane waves at normal incidence only; oblique waves (the corners
// of a rotor's box) need about 16 cells at strength 0.2, which are the defaults of SpongeLayer
// (and of the actuator-disk boxes); this test asserts the defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "solvers/lbm/solver.hpp"

namespace lbm = rotorcouple::lbm;
namespace q = rotorcouple::lbm::d3q19;

namespace {

constexpr int kBox = 64;                                     // test box, cells per side (x, y)
constexpr int kSponge = lbm::SpongeLayer{}.thickness_cells;  // default thickness (16 cells)
constexpr double kAmplitude = 1e-3;
constexpr double kSigma = 2.5;  // Gaussian width of the pulse, cells

// A box of n x n x 1 cells with outflow and sponge on the four x and y faces (z periodic) and the
// Gaussian density pulse at (centre, centre) in a uniform flow U along x.
std::unique_ptr<lbm::Solver> pulse_box(int n, double centre, double U) {
  lbm::SolverConfig c;
  c.size = {n, n, 1};
  c.relaxation_time = 0.51;  // the low viscosity of a rotor wake: the pulse is hardly damped
  c.threads = 1;
  for (int f = 0; f < 4; ++f) {
    c.faces[static_cast<std::size_t>(f)] = {lbm::BoundaryType::Outflow, {}};
    lbm::SpongeLayer layer;  // default thickness and strength
    layer.face = static_cast<lbm::Face>(f);
    layer.velocity = {U, 0.0, 0.0};
    c.sponges.push_back(layer);
  }
  auto s = lbm::Solver::create(c);
  s->initialize([&](const lbm::CellIndex& x) {
    const double dx = x[0] - centre, dy = x[1] - centre;
    return lbm::FlowSample{
        1.0 + kAmplitude * std::exp(-(dx * dx + dy * dy) / (2 * kSigma * kSigma)), {U, 0.0, 0.0}};
  });
  return s;
}

struct Reflection {
  double incident = 0.0;   // largest |rho - 1| of the reference run at the probe
  double reflected = 0.0;  // largest |rho_test - rho_reference| at the probe
};

// Runs the pulse in the test box and in the reference box (test-box cell (i, j) is reference
// cell (i + kBox, j + kBox)) and returns the reflection at each probe.
std::vector<Reflection> measure(double U, const std::vector<lbm::CellIndex>& probes) {
  const double centre = (kBox - 1) / 2.0;
  auto test = pulse_box(kBox, centre, U);
  auto reference = pulse_box(3 * kBox, centre + kBox, U);
  // Window: out to the farthest corner and back at the sound speed against the flow, with 10 %
  // margin (1.1 sqrt(2) n/(c_s - U)). The reference box's faces are 1.5 n from the source and
  // every probe lies within 0.5 n of it, so anything those faces return travels at least
  // 1.5 n + 1.0 n before it reaches a probe: 2.5 n/(c_s + U) steps, later than the window ends.
  const double cs = std::sqrt(q::kCs2);
  const int steps = static_cast<int>(1.1 * std::sqrt(2.0) * kBox / (cs - U));
  EXPECT_LT(steps, 2.5 * kBox / (cs + U));
  std::vector<Reflection> out(probes.size());
  for (int t = 1; t <= steps; ++t) {
    test->step();
    reference->step();
    for (std::size_t p = 0; p < probes.size(); ++p) {
      const lbm::CellIndex& x = probes[p];
      const double rho_test = test->cell_state(x).density;
      const double rho_ref = reference->cell_state({x[0] + kBox, x[1] + kBox, 0}).density;
      out[p].incident = std::max(out[p].incident, std::abs(rho_ref - 1.0));
      out[p].reflected = std::max(out[p].reflected, std::abs(rho_test - rho_ref));
    }
  }
  return out;
}

void expect_small(double U, const std::vector<lbm::CellIndex>& probes,
                  const std::vector<const char*>& names) {
  const std::vector<Reflection> r = measure(U, probes);
  for (std::size_t p = 0; p < probes.size(); ++p) {
    std::cout << "cylindrical pulse, U = " << U << ", probe " << names[p] << ": incident "
              << r[p].incident << ", reflected " << r[p].reflected << ", ratio "
              << r[p].reflected / r[p].incident << "\n";
    // A cylindrical wave weakens as 1/sqrt(distance): each reflection is measured against the
    // incident amplitude at its own probe. Issue requirement: < 5 %.
    EXPECT_GT(r[p].incident, 0.0) << names[p];
    EXPECT_LT(r[p].reflected / r[p].incident, 0.05) << names[p];
  }
}

constexpr int kInner = kSponge + 2;      // two cells in front of the sponge
constexpr int kFar = kBox - 1 - kInner;  // the same at the far faces
constexpr int kMid = kBox / 2;

}  // namespace

TEST(LbmOutflowReflection, CylindricalPulseLeavesThroughSpongeFacesAtAllAnglesOfIncidence) {
  expect_small(0.0, {{kFar, kMid, 0}, {kFar, kFar, 0}, {kMid, kMid, 0}},
               {"in front of a face", "toward a corner (45 deg)", "at the centre"});
}

TEST(LbmOutflowReflection, PulseCarriedOutByAMeanFlowLeavesWithoutReflection) {
  // U = 0.08 (a rotor wake leaving the box at about 2 v_h maps to 0.05-0.1 in lattice units);
  // the sponges relax toward that stream, so the stream passes and only the pulse is absorbed.
  expect_small(0.08, {{kFar, kMid, 0}, {kInner, kMid, 0}, {kFar, kFar, 0}},
               {"downstream face", "upstream face", "downstream corner"});
}
