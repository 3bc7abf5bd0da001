// Relaxation and acceleration of the coupling fixed point (coupler/acceleration.hpp) on an
// analytic linear problem x = A x + b with a contractive A and known solution x* = (I − A)⁻¹ b.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "coupler/acceleration.hpp"

namespace {
using rotorcouple::coupler::Acceleration;
using rotorcouple::coupler::AccelerationMethod;
using rotorcouple::coupler::AccelerationSettings;
using rotorcouple::coupler::IqnIls;
using rotorcouple::coupler::make_acceleration;

// A = Q diag(λ) Qᵀ with λ spread over [-0.5, 0.8]: contractive (spectral radius 0.8), with the
// slow positive eigenvalues of a loosely coupled problem and oscillating negative ones. Q from
// the QR of a fixed matrix, so the problem is the same on every machine.
struct LinearProblem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd solution;

  explicit LinearProblem(int n) {
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        M(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j * j) + (i == j ? 2.0 : 0.0);
    const Eigen::MatrixXd Q = M.householderQr().householderQ();
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i)
      lambda[i] = -0.5 + 1.3 * i / (n - 1.0);
    A = Q * lambda.asDiagonal() * Q.transpose();
    b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    solution = (Eigen::MatrixXd::Identity(n, n) - A).lu().solve(b);
  }
  Eigen::VectorXd G(const Eigen::VectorXd& x) const { return A * x + b; }
};

struct Outcome {
  int cycles = 0;  // evaluations of G until |x - x*| <= tolerance
  Eigen::VectorXd x;
};

Outcome iterate(Acceleration& method, const LinearProblem& p, double tolerance, int limit) {
  Outcome o;
  o.x = Eigen::VectorXd::Zero(p.b.size());
  while (o.cycles < limit && (o.x - p.solution).norm() > tolerance * p.solution.norm()) {
    o.x = method.next(o.x, p.G(o.x));
    ++o.cycles;
  }
  return o;
}

AccelerationSettings settings(AccelerationMethod method, double relaxation) {
  AccelerationSettings s;
  s.method = method;
  s.relaxation = relaxation;
  s.max_columns = 20;
  return s;
}

// Relative tolerance on x: 1e-10 is far below anything a coupling needs and far above the
// round-off of an 8-unknown problem (~1e-15), so every method must reach the exact solution.
constexpr double tolerance = 1e-10;
constexpr int n = 8;

TEST(Acceleration, EveryMethodConvergesToTheExactSolution) {
  const LinearProblem p(n);
  for (const auto& [method, omega] : {std::pair{AccelerationMethod::none, 1.0},
                                      {AccelerationMethod::constant, 0.7},
                                      {AccelerationMethod::aitken, 0.5},
                                      {AccelerationMethod::iqn_ils, 0.5}}) {
    auto a = make_acceleration(settings(method, omega));
    const Outcome o = iterate(*a, p, tolerance, 1000);
    EXPECT_LT(o.cycles, 1000) << a->name();
    EXPECT_LE((o.x - p.solution).norm(), tolerance * p.solution.norm()) << a->name();
  }
}

TEST(Acceleration, IqnIlsNeedsFewerCyclesThanPlainIteration) {
  const LinearProblem p(n);
  auto plain = make_acceleration(settings(AccelerationMethod::none, 1.0));
  auto aitken = make_acceleration(settings(AccelerationMethod::aitken, 0.5));
  auto iqn = make_acceleration(settings(AccelerationMethod::iqn_ils, 0.5));
  const int plain_cycles = iterate(*plain, p, tolerance, 1000).cycles;
  const int aitken_cycles = iterate(*aitken, p, tolerance, 1000).cycles;
  const int iqn_cycles = iterate(*iqn, p, tolerance, 1000).cycles;
  // Plain iteration contracts the error by the spectral radius 0.8 per cycle:
  // ln(1e-10)/ln(0.8) ≈ 103 cycles. IQN-ILS on a linear problem is a Krylov method (it spans the
  // residual differences): with at least n columns it finds x* in about n + 2 evaluations.
  EXPECT_GE(plain_cycles, 90);
  EXPECT_LE(iqn_cycles, n + 4);
  EXPECT_LT(iqn_cycles, aitken_cycles);
  EXPECT_LT(aitken_cycles, plain_cycles);
  std::printf("cycles to 1e-10: plain %d, aitken %d, iqn-ils %d\n", plain_cycles, aitken_cycles,
              iqn_cycles);
}

