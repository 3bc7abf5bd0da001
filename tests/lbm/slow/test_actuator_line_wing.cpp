// A fixed elliptic wing as an actuator line in uniform flow, against Prandtl's lifting-line theory
// (issue 17's first check): the line machinery of the rotor runs (solvers/lbm/actuator_line.hpp
// kernels and sampling, solvers/lbm/filtered_lifting_line.hpp) without the rotor around it.
//
// Wing: elliptic planform, aspect ratio 8, span 24 cells (root chord 3.8 cells), one element per
// cell along the span, untwisted at α = 5°, thin-airfoil sections (cl = 2π α_eff, no drag).
// Prandtl: CL = 2π α / (1 + 2/AR) = 0.4386 and CDi = CL² / (π AR) = 0.00766.
// Box 96 x 64 x 56 cells (4 x 2.7 x 2.3 spans), inlet upstream, outflow downstream, free-slip
// walls at the sides; 5000 steps (2.6 flow-throughs), the loads averaged over the last 1500.
// A box 112 x 80 x 72 run for 8000 steps gave CL and CDi within 0.4 % and 1.2 % of these: the
// walls' images and the averaging are not what the bounds below measure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "solvers/lbm/actuator_line.hpp"
#include "solvers/lbm/filtered_lifting_line.hpp"
#include "solvers/lbm/solver.hpp"

