// Actuator-line projection and sampling (solvers/lbm/actuator_line.hpp): the fluid receives
// exactly the line's force with every kernel, the discrete kernels have the continuous
// Gaussians' centroid and width, the curve-embedded kernel gives each cell to one element, and
// the three samplings return a linear velocity field's value at the element.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <vector>

#include "solvers/lbm/actuator_line.hpp"
#include "solvers/lbm/lbm_error.hpp"
#include "solvers/lbm/solver.hpp"

namespace rotorcouple::lbm {
namespace {

constexpr ProjectionKernelType kKernels[] = {ProjectionKernelType::isotropic_gaussian,
                                             ProjectionKernelType::curve_embedded,
                                             ProjectionKernelType::anisotropic_gaussian};

// A blade element pitched by theta about its span axis, the span rotated by phi in the x-y
// plane (a blade at azimuth phi, pitch theta): chord along -tangential, thickness up.
ActuatorPoint element(Vec3 position, double phi, double theta) {
  ActuatorPoint p;
  p.position = position;
  const Vec3 span{std::cos(phi), std::sin(phi), 0.0};
  const Vec3 tangential{-std::sin(phi), std::cos(phi), 0.0};
  const Vec3 up{0.0, 0.0, 1.0};
  for (std::size_t a = 0; a < 3; ++a) {
    p.span_axis[a] = span[a];
    p.chord_axis[a] = -std::cos(theta) * tangential[a] - std::sin(theta) * up[a];
    p.thickness_axis[a] = -std::sin(theta) * tangential[a] + std::cos(theta) * up[a];
  }
  p.span_width = 1.5;
  p.chord = 3.0;
  p.force = {1e-3, -2e-3, 5e-4};
  return p;
}

ProjectionKernel kernel_of(ProjectionKernelType type) {
  ProjectionKernel k;
  k.type = type;
  return k;
}

TEST(ActuatorLine, EveryKernelDeliversExactlyTheElementsForce) {
  // Off the cell centres, pitched, and one element 0.4 cells from the wall, where the kernel's
  // support is cut by the box: the normalisation is over the cells inside.
  const GridSize size{24, 24, 24};
  const std::vector<ActuatorPoint> points{element({10.3, 11.7, 9.45}, 0.7, 0.2),
                                          element({0.4, 12.2, 12.9}, 2.1, -0.3)};
  for (ProjectionKernelType type : kKernels) {
    const KernelStencil s = build_kernel_stencil(points, kernel_of(type), size);
    ASSERT_EQ(s.points(), 2u);
    for (std::size_t n = 0; n < 2; ++n) {
      double sum = 0.0;
      for (double w : s.weights_of(n))
        sum += w;
      EXPECT_NEAR(sum, 1.0, 1e-14) << to_string(type);
      for (const CellIndex& c : s.cells_of(n))
        for (int a = 0; a < 3; ++a)
          ASSERT_TRUE(c[a] >= 0 && c[a] < 24);
    }
    Vec3 total{};
    for (const CellForce& f : project_forces(points, s))
      for (std::size_t a = 0; a < 3; ++a)
        total[a] += f.force[a];
    for (std::size_t a = 0; a < 3; ++a)
      EXPECT_NEAR(total[a], points[0].force[a] + points[1].force[a], 1e-17) << to_string(type);
  }
}

TEST(ActuatorLine, OverlappingSupportsAreProjectedOncePerDistinctCell) {
  // Ten elements a third of a cell apart share most of their supports: the stencil lists each
  // cell once among distinct_cells, and a cell's projected force is the sum of every element's
  // share in it (checked against a sum by cell index). The Gaussian kernels only: the
  // curve-embedded kernel needs elements a cell wide (CurveEmbeddedGivesEachCell...).
  const GridSize size{32, 32, 24};
  std::vector<ActuatorPoint> line;
  for (int n = 0; n < 10; ++n) {
    ActuatorPoint p = element({12.2 + n / 3.0, 15.6, 11.3}, 0.0, 0.15);
    p.span_width = 1.0 / 3.0;
    p.force = {1e-4 * n, -2e-4, 3e-4 + 1e-5 * n};
    line.push_back(p);
  }
  for (ProjectionKernelType type :
       {ProjectionKernelType::isotropic_gaussian, ProjectionKernelType::anisotropic_gaussian}) {
    const KernelStencil s = build_kernel_stencil(line, kernel_of(type), size);
    ASSERT_EQ(s.slots.size(), s.cells.size());
    std::set<CellIndex> distinct(s.distinct_cells.begin(), s.distinct_cells.end());
    EXPECT_EQ(distinct.size(), s.distinct_cells.size()) << to_string(type);
    std::map<CellIndex, Vec3> expected;
    for (std::size_t n = 0; n < line.size(); ++n)
      for (std::size_t m = s.offsets[n]; m < s.offsets[n + 1]; ++m) {
        ASSERT_EQ(s.distinct_cells[s.slots[m]], s.cells[m]);
        for (std::size_t a = 0; a < 3; ++a)
          expected[s.cells[m]][a] += s.weights[m] * line[n].force[a];
      }
    const std::vector<CellForce> forces = project_forces(line, s);
    ASSERT_EQ(forces.size(), expected.size()) << to_string(type);
    for (const CellForce& f : forces)
      for (std::size_t a = 0; a < 3; ++a)
        EXPECT_NEAR(f.force[a], expected.at(f.cell)[a], 1e-19) << to_string(type);
    EXPECT_LT(s.distinct_cells.size() * 3, s.cells.size()) << to_string(type);
  }
}

// Weighted centroid and second moments of a stencil along the element's own axes.
struct Moments {
  Vec3 centroid_offset{};  // along chord, thickness, span (cells)
  Vec3 variance{};         // along chord, thickness, span (cells²)
};

Moments moments(const ActuatorPoint& p, const KernelStencil& s) {
  Moments m;
  const Vec3* axes[3] = {&p.chord_axis, &p.thickness_axis, &p.span_axis};
  const auto cells = s.cells_of(0);
  const auto weights = s.weights_of(0);
  for (std::size_t q = 0; q < cells.size(); ++q)
    for (std::size_t a = 0; a < 3; ++a) {
      double x = 0.0;
      for (std::size_t b = 0; b < 3; ++b)
        x += (cells[q][b] - p.position[b]) * (*axes[a])[b];
      m.centroid_offset[a] += weights[q] * x;
      m.variance[a] += weights[q] * x * x;
    }
  for (std::size_t a = 0; a < 3; ++a)
    m.variance[a] -= m.centroid_offset[a] * m.centroid_offset[a];
  return m;
}

TEST(ActuatorLine, DiscreteGaussiansHaveTheContinuousCentroidAndWidth) {
  // exp(-(x/ε)²) has variance ε²/2. On a unit lattice the sampled Gaussian's moments differ from
  // the continuous ones by the aliasing terms of Poisson summation, ~exp(-π² ε²): 5e-5 at ε = 1
  // (times 2π²ε² ≈ 20 for the variance), 1e-17 at ε = 2; and by the cut-off at 1e-6 of the peak
  // (tail mass ~1e-5 of the variance). Measured over 200 positions and orientations: anisotropic
  // (2, 2, 1) centroid <= 3.2e-4 cells, variance 1.2e-4 / 1.2e-4 / 2.1e-3 relative (chord,
  // thickness, span: the ε = 1 span axis aliases into the others in a rotated frame); isotropic
  // ε = 2: 2e-6 cells, 4.3e-5. The tolerances are those maxima with margin.
  const ActuatorPoint p = element({12.37, 11.81, 12.62}, 0.45, 0.3);
  const GridSize size{26, 26, 26};
  {
    const KernelStencil s =
        build_kernel_stencil({&p, 1}, kernel_of(ProjectionKernelType::anisotropic_gaussian), size);
    const Moments m = moments(p, s);
    const double eps[3] = {2.0, 2.0, 1.0};  // 001's defaults ε_c = ε_t = 2Δx, ε_r = Δx
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_NEAR(m.centroid_offset[a], 0.0, 5e-4) << a;
      EXPECT_NEAR(m.variance[a], eps[a] * eps[a] / 2, (a == 2 ? 3e-3 : 3e-4) * eps[a] * eps[a] / 2)
          << a;
    }
  }
  {
    const KernelStencil s =
        build_kernel_stencil({&p, 1}, kernel_of(ProjectionKernelType::isotropic_gaussian), size);
    const Moments m = moments(p, s);
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_NEAR(m.centroid_offset[a], 0.0, 1e-5) << a;
      EXPECT_NEAR(m.variance[a], 2.0, 1e-4 * 2.0) << a;
    }
  }
}

