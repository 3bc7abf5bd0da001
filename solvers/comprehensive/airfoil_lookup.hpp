#pragma once
// Constant-time evaluation of an airfoil table for the blade-element hot loop. It returns what
// airloads::AirfoilTable::coefficients returns (same bilinear interpolant, same periodic wrapping
// in alpha and the same Mach clamping, airloads/airfoil_table.cpp) to rounding, but
//  * evaluates cl, cd and cm on ONE merged grid: the union of the three coefficients' alpha nodes
//    by the union of their Mach nodes, each coefficient sampled there from its own interpolant.
//    A bilinear interpolant is bilinear on every sub-cell of its cells, so re-interpolating the
//    samples bilinearly on the finer grid gives the same function (C81 tables give cl, cd and cm
//    their own grids: two bracket searches instead of six);
//  * refines that grid to a uniform one where the nodes allow it exactly: when every node lies on
//    a common step from the first (C81 tables are tabulated in whole or half degrees and in Mach
//    steps of 0.05 or 0.1), the grid of that step holds every original node, the same sub-cell
//    argument makes the interpolant unchanged, and the bracket is one multiplication and a
//    truncation (NodeGrid::uniform). The refinement stops at max_uniform_nodes per axis and
//    max_uniform_entries in all; a table whose nodes have no such step keeps its merged grid with
//    a uniform bin index over it (one comparison after the look-up).
// The loop evaluates the tables N_b x elements x 4 stages x N_psi times per revolution.
// tests/comprehensive/test_blade_elements.cpp checks the agreement on random points and at every
// node, for a table on a uniform refinement and for one without a common step.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "airloads/airfoil_table.hpp"

namespace rotorcouple::comprehensive {

// x mod 360 in [0, 360), exactly as airloads/airfoil_table.cpp wraps alpha (deg).
inline double wrap_full_turn_deg(double x) noexcept {
  double r = std::fmod(x, 360.0);
  if (r < 0.0) r += 360.0;
  if (r >= 360.0) r -= 360.0;
  return r;
}

// Bracketing of a sorted node list: nodes on a uniform step (an O(1) index), otherwise a uniform
// bin index over the nodes.
class NodeGrid {
 public:
  NodeGrid() = default;
  explicit NodeGrid(std::vector<double> nodes);
  const std::vector<double>& nodes() const noexcept { return nodes_; }
  double inverse_width(std::size_t i) const noexcept { return inverse_width_[i]; }
  const double* inverse_widths() const noexcept { return inverse_width_.data(); }
  // The bin index of lower(): u = (x - origin) inverse_bin_width, clamped to [0, last_bin].
  double origin() const noexcept { return origin_; }
  double inverse_bin_width() const noexcept { return inverse_bin_width_; }
  std::size_t last_bin() const noexcept { return last_bin_; }
  // Whether the nodes are equally spaced (to 1e-9 of the step).
  bool uniform() const noexcept { return uniform_; }
  // i with nodes[i] <= x < nodes[i+1] (i = n - 2 at x = nodes.back()); x inside the grid. On a
  // uniform grid a node x may land in the cell below it (t = 1 instead of t = 0 in the next one):
  // the same interpolated value to rounding.
  std::size_t lower(double x) const noexcept {
    const double u = (x - origin_) * inverse_bin_width_;
    const std::size_t j = u <= 0.0 ? 0 : std::min(static_cast<std::size_t>(u), last_bin_);
    if (uniform_) return j;
    std::size_t i = bin_lower_[j];
    // Same bracket as std::upper_bound over nodes[1 .. n-2]: nodes[i] <= x < nodes[i+1]. The
    // loops run at most once unless a table has more nodes per bin than max_bins allows.
    while (i + 2 < nodes_.size() && nodes_[i + 1] <= x)
      ++i;
    while (i > 0 && nodes_[i] > x)
      --i;
    return i;
  }