namespace rotorcouple::lbm {
namespace actuator_line_wing_test {

constexpr double kU = 0.05;  // free stream (lattice units)
constexpr double kAlpha = 5.0 * std::numbers::pi / 180.0;
constexpr double kSpan = 24.0;
constexpr double kAspectRatio = 8.0;
constexpr int kElements = 24;

struct WingResult {
  double CL = 0.0, CDi = 0.0;
  std::vector<double> cl;  // per element
};

WingResult run_wing(ProjectionKernelType kernel_type, bool filtered_lifting_line) {
  const GridSize size{96, 64, 56};
  SolverConfig config;
  config.size = size;
  config.relaxation_time = 0.52;
  config.threads = 1;
  config.faces[0] = {BoundaryType::VelocityInlet, {kU, 0.0, 0.0}};
  config.faces[1] = {BoundaryType::Outflow, {}};
  for (int f = 2; f < 6; ++f)
    config.faces[static_cast<std::size_t>(f)] = {BoundaryType::FreeSlip, {}};
  auto solver = Solver::create(config);
  solver->initialize_uniform(1.0, {kU, 0.0, 0.0});

  // Elements along y at the box's centre line, a third of the box from the inlet.
  const double root_chord = 4.0 * kSpan / (std::numbers::pi * kAspectRatio);
  const double dy = kSpan / kElements;
  const Vec3 centre{28.0, 0.5 * (size.ny - 1), 0.5 * (size.nz - 1)};
  std::vector<ActuatorPoint> points(kElements);
  std::vector<double> station(kElements), boundary(kElements + 1), chord(kElements),
      optimal(kElements);
  for (int j = 0; j <= kElements; ++j)
    boundary[static_cast<std::size_t>(j)] = -0.5 * kSpan + j * dy;
  double area = 0.0;
  for (int j = 0; j < kElements; ++j) {
    const auto n = static_cast<std::size_t>(j);
    station[n] = -0.5 * kSpan + (j + 0.5) * dy;
    chord[n] = root_chord * std::sqrt(1.0 - std::pow(2.0 * station[n] / kSpan, 2));
    optimal[n] = 0.25 * chord[n];
    area += chord[n] * dy;
    ActuatorPoint& p = points[n];
    p.position = {centre[0], centre[1] + station[n], centre[2]};
    p.chord_axis = {1.0, 0.0, 0.0};
    p.thickness_axis = {0.0, 0.0, 1.0};
    p.span_axis = {0.0, -1.0, 0.0};
    // Frame only: chord x, thickness z, span -y make a right-handed set (x × z = -y).
    p.span_width = dy;
    p.chord = chord[n];
  }
  ProjectionKernel kernel;
  kernel.type = kernel_type;
  const KernelStencil stencil = build_kernel_stencil(points, kernel, size);
  const double les_core = kernel_type == ProjectionKernelType::anisotropic_gaussian
                              ? std::sqrt(kernel.chord_width * kernel.thickness_width)
                              : kernel.width;

  std::vector<double> circulation(kElements, 0.0), correction(kElements, 0.0);
  std::vector<Vec3> lift_axis(kElements, Vec3{0.0, 0.0, 1.0});
  WingResult result;
  result.cl.assign(kElements, 0.0);
  const int steps = 5000, average_from = 3500;
  double lift_sum = 0.0, drag_sum = 0.0;
  for (int step = 0; step < steps; ++step) {
    const std::vector<Vec3> u = sample_velocities(*solver, points, stencil);
    if (filtered_lifting_line) {
      const std::vector<double> target =
          filtered_lifting_line_correction(station, boundary, circulation, optimal, les_core);
      for (std::size_t n = 0; n < correction.size(); ++n)
        correction[n] += 0.1 * (target[n] - correction[n]);
    }
    // Ramp the load over the first flow-through's first part: no impulsive start.
    const double ramp = std::min(1.0, (step + 1) / 500.0);
    double lift = 0.0, drag = 0.0;
    for (std::size_t n = 0; n < points.size(); ++n) {
      double vx = u[n][0], vz = u[n][2];
      if (filtered_lifting_line) {
        vx += correction[n] * lift_axis[n][0];
        vz += correction[n] * lift_axis[n][2];
      }
      const double speed = std::hypot(vx, vz);
      const double alpha_eff = kAlpha + std::atan2(vz, vx);
      const double cl = 2.0 * std::numbers::pi * alpha_eff;
      const double lift_per_span = ramp * 0.5 * speed * speed * chord[n] * cl;  // ρ = 1
      // Lift normal to the local relative wind (in the x-z plane), up.
      lift_axis[n] = {-vz / speed, 0.0, vx / speed};
      circulation[n] = lift_per_span / speed;
      const double fx = lift_per_span * lift_axis[n][0] * dy;
      const double fz = lift_per_span * lift_axis[n][2] * dy;
      points[n].force = {-fx, 0.0, -fz};  // on the fluid
      lift += fz;
      drag += fx;  // the lift tilted back (+x, downstream) by the downwash: the induced drag
      if (step >= average_from) result.cl[n] += cl / (steps - average_from);
    }
    if (step >= average_from) {
      lift_sum += lift;
      drag_sum += drag;
    }
    solver->set_forces(project_forces(points, stencil));
    solver->step(1);
  }
  const double q_area = 0.5 * kU * kU * area * (steps - average_from);
  result.CL = lift_sum / q_area;
  result.CDi = drag_sum / q_area;
  return result;
}

TEST(ActuatorLineWing, FilteredLiftingLineGivesPrandtlsLiftAndInducedDrag) {
  const double CL = 2.0 * std::numbers::pi * kAlpha / (1.0 + 2.0 / kAspectRatio);
  const double CDi = CL * CL / (std::numbers::pi * kAspectRatio);
  const WingResult with = run_wing(ProjectionKernelType::anisotropic_gaussian, true);
  const WingResult without = run_wing(ProjectionKernelType::anisotropic_gaussian, false);
  std::printf(
      "Prandtl CL %.4f CDi %.5f | corrected CL %.4f (%+.1f %%) CDi %.5f (%+.1f %%) | "
      "uncorrected CL %.4f (%+.1f %%) CDi %.5f (%+.1f %%)\n",
      CL, CDi, with.CL, 100 * (with.CL / CL - 1), with.CDi, 100 * (with.CDi / CDi - 1), without.CL,
      100 * (without.CL / CL - 1), without.CDi, 100 * (without.CDi / CDi - 1));
  for (int j = 0; j < kElements; j += 3)
    std::printf("  y/b %+.3f cl %.4f / %.4f (Prandtl %.4f)\n", (j + 0.5) / kElements - 0.5,
                with.cl[static_cast<std::size_t>(j)], without.cl[static_cast<std::size_t>(j)], CL);
  // Measured: corrected CL -0.1 %, CDi -0.4 %; uncorrected CL +3.1 %, CDi -11.3 % (the wide
  // lattice core hides part of the trailed vorticity's downwash). The bound of the issue: 3 %.
  EXPECT_NEAR(with.CL, CL, 0.03 * CL);
  EXPECT_NEAR(with.CDi, CDi, 0.03 * CDi);
  EXPECT_GT(without.CL, with.CL);
  EXPECT_LT(without.CDi, 0.95 * CDi);
  // The distribution: an elliptic wing has the same cl at every station. Corrected, within 3 %
  // of Prandtl's inboard of |y| = 0.4 b (measured -1.8 ... +1.3 % in the larger box); the
  // outermost elements, within one kernel width of the tip, sit 10 % high (uncorrected 27 %).
  for (int j = 0; j < kElements; ++j) {
    const double y_b = (j + 0.5) / kElements - 0.5;
    if (std::abs(y_b) < 0.4) {
      EXPECT_NEAR(with.cl[static_cast<std::size_t>(j)], CL, 0.03 * CL) << "y/b " << y_b;
    }
  }
}

}  // namespace actuator_line_wing_test
}  // namespace rotorcouple::lbm
