// Glue from a case and a rotor solution to the CFD adapter interface (coupler/cfd_setup.hpp):
// the exchange grid, the free stream, the rotor disk state and the adapter for the cfd block.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "airloads/angle_units.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "solvers/fv/fv_error.hpp"
#include "solvers/lbm/lbm_error.hpp"
#include "tests/coupler/coupler_test_support.hpp"

using namespace rotorcouple;
using namespace rotorcouple::coupler;

namespace {

using rotorcouple::airloads::rad_per_deg;
using rotorcouple::coupler::test::data_dir;
using rotorcouple::coupler::test::source_dir;
const std::filesystem::path setup_case_path =
    source_dir / "examples" / "caradonna-tung" / "cfd-setup.json";

// Caradonna-Tung geometry (examples/caradonna-tung/hover-8deg.json) in a 20 m/s free stream at
// a 6 deg disk angle, coarse discretisation; `cfd` is the cfd block.
std::string case_text(const std::string& spacing = "cosine",
                      const std::string& cfd = R"({"solver": "lbm"})") {
  return R"({"name": "cfd-setup",
    "atmosphere": {"altitude_m": 0.0, "temperature_offset_K": 0.89},
    "flight": {"speed_m_s": 20.0, "disk_angle_deg": 6.0},
    "rotors": [{"name": "main", "blades": 2, "radius_m": 1.143, "root_cutout_m": 0.2286,
      "rpm": 1250, "controls": {"collective_deg": 8.0, "cyclic_cos_deg": 1.0, "cyclic_sin_deg": -2.0},
      "hub": {"type": "hingeless", "flap_hinge_offset_m": 0.0, "flap_spring_Nm_rad": 115000.0,
              "precone_deg": 0.5},
      "blade": {"lock_number": 3.0, "sections": [
        {"r_R": 0.2, "chord_m": 0.1905, "airfoil": "naca0012"},
        {"r_R": 1.0, "chord_m": 0.1905, "airfoil": "naca0012"}]},
      "airfoils": {"naca0012": "../data/naca0012.c81"},
      "tip_loss": {"model": "tanh", "l": 0.95}}],
    "comprehensive": {"inflow": "uniform", "azimuth_steps": 24, "radial_elements": 10,
                      "radial_spacing": ")" +
         spacing + R"("},
    "cfd": )" +
         cfd + "}";
}

Case parse(const std::string& text) {
  return parse_case(text, setup_case_path);
}

comprehensive::RotorSolution solve(const Case& c, const std::optional<airloads::DiskGrid>& grid) {
  const std::vector<comprehensive::RotorModel> models = make_rotor_models(c);
  comprehensive::SolveOptions options;
  options.output_grid = grid;
  return models[0].solve(rotor_controls(c.rotors[0]), rotor_flight_condition(c, 0), options);
}

