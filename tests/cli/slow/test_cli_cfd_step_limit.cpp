// `rotorcouple cfd` at its step limit with a flow that is not steady (docs/lbm.md "Statistical
// error of the time average"): a record that cannot be shown to be stationary is not a valid
// result, and the result still reports the standard error of what it averaged.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(CliCfdStepLimit, AnUnsteadyRecordThatStillDriftsIsNotConverged) {
  // The uniformly loaded hover disk at 8 cells per radius with almost no viscosity (tau 0.5005,
  // C_s 0.08): its disk inflow still wanders by 1e-3 after 3000 steps (measured: steady-state
  // measure 1.3e-3 against a tolerance of 1e-4), more slowly than the record can resolve (the
  // autocorrelation window does not fit it), so it cannot be shown to be stationary. 5-15 s.
  const fs::path dir = scratch("cli-cfd-limit", "drifting");
  auto j = nlohmann::json::parse(rotorcouple::airloads::read_text_file(
      source_dir() / "examples/actuator-disk/hover-uniform.json"));
  j["rotors"][0]["airfoils"]["naca0012"] = (source_dir() / "examples/data/naca0012.c81").string();
  auto& lbm = j["cfd"]["lbm"];
  lbm["cells_per_radius"] = 8;
  lbm["domain_R"] = {4.0, 4.0, 6.0};
  lbm["sponge_cells"] = 8;
  lbm["steady_tolerance"] = 1e-4;
  lbm["max_steps"] = 3000;
  lbm["relaxation_time"] = 0.5005;
  lbm["smagorinsky_constant"] = 0.08;
  j["output"] = {{"dir", (dir / "out").string()}};
  const fs::path case_path = dir / "case.json";
  rotorcouple::airloads::write_text_file_atomically(case_path, j.dump(2));

  const CliRun r = run_cli({"cfd", case_path.string(), "--json"});
  ASSERT_EQ(r.status, rotorcouple::cli::exit_not_converged) << r.err << r.out;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_FALSE(out.at("converged").get<bool>());
  EXPECT_FALSE(out.at("stationary").get<bool>());
  EXPECT_EQ(out.at("steps").get<long>(), 3000);
  EXPECT_GT(out.at("steady_measure").get<double>(), 1e-4);
  const std::string message = out.at("message").get<std::string>();
  EXPECT_NE(message.find("max_steps"), std::string::npos) << message;
  EXPECT_NE(message.find("still drifts"), std::string::npos) << message;
  // The error of what was averaged is reported all the same (here of the last window).
  const auto& e = out.at("rotors").at(0).at("standard_error");
  EXPECT_TRUE(e.at("airloads_relative").is_number());
  EXPECT_GE(e.at("inflow_ratio_mean").get<double>(), 0.0);
  EXPECT_GT(e.at("samples").get<double>(), 1.0);
  fs::remove_all(dir);
}

}  // namespace
