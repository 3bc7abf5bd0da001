// The convergence measures (coupler/convergence.hpp), in particular the airload measure's noise
// floor: a tolerance below noise_factor x the CFD's relative standard error becomes that floor,
// a tolerance above it means what it says, and an unknown noise changes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coupler/convergence.hpp"

namespace rotorcouple::coupler {
namespace {

// Norms for a relative residual `residual` and a relative noise `noise` (|c_CFD| = 2).
CycleMeasurements airloads(double residual, double noise) {
  CycleMeasurements m;
  m.airload_cfd_norm = 2.0;
  m.airload_residual_norm = 2.0 * residual;
  m.airload_noise_norm = 2.0 * noise;
  return m;
}

TEST(CouplerAirloadMeasure, ToleranceBelowTheNoiseBecomesTheNoiseFloor) {
  // Tolerance 5e-3, noise 1e-2, k = 2: the residual is compared with 2e-2.
  const RelativeAirloadMeasure measure(5e-3, 2.0);
  const MeasureResult met = measure.measure(airloads(1.5e-2, 1e-2));
  EXPECT_TRUE(met.met);
  EXPECT_TRUE(met.noise_limited);
  EXPECT_DOUBLE_EQ(met.tolerance, 2e-2);
  EXPECT_DOUBLE_EQ(met.tolerance_requested, 5e-3);
  EXPECT_DOUBLE_EQ(met.noise, 1e-2);
  EXPECT_DOUBLE_EQ(met.value, 1.5e-2);
  // Above the floor it is still not met: the floor loosens the tolerance, it does not waive it.
  const MeasureResult not_met = measure.measure(airloads(2.5e-2, 1e-2));
  EXPECT_FALSE(not_met.met);
  EXPECT_TRUE(not_met.noise_limited);
}

TEST(CouplerAirloadMeasure, ToleranceAboveTheNoiseMeansWhatItSays) {
  // Noise 1e-3 (floor 2e-3) below the tolerance 5e-3: the tolerance is unchanged both ways.
  const RelativeAirloadMeasure measure(5e-3, 2.0);
  const MeasureResult met = measure.measure(airloads(4.9e-3, 1e-3));
  EXPECT_TRUE(met.met);
  EXPECT_FALSE(met.noise_limited);
  EXPECT_DOUBLE_EQ(met.tolerance, 5e-3);
  EXPECT_DOUBLE_EQ(met.noise, 1e-3);
  const MeasureResult not_met = measure.measure(airloads(5.1e-3, 1e-3));
  EXPECT_FALSE(not_met.met);
  EXPECT_FALSE(not_met.noise_limited);
  // A larger noise factor moves the floor: k = 6 gives 6e-3 > 5e-3.
  const MeasureResult k6 = RelativeAirloadMeasure(5e-3, 6.0).measure(airloads(5.5e-3, 1e-3));
  EXPECT_TRUE(k6.met);
  EXPECT_TRUE(k6.noise_limited);
  EXPECT_DOUBLE_EQ(k6.tolerance, 6e-3);
}

TEST(CouplerAirloadMeasure, UnknownNoiseLeavesTheToleranceAlone) {
  const RelativeAirloadMeasure measure(5e-3, 2.0);
  const MeasureResult r = measure.measure(airloads(6e-3, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(r.met);
  EXPECT_FALSE(r.noise_limited);
  EXPECT_TRUE(std::isnan(r.noise));
  EXPECT_DOUBLE_EQ(r.tolerance, 5e-3);
  // A steady CFD reports zero noise: the same.
  const MeasureResult steady = measure.measure(airloads(4e-3, 0.0));
  EXPECT_TRUE(steady.met);
  EXPECT_FALSE(steady.noise_limited);
  EXPECT_DOUBLE_EQ(steady.noise, 0.0);
}

TEST(CouplerConvergenceCriteria, TheCasesNoiseFactorReachesTheAirloadMeasure) {
  CouplingSettings s;
  s.controls_tolerance_rad = 1e-4;
  s.airload_relative_tolerance = 1e-3;
  s.noise_factor = 3.0;
  const ConvergenceCriteria criteria(s);
  CycleMeasurements m = airloads(2.5e-3, 1e-3);  // floor 3e-3
  m.has_previous_controls = true;
  m.max_control_change_rad = 5e-5;
  const ConvergenceVerdict v = criteria.check(m);
  ASSERT_EQ(v.measures.size(), 2u);
  EXPECT_TRUE(v.converged);
  EXPECT_DOUBLE_EQ(v.measures[1].tolerance, 3e-3);
  // The controls measure still has to be met in the same cycle.
  m.max_control_change_rad = 2e-4;
  EXPECT_FALSE(criteria.check(m).converged);
}

}  // namespace
}  // namespace rotorcouple::coupler
