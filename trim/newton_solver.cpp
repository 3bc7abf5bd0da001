#include "trim/newton_solver.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "airloads/input_error.hpp"
#include "trim/finite_difference.hpp"
#include "trim/trim_error.hpp"

namespace rotorcouple::trim {
namespace {

// f = 1/2 ||r||^2, +infinity when the model returned a non-finite residual.
double merit(const TrimEvaluation& e) {
  if (!e.scaled_residual.allFinite()) return std::numeric_limits<double>::infinity();
  return 0.5 * e.scaled_residual.squaredNorm();
}

// Least-squares step -J_F^+ r on the free unknowns F; an unknown on a bound with its step
// pointing out of the bounds is removed from F and the step recomputed (at most n passes).
Eigen::VectorXd projected_newton_direction(const Eigen::MatrixXd& jacobian,
                                           const Eigen::VectorXd& residual,
                                           const Eigen::VectorXd& x, const Eigen::VectorXd& lower,
                                           const Eigen::VectorXd& upper) {
  const Eigen::Index n = x.size();
  std::vector<bool> is_free(static_cast<std::size_t>(n), true);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    std::vector<Eigen::Index> free;
    for (Eigen::Index j = 0; j < n; ++j)
      if (is_free[static_cast<std::size_t>(j)]) free.push_back(j);
    d.setZero();
    if (free.empty()) return d;
    Eigen::MatrixXd reduced(jacobian.rows(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k)
      reduced.col(static_cast<Eigen::Index>(k)) = jacobian.col(free[k]);
    const Eigen::VectorXd step = -reduced.completeOrthogonalDecomposition().solve(residual);
    for (std::size_t k = 0; k < free.size(); ++k)
      d(free[k]) = step(static_cast<Eigen::Index>(k));
    bool changed = false;
    for (Eigen::Index j : free) {
      if ((x(j) <= lower(j) && d(j) < 0.0) || (x(j) >= upper(j) && d(j) > 0.0)) {
        is_free[static_cast<std::size_t>(j)] = false;
        changed = true;
      }
    }
    if (!changed) return d;
  }
  return d;
}

// Shortens d as a whole so that |d_j| <= max_change_j.
void limit_step(Eigen::VectorXd& d, const Eigen::VectorXd& max_change) {
  double factor = 1.0;
  for (Eigen::Index j = 0; j < d.size(); ++j)
    if (std::fabs(d(j)) * factor > max_change(j)) factor = max_change(j) / std::fabs(d(j));
  d *= factor;
}

struct LineSearchOutcome {
  bool accepted = false;
  Eigen::VectorXd x;
  TrimEvaluation evaluation;
  double merit = std::numeric_limits<double>::infinity();
  std::string failure;  // why no step was accepted
};

LineSearchOutcome backtrack(TrimProblem& problem, const Eigen::VectorXd& x, double f,
                            const Eigen::VectorXd& gradient, const Eigen::VectorXd& d,
                            const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                            const NewtonOptions& newton, int max_backtracks) {
  LineSearchOutcome out;
  double lambda = 1.0;
  for (int k = 0; k <= max_backtracks; ++k, lambda *= newton.backtrack_factor) {
    Eigen::VectorXd trial = (x + lambda * d).cwiseMax(lower).cwiseMin(upper);
    const double slope = gradient.dot(trial - x);
    if (!(slope < 0.0)) {
      out.failure = "the step is not a descent direction of ||r||^2 (directional derivative " +
                    significant_text(slope, 3) + ")";
      return out;
    }
    TrimEvaluation e = problem.evaluate(trial);
    const double f_trial = merit(e);
    if (f_trial <= f + newton.armijo * slope) {
      out.accepted = true;
      out.x = std::move(trial);
      out.evaluation = std::move(e);
      out.merit = f_trial;
      return out;
    }
  }
  out.failure = "no decrease of ||r||^2 along the Newton direction after " +
                std::to_string(max_backtracks) + " backtracks (step factor " +
                significant_text(lambda / newton.backtrack_factor, 3) + ")";
  return out;
}

}  // namespace

std::string_view NewtonSolver::name() const noexcept {
  return update_ == JacobianUpdate::broyden ? "broyden" : "newton";
}

TrimResult NewtonSolver::solve(TrimProblem& problem, const TrimOptions& options) {
  check_options(problem, options);
  if (options.goal == TrimGoal::minimum_power)
    throw TrimInputError("", "/trim/objective", "\"minimum-power\"",
                         "\"residual\" with solver \"" + std::string(name()) +
                             "\" (minimum-power trim needs \"ipopt\" or \"nlopt\")");
  const bool broyden = update_ == JacobianUpdate::broyden;
  const long start_evaluations = problem.evaluations();
  const Eigen::VectorXd lower = problem.lower();
  const Eigen::VectorXd upper = problem.upper();
  Eigen::VectorXd max_change(problem.unknown_count());
  for (Eigen::Index j = 0; j < max_change.size(); ++j)
    max_change(j) = problem.definition().unknowns[static_cast<std::size_t>(j)].max_change;

  Eigen::VectorXd x = problem.initial().cwiseMax(lower).cwiseMin(upper);
  TrimEvaluation e = problem.evaluate(x);
  double f = merit(e);

  std::optional<Eigen::MatrixXd> jacobian = options.initial_jacobian;
  bool refresh = !jacobian.has_value();  // compute a finite-difference Jacobian at x next
  bool fresh = false;                    // the Jacobian in hand is a finite difference at x
  int iterations = 0;
  std::string reason;

  for (;;) {
    const double norm = e.residual_norm();
    const long used = problem.evaluations() - start_evaluations;
    if (norm <= options.tolerance) {
      reason = "converged: max |scaled residual| " + significant_text(norm, 3) + " <= tolerance " +
               significant_text(options.tolerance, 3) + " after " + std::to_string(iterations) +
               " iterations";
      break;
    }
    if (!std::isfinite(f)) {
      reason = "the model returned a non-finite residual at the starting point";
      break;
    }
    if (iterations >= options.max_iterations) {
      reason = "iteration limit (" + std::to_string(options.max_iterations) +
               ") reached with max |scaled residual| " + significant_text(norm, 3);
      break;
    }
    if (used >= options.max_evaluations) {
      reason = "model-evaluation limit (" + std::to_string(options.max_evaluations) +
               ") reached with max |scaled residual| " + significant_text(norm, 3);
      break;
    }
    if (refresh) {
      jacobian = finite_difference(problem, x, e, options.difference).jacobian;
      refresh = false;
      fresh = true;
    }

    Eigen::VectorXd d = projected_newton_direction(*jacobian, e.scaled_residual, x, lower, upper);
    limit_step(d, max_change);
    LineSearchOutcome step;
    if (d.isZero(0.0)) {
      step.failure = "no step: every unknown that the Newton step would move is on a bound";
    } else {
      const Eigen::VectorXd gradient = jacobian->transpose() * e.scaled_residual;
      // A reused or updated Jacobian gets few backtracks: if its step fails, a fresh Jacobian
      // is cheaper than a long line search along a possibly wrong direction.
      step = backtrack(problem, x, f, gradient, d, lower, upper, options.newton,
                       fresh ? options.newton.max_backtracks : options.newton.stale_backtracks);
    }
    if (!step.accepted) {
      if (!fresh) {  // an old or updated Jacobian may be the culprit: retry with a fresh one
        refresh = true;
        continue;
      }
      reason = step.failure + "; max |scaled residual| " + significant_text(norm, 3);
      break;
    }

    const Eigen::VectorXd s = step.x - x;
    if (broyden) {
      const Eigen::VectorXd y = step.evaluation.scaled_residual - e.scaled_residual;
      *jacobian += ((y - *jacobian * s) / s.squaredNorm()) * s.transpose();
    }
    const bool stalled = std::sqrt(step.merit) > options.newton.broyden_stall_ratio * std::sqrt(f);
    x = std::move(step.x);
    e = std::move(step.evaluation);
    f = step.merit;
    ++iterations;
    fresh = false;
    refresh = !broyden || stalled;
    if (options.progress)
      options.progress({iterations, x, problem.evaluations() - start_evaluations, e.residual_norm(),
                        e.scaled_objective});
  }

  TrimResult result;
  result.solver = std::string(name());
  result.reason = reason;
  result.iterations = iterations;
  result.jacobian = jacobian;
  result.model_evaluations = problem.evaluations() - start_evaluations;
  // The final iterate: the line search is monotone in 1/2 ||r||^2, so it is also the best one.
  finish_result(result, problem, x, e, options.tolerance, options.bound_tolerance_fraction);
  return result;
}

}  // namespace rotorcouple::trim
