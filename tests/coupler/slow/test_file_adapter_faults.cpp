// A coupled run through the file adapter whose external program fails in cycle 2 (crash, abort,
// hang, garbage, NaN, partial or missing output: tests/coupler/slow/faulty_momentum_cfd.py)
// stops with that failure's own error naming the file or program, keeps the state of the last
// completed cycle (cycle 1), and, resumed with the program fixed, continues from there to the
// same result as a run that never failed (issue 6). The program is the template
// examples/external-cfd/momentum_cfd.py on a 24 x 12 exchange grid: deterministic, so "the same"
// is bit for bit (every number of the restart is written in round-trip form).
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/process.hpp>
#include <nlohmann/json.hpp>

#include "adapters/exchange_files.hpp"
#include "adapters/file_adapter.hpp"
#include "airloads/text_file.hpp"
#include "coupler/case.hpp"
#include "coupler/coupled_run.hpp"
#include "coupler/restart_state.hpp"
#include "tests/common/python_interpreter.hpp"

namespace {
namespace fs = std::filesystem;
namespace bp = boost::process;
using namespace rotorcouple;
using adapters::FileProtocolFailure;

const fs::path source_dir = ROTORCOUPLE_SOURCE_DIR;
const fs::path template_program = source_dir / "examples/external-cfd/momentum_cfd.py";
const fs::path faulty_program = source_dir / "tests/coupler/slow/faulty_momentum_cfd.py";
constexpr int fail_cycle = 2;

using rotorcouple::test::python3;

std::string case_text() {
  auto j = nlohmann::json::parse(
      airloads::read_text_file(source_dir / "examples/external-cfd/coupled-hover.json"));
  j["comprehensive"]["azimuth_steps"] = 24;
  j["comprehensive"]["radial_elements"] = 12;
  j["coupling"]["max_cycles"] = 12;
  return j.dump(2);
}
// Where the case "is" (its airfoil path is relative to examples/external-cfd); never written.
const fs::path case_path = source_dir / "examples/external-cfd/fault-test.json";

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("rotorcouple-faults-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

adapters::FileAdapter adapter(const fs::path& out, std::vector<std::string> argv,
                              double timeout_s = 60.0) {
  adapters::FileAdapterOptions o;
  o.argv = std::move(argv);
  o.exchange_dir = out / "cfd-exchange";
  o.timeout_s = timeout_s;
  return adapters::FileAdapter(o);
}
adapters::FileAdapter good_adapter(const fs::path& out) {
  return adapter(out, {python3(), template_program.string(), "{request}"});
}

coupler::CoupledRunOptions options(const fs::path& out, const std::string& text, bool resume) {
  coupler::CoupledRunOptions o;
  o.output_dir = out;
  o.resume = resume;
  o.case_text = text;
  o.write_plots = false;
  return o;
}

// The uninterrupted run, once for all faults.
const coupler::CoupledRunResult& reference() {
  static const coupler::CoupledRunResult r = [] {
    const std::string text = case_text();
    const coupler::Case c = coupler::parse_case(text, case_path);
    const fs::path out = scratch("reference");
    adapters::FileAdapter cfd = good_adapter(out);
    coupler::CoupledRunResult result = coupler::run_coupled(c, cfd, options(out, text, false));
    fs::remove_all(out);
    return result;
  }();
  return r;
}

struct Fault {
  std::string mode;
  FileProtocolFailure failure;
  std::string named;           // what the message must name besides the file or program
  bool names_program = false;  // the program's failure: the message names the interpreter
  std::string file() const { return names_program ? python3() : named; }
};

void PrintTo(const Fault& f, std::ostream* os) {
  *os << f.mode;
}

class FileAdapterFault : public testing::TestWithParam<Fault> {};

TEST_P(FileAdapterFault, GivesItsErrorAndResumesFromTheLastCompletedCycle) {
  if (python3().empty()) GTEST_SKIP() << "python3 is not on PATH";
  const Fault& fault = GetParam();
  const coupler::CoupledRunResult& expected = reference();
  ASSERT_TRUE(expected.converged) << expected.stop_reason;
  ASSERT_GT(expected.cycles, fail_cycle + 1) << "the fault must hit before convergence";

  const std::string text = case_text();
  const coupler::Case c = coupler::parse_case(text, case_path);
  const fs::path out = scratch(fault.mode);
  {
    // 15 s: far more than a cycle of the template on this grid takes even on a loaded machine
    // (2 s was not: python3 runs of 1-3 s were seen at a load of 16 on 2 cores); the hang
    // would take 600 s.
    adapters::FileAdapter faulty = adapter(
        out,
        {python3(), faulty_program.string(), fault.mode, std::to_string(fail_cycle), "{request}"},
        15.0);
    try {
      coupler::run_coupled(c, faulty, options(out, text, false));
      ADD_FAILURE() << fault.mode << ": the run did not fail";
    } catch (const adapters::FileProtocolError& e) {
      EXPECT_EQ(e.failure(), fault.failure) << e.what();
      EXPECT_NE(std::string(e.what()).find(fault.named), std::string::npos) << e.what();
      EXPECT_NE(e.file().find(fault.file()), std::string::npos) << e.file();
      // The failed attempt is kept for inspection.
      EXPECT_TRUE(fs::exists(out / "cfd-exchange" / "cycle-0002" / "request.json"));
    }
  }
  // The state of the last completed cycle is on disk ...
  const coupler::RestartState state = coupler::load_restart(out, coupler::case_hash(text));
  EXPECT_EQ(state.completed_cycles, fail_cycle);
  EXPECT_FALSE(state.finished);
  // ... and a resume with the fixed program continues from it to the uninterrupted result.
  adapters::FileAdapter fixed = good_adapter(out);
  const coupler::CoupledRunResult resumed =
      coupler::run_coupled(c, fixed, options(out, text, true));
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.resumed_at_cycle, fail_cycle);
  EXPECT_EQ(resumed.converged, expected.converged);
  ASSERT_EQ(resumed.history.size(), expected.history.size());
  for (std::size_t n = 0; n < expected.history.size(); ++n) {
    const coupler::RotorCycleRecord &a = resumed.history[n].rotors.at(0),
                                    &b = expected.history[n].rotors.at(0);
    EXPECT_EQ(a.collective_rad, b.collective_rad) << "cycle " << n;
    EXPECT_EQ(a.CT, b.CT) << "cycle " << n;
    EXPECT_EQ(a.cfd_CT, b.cfd_CT) << "cycle " << n;
    EXPECT_EQ(a.airload_residual_relative, b.airload_residual_relative) << "cycle " << n;
  }
  // The retried cycle ran in a fresh folder; the failed attempt was moved aside.
  EXPECT_TRUE(fs::exists(out / "cfd-exchange" / "cycle-0002" / "result.json"));
  EXPECT_TRUE(fs::exists(out / "cfd-exchange" / "cycle-0002.attempt-1" / "stderr.log"));
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FileAdapterFault,
    testing::Values(Fault{"crash", FileProtocolFailure::nonzero_exit, "exited with status 3", true},
                    Fault{"abort", FileProtocolFailure::killed_by_signal, "signal 6", true},
                    Fault{"hang", FileProtocolFailure::timed_out, "timed out after 15 s", true},
                    Fault{"garbage", FileProtocolFailure::malformed_json, "result.json"},
                    Fault{"nan", FileProtocolFailure::non_finite, "0-main-cfd-airloads.csv"},
                    Fault{"partial", FileProtocolFailure::malformed_map, "0-main-cfd-airloads.csv"},
                    Fault{"missing", FileProtocolFailure::missing_file, "result.json"}),
    [](const testing::TestParamInfo<Fault>& p) { return p.param.mode; });

}  // namespace