TEST(Acceleration, ConstantRelaxationTakesTheGivenFraction) {
  auto a = make_acceleration(settings(AccelerationMethod::constant, 0.25));
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0);
  const Eigen::VectorXd g = Eigen::VectorXd::Constant(3, 5.0);
  const Eigen::VectorXd next = a->next(x, g);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(next[i], 2.0);  // 1 + 0.25 (5 - 1)
}

TEST(Acceleration, AitkenFindsTheOptimalFactorOfAScalarProblem) {
  // x = a x + b: the secant through two residuals is exact, so the second step lands on x*
  // with omega = 1/(1 - a) (Küttler & Wall 2008), here 1/(1 + 0.6) = 0.625.
  const double a = -0.6, b = 1.0, solution = b / (1.0 - a);
  auto aitken = make_acceleration(settings(AccelerationMethod::aitken, 0.5));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 2; ++k)
    x = aitken->next(x, (a * x.array() + b).matrix());
  EXPECT_NEAR(aitken->last_relaxation(), 1.0 / (1.0 - a), 1e-14);
  EXPECT_NEAR(x[0], solution, 1e-14);
}

TEST(Acceleration, SavedStateGivesIdenticalNextIterates) {
  const LinearProblem p(n);
  for (AccelerationMethod method : {AccelerationMethod::none, AccelerationMethod::constant,
                                    AccelerationMethod::aitken, AccelerationMethod::iqn_ils}) {
    auto original = make_acceleration(settings(method, 0.5));
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 4; ++k)
      x = original->next(x, p.G(x));
    // Through text, as the restart file does.
    const std::string text = original->save().dump();
    auto restored = make_acceleration(settings(method, 0.5));
    restored->load(nlohmann::json::parse(text));
    Eigen::VectorXd xa = x, xb = x;
    for (int k = 0; k < 3; ++k) {
      xa = original->next(xa, p.G(xa));
      xb = restored->next(xb, p.G(xb));
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(xa[i], xb[i]) << original->name() << " step " << k << " entry " << i;
    }
  }
}

TEST(Acceleration, LoadRejectsAnotherMethodsState) {
  auto aitken = make_acceleration(settings(AccelerationMethod::aitken, 0.5));
  auto iqn = make_acceleration(settings(AccelerationMethod::iqn_ils, 0.5));
  EXPECT_THROW(iqn->load(aitken->save()), std::invalid_argument);
  EXPECT_THROW(make_acceleration("anderson", AccelerationSettings{}), std::invalid_argument);
}

TEST(Acceleration, QrFilterDropsADuplicatedColumn) {
  Eigen::MatrixXd V(4, 3);
  V.col(0) << 1.0, 2.0, 0.0, 1.0;
  V.col(1) << 0.0, 1.0, 1.0, 0.0;
  V.col(2) = V.col(0);  // older duplicate of the newest column
  const auto kept = rotorcouple::coupler::qr_filter_columns(V, 1e-2);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], 0);
  EXPECT_EQ(kept[1], 1);
  // Nearly dependent: 0.1 % off the span of the newer columns, below the 1 % limit.
  Eigen::VectorXd tilt(4);
  tilt << 1.0, -1.0, 1.0, 1.0;
  V.col(2) = V.col(0) + V.col(1) + 1e-3 * tilt;
  EXPECT_EQ(rotorcouple::coupler::qr_filter_columns(V, 1e-2).size(), 2u);
  EXPECT_EQ(rotorcouple::coupler::qr_filter_columns(V, 1e-4).size(), 3u);
}

