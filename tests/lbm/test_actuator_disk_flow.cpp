// Actuator-disk flow driver on small grids (solvers/lbm/actuator_disk_flow.hpp): API behaviour,
// boundaries per flight condition, the step limit, restart round trip, force directions.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "solvers/lbm/actuator_disk_flow.hpp"
#include "solvers/lbm/lbm_error.hpp"
#include "tests/lbm/disk_test_support.hpp"

namespace rotorcouple::lbm {
namespace {

using test::disk_state;
using test::rectangular_rotor;
using test::sea_level;

constexpr double kR = 1.0;
constexpr double kOmega = 100.0;
constexpr double kThrust = 150.0;

DiskFlowSettings small_settings() {
  DiskFlowSettings s;
  s.cells_per_radius = 6;
  s.domain_R = Eigen::Vector3d(3.0, 3.0, 4.0);
  s.sponge_cells = 3;
  s.max_steps = 200;
  s.steady_window_steps = 60;
  s.threads = 1;
  return s;
}

airloads::DiskGrid small_grid() {
  return airloads::DiskGrid::uniform(0.1, 1.0, 6, 8);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("rotorcouple_disk_flow_" + name);
}

TEST(ActuatorDiskFlow, HoverBoundariesAreOpenWithSponges) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  ActuatorDiskFlow flow(small_settings(), sea_level(), {g}, {kThrust});
  const std::string b = flow.describe_boundaries();
  EXPECT_EQ(b.find("inlet"), std::string::npos) << b;
  // Every face is an outflow with a density-only sponge (the air keeps its velocity).
  for (const char* face : {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"})
    EXPECT_NE(b.find(std::string(face) + ": outflow + density-only sponge"), std::string::npos)
        << b;
  // The disk sits 40 % of the height from the top: z index of the hub = 0.6 nz - 1/2.
  const Eigen::Vector3d hub = flow.lattice_coordinates(g.position_m);
  EXPECT_NEAR(hub.z(), 0.6 * flow.grid_size().nz - 0.5, 1e-9);
  EXPECT_NEAR(hub.x(), 0.5 * flow.grid_size().nx - 0.5, 1e-9);
}

TEST(ActuatorDiskFlow, ForwardFlightHasAnInletUpstream) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  // Air moves aft (+x) and slightly down: inlet on x_min, outflow downstream.
  ActuatorDiskFlow flow(small_settings(), sea_level(Eigen::Vector3d(20.0, 0.0, -1.0)), {g},
                        {kThrust});
  const std::string b = flow.describe_boundaries();
  EXPECT_NE(b.find("x_min: velocity_inlet + sponge"), std::string::npos) << b;
  EXPECT_NE(b.find("x_max: outflow + density-only"), std::string::npos) << b;
  // The rotor sits upstream of the box centre.
  EXPECT_LT(flow.lattice_coordinates(g.position_m).x(), 0.5 * flow.grid_size().nx);
  DiskFlowSettings tunnel = small_settings();
  tunnel.boundaries = DomainBoundaries::wind_tunnel_no_slip;
  ActuatorDiskFlow in_tunnel(tunnel, sea_level(Eigen::Vector3d(20.0, 0.0, 0.0)), {g}, {kThrust});
  EXPECT_NE(in_tunnel.describe_boundaries().find("y_min: no_slip"), std::string::npos)
      << in_tunnel.describe_boundaries();
}

TEST(ActuatorDiskFlow, StepLimitGivesNotConvergedWithAMessage) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.max_steps = 50;
  s.progress_interval_steps = 10;
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  int calls = 0;
  const DiskFlowRun run =
      flow.run({state}, DiskLoadMode::uniform_thrust, [&](const DiskFlowProgress& p) {
        ++calls;
        EXPECT_EQ(p.max_steps, 50);
        // Still in the start-up ramp (one 60-step window): no time estimate yet.
        EXPECT_TRUE(std::isnan(p.estimated_time_left_s));
        EXPECT_TRUE(std::isnan(p.estimated_steps_left));
      });
  EXPECT_FALSE(run.converged);
  EXPECT_EQ(run.steps, 50);
  EXPECT_EQ(calls, 5);  // every 10 steps
  EXPECT_NE(run.message.find("max_steps"), std::string::npos) << run.message;
  ASSERT_EQ(run.rotors.size(), 1u);
  // The uniform load is prescribed: the returned thrust is T, CT = T/(rho A (Omega R)^2).
  EXPECT_NEAR(run.rotors[0].thrust_N, kThrust, 1e-9 * kThrust);
  EXPECT_NEAR(run.rotors[0].CT, kThrust / (1.225 * std::numbers::pi * kOmega * kOmega), 1e-12);
  EXPECT_EQ(run.rotors[0].torque_Nm, 0.0);
  airloads::validate(run.rotors[0], state.grid, "test");
  EXPECT_GT(flow.forced_cells(), 0u);
}

TEST(ActuatorDiskFlow, HoverDiskDrivesAirDownThroughTheDisk) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.max_steps = 300;
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  const DiskFlowRun run = flow.run({state}, DiskLoadMode::uniform_thrust);
  // After 300 steps (about 5 R of air travel at 2 v_h) the inflow is established: positive
  // (down) and of the order of momentum theory v_h = sqrt(T/(2 rho A)) = 4.4 m/s; at 6 cells
  // per radius and in this short time only the order of magnitude is checked (the slow tests
  // check 5 %).
  const double v_h = std::sqrt(kThrust / (2.0 * 1.225 * airloads::annulus_area(state.grid)));
  const double v = run.rotors[0].inflow_ratio_mean * kOmega * kR;
  EXPECT_GT(v, 0.5 * v_h);
  EXPECT_LT(v, 1.5 * v_h);
  EXPECT_LT(flow.velocity_m_s(Eigen::Vector3d(0.0, 0.0, -0.5)).z(), 0.0);
  EXPECT_GT(run.mlups, 0.0);
}

