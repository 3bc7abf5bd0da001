// `rotorcouple sweep` (issue 22): the hover thrust sweep of the "done when" prints its
// points in grid order with the power rising with thrust, bad options exit 2 naming --set or
// --command, and a coupled sweep (--command run) runs each point's coupled trim in its own folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "airloads/text_file.hpp"
#include "cli/application.hpp"
#include "tests/cli/cli_test_support.hpp"

namespace {
namespace fs = std::filesystem;

using rotorcouple::cli::test::CliRun;
using rotorcouple::cli::test::run_cli;
using rotorcouple::cli::test::scratch;
using rotorcouple::cli::test::source_dir;

const fs::path hover_case() {
  return source_dir() / "examples/caradonna-tung/hover-8deg.json";
}

TEST(CliSweep, AHoverThrustSweepPrintsConvergedPointsInOrderWithPowerRising) {
  const fs::path dir = scratch("cli-sweep", "thrust");
  const CliRun r =
      run_cli({"sweep", hover_case().string(), "--set", "/trim/targets/0/value=0.001:0.006:6",
               "--output", (dir / "sweep").string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("points").size(), 6u);
  double last_ct = 0.0, last_cq = 0.0;
  for (const auto& p : j.at("points")) {
    EXPECT_TRUE(p.at("converged").get<bool>());
    const double target = p.at("values").at("/trim/targets/0/value").get<double>();
    const auto& rotor = p.at("rotors").at(0);
    EXPECT_NEAR(rotor.at("CT").get<double>(), target, 1e-6);  // the case's trim tolerance
    EXPECT_GT(rotor.at("CT").get<double>(), last_ct);
    EXPECT_GT(rotor.at("CQ").get<double>(), last_cq);
    for (const char* key : {"controls_deg", "flap_deg", "CP", "FM", "thrust_N", "power_W"})
      EXPECT_TRUE(rotor.contains(key)) << key;  // the rotors as `trim --json` prints them
    last_ct = rotor.at("CT").get<double>();
    last_cq = rotor.at("CQ").get<double>();
  }
  EXPECT_TRUE(fs::exists(dir / "sweep/sweep.csv"));
  // Run again: every point is taken from the first sweep, and says so.
  const CliRun again =
      run_cli({"sweep", hover_case().string(), "--set", "/trim/targets/0/value=0.001:0.006:6",
               "--output", (dir / "sweep").string()});
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("point 6 of 6: converged (from the earlier sweep)"), std::string::npos)
      << again.err;
  EXPECT_NE(again.out.find("0.006"), std::string::npos) << again.out;
  fs::remove_all(dir);
}

TEST(CliSweep, BadOptionsExitTwoNamingTheOption) {
  const CliRun no_axis = run_cli({"sweep", hover_case().string()});
  EXPECT_EQ(no_axis.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(no_axis.err.find("--set"), std::string::npos) << no_axis.err;
  const CliRun bad_axis = run_cli({"sweep", hover_case().string(), "--set", "/x=1:2"});
  EXPECT_EQ(bad_axis.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(bad_axis.err.find("POINTER=A:B:N"), std::string::npos) << bad_axis.err;
  const CliRun bad_command = run_cli(
      {"sweep", hover_case().string(), "--set", "/trim/targets/0/value=0.004", "--command", "cfd"});
  EXPECT_EQ(bad_command.status, rotorcouple::cli::exit_bad_input);
  EXPECT_NE(bad_command.err.find("--command trim or --command run"), std::string::npos)
      << bad_command.err;
  const CliRun bad_jobs = run_cli(
      {"sweep", hover_case().string(), "--set", "/trim/targets/0/value=0.004", "--jobs", "0"});
  EXPECT_EQ(bad_jobs.status, rotorcouple::cli::exit_bad_input);
}

// The Caradonna-Tung example with a tiny lattice and two cycles (seconds; not converged).
fs::path tiny_coupled_case(const fs::path& dir) {
  auto j = nlohmann::json::parse(rotorcouple::airloads::read_text_file(hover_case()));
  j["rotors"][0]["airfoils"]["naca0012"] = (source_dir() / "examples/data/naca0012.c81").string();
  j["comprehensive"]["azimuth_steps"] = 24;
  j["comprehensive"]["radial_elements"] = 12;
  j["cfd"] = {{"solver", "lbm"},
              {"lbm",
               {{"cells_per_radius", 6},
                {"domain_R", {3.0, 3.0, 4.0}},
                {"max_steps", 300},
                {"steady_tolerance", 1e-4}}}};
  j["coupling"] = {{"max_cycles", 2},
                   {"acceleration", {{"method", "constant"}, {"relaxation", 1.0}}}};
  j["output"] = {{"dir", (dir / "out").string()}};
  const fs::path path = dir / "case.json";
  rotorcouple::airloads::write_text_file_atomically(path, j.dump(2));
  return path;
}

TEST(CliSweep, ACoupledSweepRunsEachPointInItsOwnFolder) {
  const fs::path dir = scratch("cli-sweep", "run");
  const fs::path case_path = tiny_coupled_case(dir);
  const CliRun r = run_cli({"sweep", case_path.string(), "--set",
                            "/trim/targets/0/value=0.003:0.004:2", "--command", "run", "--json"});
  // Two cycles do not converge: every point is reported, not failed, and the exit is 1.
  ASSERT_EQ(r.status, rotorcouple::cli::exit_not_converged) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("points").size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& p = j.at("points").at(i);
    EXPECT_FALSE(p.at("failed").get<bool>()) << p.at("message");
    EXPECT_FALSE(p.at("converged").get<bool>());
    EXPECT_NE(p.at("message").get<std::string>().find("cycle limit"), std::string::npos);
    // The default output folder is <case output dir>/../<case name>-sweep.
    const fs::path point = dir / ("caradonna-tung-8deg-sweep/point-00" + std::to_string(i));
    EXPECT_TRUE(fs::exists(point / "run/history.csv")) << point;
    EXPECT_TRUE(fs::exists(point / "run/restart")) << point;
  }
  // The coupled trim reaches each target (the trim of the last cycle is converged).
  EXPECT_NEAR(j.at("points").at(1).at("rotors").at(0).at("CT").get<double>(), 0.004, 1e-6);
  fs::remove_all(dir);
}

}  // namespace
