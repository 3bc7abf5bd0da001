#include "solvers/lbm/benchmark.hpp"

#include <omp.h>
#include <time.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "solvers/lbm/actuator_line.hpp"
#include "solvers/lbm/refinement.hpp"

namespace rotorcouple::lbm {
namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A Taylor-Green-like field at lattice point p of an n^3 cube, so that the arithmetic sees
// realistic values.
FlowSample taylor_green_state(int n, double px, double py, double pz) {
  const double k = 2.0 * std::numbers::pi / n;
  const double x = k * px, y = k * py, z = k * pz;
  return FlowSample{1.0,
                    {0.05 * std::sin(x) * std::cos(y) * std::cos(z),
                     -0.05 * std::cos(x) * std::sin(y) * std::cos(z), 0.0}};
}

struct Timing {
  int steps = 0;
  double seconds = 0.0;  // best wall time of the repeats
  double cpu_seconds = 0.0;
};

// Times advance(k) = k steps: `warmup` steps first, then (options.steps <= 0) as many steps as
// take about a second, rounded up to a multiple of `step_multiple`, and the best of
// options.repeats runs.
template <class Advance>
Timing time_steps(const BenchmarkOptions& options, int warmup, int step_multiple, Advance advance) {
  using Clock = std::chrono::steady_clock;
  advance(warmup);
  Timing t;
  t.steps = options.steps;
  if (t.steps <= 0) {
    const auto t0 = Clock::now();
    advance(warmup);
    const double per_step = std::chrono::duration<double>(Clock::now() - t0).count() / warmup;
    t.steps = std::max(2, step_multiple * static_cast<int>(std::ceil(
                                              1.0 / std::max(per_step, 1e-6) / step_multiple)));
  }
  for (int r = 0; r < std::max(1, options.repeats); ++r) {
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu_seconds();
    advance(t.steps);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r == 0 || wall < t.seconds) {
      t.seconds = wall;
      t.cpu_seconds = process_cpu_seconds() - cpu0;
    }
  }
  return t;
}

// The fields every benchmark reports; mlups and the cell counts are the caller's.
BenchmarkResult timed_result(const BenchmarkOptions& options, int threads, const Timing& t) {
  BenchmarkResult r;
  r.threads = threads;
  r.precision = options.precision;
  r.bytes_per_cell = d3q19::kQ * bytes_per_value(options.precision);
  r.bytes_moved_per_cell = 2 * r.bytes_per_cell;
  r.steps = t.steps;
  r.seconds = t.seconds;
  r.cpu_utilization = t.cpu_seconds / (t.seconds * threads);
  r.smagorinsky_constant = options.smagorinsky_constant;
  return r;
}

// The refined cube: the same field, one level over cells n/4 .. 3n/4 (refinement.hpp).
BenchmarkResult run_refined_benchmark(const BenchmarkOptions& options) {
  const int n = options.cells_per_side;
  RefinedConfig config;
  config.coarse.size = {n, n, n};
  config.coarse.precision = options.precision;
  config.coarse.relaxation_time = 0.52;
  config.coarse.smagorinsky_constant = options.smagorinsky_constant;
  config.coarse.threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  config.coarse.divergence_check_interval = 0;
  config.boxes = {{{n / 4, n / 4, n / 4}, {3 * n / 4, 3 * n / 4, 3 * n / 4}}};
  RefinedLattice lattice(config);
  lattice.initialize([&](const Vec3& p) { return taylor_green_state(n, p[0], p[1], p[2]); });
  const Timing t = time_steps(options, 2, 1, [&](int k) { lattice.step(k); });
  lattice.check_divergence();
  const auto coarse_fluid = static_cast<double>(n) * n * n - std::pow(n / 2, 3);
  const auto fine_cells = static_cast<double>(lattice.level(1).config().size.cells());
  BenchmarkResult r = timed_result(options, config.coarse.threads, t);
  r.refined = true;
  r.cells = static_cast<std::int64_t>(coarse_fluid + fine_cells);
  r.mlups = (coarse_fluid + 2.0 * fine_cells) * t.steps / t.seconds / 1e6;
  r.fine_equivalent_mlups = lattice.fine_equivalent_updates_per_step() * t.steps / t.seconds / 1e6;
  return r;
}

// The periodic n^3 cube of every uniform benchmark.
SolverConfig cube_config(const BenchmarkOptions& options) {
  const int n = options.cells_per_side;
  SolverConfig config;
  config.size = {n, n, n};
  config.precision = options.precision;
  config.relaxation_time = 0.52;  // low viscosity, as in a rotor wake
  config.smagorinsky_constant = options.smagorinsky_constant;
  config.threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  config.divergence_check_interval = 0;
  return config;
}

std::unique_ptr<Solver> taylor_green_cube(const SolverConfig& config) {
  const int n = config.size.nx;
  auto solver = Solver::create(config);
  solver->initialize([&](const CellIndex& c) { return taylor_green_state(n, c[0], c[1], c[2]); });
  return solver;
}