TEST(ActuatorLine, CurveEmbeddedGivesEachCellToOneElementOfItsLine) {
  // A straight line of 12 abutting elements (Δb = 1.5) at azimuth 0.35, pitch 0.25: no cell in two
  // stencils, and across the line the weight falls as exp(-(p_N/ε)²).
  const GridSize size{40, 40, 24};
  std::vector<ActuatorPoint> line;
  for (int n = 0; n < 12; ++n) {
    const double s = 1.5 * (n + 0.5);
    line.push_back(element({5.2 + s * std::cos(0.35), 6.9 + s * std::sin(0.35), 11.6}, 0.35, 0.25));
  }
  const KernelStencil st =
      build_kernel_stencil(line, kernel_of(ProjectionKernelType::curve_embedded), size);
  std::set<CellIndex> seen;
  for (const CellIndex& c : st.cells)
    EXPECT_TRUE(seen.insert(c).second) << c[0] << c[1] << c[2];
  // Within one element, the ratio of two cells' weights is the Gaussian of their distances.
  const auto cells = st.cells_of(5);
  const auto weights = st.weights_of(5);
  const ActuatorPoint& p = line[5];
  auto p_N2 = [&](const CellIndex& c) {
    Vec3 d{c[0] - p.position[0], c[1] - p.position[1], c[2] - p.position[2]};
    const double s = d[0] * p.span_axis[0] + d[1] * p.span_axis[1] + d[2] * p.span_axis[2];
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - s * s;
  };
  for (std::size_t q = 1; q < cells.size(); ++q)
    EXPECT_NEAR(weights[q] / weights[0], std::exp(-(p_N2(cells[q]) - p_N2(cells[0])) / 4.0),
                1e-12 * weights[q] / weights[0]);
}

