#include "solvers/comprehensive/airfoil_lookup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>

#include "solvers/comprehensive/comprehensive_error.hpp"

namespace rotorcouple::comprehensive {
namespace {

constexpr std::size_t max_bins = 8192;

std::vector<double> sorted_union(std::initializer_list<const std::vector<double>*> lists) {
  std::vector<double> out;
  for (const std::vector<double>* l : lists)
    out.insert(out.end(), l->begin(), l->end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

NodeGrid::NodeGrid(std::vector<double> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2) return;
  const std::size_t n = nodes_.size();
  inverse_width_.resize(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k)
    inverse_width_[k] = 1.0 / (nodes_[k + 1] - nodes_[k]);
  origin_ = nodes_.front();
  const double span = nodes_.back() - origin_;
  // Equally spaced (to 1e-9 of the step): the cell is the bin.
  const double step = span / static_cast<double>(n - 1);
  uniform_ = true;
  for (std::size_t k = 0; k < n && uniform_; ++k)
    uniform_ = std::fabs(nodes_[k] - (origin_ + static_cast<double>(k) * step)) <= 1e-9 * step;
  if (uniform_) {
    inverse_bin_width_ = 1.0 / step;
    last_bin_ = n - 2;
    return;
  }
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < n; ++i)
    spacing = std::min(spacing, nodes_[i + 1] - nodes_[i]);
  // Bins of at most half the smallest node spacing hold at most one node each (with room for
  // rounding), so lower() needs one comparison after the bin look-up.
  const std::size_t bins =
      std::min(max_bins, static_cast<std::size_t>(std::ceil(2.0 * span / spacing)) + 1);
  inverse_bin_width_ = static_cast<double>(bins) / span;
  bin_lower_.resize(bins + 1);
  last_bin_ = bins;
  std::size_t i = 0;
  for (std::size_t j = 0; j <= bins; ++j) {
    const double x = origin_ + static_cast<double>(j) / inverse_bin_width_;
    while (i + 2 < n && nodes_[i + 1] <= x)
      ++i;
    bin_lower_[j] = static_cast<std::uint32_t>(i);
  }
}

std::vector<double> uniform_refinement(const std::vector<double>& nodes, std::size_t max_nodes) {
  if (nodes.size() < 3) return nodes;
  double spacing = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
    spacing = std::min(spacing, nodes[i + 1] - nodes[i]);
  const double span = nodes.back() - nodes.front();
  for (int divisions = 1; divisions <= 64; ++divisions) {
    const double step = spacing / divisions;
    const double cells = std::round(span / step);
    if (cells + 1.0 > static_cast<double>(max_nodes)) break;
    const auto on_step = [&](double x) {
      const double k = (x - nodes.front()) / step;
      return std::fabs(k - std::round(k)) <= 1e-9 * std::max(1.0, k);
    };
    if (!std::all_of(nodes.begin(), nodes.end(), on_step)) continue;
    const auto count = static_cast<std::size_t>(cells) + 1;
    std::vector<double> out(count);
    for (std::size_t k = 0; k < count; ++k)
      out[k] = nodes.front() + static_cast<double>(k) * (span / cells);
    for (const double x : nodes)  // the original nodes bit for bit
      out[static_cast<std::size_t>(std::lround((x - nodes.front()) / step))] = x;
    return out;
  }
  return nodes;
}

CoefficientLookup::CoefficientLookup(const airloads::CoefficientTable& table)
    : alpha_(table.alpha_deg), mach_(table.mach), values_(table.values) {
  if (table.alpha_deg.size() < 2 || table.mach.empty() ||
      table.values.size() != table.alpha_deg.size() * table.mach.size())
    throw ComprehensiveInputError("", "airfoil table",
                                  std::to_string(table.alpha_deg.size()) + " alpha, " +
                                      std::to_string(table.mach.size()) + " Mach, " +
                                      std::to_string(table.values.size()) + " values",
                                  "a validated airfoil table (airloads::validate_airfoil_table)");
}

double CoefficientLookup::operator()(double alpha, double mach_number) const noexcept {
  if (!std::isfinite(alpha) || std::isnan(mach_number))
    return std::numeric_limits<double>::quiet_NaN();
  const Bracket a = alpha_bracket(alpha_, alpha);
  const Bracket m = mach_bracket(mach_, mach_number);
  const std::size_t n_mach = mach_.nodes().size();
  const double* v0 = values_.data() + a.i0 * n_mach;
  const double* v1 = values_.data() + a.i1 * n_mach;
  const double at_col0 = (1.0 - a.t) * v0[m.i0] + a.t * v1[m.i0];
  const double at_col1 = (1.0 - a.t) * v0[m.i1] + a.t * v1[m.i1];
  return (1.0 - m.t) * at_col0 + m.t * at_col1;
}

AirfoilLookup::AirfoilLookup(const airloads::AirfoilTable& table) : name_(table.name) {
  const std::vector<double> alphas_merged =
      sorted_union({&table.cl.alpha_deg, &table.cd.alpha_deg, &table.cm.alpha_deg});
  const std::vector<double> machs_merged =
      sorted_union({&table.cl.mach, &table.cd.mach, &table.cm.mach});
  std::vector<double> alpha_nodes = uniform_refinement(alphas_merged, max_uniform_nodes);
  // Mach gets what the entry budget leaves (alpha first: its bracket has the wrap as well).
  const std::size_t mach_budget = std::min(
      max_uniform_nodes, max_uniform_entries / std::max<std::size_t>(alpha_nodes.size(), 1));
  std::vector<double> mach_nodes = uniform_refinement(machs_merged, mach_budget);
  if (alpha_nodes.size() * mach_nodes.size() > max_uniform_entries) {
    alpha_nodes = alphas_merged;
    mach_nodes = uniform_refinement(machs_merged, max_uniform_entries / alpha_nodes.size());
  }
  alpha_ = NodeGrid(std::move(alpha_nodes));
  mach_ = NodeGrid(std::move(mach_nodes));
  const CoefficientLookup cl(table.cl);
  const CoefficientLookup cd(table.cd);
  const CoefficientLookup cm(table.cm);
  const std::vector<double>& alphas = alpha_.nodes();
  const std::vector<double>& machs = mach_.nodes();
  values_.reserve(alphas.size() * machs.size());
  for (const double a : alphas) {
    for (const double m : machs)
      values_.push_back({cl(a, m), cd(a, m), cm(a, m)});
  }
}

AirfoilLookups make_airfoil_lookups(
    const std::map<std::string, std::shared_ptr<const airloads::AirfoilTable>>& tables) {
  AirfoilLookups out;
  for (const auto& [id, table] : tables) {
    if (table == nullptr)
      throw ComprehensiveInputError("", "/airfoils/" + id, "no table", "an airfoil table");
    out.emplace(id, std::make_unique<const AirfoilLookup>(*table));
  }
  return out;
}

}  // namespace rotorcouple::comprehensive
