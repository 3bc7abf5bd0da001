#pragma once
// Rotor states for the finite-volume actuator-disk tests: a rectangular rotor on a uniform
// exchange grid, zero blade motion (pitch = collective + twist), a linear airfoil, and flux
// integrals of the wake.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "airloads/rotor_disk.hpp"
#include "solvers/fv/actuator_disk_flow.hpp"
#include "tests/common/disk_test_support.hpp"

namespace rotorcouple::fv::test {

using namespace rotorcouple::test;  // rotor, airfoil, states: tests/common

// Wake of a hover disk through the horizontal plane z (the disk at z = 0, thrust up, wake down):
// volume flux Q = int w dA and momentum flux M = int w^2 dA over the cells where the downwash
// exceeds 5 % of `reference_m_s` (the far-field entrainment is excluded). The momentum-weighted
// velocity w_e = M / Q and the equivalent top-hat radius r_e = sqrt(Q / (pi w_e)) reproduce a
// top-hat jet exactly (Rankine-Froude wake: w_e = 2 v_h, r_e = R/sqrt 2).
struct WakeSection {
  double velocity_m_s = 0.0;
  double radius_m = 0.0;
  double volume_flux_m3_s = 0.0;
};
inline WakeSection wake_section(const fv::ActuatorDiskFlow& flow, double z_m,
                                double reference_m_s) {
  const fv::Grid& grid = flow.grid();
  const int k = grid.axes[2].locate(z_m);
  double q = 0.0, m = 0.0;
  for (int j = 0; j < grid.n(1); ++j) {
    for (int i = 0; i < grid.n(0); ++i) {
      const double down = -flow.solver().cell_velocity(i, j, k)(2);
      if (down > 0.05 * reference_m_s) {
        const double area = grid.axes[0].width(i) * grid.axes[1].width(j);
        q += down * area;
        m += down * down * area;
      }
    }
  }
  WakeSection s;
  s.volume_flux_m3_s = q;
  s.velocity_m_s = q > 0.0 ? m / q : 0.0;
  s.radius_m = s.velocity_m_s > 0.0 ? std::sqrt(q / (std::numbers::pi * s.velocity_m_s)) : 0.0;
  return s;
}

// Azimuthal mean of the downwash -w on rings about the z axis in the plane z (velocity_at
// interpolation, n_psi samples per ring), integrated to the volume flux Q(r) = int_0^r 2 pi r' w
// dr' on n_r rings out to r_max.
struct FluxProfile {
  std::vector<double> radius_m;  // ring edges, radius_m[0] = 0
  std::vector<double> flux_m3_s;
};
inline FluxProfile flux_profile(const fv::ActuatorDiskFlow& flow, double z_m, double r_max_m,
                                int n_r = 200, int n_psi = 128) {
  FluxProfile p;
  p.radius_m.assign(static_cast<std::size_t>(n_r) + 1, 0.0);
  p.flux_m3_s.assign(static_cast<std::size_t>(n_r) + 1, 0.0);
  const double dr = r_max_m / n_r;
  for (int i = 0; i < n_r; ++i) {
    const double r = (i + 0.5) * dr;
    double mean = 0.0;
    for (int k = 0; k < n_psi; ++k) {
      const double psi = 2.0 * std::numbers::pi * (k + 0.5) / n_psi;
      mean -= flow.velocity_m_s(Eigen::Vector3d(r * std::cos(psi), r * std::sin(psi), z_m))(2);
    }
    mean /= n_psi;
    const auto n = static_cast<std::size_t>(i);
    p.radius_m[n + 1] = (i + 1) * dr;
    p.flux_m3_s[n + 1] = p.flux_m3_s[n] + 2.0 * std::numbers::pi * r * mean * dr;
  }
  return p;
}

// The slipstream of a hover disk of radius R (disk at z = 0, wake down) as the stream tube that
// carries the disk's volume flux Q_d = int_{r<R} w dA at z = 0: its radius r_s(z) where
// Q(r_s) = Q_d and its mean velocity Q_d / (pi r_s^2). This is the wake boundary of momentum
// theory (Leishman, "Principles of Helicopter Aerodynamics", 2nd ed., §2.3.1: the slipstream is
// the stream tube through the disk edge), and stays defined when viscosity smears the profile.
struct StreamTube {
  double disk_flux_m3_s = 0.0;
  double radius_m = 0.0;
  double mean_velocity_m_s = 0.0;
};
inline StreamTube stream_tube(const fv::ActuatorDiskFlow& flow, double radius_m, double z_m) {
  StreamTube t;
  t.disk_flux_m3_s = flux_profile(flow, 0.0, radius_m).flux_m3_s.back();
  const FluxProfile p = flux_profile(flow, z_m, 1.5 * radius_m, 300);
  for (std::size_t i = 1; i < p.flux_m3_s.size(); ++i) {
    if (p.flux_m3_s[i] >= t.disk_flux_m3_s) {
      const double f =
          (t.disk_flux_m3_s - p.flux_m3_s[i - 1]) / (p.flux_m3_s[i] - p.flux_m3_s[i - 1]);
      t.radius_m = p.radius_m[i - 1] + f * (p.radius_m[i] - p.radius_m[i - 1]);
      break;
    }
  }
  if (t.radius_m > 0.0)
    t.mean_velocity_m_s = t.disk_flux_m3_s / (std::numbers::pi * t.radius_m * t.radius_m);
  return t;
}

}  // namespace rotorcouple::fv::test
