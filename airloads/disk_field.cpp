#include "airloads/disk_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "airloads/input_error.hpp"

namespace rotorcouple::airloads {

namespace {

// Radial part of a stencil: segment [i0, i0 + 1] and the weight of its outer station.
struct RadialStencil {
  Eigen::Index i0 = 0;
  double weight1 = 0.0;
};

RadialStencil radial_stencil(const Eigen::ArrayXd& r, double r_R, RadialExtrapolation radial) {
  const Eigen::Index n = r.size();
  Eigen::Index i0 = 0;
  if (r_R >= r(n - 1)) {
    i0 = n - 2;
  } else if (r_R > r(0)) {
    const double* upper = std::upper_bound(r.data(), r.data() + n, r_R);
    i0 = static_cast<Eigen::Index>(upper - r.data()) - 1;
  }
  double t = (r_R - r(i0)) / (r(i0 + 1) - r(i0));
  if (radial == RadialExtrapolation::clamp) t = std::clamp(t, 0.0, 1.0);
  return {i0, t};
}

// Azimuth ψ in units of Δψ, wrapped into [0, N).
double azimuth_position(double psi_rad, std::size_t n_psi) {
  const double n = static_cast<double>(n_psi);
  double x = std::fmod(psi_rad / (2.0 * std::numbers::pi) * n, n);
  if (x < 0.0) x += n;
  if (x >= n) x -= n;  // -tiny + n rounds to n
  return x;
}

void require_finite_point(double r_R, double psi_rad, std::string_view operation) {
  if (!std::isfinite(r_R) || !std::isfinite(psi_rad))
    throw AirloadsInputError("", std::string(operation) + ": (r_R, psi_rad)",
                             "(" + round_trip_text(r_R) + ", " + round_trip_text(psi_rad) + ")",
                             "finite coordinates");
}

// cos(mψ_k), sin(mψ_k) for m = 0..max_order, k = 0..N-1; the angle index m k is reduced mod N
// first so that high orders keep full accuracy.
struct TrigTable {
  Eigen::ArrayXXd cos_table;  // N × (M + 1)
  Eigen::ArrayXXd sin_table;
};
TrigTable trig_table(std::size_t n_psi, int max_order) {
  TrigTable t;
  const auto n = static_cast<Eigen::Index>(n_psi);
  t.cos_table.resize(n, max_order + 1);
  t.sin_table.resize(n, max_order + 1);
  for (int m = 0; m <= max_order; ++m)
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto index = (static_cast<std::size_t>(m) * static_cast<std::size_t>(k)) % n_psi;
      const double angle =
          2.0 * std::numbers::pi * static_cast<double>(index) / static_cast<double>(n_psi);
      t.cos_table(k, m) = std::cos(angle);
      t.sin_table(k, m) = std::sin(angle);
    }
  return t;
}
}  // namespace

void require_shape(const DiskGrid& grid, const Eigen::ArrayXXd& values, std::string_view field) {
  require_nonempty(grid, field);
  if (values.rows() != static_cast<Eigen::Index>(grid.n_r()) ||
      values.cols() != static_cast<Eigen::Index>(grid.n_psi()))
    throw AirloadsInputError(
        "", std::string(field),
        "an array of " + std::to_string(values.rows()) + " × " + std::to_string(values.cols()),
        std::to_string(grid.n_r()) + " × " + std::to_string(grid.n_psi()) +
            " (stations × azimuths) to match " + grid.describe());
}

void require_finite(const Eigen::ArrayXXd& values, std::string_view field) {
  for (Eigen::Index k = 0; k < values.cols(); ++k)
    for (Eigen::Index i = 0; i < values.rows(); ++i)
      if (!std::isfinite(values(i, k)))
        throw AirloadsInputError(
            "", std::string(field) + "(" + std::to_string(i) + ", " + std::to_string(k) + ")",
            round_trip_text(values(i, k)), "a finite number");
}

