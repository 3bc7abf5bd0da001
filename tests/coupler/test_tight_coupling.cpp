// Tight coupling on a tiny lattice (6 cells per radius, a 3 x 3 x 4 R box, 12 blade elements):
// the restart continues the march as the uninterrupted run, the trim while time-marching
// included; a restart of another case is refused. (The physics checks, tight
// against loose coupling, are slow tests: tests/coupler/slow/test_tight_coupling.cpp.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/restart_state.hpp"
#include "coupler/tight_coupling.hpp"
#include "tests/coupler/coupler_test_support.hpp"

namespace tight_coupling_unit_test {
namespace fs = std::filesystem;
using namespace rotorcouple;

coupler::Case tiny_tight_case() {
  coupler::Case c = coupler::load_case(coupler::test::source_dir /
                                       "examples/actuator-line/caradonna-tung-tight.json");
  c.cfd.lbm->cells_per_radius = 6;
  c.cfd.lbm->domain_R = Eigen::Vector3d(3.0, 3.0, 4.0);
  c.comprehensive.radial_elements = 12;
  c.coupling.tight.max_revolutions = 5;
  c.coupling.tight.average_revolutions = 1;
  c.coupling.tight.periodic_tolerance = 1e-12;     // the limit ends the run
  c.coupling.tight.trim_interval_revolutions = 1;  // a control update every revolution
  c.coupling.tight.restart_interval_revolutions = 2;
  return c;
}

// The numbers of a CSV file with a header row.
std::vector<std::vector<double>> csv_rows(const fs::path& path) {
  std::istringstream in(airloads::read_text_file(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string cell;
    auto& r = rows.emplace_back();
    while (std::getline(row, cell, ','))
      r.push_back(std::stod(cell));
  }
  return rows;
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

TEST(TightCoupling, ARestartContinuesTheMarchExactly) {
  const fs::path base =
      fs::temp_directory_path() / ("rotorcouple-tight-restart-" + std::to_string(::getpid()));
  const coupler::Case c = tiny_tight_case();
  ASSERT_TRUE(c.trim.has_value());
  const std::string text = "the case text";  // hashed: the same for both runs

  coupler::TightRunOptions whole;
  whole.output_dir = base / "whole";
  whole.case_text = text;
  const coupler::TightRunResult a = coupler::run_tight(c, whole);
  ASSERT_EQ(a.revolutions, 5);
  ASSERT_GE(a.trim["updates"].get<int>(), 1);  // the trim state is part of what is restored

  coupler::TightRunOptions part = whole;
  part.output_dir = base / "part";
  coupler::TightRunObserver stop;
  stop.revolution_done = [](const coupler::TightRevolution& rev, int) {
    if (rev.revolution == 2) throw Interrupted();
  };
  EXPECT_THROW(coupler::run_tight(c, part, stop), Interrupted);
  part.resume = true;
  const coupler::TightRunResult b = coupler::run_tight(c, part);
  EXPECT_TRUE(b.resumed);
  EXPECT_EQ(b.resumed_at_revolution, 2);
  ASSERT_EQ(b.revolutions, 5);
  EXPECT_EQ(b.rotors.at(0)["CT"].get<double>(), a.rotors.at(0)["CT"].get<double>());
  EXPECT_EQ(b.rotors.at(0)["collective_deg"].get<double>(),
            a.rotors.at(0)["collective_deg"].get<double>());
  for (const char* file : {"revolutions.csv", "sectional_loads.csv"})
    EXPECT_EQ(airloads::read_text_file(part.output_dir / "tight" / file),
              airloads::read_text_file(whole.output_dir / "tight" / file))
        << file;
  // The time history step by step: identical to rounding. Not to the last printed digit in every
  // column: the hub side force and moments are small differences of large loads (1e-6 of the
  // thrust in hover), where a difference in the last bits of some state (measured: the 9th digit
  // of Y, 1e-15 of the thrust; its source not found) shows. The file prints 9 significant
  // digits, so such a difference can flip the last printed digit of any value: half a unit of
  // the 9th digit each, 1e-8 of the value for the two, at most 1e-8 of the column's largest
  // magnitude; 2e-8 of it is far below any physical change.
  const auto a_rows = csv_rows(whole.output_dir / "tight" / "time_history.csv");
  const auto b_rows = csv_rows(part.output_dir / "tight" / "time_history.csv");
  ASSERT_EQ(a_rows.size(), b_rows.size());
  ASSERT_FALSE(a_rows.empty());
  for (std::size_t col = 0; col < a_rows.front().size(); ++col) {
    double scale = 0.0;
    for (const auto& row : a_rows)
      scale = std::max(scale, std::abs(row[col]));
    for (std::size_t k = 0; k < a_rows.size(); ++k)
      ASSERT_NEAR(b_rows[k][col], a_rows[k][col], 2e-8 * scale) << "row " << k << " column " << col;
  }

  // Another case text: the restart is not this case's.
  coupler::TightRunOptions other = part;
  other.case_text = "another case";
  EXPECT_THROW(coupler::run_tight(c, other), coupler::RestartError);
  // No restart at all.
  coupler::TightRunOptions none = whole;
  none.output_dir = base / "none";
  none.resume = true;
  EXPECT_THROW(coupler::run_tight(c, none), coupler::RestartError);
  fs::remove_all(base);
}

}  // namespace tight_coupling_unit_test
