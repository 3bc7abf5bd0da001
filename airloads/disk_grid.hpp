#pragma once
// The (r, ψ) exchange grid on which every module hands over disk quantities: airload maps
// (M²c_n, M²c_c, M²c_m), inflow maps λ(r, ψ), section pitch and flap maps. docs/maps.md.
//
// Radial stations r_R = r/R are strictly increasing in (0, 1]; the first and last station bound
// the loaded span (normally root cutout and tip). Azimuths are uniform and periodic:
// ψ_k = 2πk/N_psi, k = 0 .. N_psi-1, with ψ = 0 aft and ψ growing in the direction of rotation
// (DESIGN.md §3). A grid never changes silently: operations on two maps require equal grids
// (require_same_grid) and only resample() moves data from one grid to another.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rotorcouple::airloads {

class DiskGrid {
 public:
  // Tolerance on r_R for approx_equal(): stations that agree to 1e-12 are the same station (a
  // grid written with round-trip precision and read back compares exactly; 1e-12 forgives a
  // grid rebuilt by a different arithmetic path, e.g. cosine spacing on another machine).
  static constexpr double default_tolerance = 1e-12;

  // An empty grid (no stations, no azimuths): the state of a default-constructed map. Every
  // operation that needs data rejects it.
  DiskGrid() = default;
  // Throws AirloadsInputError unless n_r >= 2, r_R strictly increasing and finite in (0, 1],
  // and n_psi >= 1.
  DiskGrid(Eigen::ArrayXd r_R, std::size_t n_psi);
  DiskGrid(const std::vector<double>& r_R, std::size_t n_psi);

  // n_r stations equally spaced from root_r_R to tip_r_R (both included).
  static DiskGrid uniform(double root_r_R, double tip_r_R, std::size_t n_r, std::size_t n_psi);
  // n_r stations r_i = root + (tip - root)(1 - cos(π i/(n_r - 1)))/2: clustered at root and tip,
  // where the loading changes fastest (tip-loss region, root vortex).
  static DiskGrid cosine(double root_r_R, double tip_r_R, std::size_t n_r, std::size_t n_psi);

  const Eigen::ArrayXd& r_R() const noexcept { return r_R_; }
  double r_R(std::size_t i) const { return r_R_(static_cast<Eigen::Index>(i)); }
  std::size_t n_r() const noexcept { return static_cast<std::size_t>(r_R_.size()); }
  std::size_t n_psi() const noexcept { return n_psi_; }
  std::size_t size() const noexcept { return n_r() * n_psi_; }
  bool empty() const noexcept { return n_psi_ == 0; }
  double root_r_R() const { return r_R_(0); }
  double tip_r_R() const { return r_R_(r_R_.size() - 1); }

  double dpsi_rad() const;              // 2π/N_psi
  double psi_rad(std::size_t k) const;  // 2πk/N_psi
  Eigen::ArrayXd psi_rad() const;       // all N_psi azimuths
  double psi_deg(std::size_t k) const;  // 360k/N_psi, for files

  // Same N_psi, same n_r and |r_i - r'_i| <= tolerance for every station.
  bool approx_equal(const DiskGrid& other, double tolerance = default_tolerance) const;
  // Exact equality (bitwise-equal stations).
  friend bool operator==(const DiskGrid& a, const DiskGrid& b);

  // "3 stations r_R in [0.2, 1], 4 azimuths": for error messages.
  std::string describe() const;

  // The first problem in a list of stations, or nothing if it makes a valid grid. Readers use it
  // to point at the offending entry in their own terms (line/column or JSON pointer).
  struct StationProblem {
    std::size_t index = 0;  // offending entry (for a count problem: the count)
    std::string value;      // what was found
    std::string expected;   // what would be accepted
  };
  static std::optional<StationProblem> find_station_problem(const Eigen::ArrayXd& r_R);

 private:
  Eigen::ArrayXd r_R_;
  std::size_t n_psi_ = 0;
};

// Throws AirloadsInputError naming `operation` unless a.approx_equal(b) and neither is empty.
// Maps on different grids are never combined implicitly: resample one of them first.
void require_same_grid(const DiskGrid& a, const DiskGrid& b, std::string_view operation);
// Throws AirloadsInputError naming `operation` if the grid is empty.
void require_nonempty(const DiskGrid& grid, std::string_view operation);

}  // namespace rotorcouple::airloads
