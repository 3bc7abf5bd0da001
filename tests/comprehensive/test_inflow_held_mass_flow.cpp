// Mass-flow parameters and wake skew held over a window of steps (InflowModel::hold_mass_flow,
// docs/comprehensive.md §5) on the Peters-He model in forward flight, where both V and X depend
// on the mean inflow.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solvers/comprehensive/inflow_peters_he.hpp"
#include "tests/comprehensive/inflow_test_loads.hpp"

namespace rotorcouple::comprehensive {
namespace {

using inflow_testing::max_difference;
using inflow_testing::midpoint_stations;
using inflow_testing::Stations;

// Four blades at t + b pi/2 with dC_T/dr = s(t) r^2, s(t) = 0.008 (1 + 0.4 sin 2t): a thrust that
// changes by 40 % within a revolution, so that the mean inflow (and with it V and X) moves.
struct HeldFlowLoads {
  std::vector<double> azimuth_rad, thrust_per_span;
};

HeldFlowLoads held_flow_loads(const Stations& s, double t) {
  HeldFlowLoads l;
  const double scale = 0.008 * (1.0 + 0.4 * std::sin(2.0 * t));
  for (int b = 0; b < 4; ++b) {
    l.azimuth_rad.push_back(t + 0.5 * std::numbers::pi * b);
    for (const double r : s.r)
      l.thrust_per_span.push_back(scale * r * r);
  }
  return l;
}

PetersHeInflow forward_flight_model(const Stations& s) {
  PetersHeInflow model;  // 4 harmonics x 4 radial functions
  model.set_stations(s.r, s.dr);
  model.set_operating_condition({0.2, 0.02});
  const HeldFlowLoads start = held_flow_loads(s, 0.0);
  model.solve_steady({start.azimuth_rad, start.thrust_per_span, 1.0});
  return model;
}

// Marches over `span` in steps h with the blades turning and the loads interpolated in time
// (BladeLoads::rotating with end loads); window > 1 holds the mass flow over windows of that many
// steps, 1 takes each step's own midpoint.
std::vector<double> march_with_window(PetersHeInflow& model, const Stations& s, double span,
                                      int steps, int window) {
  const double h = span / steps;
  for (int k = 0; k < steps; ++k) {
    const HeldFlowLoads start = held_flow_loads(s, k * h);
    const HeldFlowLoads end = held_flow_loads(s, (k + 1) * h);
    if (window > 1 && k % window == 0)
      model.hold_mass_flow(window * h, {start.azimuth_rad, start.thrust_per_span, 1.0, true});
    model.advance(h, {start.azimuth_rad, start.thrust_per_span, 1.0, true, end.thrust_per_span});
  }
  return model.state();
}

// One 5 deg step of the forward-flight model from its steady start, with the loads of t = 0 (the
// members refer to one another: use it in place).
struct HeldFlowStep {
  Stations s = midpoint_stations(30);
  PetersHeInflow model = forward_flight_model(s);
  std::vector<double> y0 = model.state();
  double h = 5.0 * std::numbers::pi / 180.0;
  HeldFlowLoads start = held_flow_loads(s, 0.0);
  BladeLoads loads{start.azimuth_rad, start.thrust_per_span, 1.0, true};
};

// A window of one step predicts the same midpoint mass flow as the step itself (implicit Euler
// over half the step with the start loads turned to the midpoint), so the held advance is the
// plain one; only the stages' solves differ (explicit inverse instead of LU substitutions):
// rounding, 1e-12 of the state change.
TEST(InflowHeldMassFlow, OneStepWindowIsTheStepsOwnMidpoint) {
  HeldFlowStep c;

  c.model.advance(c.h, c.loads);
  const std::vector<double> plain = c.model.state();
  c.model.set_state(c.y0);
  c.model.hold_mass_flow(c.h, c.loads);
  c.model.advance(c.h, c.loads);
  const std::vector<double> held = c.model.state();
  const double change = max_difference(plain, c.y0);
  ASSERT_GT(change, 0.0);
  EXPECT_LE(max_difference(held, plain), 1e-12 * change);

  // Released: the plain step again, bit for bit.
  c.model.set_state(c.y0);
  c.model.release_mass_flow();
  c.model.advance(c.h, c.loads);
  EXPECT_EQ(c.model.state(), plain);
}

// Holding V and X at each window's predicted midpoint is second order in the window length H:
// over a fixed 60 deg span, windows of 4 steps differ from the per-step scheme at the same step by
// C H^2, so halving the step (and with it H) divides the difference by 4 (asserted > 3: the
// next-order terms at these H, 20 and 10 deg, are a few per cent; measured 4.01). The difference
// is also small against the state's change over the span (2.7e-4 of it at H = 10 deg).
TEST(InflowHeldMassFlow, WindowIsSecondOrderInItsLength) {
  const Stations s = midpoint_stations(30);
  const double span = std::numbers::pi / 3.0;
  const std::vector<double> y0 = forward_flight_model(s).state();
  std::vector<double> difference;
  double change = 0.0;
  for (const int steps : {12, 24}) {
    PetersHeInflow per_step = forward_flight_model(s);
    PetersHeInflow windowed = forward_flight_model(s);
    const std::vector<double> reference = march_with_window(per_step, s, span, steps, 1);
    const std::vector<double> held = march_with_window(windowed, s, span, steps, 4);
    difference.push_back(max_difference(held, reference));
    change = max_difference(reference, y0);
  }
  ASSERT_GT(difference[1], 0.0);
  EXPECT_GT(difference[0] / difference[1], 3.0) << difference[0] << " " << difference[1];
  EXPECT_LT(difference[1], 5e-4 * change) << difference[1] << " of " << change;
}

// The held mass flow ends with a change of operating condition (the held V and X belong to the
// old one) and with reset(); a bad window is rejected with the argument named.
TEST(InflowHeldMassFlow, EndsWithTheOperatingConditionAndRejectsABadWindow) {
  HeldFlowStep c;

  c.model.set_operating_condition({0.25, 0.02});
  c.model.advance(c.h, c.loads);
  const std::vector<double> plain = c.model.state();
  c.model.set_operating_condition({0.2, 0.02});
  c.model.set_state(c.y0);
  c.model.hold_mass_flow(12.0 * c.h, c.loads);
  c.model.set_operating_condition({0.25, 0.02});
  c.model.advance(c.h, c.loads);
  EXPECT_EQ(c.model.state(), plain);

  EXPECT_THROW(c.model.hold_mass_flow(0.0, c.loads), InflowInputError);
  EXPECT_THROW(c.model.hold_mass_flow(std::nan(""), c.loads), InflowInputError);
}

}  // namespace
}  // namespace rotorcouple::comprehensive
