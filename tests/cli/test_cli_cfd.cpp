// `rotorcouple cfd` (DESIGN.md §5): the CFD alone on a tiny case (6 cells per radius, an
// 18 x 18 x 24 lattice, a few hundred steps at most; the finite-volume variant on about 9,000
// cells). Checks exit codes, the JSON contract and
// the files written, not the physics (tests/lbm/slow and examples/actuator-disk do that).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "airloads/map_io.hpp"
#include "cli/application.hpp"
#include "tests/cli/cli_test_support.hpp"

namespace fs = std::filesystem;

namespace {
using rotorcouple::cli::test::CliRun;
using rotorcouple::cli::test::run_cli;
using rotorcouple::cli::test::scratch;
using rotorcouple::cli::test::source_dir;

// A 1 m, 4-bladed rotor at 8 deg collective (no trim) in hover with the given /cfd block.
fs::path write_disk_case(const fs::path& dir, const std::string& cfd) {
  const fs::path path = dir / "tiny.json";
  std::ofstream(path) << R"({
  "name": "tiny-disk",
  "atmosphere": {"density_kg_m3": 1.225, "speed_of_sound_m_s": 340.3},
  "rotors": [{"name": "disk", "blades": 4, "radius_m": 1.0, "root_cutout_m": 0.2,
    "omega_rad_s": 150.0, "controls": {"collective_deg": 8.0},
    "hub": {"type": "articulated"},
    "blade": {"lock_number": 6.0, "sections": [{"r_R": 0.2, "chord_m": 0.06, "airfoil": "a"}]},
    "airfoils": {"a": ")" + source_dir().string() +
                             R"(/examples/data/naca0012.c81"}}],
  "comprehensive": {"inflow": "uniform", "azimuth_steps": 12, "radial_elements": 6},
  "cfd": )" + cfd + R"(
})";
  return path;
}

// The tiny disk on a 6-cells-per-radius lattice; `load` is the /cfd/load block. Steady state is
// declared when thrust and mean inflow vary by less than steady_tolerance over a 40-step window.
fs::path write_case(const fs::path& dir, const std::string& load, double steady_tolerance,
                    int max_steps, const std::string& solver = "lbm") {
  return write_disk_case(dir, R"({"solver": ")" + solver + R"(", "load": )" + load + R"(,
          "lbm": {"cells_per_radius": 6, "domain_R": [3.0, 3.0, 4.0], "sponge_cells": 3,
                  "steady_window_steps": 40, "threads": 1,
                  "steady_tolerance": )" +
                                  std::to_string(steady_tolerance) + R"(, "max_steps": )" +
                                  std::to_string(max_steps) + "}}");
}
}  // namespace

TEST(CliCfd, UniformDiskPrintsTheContractKeysAndWritesTheMaps) {
  const fs::path dir = scratch("cli-cfd", "uniform");
  // A loose steady tolerance (30 %) so that the tiny run ends "converged" within its steps.
  const fs::path c = write_case(dir, R"({"mode": "uniform", "thrust_N": 433.0})", 0.3, 600);
  const CliRun r = run_cli({"cfd", c.string(), "--output", (dir / "out").string(), "--json"});
  ASSERT_EQ(r.status, rotorcouple::cli::exit_success) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("solver").get<std::string>(), "lbm (memory)");
  EXPECT_EQ(j.at("load_mode").get<std::string>(), "uniform");
  EXPECT_GT(j.at("steps").get<long>(), 0);
  EXPECT_LE(j.at("steps").get<long>(), 600);
  ASSERT_EQ(j.at("rotors").size(), 1u);
  const auto& rotor = j.at("rotors").at(0);
  EXPECT_EQ(rotor.at("name").get<std::string>(), "disk");
  // Uniform loading: the disk carries exactly the prescribed thrust, so C_T is known.
  EXPECT_NEAR(rotor.at("thrust_N").get<double>(), 433.0, 1e-6);
  EXPECT_NEAR(rotor.at("CT").get<double>(), 433.0 / (1.225 * std::numbers::pi * 150.0 * 150.0),
              1e-9);
  EXPECT_GT(rotor.at("inflow_ratio_mean").get<double>(), 0.0);
  // Hover: momentum theory gives sqrt(C_T/2).
  EXPECT_NEAR(rotor.at("momentum_inflow_ratio").get<double>(),
              std::sqrt(rotor.at("CT").get<double>() / 2.0), 1e-9);
  EXPECT_EQ(rotor.at("steps").get<long>(), j.at("steps").get<long>());
  EXPECT_TRUE(rotor.at("converged").get<bool>());
  EXPECT_EQ(j.at("lattice").at("cells"), nlohmann::json({18, 18, 24}));

  // The maps are on the exchange grid (6 uniform stations from 0.2 to 1, 12 azimuths).
  const auto loads = rotorcouple::airloads::read_airload_map_csv(dir / "out" / "disk_c_cfd.csv");
  EXPECT_EQ(loads.rotor, "disk");
  EXPECT_EQ(loads.map.grid.n_r(), 6u);
  EXPECT_EQ(loads.map.grid.n_psi(), 12u);
  const auto inflow =
      rotorcouple::airloads::read_inflow_map_csv(dir / "out" / "disk_inflow_cfd.csv");
  EXPECT_GT(inflow.map.inflow_ratio.mean(), 0.0);
  fs::remove_all(dir);
}

