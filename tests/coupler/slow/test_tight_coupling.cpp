// Tight coupling (coupler/tight_coupling.hpp) against loose coupling on the Caradonna-Tung hover
// at the measured 8 deg, both with the lattice's actuator lines at 8 cells per radius (issue 17:
// "tight and loose coupling agree on the periodic hover state within 1 % of CT"). The two solve
// the same problem by different routes: loose, the CFD's own blade elements at the comprehensive
// model's periodic blade motion, fed back as delta airloads over cycles; tight, the comprehensive
// model's blade elements and blade dynamics marched step by step in the sampled air. In hover
// both must reach the same periodic state.
//
// Tolerances: CT within 1 % (the issue's); measured 0.005162 tight (28 revolutions) against
// 0.005161 loose (7 cycles), while a march stopped by a one-revolution window at revolution 13
// gave 0.005081 (-1.6 %: the starting vortex still leaving the box). Sectional c_n on the
// rotational dynamic pressure within 2 % at r/R 0.50-0.96: measured -0.2, -0.2, -0.1, +0.4,
// +0.6 %; the two interpolate different stations (element centres against exchange-grid
// stations) and the tip's gradient is steep, so 2 % and not the CT's margin. Hover symmetry: the
// first flap harmonics below 0.01 deg, the two blades' flap within 1e-3 deg at every step of the
// last revolution. 28 s on 2 cores.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "airloads/map_io.hpp"
#include "coupler/case.hpp"
#include "coupler/cfd_setup.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/tight_coupling.hpp"
#include "tests/common/sectional_lift.hpp"

namespace tight_coupling_test {
namespace fs = std::filesystem;
using namespace rotorcouple;

const fs::path examples = fs::path(ROTORCOUPLE_SOURCE_DIR) / "examples" / "actuator-line";

// Columns of a CSV with a header row, by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::istringstream header(line);
    std::string name;
    while (std::getline(header, name, ','))
      names.push_back(name);
  }
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    for (std::size_t k = 0; std::getline(row, cell, ',') && k < names.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      columns[names[k]].push_back(end != cell.c_str() ? v : std::nan(""));
    }
  }
  return columns;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    if (x[i] <= at && at <= x[i + 1])
      return y[i] + (y[i + 1] - y[i]) * (at - x[i]) / (x[i + 1] - x[i]);
  return std::nan("");
}

// The loose (delta-airload) coupling of the actuator-line example at 8 cells per radius, trimmed
// to the measured CT or (fixed_controls) at the measured 8 deg, its outputs in `dir`.
coupler::CoupledRunResult run_loose(bool fixed_controls, const fs::path& dir) {
  coupler::Case loose = coupler::load_case(examples / "caradonna-tung-8deg.json");
  if (fixed_controls) loose.trim.reset();
  loose.cfd.lbm->cells_per_radius = 8;
  const std::unique_ptr<adapters::CfdAdapter> cfd = coupler::make_cfd_adapter(loose);
  coupler::CoupledRunOptions options;
  options.output_dir = dir;
  options.write_plots = false;
  options.run_gnuplot = false;
  return coupler::run_coupled(loose, *cfd, options);
}