TEST(ActuatorDiskFlow, FreshHoverRunStartsFromTheSlipstream) {
  // After 20 steps a disk started from the momentum-theory slipstream already sees about v_h at
  // the disk; started from rest (loads ramped up) it has hardly moved the air.
  const auto g = rectangular_rotor(kR, 4, 0.08);
  const double area = airloads::annulus_area(small_grid()) * kR * kR;
  const double v_h = std::sqrt(kThrust / (2.0 * 1.225 * area));
  auto inflow_after_20_steps = [&](InitialFlow initial) {
    DiskFlowSettings s = small_settings();
    s.max_steps = 20;
    s.initial_flow = initial;
    ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
    const DiskFlowRun run =
        flow.run({disk_state(g, small_grid(), kOmega, kThrust)}, DiskLoadMode::uniform_thrust);
    // The field 1.5 R below the hub: about 1.8 v_h on the axis in the slipstream.
    const double below = -flow.velocity_m_s(g.position_m - Eigen::Vector3d(0, 0, 1.5 * kR)).z();
    return std::array<double, 2>{run.rotors[0].inflow_ratio_mean * kOmega * kR / v_h, below / v_h};
  };
  const auto slip = inflow_after_20_steps(InitialFlow::slipstream);
  const auto rest = inflow_after_20_steps(InitialFlow::rest);
  EXPECT_NEAR(slip[0], 1.0, 0.25);  // mean over the window of 20 steps, disk spread by the LES
  EXPECT_NEAR(slip[1], 1.83, 0.3);
  EXPECT_LT(rest[0], 0.2);
  EXPECT_LT(std::abs(rest[1]), 0.2);
}

