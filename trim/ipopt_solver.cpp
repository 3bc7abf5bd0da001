#include "trim/ipopt_solver.hpp"

#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <cstdio>
#include <exception>
#include <mutex>

#include "airloads/input_error.hpp"
#include "trim/evaluation_cache.hpp"
#include "trim/trim_error.hpp"

namespace rotorcouple::trim {
namespace {

using Ipopt::Index;
using Ipopt::Number;

enum class Formulation { least_squares, feasibility, minimum_power };

std::string_view status_name(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED:
      return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED:
      return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP:
      return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP:
      return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND:
      return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES:
      return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE:
      return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION:
      return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED:
      return "UNASSIGNED";
  }
  return "UNKNOWN";
}

// The trim problem as an Ipopt TNLP. Callbacks never let an exception escape into Ipopt: the
// model's exception is kept and rethrown after OptimizeTNLP returns.
class TrimTnlp final : public Ipopt::TNLP {
 public:
  TrimTnlp(EvaluationCache& cache, const TrimOptions& options, Formulation formulation)
      : cache_(cache),
        options_(options),
        formulation_(formulation),
        n_(static_cast<Index>(cache.problem().unknown_count())),
        m_(formulation == Formulation::least_squares
               ? 0
               : static_cast<Index>(cache.problem().target_count())),
        lower_(cache.problem().lower()),
        upper_(cache.problem().upper()),
        initial_(cache.problem().initial().cwiseMax(lower_).cwiseMin(upper_)) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;
    nnz_h_lag = uses_gauss_newton() ? n_ * (n_ + 1) / 2 : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    // Ipopt reads |bound| >= 1e19 as "no bound"; +-infinity passes that test.
    for (Index j = 0; j < n; ++j) {
      x_l[j] = lower_(j);
      x_u[j] = upper_(j);
    }
    for (Index i = 0; i < m; ++i)
      g_l[i] = g_u[i] = 0.0;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // only x is supplied
    for (Index j = 0; j < n; ++j)
      x[j] = initial_(j);
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    return guarded([&] {
      switch (formulation_) {
        case Formulation::least_squares: {
          const TrimEvaluation& e = cache_.at(vector(n, x));
          obj_value = 0.5 * e.scaled_residual.squaredNorm();
          return std::isfinite(obj_value);
        }
        case Formulation::feasibility:
          obj_value = 0.0;
          return true;
        case Formulation::minimum_power:
          obj_value = cache_.at(vector(n, x)).scaled_objective;
          return std::isfinite(obj_value);
      }
      return false;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      Eigen::Map<Eigen::VectorXd> grad(grad_f, n);
      switch (formulation_) {
        case Formulation::least_squares: {
          const Eigen::VectorXd xv = vector(n, x);
          const Eigen::MatrixXd& J = cache_.derivatives(xv).jacobian;
          grad = J.transpose() * cache_.at(xv).scaled_residual;
          break;
        }
        case Formulation::feasibility:
          grad.setZero();
          break;
        case Formulation::minimum_power:
          grad = cache_.derivatives(vector(n, x)).objective_gradient;
          break;
      }
      return grad.allFinite();
    });
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guarded([&] {
      if (m == 0) return true;
      const Eigen::VectorXd& r = cache_.at(vector(n, x)).scaled_residual;
      Eigen::Map<Eigen::VectorXd>(g, m) = r;
      return r.allFinite();
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    return guarded([&] {
      if (values == nullptr) {  // dense structure, row by row
        for (Index i = 0, k = 0; i < m; ++i)
          for (Index j = 0; j < n; ++j, ++k) {
            iRow[k] = i;
            jCol[k] = j;
          }
        return true;
      }
      const Eigen::MatrixXd& J = cache_.derivatives(vector(n, x)).jacobian;
      for (Index i = 0, k = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j, ++k)
          values[k] = J(i, j);
      return J.allFinite();
    });
  }

  // Gauss-Newton Hessian of 1/2 ||r||^2: J^T J (the r_i r_i'' terms vanish at a root).
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    if (!uses_gauss_newton()) return false;
    return guarded([&] {
      if (values == nullptr) {  // lower triangle, row by row
        for (Index i = 0, k = 0; i < n; ++i)
          for (Index j = 0; j <= i; ++j, ++k) {
            iRow[k] = i;
            jCol[k] = j;
          }
        return true;
      }
      const Eigen::MatrixXd& J = cache_.derivatives(vector(n, x)).jacobian;
      const Eigen::MatrixXd H = obj_factor * (J.transpose() * J);
      for (Index i = 0, k = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j, ++k)
          values[k] = H(i, j);
      return H.allFinite();
    });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    final_x_ = vector(n, x);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    const TrimProblem& p = cache_.problem();
    if (options_.progress && cache_.has_best())
      options_.progress({static_cast<int>(iter), cache_.best_x(),
                         p.evaluations() - start_evaluations_, cache_.best().residual_norm(),
                         cache_.best().scaled_objective});
    if (p.evaluations() - start_evaluations_ >= options_.max_evaluations) {
      evaluation_limit_hit_ = true;
      return false;
    }
    // Residual goal: a point that meets the targets is a trim; stop refining it.
    const bool trimmed = formulation_ != Formulation::minimum_power && cache_.has_best() &&
                         cache_.best().residual_norm() <= options_.tolerance;
    if (trimmed) target_met_early_ = true;
    return !trimmed;
  }