// Building a flow of type Flow from `settings` must fail with an Error that names the case file,
// `location` and `value`, and says the body must hold `expected` (a body outside the domain is
// known only once the grid exists, and reported by its pointer in the case file).
template <class Flow, class Error, class Settings>
void expect_body_rejected(const Settings& settings, const airloads::FlowConditions& flow,
                          const std::vector<airloads::RotorGeometry>& rotors,
                          const std::string& location, const std::string& value,
                          const std::string& expected) {
  try {
    const Flow flow_with_lost_body(settings, flow, rotors, {300.0});
    ADD_FAILURE() << "a body outside the domain was accepted: " << value;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), setup_case_path.string());
    EXPECT_EQ(e.location(), location);
    EXPECT_EQ(e.value(), value);
    EXPECT_NE(e.expected().find(expected), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(CfdSetup, ExchangeGridRunsFromTheRootCutoutToTheTipAsTheComprehensiveBlockSays) {
  for (const std::string spacing : {"cosine", "uniform"}) {
    const Case c = parse(case_text(spacing));
    const airloads::DiskGrid g = exchange_grid(c, 0);
    EXPECT_EQ(g.n_r(), 10u);
    EXPECT_EQ(g.n_psi(), 24u);
    const double root = 0.2286 / 1.143;
    const auto expected = spacing == "cosine" ? airloads::DiskGrid::cosine(root, 1.0, 10, 24)
                                              : airloads::DiskGrid::uniform(root, 1.0, 10, 24);
    EXPECT_TRUE(g == expected) << spacing;
    EXPECT_DOUBLE_EQ(g.root_r_R(), root);
    EXPECT_DOUBLE_EQ(g.tip_r_R(), 1.0);
  }
  // Cosine spacing clusters the stations at both ends: the first interval is smaller than the
  // middle one.
  const airloads::DiskGrid g = exchange_grid(parse(case_text("cosine")), 0);
  EXPECT_LT(g.r_R(1) - g.r_R(0), g.r_R(5) - g.r_R(4));
}

TEST(CfdSetup, ExchangeGridNeedsARootCutout) {
  std::string text = case_text();
  text.replace(text.find("\"root_cutout_m\": 0.2286"), 23, "\"root_cutout_m\": 0.0");
  text.replace(text.find("\"r_R\": 0.2,"), 11, "\"r_R\": 0.0,");
  const Case c = parse(text);
  try {
    exchange_grid(c, 0);
    FAIL() << "a grid with a station at r = 0";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/rotors/0/root_cutout_m");
    EXPECT_EQ(e.file(), setup_case_path.string());
  }
}

TEST(CfdSetup, FlowConditionsUseTheGivenDiskAngle) {
  const Case c = parse(case_text());
  // A trimmed shaft angle of -3 deg instead of the case's 6 deg: V (cos a, 0, -sin a), the
  // convention of FlightCondition::wind_m_s (positive a sends the air down through the disk).
  const airloads::FlowConditions f = flow_conditions(c, -3.0 * rad_per_deg);
  EXPECT_NEAR(f.wind_m_s.x(), 20.0 * std::cos(3.0 * rad_per_deg), 1e-12);
  EXPECT_EQ(f.wind_m_s.y(), 0.0);
  EXPECT_NEAR(f.wind_m_s.z(), 20.0 * std::sin(3.0 * rad_per_deg), 1e-12);
  EXPECT_EQ(f.atmosphere.density_kg_m3, c.atmosphere.state.density_kg_m3);
  EXPECT_EQ(f.atmosphere.speed_of_sound_m_s, c.atmosphere.state.speed_of_sound_m_s);
  // At the case's own angle it is the case's wind.
  EXPECT_TRUE(flow_conditions(c, c.flight.disk_angle_rad).wind_m_s.isApprox(c.flight.wind_m_s()));
}

TEST(CfdSetup, RotorDiskStateCarriesTheSolutionOnTheExchangeGrid) {
  const Case c = parse(case_text());
  const airloads::DiskGrid grid = exchange_grid(c, 0);
  const comprehensive::RotorSolution s = solve(c, grid);
  const airloads::RotorDiskState state = rotor_disk_state(c, 0, s, grid);
  EXPECT_NO_THROW(airloads::validate(state, "test"));
  EXPECT_EQ(state.geometry.name, "main");
  EXPECT_EQ(state.geometry.blades, 2);
  EXPECT_EQ(state.omega_rad_s, c.rotors[0].omega_rad_s);
  EXPECT_EQ(state.airfoils.count("naca0012"), 1u);
  EXPECT_EQ(state.tip_loss.model(), airloads::TipLossModel::tanh);
  EXPECT_DOUBLE_EQ(state.collective_rad, 8.0 * rad_per_deg);
  EXPECT_DOUBLE_EQ(state.cyclic_cos_rad, 1.0 * rad_per_deg);
  EXPECT_DOUBLE_EQ(state.cyclic_sin_rad, -2.0 * rad_per_deg);
  EXPECT_EQ(state.coning_rad, s.flap_rad.mean());
  EXPECT_EQ(state.flap_cos_rad, s.flap_rad.cos1());
  EXPECT_EQ(state.flap_sin_rad, s.flap_rad.sin1());
  EXPECT_EQ(state.thrust_N, s.thrust_N);
  EXPECT_TRUE(state.grid == grid);
  EXPECT_TRUE((state.total_airloads.M2cn == s.total_airloads->M2cn).all());
  EXPECT_TRUE((state.inflow.inflow_ratio == s.inflow->inflow_ratio).all());
  EXPECT_TRUE((state.motion.pitch_rad.values == s.sections->pitch_rad.values).all());
  EXPECT_TRUE((state.motion.flap_rate_rad_s.values == s.sections->flap_rate_rad_s.values).all());
  EXPECT_TRUE((state.motion.perpendicular_velocity_m_s.values ==
               s.sections->perpendicular_velocity_m_s.values)
                  .all());
  // Forward flight at 6 deg: the free stream adds to U_T on the advancing side (psi = 90 deg,
  // k = 6 of 24) and subtracts on the retreating side.
  EXPECT_GT(state.motion.tangential_velocity_m_s.values(5, 6),
            state.motion.tangential_velocity_m_s.values(5, 18));
}

TEST(CfdSetup, RotorDiskStateRejectsASolutionOnAnotherGridOrWithoutMaps) {
  const Case c = parse(case_text());
  const airloads::DiskGrid grid = exchange_grid(c, 0);
  try {
    rotor_disk_state(c, 0, solve(c, std::nullopt), grid);
    FAIL() << "a solution without maps accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/rotors/0");
    EXPECT_NE(e.value().find("without"), std::string::npos) << e.what();
  }
  const airloads::DiskGrid other = airloads::DiskGrid::uniform(0.2, 1.0, 10, 24);
  try {
    rotor_disk_state(c, 0, solve(c, other), grid);
    FAIL() << "a solution on a uniform grid accepted for a cosine exchange grid";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/rotors/0");
    EXPECT_NE(e.expected().find(grid.describe()), std::string::npos) << e.what();
  }
}