TEST(ActuatorDiskFlow, TiltedDiskPushesAirAgainstItsThrustAxis) {
  auto g = rectangular_rotor(kR, 4, 0.08);
  g.shaft_tilt_forward_rad = 0.4;  // thrust axis leans forward (-x): the wake goes aft (+x)
  DiskFlowSettings s = small_settings();
  s.max_steps = 120;
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  flow.run({state}, DiskLoadMode::uniform_thrust);
  // The force on the fluid is -T e_z: its sum over the cells points along -thrust axis with
  // magnitude T (the spread weights are normalised to the annulus area).
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const CellForce& f : flow.solver().forces())
    total += Eigen::Vector3d(f.force[0], f.force[1], f.force[2]);
  const double to_N = flow.units().cell_force_to_physical(1.0);
  total *= to_N;
  const Eigen::Vector3d axis = state.hub_frame().thrust_axis();
  // 120 steps of a fresh field: past the start-up ramp (one window, 60 steps), full load.
  EXPECT_NEAR(total.norm(), kThrust, 1e-6 * kThrust);
  EXPECT_NEAR(total.normalized().dot(-axis), 1.0, 1e-9);
  // The air below the hub moves along -axis: aft and down.
  const Eigen::Vector3d u = flow.velocity_m_s(g.position_m - 0.4 * axis);
  EXPECT_GT(u.dot(-axis), 0.0);
  EXPECT_GT(u.x(), 0.0);
}

TEST(ActuatorDiskFlow, RestartRoundTripContinuesIdentically) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.max_steps = 40;
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  ActuatorDiskFlow a(s, sea_level(), {g}, {kThrust});
  a.run({state}, DiskLoadMode::uniform_thrust);
  const auto file = temp_file("restart.bin");
  a.save_restart(file);
  const DiskFlowRun ra = a.run({state}, DiskLoadMode::uniform_thrust);
  ActuatorDiskFlow b(s, sea_level(), {g}, {kThrust});
  b.load_restart(file);
  const DiskFlowRun rb = b.run({state}, DiskLoadMode::uniform_thrust);
  std::filesystem::remove(file);
  EXPECT_EQ(ra.rotors[0].inflow_ratio_mean, rb.rotors[0].inflow_ratio_mean);
  EXPECT_EQ((ra.rotors[0].inflow.inflow_ratio - rb.rotors[0].inflow.inflow_ratio).abs().maxCoeff(),
            0.0);
  // VTK output in case-frame metres.
  const auto vti = temp_file("field.vti");
  b.write_vti(vti);
  ASSERT_TRUE(std::filesystem::exists(vti));
  EXPECT_GT(std::filesystem::file_size(vti), 1000u);
  std::filesystem::remove(vti);
  // A restart file of a different grid is refused.
  DiskFlowSettings other = s;
  other.cells_per_radius = 7;
  ActuatorDiskFlow c(other, sea_level(), {g}, {kThrust});
  a.save_restart(file);
  EXPECT_THROW(c.load_restart(file), LbmInputError);
  std::filesystem::remove(file);
}

// A hub sphere at the disk centre and a fuselage box under the disk (case frame, metres).
std::vector<DiskFlowBody> hub_and_fuselage() {
  return {DiskFlowBody{Sphere{{0.0, 0.0, 0.0}, 0.3 * kR}},
          DiskFlowBody{Box{{-0.8 * kR, -0.2 * kR, -0.7 * kR}, {1.0 * kR, 0.2 * kR, -0.3 * kR}}}};
}

// Sum of the z components of the solver's cell forces, in newtons.
double applied_force_z_N(const ActuatorDiskFlow& flow) {
  double sum = 0.0;
  for (const CellForce& f : flow.solver().forces())
    sum += flow.units().cell_force_to_physical(f.force[2]);
  return sum;
}

