// The default coupled example against the measured sectional lift (issue 16): the Caradonna-Tung
// rotor at 8 deg, 1250 rpm, trimmed by delta-airload coupling with the LBM actuator disk to the
// measured CT (examples/caradonna-tung/coupled.json), compared with NASA TM-81232 Table 17
// (tests/data/reference/caradonna_tung_1981_sectional_cl_8deg.csv). A trim to the measured
// thrust hides errors in everything else, so the distribution is checked station by station.
//
// Tolerances (issue 16's criteria, docs/tip-treatment.md for the measurement):
// - converged in at most 6 cycles;
// - cl within 15 % of the measurement at every station 0.50-0.96 R (the run gives -11 .. +5 %;
//   the lifting line with Peters-He inflow alone is off by up to 24 %, the coupled run before
//   the edge correction by +61 % at 0.96 R), and the tip unloading as measured: cl(0.96 R) no
//   larger than cl(0.89 R);
// - the collective within 0.5 deg of the measured 8 deg (the run gives 8.02 deg): the pressure
//   integration of the report is itself uncertain by a few per cent of CT, i.e. ~0.2 deg;
// - at twice the cells at the disk (one refinement level) the same, and a collective within
//   0.1 deg of the default's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "airloads/map_io.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "tests/common/sectional_lift.hpp"

// A named namespace: the unity build puts this file in one translation unit with the other slow
// coupler tests.
namespace caradonna_tung_sectional_lift {
namespace fs = std::filesystem;
using namespace rotorcouple;
constexpr double deg = std::numbers::pi / 180.0;

// r/R -> cl rows of the reference CSV ('#' lines are its provenance header).
std::map<double, double> measured_cl() {
  std::ifstream in(fs::path(ROTORCOUPLE_TEST_DATA_DIR) / "reference" /
                   "caradonna_tung_1981_sectional_cl_8deg.csv");
  std::map<double, double> cl;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'r') continue;
    std::istringstream row(line);
    double r = 0.0, c = 0.0;
    char comma = 0;
    row >> r >> comma >> c;
    cl[r] = c;
  }
  return cl;
}

double predicted_cl(const airloads::AirloadMap& c_total, double tip_mach, double r_R) {
  const double cl = test::psi_mean_section_cl(c_total, tip_mach, r_R);
  EXPECT_TRUE(std::isfinite(cl)) << "r/R " << r_R << " outside the exchange grid";
  return cl;
}

TEST(CaradonnaTungCoupled, SectionalLiftMatchesTable17AndTheTipUnloads) {
  const fs::path case_file =
      fs::path(ROTORCOUPLE_SOURCE_DIR) / "examples" / "caradonna-tung" / "coupled.json";
  const coupler::Case c = coupler::load_case(case_file);
  const std::unique_ptr<adapters::CfdAdapter> cfd = coupler::make_cfd_adapter(c);
  coupler::CoupledRunOptions options;
  options.output_dir =
      fs::temp_directory_path() / ("rotorcouple-ct-cl-" + std::to_string(::getpid()));
  options.write_plots = false;
  options.run_gnuplot = false;
  const coupler::CoupledRunResult r = coupler::run_coupled(c, *cfd, options);
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_LE(r.cycles, 6);

  const coupler::RotorCycleRecord& last = r.history.back().rotors.at(0);
  EXPECT_NEAR(last.collective_rad / deg, 8.0, 0.5);
  const double tip_mach = c.rotors.at(0).tip_speed_m_s() / c.atmosphere.state.speed_of_sound_m_s;
  const airloads::AirloadMap c_total =
      airloads::read_airload_map_csv(options.output_dir / "maps" / "main_c_total.csv").map;
  const std::map<double, double> measured = measured_cl();
  ASSERT_EQ(measured.size(), 5u);
  for (const auto& [r_R, cl] : measured) {
    const double p = predicted_cl(c_total, tip_mach, r_R);
    EXPECT_NEAR(p / cl, 1.0, 0.15) << "r/R " << r_R << ": cl " << p << ", measured " << cl;
    std::printf("r/R %.2f: cl %.4f, measured %.4f (%+.1f %%)\n", r_R, p, cl, 100 * (p / cl - 1));
  }
  EXPECT_LE(predicted_cl(c_total, tip_mach, 0.96), predicted_cl(c_total, tip_mach, 0.89));
  std::printf("cycles %d, collective %.3f deg (measured 8.0)\n", r.cycles,
              last.collective_rad / deg);
  fs::remove_all(options.output_dir);
}

TEST(CaradonnaTungCoupled, TwiceTheCellsAtTheDiskTrimsWithinATenthOfADegree) {
  // Issue 16: the same case with twice the cells per radius converges, with a collective within
  // 0.1 deg of the default's. The example gives its disk smoothing and viscosity in physical
  // terms, so one refinement level (24 cells/R at the disk, 12 outside) solves the same flow;
  // measured 8.061 against 8.024 deg, 6 cycles (docs/grid-convergence.md). The tip must still
  // unload.
  const fs::path case_file =
      fs::path(ROTORCOUPLE_SOURCE_DIR) / "examples" / "caradonna-tung" / "coupled.json";
  double collective_deg[2] = {0.0, 0.0};
  for (int levels = 0; levels < 2; ++levels) {
    coupler::Case c = coupler::load_case(case_file);
    c.cfd.lbm->refinement_levels = levels;
    const std::unique_ptr<adapters::CfdAdapter> cfd = coupler::make_cfd_adapter(c);
    coupler::CoupledRunOptions options;
    options.output_dir =
        fs::temp_directory_path() /
        ("rotorcouple-ct-2x-" + std::to_string(levels) + "-" + std::to_string(::getpid()));
    options.write_plots = false;
    options.run_gnuplot = false;
    const coupler::CoupledRunResult r = coupler::run_coupled(c, *cfd, options);
    ASSERT_TRUE(r.converged) << "refinement levels " << levels << ": " << r.stop_reason;
    collective_deg[levels] = r.history.back().rotors.at(0).collective_rad / deg;
    std::printf("refinement levels %d: %d cycles, collective %.3f deg\n", levels, r.cycles,
                collective_deg[levels]);
    if (levels == 1) {
      EXPECT_LE(r.cycles, 10);
      const double tip_mach =
          c.rotors.at(0).tip_speed_m_s() / c.atmosphere.state.speed_of_sound_m_s;
      const airloads::AirloadMap c_total =
          airloads::read_airload_map_csv(options.output_dir / "maps" / "main_c_total.csv").map;
      for (const auto& [r_R, cl] : measured_cl())
        EXPECT_NEAR(predicted_cl(c_total, tip_mach, r_R) / cl, 1.0, 0.15) << "r/R " << r_R;
      EXPECT_LE(predicted_cl(c_total, tip_mach, 0.96), predicted_cl(c_total, tip_mach, 0.89));
    }
    fs::remove_all(options.output_dir);
  }
  EXPECT_NEAR(collective_deg[1], collective_deg[0], 0.1);
}

}  // namespace caradonna_tung_sectional_lift
