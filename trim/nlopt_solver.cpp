#include "trim/nlopt_solver.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <nlopt.hpp>

#include "airloads/input_error.hpp"
#include "trim/evaluation_cache.hpp"
#include "trim/trim_error.hpp"

namespace rotorcouple::trim {
namespace {

// What the NLopt callbacks need. A model exception is kept, NLopt is stopped, and the exception
// is rethrown after optimize() returns (NLopt's C core must not be unwound).
struct Context {
  EvaluationCache* cache = nullptr;
  nlopt::opt* optimizer = nullptr;
  const TrimOptions* options = nullptr;
  long start_evaluations = 0;
  int calls = 0;
  std::exception_ptr error;

  const TrimEvaluation* evaluate(const double* x, unsigned n) {
    if (error) return nullptr;
    try {
      const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, static_cast<Eigen::Index>(n));
      return &cache->at(xv);
    } catch (...) {
      error = std::current_exception();
      optimizer->force_stop();
      return nullptr;
    }
  }

  void report(const std::vector<double>& x, const TrimEvaluation& e) {
    ++calls;
    if (options->progress)
      options->progress(
          {calls, Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())),
           cache->problem().evaluations() - start_evaluations, e.residual_norm(),
           e.scaled_objective});
  }
};

// Objective of the residual goal: 1/2 ||r||^2 (+infinity where the model fails).
double least_squares(const std::vector<double>& x, std::vector<double>&, void* data) {
  Context& c = *static_cast<Context*>(data);
  const TrimEvaluation* e = c.evaluate(x.data(), static_cast<unsigned>(x.size()));
  if (e == nullptr) return std::numeric_limits<double>::infinity();
  c.report(x, *e);
  const double f = 0.5 * e->scaled_residual.squaredNorm();
  return std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
}

// Objective of minimum-power trim: P/P_scale.
double power(const std::vector<double>& x, std::vector<double>&, void* data) {
  Context& c = *static_cast<Context*>(data);
  const TrimEvaluation* e = c.evaluate(x.data(), static_cast<unsigned>(x.size()));
  if (e == nullptr) return std::numeric_limits<double>::infinity();
  c.report(x, *e);
  return std::isfinite(e->scaled_objective) ? e->scaled_objective
                                            : std::numeric_limits<double>::infinity();
}

// Equality constraints of minimum-power trim: the scaled residuals.
void residual_constraints(unsigned m, double* result, unsigned n, const double* x, double*,
                          void* data) {
  Context& c = *static_cast<Context*>(data);
  const TrimEvaluation* e = c.evaluate(x, n);
  for (unsigned i = 0; i < m; ++i)
    result[i] = (e != nullptr && std::isfinite(e->scaled_residual(i)))
                    ? e->scaled_residual(i)
                    : std::numeric_limits<double>::infinity();
}

std::string_view result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    case nlopt::FAILURE:
      return "FAILURE";
    case nlopt::INVALID_ARGS:
      return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "FORCED_STOP";
    default:
      return "UNKNOWN";
  }
}

nlopt::algorithm choose_algorithm(const TrimOptions& options) {
  const bool minimum_power = options.goal == TrimGoal::minimum_power;
  const std::string name = options.nlopt.algorithm.empty()
                               ? (minimum_power ? "LN_COBYLA" : "LN_BOBYQA")
                               : options.nlopt.algorithm;
  const nlopt_algorithm a = nlopt_algorithm_from_string(name.c_str());
  const bool derivative_free = name.rfind("LN_", 0) == 0;
  if (a < 0 || !derivative_free)
    throw TrimInputError("", "/trim/options/nlopt/algorithm", "\"" + name + "\"",
                         "a local derivative-free NLopt algorithm (\"LN_BOBYQA\", "
                         "\"LN_NELDERMEAD\", \"LN_SBPLX\", \"LN_COBYLA\")");
  if (minimum_power && a != NLOPT_LN_COBYLA)
    throw TrimInputError("", "/trim/options/nlopt/algorithm", "\"" + name + "\"",
                         "\"LN_COBYLA\" for minimum-power trim (the derivative-free NLopt "
                         "algorithm that takes equality constraints)");
  return static_cast<nlopt::algorithm>(a);
}

std::vector<double> std_vector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

}  // namespace

