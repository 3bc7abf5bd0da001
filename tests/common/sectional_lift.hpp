#pragma once
// The sectional lift coefficient of a coupled run as the Caradonna-Tung report states it (NASA
// TM-81232 Table 17: cl on the local dynamic pressure 1/2 rho (Omega r)^2 c): the psi-mean of
// M^2 c_n divided by (M_tip r/R)^2, linearly interpolated between exchange-grid stations.
#include <cmath>
#include <limits>

#include "airloads/airload_map.hpp"

namespace rotorcouple::test {

// NaN outside the grid's stations.
inline double psi_mean_section_cl(const airloads::AirloadMap& map, double tip_mach, double r_R) {
  const airloads::DiskGrid& g = map.grid;
  auto at = [&](std::size_t i) {
    return map.M2cn.row(static_cast<Eigen::Index>(i)).mean() / std::pow(tip_mach * g.r_R(i), 2);
  };
  for (std::size_t i = 0; i + 1 < g.n_r(); ++i) {
    if (g.r_R(i) <= r_R && r_R <= g.r_R(i + 1)) {
      const double t = (r_R - g.r_R(i)) / (g.r_R(i + 1) - g.r_R(i));
      return (1.0 - t) * at(i) + t * at(i + 1);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rotorcouple::test
