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
  cl_.reserve(alphas.size() * machs.size());
  cd_.reserve(cl_.capacity());
  cm_.reserve(cl_.capacity());
  for (const double a : alphas) {
    for (const double m : machs) {
      cl_.push_back(cl(a, m));
      cd_.push_back(cd(a, m));
      cm_.push_back(cm(a, m));
    }
  }
}

void AirfoilLookup::coefficients(std::size_t n, const double* __restrict alpha_rad,
                                 const double* __restrict mach, double* __restrict cl,
                                 double* __restrict cd, double* __restrict cm) const noexcept {
  const std::vector<double>& alphas = alpha_.nodes();
  const std::vector<double>& machs = mach_.nodes();
  constexpr double deg_per_rad = 180.0 / std::numbers::pi;
  bool batch = alpha_.uniform() && mach_.uniform() && machs.size() >= 2;
  for (std::size_t i = 0; i < n && batch; ++i) {
    const double a = alpha_rad[i] * deg_per_rad;
    batch = std::isfinite(alpha_rad[i]) && !std::isnan(mach[i]) && a >= alphas.front() &&
            a <= alphas.back();
  }
  if (!batch) {
    for (std::size_t i = 0; i < n; ++i) {
      const airloads::AirfoilCoefficients c = coefficients(alpha_rad[i], mach[i]);
      cl[i] = c.cl;
      cd[i] = c.cd;
      cm[i] = c.cm;
    }
    return;
  }
  // NodeGrid::lower, alpha_bracket, mach_bracket and the blend of coefficients(alpha, mach) on
  // uniform grids, with the grids' fields in locals, which the point look-up reloads for every
  // element (3-5 % of a revolution, docs/comprehensive.md §9). The table's pointers are not
  // restrict on purpose: with them GCC vectorises this loop with AVX-512 gathers (-fopt-info-vec),
  // which was 2-3 % slower per revolution than scalar loads on the AMD EPYC measured.
  const double* const a_nodes = alphas.data();
  const double* const a_inverse = alpha_.inverse_widths();
  const double a_origin = alpha_.origin(), a_scale = alpha_.inverse_bin_width();
  const auto a_last = static_cast<double>(alpha_.last_bin());
  const double* const m_nodes = machs.data();
  const double* const m_inverse = mach_.inverse_widths();
  const double m_origin = mach_.origin(), m_scale = mach_.inverse_bin_width();
  const auto m_last = static_cast<double>(mach_.last_bin());
  const double m_low = machs.front(), m_high = machs.back();
  const std::size_t n_mach = machs.size();
  const double* const vl = cl_.data();
  const double* const vd = cd_.data();
  const double* const vm = cm_.data();
  for (std::size_t i = 0; i < n; ++i) {
    // The cell of lower(): u = (x - origin)/h clamped to [0, last] before the conversion, the
    // same cell as the size_t clamp after it.
    const double x = alpha_rad[i] * deg_per_rad;
    const double ux = (x - a_origin) * a_scale;
    const auto ia = static_cast<std::size_t>(std::min(std::max(ux, 0.0), a_last));
    const double ta = (x - a_nodes[ia]) * a_inverse[ia];
    const double y = std::clamp(mach[i], m_low, m_high);
    const double uy = (y - m_origin) * m_scale;
    const auto im = static_cast<std::size_t>(std::min(std::max(uy, 0.0), m_last));
    const double tm = (y - m_nodes[im]) * m_inverse[im];
    const std::size_t k00 = ia * n_mach + im, k01 = k00 + 1;
    const std::size_t k10 = k00 + n_mach, k11 = k10 + 1;
    cl[i] = (1.0 - tm) * ((1.0 - ta) * vl[k00] + ta * vl[k10]) +
            tm * ((1.0 - ta) * vl[k01] + ta * vl[k11]);
    cd[i] = (1.0 - tm) * ((1.0 - ta) * vd[k00] + ta * vd[k10]) +
            tm * ((1.0 - ta) * vd[k01] + ta * vd[k11]);
    cm[i] = (1.0 - tm) * ((1.0 - ta) * vm[k00] + ta * vm[k10]) +
            tm * ((1.0 - ta) * vm[k01] + ta * vm[k11]);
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