TEST(Acceleration, IqnIlsFiltersARepeatedResidualDifference) {
  // Three evaluations whose residuals change by the same d twice: the newer column repeats the
  // older one and carries no information, so the filter drops the older. (The residuals shrink,
  // |r| = 5.2, 4.6, 4.2, so that the restart on growth, tested below, stays out of it.)
  IqnIls iqn({0.5, 10, 0, 1e-2});
  const Eigen::Vector3d d(-1.0, -0.5, 0.25);
  const Eigen::Vector3d r0(3.0, 3.0, 3.0), r1 = r0 + d, r2 = r1 + d;
  const Eigen::Vector3d x0 = Eigen::Vector3d::Zero(), x1(0.1, 0.2, 0.3), x2(0.4, -0.1, 0.2);
  iqn.next(x0, x0 + r0);
  iqn.next(x1, x1 + r1);
  EXPECT_EQ(iqn.stored_columns(), 1);
  iqn.next(x2, x2 + r2);
  EXPECT_EQ(iqn.stored_columns(), 1);
  EXPECT_EQ(iqn.filtered_columns(), 1);
}

TEST(Acceleration, IqnIlsRestartsWhenTheResidualGrows) {
  // A residual larger than the last one after a quasi-Newton step: the columns are dropped and
  // the step is the initial relaxation x + 0.5 r; the count survives save and load.
  IqnIls iqn({0.5, 10, 0, 1e-2});
  const Eigen::Vector3d x0 = Eigen::Vector3d::Zero(), x1(0.1, 0.2, 0.3), x2(0.4, -0.1, 0.2);
  const Eigen::Vector3d r0(1.0, 1.0, 1.0), r1(0.5, 0.4, 0.3), r2(0.9, -0.8, 0.7);
  iqn.next(x0, x0 + r0);
  iqn.next(x1, x1 + r1);  // shrinking: one column, a quasi-Newton step
  EXPECT_EQ(iqn.stored_columns(), 1);
  EXPECT_EQ(iqn.restarts(), 0);
  const Eigen::VectorXd step = iqn.next(x2, x2 + r2);  // |r2| > |r1|
  EXPECT_EQ(iqn.stored_columns(), 0);
  EXPECT_EQ(iqn.restarts(), 1);
  EXPECT_TRUE(step.isApprox(x2 + 0.5 * r2, 1e-15));
  EXPECT_DOUBLE_EQ(iqn.last_relaxation(), 0.5);
  IqnIls loaded({0.5, 10, 0, 1e-2});
  loaded.load(iqn.save());
  EXPECT_EQ(loaded.restarts(), 1);
}

TEST(Acceleration, IqnIlsKeepsTheColumnsOfReusedProblemsOnly) {
  const LinearProblem p(n);
  for (int reused : {0, 1}) {
    IqnIls iqn({0.5, 20, reused, 1e-2});
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 4; ++k)
      x = iqn.next(x, p.G(x));
    ASSERT_EQ(iqn.stored_columns(), 3);
    iqn.begin_new_problem();
    EXPECT_EQ(iqn.stored_columns(), reused == 0 ? 0 : 3);
    iqn.begin_new_problem();
    EXPECT_EQ(iqn.stored_columns(), 0);
  }
}

TEST(Acceleration, IqnIlsReusedColumnsSpeedUpASecondProblem) {
  // The same A with another b: the columns of the first problem still describe (I - A), so a
  // second solve that keeps them converges in fewer cycles (preCICE's reused time windows).
  const LinearProblem p(n);
  LinearProblem q = p;
  q.b = Eigen::VectorXd::LinSpaced(n, -1.0, 3.0);
  q.solution = (Eigen::MatrixXd::Identity(n, n) - q.A).lu().solve(q.b);
  int cycles[2];
  for (int reused : {0, 1}) {
    IqnIls iqn({0.5, 20, reused, 1e-2});
    iterate(iqn, p, tolerance, 100);
    iqn.begin_new_problem();
    cycles[reused] = iterate(iqn, q, tolerance, 100).cycles;
  }
  EXPECT_LT(cycles[1], cycles[0]);
}

}  // namespace