std::unique_ptr<Solver> linear_flow(const GridSize& size, const Vec3& u0, const Vec3& gradient) {
  SolverConfig config;
  config.size = size;
  config.relaxation_time = 0.8;
  auto solver = Solver::create(config);
  solver->initialize([&](const CellIndex& c) {
    FlowSample s;
    for (std::size_t a = 0; a < 3; ++a)
      s.velocity[a] = u0[a] + gradient[a] * (c[0] + 2.0 * c[1] - c[2]);
    return s;
  });
  return solver;
}

TEST(ActuatorLine, SamplingsReturnALinearFieldsValueAtTheElement) {
  // u = u0 + g (x + 2y - z): trilinear interpolation (point) and the symmetric chord disk are
  // exact for it to rounding; the kernel mean is exact to the stencil's centroid offset (<= 5e-4
  // cells with the default anisotropic kernel, above) times |∇u_a| = √6 |g_a| <= 4.9e-3 per cell.
  const GridSize size{28, 28, 28};
  const Vec3 u0{0.02, -0.01, 0.005}, g{1e-3, 2e-3, -1e-3};
  const auto solver = linear_flow(size, u0, g);
  const std::vector<ActuatorPoint> points{element({13.3, 12.6, 14.1}, 0.9, 0.15),
                                          element({11.8, 15.2, 12.7}, -0.4, 0.35)};
  const KernelStencil st = build_kernel_stencil(points, ProjectionKernel{}, size);
  for (VelocitySampling method :
       {VelocitySampling::point, VelocitySampling::kernel, VelocitySampling::chord_disk}) {
    SamplingOptions o;
    o.method = method;
    const std::vector<Vec3> u = sample_velocities(*solver, points, st, o);
    const double tolerance = method == VelocitySampling::kernel ? 2.5e-6 : 1e-14;
    for (std::size_t n = 0; n < points.size(); ++n) {
      const Vec3& x = points[n].position;
      for (std::size_t a = 0; a < 3; ++a)
        EXPECT_NEAR(u[n][a], u0[a] + g[a] * (x[0] + 2.0 * x[1] - x[2]), tolerance)
            << to_string(method) << " point " << n << " axis " << a;
    }
  }
}