TEST(CfdSetup, LbmAdapterSettingsCarryEveryCaseKey) {
  // tests/data/cases/full.json sets every /cfd/lbm key to a non-default value.
  const Case c = load_case(data_dir / "cases/full.json");
  const adapters::LbmAdapterSettings s = lbm_adapter_settings(c, lbm::DiskLoadMode::airload_map);
  EXPECT_EQ(s.load_mode, lbm::DiskLoadMode::airload_map);
  const LbmSettings& in = *c.cfd.lbm;
  const lbm::DiskFlowSettings& f = s.flow;
  EXPECT_EQ(f.cells_per_radius, 12);
  EXPECT_TRUE(f.domain_R.isApprox(Eigen::Vector3d(5.0, 5.0, 8.0)));
  EXPECT_EQ(f.max_lattice_velocity, 0.08);
  EXPECT_EQ(f.steady_tolerance, 1e-3);
  EXPECT_EQ(f.max_steps, 5000);
  EXPECT_EQ(f.precision, lbm::Precision::Float);
  EXPECT_EQ(f.kernel_width_cells, 2.0);
  EXPECT_EQ(f.relaxation_time, in.relaxation_time);
  EXPECT_EQ(f.relaxation_time, 0.52);
  EXPECT_EQ(f.smagorinsky_constant, 0.12);
  EXPECT_EQ(f.boundaries, lbm::DomainBoundaries::wind_tunnel_free_slip);
  EXPECT_EQ(f.sponge_cells, 6);
  EXPECT_EQ(f.sponge_strength, 0.4);
  EXPECT_EQ(f.steady_window_steps, 400);
  EXPECT_EQ(f.sample_interval_steps, 5);
  EXPECT_EQ(f.load_update_interval_steps, 20);
  EXPECT_EQ(f.load_relaxation, 0.5);
  EXPECT_EQ(f.threads, 2);
  EXPECT_EQ(f.refinement.levels, 0);  // full.json has bodies, which refinement does not take
  EXPECT_TRUE(f.refinement.region_R.isApprox(Eigen::Vector3d(3.0, 3.0, 2.0)));
  EXPECT_EQ(c.cfd.load.mode, CfdLoadMode::uniform);
}

