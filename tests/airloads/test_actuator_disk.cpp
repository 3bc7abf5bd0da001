// The solver-independent actuator disk (airloads/actuator_disk.hpp): spreading kernel, disk
// loads, blade element at the disk, directions of tilted and clockwise disks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "airloads/actuator_disk.hpp"
#include "airloads/atmosphere.hpp"
#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {
namespace {

using std::numbers::pi;

AirfoilTable linear_airfoil(const std::string& name, double lift_slope_per_rad, double cd) {
  AirfoilTable t;
  t.name = name;
  t.cl.alpha_deg = {-180.0, -10.0, 10.0, 180.0};
  t.cl.mach = {0.0, 0.8};
  const double c10 = lift_slope_per_rad * 10.0 * pi / 180.0;
  t.cl.values = {0.0, 0.0, -c10, -c10 * 1.2, c10, c10 * 1.2, 0.0, 0.0};
  t.cd.alpha_deg = {-180.0, 180.0};
  t.cd.mach = {0.0};
  t.cd.values = {cd, cd};
  t.cm.alpha_deg = {-180.0, 180.0};
  t.cm.mach = {0.0};
  t.cm.values = {-0.01, -0.01};
  return t;
}

DiskField constant(const DiskGrid& grid, double v) {
  return DiskField{grid, Eigen::ArrayXXd::Constant(static_cast<Eigen::Index>(grid.n_r()),
                                                   static_cast<Eigen::Index>(grid.n_psi()), v)};
}

RotorDiskState hover_state(RotationDirection rotation = RotationDirection::counter_clockwise) {
  RotorDiskState s;
  s.geometry.name = "test";
  s.geometry.blades = 3;
  s.geometry.radius_m = 2.0;
  s.geometry.root_cutout_m = 0.2;
  s.geometry.rotation = rotation;
  // Two airfoils blended along the span, linear twist.
  s.geometry.sections = {{0.1, 0.15, 0.1, "inner"}, {1.0, 0.10, -0.05, "outer"}};
  s.airfoils.emplace("inner", linear_airfoil("inner", 5.7, 0.012));
  s.airfoils.emplace("outer", linear_airfoil("outer", 6.2, 0.008));
  s.tip_loss = TipLoss::from_name("tanh");
  s.omega_rad_s = 50.0;
  s.grid = DiskGrid::uniform(0.1, 1.0, 7, 8);
  s.motion.pitch_rad = constant(s.grid, 0.12);
  s.motion.flap_rad = constant(s.grid, 0.03);
  s.motion.flap_rate_rad_s = constant(s.grid, 0.0);
  s.motion.lag_rad = constant(s.grid, 0.0);
  s.motion.tangential_velocity_m_s = constant(s.grid, 60.0);
  s.motion.perpendicular_velocity_m_s = constant(s.grid, 4.0);
  s.motion.radial_velocity_m_s = constant(s.grid, 0.0);
  s.total_airloads = AirloadMap::zeros(s.grid);
  s.inflow = InflowMap::zeros(s.grid);
  return s;
}

TEST(ActuatorDiskKernel, IntegratesToOneAlongTheNormal) {
  // Midpoint rule with 1/2000 of a width: its error (~h^2 g''/24 plus the O(h) jump at the
  // +-3w cut, both < 1e-7 at this step) is far below the 1e-6 asked for.
  for (const double w : {1.0, 1.5, 2.0}) {
    const double h = w / 2000.0;
    double sum = 0.0;
    for (double n = -4.0 * w + 0.5 * h; n < 4.0 * w; n += h)
      sum += disk_normal_kernel(n, w) * h;
    EXPECT_NEAR(sum, 1.0, 1e-6) << "w = " << w;
    EXPECT_EQ(disk_normal_kernel(3.01 * w, w), 0.0);
    EXPECT_NEAR(disk_normal_kernel(0.0, w),
                1.0 / (std::sqrt(2.0 * pi) * w * std::erf(3.0 / std::sqrt(2.0))), 1e-15);
  }
}

TEST(ActuatorDiskKernel, CellSumsAlongTheNormalAreCloseToOne) {
  // On cells of size 1 the sum over a column depends on where the disk cuts the column. The
  // Gaussian part is summed almost exactly (Poisson summation: error ~ 2 exp(-2 pi^2 w^2),
  // 4e-9 at w = 1); what remains is the jump of the truncation at |n| = 3 w, at most
  // g(3w) = 0.0044/w per side: 0.3 % at w = 1.5.
  for (const double w : {1.0, 1.5, 2.0}) {
    for (double offset = 0.0; offset < 1.0; offset += 0.05) {
      double sum = 0.0;
      for (int j = -10; j <= 10; ++j)
        sum += disk_normal_kernel(j + offset, w);
      EXPECT_NEAR(sum, 1.0, 2.0 * disk_normal_kernel(3.0 * w, w)) << w << " " << offset;
    }
  }
}

TEST(ActuatorDiskKernel, RadialEdgeRamp) {
  EXPECT_DOUBLE_EQ(disk_radial_edge_factor(1.0, 0.2, 2.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(disk_radial_edge_factor(2.0, 0.2, 2.0, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(disk_radial_edge_factor(0.2, 0.2, 2.0, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(disk_radial_edge_factor(2.06, 0.2, 2.0, 0.1), 0.0);
  EXPECT_NEAR(disk_radial_edge_factor(1.975, 0.2, 2.0, 0.1), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(disk_radial_edge_factor(2.0001, 0.2, 2.0, 0.0), 0.0);
}

// Sum of the spread weights over the cell centres of a Cartesian lattice (cell size 1, disk
// radius R cells, centre off the lattice points), relative to the annulus area.
double spread_area_error(double R, double tilt_rad, double ramp, double w) {
  RotorGeometry g;
  g.radius_m = R;
  g.position_m = Eigen::Vector3d(0.31, -0.17, 0.23);
  g.shaft_tilt_forward_rad = tilt_rad;
  g.shaft_tilt_lateral_rad = 0.5 * tilt_rad;
  const HubFrame frame = HubFrame::of(g);
  DiskSpreading s;
  s.width_m = w;
  s.ramp_m = ramp;
  s.root_m = 0.1 * R;
  s.tip_m = R;
  const int n = static_cast<int>(R) + 6;
  double sum = 0.0;
  for (int k = -n; k <= n; ++k) {
    for (int j = -n; j <= n; ++j) {
      for (int i = -n; i <= n; ++i)
        sum += s.weight(frame.disk_coordinates(Eigen::Vector3d(i, j, k)));
    }
  }
  return sum / (pi * (s.tip_m * s.tip_m - s.root_m * s.root_m)) - 1.0;
}

TEST(ActuatorDiskSpreading, UniformDiskForceSumsToThrustOnCartesianCells) {
  // The force of a uniform disk on the cells is T times the weight sum / annulus area. With the
  // one-cell radial ramp the weight sum is the area of the annulus to 0.5 % at 8 and 16 cells
  // per radius for any tilt (the remaining error: the kernel's truncation jump, < 0.3 % at
  // w = 1.5, see above, and the lattice-point count of the ramped edge, O((dx/R)^2)); a hard
  // edge leaves the O(dx/R) staircase error of the circle. The flow solver rescales its
  // weights to the exact area (solvers/lbm/actuator_disk_flow.cpp); this is the raw kernel.
  for (const double R : {8.0, 16.0}) {
    for (const double tilt : {0.0, 0.1, 0.35, 0.8}) {
      EXPECT_LT(std::fabs(spread_area_error(R, tilt, 1.0, 1.5)), 5e-3)
          << "R = " << R << " cells, tilt " << tilt;
    }
  }
}

TEST(ActuatorDiskLoad, UniformLoadIntegratesToThrust) {
  const DiskGrid grid = DiskGrid::uniform(0.15, 1.0, 9, 12);
  const DiskLoad load = uniform_disk_load(grid, 1234.0, 3.0);
  EXPECT_NEAR(integrate(load, 3.0).thrust_N, 1234.0, 1e-9);
  EXPECT_EQ(integrate(load, 3.0).torque_Nm, 0.0);
  EXPECT_NEAR(load.thrust_Pa(3, 4), 1234.0 / (pi * 9.0 * (1.0 - 0.15 * 0.15)), 1e-9);
}

TEST(ActuatorDiskLoad, TorqueOfAUniformInPlaceLoad) {
  // p_x constant over the annulus: Q = p_x 2 pi (R^3 - r0^3)/3, R = 2 m, r0 = 0.4 m.
  const DiskGrid grid = DiskGrid::uniform(0.2, 1.0, 5, 8);
  DiskLoad load = DiskLoad::zeros(grid);
  load.in_plane_Pa.setConstant(10.0);
  EXPECT_NEAR(integrate(load, 2.0).torque_Nm, 10.0 * 2.0 * pi * (8.0 - 0.064) / 3.0, 1e-9);
}

TEST(ActuatorDiskLoad, AirloadMapRoundTrip) {
  // Uniform load -> c_CFD map -> load gives the same forces per area (rotation by theta and
  // back), with the N_b/(2 pi r) factor and the chord of each station.
  const RotorDiskState s = hover_state();
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  DiskLoad load = uniform_disk_load(s.grid, 5000.0, s.geometry.radius_m);
  load.in_plane_Pa.setConstant(20.0);
  const AirloadMap map = airloads_from_disk_load(load, s, atm);
  const DiskLoad back = disk_load_from_airloads(map, s, atm);
  EXPECT_LT((back.thrust_Pa - load.thrust_Pa).abs().maxCoeff(), 1e-9);
  EXPECT_LT((back.in_plane_Pa - load.in_plane_Pa).abs().maxCoeff(), 1e-9);
  // One point by hand: F_z per span = p_z 2 pi r / N_b, N' = F_z cos theta + F_x sin theta.
  const double r = s.grid.r_R(3) * s.geometry.radius_m;
  const double fz = load.thrust_Pa(3, 0) * 2.0 * pi * r / 3.0;
  const double fx = 20.0 * 2.0 * pi * r / 3.0;
  const double chord = s.geometry.chord_m(s.grid.r_R(3));
  EXPECT_NEAR(map.M2cn(3, 0),
              (fz * std::cos(0.12) + fx * std::sin(0.12)) / (0.5 * 1.2 * 340.0 * 340.0 * chord),
              1e-12);
}

TEST(ActuatorDiskBladeElement, VelocitiesInHoverAndForwardFlight) {
  const HubFrame frame;  // counter-clockwise, untilted
  // Hover, downwash 5 m/s: U_T = Omega r, U_P = v.
  BladeVelocities v =
      blade_velocities(frame, 40.0, 2.0, 0.3, 0.0, 0.0, Eigen::Vector3d(0.0, 0.0, -5.0));
  EXPECT_NEAR(v.tangential_m_s, 80.0, 1e-12);
  EXPECT_NEAR(v.perpendicular_m_s, 5.0, 1e-12);
  EXPECT_NEAR(v.radial_m_s, 0.0, 1e-12);
  // Air moving aft at V (forward flight): at psi = 90 deg (advancing side) U_T = Omega r + V.
  v = blade_velocities(frame, 40.0, 2.0, pi / 2, 0.0, 0.0, Eigen::Vector3d(10.0, 0.0, 0.0));
  EXPECT_NEAR(v.tangential_m_s, 90.0, 1e-12);
  // At psi = 0 (blade aft) the air moves outward along the blade: U_R = V, and with flap beta
  // it has a component down through the blade plane: U_P = beta V (Leishman 2006, Eq. 5.x:
  // U_P = lambda Omega R + r beta_dot + mu Omega R beta cos psi).
  v = blade_velocities(frame, 40.0, 2.0, 0.0, 0.05, 0.2, Eigen::Vector3d(10.0, 0.0, 0.0));
  EXPECT_NEAR(v.radial_m_s, 10.0, 1e-12);
  EXPECT_NEAR(v.perpendicular_m_s, 0.05 * 10.0 + 2.0 * 0.2, 1e-12);
}

TEST(ActuatorDiskBladeElement, HoverSectionReproducesSectionAirloads) {
  const RotorDiskState s = hover_state();
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  const BladeElementDisk disk(s, atm, DiskTipTreatment{DiskTipModel::lift_factor});
  const Eigen::Vector3d still_air = Eigen::Vector3d::Zero();
  const std::size_t i = 3, k = 2;
  const BladeElementDisk::PointResult p = disk.evaluate(i, k, still_air);
  // The same section evaluated directly: U_T = Omega r, U_P = 0 (still air, no flap rate),
  // blended coefficients, lift times the tanh tip-loss factor.
  const double r_R = s.grid.r_R(i);
  const double r = r_R * s.geometry.radius_m;
  SectionFlow flow;
  flow.tangential_velocity_m_s = s.omega_rad_s * r;
  flow.perpendicular_velocity_m_s = 0.0;
  flow.pitch_rad = 0.12;
  flow.chord_m = s.geometry.chord_m(r_R);
  flow.density_kg_m3 = 1.2;
  flow.speed_of_sound_m_s = 340.0;
  const SectionProperties props = s.geometry.section_at(r_R);
  const double w = props.outboard_weight;
  const double loss = s.tip_loss.factor(r_R, 0.0, 3);
  const SectionAirloads expected = section_airloads(flow, [&](double alpha, double mach) {
    const AirfoilCoefficients a = s.airfoils.at("inner").coefficients(alpha, mach);
    const AirfoilCoefficients b = s.airfoils.at("outer").coefficients(alpha, mach);
    return AirfoilCoefficients{((1 - w) * a.cl + w * b.cl) * loss, (1 - w) * a.cd + w * b.cd,
                               (1 - w) * a.cm + w * b.cm};
  });
  EXPECT_GT(w, 0.0);
  EXPECT_LT(w, 1.0);
  EXPECT_NEAR(p.airloads.forces.thrust_N_per_m, expected.forces.thrust_N_per_m, 1e-9);
  EXPECT_NEAR(p.airloads.forces.in_plane_N_per_m, expected.forces.in_plane_N_per_m, 1e-9);
  EXPECT_NEAR(p.airloads.mach_scaled.mach2_cn, expected.mach_scaled.mach2_cn, 1e-12);
  EXPECT_NEAR(p.airloads.mach_scaled.mach2_cc, expected.mach_scaled.mach2_cc, 1e-12);
  EXPECT_NEAR(p.airloads.mach_scaled.mach2_cm, expected.mach_scaled.mach2_cm, 1e-12);
  EXPECT_NEAR(p.thrust_Pa, 3.0 / (2.0 * pi * r) * expected.forces.thrust_N_per_m, 1e-9);
  // Whole-grid evaluation agrees point by point and its map is c_CFD.
  AirloadMap map;
  const DiskLoad load = disk.evaluate(std::vector<Eigen::Vector3d>(s.grid.size(), still_air), &map);
  EXPECT_NEAR(load.thrust_Pa(3, 2), p.thrust_Pa, 1e-12);
  EXPECT_NEAR(map.M2cn(3, 2), p.airloads.mach_scaled.mach2_cn, 1e-15);
  // Hover in still air is axisymmetric.
  EXPECT_LT((load.thrust_Pa.col(0) - load.thrust_Pa.col(5)).abs().maxCoeff(), 1e-9);
}

// The inflow treatments (disk_tip_treatment.hpp) at one section of the hover disk: the section
// must see U_P = U_P,sampled + (1 - E + 1/F - 1) v_own, with v_own the momentum inflow of its own
// load and F Prandtl's tip x root factor at the helix angle atan(v_own / U_T), and carry the
// unscaled section loads at that U_P. The identity is what the root solve enforces, so it holds to
// the solver's tolerance (1e-10 U_T), far below the 1e-7 asked for.
TEST(ActuatorDiskBladeElement, InflowTreatmentsSatisfyTheirDefiningRelation) {
  const RotorDiskState s = hover_state();
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  TipLossParameters prandtl;
  prandtl.prandtl_root_loss = true;
  prandtl.root_r_R = s.grid.root_r_R();
  const TipLoss F = TipLoss::from_name("prandtl", prandtl);
  for (const DiskTipModel model : {DiskTipModel::prandtl_inflow, DiskTipModel::edge_corrected}) {
    const DiskTipTreatment treatment{model};
    const BladeElementDisk disk(s, atm, treatment);
    // A sampled downwash of 3 m/s; station 5 of 7 is at 0.85 R, inside the edge zone.
    const Eigen::Vector3d air(0.0, 0.0, -3.0);
    for (const std::size_t i : {std::size_t{2}, std::size_t{5}}) {
      const BladeElementDisk::PointResult p = disk.evaluate(i, 1, air);
      const double r_R = s.grid.r_R(i);
      const double r = r_R * s.geometry.radius_m;
      const BladeVelocities v =
          blade_velocities(s.hub_frame(), s.omega_rad_s, r, s.grid.psi_rad(1), 0.03, 0.0, air);
      const double up = v.tangential_m_s * std::tan(p.airloads.inflow_angle_rad);
      const double v_own = std::sqrt(p.thrust_Pa / (2.0 * 1.2));
      const double f = F.factor(r_R, std::atan2(v_own, v.tangential_m_s), 3);
      const double edge = 1.0 - treatment.edge_response(r_R, s.grid.tip_r_R());
      EXPECT_NEAR(up, v.perpendicular_m_s + (edge + 1.0 / f - 1.0) * v_own, 1e-7)
          << to_string(model) << " station " << i;
      EXPECT_GT(up, v.perpendicular_m_s);  // the treatment only adds downwash to a thrusting disk
      // The loads are those of the section at that U_P, with the lift not scaled.
      SectionFlow flow;
      flow.tangential_velocity_m_s = v.tangential_m_s;
      flow.perpendicular_velocity_m_s = up;
      flow.pitch_rad = 0.12;
      flow.chord_m = s.geometry.chord_m(r_R);
      flow.density_kg_m3 = 1.2;
      flow.speed_of_sound_m_s = 340.0;
      const SectionKinematics kin = section_kinematics(flow);
      const SectionAirloads expected =
          section_airloads(kin, disk.coefficients(i, kin.alpha_rad, kin.mach));
      EXPECT_NEAR(p.airloads.forces.thrust_N_per_m, expected.forces.thrust_N_per_m,
                  1e-6 * std::fabs(expected.forces.thrust_N_per_m));
    }
  }
}

// The corrected load must be a continuous, monotone function of the sampled inflow. (With F taken
// from the section's own inflow angle, 1/F grew with the downwash and the relation had several
// roots near the tip: the coupled run's c_CFD jumped between them from cycle to cycle.)
TEST(ActuatorDiskBladeElement, InflowTreatmentIsContinuousAndMonotoneInTheSampledInflow) {
  const RotorDiskState s = hover_state();
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  const BladeElementDisk disk(s, atm, DiskTipTreatment{DiskTipModel::edge_corrected});
  for (const std::size_t i : {std::size_t{4}, std::size_t{5}, std::size_t{6}}) {
    double previous = std::numeric_limits<double>::infinity();
    // Sampled U_P from an upwash of 2 m/s to a downwash of 10 m/s (U_T is 70-100 m/s here, so
    // alpha stays below the 10 deg where the test airfoil stalls and its lift falls again).
    for (int n = 0; n <= 240; ++n) {
      const double w = -2.0 + 12.0 * n / 240.0;
      const double p = disk.evaluate(i, 0, Eigen::Vector3d(0.0, 0.0, -w)).thrust_Pa;
      EXPECT_LE(p, previous + 1e-9) << "station " << i << " downwash " << w;
      // A step of 0.05 m/s changes alpha by < 0.1 deg: the load may change by a few per cent of
      // its value, never jump.
      if (std::isfinite(previous)) {
        EXPECT_LT(previous - p, 0.05 * std::fabs(previous) + 1.0) << "station " << i;
      }
      previous = p;
    }
  }
  // The tip itself (F = 0) carries no load whatever the sampled inflow.
  const DiskGrid& g = s.grid;
  EXPECT_NEAR(disk.evaluate(g.n_r() - 1, 0, Eigen::Vector3d(0.0, 0.0, 2.0)).thrust_Pa, 0.0,
              1e-2 * disk.evaluate(3, 0, Eigen::Vector3d(0.0, 0.0, 2.0)).thrust_Pa);
}

TEST(ActuatorDiskBladeElement, MissingAirfoilIsAnInputError) {
  RotorDiskState s = hover_state();
  s.airfoils.erase("outer");
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  EXPECT_THROW(BladeElementDisk disk(s, atm), AirloadsInputError);
}

TEST(ActuatorDiskDirections, TiltedDiskThrustAxisAndTangent) {
  RotorGeometry g;
  g.radius_m = 1.0;
  g.shaft_tilt_forward_rad = 0.2;  // nose-down: the thrust axis leans forward (-x)
  const HubFrame f = HubFrame::of(g);
  EXPECT_NEAR(f.thrust_axis().x(), -std::sin(0.2), 1e-12);
  EXPECT_NEAR(f.thrust_axis().z(), std::cos(0.2), 1e-12);
  // A point on the tilted disk has normal distance 0, a point along the axis |n| = distance.
  const HubFrame::DiskCoordinates d = f.disk_coordinates(f.point_m(0.7, 1.1));
  EXPECT_NEAR(d.normal_m, 0.0, 1e-12);
  EXPECT_NEAR(d.r_m, 0.7, 1e-12);
  EXPECT_NEAR(d.psi_rad, 1.1, 1e-12);
  EXPECT_NEAR(f.disk_coordinates(0.3 * f.thrust_axis()).normal_m, 0.3, 1e-12);
  // Kernel weight depends on the normal distance in the tilted frame only.
  DiskSpreading s{0.1, 0.0, 0.1, 1.0};
  EXPECT_NEAR(s.weight(f.disk_coordinates(f.point_m(0.5, 2.0) + 0.05 * f.thrust_axis())),
              disk_normal_kernel(0.05, 0.1), 1e-12);
}

TEST(ActuatorDiskDirections, ClockwiseRotorMirrors) {
  // A clockwise rotor in a flow mirrored in y (y -> -y) sees the same section velocities at the
  // same azimuth, and its loads per area are the same.
  const AtmosphereState atm = atmosphere_from_density_and_speed_of_sound(1.2, 340.0);
  const RotorDiskState ccw = hover_state(RotationDirection::counter_clockwise);
  const RotorDiskState cw = hover_state(RotationDirection::clockwise);
  const BladeElementDisk a(ccw, atm);
  const BladeElementDisk b(cw, atm);
  const Eigen::Vector3d u(8.0, 3.0, -4.0);
  const Eigen::Vector3d u_mirrored(8.0, -3.0, -4.0);
  for (std::size_t k = 0; k < ccw.grid.n_psi(); ++k) {
    const auto pa = a.evaluate(4, k, u);
    const auto pb = b.evaluate(4, k, u_mirrored);
    EXPECT_NEAR(pa.thrust_Pa, pb.thrust_Pa, 1e-9 * std::fabs(pa.thrust_Pa));
    EXPECT_NEAR(pa.in_plane_Pa, pb.in_plane_Pa, 1e-9 * std::fabs(pa.in_plane_Pa) + 1e-12);
  }
  // The tangential axis of the clockwise rotor is the mirror image.
  const HubFrame fa = ccw.hub_frame();
  const HubFrame fb = cw.hub_frame();
  EXPECT_NEAR(fb.tangential_axis(0.0).y(), -1.0, 1e-12);
  EXPECT_NEAR(fa.tangential_axis(0.0).y(), 1.0, 1e-12);
  EXPECT_NEAR(fb.radial_axis(pi / 2).y(), -1.0, 1e-12);
}

}  // namespace
}  // namespace rotorcouple::airloads
