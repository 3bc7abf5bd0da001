#include "coupler/acceleration.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "coupler/json_number.hpp"

namespace rotorcouple::coupler {
namespace {

void check_sizes(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::Index expected) {
  if (x.size() != g.size() || x.size() == 0)
    throw std::invalid_argument("acceleration: x and G(x) must be non-empty and of equal size (" +
                                std::to_string(x.size()) + " vs " + std::to_string(g.size()) + ")");
  if (expected > 0 && x.size() != expected)
    throw std::invalid_argument("acceleration: the size of x changed from " +
                                std::to_string(expected) + " to " + std::to_string(x.size()));
}

void check_method(const nlohmann::json& state, std::string_view method) {
  if (!state.is_object() || !state.contains("method") || !state.at("method").is_string() ||
      state.at("method").get<std::string>() != method)
    throw std::invalid_argument(
        "acceleration state: expected method \"" + std::string(method) + "\", found " +
        (state.is_object() && state.contains("method") ? state.at("method").dump()
                                                       : std::string("none")));
}

}  // namespace

// ---- JSON of vectors and matrices --------------------------------------------------------------

nlohmann::json vector_to_json(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    j.push_back(v[i]);
  return j;
}

Eigen::VectorXd vector_from_json(const nlohmann::json& j) {
  if (!j.is_array()) throw std::invalid_argument("expected a JSON array of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      throw std::invalid_argument("expected a number at index " + std::to_string(i));
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

nlohmann::json matrix_to_json(const Eigen::MatrixXd& m) {
  nlohmann::json data = nlohmann::json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      data.push_back(m(r, c));
  return {{"rows", m.rows()}, {"cols", m.cols()}, {"data", data}};
}

Eigen::MatrixXd matrix_from_json(const nlohmann::json& j) {
  const auto rows = j.at("rows").get<Eigen::Index>();
  const auto cols = j.at("cols").get<Eigen::Index>();
  const Eigen::VectorXd data = vector_from_json(j.at("data"));
  if (rows < 0 || cols < 0 || data.size() != rows * cols)
    throw std::invalid_argument("matrix JSON: data size does not match rows x cols");
  return Eigen::Map<const Eigen::MatrixXd>(data.data(), rows, cols);
}

// ---- none and constant ------------------------------------------------------------------------

Eigen::VectorXd NoAcceleration::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  check_sizes(x, g, 0);
  return g;
}
nlohmann::json NoAcceleration::save() const {
  return {{"method", name()}};
}
void NoAcceleration::load(const nlohmann::json& state) {
  check_method(state, name());
}

ConstantRelaxation::ConstantRelaxation(double omega) : omega_(omega) {
  if (!(omega > 0.0 && omega <= 1.0))
    throw std::invalid_argument("constant relaxation: factor must be in (0, 1]");
}
Eigen::VectorXd ConstantRelaxation::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  check_sizes(x, g, 0);
  return x + omega_ * (g - x);
}
nlohmann::json ConstantRelaxation::save() const {
  return {{"method", name()}, {"omega", omega_}};
}
void ConstantRelaxation::load(const nlohmann::json& state) {
  check_method(state, name());
  omega_ = state.at("omega").get<double>();
}

// ---- Aitken -------------------------------------------------------------------------------------

AitkenRelaxation::AitkenRelaxation(double initial_omega, AitkenBounds bounds)
    : initial_omega_(initial_omega), bounds_(bounds), omega_(initial_omega) {
  if (!(bounds.min > 0.0 && bounds.min <= bounds.max))
    throw std::invalid_argument("aitken: bounds must satisfy 0 < min <= max");
  if (!(initial_omega > 0.0)) throw std::invalid_argument("aitken: initial relaxation must be > 0");
}

void AitkenRelaxation::reset() {
  omega_ = initial_omega_;
  previous_residual_.resize(0);
}

Eigen::VectorXd AitkenRelaxation::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  check_sizes(x, g, previous_residual_.size());
  const Eigen::VectorXd r = g - x;
  if (previous_residual_.size() == 0) {
    omega_ = initial_omega_;
  } else {
    // Küttler & Wall 2008, Eq. 44: ω_k = −ω_{k−1} r_{k−1}ᵀ(r_k − r_{k−1}) / ‖r_k − r_{k−1}‖²,
    // the secant estimate of 1/(1 − G') along the last residual change.
    const Eigen::VectorXd dr = r - previous_residual_;
    const double dr2 = dr.squaredNorm();
    if (dr2 > 0.0) omega_ = -omega_ * previous_residual_.dot(dr) / dr2;
    omega_ = std::clamp(omega_, bounds_.min, bounds_.max);
  }
  previous_residual_ = r;
  return x + omega_ * r;
}

