// Parameter sweeps (coupler/sweep.hpp): the axis text and its errors, the grid's order, the case
// at a point and its errors, and a hover thrust sweep of the Caradonna-Tung lifting line whose
// points are the trims one would run by hand (to the trim's tolerance, since each point starts
// from its neighbour), with a failed point marked and passed, and a second sweep over the same
// folder taking the finished points and running only those whose case changed.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "airloads/input_error.hpp"
#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "coupler/rotor_trim.hpp"
#include "coupler/sweep.hpp"
#include "tests/coupler/coupler_test_support.hpp"

using namespace rotorcouple::coupler;
using nlohmann::json;
using rotorcouple::InputError;

namespace {
namespace fs = std::filesystem;

using rotorcouple::coupler::test::source_dir;
const fs::path hover_case = source_dir / "examples/caradonna-tung/hover-8deg.json";

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rotorcouple-sweep-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// The location an InputError names for the text, or "" when it throws nothing.
std::string error_location(const std::string& text) {
  try {
    (void)parse_sweep_axis(text);
  } catch (const InputError& e) {
    return e.location();
  }
  return "";
}

TEST(SweepAxis, ACountGivesEvenlySpacedValuesWithBothEnds) {
  const SweepAxis a = parse_sweep_axis("/trim/targets/0/value=0.001:0.006:6");
  EXPECT_EQ(a.pointer, "/trim/targets/0/value");
  ASSERT_EQ(a.values.size(), 6u);
  // Rounded to 12 digits: the doubles of the decimal values, not a + (b - a) k / 5's rounding.
  EXPECT_EQ(a.values, (std::vector<double>{0.001, 0.002, 0.003, 0.004, 0.005, 0.006}));
  EXPECT_EQ(parse_sweep_axis("/flight/speed_m_s=0:77.385:8").values.at(1), 11.055);

  const SweepAxis descending = parse_sweep_axis("/flight/speed_m_s=40:0:3");
  EXPECT_EQ(descending.values, (std::vector<double>{40.0, 20.0, 0.0}));
  EXPECT_EQ(parse_sweep_axis("/x=2.5:9:1").values, std::vector<double>{2.5});
  EXPECT_EQ(parse_sweep_axis("/x=-1e-3").values, std::vector<double>{-1e-3});
}

TEST(SweepAxis, MalformedTextNamesTheOptionAndWhatWasExpected) {
  for (const char* bad : {"trim/targets/0/value=1:2:3", "/x", "=1:2:3", "/x=1:2", "/x=1:2:3:4",
                          "/x=a:2:3", "/x=1:2:0", "/x=1:2:2.5", "/x=1:2:", "/x=", "/x=1::3"}) {
    EXPECT_EQ(error_location(bad), "--set") << bad;
  }
  try {
    (void)parse_sweep_axis("/x=1:two:3");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.value(), "/x=1:two:3");
    EXPECT_NE(std::string(e.what()).find("'two' is not a number"), std::string::npos) << e.what();
  }
}

TEST(SweepGrid, EveryCombinationWithTheLastAxisFastest) {
  const std::vector<SweepAxis> axes{{"/a", {1.0, 2.0}}, {"/b", {10.0, 20.0, 30.0}}};
  const std::vector<std::vector<double>> grid = sweep_grid(axes);
  const std::vector<std::vector<double>> expected{{1, 10}, {1, 20}, {1, 30},
                                                  {2, 10}, {2, 20}, {2, 30}};
  EXPECT_EQ(grid, expected);
}

TEST(CaseAtPoint, SetsNumbersAndNewKeysOfExistingObjectsOnly) {
  const json base = {{"trim", {{"targets", {{{"value", 0.004}}}}}}, {"name", "x"}};
  const json c =
      case_at_point(base, {{"/trim/targets/0/value", {}}, {"/trim/new_key", {}}}, {0.002, 3.0});
  EXPECT_EQ(c.at("/trim/targets/0/value"_json_pointer).get<double>(), 0.002);
  EXPECT_EQ(c.at("/trim/new_key"_json_pointer).get<double>(), 3.0);
  EXPECT_EQ(base.at("/trim/targets/0/value"_json_pointer).get<double>(), 0.004);  // a copy

  auto location_and_value = [&](const std::string& pointer) {
    try {
      (void)case_at_point(base, {{pointer, {}}}, {1.0});
    } catch (const InputError& e) {
      return e.location() + " " + e.value();
    }
    return std::string("no error");
  };
  EXPECT_EQ(location_and_value("/name"), "--set /name = \"x\"");                  // not a number
  EXPECT_EQ(location_and_value("/flight/speed_m_s"), "--set /flight/speed_m_s");  // no parent
  EXPECT_EQ(location_and_value("/trim/targets/0/value/x"), "--set /trim/targets/0/value/x");
  EXPECT_EQ(location_and_value("/trim/targets/~9"), "--set /trim/targets/~9");  // bad pointer
}

// The trim of the case file at one thrust target, run the usual way (from the case's start).
RotorTrimOutcome trim_at(double ct) {
  auto j = json::parse(rotorcouple::airloads::read_text_file(hover_case));
  j["trim"]["targets"][0]["value"] = ct;
  const Case c = parse_case(j.dump(), hover_case);
  return solve_rotor_trim(c, make_rotor_models(c));
}

