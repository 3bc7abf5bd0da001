#include "airloads/disk_tip_treatment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

DiskTipModel DiskTipTreatment::model_from_name(std::string_view name) {
  if (name == "lift-factor") return DiskTipModel::lift_factor;
  if (name == "prandtl-inflow") return DiskTipModel::prandtl_inflow;
  if (name == "edge-corrected") return DiskTipModel::edge_corrected;
  throw AirloadsInputError("", "model", std::string(name),
                           "\"lift-factor\", \"prandtl-inflow\" or \"edge-corrected\"");
}

double DiskTipTreatment::edge_response(double r_R, double tip_r_R) const noexcept {
  if (model != DiskTipModel::edge_corrected) return 1.0;
  const double d = tip_r_R - r_R;
  return 1.0 / (1.0 + std::exp(-(d - edge_half_width_R) / edge_transition_R));
}

std::string_view to_string(DiskTipModel model) noexcept {
  switch (model) {
    case DiskTipModel::lift_factor:
      return "lift-factor";
    case DiskTipModel::prandtl_inflow:
      return "prandtl-inflow";
    case DiskTipModel::edge_corrected:
      return "edge-corrected";
  }
  return "lift-factor";
}

double momentum_induced_velocity(double load_Pa, double density_kg_m3, double in_plane_wind_m_s,
                                 double climb_wind_m_s) noexcept {
  if (load_Pa == 0.0) return 0.0;
  // A negative load is the mirror image of a positive one in a mirrored climb velocity.
  const double sign = load_Pa > 0.0 ? 1.0 : -1.0;
  const double p = std::fabs(load_Pa);
  const double vt = in_plane_wind_m_s;
  const double vn = sign * climb_wind_m_s;
  const double hover = std::sqrt(p / (2.0 * density_kg_m3));
  if (vt == 0.0 && vn == 0.0) return sign * hover;
  // f(v) = 2 rho v sqrt(vt^2 + (vn + v)^2) - p has f(0) = -p < 0 and f(hover + |vn|) >= 0
  // (then |vn + v| >= hover), so [0, hover + |vn|] brackets a root. Newton from the hover value,
  // falling back to bisection whenever a step leaves the bracket.
  double lo = 0.0, hi = hover + std::fabs(vn);
  double v = std::min(hover, hi);
  for (int n = 0; n < 60; ++n) {
    const double s = std::sqrt(vt * vt + (vn + v) * (vn + v));
    const double f = 2.0 * density_kg_m3 * v * s - p;
    if (f < 0.0)
      lo = v;
    else
      hi = v;
    const double df = 2.0 * density_kg_m3 * (s + (s > 0.0 ? v * (vn + v) / s : 0.0));
    double next = df > 0.0 ? v - f / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - v) <= 1e-12 * (hover + std::fabs(vn) + vt)) return sign * next;
    v = next;
  }
  return sign * v;
}

}  // namespace rotorcouple::airloads
