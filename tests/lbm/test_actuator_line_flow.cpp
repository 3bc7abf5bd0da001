// Actuator lines in the lattice (ActuatorDiskFlow::run_lines, docs/actuator-lines.md) on a small
// hover rotor: the time-step rule, the loads' axisymmetry, the thrust against blade-element
// momentum theory and the inflow against momentum theory.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "solvers/lbm/actuator_disk_flow.hpp"
#include "solvers/lbm/lbm_error.hpp"
#include "tests/lbm/disk_test_support.hpp"

// A named namespace: the unity build puts this file in one translation unit with the other lbm
// tests.
namespace rotorcouple::lbm {
namespace actuator_line_flow_test {

using test::disk_state;
using test::rectangular_rotor;
using test::sea_level;

// Four blades, R = 1 m, chord 0.08 m (solidity 0.10), 100 rad/s, collective 8 deg, linear
// airfoil: CT ~ 0.006 in hover.
constexpr double kOmega = 100.0;
constexpr double kCollective = 8.0 * std::numbers::pi / 180.0;

DiskFlowSettings line_settings() {
  DiskFlowSettings s;
  s.rotor_model = RotorModel::actuator_line;
  s.cells_per_radius = 8;
  s.domain_R = Eigen::Vector3d(3.0, 3.0, 5.0);
  s.sponge_cells = 4;
  s.threads = 1;
  s.line.blade_speed_m_s = kOmega * 1.0;
  // Fourteen revolutions from rest: the wake of this small box overshoots and settles over
  // about ten (thrust 394, 213, 263 (rev 6), 233 (rev 10), 230.6 N (rev 14, within 0.2 % of
  // rev 16)); the revolution-to-revolution change of the c_CFD map is then 0.5-1 %. The
  // tolerance is below that, so the run takes all fourteen.
  s.line.max_revolutions = 14;
  s.line.average_revolutions = 1;
  s.line.periodic_tolerance = 1e-4;
  return s;
}

struct HoverLine {
  airloads::RotorGeometry geometry = rectangular_rotor(1.0, 4, 0.08, 0.2);
  airloads::RotorDiskState state;
  std::unique_ptr<ActuatorDiskFlow> flow;
  DiskFlowRun run;
};

HoverLine run_hover(const DiskFlowSettings& s) {
  HoverLine h;
  // Uniform exchange grid: 16 stations (0.4 cells apart: the anisotropic kernel's 1-cell span
  // width overlaps them), 24 azimuths.
  h.state = disk_state(h.geometry, airloads::DiskGrid::uniform(0.2, 1.0, 16, 24), kOmega, 200.0,
                       kCollective);
  h.flow = std::make_unique<ActuatorDiskFlow>(s, sea_level(), std::vector{h.geometry},
                                              std::vector{200.0});
  h.run = h.flow->run_lines({h.state});
  return h;
}

TEST(ActuatorLineFlow, TheTipMovesAtMostTheSetFractionOfACellPerStep) {
  const DiskFlowSettings s = line_settings();
  const ActuatorDiskFlow flow(s, sea_level(), {rectangular_rotor(1.0, 4, 0.08, 0.2)}, {200.0});
  const double cells_per_step = kOmega * 1.0 * flow.units().dt_s() / flow.units().dx_m();
  EXPECT_LE(cells_per_step, s.line.tip_cells_per_step * (1.0 + 1e-12));
  // The flow's own speeds (2 v_h ~ 10 m/s) alone would allow max_lattice_velocity 0.1, i.e. the
  // tip 1 cell per step: the rule, not the flow, set this time step.
  EXPECT_GT(cells_per_step, 0.99 * s.line.tip_cells_per_step);
}

TEST(ActuatorLineFlow, HoverLinesRepeatBladeToBladeAndCarryLessThanBemt) {
  const HoverLine h = run_hover(line_settings());
  const airloads::RotorDiskResult& r = h.run.rotors.at(0);
  EXPECT_FALSE(h.run.converged) << h.run.message;
  EXPECT_LT(h.run.steady_measure, 0.03) << h.run.message;
  airloads::validate(r, h.state.grid, "test");

  // Phase-averaged hover loads: the same at every azimuth but for the lattice's anisotropy. A
  // cubic lattice (and this square box) has 4-fold symmetry, so the four blades' loads vary at
  // 4/rev as the line turns through it: peak to peak, measured 0.3-1.2 % inboard of 0.35 R and
  // 3-16 % outboard at 8 cells per radius (the chord is 0.6 cells, the kernel's span width one
  // cell; docs/actuator-lines.md). The bounds: that measurement with a quarter margin; a blade
  // placed at the wrong azimuth or a phase bin filled from the wrong samples gives 1/rev
  // variations of order one.
  for (std::size_t i = 0; i < h.state.grid.n_r(); ++i) {
    const auto row = r.airloads.M2cn.row(static_cast<Eigen::Index>(i));
    const double bound = h.state.grid.r_R(i) < 0.35 ? 0.015 : 0.2;
    EXPECT_LT((row.maxCoeff() - row.minCoeff()) / row.mean(), bound)
        << "r/R " << h.state.grid.r_R(i);
  }
  // ... and the same on every blade: the map repeats every quarter turn (6 of the 24 azimuths) to
  // the revolution-to-revolution change of the loads.
  for (Eigen::Index k = 0; k < 18; ++k)
    EXPECT_LT((r.airloads.M2cn.col(k) - r.airloads.M2cn.col(k + 6)).abs().maxCoeff(),
              0.03 * r.airloads.M2cn.col(k).maxCoeff())
        << k;

  // Thrust against blade-element momentum theory with the same blade elements: the lines add
  // what BEMT lacks (their own trailed tip and root vortices, resolved here at 8 cells/R with
  // the filtered lifting-line correction) and so carry less thrust: measured CT 0.00604 against
  // BEMT's 0.00626 (-3.5 %). The bounds: below BEMT, and by less than a fifth.
  const double bemt = test::bemt_thrust_coefficient(h.state, sea_level().atmosphere);
  EXPECT_LT(r.CT, bemt);
  EXPECT_GT(r.CT, 0.8 * bemt);

  // The mean inflow ratio against momentum theory, lambda = kappa sqrt(CT/2). The lines sample the
  // air at the blades, not the annulus mean of momentum theory: measured kappa 0.93 here (the
  // disk's annulus mean gives 1.0-1.3, Leishman 2006 §3.2). The bound: within 15 % of ideal.
  const double kappa = r.inflow_ratio_mean / std::sqrt(r.CT / 2.0);
  EXPECT_GT(kappa, 0.85);
  EXPECT_LT(kappa, 1.3);
  // Revolution-averaged torque: the rotor absorbs power.
  EXPECT_GT(r.torque_Nm, 0.0);
}

TEST(ActuatorLineFlow, LineSettingsAreChecked) {
  DiskFlowSettings s = line_settings();
  s.line.tip_cells_per_step = 1.5;
  EXPECT_THROW(ActuatorDiskFlow(s, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0}),
               LbmInputError);
  s = line_settings();
  s.line.blade_speed_m_s = 0.0;
  EXPECT_THROW(ActuatorDiskFlow(s, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0}),
               LbmInputError);
  s = line_settings();
  s.refinement.levels = 1;
  EXPECT_THROW(ActuatorDiskFlow(s, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0}),
               LbmInputError);
  // run_lines on a disk flow, and run on a line flow's state mismatch, are errors.
  DiskFlowSettings disk = line_settings();
  disk.rotor_model = RotorModel::disk;
  ActuatorDiskFlow flow(disk, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0});
  const auto state = disk_state(rectangular_rotor(1.0, 4, 0.08),
                                airloads::DiskGrid::uniform(0.1, 1.0, 6, 8), kOmega, 200.0);
  EXPECT_THROW(flow.run_lines({state}), LbmInputError);
}

