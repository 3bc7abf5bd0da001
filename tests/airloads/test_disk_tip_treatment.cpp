// Closed-form parts of the disk tip treatment (airloads/disk_tip_treatment.hpp): the annulus
// momentum balance that gives the blade's own induced velocity, the edge response and the names.
#include <gtest/gtest.h>

#include <cmath>

#include "airloads/disk_tip_treatment.hpp"
#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {
namespace {

constexpr double rho = 1.225;

// Relative tolerance 1e-10: the Newton-bisection iteration stops at 1e-12 of the velocity scale.
TEST(MomentumInducedVelocity, HoverClimbAndEdgewiseFlightSatisfyGlauertsBalance) {
  // Hover: v = sqrt(p / (2 rho)) exactly (Leishman 2006, eq. 2.14 per unit area).
  EXPECT_DOUBLE_EQ(momentum_induced_velocity(400.0, rho, 0.0, 0.0), std::sqrt(400.0 / (2 * rho)));
  // Axial climb V: p = 2 rho v (V + v), so v = -V/2 + sqrt(V^2/4 + p/(2 rho)) (eq. 2.55).
  const double V = 5.0;
  EXPECT_NEAR(momentum_induced_velocity(400.0, rho, 0.0, V),
              -0.5 * V + std::sqrt(0.25 * V * V + 400.0 / (2 * rho)), 1e-10 * V);
  // Edgewise flight at any speed: the general balance holds at the returned value.
  for (const double vt : {1.0, 10.0, 60.0}) {
    const double v = momentum_induced_velocity(400.0, rho, vt, -1.0);
    EXPECT_NEAR(2 * rho * v * std::hypot(vt, -1.0 + v), 400.0, 1e-8 * 400.0) << vt;
  }
  // Fast edgewise flight: Glauert's high-speed limit v = p / (2 rho V).
  EXPECT_NEAR(momentum_induced_velocity(400.0, rho, 200.0, 0.0), 400.0 / (2 * rho * 200.0),
              1e-3 * 400.0 / (2 * rho * 200.0));
  // A negative load induces the mirror-image upwash; no load induces nothing.
  EXPECT_DOUBLE_EQ(momentum_induced_velocity(-400.0, rho, 10.0, 2.0),
                   -momentum_induced_velocity(400.0, rho, 10.0, -2.0));
  EXPECT_EQ(momentum_induced_velocity(0.0, rho, 10.0, 2.0), 0.0);
}

TEST(DiskTipTreatment, EdgeResponseIsTheLogisticFitInsideTheTipZoneOnly) {
  DiskTipTreatment t;  // the default is the edge correction
  EXPECT_EQ(t.model, DiskTipModel::edge_corrected);
  EXPECT_DOUBLE_EQ(t.edge_response(1.0 - t.edge_half_width_R, 1.0), 0.5);
  EXPECT_GT(t.edge_response(0.5, 1.0), 1.0 - 1e-6);  // inboard the CFD's inflow is kept
  EXPECT_LT(t.edge_response(1.0, 1.0), 0.04);        // at the tip it is replaced
  // Measured on the uniform hover disk (docs/tip-treatment.md): E(0.92 R) = 0.39 +- 0.01 at 12,
  // 16 and 24 cells/R; the two-parameter fit is within 0.03 of it there.
  EXPECT_NEAR(t.edge_response(0.920, 1.0), 0.39, 0.03);
  for (const DiskTipModel m : {DiskTipModel::lift_factor, DiskTipModel::prandtl_inflow}) {
    t.model = m;
    EXPECT_EQ(t.edge_response(1.0, 1.0), 1.0);
  }
}

TEST(DiskTipTreatment, NamesRoundTripAndUnknownNamesAreInputErrors) {
  for (const DiskTipModel m :
       {DiskTipModel::lift_factor, DiskTipModel::prandtl_inflow, DiskTipModel::edge_corrected})
    EXPECT_EQ(DiskTipTreatment::model_from_name(to_string(m)), m);
  EXPECT_THROW(DiskTipTreatment::model_from_name("tanh"), AirloadsInputError);
}

}  // namespace
}  // namespace rotorcouple::airloads
