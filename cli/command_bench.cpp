// rotorcouple bench lbm [--cells N] [--threads T] [--precision double|float] [--steps S]
//                       [--repeats K] [--smagorinsky C] [--forced-disk] [--refined] [--lines]
//                       [--json]
// Kernel speed in million lattice-cell updates per second (DESIGN.md §5).
// rotorcouple bench comprehensive [CASE.json | --airfoil TABLE] [--repeats K] [--json]
// Thread CPU time of one periodic response with loads (issue 3: 4 blades x 40 elements x 72
// steps, Peters-He), cold and warm-started; with CASE.json, of the case's first rotor at its
// given controls and flight condition. Figures, never tests.
// rotorcouple bench fv [--cells N] [--steps MAX] [--threads T] [--json]
// Finite-volume hover disk (solvers/fv/benchmark.hpp) with N cells per radius (default grid if
// absent): cells, iterations and seconds to a scaled residual drop of 1e-6 (at most MAX
// iterations, default 1000), the time per cell and iteration and the wall time per phase of the
// outer iteration.
#include <nlohmann/json.hpp>
#include <ostream>

#include "airloads/airfoil_io.hpp"
#include "airloads/input_error.hpp"
#include "cli/application.hpp"
#include "cli/commands.hpp"
#include "coupler/case.hpp"
#include "coupler/comprehensive_setup.hpp"
#include "solvers/comprehensive/benchmark.hpp"
#include "solvers/fv/benchmark.hpp"
#include "solvers/lbm/benchmark.hpp"

