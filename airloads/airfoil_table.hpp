#pragma once
// 2-D airfoil section coefficients tabulated in angle of attack and Mach number.
// Readers/writers: airloads/c81.hpp (C81 fixed-width format), airloads/airfoil_csv.hpp,
// airloads/airfoil_io.hpp (choose by extension). Formats and interpolation rules:
// docs/airfoil-tables.md.

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace rotorcouple::airloads {

struct AirfoilCoefficients {
  double cl = 0.0;  // lift coefficient
  double cd = 0.0;  // drag coefficient
  double cm = 0.0;  // pitching-moment coefficient about the quarter chord, positive nose-up
};

// One coefficient c(alpha, M) on a rectangular grid. alpha_deg strictly increasing, normally
// spanning -180..180 deg; mach strictly increasing. values is row-major: values[i*mach.size()+j]
// is the value at alpha_deg[i], mach[j].
struct CoefficientTable {
  std::vector<double> alpha_deg;
  std::vector<double> mach;
  std::vector<double> values;

  double at(std::size_t alpha_index, std::size_t mach_index) const {
    return values[alpha_index * mach.size() + mach_index];
  }
  // Bilinear interpolation. alpha is wrapped into [-180, 180) (periodic); outside the tabulated
  // alpha range after wrapping, the table is interpolated across the ±180° seam. Mach is clamped
  // to [mach.front(), mach.back()] (documented in docs/airfoil-tables.md).
  //
  // Precisely: an alpha inside [alpha_deg.front(), alpha_deg.back()] is used as given; any other
  // alpha is shifted by a multiple of 360 deg into [alpha_deg.front(), alpha_deg.front() + 360).
  // A shifted alpha beyond alpha_deg.back() lies in the seam and is interpolated linearly between
  // the last row and the first row (taken at alpha_deg.front() + 360). Grid nodes are reproduced
  // exactly. A NaN or infinite alpha, or a NaN Mach number, gives NaN.
  // Precondition: the table passes validate_coefficient_table (throws std::invalid_argument if
  // the sizes are inconsistent, so a malformed table cannot read out of bounds).
  double evaluate(double alpha_deg, double mach) const;

  bool operator==(const CoefficientTable&) const = default;
};

// The member names of AirfoilTable's three tables in order (cl, cd, cm): the keys that the
// readers' error messages and the CSV format use.
inline constexpr std::array<std::string_view, 3> coefficient_keys = {"cl", "cd", "cm"};

class AirfoilTable {
 public:
  std::string name;
  CoefficientTable cl;
  CoefficientTable cd;
  CoefficientTable cm;

  // alpha in radians (any value; periodic), Mach number >= 0.
  AirfoilCoefficients coefficients(double alpha_rad, double mach) const;

  bool operator==(const AirfoilTable&) const = default;
};

// Checks that a table is well-formed and throws AirloadsInputError otherwise, naming `source`
// (the file the table came from, or a description) and the offending entry as a JSON pointer
// such as "/cd/alpha_deg/4". Rules (docs/airfoil-tables.md):
// - at least 2 alpha values and at least 1 Mach number; values.size() == alpha × Mach count;
// - alpha_deg finite and strictly increasing, spanning at most 360 deg;
// - mach finite, >= 0 and strictly increasing;
// - every value finite.
// `coefficient` is the pointer prefix used in messages ("cl", "cd" or "cm").
void validate_coefficient_table(const CoefficientTable& table, std::string_view coefficient,
                                const std::string& source);
// validate_coefficient_table for cl, cd and cm.
void validate_airfoil_table(const AirfoilTable& table, const std::string& source);

}  // namespace rotorcouple::airloads
