#include "airloads/airfoil_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {
namespace {

constexpr double full_turn_deg = 360.0;

// Lower grid index i and weight t in [0, 1] of x between grid[i] and grid[i + 1], for
// grid.front() <= x <= grid.back() and grid.size() >= 2. At a node t is exactly 0 or 1, so the
// interpolation below reproduces the tabulated value bit for bit.
struct Bracket {
  std::size_t lower = 0;
  double weight = 0.0;
};

Bracket bracket_inside(const std::vector<double>& grid, double x) {
  const auto upper = std::upper_bound(grid.begin() + 1, grid.end() - 1, x);
  const std::size_t i = static_cast<std::size_t>(upper - grid.begin()) - 1;
  return {i, (x - grid[i]) / (grid[i + 1] - grid[i])};
}

// x mod 360 in [0, 360). fmod keeps the sign of x; the second correction catches the rounding of
// a tiny negative remainder up to exactly 360.
double wrap_turn(double x) {
  double r = std::fmod(x, full_turn_deg);
  if (r < 0.0) r += full_turn_deg;
  if (r >= full_turn_deg) r -= full_turn_deg;
  return r;
}

std::string pointer(std::string_view coefficient, std::string_view member) {
  return "/" + std::string(coefficient) + "/" + std::string(member);
}

std::string pointer(std::string_view coefficient, std::string_view member, std::size_t index) {
  return pointer(coefficient, member) + "/" + std::to_string(index);
}

void validate_grid(const std::vector<double>& grid, std::string_view coefficient,
                   std::string_view member, const std::string& source, double lower_bound,
                   std::string_view what, std::string_view admissible) {
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double x = grid[i];
    if (!std::isfinite(x) || x < lower_bound) {
      throw AirloadsInputError(source, pointer(coefficient, member, i), round_trip_text(x),
                               std::string(admissible));
    }
    if (i > 0 && !(x > grid[i - 1])) {
      throw AirloadsInputError(source, pointer(coefficient, member, i), round_trip_text(x),
                               std::string(what) + " greater than the previous one (" +
                                   round_trip_text(grid[i - 1]) +
                                   "): the grid must increase strictly");
    }
  }
}

}  // namespace

double CoefficientTable::evaluate(double alpha, double mach_number) const {
  const std::size_t n_alpha = alpha_deg.size();
  const std::size_t n_mach = mach.size();
  if (n_alpha < 2 || n_mach < 1 || values.size() != n_alpha * n_mach) {
    throw std::invalid_argument(
        "CoefficientTable::evaluate: inconsistent table (" + std::to_string(n_alpha) +
        " alpha values, " + std::to_string(n_mach) + " Mach numbers, " +
        std::to_string(values.size()) + " values); validate_coefficient_table rejects it");
  }
  if (!std::isfinite(alpha) || std::isnan(mach_number)) {
    return std::numeric_limits<double>::quiet_NaN();
  }

  // Angle of attack: periodic with period 360 deg. Inside the tabulated range the value is used
  // as given, so that a table tabulating both -180 and +180 returns each row at its own angle.
  const double first = alpha_deg.front();
  const double last = alpha_deg.back();
  std::size_t row0 = 0;
  std::size_t row1 = 0;
  double t = 0.0;
  double a = alpha;
  if (a < first || a > last) a = first + wrap_turn(a - first);
  if (a <= last) {
    const Bracket b = bracket_inside(alpha_deg, a);
    row0 = b.lower;
    row1 = b.lower + 1;
    t = b.weight;
  } else {
    // Seam between the last row and the first row shifted by one turn. Its width
    // first + 360 - last is > 0 here because a < first + 360.
    row0 = n_alpha - 1;
    row1 = 0;
    t = (a - last) / (first + full_turn_deg - last);
  }

  // Mach number: clamped to the tabulated range (no extrapolation of compressibility effects).
  std::size_t col0 = 0;
  std::size_t col1 = 0;
  double u = 0.0;
  if (n_mach > 1) {
    const double m = std::clamp(mach_number, mach.front(), mach.back());
    const Bracket b = bracket_inside(mach, m);
    col0 = b.lower;
    col1 = b.lower + 1;
    u = b.weight;
  }

  // Bilinear interpolation written as weighted sums (not a + t (b - a)), so that t = 1 or u = 1
  // returns the far node exactly.
  const double* v0 = values.data() + row0 * n_mach;
  const double* v1 = values.data() + row1 * n_mach;
  const double at_col0 = (1.0 - t) * v0[col0] + t * v1[col0];
  const double at_col1 = (1.0 - t) * v0[col1] + t * v1[col1];
  return (1.0 - u) * at_col0 + u * at_col1;
}

AirfoilCoefficients AirfoilTable::coefficients(double alpha_rad, double mach) const {
  const double alpha = alpha_rad * (180.0 / std::numbers::pi);
  return {cl.evaluate(alpha, mach), cd.evaluate(alpha, mach), cm.evaluate(alpha, mach)};
}

void validate_coefficient_table(const CoefficientTable& table, std::string_view coefficient,
                                const std::string& source) {
  if (table.alpha_deg.size() < 2) {
    throw AirloadsInputError(source, pointer(coefficient, "alpha_deg"),
                             std::to_string(table.alpha_deg.size()) + " angles of attack",
                             "at least 2 angles of attack");
  }
  if (table.mach.empty()) {
    throw AirloadsInputError(source, pointer(coefficient, "mach"), "no Mach numbers",
                             "at least 1 Mach number");
  }
  validate_grid(table.alpha_deg, coefficient, "alpha_deg", source,
                -std::numeric_limits<double>::infinity(), "angle of attack (deg)",
                "a finite angle of attack (deg)");
  const double span = table.alpha_deg.back() - table.alpha_deg.front();
  if (span > full_turn_deg) {
    throw AirloadsInputError(source, pointer(coefficient, "alpha_deg"),
                             "alpha from " + round_trip_text(table.alpha_deg.front()) + " to " +
                                 round_trip_text(table.alpha_deg.back()) + " deg",
                             "a range of at most 360 deg (the table is periodic in alpha)");
  }
  validate_grid(table.mach, coefficient, "mach", source, 0.0, "Mach number",
                "a finite Mach number >= 0");
  const std::size_t expected = table.alpha_deg.size() * table.mach.size();
  if (table.values.size() != expected) {
    throw AirloadsInputError(
        source, pointer(coefficient, "values"), std::to_string(table.values.size()) + " values",
        std::to_string(expected) + " values (" + std::to_string(table.alpha_deg.size()) +
            " alpha x " + std::to_string(table.mach.size()) + " Mach)");
  }
  for (std::size_t k = 0; k < table.values.size(); ++k) {
    if (!std::isfinite(table.values[k])) {
      throw AirloadsInputError(source, pointer(coefficient, "values", k),
                               round_trip_text(table.values[k]), "a finite coefficient value");
    }
  }
}

void validate_airfoil_table(const AirfoilTable& table, const std::string& source) {
  validate_coefficient_table(table.cl, "cl", source);
  validate_coefficient_table(table.cd, "cd", source);
  validate_coefficient_table(table.cm, "cm", source);
}

}  // namespace rotorcouple::airloads