nlohmann::json AitkenRelaxation::save() const {
  return {{"method", name()},         {"initial_omega", initial_omega_},
          {"omega_min", bounds_.min}, {"omega_max", bounds_.max},
          {"omega", omega_},          {"previous_residual", vector_to_json(previous_residual_)}};
}

void AitkenRelaxation::load(const nlohmann::json& state) {
  check_method(state, name());
  try {
    initial_omega_ = state.at("initial_omega").get<double>();
    bounds_.min = state.at("omega_min").get<double>();
    bounds_.max = state.at("omega_max").get<double>();
    omega_ = state.at("omega").get<double>();
    previous_residual_ = vector_from_json(state.at("previous_residual"));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("aitken state: ") + e.what());
  }
}

// ---- IQN-ILS ------------------------------------------------------------------------------------

std::vector<Eigen::Index> qr_filter_columns(const Eigen::MatrixXd& V, double filter_limit) {
  // Modified Gram-Schmidt, newest column first: a column nearly in the span of the newer ones
  // adds no information but ruins the conditioning of the least-squares problem (Haelterman et
  // al., Comput. Struct. 171, 2016, "QR1" filter).
  std::vector<Eigen::Index> kept;
  std::vector<Eigen::VectorXd> q;
  for (Eigen::Index j = 0; j < V.cols(); ++j) {
    Eigen::VectorXd v = V.col(j);
    const double norm = v.norm();
    for (const Eigen::VectorXd& qi : q)
      v -= qi.dot(v) * qi;
    const double orthogonal = v.norm();
    if (norm == 0.0 || orthogonal < filter_limit * norm) continue;
    q.push_back(v / orthogonal);
    kept.push_back(j);
  }
  return kept;
}

IqnIls::IqnIls(Settings settings)
    : settings_(settings), last_relaxation_(settings.initial_relaxation) {
  if (!(settings.initial_relaxation > 0.0 && settings.initial_relaxation <= 1.0))
    throw std::invalid_argument("iqn-ils: first-cycle relaxation must be in (0, 1]");
  if (settings.max_columns < 1) throw std::invalid_argument("iqn-ils: max_columns must be >= 1");
  if (settings.reused_problems < 0)
    throw std::invalid_argument("iqn-ils: reused_cycles must be >= 0");
  if (!(settings.filter_limit > 0.0 && settings.filter_limit < 1.0))
    throw std::invalid_argument("iqn-ils: filter_limit must be in (0, 1)");
}

void IqnIls::reset() {
  V_.resize(0, 0);
  W_.resize(0, 0);
  problem_of_column_.resize(0);
  problem_ = 0;
  previous_residual_.resize(0);
  previous_output_.resize(0);
  last_relaxation_ = settings_.initial_relaxation;
  columns_used_ = 0;
  filtered_total_ = 0;
  restarts_ = 0;
}

void IqnIls::begin_new_problem() {
  ++problem_;
  previous_residual_.resize(0);
  previous_output_.resize(0);
  for (Eigen::Index j = V_.cols() - 1; j >= 0; --j)
    if (problem_of_column_[j] < problem_ - settings_.reused_problems) drop_column(j);
}