TEST(ActuatorLine, TheFluidGainsTheLinesMomentumEveryStep) {
  // A periodic box at rest: with the projected forces set, the total momentum grows by the sum
  // of the elements' forces each step (Guo forcing adds F per cell and step), to rounding.
  const GridSize size{20, 20, 20};
  SolverConfig config;
  config.size = size;
  config.relaxation_time = 0.8;
  auto solver = Solver::create(config);
  solver->initialize_uniform(1.0, {0.0, 0.0, 0.0});
  const std::vector<ActuatorPoint> points{element({9.3, 10.2, 10.7}, 0.3, 0.2),
                                          element({10.9, 10.8, 10.7}, 0.3, 0.2)};
  const KernelStencil st = build_kernel_stencil(points, ProjectionKernel{}, size);
  solver->set_forces(project_forces(points, st));
  const Vec3 before = solver->total_momentum();
  solver->step(10);
  const Vec3 after = solver->total_momentum();
  for (std::size_t a = 0; a < 3; ++a)
    EXPECT_NEAR(after[a] - before[a], 10.0 * (points[0].force[a] + points[1].force[a]), 1e-13) << a;
}

TEST(ActuatorLine, BadElementsAndKernelsAreInputErrors) {
  const GridSize size{16, 16, 16};
  ActuatorPoint p = element({8.0, 8.0, 8.0}, 0.0, 0.0);
  ProjectionKernel k;
  k.span_width = 0.0;
  EXPECT_THROW(build_kernel_stencil({&p, 1}, k, size), LbmInputError);
  ActuatorPoint skew = p;
  skew.chord_axis = {1.0, 0.1, 0.0};
  try {
    build_kernel_stencil({&skew, 1}, ProjectionKernel{}, size);
    ADD_FAILURE() << "a skew frame was accepted";
  } catch (const LbmInputError& e) {
    EXPECT_EQ(e.location(), "actuator point 0 axes");
  }
  ActuatorPoint outside = p;
  outside.position = {-30.0, 8.0, 8.0};
  try {
    build_kernel_stencil({&outside, 1}, ProjectionKernel{}, size);
    ADD_FAILURE() << "an element outside the box was accepted";
  } catch (const LbmInputError& e) {
    EXPECT_EQ(e.location(), "actuator point 0 position");
    EXPECT_NE(std::string(e.what()).find("16 x 16 x 16 box"), std::string::npos) << e.what();
  }
  SamplingOptions odd;
  odd.method = VelocitySampling::chord_disk;
  odd.chord_disk_azimuths = 7;
  const auto solver = linear_flow(size, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  EXPECT_THROW(sample_velocities(*solver, {&p, 1}, KernelStencil{}, odd), LbmInputError);
}

}  // namespace
}  // namespace rotorcouple::lbm