TEST(CfdSetup, LbmRefinementKeysReachTheFlowAndBadOnesNameTheirPointer) {
  const Case c = parse(case_text(
      "cosine",
      R"({"solver": "lbm", "lbm": {"refinement": {"levels": 2, "region_R": [3, 3.5, 2]}}})"));
  const lbm::DiskFlowSettings f = lbm_adapter_settings(c, lbm::DiskLoadMode::uniform_thrust).flow;
  EXPECT_EQ(f.refinement.levels, 2);
  EXPECT_TRUE(f.refinement.region_R.isApprox(Eigen::Vector3d(3.0, 3.5, 2.0)));
  EXPECT_EQ(f.refinement.location, "/cfd/lbm/refinement");
  EXPECT_EQ(f.refinement.key("region_R"), "/cfd/lbm/refinement/region_R");
  // Defaults: one level, 2.5 x 2.5 x 1.5 R; no block: uniform.
  const Case d = parse(case_text("cosine", R"({"solver": "lbm", "lbm": {"refinement": {}}})"));
  EXPECT_EQ(lbm_adapter_settings(d, lbm::DiskLoadMode::uniform_thrust).flow.refinement.levels, 1);
  const Case u = parse(case_text("cosine", R"({"solver": "lbm"})"));
  EXPECT_EQ(lbm_adapter_settings(u, lbm::DiskLoadMode::uniform_thrust).flow.refinement.levels, 0);
  auto rejected_at = [](const std::string& lbm_block, const std::string& pointer) {
    try {
      parse(case_text("cosine", R"({"solver": "lbm", "lbm": )" + lbm_block + "}"));
      ADD_FAILURE() << "accepted " << lbm_block;
    } catch (const CaseError& e) {
      EXPECT_EQ(e.location().rfind(pointer, 0), 0u) << e.what();
    }
  };
  rejected_at(R"({"refinement": {"levels": 4}})", "/cfd/lbm/refinement/levels");
  rejected_at(R"({"refinement": {"region_R": [3, 0, 2]}})", "/cfd/lbm/refinement/region_R");
  rejected_at(R"({"refinement": {"level": 1}})", "/cfd/lbm/refinement");
  rejected_at(R"({"refinement": {"levels": 1},
      "bodies": [{"type": "sphere", "centre_m": [0, 0, 0], "radius_m": 0.1}]})",
              "/cfd/lbm/refinement");
}

