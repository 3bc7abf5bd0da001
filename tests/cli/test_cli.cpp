// The rotorcouple program's contract (DESIGN.md §5): JSON on stdout with --json, exit 0 on
// success and 2 on bad input with a message naming the file, location, value and expectation.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "airloads/map_io.hpp"
#include "cli/application.hpp"
#include "tests/cli/cli_test_support.hpp"

namespace {
using rotorcouple::cli::test::CliRun;
using rotorcouple::cli::test::run_cli;
using rotorcouple::cli::test::scratch;
using rotorcouple::cli::test::source_dir;

const std::string c81 = (source_dir() / "examples/data/naca0012.c81").string();
}  // namespace

TEST(Cli, AirfoilPointPrintsTheTableValuesAsJson) {
  // At a tabulated node (alpha 0, M 0.4) bilinear interpolation returns the table entry exactly:
  // cl = 0 for the symmetric section; cd is the tabulated 0 deg value.
  const CliRun r = run_cli({"airfoil", c81, "--alpha-deg", "0", "--mach", "0.4", "--json"});
  ASSERT_EQ(r.status, rotorcouple::cli::exit_success) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cl").get<double>(), 0.0);
  EXPECT_GT(j.at("cd").get<double>(), 0.0);
  EXPECT_TRUE(j.contains("cm"));
}

