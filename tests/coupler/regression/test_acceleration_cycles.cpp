// Cycles to converge of the relaxation methods (coupler/acceleration.hpp) on an analytic
// fixed-point problem shaped like a delta-airload coupling: x = G(x) = A x + b on n = 240
// unknowns (a disk map's size at 24 azimuths x 10 stations), where A is a smoothing operator —
// the CFD answers a change of the loads with a smooth change of the inflow — with eigenvalues
// ρ_k = ρ exp(-(k/κ)²), k = 0 .. n-1: a few slow modes near ρ = 0.9 and many fast ones. The
// solution x* = (I − A)⁻¹ b is exact (a dense LU of a well-conditioned matrix).
//
// Analytic expectations:
// - plain iteration contracts the slowest mode by ρ per cycle: it needs at least
//   ln(tol)/ln(ρ) − (a few) cycles, here ln(1e-8)/ln(0.9) ≈ 175;
// - IQN-ILS is a Krylov method on a linear problem: with m columns it removes m modes exactly.
//   Only about 3κ modes are slower than 1e-8 after a handful of cycles, so it converges in a
//   number of cycles near 3κ + 2 — independent of n and of ρ;
// - Aitken's scalar factor helps the one slowest mode only: between the two.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "coupler/acceleration.hpp"

namespace {
using namespace rotorcouple::coupler;

constexpr int n = 240;
constexpr double rho = 0.9;
constexpr double kappa = 3.0;
constexpr double tolerance = 1e-8;  // relative, on |x − x*|

struct SmoothingProblem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, solution;
  SmoothingProblem() {
    // Orthonormal modes: a discrete sine basis (the eigenvectors of a 1-D Laplacian), so that
    // low k are smooth.
    Eigen::MatrixXd Q(n, n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k)
        Q(i, k) =
            std::sqrt(2.0 / (n + 1)) * std::sin(std::numbers::pi * (i + 1) * (k + 1) / (n + 1.0));
    Eigen::VectorXd lambda(n);
    for (int k = 0; k < n; ++k)
      lambda[k] = rho * std::exp(-(k / kappa) * (k / kappa));
    A = Q * lambda.asDiagonal() * Q.transpose();
    b = Eigen::VectorXd::LinSpaced(n, 0.5, 1.5);
    solution = (Eigen::MatrixXd::Identity(n, n) - A).partialPivLu().solve(b);
  }
};

int cycles_to_converge(Acceleration& method, const SmoothingProblem& p, int limit) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  int cycles = 0;
  while (cycles < limit && (x - p.solution).norm() > tolerance * p.solution.norm()) {
    x = method.next(x, p.A * x + p.b);
    ++cycles;
  }
  return cycles;
}

std::unique_ptr<Acceleration> method(AccelerationMethod m, double relaxation) {
  AccelerationSettings s;
  s.method = m;
  s.relaxation = relaxation;
  s.max_columns = 20;  // more than the slow modes, fewer than n: as in a real coupling
  return make_acceleration(s);
}

TEST(AccelerationCycles, IqnIlsNeedsFewerCyclesThanPlainIterationOnASmoothingProblem) {
  const SmoothingProblem p;
  const int limit = 1000;
  const int plain = cycles_to_converge(*method(AccelerationMethod::none, 1.0), p, limit);
  const int aitken = cycles_to_converge(*method(AccelerationMethod::aitken, 0.5), p, limit);
  const int iqn = cycles_to_converge(*method(AccelerationMethod::iqn_ils, 0.5), p, limit);
  std::printf("cycles to %.0e: plain %d, aitken %d, iqn-ils %d\n", tolerance, plain, aitken, iqn);
  const int plain_bound = static_cast<int>(std::log(tolerance) / std::log(rho)) - 10;
  EXPECT_GE(plain, plain_bound);
  EXPECT_LT(plain, limit);
  EXPECT_LE(iqn, static_cast<int>(3 * kappa) + 6);
  EXPECT_LT(iqn, aitken);
  EXPECT_LT(aitken, plain);
}

}  // namespace