  void set_start_evaluations(long count) { start_evaluations_ = count; }
  void rethrow_if_failed() const {
    if (error_) std::rethrow_exception(error_);
  }
  Ipopt::SolverReturn status() const { return status_; }
  const Eigen::VectorXd& final_x() const { return final_x_; }
  int iterations() const { return iterations_; }
  bool target_met_early() const { return target_met_early_; }
  bool evaluation_limit_hit() const { return evaluation_limit_hit_; }

 private:
  bool uses_gauss_newton() const {
    return formulation_ == Formulation::least_squares &&
           options_.ipopt.hessian == IpoptHessian::gauss_newton;
  }

  static Eigen::VectorXd vector(Index n, const Number* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  template <class Body>
  bool guarded(Body body) {
    if (error_) return false;
    try {
      return body();
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  EvaluationCache& cache_;
  const TrimOptions& options_;
  Formulation formulation_;
  Index n_;
  Index m_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  Eigen::VectorXd initial_;
  long start_evaluations_ = 0;
  std::exception_ptr error_;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  Eigen::VectorXd final_x_;
  int iterations_ = 0;
  bool target_met_early_ = false;
  bool evaluation_limit_hit_ = false;
};

void configure(Ipopt::IpoptApplication& app, const TrimOptions& o, Formulation formulation) {
  Ipopt::SmartPtr<Ipopt::OptionsList> list = app.Options();
  list->SetIntegerValue("print_level", o.ipopt.print_level);
  list->SetStringValue("sb", "yes");  // no banner
  list->SetIntegerValue("max_iter", o.max_iterations);
  // Ipopt's "acceptable point" exit would stop on much looser tolerances (acceptable_tol 1e-6,
  // acceptable_constr_viol_tol 1e-2) and is switched off: a trim either meets its tolerances or
  // reports why not.
  list->SetIntegerValue("acceptable_iter", 0);
  if (formulation == Formulation::minimum_power) {
    list->SetNumericValue("tol", o.optimality_tolerance);
    list->SetNumericValue("constr_viol_tol", o.tolerance);
  } else {
    // The trim test (max |r_i| <= tolerance) stops the residual goal from the intermediate
    // callback. Ipopt's own tests only end a solve that cannot meet it: a least-squares
    // minimum that is not a root (gradient J^T r below 1e-3 tolerance), or an infeasible one.
    list->SetNumericValue("tol", 1e-3 * o.tolerance);
    list->SetNumericValue("constr_viol_tol", 1e-3 * o.tolerance);
  }
  const bool gauss_newton =
      formulation == Formulation::least_squares && o.ipopt.hessian == IpoptHessian::gauss_newton;
  list->SetStringValue("hessian_approximation", gauss_newton ? "exact" : "limited-memory");
  // The trim unknowns are angles of similar size and the residuals are scaled already.
  list->SetStringValue("nlp_scaling_method", "none");
  for (const auto& [key, value] : o.ipopt.string_options)
    list->SetStringValue(key, value);
  for (const auto& [key, value] : o.ipopt.numeric_options)
    list->SetNumericValue(key, value);
  for (const auto& [key, value] : o.ipopt.integer_options)
    list->SetIntegerValue(key, value);
}

}  // namespace

TrimResult IpoptSolver::solve(TrimProblem& problem, const TrimOptions& options) {
  check_options(problem, options);
  const Formulation formulation =
      options.goal == TrimGoal::minimum_power                        ? Formulation::minimum_power
      : options.ipopt.formulation == IpoptFormulation::least_squares ? Formulation::least_squares
                                                                     : Formulation::feasibility;
  const long start_evaluations = problem.evaluations();
  EvaluationCache cache(problem, options.difference);
  Ipopt::SmartPtr<TrimTnlp> tnlp = new TrimTnlp(cache, options, formulation);
  tnlp->set_start_evaluations(start_evaluations);

  // Debian's Ipopt 3.11 solves with MUMPS, which is not thread-safe, and (unlike Ipopt 3.14)
  // does not serialise its calls (coin-or/Ipopt#733): trims running in parallel threads (a
  // sweep's points) take turns here. The model evaluations are inside, so this costs the
  // parallel speed-up of Ipopt trims only.
  static std::mutex mumps_mutex;
  const std::lock_guard<std::mutex> lock(mumps_mutex);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  configure(*app, options, formulation);
  // An empty file name: no ipopt.opt is read from the working directory.
  if (app->Initialize("") != Ipopt::Solve_Succeeded)
    throw TrimInputError("", "/trim/options/ipopt", "an Ipopt option",
                         "options Ipopt accepts (an entry of string_options, numeric_options or "
                         "integer_options is not valid)");
  const Ipopt::ApplicationReturnStatus app_status = app->OptimizeTNLP(tnlp);
  tnlp->rethrow_if_failed();
  if (app_status == Ipopt::Invalid_Option)
    throw TrimInputError("", "/trim/options/ipopt", "an Ipopt option",
                         "options Ipopt accepts (see Ipopt's option list)");

  const Eigen::VectorXd start_point =
      problem.initial().cwiseMax(problem.lower()).cwiseMin(problem.upper());
  TrimResult result;
  result.solver = "ipopt";
  result.iterations = tnlp->iterations();
  const std::string status = std::string(status_name(tnlp->status()));
  if (formulation == Formulation::minimum_power) {
    // The optimiser's final point, evaluated there (the cache makes this free when it was the
    // last point Ipopt asked for).
    const Eigen::VectorXd x =
        tnlp->final_x().size() == problem.unknown_count() ? tnlp->final_x() : start_point;
    const TrimEvaluation at_x = cache.at(x);
    const bool optimum = tnlp->status() == Ipopt::SUCCESS;
    result.model_evaluations = problem.evaluations() - start_evaluations;
    finish_result(result, problem, x, at_x, options.tolerance, options.bound_tolerance_fraction,
                  optimum);
    result.reason = "Ipopt " + status + " (minimum power): max |scaled residual| " +
                    significant_text(result.residual_norm, 3) +
                    (result.converged ? " <= tolerance " : " vs tolerance ") +
                    significant_text(options.tolerance, 3);
    return result;
  }

  // Residual goal: a point that meets the targets if one was evaluated (a trim, whichever
  // callback asked for it), otherwise Ipopt's final point.
  const bool trimmed = cache.has_best() && cache.best().residual_norm() <= options.tolerance;
  Eigen::VectorXd x = trimmed ? cache.best_x() : start_point;
  if (!trimmed && tnlp->final_x().size() == problem.unknown_count()) x = tnlp->final_x();
  const TrimEvaluation at_x = trimmed ? cache.best() : cache.at(x);
  result.model_evaluations = problem.evaluations() - start_evaluations;
  finish_result(result, problem, x, at_x, options.tolerance, options.bound_tolerance_fraction);
  if (result.converged)
    result.reason = "converged: max |scaled residual| " +
                    significant_text(result.residual_norm, 3) + " <= tolerance " +
                    significant_text(options.tolerance, 3) + " (Ipopt " + status + ")";
  else if (tnlp->evaluation_limit_hit())
    result.reason = "model-evaluation limit (" + std::to_string(options.max_evaluations) +
                    ") reached (Ipopt " + status + "); max |scaled residual| " +
                    significant_text(result.residual_norm, 3);
  else
    result.reason =
        "Ipopt " + status + " at a point where max |scaled residual| " +
        significant_text(result.residual_norm, 3) + " > tolerance " +
        significant_text(options.tolerance, 3) +
        (formulation == Formulation::least_squares ? " (a least-squares minimum that is not a root)"
                                                   : "");
  return result;
}

}  // namespace rotorcouple::trim