// The periodic cube with four turning actuator lines (BenchmarkOptions::lines).
BenchmarkResult run_lines_benchmark(const BenchmarkOptions& options) {
  const int n = options.cells_per_side;
  const SolverConfig config = cube_config(options);
  const auto solver = taylor_green_cube(config);
  const double radius = n / 4.0, omega = 0.5 / radius;  // tip: half a cell per step
  constexpr int blades = 4, per_blade = 40;
  const ProjectionKernel kernel;
  std::vector<ActuatorPoint> points(blades * per_blade);
  KernelStencil stencil;
  std::int64_t step = 0;
  double line_seconds = 0.0, cells = 0.0;
  auto line_step = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < blades; ++b) {
      const double psi = omega * static_cast<double>(step) + 2.0 * std::numbers::pi * b / blades;
      const double c = std::cos(psi), s = std::sin(psi);
      for (int i = 0; i < per_blade; ++i) {
        ActuatorPoint& p = points[static_cast<std::size_t>(b * per_blade + i)];
        const double r = radius * (0.2 + 0.8 * (i + 0.5) / per_blade);
        p.position = {n / 2.0 + r * c, n / 2.0 + r * s, n / 2.0};
        p.span_axis = {c, s, 0.0};
        p.chord_axis = {s, -c, 0.0};  // trailing edge behind the motion
        p.thickness_axis = {0.0, 0.0, 1.0};
        p.span_width = 0.8 * radius / per_blade;
        p.chord = 0.07 * radius;
      }
    }
    rebuild_kernel_stencil(points, kernel, config.size, stencil, config.threads);
    const std::vector<Vec3> u = sample_velocities(*solver, points, stencil);
    // A load from the sample, as a blade element's is: a push down and a drag of the air.
    for (std::size_t q = 0; q < points.size(); ++q)
      points[q].force = {-1e-3 * u[q][0], -1e-3 * u[q][1], -1e-6};
    solver->set_forces(project_forces(points, stencil));
    cells += static_cast<double>(stencil.distinct_cells.size());
    line_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::int64_t line_steps = 0;
  double total_seconds = 0.0;
  const Timing t = time_steps(options, 4, 2, [&](int k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int q = 0; q < k; ++q) {
      line_step();
      solver->step(1);
      ++step;
      ++line_steps;
    }
    total_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  solver->check_divergence();
  BenchmarkResult r = timed_result(options, config.threads, t);
  r.cells = config.size.cells();
  r.mlups = static_cast<double>(r.cells) * t.steps / t.seconds / 1e6;
  r.line_elements = static_cast<int>(points.size());
  r.line_cells = cells / static_cast<double>(line_steps);
  // Over every step run (warm-up and repeats): the lines' share of the wall time.
  r.line_time_fraction = line_seconds / total_seconds;
  return r;
}

}  // namespace

BenchmarkResult run_kernel_benchmark(const BenchmarkOptions& options) {
  if (options.refined) return run_refined_benchmark(options);
  if (options.lines) return run_lines_benchmark(options);
  const int n = options.cells_per_side;
  const SolverConfig config = cube_config(options);
  const auto solver = taylor_green_cube(config);
  std::vector<CellForce> forces;
  if (options.forced_disk) {
    const double r = n / 4.0;
    for (int z = n / 2; z < n / 2 + 2; ++z) {
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const double dx = x - n / 2.0, dy = y - n / 2.0;
          if (dx * dx + dy * dy <= r * r) forces.push_back({{x, y, z}, {0.0, 0.0, -1e-5}});
        }
      }
    }
    solver->set_forces(forces);
  }
  // Warm-up of 4 steps (page faults, caches, both parities); an even step count, so that the
  // timed runs end on the same parity.
  const Timing t = time_steps(options, 4, 2, [&](int k) { solver->step(k); });
  solver->check_divergence();
  BenchmarkResult r = timed_result(options, config.threads, t);
  r.cells = config.size.cells();
  r.mlups = static_cast<double>(r.cells) * t.steps / t.seconds / 1e6;
  r.forced_cells = static_cast<std::int64_t>(forces.size());
  return r;
}

BenchmarkResult run_kernel_benchmark(int cells_per_side, int threads, Precision precision,
                                     int steps) {
  BenchmarkOptions o;
  o.cells_per_side = cells_per_side;
  o.threads = threads;
  o.precision = precision;
  o.steps = steps;
  return run_kernel_benchmark(o);
}

std::string to_json(const BenchmarkResult& r) {
  std::ostringstream s;
  s.precision(6);
  s << "{\"mlups\": " << r.mlups << ", \"cells\": " << r.cells << ", \"threads\": " << r.threads
    << ", \"precision\": \"" << to_string(r.precision)
    << "\", \"bytes_per_cell\": " << r.bytes_per_cell
    << ", \"bytes_moved_per_cell_step\": " << r.bytes_moved_per_cell << ", \"steps\": " << r.steps
    << ", \"seconds\": " << r.seconds << ", \"cpu_utilization\": " << r.cpu_utilization
    << ", \"forced_cells\": " << r.forced_cells
    << ", \"smagorinsky_constant\": " << r.smagorinsky_constant;
  if (r.refined) s << ", \"refined\": true, \"fine_equivalent_mlups\": " << r.fine_equivalent_mlups;
  if (r.line_elements > 0)
    s << ", \"line_elements\": " << r.line_elements << ", \"line_cells\": " << r.line_cells
      << ", \"line_time_fraction\": " << r.line_time_fraction;
  s << "}";
  return s.str();
}

}  // namespace rotorcouple::lbm