 private:
  std::vector<double> nodes_;
  std::vector<std::uint32_t> bin_lower_;  // index of the last node <= the bin's start
  std::vector<double> inverse_width_;     // 1/(nodes[i+1] - nodes[i])
  double origin_ = 0.0;
  double inverse_bin_width_ = 0.0;
  std::size_t last_bin_ = 0;  // uniform: the last cell, n - 2
  bool uniform_ = false;
};

// Bracket [i0, i1] of a look-up and the weight t of node i1.
struct Bracket {
  std::size_t i0 = 0, i1 = 0;
  double t = 0.0;
};

// Bracket of alpha (deg) on nodes that wrap periodically over a full turn, exactly as
// airloads/airfoil_table.cpp: outside [first, last] alpha is moved by whole turns into
// [first, first + 360); beyond `last` the segment from `last` to first + 360 closes the turn.
inline Bracket alpha_bracket(const NodeGrid& grid, double alpha_deg) noexcept {
  const std::vector<double>& nodes = grid.nodes();
  const double first = nodes.front();
  const double last = nodes.back();
  double a = alpha_deg;
  if (a < first || a > last) a = first + wrap_full_turn_deg(a - first);
  if (a <= last) {
    const std::size_t i = grid.lower(a);
    return {i, i + 1, (a - nodes[i]) * grid.inverse_width(i)};
  }
  return {nodes.size() - 1, 0, (a - last) / (first + 360.0 - last)};
}

// Bracket of a Mach number, clamped to the nodes (a single node: constant in Mach).
inline Bracket mach_bracket(const NodeGrid& grid, double mach) noexcept {
  const std::vector<double>& nodes = grid.nodes();
  if (nodes.size() < 2) return {};
  const double m = std::clamp(mach, nodes.front(), nodes.back());
  const std::size_t i = grid.lower(m);
  return {i, i + 1, (m - nodes[i]) * grid.inverse_width(i)};
}

// The nodes x_0 + k h, k = 0..K, of the largest step h = (smallest spacing)/j, j = 1..64, on which
// every node lies (to 1e-9 h), with the given nodes kept bit for bit where they fall; the nodes
// unchanged if there is none with at most max_nodes nodes.
std::vector<double> uniform_refinement(const std::vector<double>& nodes, std::size_t max_nodes);

// One coefficient c(alpha, M) of a table on its own grid.
class CoefficientLookup {
 public:
  explicit CoefficientLookup(const airloads::CoefficientTable& table);
  double operator()(double alpha_deg, double mach) const noexcept;

 private:
  NodeGrid alpha_;
  NodeGrid mach_;
  std::vector<double> values_;  // row-major alpha x Mach, as in CoefficientTable
};

class AirfoilLookup {
 public:
  static constexpr std::size_t max_uniform_nodes = 4096;     // per axis
  static constexpr std::size_t max_uniform_entries = 65536;  // alpha x Mach (1.5 MB)

  explicit AirfoilLookup(const airloads::AirfoilTable& table);
  // Inline: the blade-element loop calls it for every element and stage.
  airloads::AirfoilCoefficients coefficients(double alpha_rad, double mach) const noexcept {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(alpha_rad) || std::isnan(mach)) return {nan, nan, nan};
    const Bracket a = alpha_bracket(alpha_, alpha_rad * (180.0 / std::numbers::pi));
    const Bracket m = mach_bracket(mach_, mach);
    const std::size_t n_mach = mach_.nodes().size();
    const std::size_t k00 = a.i0 * n_mach + m.i0, k01 = a.i0 * n_mach + m.i1;
    const std::size_t k10 = a.i1 * n_mach + m.i0, k11 = a.i1 * n_mach + m.i1;
    const auto blend = [&](const std::vector<double>& v) {
      const double at_col0 = (1.0 - a.t) * v[k00] + a.t * v[k10];
      const double at_col1 = (1.0 - a.t) * v[k01] + a.t * v[k11];
      return (1.0 - m.t) * at_col0 + m.t * at_col1;
    };
    return {blend(cl_), blend(cd_), blend(cm_)};
  }
  // The same at n points (alpha_rad[i], mach[i]) into cl, cd, cm, value for value (the same
  // arithmetic). On a grid uniform in alpha and Mach (every C81 table here), with every alpha
  // inside the table's range and every argument finite, in one loop with the grids' fields
  // held in registers; otherwise, point by point.
  void coefficients(std::size_t n, const double* __restrict alpha_rad,
                    const double* __restrict mach, double* __restrict cl, double* __restrict cd,
                    double* __restrict cm) const noexcept;
  const std::string& name() const noexcept { return name_; }
  // Whether the look-up grid is uniform in alpha and in Mach (the O(1) bracket).
  bool uniform_alpha() const noexcept { return alpha_.uniform(); }
  bool uniform_mach() const noexcept { return mach_.uniform(); }
  std::size_t grid_size() const noexcept { return cl_.size(); }

 private:
  std::string name_;
  NodeGrid alpha_;  // merged alpha nodes (deg), refined
  NodeGrid mach_;   // merged Mach nodes, refined
  // cl, cd, cm at the nodes, each row-major alpha x Mach (one array per coefficient: a look-up
  // reads each coefficient's four corners from its own array).
  std::vector<double> cl_, cd_, cm_;
};

// Lookups for every table of a rotor's airfoil set, keyed by airfoil id (stable addresses).
using AirfoilLookups = std::map<std::string, std::unique_ptr<const AirfoilLookup>>;
AirfoilLookups make_airfoil_lookups(
    const std::map<std::string, std::shared_ptr<const airloads::AirfoilTable>>& tables);

}  // namespace rotorcouple::comprehensive
