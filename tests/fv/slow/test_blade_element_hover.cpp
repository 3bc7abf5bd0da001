// Blade-element load mode of the finite-volume actuator disk (label slow): the Caradonna-Tung
// rotor in hover at 8 deg collective, as the LBM's
// ActuatorDiskPhysics.BladeElementCaradonnaTungHover8Deg (tests/lbm/slow), against blade-element
// momentum theory with the same airfoil tables, tip loss, pitch and precone.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../disk_test_support.hpp"
#include "airloads/airfoil_io.hpp"
#include "airloads/atmosphere.hpp"
#include "solvers/fv/actuator_disk_flow.hpp"

namespace rotorcouple::fv {
namespace {

// Flux of angular momentum about the hub's z axis down through the horizontal plane z (hub at
// the origin, thrust up): rho int (-w) (x v - y u) dA over the circle of radius r_max (midpoint
// rule on 300 rings x 128 azimuths, trilinear velocity).
double wake_angular_momentum_flux(const ActuatorDiskFlow& flow, double rho, double z_m,
                                  double r_max_m) {
  constexpr int n_r = 300, n_psi = 128;
  const double dr = r_max_m / n_r, dpsi = 2.0 * std::numbers::pi / n_psi;
  double flux = 0.0;
  for (int i = 0; i < n_r; ++i) {
    const double r = (i + 0.5) * dr;
    for (int k = 0; k < n_psi; ++k) {
      const double psi = (k + 0.5) * dpsi;
      const Eigen::Vector3d x(r * std::cos(psi), r * std::sin(psi), z_m);
      const Eigen::Vector3d u = flow.velocity_m_s(x);
      flux += rho * (-u(2)) * (x(0) * u(1) - x(1) * u(0)) * r * dr * dpsi;
    }
  }
  return flux;
}

TEST(FvBladeElementHover, CaradonnaTung8DegAgainstBemt) {
  constexpr double pi = std::numbers::pi;
  constexpr double measured_CT = 0.00459;
  // Caradonna & Tung, NASA TM-81232 (1981): 2 blades, R = 1.143 m, c = 0.1905 m, NACA 0012,
  // untwisted, 1250 rpm, 8 deg collective, 0.5 deg precone; measured CT = 0.00459
  // (tests/data/reference/caradonna_tung_1981_*.csv). Root cutout 0.2 R and the chamber
  // atmosphere (ISA + 0.89 K) as in examples/caradonna-tung/hover-8deg.json.
  airloads::RotorGeometry g = test::rectangular_rotor(1.143, 2, 0.1905, 0.2);
  g.name = "caradonna-tung";
  g.sections[0].airfoil = g.sections[1].airfoil = "naca0012";
  const double omega = 1250.0 * 2.0 * pi / 60.0;
  const airloads::DiskGrid grid = airloads::DiskGrid::cosine(0.2, 1.0, 24, 24);
  airloads::RotorDiskState st = test::disk_state(g, grid, omega, 0.0, 8.0 * pi / 180.0);
  st.airfoils.clear();
  st.airfoils.emplace("naca0012",
                      airloads::load_airfoil_table(std::string(ROTORCOUPLE_TEST_DATA_DIR) +
                                                   "/reference/naca0012_mbdyn.c81"));
  st.tip_loss = airloads::TipLoss::from_name("tanh", {0.95});
  st.motion.flap_rad = test::constant_field(grid, 0.5 * pi / 180.0);
  airloads::FlowConditions c;
  c.atmosphere = airloads::isa_atmosphere(0.0, 0.89);
  const double rho = c.atmosphere.density_kg_m3;
  const double tip = omega * g.radius_m;
  const double T_estimate = measured_CT * rho * pi * g.radius_m * g.radius_m * tip * tip;

  // The default 10 cells/R with the cross-check's growth 1.25 (137,052 cells) and the default
  // Re 100 on v_h of the estimate. The wake of the radially varying blade-element thrust
  // converges less far than the uniform disk's (not because of the swirl or the load updates:
  // docs/fv.md "Known limits"): the continuity residual levels off at 1.2e-3 (measured to 460
  // iterations; Re 50 converges to 1e-3 in 97), while CT is already constant to 1e-5 from
  // iteration 115 (2e-3) to 460. So steady at 2e-3.
  DiskFlowSettings s;
  s.cells_per_radius = 10;
  s.growth_ratio = 1.25;
  s.steady_tolerance = 2e-3;
  s.disk_steady_tolerance = 2e-3;
  s.max_iterations = 400;
  // The CFD's inflow for its own loads against BEMT with the same tanh loss on the lift: both
  // with the lift-factor treatment (the edge correction is measured in docs/tip-treatment.md).
  s.tip_treatment.model = airloads::DiskTipModel::lift_factor;
  ActuatorDiskFlow flow(s, c, {g}, {T_estimate});
  const DiskFlowRun run = flow.run({st}, DiskLoadMode::blade_element);
  RecordProperty("message", run.message);
  ASSERT_TRUE(run.converged) << run.message;
  const double CT = run.rotors[0].CT;
  const double CT_bemt = test::bemt_thrust_coefficient(st, c.atmosphere);
  RecordProperty("CT", std::to_string(CT));
  RecordProperty("CT_bemt", std::to_string(CT_bemt));
  RecordProperty("CT_over_measured", std::to_string(CT / measured_CT));
  RecordProperty("iterations", std::to_string(run.steps));
  RecordProperty("mean_inflow", std::to_string(run.rotors[0].inflow_ratio_mean));
  // As for the LBM (docs/lbm.md): the lifting-line disk with 2-D tables over-predicts the
  // measured thrust at the same collective like BEMT does (BEMT 0.005895, +28 %); what the CFD
  // must get right is the inflow for its own loads, so its CT is held against BEMT within the
  // LBM's 12 % (annulus momentum theory has no wake contraction; the CFD inflow rises towards
  // the tip). Measured: CT 0.005409, -8.2 % (6 cells/R, growth 1.15: 0.005602, -5.0 %); the
  // LBM's test at 16 cells/R: 0.00533 (-9.6 %), so FV/LBM = 1.015.
  EXPECT_NEAR(CT / CT_bemt, 1.0, 0.12);

  // The in-plane loads: the blade-element torque is put into the air as swirl, and the wake
  // carries it away as a flux of angular momentum equal to the torque (the angular-momentum
  // theorem for a control volume about the rotor axis, White, "Fluid Mechanics", §3.5: the
  // axisymmetric pressure and the far field exert no moment). Measured below the force layer (w =
  // 0.1 R) at z = -R over r < 2 R: 54.43 N m against 55.01 N m (-1.05 %; -0.6 % at -2 R, half at
  // the disk plane, where half the layer lies above). 3 %: the swirl the laminar Re-100 shear layer
  // spreads beyond 2 R and the trilinear interpolation across it.
  const double torque = run.rotors[0].torque_Nm;
  const double swirl_flux = wake_angular_momentum_flux(flow, rho, -g.radius_m, 2.0 * g.radius_m);
  RecordProperty("torque_Nm", std::to_string(torque));
  RecordProperty("wake_angular_momentum_flux_Nm", std::to_string(swirl_flux));
  EXPECT_GT(torque, 0.0);
  EXPECT_NEAR(swirl_flux / torque, 1.0, 0.03);
}

}  // namespace
}  // namespace rotorcouple::fv
