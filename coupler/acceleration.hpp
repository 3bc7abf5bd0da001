#pragma once
// Relaxation and acceleration of the coupling fixed point x = G(x) (DESIGN.md §1.1). In
// delta-airload coupling x is Δc (all rotors' maps packed and scaled, coupled_run.hpp) and
// G(x) = Δc + (c_CFD − c_total); in inflow coupling x is the inflow map the comprehensive model
// uses and G(x) the inflow the CFD returns for it. Each method is a small strategy: it is given
// the iterate x^k at which G was evaluated and G(x^k), and returns x^{k+1}.
//
//   none       x^{k+1} = G(x^k)
//   constant   x^{k+1} = x^k + ω r^k,  r^k = G(x^k) − x^k
//   aitken     the same with a dynamic ω (Küttler & Wall, Comput. Mech. 43, 2008, Eq. 44)
//   iqn-ils    interface quasi-Newton with an inverse Jacobian from least squares on the past
//              residual and output differences (Degroote, Bathe & Vierendeels, Comput. Struct.
//              87, 2009, §3; the preCICE form, Uekermann's thesis 2016 §2.3)
//
// The state of a method (its last residual, ω, the IQN columns) serialises to JSON, so that a
// resumed run continues with the same iterates as an uninterrupted one: save() then load() on a
// fresh object of the same method gives bit-identical next() results (doubles are written as the
// shortest text that reads back to the same value).

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "coupler/case.hpp"

namespace rotorcouple::coupler {

class Acceleration {
 public:
  virtual ~Acceleration() = default;
  Acceleration() = default;
  Acceleration(const Acceleration&) = delete;
  Acceleration& operator=(const Acceleration&) = delete;

  // "none", "constant", "aitken", "iqn-ils": the case-file name.
  virtual std::string_view name() const noexcept = 0;
  // The next iterate from x^k and g = G(x^k) (same size; the size must stay the same between
  // calls, std::invalid_argument otherwise).
  virtual Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) = 0;
  // A new fixed-point problem starts (e.g. the next point of a sweep): differences across the
  // two problems mean nothing, so they are not formed. IQN-ILS keeps the columns of the last
  // `reused_cycles` problems (preCICE's reused time windows); the others forget everything.
  virtual void begin_new_problem() { reset(); }
  // Forget all history (the state of a freshly made object).
  virtual void reset() = 0;

  virtual nlohmann::json save() const = 0;
  // Restores what save() wrote; throws std::invalid_argument if it is another method's state or
  // malformed.
  virtual void load(const nlohmann::json& state) = 0;

  // Diagnostics of the last next(): the relaxation factor it applied (IQN-ILS: the first-cycle
  // factor when it had no columns, else NaN) and the number of IQN columns used.
  virtual double last_relaxation() const noexcept = 0;
  virtual int columns_used() const noexcept { return 0; }
};

// Aitken's ω is kept within these bounds: a noisy CFD residual can make the Aitken quotient
// explode or change sign (preCICE leaves it unbounded); 0.05 still moves, 2 allows the
// over-relaxation that Aitken finds for a problem whose iteration oscillates.
struct AitkenBounds {
  double min = 0.05;
  double max = 2.0;
};

class NoAcceleration final : public Acceleration {
 public:
  std::string_view name() const noexcept override { return "none"; }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) override;
  void reset() override {}
  nlohmann::json save() const override;
  void load(const nlohmann::json& state) override;
  double last_relaxation() const noexcept override { return 1.0; }
};

class ConstantRelaxation final : public Acceleration {
 public:
  explicit ConstantRelaxation(double omega);
  std::string_view name() const noexcept override { return "constant"; }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) override;
  void reset() override {}
  nlohmann::json save() const override;
  void load(const nlohmann::json& state) override;
  double last_relaxation() const noexcept override { return omega_; }

 private:
  double omega_;
};

class AitkenRelaxation final : public Acceleration {
 public:
  explicit AitkenRelaxation(double initial_omega, AitkenBounds bounds = {});
  std::string_view name() const noexcept override { return "aitken"; }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) override;
  void reset() override;
  nlohmann::json save() const override;
  void load(const nlohmann::json& state) override;
  double last_relaxation() const noexcept override { return omega_; }

 private:
  double initial_omega_;
  AitkenBounds bounds_;
  double omega_;
  Eigen::VectorXd previous_residual_;  // empty before the first call
};

class IqnIls final : public Acceleration {
 public:
  struct Settings {
    double initial_relaxation = 0.5;  // x^1 = x^0 + ω r^0, and whenever no column is usable
    int max_columns = 10;             // newest columns kept in V and W
    int reused_problems = 0;          // earlier problems whose columns are kept
    double filter_limit = 1e-2;       // QR filter: drop a column whose part orthogonal to the
                                      // newer ones is below filter_limit times its norm
  };
  explicit IqnIls(Settings settings);
  std::string_view name() const noexcept override { return "iqn-ils"; }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) override;
  void begin_new_problem() override;
  void reset() override;
  nlohmann::json save() const override;
  void load(const nlohmann::json& state) override;
  double last_relaxation() const noexcept override { return last_relaxation_; }
  int columns_used() const noexcept override { return columns_used_; }
  // Columns currently stored (after the last filtering) and how many the filter has dropped.
  int stored_columns() const noexcept { return static_cast<int>(V_.cols()); }
  int filtered_columns() const noexcept { return filtered_total_; }
  // Times the columns were dropped because the residual grew (restart on growth, next()).
  int restarts() const noexcept { return restarts_; }

 private:
  void add_column(const Eigen::VectorXd& dr, const Eigen::VectorXd& dg);
  void drop_column(Eigen::Index j);
  void filter_columns();

  Settings settings_;
  // Columns newest first: V(:, j) = r^{k-j} − r^{k-j-1}, W(:, j) = G(x^{k-j}) − G(x^{k-j-1}).
  Eigen::MatrixXd V_;
  Eigen::MatrixXd W_;
  Eigen::VectorXi problem_of_column_;  // which problem (counted from 0) each column came from
  int problem_ = 0;
  Eigen::VectorXd previous_residual_;  // of the current problem; empty at its start
  Eigen::VectorXd previous_output_;
  double last_relaxation_ = 0.0;
  int columns_used_ = 0;
  int filtered_total_ = 0;
  int restarts_ = 0;
};

// The QR filter of IQN-ILS as a function (for tests): the indices (into the columns of V, in
// order) that survive modified Gram-Schmidt with column j dropped when the norm of its part
// orthogonal to the kept columns before it is below filter_limit ‖V(:, j)‖ (preCICE "QR1").
std::vector<Eigen::Index> qr_filter_columns(const Eigen::MatrixXd& V, double filter_limit);

// The accelerator for a case's coupling block, by name ("none", "constant", "aitken",
// "iqn-ils"); std::invalid_argument for another name.
std::unique_ptr<Acceleration> make_acceleration(std::string_view name,
                                                const AccelerationSettings& settings);
std::unique_ptr<Acceleration> make_acceleration(const AccelerationSettings& settings);
std::span<const std::string_view> acceleration_names();

// Exact JSON form of a vector / matrix (nlohmann writes doubles as round-trip shortest text).
nlohmann::json vector_to_json(const Eigen::VectorXd& v);
Eigen::VectorXd vector_from_json(const nlohmann::json& j);
nlohmann::json matrix_to_json(const Eigen::MatrixXd& m);  // {"rows", "cols", column-major "data"}
Eigen::MatrixXd matrix_from_json(const nlohmann::json& j);

}  // namespace rotorcouple::coupler