TEST(TightCoupling, AgreesWithLooseCouplingOnTheCaradonnaTungHover) {
  const fs::path base =
      fs::temp_directory_path() / ("rotorcouple-tight-" + std::to_string(::getpid()));

  coupler::Case tight = coupler::load_case(examples / "caradonna-tung-tight.json");
  tight.trim.reset();  // at the measured collective (run --fixed-controls)
  tight.cfd.lbm->cells_per_radius = 8;
  coupler::TightRunOptions tight_options;
  tight_options.output_dir = base / "tight";
  const coupler::TightRunResult t = coupler::run_tight(tight, tight_options);
  ASSERT_TRUE(t.converged) << t.stop_reason;
  const double tight_CT = t.rotors.at(0)["CT"].get<double>();

  const fs::path loose_dir = base / "loose";
  // At the measured collective, as the tight run.
  const coupler::CoupledRunResult l = run_loose(true, loose_dir);
  ASSERT_TRUE(l.converged) << l.stop_reason;
  const double loose_CT = l.history.back().rotors.at(0).CT;
  std::printf("tight CT %.6f (%d revolutions), loose CT %.6f (%d cycles)\n", tight_CT,
              t.revolutions, loose_CT, l.cycles);
  EXPECT_NEAR(tight_CT / loose_CT, 1.0, 0.01);

  // The distribution, station by station.
  const auto sections = read_csv(tight_options.output_dir / "tight" / "sectional_loads.csv");
  const airloads::AirloadMap c_cfd =
      airloads::read_airload_map_csv(loose_dir / "maps" / "main_c_cfd.csv").map;
  const double tip_mach =
      tight.rotors.at(0).tip_speed_m_s() / tight.atmosphere.state.speed_of_sound_m_s;
  for (const double r_R : {0.50, 0.68, 0.80, 0.89, 0.96}) {
    const double tight_cn = interpolate(sections.at("r_R"), sections.at("cn_Omega_r"), r_R);
    const double loose_cn = test::psi_mean_section_cl(c_cfd, tip_mach, r_R);
    std::printf("r/R %.2f: c_n tight %.4f, loose %.4f\n", r_R, tight_cn, loose_cn);
    EXPECT_NEAR(tight_cn / loose_cn, 1.0, 0.02) << "r/R " << r_R;
  }

  // Hover: no first harmonic, both blades alike.
  const coupler::TightRotorRevolution& last = t.history.back().rotors.at(0);
  EXPECT_LT(std::abs(last.flap_cos_deg), 0.01);
  EXPECT_LT(std::abs(last.flap_sin_deg), 0.01);
  const auto history = read_csv(tight_options.output_dir / "tight" / "time_history.csv");
  const std::vector<double>& b1 = history.at("main.blade_1.flap_deg");
  const std::vector<double>& b2 = history.at("main.blade_2.flap_deg");
  ASSERT_EQ(b1.size(), static_cast<std::size_t>(t.steps));
  for (std::size_t k = b1.size() - static_cast<std::size_t>(t.steps_per_revolution); k < b1.size();
       ++k)
    EXPECT_NEAR(b1[k], b2[k], 1e-3) << "step " << k;
  fs::remove_all(base);
}

// The trim while time-marching (Butterworth-filtered CT, Newton updates with the comprehensive
// trim's Jacobian) against the loose coupling's trim to the same measured CT = 0.00459, both at
// 8 cells per radius: the same collective within 0.05 deg (the tight trim's tolerance, 1e-5 in
// CT, is 0.2 % of it, i.e. about 0.015 deg of collective at dCT/dtheta ~ 0.036 per rad; the
// loose trim's airload tolerance about as much). Measured: 7.348 deg tight (37 revolutions, 9
// updates).
TEST(TightCoupling, TrimWhileTimeMarchingMatchesTheLooseTrim) {
  const fs::path base =
      fs::temp_directory_path() / ("rotorcouple-tight-trim-" + std::to_string(::getpid()));
  coupler::Case tight = coupler::load_case(examples / "caradonna-tung-tight.json");
  ASSERT_TRUE(tight.trim.has_value());
  tight.cfd.lbm->cells_per_radius = 8;
  coupler::TightRunOptions tight_options;
  tight_options.output_dir = base / "tight";
  const coupler::TightRunResult t = coupler::run_tight(tight, tight_options);
  ASSERT_TRUE(t.converged) << t.stop_reason;
  ASSERT_TRUE(t.trimmed);
  const double filtered_CT = t.trim["targets"][0]["filtered"].get<double>();
  EXPECT_NEAR(filtered_CT, 0.00459, 1e-5);
  const double tight_deg = t.rotors.at(0)["collective_deg"].get<double>();

  const coupler::CoupledRunResult l = run_loose(false, base / "loose");
  ASSERT_TRUE(l.converged) << l.stop_reason;
  const double loose_deg = l.history.back().rotors.at(0).collective_rad * 180.0 / M_PI;
  std::printf("trimmed collective: tight %.3f deg (%d revolutions), loose %.3f deg (%d cycles)\n",
              tight_deg, t.revolutions, loose_deg, l.cycles);
  EXPECT_NEAR(tight_deg, loose_deg, 0.05);
  fs::remove_all(base);
}

}  // namespace tight_coupling_test
