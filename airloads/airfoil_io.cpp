#include "airloads/airfoil_io.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "airloads/airfoil_csv.hpp"
#include "airloads/c81.hpp"
#include "airloads/input_error.hpp"
#include "airloads/text_scan.hpp"

namespace rotorcouple::airloads {
namespace {

CoefficientGridSummary grid_summary(const CoefficientTable& table) {
  return {table.alpha_deg.size(), table.alpha_deg.front(), table.alpha_deg.back(), table.mach};
}

std::string grid_line(std::string_view coefficient, const CoefficientGridSummary& grid) {
  // Appended piece by piece: "literal" + std::string trips a GCC 12 -Wrestrict false positive.
  std::string line = "  ";
  line += coefficient;
  line += "  " + std::to_string(grid.alpha_count) + " angles of attack from " +
          round_trip_text(grid.alpha_min_deg) + " to " + round_trip_text(grid.alpha_max_deg) +
          " deg; " + std::to_string(grid.mach.size()) +
          (grid.mach.size() == 1 ? " Mach number:" : " Mach numbers:");
  for (const double mach : grid.mach) {
    line += ' ';
    line += round_trip_text(mach);
  }
  line += '\n';
  return line;
}

nlohmann::json grid_json(const CoefficientGridSummary& grid) {
  return {{"alpha_count", grid.alpha_count},
          {"alpha_min_deg", grid.alpha_min_deg},
          {"alpha_max_deg", grid.alpha_max_deg},
          {"mach", grid.mach}};
}

}  // namespace

AirfoilTable load_airfoil_table(const std::filesystem::path& path) {
  const std::string extension = ascii_lowercase(path.extension().string());
  if (extension == ".c81") return read_c81(path);
  if (extension == ".csv") return read_airfoil_csv(path);
  throw AirloadsInputError(path.string(), "",
                           "file extension \"" + path.extension().string() + "\"",
                           "an airfoil table ending in .c81 (C81 format) or .csv (CSV table, "
                           "docs/airfoil-tables.md)");
}

AirfoilTableSummary summarize_airfoil_table(const AirfoilTable& table) {
  AirfoilTableSummary s;
  s.name = table.name;
  s.cl = grid_summary(table.cl);
  s.cd = grid_summary(table.cd);
  s.cm = grid_summary(table.cm);

  // Lift figures from the tabulated points at the lowest Mach number (column 0), so that they are
  // the table's own numbers, not artefacts of interpolation.
  const CoefficientTable& cl = table.cl;
  const std::vector<double>& alpha = cl.alpha_deg;
  const std::size_t n = alpha.size();
  s.cl_mach = cl.mach.front();
  const auto first_nonnegative = std::lower_bound(alpha.begin(), alpha.end(), 0.0);
  std::size_t peak = 0;
  std::size_t start = 0;
  if (first_nonnegative != alpha.end()) {
    // Stall peak: climb from alpha >= 0 while cl does not decrease.
    start = static_cast<std::size_t>(first_nonnegative - alpha.begin());
    peak = start;
    while (peak + 1 < n && cl.at(peak + 1, 0) >= cl.at(peak, 0))
      ++peak;
  } else {
    for (std::size_t i = 1; i < n; ++i) {
      if (cl.at(i, 0) > cl.at(peak, 0)) peak = i;
    }
    start = peak;
  }
  s.cl_max = cl.at(peak, 0);
  std::size_t first_at_max = start;
  while (cl.at(first_at_max, 0) != s.cl_max)
    ++first_at_max;  // the start of a flat top
  s.alpha_cl_max_deg = alpha[first_at_max];

  // Lift-curve slope: secant across alpha = 0 between its nearest tabulated neighbours.
  const auto first_positive = std::upper_bound(alpha.begin(), alpha.end(), 0.0);
  if (first_nonnegative != alpha.begin() && first_positive != alpha.end()) {
    const std::size_t low = static_cast<std::size_t>(first_nonnegative - alpha.begin()) - 1;
    const std::size_t high = static_cast<std::size_t>(first_positive - alpha.begin());
    s.slope_alpha_low_deg = alpha[low];
    s.slope_alpha_high_deg = alpha[high];
    const double per_deg = (cl.at(high, 0) - cl.at(low, 0)) / (alpha[high] - alpha[low]);
    s.lift_slope_per_rad = per_deg * (180.0 / std::numbers::pi);
  }

  s.cd_mach = table.cd.mach.front();
  s.cd0 = table.cd.evaluate(0.0, s.cd_mach);
  return s;
}

std::string airfoil_table_summary(const AirfoilTableSummary& s) {
  std::string text =
      "airfoil " + (s.name.empty() ? std::string("(no name)") : "\"" + s.name + "\"") + "\n";
  text += grid_line("CL", s.cl);
  text += grid_line("CD", s.cd);
  text += grid_line("CM", s.cm);
  text += "  at Mach " + round_trip_text(s.cl_mach) + ": cl_max " + round_trip_text(s.cl_max) +
          " at alpha " + round_trip_text(s.alpha_cl_max_deg) + " deg; lift-curve slope ";
  if (s.lift_slope_per_rad) {
    const double per_rad = *s.lift_slope_per_rad;
    text += significant_text(per_rad, 4) + " per rad (" +
            significant_text(per_rad * std::numbers::pi / 180.0, 4) + " per deg, alpha " +
            round_trip_text(s.slope_alpha_low_deg) + " to " +
            round_trip_text(s.slope_alpha_high_deg) + " deg)\n";
  } else {
    text += "unknown (the table does not extend to both sides of alpha = 0)\n";
  }
  text += "  at Mach " + round_trip_text(s.cd_mach) + ": cd0 " + significant_text(s.cd0, 6) +
          " (cd at alpha = 0)\n";
  return text;
}

std::string airfoil_table_summary(const AirfoilTable& table) {
  return airfoil_table_summary(summarize_airfoil_table(table));
}

void to_json(nlohmann::json& json, const AirfoilTableSummary& s) {
  json = nlohmann::json{{"name", s.name},
                        {"cl", grid_json(s.cl)},
                        {"cd", grid_json(s.cd)},
                        {"cm", grid_json(s.cm)},
                        {"cl_mach", s.cl_mach},
                        {"cl_max", s.cl_max},
                        {"alpha_cl_max_deg", s.alpha_cl_max_deg},
                        {"cd_mach", s.cd_mach},
                        {"cd0", s.cd0}};
  if (s.lift_slope_per_rad) {
    json["lift_slope_per_rad"] = *s.lift_slope_per_rad;
    json["lift_slope_per_deg"] = *s.lift_slope_per_rad * std::numbers::pi / 180.0;
    json["slope_alpha_deg"] = {s.slope_alpha_low_deg, s.slope_alpha_high_deg};
  } else {
    json["lift_slope_per_rad"] = nullptr;
    json["lift_slope_per_deg"] = nullptr;
    json["slope_alpha_deg"] = nullptr;
  }
}

}  // namespace rotorcouple::airloads
