// Dynamic inflow forced by blades that turn during the step (BladeLoads::rotating) and the
// corrector pass that reuses the predictor's step (InflowModel::advance_corrector), on the
// Peters-He model with the blade-passage harmonics of a two-bladed rotor (docs/comprehensive.md
// §5).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solvers/comprehensive/inflow_peters_he.hpp"
#include "solvers/comprehensive/inflow_pitt_peters.hpp"
#include "tests/comprehensive/inflow_test_loads.hpp"

namespace rotorcouple::comprehensive {
namespace {

using inflow_testing::max_difference;
using inflow_testing::midpoint_stations;
using inflow_testing::Stations;

using std::numbers::pi;

// Two blades at psi and psi + pi with dC_T/dr = c r^2 (untwisted blade, constant c_l).
std::vector<double> blade_loads(const Stations& s, double scale) {
  std::vector<double> f;
  for (int b = 0; b < 2; ++b) {
    for (const double r : s.r)
      f.push_back(scale * r * r);
  }
  return f;
}

PetersHeInflow hovering_model(const Stations& s, const std::vector<double>& f) {
  InflowOptions o;
  o.max_harmonic = 8;
  o.radial_functions = 3;
  PetersHeInflow model(o);
  model.set_stations(s.r, s.dr);
  model.set_operating_condition({0.0, 0.0});
  const std::vector<double> psi = {0.0, pi};
  model.solve_steady({psi, f, 1.0});  // a realistic mean inflow (V > 0) to start from
  return model;
}

// Over one 5 deg step the m = 8 forcing turns by 40 deg. The rotating-load advance must match the
// limit of many short advances with the blades held at each sub-interval's midpoint (the exact
// forcing as the sub-intervals shrink), with the loads interpolated linearly in time from the
// start to the end values; holding the blades at the start azimuths for the whole step must not.
// Tolerances: the reference (400 sub-intervals) is converged to ~1e-9 of the state change; the
// rotating advance is second order: its error is 3e-3 of the state change over the step, the held
// advance's (which lags the harmonic by m h/2) 0.15, 54 times larger.
TEST(InflowRotatingLoads, RotatingAdvanceIsTheLimitOfShortHeldAdvances) {
  const Stations s = midpoint_stations(30);
  const std::vector<double> f_start = blade_loads(s, 0.010);
  const std::vector<double> f_end = blade_loads(s, 0.011);
  PetersHeInflow model = hovering_model(s, f_start);
  const std::vector<double> y0 = model.state();
  const double psi0 = 0.3, h = 5.0 * pi / 180.0;

  std::vector<double> psi = {psi0, psi0 + pi};
  model.advance(h, {psi, f_start, 1.0, true, f_end});
  const std::vector<double> rotating = model.state();

  model.set_state(y0);
  model.advance(h, {psi, f_start, 1.0});  // trapezoidal-free, held at the start
  const std::vector<double> held = model.state();

  model.set_state(y0);
  constexpr int sub = 400;
  std::vector<double> f(f_start.size());
  for (int k = 0; k < sub; ++k) {
    const double t = (k + 0.5) / sub;
    for (std::size_t i = 0; i < f.size(); ++i)
      f[i] = (1.0 - t) * f_start[i] + t * f_end[i];
    psi = {psi0 + t * h, psi0 + t * h + pi};
    model.advance(h / sub, {psi, f, 1.0});
  }
  const std::vector<double> reference = model.state();

  const double change = max_difference(reference, y0);
  const double rotating_error = max_difference(rotating, reference);
  const double held_error = max_difference(held, reference);
  EXPECT_LT(rotating_error, 1e-2 * change) << rotating_error << " of " << change;
  EXPECT_GT(held_error, 10.0 * rotating_error) << held_error << " vs " << rotating_error;
}

// One 5 deg step of the hovering model from its steady start: two blades at 0.1 and 0.1 + pi,
// the loads at the start and (1 % higher) at the end of the step.
struct HoverStep {
  Stations s = midpoint_stations(30);
  std::vector<double> f_start = blade_loads(s, 0.010);
  std::vector<double> f_end = blade_loads(s, 0.0101);
  PetersHeInflow model = hovering_model(s, f_start);
  std::vector<double> y0 = model.state();
  double h = 5.0 * pi / 180.0;
  std::vector<double> psi = {0.1, 0.1 + pi};
};

// The state after a predictor step over the lines at predictor_psi and then, from the same start
// y0, the corrector step over the lines at corrector_psi with the end loads f_end.
std::vector<double> corrected(PetersHeInflow& model, const std::vector<double>& y0, double h,
                              const std::vector<double>& predictor_psi,
                              const std::vector<double>& corrector_psi,
                              const std::vector<double>& f_start,
                              const std::vector<double>& f_end) {
  model.set_state(y0);
  model.advance(h, {predictor_psi, f_start, 1.0, true});
  model.set_state(y0);
  model.advance_corrector(h, {corrector_psi, f_start, 1.0, true, f_end});
  return model.state();
}

// The corrector pass repeats the last step from the same start: with the predictor's loads it
// reproduces that step exactly (same factors, same forces); with other loads it differs from a
// fresh advance only through the mass flow predicted at the midpoint (second order in the loads'
// difference); from another state it is a fresh advance.
TEST(InflowRotatingLoads, CorrectorReusesThePredictorStep) {
  HoverStep c;

  c.model.advance(c.h, {c.psi, c.f_start, 1.0, true});
  const std::vector<double> predictor = c.model.state();
  c.model.set_state(c.y0);
  c.model.advance_corrector(c.h, {c.psi, c.f_start, 1.0, true});
  EXPECT_EQ(c.model.state(), predictor);

  c.model.set_state(c.y0);
  c.model.advance(c.h, {c.psi, c.f_start, 1.0, true, c.f_end});
  const std::vector<double> fresh = c.model.state();
  const std::vector<double> reused =
      corrected(c.model, c.y0, c.h, c.psi, c.psi, c.f_start, c.f_end);
  const double change = max_difference(fresh, c.y0);
  EXPECT_LT(max_difference(reused, fresh), 1e-4 * change);

  // Not from the predictor's start state: a fresh advance.
  std::vector<double> other = c.y0;
  other[0] *= 1.01;
  c.model.set_state(other);
  c.model.advance(c.h, {c.psi, c.f_end, 1.0, true});
  const std::vector<double> fresh_other = c.model.state();
  c.model.set_state(c.y0);
  c.model.advance(c.h, {c.psi, c.f_start, 1.0, true});
  c.model.set_state(other);
  c.model.advance_corrector(c.h, {c.psi, c.f_end, 1.0, true});
  EXPECT_EQ(c.model.state(), fresh_other);
}

// The corrector reuses the predictor's azimuth factors (cos, sin m psi of the lines at the stage
// times) only for lines that start where the predictor's did. A corrector whose lines start 0.4 rad
// further on must give what it gives after a predictor at those azimuths: in hover (X = 0) the
// influence matrix couples no harmonics, so both predictors find the same midpoint mass flow from
// the same m = 0 forcing and the two correctors differ only if stale factors were used (the
// m = 8 forcing turns by 3.2 rad between the two azimuths). Tolerance: rounding of the state
// change (the same arithmetic on the same values).
TEST(InflowRotatingLoads, CorrectorReusesAzimuthFactorsOnlyForTheSameLines) {
  HoverStep c;
  const std::vector<double> turned = {0.5, 0.5 + pi};

  const std::vector<double> same_lines =
      corrected(c.model, c.y0, c.h, turned, turned, c.f_start, c.f_end);
  const std::vector<double> other_lines =
      corrected(c.model, c.y0, c.h, c.psi, turned, c.f_start, c.f_end);
  const std::vector<double> at_psi =
      corrected(c.model, c.y0, c.h, c.psi, c.psi, c.f_start, c.f_end);

  const double change = max_difference(same_lines, c.y0);
  EXPECT_LT(max_difference(other_lines, same_lines), 1e-13 * change);
  // The azimuths matter: the m = 8 states of the two correctors differ at the level of the step.
  EXPECT_GT(max_difference(at_psi, same_lines), 1e-3 * change);
}

// The rotating forcing equals compute_forces for the lines at the shifted azimuths: a rotating
// advance of a Pitt-Peters model over a step whose length is below the substep equals a held
// advance when the loads are azimuth independent in their effect (one blade at psi and one at
// psi + pi carry no first harmonic), i.e. the projection split keeps the thrust forcing.
TEST(InflowRotatingLoads, PittPetersThrustForcingIsUnchangedByRotation) {
  const Stations s = midpoint_stations(20);
  const std::vector<double> f = blade_loads(s, 0.01);
  PittPetersInflow model(PittPetersInflow::Dynamics::dynamic);
  model.set_stations(s.r, s.dr);
  model.set_operating_condition({0.0, 0.0});
  const std::vector<double> psi = {0.2, 0.2 + pi};
  model.solve_steady({psi, f, 1.0});
  const std::vector<double> y0 = model.state();
  model.advance(0.05, {psi, f, 1.0});
  const std::vector<double> held = model.state();
  model.set_state(y0);
  model.advance(0.05, {psi, f, 1.0, true});
  const std::vector<double> rotating = model.state();
  EXPECT_NEAR(rotating[0], held[0], 1e-14);
  EXPECT_NEAR(rotating[1], 0.0, 1e-14);
  EXPECT_NEAR(rotating[2], 0.0, 1e-14);
}

}  // namespace
}  // namespace rotorcouple::comprehensive