Eigen::ArrayXd span_weights(const DiskGrid& grid) {
  require_nonempty(grid, "span_weights");
  const Eigen::ArrayXd& r = grid.r_R();
  Eigen::ArrayXd w = Eigen::ArrayXd::Zero(r.size());
  for (Eigen::Index j = 0; j + 1 < r.size(); ++j) {
    const double h = r(j + 1) - r(j);
    w(j) += 0.5 * h;
    w(j + 1) += 0.5 * h;
  }
  return w;
}

Eigen::ArrayXd moment_weights(const DiskGrid& grid) {
  require_nonempty(grid, "moment_weights");
  const Eigen::ArrayXd& r = grid.r_R();
  Eigen::ArrayXd w = Eigen::ArrayXd::Zero(r.size());
  for (Eigen::Index j = 0; j + 1 < r.size(); ++j) {
    // ∫_a^b r [f_a (b - r) + f_b (r - a)]/h dr, exact (a quadratic integrand).
    const double a = r(j), b = r(j + 1), h = b - a;
    w(j) += h / 6.0 * (2.0 * a + b);
    w(j + 1) += h / 6.0 * (a + 2.0 * b);
  }
  return w;
}

double annulus_area(const DiskGrid& grid) {
  require_nonempty(grid, "annulus_area");
  return std::numbers::pi * (grid.tip_r_R() * grid.tip_r_R() - grid.root_r_R() * grid.root_r_R());
}

double disk_integral(const DiskGrid& grid, const Eigen::ArrayXXd& values) {
  require_shape(grid, values, "disk_integral");
  return grid.dpsi_rad() * (moment_weights(grid).matrix().transpose() * values.matrix()).sum();
}

double l2_norm(const DiskGrid& grid, const Eigen::ArrayXXd& values) {
  require_shape(grid, values, "l2_norm");
  return std::sqrt(grid.dpsi_rad() *
                   (moment_weights(grid).matrix().transpose() * values.square().matrix()).sum());
}

double rms(const DiskGrid& grid, const Eigen::ArrayXXd& values) {
  return l2_norm(grid, values) / std::sqrt(annulus_area(grid));
}

double max_abs(const DiskGrid& grid, const Eigen::ArrayXXd& values) {
  require_shape(grid, values, "max_abs");
  return values.abs().maxCoeff();
}

Eigen::ArrayXXd sqrt_area_weights(const DiskGrid& grid) {
  const Eigen::ArrayXd w = (grid.dpsi_rad() * moment_weights(grid)).sqrt();
  return w.replicate(1, static_cast<Eigen::Index>(grid.n_psi()));
}

BilinearStencil bilinear_stencil(const DiskGrid& grid, double r_R, double psi_rad,
                                 RadialExtrapolation radial) {
  require_nonempty(grid, "bilinear_stencil");
  require_finite_point(r_R, psi_rad, "bilinear_stencil");
  const RadialStencil rs = radial_stencil(grid.r_R(), r_R, radial);
  const double x = azimuth_position(psi_rad, grid.n_psi());
  const auto n = static_cast<Eigen::Index>(grid.n_psi());
  const auto k0 = std::min(static_cast<Eigen::Index>(std::floor(x)), n - 1);
  BilinearStencil s;
  s.i0 = rs.i0;
  s.i1 = rs.i0 + 1;
  s.radial_weight1 = rs.weight1;
  s.k0 = k0;
  s.k1 = (k0 + 1) % n;
  s.azimuth_weight1 = x - static_cast<double>(k0);
  return s;
}

double interpolate(const DiskGrid& grid, const Eigen::ArrayXXd& values, double r_R, double psi_rad,
                   RadialExtrapolation radial) {
  require_shape(grid, values, "interpolate");
  return bilinear_stencil(grid, r_R, psi_rad, radial).apply(values);
}