void IqnIls::add_column(const Eigen::VectorXd& dr, const Eigen::VectorXd& dg) {
  const Eigen::Index n = dr.size(), m = V_.cols();
  Eigen::MatrixXd V(n, m + 1), W(n, m + 1);
  V.col(0) = dr;
  W.col(0) = dg;
  if (m > 0) {
    V.rightCols(m) = V_;
    W.rightCols(m) = W_;
  }
  Eigen::VectorXi problems(m + 1);
  problems[0] = problem_;
  problems.tail(m) = problem_of_column_;
  V_ = std::move(V);
  W_ = std::move(W);
  problem_of_column_ = std::move(problems);
  while (V_.cols() > settings_.max_columns)
    drop_column(V_.cols() - 1);
}

void IqnIls::drop_column(Eigen::Index j) {
  const Eigen::Index m = V_.cols();
  const Eigen::Index tail = m - j - 1;
  V_.middleCols(j, tail) = V_.rightCols(tail).eval();
  W_.middleCols(j, tail) = W_.rightCols(tail).eval();
  problem_of_column_.segment(j, tail) = problem_of_column_.tail(tail).eval();
  V_.conservativeResize(Eigen::NoChange, m - 1);
  W_.conservativeResize(Eigen::NoChange, m - 1);
  problem_of_column_.conservativeResize(m - 1);
}

void IqnIls::filter_columns() {
  const std::vector<Eigen::Index> kept = qr_filter_columns(V_, settings_.filter_limit);
  if (static_cast<Eigen::Index>(kept.size()) == V_.cols()) return;
  filtered_total_ += static_cast<int>(V_.cols()) - static_cast<int>(kept.size());
  for (Eigen::Index j = V_.cols() - 1; j >= 0; --j)
    if (std::find(kept.begin(), kept.end(), j) == kept.end()) drop_column(j);
}

Eigen::VectorXd IqnIls::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  const Eigen::Index expected = previous_residual_.size() > 0 ? previous_residual_.size()
                                : V_.cols() > 0               ? V_.rows()
                                                              : 0;
  check_sizes(x, g, expected);
  const Eigen::VectorXd r = g - x;
  // Restart on growth: a residual larger than the last one means the secant model fitted what
  // the CFD does not repeat (its cycle-to-cycle scatter), not the map. Near the fixed point the
  // columns' G differences are that scatter and their x differences are small, so W V+ looks
  // like a Jacobian of eigenvalue ~1 and the quasi-Newton step amplifies the scatter
  // (docs/coupler.md §2.1, measured: the residual grew for 10 cycles with the controls fixed).
  // The columns are dropped and the step is the initial relaxation, as at the start.
  if (previous_residual_.size() > 0 && V_.cols() > 0 && r.norm() > previous_residual_.norm()) {
    V_.resize(r.size(), 0);
    W_.resize(r.size(), 0);
    problem_of_column_.resize(0);
    ++restarts_;
    previous_residual_ = r;
    previous_output_ = g;
    columns_used_ = 0;
    last_relaxation_ = settings_.initial_relaxation;
    return x + settings_.initial_relaxation * r;
  }
  if (previous_residual_.size() > 0) add_column(r - previous_residual_, g - previous_output_);
  previous_residual_ = r;
  previous_output_ = g;
  filter_columns();
  columns_used_ = static_cast<int>(V_.cols());
  if (V_.cols() == 0) {
    last_relaxation_ = settings_.initial_relaxation;
    return x + settings_.initial_relaxation * r;
  }
  // Degroote et al. 2009, Eqs. 20-22: the residual change V α that best cancels r (least
  // squares, QR of the filtered V), and the output change W α that goes with it:
  // x^{k+1} = G(x^k) + W α. Equivalent to an inverse-Jacobian estimate J⁻¹ ≈ W V⁺ − I.
  const Eigen::VectorXd alpha = V_.householderQr().solve(-r);
  last_relaxation_ = std::numeric_limits<double>::quiet_NaN();
  return g + W_ * alpha;
}