TEST(Sweep, AHoverThrustSweepGivesTheTrimsRunOneByOne) {
  SweepOptions o;
  o.output_dir = scratch("thrust");
  o.jobs = 2;
  o.run_gnuplot = false;
  std::size_t reported = 0;
  const SweepResult r =
      run_sweep(hover_case, {parse_sweep_axis("/trim/targets/0/value=0.002:0.006:5")}, o,
                [&](std::size_t, std::size_t n, const SweepPoint&) {
                  EXPECT_EQ(n, 5u);
                  ++reported;
                });
  EXPECT_EQ(reported, 5u);
  ASSERT_EQ(r.points.size(), 5u);
  double last_cq = 0.0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    const SweepPoint& p = r.points[i];
    const double ct_target = 0.002 + 0.001 * static_cast<double>(i);
    ASSERT_TRUE(p.converged && !p.failed) << i << ": " << p.message;
    const json& rotor = p.rotors.at(0);
    // The case's target tolerance is 1e-6 in CT (the trim converges when the residual is
    // below it); CQ of the same trim started elsewhere agrees to that tolerance's effect on
    // CQ, dCQ/dCT ~ 0.1 (the polar's slope), so 1e-7.
    EXPECT_NEAR(rotor.at("CT").get<double>(), ct_target, 1e-6) << i;
    const RotorTrimOutcome alone = trim_at(ct_target);
    ASSERT_TRUE(alone.result.converged);
    EXPECT_NEAR(rotor.at("CQ").get<double>(), alone.rotors.at(0).CQ, 1e-7) << i;
    EXPECT_GT(rotor.at("CQ").get<double>(), last_cq) << i;  // power rises with thrust
    last_cq = rotor.at("CQ").get<double>();
    EXPECT_TRUE(fs::exists(o.output_dir / ("point-00" + std::to_string(i)) / "case.json"));
  }
  // One CSV row per point and rotor (and the header), the JSON in grid order.
  std::istringstream csv(rotorcouple::airloads::read_text_file(o.output_dir / "sweep.csv"));
  std::string line;
  int lines = 0;
  while (std::getline(csv, line))
    ++lines;
  EXPECT_EQ(lines, 6);
  const json sweep =
      json::parse(rotorcouple::airloads::read_text_file(o.output_dir / "sweep.json"));
  EXPECT_EQ(sweep.at("points").at(4).at("values").at("/trim/targets/0/value").get<double>(), 0.006);
  EXPECT_TRUE(fs::exists(o.output_dir / "plots/sweep.gp"));
  fs::remove_all(o.output_dir);
}

TEST(Sweep, AFailedPointIsMarkedAndTheSweepGoesOn) {
  SweepOptions o;
  o.output_dir = scratch("failed");
  o.write_plots = false;
  // The middle radius is 0: the loader rejects it, naming the key.
  const SweepResult r =
      run_sweep(hover_case, {parse_sweep_axis("/rotors/0/radius_m=1.143:-1.143:3")}, o);
  ASSERT_EQ(r.points.size(), 3u);
  EXPECT_TRUE(r.points[0].converged);
  EXPECT_TRUE(r.points[1].failed);
  EXPECT_NE(r.points[1].message.find("/rotors/0/radius_m"), std::string::npos)
      << r.points[1].message;
  EXPECT_TRUE(r.points[2].failed);
  EXPECT_TRUE(r.points[1].rotors.empty());
  const std::string csv = rotorcouple::airloads::read_text_file(o.output_dir / "sweep.csv");
  EXPECT_NE(csv.find("\n1,0,0,1,,nan"), std::string::npos) << csv;
  fs::remove_all(o.output_dir);
}

TEST(Sweep, ASecondSweepTakesTheFinishedPointsAndRunsTheChangedOnes) {
  SweepOptions o;
  o.output_dir = scratch("resume");
  o.write_plots = false;
  const SweepResult first =
      run_sweep(hover_case, {parse_sweep_axis("/trim/targets/0/value=0.003:0.005:3")}, o);
  // A sweep stopped during its last point: that point has a case but no result.
  fs::remove(o.output_dir / "point-002/result.json");
  const SweepResult second =
      run_sweep(hover_case, {parse_sweep_axis("/trim/targets/0/value=0.003:0.005:3")}, o);
  EXPECT_TRUE(second.points[0].resumed && second.points[1].resumed);
  EXPECT_FALSE(second.points[2].resumed);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(second.points[i].rotors, first.points[i].rotors) << i;  // the same trims

  // A changed grid: only the points whose case text changed run again.
  const SweepResult third =
      run_sweep(hover_case, {parse_sweep_axis("/trim/targets/0/value=0.003:0.007:3")}, o);
  EXPECT_TRUE(third.points[0].resumed);
  EXPECT_FALSE(third.points[1].resumed || third.points[2].resumed);
  EXPECT_NEAR(third.points[2].rotors.at(0).at("CT").get<double>(), 0.007, 1e-6);
  fs::remove_all(o.output_dir);
}

TEST(Sweep, NoAxisOrABadPointerFailsBeforeAnythingRuns) {
  SweepOptions o;
  o.output_dir = scratch("bad");
  EXPECT_THROW((void)run_sweep(hover_case, {}, o), InputError);
  EXPECT_THROW((void)run_sweep(hover_case, {parse_sweep_axis("/no/such/key=1:2:2")}, o),
               InputError);
  EXPECT_FALSE(fs::exists(o.output_dir));
}

}  // namespace
