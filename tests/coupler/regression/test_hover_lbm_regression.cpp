// Convergence regression of the coupled loop with the built-in lattice-Boltzmann CFD (issue 6):
// the coarse Caradonna-Tung hover of tests/data/regression/caradonna-tung-lbm8.json is run and
// its history compared with the stored reference (tests/data/regression/README.md says how the
// reference was made and how to remake it after an intended change).
//
// What is compared, and why the tolerances are what they are:
// - convergence, and the cycle count within ±2 of the reference: the loop stops on a residual
//   of a CFD whose steady-state detection works on time averages; a change of rounding (another
//   compiler, another OpenMP thread count) can move a borderline cycle by one, an accepted change
//   of physics by two; more than that means the loop converges differently;
// - the final controls within 0.02° (the figure: ten times the coupling's control
//   tolerance of the case, far below a change of the trimmed solution anyone would accept);
// - the final CT of the model, of the CFD and of both maps integrated on the exchange grid
//   within 0.5 % (the figure): five times the CFD's steady-state tolerance (1e-3 on
//   std/|mean| of the disk thrust over its averaging window), so a run that repeats the
//   reference within the CFD's own unsteadiness passes and a change of the loads does not.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/coupled_run.hpp"

namespace {
namespace fs = std::filesystem;
using namespace rotorcouple;
constexpr double deg = std::numbers::pi / 180.0;

const fs::path regression_dir = fs::path(ROTORCOUPLE_TEST_DATA_DIR) / "regression";

struct Reference {
  int cycles = 0;
  bool converged = false;
  nlohmann::json last_rotor;
};

Reference load_reference(const fs::path& file) {
  const auto j = nlohmann::json::parse(airloads::read_text_file(file));
  Reference r;
  r.cycles = j.at("cycles").get<int>();
  const auto& last = j.at("history").back();
  r.converged = last.at("converged").get<bool>();
  r.last_rotor = last.at("rotors").at(0);
  return r;
}

double relative_difference(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

TEST(HoverLbmRegression, HistoryMatchesTheStoredReference) {
  const Reference ref = load_reference(regression_dir / "caradonna-tung-lbm8.history.json");
  const fs::path case_file = regression_dir / "caradonna-tung-lbm8.json";
  coupler::Case c = coupler::load_case(case_file);
  c.output.write_vtk = true;  // the last field for ParaView; output only, the history is the same
  const std::unique_ptr<adapters::CfdAdapter> cfd = coupler::make_cfd_adapter(c);
  coupler::CoupledRunOptions options;
  options.output_dir =
      fs::temp_directory_path() / ("rotorcouple-regression-" + std::to_string(::getpid()));
  options.write_plots = false;
  options.run_gnuplot = false;
  const coupler::CoupledRunResult r = coupler::run_coupled(c, *cfd, options);

  ASSERT_TRUE(r.flow_field_file.has_value()) << "/output/write_vtk asks for the LBM field";
  EXPECT_EQ(r.flow_field_file->filename(), "flow.vti");
  EXPECT_NE(airloads::read_text_file(*r.flow_field_file).find("<ImageData"), std::string::npos);

  ASSERT_TRUE(ref.converged) << "the stored reference must be a converged run";
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_GE(r.cycles, ref.cycles - 2);
  EXPECT_LE(r.cycles, ref.cycles + 2);
  ASSERT_FALSE(r.history.empty());
  const coupler::RotorCycleRecord& last = r.history.back().rotors.at(0);
  const auto& controls = ref.last_rotor.at("controls_deg");
  EXPECT_NEAR(last.collective_rad / deg, controls.at("collective").get<double>(), 0.02);
  EXPECT_NEAR(last.cyclic_cos_rad / deg, controls.at("cyclic_cos").get<double>(), 0.02);
  EXPECT_NEAR(last.cyclic_sin_rad / deg, controls.at("cyclic_sin").get<double>(), 0.02);
  EXPECT_LE(relative_difference(last.CT, ref.last_rotor.at("CT").get<double>()), 0.005);
  EXPECT_LE(relative_difference(last.cfd_CT, ref.last_rotor.at("cfd").at("CT").get<double>()),
            0.005);
  const auto& grid = ref.last_rotor.at("exchange_grid");
  EXPECT_LE(relative_difference(last.exchange_total_CT, grid.at("CT_total").get<double>()), 0.005);
  EXPECT_LE(relative_difference(last.exchange_cfd_CT, grid.at("CT_cfd").get<double>()), 0.005);
  std::printf(
      "cycles %d (reference %d), collective %.4f deg (reference %.4f), CFD CT %.6f "
      "(reference %.6f)\n",
      r.cycles, ref.cycles, last.collective_rad / deg, controls.at("collective").get<double>(),
      last.cfd_CT, ref.last_rotor.at("cfd").at("CT").get<double>());
  fs::remove_all(options.output_dir);
}

}  // namespace