TEST(CliCfd, AStepLimitBeforeSteadyStateExitsOne) {
  const fs::path dir = scratch("cli-cfd", "limit");
  const fs::path c = write_case(dir, R"({"mode": "uniform"})", 1e-6, 60);
  const CliRun r = run_cli({"cfd", c.string(), "--output", (dir / "out").string(), "--json"});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_not_converged) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("converged").get<bool>());
  EXPECT_EQ(j.at("steps").get<long>(), 60);
  EXPECT_FALSE(j.at("rotors").at(0).at("converged").get<bool>());
  EXPECT_NE(r.err.find("not converged"), std::string::npos) << r.err;
  // The maps of the unfinished run are still written (the average of what was sampled).
  EXPECT_TRUE(fs::exists(dir / "out" / "disk_c_cfd.csv"));
  fs::remove_all(dir);
}

TEST(CliCfd, LbmBodiesAreListedWithTheForceOfTheAirOnThem) {
  const fs::path dir = scratch("cli-cfd", "bodies");
  const fs::path c = write_disk_case(dir, R"({"solver": "lbm", "load": {"mode": "uniform"},
      "lbm": {"cells_per_radius": 6, "domain_R": [3.0, 3.0, 4.0], "sponge_cells": 3,
              "steady_window_steps": 40, "threads": 1, "max_steps": 200,
              "bodies": [{"type": "box", "lower_m": [-0.6, -0.2, -0.8], "upper_m": [0.8, 0.2, -0.4]}]}})");
  const CliRun r = run_cli({"cfd", c.string(), "--output", (dir / "out").string(), "--json"});
  EXPECT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("bodies").size(), 1u) << r.out;
  EXPECT_EQ(j["bodies"][0].at("body").get<std::string>(),
            "box (-0.6, -0.2, -0.8) m .. (0.8, 0.2, -0.4) m");
  // The wake of the hover disk pushes the box under it down.
  EXPECT_LT(j["bodies"][0].at("force_N").at(2).get<double>(), 0.0) << r.out;
  fs::remove_all(dir);
}

TEST(CliCfd, BladeElementModeWithTextOutputAndVtk) {
  const fs::path dir = scratch("cli-cfd", "blade-element");
  const fs::path c = write_case(dir, R"({"mode": "blade-element"})", 0.3, 400);
  const CliRun r = run_cli({"cfd", c.string(), "--output", (dir / "out").string(), "--vtk",
                            (dir / "flow.vti").string()});
  EXPECT_TRUE(r.status == 0 || r.status == 1) << r.err;
  EXPECT_NE(r.out.find("rotor disk: CT "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("load blade-element"), std::string::npos) << r.out;
  EXPECT_GT(fs::file_size(dir / "flow.vti"), 1000u);
  fs::remove_all(dir);
}

TEST(CliCfd, FiniteVolumeUniformDiskPrintsTheSameKeys) {
  // The same tiny disk on the finite-volume solver (4 cells per radius, a 6 x 6 x 8 R box, about
  // 9,000 cells): the uniform loading goes through FvMemoryAdapter with the same JSON keys as the
  // LBM run, plus the "grid" block in place of "lattice".
  const fs::path dir = scratch("cli-cfd", "fv-uniform");
  const fs::path c =
      write_disk_case(dir, R"({"solver": "fv", "load": {"mode": "uniform", "thrust_N": 433.0},
          "fv": {"cells_per_radius": 4, "domain_R": [6.0, 6.0, 8.0], "stretching_ratio": 1.3,
                 "steady_tolerance": 0.01, "max_iterations": 150}})");
  const CliRun r = run_cli({"cfd", c.string(), "--output", (dir / "out").string(), "--json",
                            "--vtk", (dir / "flow.vtr").string()});
  ASSERT_TRUE(r.status == rotorcouple::cli::exit_success ||
              r.status == rotorcouple::cli::exit_not_converged)
      << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("solver").get<std::string>(), "fv (memory)");
  EXPECT_EQ(j.at("load_mode").get<std::string>(), "uniform");
  EXPECT_EQ(j.at("converged").get<bool>(), r.status == rotorcouple::cli::exit_success);
  for (const char* key : {"case", "steps", "steady_measure", "cfd_wall_time_s", "wall_time_s",
                          "message", "disk_angle_deg", "output_dir", "files"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.at("grid").at("cells").size(), 3u);
  EXPECT_NEAR(j.at("grid").at("fine_spacing_m").get<double>(), 0.25, 1e-12);
  const auto& rotor = j.at("rotors").at(0);
  // The finite-volume disk carries exactly the prescribed thrust too.
  EXPECT_NEAR(rotor.at("thrust_N").get<double>(), 433.0, 1e-6);
  EXPECT_NEAR(rotor.at("momentum_inflow_ratio").get<double>(),
              std::sqrt(rotor.at("CT").get<double>() / 2.0), 1e-9);
  EXPECT_GT(rotor.at("inflow_ratio_mean").get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "out" / "disk_inflow_cfd.csv"));
  EXPECT_GT(fs::file_size(dir / "flow.vtr"), 1000u);
  fs::remove_all(dir);
}

TEST(CliCfd, BadInputExitsTwoAndNamesTheProblem) {
  const fs::path dir = scratch("cli-cfd", "bad");
  CliRun r = run_cli({"cfd", (dir / "missing.json").string()});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;

  r = run_cli({"cfd", write_case(dir, R"({"mode": "uniform"})", 0.3, 10, "none").string()});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(r.err.find("/cfd/solver"), std::string::npos) << r.err;

  r = run_cli({"cfd", write_case(dir, R"({"mode": "uniform", "thrust_N": -5})", 0.3, 10).string()});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(r.err.find("/cfd/load/thrust_N"), std::string::npos) << r.err;

  r = run_cli({"cfd", write_case(dir, R"({"mode": "uniform"})", 0.3, 10).string(), "--vtk"});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_bad_input);
  fs::remove_all(dir);
}