namespace rotorcouple::cli {
namespace {
long checked(const Arguments& args, const std::string& name, long fallback, long min, long max) {
  const long v = args.integer(name).value_or(fallback);
  if (v < min || v > max)
    throw InputError("", "command line", "--" + name + " " + std::to_string(v),
                     "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}
}  // namespace

int run_comprehensive_bench(const Arguments& args, std::ostream& out) {
  const int repeats = static_cast<int>(checked(args, "repeats", 10, 1, 1000));
  comprehensive::PeriodicResponseTiming t;
  std::string what;
  if (args.positional().size() == 2) {
    const coupler::Case c = coupler::load_case(args.positional()[1]);
    const std::vector<comprehensive::RotorModel> models = coupler::make_rotor_models(c);
    t = comprehensive::time_periodic_response(models.front(),
                                              coupler::rotor_controls(c.rotors.front()),
                                              coupler::rotor_flight_condition(c, 0), repeats);
    what = "case " + c.name + ", rotor " + c.rotors.front().geometry.name;
  } else {
    const auto airfoil = args.option("airfoil");
    if (!airfoil)
      throw InputError("", "command line", "bench comprehensive without a case",
                       "CASE.json, or --airfoil TABLE for the built-in UH-60A-like rotor");
    t = comprehensive::time_periodic_response(
        std::make_shared<const airloads::AirfoilTable>(airloads::load_airfoil_table(*airfoil)), 0.3,
        repeats);
    what = "UH-60A-like rotor, 4 blades x 40 elements x 72 steps, Peters-He 4x4, mu = 0.3";
  }
  if (args.flag("json")) {
    const nlohmann::json j = {{"benchmark", "comprehensive"},
                              {"configuration", what},
                              {"warm_ms_per_periodic_response", t.warm_ms},
                              {"warm_revolutions", t.warm_revolutions},
                              {"ms_per_revolution", t.per_revolution_ms},
                              {"cold_ms", t.cold_ms},
                              {"cold_revolutions", t.cold_revolutions},
                              {"chain_ms_per_periodic_response", t.chain_ms},
                              {"chain_revolutions", t.chain_revolutions},
                              {"evaluations", 1 + 2 * t.warm_repetitions},
                              {"CT", t.CT}};
    out << j.dump(2) << "\n";
  } else {
    out << "periodic response, " << what << ": warm " << t.warm_ms << " ms (" << t.warm_revolutions
        << " revolutions, " << t.per_revolution_ms << " ms/revolution, mean of "
        << t.warm_repetitions << "), trim-like chain " << t.chain_ms << " ms ("
        << t.chain_revolutions << " revolutions), cold " << t.cold_ms << " ms ("
        << t.cold_revolutions << " revolutions); thread CPU time; CT " << t.CT << "\n";
  }
  return exit_success;
}

int run_fv_bench(const Arguments& args, std::ostream& out) {
  fv::BenchmarkOptions options;
  options.cells_per_radius = static_cast<int>(checked(args, "cells", 0, 0, 256));
  options.max_iterations = checked(args, "steps", 1000, 1, 1000000);
  options.threads = static_cast<int>(checked(args, "threads", 0, 0, 1024));
  const fv::BenchmarkResult r = fv::run_hover_benchmark(options);
  if (args.flag("json")) {
    out << fv::to_json(r) << "\n";
  } else {
    out << "finite-volume hover disk, " << r.grid << ", " << r.threads
        << " thread(s): " << r.iterations << " iterations in " << r.seconds << " s, residual "
        << r.residual << (r.reached ? " (drop reached)" : " (drop NOT reached)") << ", "
        << r.seconds_per_cell_iteration * 1e6 << " us per cell and iteration (momentum "
        << r.momentum_seconds << " s, pressure " << r.pressure_seconds << " s, "
        << r.mean_pressure_iterations << " CG iterations per outer iteration), v_disk/v_h "
        << r.induced_velocity_ratio << "\nwall time per phase:\n"
        << fv::profile_table(r);
  }
  return exit_success;
}

int run_bench(const Arguments& args, std::ostream& out, std::ostream& /*err*/) {
  if (args.positional().at(0) == "comprehensive") return run_comprehensive_bench(args, out);
  if (args.positional().at(0) == "fv") return run_fv_bench(args, out);
  if (args.positional().at(0) != "lbm")
    throw InputError("", "command line", "'" + args.positional()[0] + "'",
                     "a benchmark name: lbm, fv or comprehensive");
  if (args.positional().size() > 1)
    throw InputError("", "command line", "'" + args.positional()[1] + "'",
                     "no case file for bench lbm");
  lbm::BenchmarkOptions options;
  options.cells_per_side = static_cast<int>(checked(args, "cells", 128, 8, 1024));
  options.threads = static_cast<int>(checked(args, "threads", 0, 0, 1024));
  options.steps = static_cast<int>(checked(args, "steps", 0, 0, 1000000));
  options.repeats = static_cast<int>(checked(args, "repeats", 3, 1, 100));
  options.forced_disk = args.flag("forced-disk");
  options.refined = args.flag("refined");  // one refinement level over the middle half
  options.lines = args.flag("lines");      // four turning actuator lines
  if (options.refined && options.lines)
    throw InputError("", "command line", "--refined --lines",
                     "one of them (lines on refined levels are not supported yet)");
  if (const auto cs = args.number("smagorinsky")) {
    if (*cs < 0.0 || *cs > 1.0)
      throw InputError("", "command line", "--smagorinsky " + std::to_string(*cs),
                       "a Smagorinsky constant in [0, 1] (0 switches the subgrid model off)");
    options.smagorinsky_constant = *cs;
  }
  const std::string precision = args.option("precision").value_or("double");
  if (precision != "double" && precision != "float")
    throw InputError("", "command line", "--precision " + precision, "double or float");
  options.precision = precision == "float" ? lbm::Precision::Float : lbm::Precision::Double;

  const lbm::BenchmarkResult r = lbm::run_kernel_benchmark(options);
  if (args.flag("json")) {
    out << lbm::to_json(r) << "\n";
  } else {
    out << "D3Q19 kernel, " << r.cells << " cells, " << r.threads << " thread(s), " << precision
        << ": " << r.mlups << " MLUPS (" << r.bytes_per_cell << " bytes/cell, " << r.steps
        << " steps in " << r.seconds << " s, cpu utilisation " << r.cpu_utilization << ")\n";
    if (r.refined)
      out << "refined (one level over the middle half): " << r.mlups
          << " MLUPS counted per real cell update, " << r.fine_equivalent_mlups
          << " MLUPS per fine-equivalent cell\n";
    if (r.line_elements > 0)
      out << "actuator lines: " << r.line_elements << " elements, " << r.line_cells
          << " distinct stencil cells per step, " << 100.0 * r.line_time_fraction
          << " % of the step time (stencil, sampling, projection)\n";
  }
  return exit_success;
}

}  // namespace rotorcouple::cli