TrimResult NloptSolver::solve(TrimProblem& problem, const TrimOptions& options) {
  check_options(problem, options);
  const bool minimum_power = options.goal == TrimGoal::minimum_power;
  const nlopt::algorithm algorithm = choose_algorithm(options);
  const auto n = static_cast<unsigned>(problem.unknown_count());
  const Eigen::VectorXd lower = problem.lower();
  const Eigen::VectorXd upper = problem.upper();
  const Eigen::VectorXd steps = problem.steps();

  nlopt::opt optimizer(algorithm, n);
  optimizer.set_lower_bounds(std_vector(lower));
  optimizer.set_upper_bounds(std_vector(upper));
  Eigen::VectorXd initial_step = options.nlopt.initial_step_factor * steps;
  initial_step = initial_step.cwiseMin(0.25 * (upper - lower));
  optimizer.set_initial_step(std_vector(initial_step));
  optimizer.set_xtol_abs(std_vector(options.nlopt.x_tolerance_factor * steps));
  optimizer.set_maxeval(
      static_cast<int>(std::min<long>(options.max_evaluations, std::numeric_limits<int>::max())));

  const long start_evaluations = problem.evaluations();
  EvaluationCache cache(problem, options.difference);
  Context context;
  context.cache = &cache;
  context.optimizer = &optimizer;
  context.options = &options;
  context.start_evaluations = start_evaluations;

  if (minimum_power) {
    optimizer.set_min_objective(power, &context);
    optimizer.add_equality_mconstraint(
        residual_constraints, &context,
        std::vector<double>(static_cast<std::size_t>(problem.target_count()), options.tolerance));
    optimizer.set_ftol_rel(options.nlopt.objective_tolerance);
  } else {
    optimizer.set_min_objective(least_squares, &context);
    // 1/2 ||r||_2^2 <= 1/2 tol^2 implies max |r_i| <= tol.
    optimizer.set_stopval(0.5 * options.tolerance * options.tolerance);
  }

  std::vector<double> x = std_vector(problem.initial().cwiseMax(lower).cwiseMin(upper));
  double f = 0.0;
  nlopt::result status = nlopt::FAILURE;
  try {
    status = optimizer.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    status = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    status = nlopt::FORCED_STOP;
  } catch (const std::invalid_argument& e) {
    if (!context.error)
      throw TrimInputError("", "/trim/options/nlopt", e.what(),
                           "arguments NLopt accepts (bounds, steps, tolerances)");
  } catch (const std::runtime_error&) {
    status = nlopt::FAILURE;
  }
  if (context.error) std::rethrow_exception(context.error);

  TrimResult result;
  result.solver = "nlopt";
  result.iterations = optimizer.get_numevals();
  const std::string algorithm_name =
      nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(algorithm));
  const std::string status_text = std::string(result_name(status));
  if (minimum_power) {
    const Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    const TrimEvaluation at_x = cache.at(xv);
    // COBYLA ends normally when its trust region falls below xtol (XTOL_REACHED) or the
    // objective stops changing (FTOL_REACHED); running out of evaluations is not an optimum.
    const bool optimum =
        status == nlopt::SUCCESS || status == nlopt::XTOL_REACHED || status == nlopt::FTOL_REACHED;
    result.model_evaluations = problem.evaluations() - start_evaluations;
    finish_result(result, problem, xv, at_x, options.tolerance, options.bound_tolerance_fraction,
                  optimum);
    result.reason = "NLopt " + algorithm_name + " " + status_text +
                    " (minimum power): max |scaled residual| " +
                    significant_text(result.residual_norm, 3) +
                    (result.converged ? " <= tolerance " : " vs tolerance ") +
                    significant_text(options.tolerance, 3);
    return result;
  }

  // A point that meets the targets if one was evaluated, otherwise NLopt's best point.
  const bool trimmed = cache.has_best() && cache.best().residual_norm() <= options.tolerance;
  const Eigen::VectorXd final_x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  const Eigen::VectorXd returned = trimmed ? cache.best_x() : final_x;
  const TrimEvaluation at_x = trimmed ? cache.best() : cache.at(returned);
  result.model_evaluations = problem.evaluations() - start_evaluations;
  finish_result(result, problem, returned, at_x, options.tolerance,
                options.bound_tolerance_fraction);
  if (result.converged)
    result.reason = "converged: max |scaled residual| " +
                    significant_text(result.residual_norm, 3) + " <= tolerance " +
                    significant_text(options.tolerance, 3) + " (NLopt " + algorithm_name + " " +
                    status_text + ")";
  else if (status == nlopt::MAXEVAL_REACHED)
    result.reason = "model-evaluation limit (" + std::to_string(options.max_evaluations) +
                    ") reached (NLopt " + algorithm_name + "); max |scaled residual| " +
                    significant_text(result.residual_norm, 3);
  else
    result.reason = "NLopt " + algorithm_name + " " + status_text +
                    " at a point where max |scaled residual| " +
                    significant_text(result.residual_norm, 3) + " > tolerance " +
                    significant_text(options.tolerance, 3) +
                    " (a minimum of ||r|| that is not a root, or the x tolerance reached)";
  return result;
}

}  // namespace rotorcouple::trim