TEST(CfdSetup, ActuatorLineKeysReachTheFlowAndBadOnesNameTheirPointer) {
  const Case c =
      parse(case_text("cosine", R"({"solver": "lbm", "lbm": {"rotor_model": "actuator-line",
      "actuator_line": {"kernel": "isotropic-gaussian", "kernel_width_cells": 1.5,
      "sampling": "chord-disk", "tip_loss": false,
      "smoothing_correction": {"optimal_core_chords": 0.3, "relaxation": 0.2},
      "tip_cells_per_step": 0.25, "max_revolutions": 8, "average_revolutions": 2,
      "periodic_tolerance": 0.01}}})"));
  const lbm::DiskFlowSettings f = lbm_adapter_settings(c, lbm::DiskLoadMode::blade_element).flow;
  EXPECT_EQ(f.rotor_model, lbm::RotorModel::actuator_line);
  EXPECT_EQ(f.line.kernel.type, lbm::ProjectionKernelType::isotropic_gaussian);
  EXPECT_EQ(f.line.kernel.width, 1.5);
  EXPECT_EQ(f.line.sampling.method, lbm::VelocitySampling::chord_disk);
  EXPECT_FALSE(f.line.tip_loss);
  EXPECT_TRUE(f.line.filtered_lifting_line);  // the model's default
  EXPECT_EQ(f.line.optimal_width_chords, 0.3);
  EXPECT_EQ(f.line.correction_relaxation, 0.2);
  EXPECT_EQ(f.line.tip_cells_per_step, 0.25);
  EXPECT_EQ(f.line.max_revolutions, 8);
  EXPECT_EQ(f.line.average_revolutions, 2);
  EXPECT_EQ(f.line.periodic_tolerance, 0.01);
  // The time step's speed: the case rotor's tip speed plus the flight speed.
  EXPECT_DOUBLE_EQ(f.line.blade_speed_m_s, c.rotors.at(0).tip_speed_m_s() + c.flight.speed_m_s);
  EXPECT_GT(c.flight.speed_m_s, 0.0);
  // Defaults: the disk; lines with the anisotropic kernel and the correction on.
  const Case d = parse(case_text("cosine", R"({"solver": "lbm"})"));
  EXPECT_EQ(lbm_adapter_settings(d, lbm::DiskLoadMode::blade_element).flow.rotor_model,
            lbm::RotorModel::disk);
  auto rejected_at = [](const std::string& cfd, const std::string& pointer) {
    try {
      parse(case_text("cosine", cfd));
      ADD_FAILURE() << "accepted " << cfd;
    } catch (const CaseError& e) {
      EXPECT_EQ(e.location().rfind(pointer, 0), 0u) << e.what();
    }
  };
  rejected_at(R"({"solver": "lbm", "lbm": {"actuator_line": {}}})", "/cfd/lbm/actuator_line");
  rejected_at(R"({"solver": "lbm", "lbm": {"rotor_model": "actuator-line",
      "actuator_line": {"average_revolutions": 30}}})",
              "/cfd/lbm/actuator_line/average_revolutions");
  rejected_at(R"({"solver": "lbm", "lbm": {"rotor_model": "actuator-line",
      "actuator_line": {"tip_cells_per_step": 1.5}}})",
              "/cfd/lbm/actuator_line/tip_cells_per_step");
  rejected_at(R"({"solver": "lbm", "lbm": {"rotor_model": "actuator-line",
      "actuator_line": {"smoothing_correction": {"model": "vortex"}}}})",
              "/cfd/lbm/actuator_line/smoothing_correction/model");
  rejected_at(R"({"solver": "lbm", "lbm": {"rotor_model": "actuator-line",
      "refinement": {"levels": 1}}})",
              "/cfd/lbm/refinement");
  rejected_at(R"({"solver": "lbm", "tip_treatment": {"model": "lift-factor"},
      "lbm": {"rotor_model": "actuator-line"}})",
              "/cfd/tip_treatment");
}

TEST(CfdSetup, TheDiskSmoothingInRadiiBecomesMetresOfTheLargestRotor) {
  // case_text's rotor has R = 1.143 m.
  const Case lbm = parse(
      case_text("cosine", R"({"solver": "lbm", "lbm": {"cells_per_radius": 8, "kernel_width_R": 0.1,
      "edge_ramp_R": 0.125}})"));
  const lbm::DiskFlowSettings l = lbm_adapter_settings(lbm, lbm::DiskLoadMode::blade_element).flow;
  EXPECT_DOUBLE_EQ(l.kernel_width_m, 0.1 * 1.143);
  EXPECT_DOUBLE_EQ(l.edge_ramp_m, 0.125 * 1.143);
  const Case fv = parse(
      case_text("cosine", R"({"solver": "fv", "fv": {"cells_per_radius": 8, "kernel_width_R": 0.1,
      "edge_ramp_R": 0.125}})"));
  const fv::DiskFlowSettings f = fv_adapter_settings(fv, fv::DiskLoadMode::uniform_thrust).flow;
  EXPECT_DOUBLE_EQ(f.kernel_width_m, 0.1 * 1.143);
  EXPECT_DOUBLE_EQ(f.edge_ramp_m, 0.125 * 1.143);
  // The defaults stay in cells.
  const lbm::DiskFlowSettings d =
      lbm_adapter_settings(parse(case_text("cosine", R"({"solver": "lbm"})")),
                           lbm::DiskLoadMode::blade_element)
          .flow;
  EXPECT_EQ(d.kernel_width_m, 0.0);
  EXPECT_EQ(d.edge_ramp_m, 0.0);
  // Both widths given, or a layer thinner than half a cell of the finest level: errors at the key.
  auto location = [&](const std::string& cfd) {
    try {
      parse(case_text("cosine", cfd));
    } catch (const CaseError& e) {
      return e.location();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(
      location(R"({"solver": "lbm", "lbm": {"kernel_width_cells": 1, "kernel_width_R": 0.1}})"),
      "/cfd/lbm/kernel_width_cells");
  EXPECT_EQ(
      location(R"({"solver": "lbm", "lbm": {"cells_per_radius": 8, "kernel_width_R": 0.05}})"),
      "/cfd/lbm/kernel_width_R");
  EXPECT_EQ(location(R"({"solver": "lbm", "lbm": {"cells_per_radius": 8, "kernel_width_R": 0.05,
      "refinement": {"levels": 1}}})"),
            "accepted");  // 0.8 cells of the 16-cell finest level
  EXPECT_EQ(location(R"({"solver": "fv", "fv": {"cells_per_radius": 8, "kernel_width_R": 0.05}})"),
            "/cfd/fv/kernel_width_R");
  // The LBM's viscosity as a Reynolds number, or as tau, not both.
  const Case re =
      parse(case_text("cosine", R"({"solver": "lbm", "lbm": {"reynolds_number": 180}})"));
  EXPECT_EQ(lbm_adapter_settings(re, lbm::DiskLoadMode::blade_element).flow.reynolds_number, 180.0);
  EXPECT_EQ(
      location(R"({"solver": "lbm", "lbm": {"reynolds_number": 180, "relaxation_time": 0.51}})"),
      "/cfd/lbm/relaxation_time");
}