TEST(ActuatorDiskFlow, BodiesAreSolidsAndTheDiskForceStaysWhole) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.max_steps = 120;
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  ActuatorDiskFlow clean(s, sea_level(), {g}, {kThrust});
  clean.run({state}, DiskLoadMode::uniform_thrust);
  s.bodies = hub_and_fuselage();
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  // The lattice cells at the hub and in the fuselage are solid, the disk rim is fluid.
  auto cell_at = [&](const Eigen::Vector3d& x_m) {
    const Eigen::Vector3d c = flow.lattice_coordinates(x_m);
    return CellIndex{static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())),
                     static_cast<int>(std::lround(c.z()))};
  };
  EXPECT_FALSE(flow.solver().is_fluid(cell_at(Eigen::Vector3d::Zero())));
  EXPECT_FALSE(flow.solver().is_fluid(cell_at(Eigen::Vector3d(0.5 * kR, 0.0, -0.5 * kR))));
  EXPECT_TRUE(flow.solver().is_fluid(cell_at(Eigen::Vector3d(0.7 * kR, 0.0, 0.0))));
  const std::string described = flow.describe_boundaries();
  EXPECT_NE(described.find("body 1: box (-0.8, -0.2, -0.7) m .. (1, 0.2, -0.3) m, "),
            std::string::npos)
      << described;
  const DiskFlowRun run = flow.run({state}, DiskLoadMode::uniform_thrust);
  // The disk cells inside the hub sphere are dropped (0.1 R root, 0.3 R hub) and the others
  // renormalised: the fluid receives -T along the shaft exactly (rounding only) with and without
  // the bodies (the ramp is over after the 60-step window).
  EXPECT_LT(flow.forced_cells(), clean.forced_cells());
  EXPECT_NEAR(applied_force_z_N(flow), -kThrust, 1e-9 * kThrust);
  EXPECT_NEAR(applied_force_z_N(clean), -kThrust, 1e-9 * kThrust);
  for (const CellForce& f : flow.solver().forces())
    EXPECT_TRUE(flow.solver().is_fluid(f.cell));
  // The air in a body is at rest, and the wake pushes the fuselage down (its download).
  EXPECT_EQ(flow.velocity_m_s(Eigen::Vector3d(0.1 * kR, 0.0, -0.5 * kR)).norm(), 0.0);
  ASSERT_EQ(run.body_force_N.size(), 2u);
  EXPECT_LT(run.body_force_N[1].z(), 0.0);
  EXPECT_TRUE(run.body_force_N[0].allFinite());
  // A restart written without the bodies does not fit the lattice with them.
  const auto file = temp_file("clean.bin");
  clean.save_restart(file);
  EXPECT_THROW(flow.load_restart(file), LbmInputError);
  std::filesystem::remove(file);
}

TEST(ActuatorDiskFlow, BodiesAreCheckedAgainstTheLattice) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  auto message = [&](std::vector<DiskFlowBody> bodies) {
    DiskFlowSettings s = small_settings();
    s.bodies = std::move(bodies);
    s.bodies_file = "case.json";
    s.bodies_location = "/cfd/lbm/bodies";
    try {
      ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
    } catch (const LbmInputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Cells of 1/6 m, centres at multiples of 1/6 from the hub: a sphere of 0.02 m half-way
  // between centres holds none; a second body inside the first holds none of its own.
  const std::string small = message({DiskFlowBody{Sphere{{0.08, 0.08, 0.08}, 0.02}}});
  EXPECT_NE(small.find("case.json"), std::string::npos) << small;
  EXPECT_NE(small.find("/cfd/lbm/bodies/0"), std::string::npos) << small;
  EXPECT_NE(small.find("sphere at (0.08, 0.08, 0.08) m, radius 0.02 m"), std::string::npos)
      << small;
  const std::string inside = message({DiskFlowBody{Sphere{{0.0, 0.0, -1.0}, 0.5}},
                                      DiskFlowBody{Ellipsoid{{0.0, 0.0, -1.0}, {0.3, 0.2, 0.2}}}});
  EXPECT_NE(inside.find("/cfd/lbm/bodies/1"), std::string::npos) << inside;
  EXPECT_NE(inside.find("earlier body"), std::string::npos) << inside;
  const std::string flat = message({DiskFlowBody{Box{{0.0, 0.0, -1.0}, {1.0, 0.0, -0.5}}}});
  EXPECT_NE(flat.find("/cfd/lbm/bodies/0"), std::string::npos) << flat;
  EXPECT_NE(flat.find("upper > lower"), std::string::npos) << flat;
  EXPECT_EQ(message({DiskFlowBody{Ellipsoid{{0.0, 0.0, -1.0}, {0.5, 0.3, 0.3}}}}), "");
}

TEST(ActuatorDiskFlow, BladeElementModeReturnsComputedAirloads) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.max_steps = 60;
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  const auto state = disk_state(g, small_grid(), kOmega, kThrust, 0.12);
  const DiskFlowRun run = flow.run({state}, DiskLoadMode::blade_element);
  const auto& r = run.rotors[0];
  // c_CFD comes from the blade elements: positive normal force, nonzero torque, and the
  // thrust is the disk integral of the computed loads.
  EXPECT_GT(r.airloads.M2cn.minCoeff(), 0.0);
  EXPECT_GT(r.torque_Nm, 0.0);
  EXPECT_GT(r.thrust_N, 0.0);
  airloads::validate(r, state.grid, "test");
}

