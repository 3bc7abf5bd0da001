// The rotorcouple program's contract (DESIGN.md §5): JSON on stdout with --json, exit 0 on
// success and 2 on bad input with a message naming the file, location, value and expectation.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/application.hpp"
#include "tests/cli/cli_test_support.hpp"

namespace {
using rotorcouple::cli::test::CliRun;
using rotorcouple::cli::test::run_cli;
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
