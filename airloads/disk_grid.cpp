#include "airloads/disk_grid.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <utility>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

namespace {

Eigen::ArrayXd to_array(const std::vector<double>& values) {
  Eigen::ArrayXd out(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    out(static_cast<Eigen::Index>(i)) = values[i];
  return out;
}

void check_span(double root_r_R, double tip_r_R, std::size_t n_r, const char* factory) {
  if (!(std::isfinite(root_r_R) && std::isfinite(tip_r_R) && root_r_R > 0.0 && root_r_R < tip_r_R &&
        tip_r_R <= 1.0))
    throw AirloadsInputError("", std::string(factory) + ": root_r_R, tip_r_R",
                             round_trip_text(root_r_R) + ", " + round_trip_text(tip_r_R),
                             "0 < root_r_R < tip_r_R <= 1");
  if (n_r < 2)
    throw AirloadsInputError("", std::string(factory) + ": n_r", std::to_string(n_r),
                             "at least 2 radial stations");
}
}  // namespace

std::optional<DiskGrid::StationProblem> DiskGrid::find_station_problem(const Eigen::ArrayXd& r_R) {
  const auto n = static_cast<std::size_t>(r_R.size());
  if (n < 2)
    return StationProblem{n, std::to_string(n) + " radial stations",
                          "at least 2 radial stations (first and last bound the loaded span)"};
  for (std::size_t i = 0; i < n; ++i) {
    const double r = r_R(static_cast<Eigen::Index>(i));
    if (!std::isfinite(r) || r <= 0.0 || r > 1.0)
      return StationProblem{i, round_trip_text(r), "a radial station r/R in (0, 1]"};
    if (i > 0 && !(r > r_R(static_cast<Eigen::Index>(i) - 1)))
      return StationProblem{i, round_trip_text(r),
                            "a station greater than the previous one (" +
                                round_trip_text(r_R(static_cast<Eigen::Index>(i) - 1)) +
                                "): strictly increasing"};
  }
  return std::nullopt;
}

DiskGrid::DiskGrid(Eigen::ArrayXd r_R, std::size_t n_psi) : r_R_(std::move(r_R)), n_psi_(n_psi) {
  if (const auto problem = find_station_problem(r_R_))
    throw AirloadsInputError("", "r_R[" + std::to_string(problem->index) + "]", problem->value,
                             problem->expected);
  if (n_psi_ < 1)
    throw AirloadsInputError("", "n_psi", std::to_string(n_psi_), "at least 1 azimuth");
}

DiskGrid::DiskGrid(const std::vector<double>& r_R, std::size_t n_psi)
    : DiskGrid(to_array(r_R), n_psi) {}

DiskGrid DiskGrid::uniform(double root_r_R, double tip_r_R, std::size_t n_r, std::size_t n_psi) {
  check_span(root_r_R, tip_r_R, n_r, "DiskGrid::uniform");
  Eigen::ArrayXd r = Eigen::ArrayXd::LinSpaced(static_cast<Eigen::Index>(n_r), root_r_R, tip_r_R);
  r(0) = root_r_R;  // the ends are the given values exactly, whatever the rounding
  r(r.size() - 1) = tip_r_R;
  return DiskGrid(std::move(r), n_psi);
}

DiskGrid DiskGrid::cosine(double root_r_R, double tip_r_R, std::size_t n_r, std::size_t n_psi) {
  check_span(root_r_R, tip_r_R, n_r, "DiskGrid::cosine");
  Eigen::ArrayXd r(static_cast<Eigen::Index>(n_r));
  const double span = tip_r_R - root_r_R;
  for (std::size_t i = 0; i < n_r; ++i) {
    const double angle = std::numbers::pi * static_cast<double>(i) / static_cast<double>(n_r - 1);
    r(static_cast<Eigen::Index>(i)) = root_r_R + span * 0.5 * (1.0 - std::cos(angle));
  }
  r(0) = root_r_R;
  r(r.size() - 1) = tip_r_R;
  return DiskGrid(std::move(r), n_psi);
}

double DiskGrid::dpsi_rad() const {
  require_nonempty(*this, "DiskGrid::dpsi_rad");
  return 2.0 * std::numbers::pi / static_cast<double>(n_psi_);
}

double DiskGrid::psi_rad(std::size_t k) const {
  require_nonempty(*this, "DiskGrid::psi_rad");
  return 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n_psi_);
}

Eigen::ArrayXd DiskGrid::psi_rad() const {
  Eigen::ArrayXd psi(static_cast<Eigen::Index>(n_psi_));
  for (std::size_t k = 0; k < n_psi_; ++k)
    psi(static_cast<Eigen::Index>(k)) = psi_rad(k);
  return psi;
}

double DiskGrid::psi_deg(std::size_t k) const {
  require_nonempty(*this, "DiskGrid::psi_deg");
  return 360.0 * static_cast<double>(k) / static_cast<double>(n_psi_);
}

bool DiskGrid::approx_equal(const DiskGrid& other, double tolerance) const {
  if (n_psi_ != other.n_psi_ || r_R_.size() != other.r_R_.size()) return false;
  return r_R_.size() == 0 || ((r_R_ - other.r_R_).abs() <= tolerance).all();
}

bool operator==(const DiskGrid& a, const DiskGrid& b) {
  return a.n_psi_ == b.n_psi_ && a.r_R_.size() == b.r_R_.size() && (a.r_R_ == b.r_R_).all();
}

std::string DiskGrid::describe() const {
  if (empty()) return "an empty grid";
  return std::to_string(n_r()) + " stations r_R in [" + round_trip_text(root_r_R()) + ", " +
         round_trip_text(tip_r_R()) + "], " + std::to_string(n_psi_) + " azimuths";
}

void require_same_grid(const DiskGrid& a, const DiskGrid& b, std::string_view operation) {
  require_nonempty(a, operation);
  require_nonempty(b, operation);
  if (!a.approx_equal(b))
    throw AirloadsInputError("", std::string(operation), "a map on " + b.describe(),
                             "a map on the same grid as the other operand (" + a.describe() +
                                 "); resample() one of them first");
}

void require_nonempty(const DiskGrid& grid, std::string_view operation) {
  if (grid.empty())
    throw AirloadsInputError("", std::string(operation), "an empty grid",
                             "a map on a grid with at least 2 stations and 1 azimuth");
}

}  // namespace rotorcouple::airloads