TEST(ActuatorDiskFlow, BadInputsAreInputErrors) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = small_settings();
  s.kernel_width_cells = 0.1;
  EXPECT_THROW(ActuatorDiskFlow(s, sea_level(), {g}, {kThrust}), LbmInputError);
  EXPECT_THROW(ActuatorDiskFlow(small_settings(), sea_level(), {g}, {}), LbmInputError);
  // Hover without a thrust estimate has no velocity scale.
  EXPECT_THROW(ActuatorDiskFlow(small_settings(), sea_level(), {g}, {0.0}), LbmInputError);
  ActuatorDiskFlow flow(small_settings(), sea_level(), {g}, {kThrust});
  auto moved = g;
  moved.position_m.x() += 0.5;
  EXPECT_THROW(
      flow.run({disk_state(moved, small_grid(), kOmega, kThrust)}, DiskLoadMode::uniform_thrust),
      LbmInputError);
  EXPECT_THROW(flow.run({}, DiskLoadMode::uniform_thrust), LbmInputError);
}

// Force-weighted standard deviation of the applied force along z (the disk normal in hover), in
// metres: the thickness of the spread disk as the fluid receives it.
double force_layer_thickness_m(const ActuatorDiskFlow& flow) {
  double w = 0.0, wz = 0.0, wzz = 0.0;
  for (const CellForce& f : flow.lattice().level(0).forces()) {
    const double z = flow.units().dx_m() * f.cell[2];
    w += f.force[2];
    wz += f.force[2] * z;
    wzz += f.force[2] * z * z;
  }
  return std::sqrt(wzz / w - (wz / w) * (wz / w));
}

TEST(ActuatorDiskFlow, AKernelWidthInMetresIsTheSameForceLayerOnEveryLattice) {
  // kernel_width_m = 0.25 R: 1.5 cells at 6 cells/R, 3 at 12. The fluid receives a Gaussian
  // layer of standard deviation 0.25 R on both (cut at 3 widths: 0.986 of it), where the width
  // in cells gives a layer half as thick on the finer lattice. Tolerance 2 %: the Gaussian
  // sampled at 1.5 cells per width has a second moment within 0.3 % of the continuous one; the
  // rest is the cut and the rounding of the layer's extent to cells.
  const auto g = rectangular_rotor(kR, 4, 0.08);
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  std::array<double, 2> metres{}, cells{};
  for (int k = 0; k < 2; ++k) {
    DiskFlowSettings s = small_settings();
    s.cells_per_radius = 6 * (k + 1);
    s.sponge_cells = 3 * (k + 1);
    s.max_steps = 2;
    s.kernel_width_m = 0.25 * kR;
    ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
    flow.run({state}, DiskLoadMode::uniform_thrust);
    metres[static_cast<std::size_t>(k)] = force_layer_thickness_m(flow);
    s.kernel_width_m = 0.0;
    s.kernel_width_cells = 1.5;
    ActuatorDiskFlow in_cells(s, sea_level(), {g}, {kThrust});
    in_cells.run({state}, DiskLoadMode::uniform_thrust);
    cells[static_cast<std::size_t>(k)] = force_layer_thickness_m(in_cells);
  }
  EXPECT_NEAR(metres[0], 0.986 * 0.25 * kR, 0.02 * 0.25 * kR);
  EXPECT_NEAR(metres[1], metres[0], 0.02 * metres[0]);
  EXPECT_NEAR(cells[1] / cells[0], 0.5, 0.02);
  // Thinner than half a cell of the lattice it is spread on: an input error naming the member.
  DiskFlowSettings thin = small_settings();
  thin.kernel_width_m = 0.05 * kR;  // 0.3 cells at 6 cells/R
  ActuatorDiskFlow flow(thin, sea_level(), {g}, {kThrust});
  try {
    flow.run({state}, DiskLoadMode::uniform_thrust);
    FAIL() << "a force layer of 0.3 cells was accepted";
  } catch (const LbmInputError& e) {
    EXPECT_NE(std::string(e.what()).find("kernel_width_m"), std::string::npos) << e.what();
  }
}