nlohmann::json IqnIls::save() const {
  nlohmann::json problems = nlohmann::json::array();
  for (Eigen::Index j = 0; j < problem_of_column_.size(); ++j)
    problems.push_back(problem_of_column_[j]);
  return {{"method", name()},
          {"initial_relaxation", settings_.initial_relaxation},
          {"max_columns", settings_.max_columns},
          {"reused_cycles", settings_.reused_problems},
          {"filter_limit", settings_.filter_limit},
          {"V", matrix_to_json(V_)},
          {"W", matrix_to_json(W_)},
          {"problem_of_column", problems},
          {"problem", problem_},
          {"previous_residual", vector_to_json(previous_residual_)},
          {"previous_output", vector_to_json(previous_output_)},
          {"last_relaxation", number_or_null(last_relaxation_)},
          {"columns_used", columns_used_},
          {"filtered_total", filtered_total_},
          {"restarts", restarts_}};
}

void IqnIls::load(const nlohmann::json& state) {
  check_method(state, name());
  try {
    Settings s;
    s.initial_relaxation = state.at("initial_relaxation").get<double>();
    s.max_columns = state.at("max_columns").get<int>();
    s.reused_problems = state.at("reused_cycles").get<int>();
    s.filter_limit = state.at("filter_limit").get<double>();
    Eigen::MatrixXd V = matrix_from_json(state.at("V"));
    Eigen::MatrixXd W = matrix_from_json(state.at("W"));
    const nlohmann::json& problems = state.at("problem_of_column");
    if (V.rows() != W.rows() || V.cols() != W.cols() ||
        static_cast<Eigen::Index>(problems.size()) != V.cols())
      throw std::invalid_argument("iqn-ils state: V, W and their problem tags differ in size");
    Eigen::VectorXi tags(V.cols());
    for (Eigen::Index j = 0; j < V.cols(); ++j)
      tags[j] = problems[static_cast<std::size_t>(j)].get<int>();
    settings_ = s;
    V_ = std::move(V);
    W_ = std::move(W);
    problem_of_column_ = std::move(tags);
    problem_ = state.at("problem").get<int>();
    previous_residual_ = vector_from_json(state.at("previous_residual"));
    previous_output_ = vector_from_json(state.at("previous_output"));
    last_relaxation_ = number_from_json(state.at("last_relaxation"));
    columns_used_ = state.at("columns_used").get<int>();
    filtered_total_ = state.at("filtered_total").get<int>();
    restarts_ = state.value("restarts", 0);  // states written before restarts existed: none
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("iqn-ils state: ") + e.what());
  }
}

// ---- factory
// --------------------------------------------------------------------------------------

namespace {
using Maker = std::unique_ptr<Acceleration> (*)(const AccelerationSettings&);
struct Entry {
  std::string_view name;
  Maker make;
};
const std::array<Entry, 4> registry{{
    {"none",
     [](const AccelerationSettings&) -> std::unique_ptr<Acceleration> {
       return std::make_unique<NoAcceleration>();
     }},
    {"constant",
     [](const AccelerationSettings& s) -> std::unique_ptr<Acceleration> {
       return std::make_unique<ConstantRelaxation>(s.relaxation);
     }},
    {"aitken",
     [](const AccelerationSettings& s) -> std::unique_ptr<Acceleration> {
       return std::make_unique<AitkenRelaxation>(s.relaxation);
     }},
    {"iqn-ils",
     [](const AccelerationSettings& s) -> std::unique_ptr<Acceleration> {
       return std::make_unique<IqnIls>(
           IqnIls::Settings{s.relaxation, s.max_columns, s.reused_cycles, s.filter_limit});
     }},
}};
const std::array<std::string_view, 4> names_list{"none", "constant", "aitken", "iqn-ils"};
}  // namespace

std::span<const std::string_view> acceleration_names() {
  return names_list;
}

std::unique_ptr<Acceleration> make_acceleration(std::string_view name,
                                                const AccelerationSettings& settings) {
  for (const Entry& e : registry)
    if (e.name == name) return e.make(settings);
  std::string known;
  for (std::string_view n : names_list)
    known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown acceleration \"" + std::string(name) +
                              "\" (known: " + known + ")");
}

std::unique_ptr<Acceleration> make_acceleration(const AccelerationSettings& settings) {
  return make_acceleration(to_string(settings.method), settings);
}

}  // namespace rotorcouple::coupler