TEST(CfdSetup, FvAdapterSettingsCarryTheSolverKeys) {
  const Case c = parse(case_text("cosine", R"({"solver": "fv", "fv": {"reynolds_number": 250,
      "convection": "upwind", "smagorinsky_constant": 0.17,
      "boundaries": "wind-tunnel-no-slip", "kernel_width_cells": 1.25}})"));
  const fv::DiskFlowSettings f = fv_adapter_settings(c, fv::DiskLoadMode::uniform_thrust).flow;
  EXPECT_EQ(f.reynolds_number, 250.0);
  EXPECT_EQ(f.convection, fv::ConvectionScheme::upwind);
  EXPECT_EQ(f.smagorinsky_constant, 0.17);
  EXPECT_EQ(f.boundaries, fv::DomainBoundaries::wind_tunnel_no_slip);
  EXPECT_EQ(f.kernel_width_cells, 1.25);
  try {
    parse(case_text("cosine", R"({"solver": "fv", "fv": {"convection": "quick"}})"));
    FAIL() << "an unknown convection scheme was accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/cfd/fv/convection");
  }
}

TEST(CfdSetup, FvBodiesReachTheSolverAndABodyThatBlocksNoCellIsNamedByItsCasePointer) {
  // A hub sphere at the hub (0, 0, 0) and a fuselage box below the disk, case frame, metres.
  const std::string fv_block = R"({"solver": "fv", "fv": {"cells_per_radius": 4,
      "domain_R": [4, 4, 6], "bodies": [
        {"type": "sphere", "centre_m": [0.0, 0.0, 0.0], "radius_m": 0.3},
        {"type": "box", "lower_m": [-1.2, -0.25, -0.9], "upper_m": [1.2, 0.25, -0.3]}]}})";
  const Case c = parse(case_text("cosine", fv_block));
  const fv::DiskFlowSettings f = fv_adapter_settings(c, fv::DiskLoadMode::blade_element).flow;
  ASSERT_EQ(f.bodies.size(), 2u);
  const auto* sphere = std::get_if<fv::SolidSphere>(&f.bodies[0]);
  ASSERT_NE(sphere, nullptr);
  EXPECT_EQ(sphere->centre_m, Eigen::Vector3d(0.0, 0.0, 0.0));
  EXPECT_EQ(sphere->radius_m, 0.3);
  const auto* box = std::get_if<fv::SolidBox>(&f.bodies[1]);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->lower_m, Eigen::Vector3d(-1.2, -0.25, -0.9));
  EXPECT_EQ(box->upper_m, Eigen::Vector3d(1.2, 0.25, -0.3));
  EXPECT_EQ(f.bodies_file, setup_case_path.string());
  EXPECT_EQ(f.bodies_location, "/cfd/fv/bodies");

  // The solver blocks exactly the cells whose centres lie inside a body as the case states it
  // (h = R/4 = 0.286 m with a face on the hub: the sphere of 0.3 m holds the 8 cells around the
  // hub, whose centres are 0.247 m from it).
  const std::vector<airloads::RotorGeometry> rotors{c.rotors[0].geometry};
  const airloads::FlowConditions flow = flow_conditions(c, c.flight.disk_angle_rad);
  const fv::ActuatorDiskFlow solid(f, flow, rotors, {300.0});
  const fv::Grid& grid = solid.grid();
  const fv::SolidMask& mask = solid.solver().solid();
  ASSERT_EQ(mask.size(), grid.cells());
  std::size_t in_sphere = 0;
  std::size_t in_box = 0;
  std::size_t cell = 0;
  for (int k = 0; k < grid.n(2); ++k) {
    for (int j = 0; j < grid.n(1); ++j) {
      for (int i = 0; i < grid.n(0); ++i, ++cell) {
        const Eigen::Vector3d x = grid.centre(i, j, k);
        const bool sphere_cell = x.norm() <= 0.3;
        const bool box_cell =
            std::abs(x.x()) <= 1.2 && std::abs(x.y()) <= 0.25 && x.z() >= -0.9 && x.z() <= -0.3;
        in_sphere += sphere_cell ? 1 : 0;
        in_box += box_cell ? 1 : 0;
        EXPECT_EQ(mask[cell] != 0, sphere_cell || box_cell) << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_EQ(in_sphere, 8u);
  EXPECT_GT(in_box, 0u);

  // A box moved out of the domain blocks no cell: known only once the grid exists, and reported
  // as the case's /cfd/fv/bodies/1 in the case file (what `rotorcouple cfd` and `run` print).
  std::string outside = fv_block;
  outside.replace(outside.find("[-1.2, -0.25, -0.9]"), 19, "[40.0, -0.25, -0.9]");
  outside.replace(outside.find("[1.2, 0.25, -0.3]"), 17, "[41.0, 0.25, -0.3]");
  const fv::DiskFlowSettings lost =
      fv_adapter_settings(parse(case_text("cosine", outside)), fv::DiskLoadMode::blade_element)
          .flow;
  expect_body_rejected<fv::ActuatorDiskFlow, fv::FvInputError>(
      lost, flow, rotors, "/cfd/fv/bodies/1", "box (40, -0.25, -0.9) .. (41, 0.25, -0.3) m",
      "at least one cell centre");
}

TEST(CfdSetup, LbmBodiesReachTheLatticeAndABodyThatHoldsNoCellIsNamedByItsCasePointer) {
  // A hub sphere with an interpolated wall and a fuselage ellipsoid below the disk, case frame,
  // metres.
  const std::string lbm_block = R"({"solver": "lbm", "lbm": {"cells_per_radius": 4,
      "domain_R": [4, 4, 6], "bodies": [
        {"type": "sphere", "centre_m": [0.0, 0.0, 0.0], "radius_m": 0.3,
         "wall": "interpolated-bounce-back"},
        {"type": "ellipsoid", "centre_m": [0.0, 0.0, -0.6], "semi_axes_m": [1.2, 0.25, 0.3]}]}})";
  const Case c = parse(case_text("cosine", lbm_block));
  const lbm::DiskFlowSettings f = lbm_adapter_settings(c, lbm::DiskLoadMode::blade_element).flow;
  ASSERT_EQ(f.bodies.size(), 2u);
  const auto* sphere = std::get_if<lbm::Sphere>(&f.bodies[0].shape_m);
  ASSERT_NE(sphere, nullptr);
  EXPECT_EQ(sphere->radius, 0.3);
  EXPECT_EQ(f.bodies[0].wall, lbm::SolidWall::InterpolatedBounceBack);
  const auto* ellipsoid = std::get_if<lbm::Ellipsoid>(&f.bodies[1].shape_m);
  ASSERT_NE(ellipsoid, nullptr);
  EXPECT_EQ(ellipsoid->centre, (lbm::Vec3{0.0, 0.0, -0.6}));
  EXPECT_EQ(ellipsoid->semi_axes, (lbm::Vec3{1.2, 0.25, 0.3}));
  EXPECT_EQ(f.bodies[1].wall, lbm::SolidWall::HalfwayBounceBack);
  EXPECT_EQ(f.bodies_file, setup_case_path.string());
  EXPECT_EQ(f.bodies_location, "/cfd/lbm/bodies");

  // The lattice's solid cells are those whose centres lie inside a body as the case states it.
  const std::vector<airloads::RotorGeometry> rotors{c.rotors[0].geometry};
  const airloads::FlowConditions flow = flow_conditions(c, c.flight.disk_angle_rad);
  const lbm::ActuatorDiskFlow solid(f, flow, rotors, {300.0});
  const lbm::GridSize n = solid.grid_size();
  const double dx = solid.units().dx_m();
  std::size_t solid_cells = 0;
  for (int k = 0; k < n.nz; ++k) {
    for (int j = 0; j < n.ny; ++j) {
      for (int i = 0; i < n.nx; ++i) {
        const Eigen::Vector3d x = solid.origin_m() + dx * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d e =
            (x - Eigen::Vector3d(0.0, 0.0, -0.6)).cwiseQuotient(Eigen::Vector3d(1.2, 0.25, 0.3));
        const bool inside = x.norm() <= 0.3 || e.squaredNorm() <= 1.0;
        solid_cells += inside ? 1 : 0;
        EXPECT_EQ(!solid.solver().is_fluid({i, j, k}), inside) << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_GT(solid_cells, 0u);

  // A sphere moved out of the box holds no cell: known only once the lattice exists, and
  // reported as the case's /cfd/lbm/bodies/0 in the case file.
  std::string outside = lbm_block;
  outside.replace(outside.find("[0.0, 0.0, 0.0]"), 15, "[40.0, 0.0, 0.0]");
  const lbm::DiskFlowSettings lost =
      lbm_adapter_settings(parse(case_text("cosine", outside)), lbm::DiskLoadMode::blade_element)
          .flow;
  expect_body_rejected<lbm::ActuatorDiskFlow, lbm::LbmInputError>(
      lost, flow, rotors, "/cfd/lbm/bodies/0", "sphere at (40, 0, 0) m, radius 0.3 m",
      "at least one lattice cell centre");
}

TEST(CfdSetup, CfdLoadBlockIsValidated) {
  const std::string lbm = R"({"solver": "lbm", "load": )";
  EXPECT_EQ(parse(case_text("cosine", R"({"solver": "lbm"})")).cfd.load.mode,
            CfdLoadMode::blade_element);
  const Case uniform = parse(case_text("cosine", lbm + R"({"mode": "uniform", "thrust_N": 250}})"));
  EXPECT_EQ(uniform.cfd.load.mode, CfdLoadMode::uniform);
  EXPECT_EQ(uniform.cfd.load.thrust_N, 250.0);
  try {
    parse(case_text("cosine", lbm + R"({"mode": "trim-airloads", "thrust_N": 250}})"));
    FAIL() << "thrust_N accepted with a prescribed airload map";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/cfd/load/thrust_N");
  }
}

TEST(CfdSetup, MakeCfdAdapterBuildsTheLbmMemoryAdapter) {
  const auto adapter = make_cfd_adapter(parse(case_text()));
  ASSERT_NE(adapter, nullptr);
  EXPECT_EQ(adapter->name(), "lbm (memory)");
  const auto* lbm_adapter = dynamic_cast<const adapters::LbmMemoryAdapter*>(adapter.get());
  ASSERT_NE(lbm_adapter, nullptr);
  // Coupled runs let the CFD evaluate its own loads.
  EXPECT_EQ(lbm_adapter->settings().load_mode, lbm::DiskLoadMode::blade_element);
  try {
    make_cfd_adapter(parse(case_text("cosine", R"({"solver": "none"})")));
    FAIL() << "an adapter for a case without CFD";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.location(), "/cfd/solver");
  }
}