TEST(ActuatorDiskFlow, AReynoldsNumberKeepsThePhysicalViscosityOnEveryLattice) {
  // Hover: V_ref = v_h, u_ref = 2 v_h, so tau = 1/2 + 3 x 0.5 x cells x u_lat / Re; Re 180 at 6
  // and 12 cells/R with u_lat 0.1 gives tau 0.505 and 0.51, and the same nu_eff = V_ref R / Re.
  const auto g = rectangular_rotor(kR, 4, 0.08);
  std::array<double, 2> nu{};
  for (int k = 0; k < 2; ++k) {
    DiskFlowSettings s = small_settings();
    s.cells_per_radius = 6 * (k + 1);
    s.reynolds_number = 180.0;
    const ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
    const double v_h = flow.units().inputs().induced_velocity_m_s;
    EXPECT_NEAR(flow.units().inputs().relaxation_time, 0.5 + 0.005 * (k + 1), 1e-15);
    nu[static_cast<std::size_t>(k)] = flow.units().effective_viscosity_m2_s();
    EXPECT_NEAR(nu[static_cast<std::size_t>(k)], v_h * kR / 180.0, 1e-12 * v_h * kR);
  }
  EXPECT_NEAR(nu[1], nu[0], 1e-12 * nu[0]);
  // One that needs tau > 2 (a creeping flow) is an input error naming the member.
  DiskFlowSettings slow = small_settings();
  slow.reynolds_number = 0.5;
  try {
    ActuatorDiskFlow(slow, sea_level(), {g}, {kThrust});
    FAIL() << "Re 0.5 was accepted";
  } catch (const LbmInputError& e) {
    EXPECT_NE(std::string(e.what()).find("reynolds_number"), std::string::npos) << e.what();
  }
}

// A refined lattice around the disk: level 0 at 6 cells per radius, one level (12 cells per
// radius) over 3 x 3 x 1.5 R around the hub.
DiskFlowSettings refined_settings() {
  DiskFlowSettings s = small_settings();
  s.domain_R = Eigen::Vector3d(4.0, 4.0, 4.0);
  s.refinement.levels = 1;
  s.refinement.region_R = Eigen::Vector3d(3.0, 3.0, 1.5);
  return s;
}

// Sum over the levels of the z components of the cell forces, in newtons: a level-l cell force
// is 4^l times the level-0 lattice value of the same force (F dt_l^2 / (rho dx_l^4)).
double applied_force_z_all_levels_N(const ActuatorDiskFlow& flow) {
  double sum = 0.0;
  for (int l = 0; l < flow.lattice().levels(); ++l) {
    for (const CellForce& f : flow.lattice().level(l).forces())
      sum += flow.units().cell_force_to_physical(f.force[2]) / static_cast<double>(1 << (2 * l));
  }
  return sum;
}

TEST(ActuatorDiskFlow, RefinedDiskSitsOnTheFinestLevelWithItsWholeThrust) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = refined_settings();
  s.max_steps = 80;
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  ASSERT_EQ(flow.lattice().levels(), 2);
  const std::string described = flow.describe_boundaries();
  EXPECT_NE(described.find("refinement level 1: 36 x 36 x 18 cells"), std::string::npos)
      << described;
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  const DiskFlowRun run = flow.run({state}, DiskLoadMode::uniform_thrust);
  // Every forced cell is on level 1, and the fluid there receives -T along the shaft (the
  // 60-step ramp is over): the weights are renormalised to the annulus on that level.
  EXPECT_TRUE(flow.lattice().level(0).forces().empty());
  EXPECT_EQ(flow.forced_cells(), flow.lattice().level(1).forces().size());
  EXPECT_NEAR(applied_force_z_all_levels_N(flow), -kThrust, 1e-9 * kThrust);
  // The disk drives air down through it, sampled on level 1.
  EXPECT_GT(run.rotors[0].inflow_ratio_mean, 0.0);
  EXPECT_LT(flow.velocity_m_s(Eigen::Vector3d(0.5 * kR, 0.0, -0.1 * kR)).z(), 0.0);
  // MLUPS counts the real cell updates: 18^3 ... per level-0 step plus twice level 1's cells.
  EXPECT_GT(run.mlups, 0.0);
}