// Lines driven from outside (tight coupling): the fluid receives exactly the opposite of the
// forces given for the elements of the last sample, every step, to rounding; bad use is an
// input error.
TEST(ActuatorLineFlow, DrivenLinesGiveTheFluidExactlyTheirForces) {
  const DiskFlowSettings s = line_settings();
  ActuatorDiskFlow flow(s, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0});
  std::vector<LineElement> elements(2);
  for (std::size_t n = 0; n < elements.size(); ++n) {
    LineElement& e = elements[n];
    e.position_m =
        Eigen::Vector3d(0.5 + 0.1 * static_cast<double>(n), 0.03, 0.0) + flow.origin_m() +
        flow.units().dx_m() * Eigen::Vector3d(flow.grid_size()[0] / 2.0, flow.grid_size()[1] / 2.0,
                                              flow.grid_size()[2] / 2.0);
    e.span_axis = Eigen::Vector3d::UnitX();
    e.chord_axis = -Eigen::Vector3d::UnitY();
    e.thickness_axis = e.span_axis.cross(e.chord_axis);
    e.span_width_m = 0.1;
    e.chord_m = 0.08;
  }
  const std::vector<Eigen::Vector3d> air = flow.sample_line_elements(elements);
  ASSERT_EQ(air.size(), 2u);
  for (const Eigen::Vector3d& u : air)
    EXPECT_LT(u.norm(), 1e-12);  // the field starts at rest
  const std::vector<Eigen::Vector3d> on_blade{{1.0, -2.0, 30.0}, {0.5, -1.0, 20.0}};
  flow.step_line_elements(on_blade);
  // total_momentum includes the half-force shift of the forces set: compare two steps with the
  // same forces, so that it cancels.
  const Vec3 before = flow.solver().total_momentum();
  (void)flow.sample_line_elements(elements);
  flow.step_line_elements(on_blade);
  const Vec3 after = flow.solver().total_momentum();
  EXPECT_EQ(flow.time_step(), 2);
  for (std::size_t a = 0; a < 3; ++a) {
    const double given = -flow.units().cell_force_to_lattice(on_blade[0](static_cast<int>(a)) +
                                                             on_blade[1](static_cast<int>(a)));
    // The sum over all cells rounds at about 1e-16 per cell.
    EXPECT_NEAR(after[a] - before[a], given, 1e-15 * static_cast<double>(flow.grid_size().cells()))
        << a;
  }
  EXPECT_THROW(flow.step_line_elements(std::vector<Eigen::Vector3d>(3)), LbmInputError);
  DiskFlowSettings disk = s;
  disk.rotor_model = RotorModel::disk;
  ActuatorDiskFlow disk_flow(disk, sea_level(), {rectangular_rotor(1.0, 4, 0.08)}, {200.0});
  EXPECT_THROW(disk_flow.sample_line_elements(elements), LbmInputError);
}

}  // namespace actuator_line_flow_test
}  // namespace rotorcouple::lbm
