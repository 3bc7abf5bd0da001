// Tight coupling on a tiny lattice (6 cells per radius, a 3 x 3 x 4 R box, 12 blade elements):
// the restart written after every revolution continues the march exactly, the trim while
// time-marching included; a restart of another case is refused. (The physics checks, tight
// against loose coupling, are slow tests: tests/coupler/slow/test_tight_coupling.cpp.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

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
  for (const char* file : {"revolutions.csv", "time_history.csv", "sectional_loads.csv"})
    EXPECT_EQ(airloads::read_text_file(part.output_dir / "tight" / file),
              airloads::read_text_file(whole.output_dir / "tight" / file))
        << file;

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