TEST(ActuatorDiskFlow, RefinedRestartAndVtkWriteOneFilePerLevel) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  DiskFlowSettings s = refined_settings();
  s.max_steps = 30;
  const auto state = disk_state(g, small_grid(), kOmega, kThrust);
  ActuatorDiskFlow a(s, sea_level(), {g}, {kThrust});
  a.run({state}, DiskLoadMode::uniform_thrust);
  const auto file = temp_file("refined_restart.bin");
  a.save_restart(file);
  const DiskFlowRun ra = a.run({state}, DiskLoadMode::uniform_thrust);
  ActuatorDiskFlow b(s, sea_level(), {g}, {kThrust});
  b.load_restart(file);
  const DiskFlowRun rb = b.run({state}, DiskLoadMode::uniform_thrust);
  EXPECT_EQ(ra.rotors[0].inflow_ratio_mean, rb.rotors[0].inflow_ratio_mean);
  // A uniform lattice's file (no covered box) does not load into the refined one.
  DiskFlowSettings u = s;
  u.refinement.levels = 0;
  ActuatorDiskFlow c(u, sea_level(), {g}, {kThrust});
  c.save_restart(file);
  EXPECT_THROW(a.load_restart(file), LbmInputError);
  std::filesystem::remove(file);
  std::filesystem::remove(RefinedLattice::level_path(file, 1));
  const auto vti = temp_file("refined.vti");
  b.write_vti(vti);
  const auto vti1 = ActuatorDiskFlow::level_vti_path(vti, 1);
  EXPECT_EQ(vti1.filename().string(), "rotorcouple_disk_flow_refined.level1.vti");
  ASSERT_TRUE(std::filesystem::exists(vti));
  ASSERT_TRUE(std::filesystem::exists(vti1));
  EXPECT_GT(std::filesystem::file_size(vti1), 1000u);
  std::filesystem::remove(vti);
  std::filesystem::remove(vti1);
}

TEST(ActuatorDiskFlow, RefinedRegionsThatDoNotFitAreInputErrors) {
  const auto g = rectangular_rotor(kR, 4, 0.08);
  // Too large for the box: named by the location given with the settings.
  DiskFlowSettings s = refined_settings();
  s.refinement.region_R = Eigen::Vector3d(3.8, 3.0, 1.5);
  s.refinement.file = "case.json";
  s.refinement.location = "/cfd/lbm/refinement";
  try {
    ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
    ADD_FAILURE() << "a region larger than the box was accepted";
  } catch (const LbmInputError& e) {
    EXPECT_NE(std::string(e.what()).find("/cfd/lbm/refinement/region_R"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("case.json"), std::string::npos) << e.what();
  }
  // Too small for the disk (2 R at 12 cells per radius: the ramp and the cell of margin stick
  // out): the run says so instead of cutting the disk.
  s = refined_settings();
  s.refinement.region_R = Eigen::Vector3d(2.0, 2.0, 1.5);
  ActuatorDiskFlow flow(s, sea_level(), {g}, {kThrust});
  EXPECT_THROW(
      flow.run({disk_state(g, small_grid(), kOmega, kThrust)}, DiskLoadMode::uniform_thrust),
      LbmInputError);
  // Bodies and refinement together are not supported yet.
  s = refined_settings();
  s.bodies = hub_and_fuselage();
  EXPECT_THROW(ActuatorDiskFlow(s, sea_level(), {g}, {kThrust}), LbmInputError);
}

}  // namespace
}  // namespace rotorcouple::lbm