TEST(Cli, AirfoilSummaryAsJsonHasTheGrids) {
  const CliRun r = run_cli({"airfoil", c81, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cl").at("alpha_count").get<int>(), 39);
  EXPECT_EQ(j.at("cd").at("alpha_count").get<int>(), 65);
  EXPECT_EQ(j.at("cm").at("mach").size(), 9u);
}

TEST(Cli, CheckValidatesTheDefaultExample) {
  const CliRun r = run_cli(
      {"check", source_dir().string() + "/examples/caradonna-tung/hover-8deg.json", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("valid").get<bool>());
}

TEST(Cli, BadInputExitsTwoAndNamesTheProblem) {
  CliRun r = run_cli({"airfoil", "/nonexistent/table.c81"});
  EXPECT_EQ(r.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(r.err.find("/nonexistent/table.c81"), std::string::npos) << r.err;

  r = run_cli({"airfoil", c81, "--alpha-deg", "four", "--mach", "0.3"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--alpha-deg"), std::string::npos) << r.err;

  r = run_cli({"airfoil", c81, "--mach", "0.3"});
  EXPECT_EQ(r.status, 2);

  r = run_cli({"check"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("positional"), std::string::npos) << r.err;

  r = run_cli({"check", "a.json", "--colour"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--json"), std::string::npos) << r.err;

  r = run_cli({"frobnicate"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown command"), std::string::npos);
}

TEST(Cli, HelpListsEveryCommand) {
  const CliRun r = run_cli({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("check CASE.json"), std::string::npos);
  EXPECT_NE(r.out.find("airfoil TABLE"), std::string::npos);
}

TEST(Cli, BenchLbmPrintsTheContractKeys) {
  // A tiny box and few steps: this checks the output contract, not the speed.
  const CliRun r = run_cli({"bench", "lbm", "--cells", "16", "--threads", "1", "--steps", "4",
                            "--repeats", "1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("cells").get<long>(), 16 * 16 * 16);
  EXPECT_EQ(j.at("threads").get<int>(), 1);
  EXPECT_EQ(j.at("precision").get<std::string>(), "double");
  EXPECT_EQ(j.at("bytes_per_cell").get<int>(), 19 * 8);
  EXPECT_GT(j.at("mlups").get<double>(), 0.0);
  EXPECT_EQ(run_cli({"bench", "lbm", "--precision", "half"}).status, 2);
  EXPECT_EQ(run_cli({"bench", "warp-drive"}).status, 2);  // no such benchmark
}

TEST(Cli, BenchLbmWithLinesReportsTheLines) {
  // Four blades of 40 elements in a 32-cell cube: the contract keys of the line benchmark.
  const CliRun r = run_cli({"bench", "lbm", "--cells", "32", "--threads", "1", "--steps", "4",
                            "--repeats", "1", "--lines", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("line_elements").get<int>(), 160);
  EXPECT_GT(j.at("line_cells").get<double>(), 160.0);
  const double fraction = j.at("line_time_fraction").get<double>();
  EXPECT_TRUE(fraction > 0.0 && fraction < 1.0) << fraction;
  EXPECT_EQ(run_cli({"bench", "lbm", "--lines", "--refined"}).status, 2);
}

TEST(Cli, TrimHoverMeetsTheThrustTarget) {
  // Caradonna-Tung 8 deg example: collective trimmed to the measured CT = 0.00459 (its
  // tolerance in the case is what "converged" means); the reported CT must be within it.
  const CliRun r = run_cli(
      {"trim", source_dir().string() + "/examples/caradonna-tung/hover-8deg.json", "--json"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("converged").get<bool>());
  const auto& rotor = j.at("rotors").at(0);
  EXPECT_NEAR(rotor.at("CT").get<double>(), 0.00459, 1e-6);
  for (const char* key : {"CQ", "CP", "FM", "thrust_N", "torque_Nm", "power_W"})
    EXPECT_TRUE(rotor.contains(key)) << key;
  EXPECT_TRUE(rotor.at("controls_deg").contains("collective"));
  EXPECT_TRUE(rotor.at("flap_deg").contains("coning"));
}

TEST(Cli, TrimWithFixedControlsEvaluatesTheCasesControls) {
  // The same case at its given 8 deg collective, its trim block set aside: no "trim" result,
  // the collective as given, and a thrust coefficient of the order of the measured 0.00459 (the
  // model's over-prediction at this condition is documented in docs/comprehensive.md §8).
  const CliRun r =
      run_cli({"trim", source_dir().string() + "/examples/caradonna-tung/hover-8deg.json",
               "--fixed-controls", "--json"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.contains("trim"));
  const auto& rotor = j.at("rotors").at(0);
  EXPECT_DOUBLE_EQ(rotor.at("controls_deg").at("collective").get<double>(), 8.0);
  EXPECT_GT(rotor.at("CT").get<double>(), 0.00459);
  EXPECT_LT(rotor.at("CT").get<double>(), 1.3 * 0.00459);
}

TEST(Cli, TrimMapsAreTheTrimmedRotorsLoadsOnItsExchangeGrid) {
  // --maps writes the trimmed rotor's airloads and inflow in the disk-map format. Three physical
  // checks on the files read back: (1) hover is axisymmetric, so every azimuth carries the same
  // load to rounding; (2) the thrust they carry is the trimmed CT: in hover with the disk normal
  // along the shaft, CT = (σ/2) ∫ (M²c_n / M_tip²) d(r/R) (blade-element thrust with
  // U = ΩR r/R, docs/comprehensive.md §2), integrated by the trapezoid rule over the exchange
  // stations; (3) the inflow is downward (λ > 0) over the whole disk.
  const std::filesystem::path dir = scratch("cli", "trim-maps");
  const CliRun r =
      run_cli({"trim", source_dir().string() + "/examples/caradonna-tung/hover-8deg.json", "--maps",
               (dir / "maps").string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("maps_dir").get<std::string>(), std::filesystem::absolute(dir / "maps").string());
  const auto loads = rotorcouple::airloads::read_airload_map_csv(dir / "maps/main_c_total.csv");
  const auto inflow = rotorcouple::airloads::read_inflow_map_csv(dir / "maps/main_inflow.csv");
  EXPECT_EQ(loads.rotor, "main");
  const Eigen::ArrayXXd& M2cn = loads.map.M2cn;
  ASSERT_GT(M2cn.rows(), 4);
  ASSERT_GT(M2cn.cols(), 4);
  // The periodic response stops at periodic_tolerance_deg = 0.001 deg of flap: the angle of attack
  // it leaves varying around the azimuth moves M²c_n by at most 2π·(0.001 π/180)·M_tip² = 2e-5.
  for (Eigen::Index i = 0; i < M2cn.rows(); ++i)
    EXPECT_LT(M2cn.row(i).maxCoeff() - M2cn.row(i).minCoeff(), 2e-5) << "station " << i;

  const double sigma = 2 * 0.1905 / (std::numbers::pi * 1.143);
  const double M_tip = 2 * std::numbers::pi * 1250 / 60 * 1.143 / 340.82;  // case: 0.439
  const Eigen::ArrayXd& r_R = loads.map.grid.r_R();
  double integral = 0.0;
  for (Eigen::Index i = 0; i + 1 < M2cn.rows(); ++i)
    integral += 0.5 * (M2cn(i, 0) + M2cn(i + 1, 0)) * (r_R[i + 1] - r_R[i]);
  const double CT = sigma / 2 * integral / (M_tip * M_tip);
  // 1.5 % (measured 0.5 %): the trapezoid on the exchange stations against the model's own
  // quadrature on its cosine-spaced elements, the speed of sound rounded to 0.01 m/s, and the
  // coning (0.5-0.7 deg, cos = 0.9999) that tilts the normal force off the shaft.
  EXPECT_NEAR(CT, j.at("rotors").at(0).at("CT").get<double>(), 0.015 * 0.00459) << CT;
  EXPECT_GT(inflow.map.inflow_ratio.minCoeff(), 0.0);
}