Eigen::ArrayXXd resample(const DiskGrid& from, const Eigen::ArrayXXd& values, const DiskGrid& to,
                         const ResampleOptions& options) {
  require_shape(from, values, "resample");
  require_nonempty(to, "resample: target grid");
  const auto n_from = static_cast<Eigen::Index>(from.n_psi());
  const auto n_to = static_cast<Eigen::Index>(to.n_psi());

  // Radially first, at the source azimuths (radial and azimuthal interpolation commute).
  Eigen::ArrayXXd radial(to.r_R().size(), n_from);
  for (Eigen::Index i = 0; i < to.r_R().size(); ++i) {
    const RadialStencil rs = radial_stencil(from.r_R(), to.r_R()(i), options.radial);
    radial.row(i) = (1.0 - rs.weight1) * values.row(rs.i0) + rs.weight1 * values.row(rs.i0 + 1);
  }

  Eigen::ArrayXXd out(to.r_R().size(), n_to);
  if (options.azimuth == AzimuthalInterpolation::linear) {
    // Target azimuth k' sits at k' N_from/N_to source intervals: exact integer arithmetic, so
    // coincident azimuths copy their values unchanged.
    for (Eigen::Index k = 0; k < n_to; ++k) {
      const Eigen::Index position = k * n_from;
      const Eigen::Index k0 = position / n_to;
      const double w1 = static_cast<double>(position % n_to) / static_cast<double>(n_to);
      const Eigen::Index k1 = (k0 + 1) % n_from;
      out.col(k) = (1.0 - w1) * radial.col(k0) + w1 * radial.col(k1);
    }
    return out;
  }
  // Trigonometric interpolation through all source azimuths.
  const FourierCoefficients h = periodic_fourier(radial, static_cast<int>(from.n_psi() / 2));
  for (Eigen::Index k = 0; k < n_to; ++k) {
    out.col(k) = h.cosine.col(0);
    for (Eigen::Index m = 1; m < h.cosine.cols(); ++m) {
      const double angle =
          2.0 * std::numbers::pi * static_cast<double>((m * k) % n_to) / static_cast<double>(n_to);
      out.col(k) += h.cosine.col(m) * std::cos(angle) + h.sine.col(m) * std::sin(angle);
    }
  }
  return out;
}

double AzimuthalHarmonics::value(Eigen::Index station, double psi_rad) const {
  double sum = cosine(station, 0);
  for (Eigen::Index m = 1; m < cosine.cols(); ++m) {
    const double angle = static_cast<double>(m) * psi_rad;
    sum += cosine(station, m) * std::cos(angle) + sine(station, m) * std::sin(angle);
  }
  return sum;
}

FourierCoefficients periodic_fourier(const Eigen::ArrayXXd& samples, int max_order) {
  const auto n_psi = static_cast<std::size_t>(samples.cols());
  if (n_psi == 0 || max_order < 0 || static_cast<std::size_t>(max_order) > n_psi / 2)
    throw AirloadsInputError("", "azimuthal harmonics: max_order", std::to_string(max_order),
                             "an order in [0, N_psi/2] = [0, " + std::to_string(n_psi / 2) +
                                 "] for " + std::to_string(n_psi) + " azimuths");
  const TrigTable t = trig_table(n_psi, max_order);
  const double n = static_cast<double>(n_psi);
  FourierCoefficients c;
  // (rows × N) · (N × (M + 1)): one matrix product per table.
  c.cosine = (samples.matrix() * t.cos_table.matrix()).array() * (2.0 / n);
  c.sine = (samples.matrix() * t.sin_table.matrix()).array() * (2.0 / n);
  c.cosine.col(0) *= 0.5;
  c.sine.col(0).setZero();
  if (n_psi % 2 == 0 && static_cast<std::size_t>(max_order) == n_psi / 2) {
    c.cosine.col(max_order) *= 0.5;  // cos(N/2 ψ_k) = (-1)^k: weight 1/N like the mean
    c.sine.col(max_order).setZero();
  }
  return c;
}

AzimuthalHarmonics azimuthal_harmonics(const DiskGrid& grid, const Eigen::ArrayXXd& values,
                                       int max_order) {
  require_shape(grid, values, "azimuthal_harmonics");
  FourierCoefficients c = periodic_fourier(values, max_order);
  return AzimuthalHarmonics{grid.r_R(), std::move(c.cosine), std::move(c.sine)};
}

}  // namespace rotorcouple::airloads
