#include "solvers/lbm/actuator_line.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::lbm {
namespace {

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

Vec3 minus(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

std::string where(std::size_t n) {
  return "actuator point " + std::to_string(n);
}

void require_positive(double value, const std::string& location, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw LbmInputError("", location, number_for_message(value),
                        std::string("a finite ") + what + " > 0 (cells)");
}

// The element's chord, thickness and span axes must be an orthonormal frame: the anisotropic
// kernel and the curve-embedded distance are measured in it.
void require_frame(const ActuatorPoint& p, std::size_t n) {
  const Vec3* axes[3] = {&p.chord_axis, &p.thickness_axis, &p.span_axis};
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) {
      const double expected = a == b ? 1.0 : 0.0;
      if (std::abs(dot(*axes[a], *axes[b]) - expected) > 1e-6)
        throw LbmInputError(
            "", where(n) + " axes",
            "chord/thickness/span axes with a.b = " + number_for_message(dot(*axes[a], *axes[b])),
            "an orthonormal frame (unit axes, mutually perpendicular, to 1e-6)");
    }
}

// Half-extent of the kernel's support along each lattice axis (cells).
Vec3 support_half_extent(const ActuatorPoint& p, const ProjectionKernel& k) {
  const double c = ProjectionKernel::cutoff;
  switch (k.type) {
    case ProjectionKernelType::isotropic_gaussian:
      return {c * k.width, c * k.width, c * k.width};
    case ProjectionKernelType::curve_embedded: {
      // A cylinder of radius c ε and length Δb along the span axis.
      Vec3 h{};
      for (int a = 0; a < 3; ++a) {
        const double s = std::abs(p.span_axis[static_cast<std::size_t>(a)]);
        h[static_cast<std::size_t>(a)] =
            0.5 * p.span_width * s + c * k.width * std::sqrt(std::max(0.0, 1.0 - s * s));
      }
      return h;
    }
    case ProjectionKernelType::anisotropic_gaussian: {
      // The bounding box of the ellipsoid with semi-axes c ε_c, c ε_t, c ε_r.
      Vec3 h{};
      for (std::size_t a = 0; a < 3; ++a) {
        const double ec = k.chord_width * p.chord_axis[a];
        const double et = k.thickness_width * p.thickness_axis[a];
        const double er = k.span_width * p.span_axis[a];
        h[a] = c * std::sqrt(ec * ec + et * et + er * er);
      }
      return h;
    }
  }
  return {};
}

// The kernel's shape at offset d from the element (unnormalised: the discrete normalisation
// fixes the scale); 0 outside the support.
double kernel_shape(const ActuatorPoint& p, const ProjectionKernel& k, const Vec3& d) {
  const double c2 = ProjectionKernel::cutoff * ProjectionKernel::cutoff;
  switch (k.type) {
    case ProjectionKernelType::isotropic_gaussian: {
      const double q = dot(d, d) / (k.width * k.width);
      return q < c2 ? std::exp(-q) : 0.0;
    }
    case ProjectionKernelType::curve_embedded: {
      // Half-open span interval [-Δb/2, Δb/2): on a straight line of abutting elements every
      // cell falls in exactly one of them.
      const double s = dot(d, p.span_axis);
      if (s < -0.5 * p.span_width || s >= 0.5 * p.span_width) return 0.0;
      const double q = (dot(d, d) - s * s) / (k.width * k.width);  // (p_N / ε)²
      return q < c2 ? std::exp(-q) : 0.0;
    }
    case ProjectionKernelType::anisotropic_gaussian: {
      const double xc = dot(d, p.chord_axis) / k.chord_width;
      const double xt = dot(d, p.thickness_axis) / k.thickness_width;
      const double xr = dot(d, p.span_axis) / k.span_width;
      const double q = xc * xc + xt * xt + xr * xr;
      return q < c2 ? std::exp(-q) : 0.0;
    }
  }
  return 0.0;
}

// The Gaussian kernels' exponent as a quadratic form q(d) = dᵀ M d (M = I/ε² isotropic,
// Σ e_a e_aᵀ / ε_a² anisotropic): the support is q < cutoff².
struct Quadric {
  double m[3][3];
  // Clips [i0, i1] to the cells of row (j, k) inside the support around `centre`; false if none.
  bool row_interval(const Vec3& centre, int j, int k, int& i0, int& i1) const {
    const double dy = j - centre[1], dz = k - centre[2];
    const double b = m[0][1] * dy + m[0][2] * dz;
    const double c = m[1][1] * dy * dy + 2.0 * m[1][2] * dy * dz + m[2][2] * dz * dz -
                     ProjectionKernel::cutoff * ProjectionKernel::cutoff;
    const double disc = b * b - m[0][0] * c;
    if (!(disc > 0.0)) return false;
    const double root = std::sqrt(disc);
    // One cell of slack either side: kernel_shape makes the exact decision.
    i0 = std::max(i0, static_cast<int>(std::floor(centre[0] + (-b - root) / m[0][0])) - 1);
    i1 = std::min(i1, static_cast<int>(std::ceil(centre[0] + (-b + root) / m[0][0])) + 1);
    return i0 <= i1;
  }
};

std::optional<Quadric> gaussian_quadric(const ActuatorPoint& p, const ProjectionKernel& k) {
  Quadric q{};
  switch (k.type) {
    case ProjectionKernelType::isotropic_gaussian:
      for (int a = 0; a < 3; ++a)
        q.m[a][a] = 1.0 / (k.width * k.width);
      return q;
    case ProjectionKernelType::anisotropic_gaussian: {
      const std::array<std::pair<const Vec3*, double>, 3> axes{
          {{&p.chord_axis, k.chord_width},
           {&p.thickness_axis, k.thickness_width},
           {&p.span_axis, k.span_width}}};
      for (const auto& [e, width] : axes)
        for (std::size_t a = 0; a < 3; ++a)
          for (std::size_t b = 0; b < 3; ++b)
            q.m[a][b] += (*e)[a] * (*e)[b] / (width * width);
      return q;
    }
    case ProjectionKernelType::curve_embedded:
      return std::nullopt;  // a slab along the span: the bounding box is visited
  }
  return std::nullopt;
}

void validate_kernel(const ProjectionKernel& k) {
  if (k.type == ProjectionKernelType::anisotropic_gaussian) {
    require_positive(k.chord_width, "actuator kernel chord_width", "kernel width");
    require_positive(k.thickness_width, "actuator kernel thickness_width", "kernel width");
    require_positive(k.span_width, "actuator kernel span_width", "kernel width");
  } else {
    require_positive(k.width, "actuator kernel width", "kernel width");
  }
}

}  // namespace

std::string_view to_string(ProjectionKernelType type) {
  switch (type) {
    case ProjectionKernelType::isotropic_gaussian:
      return "isotropic-gaussian";
    case ProjectionKernelType::curve_embedded:
      return "curve-embedded";
    case ProjectionKernelType::anisotropic_gaussian:
      return "anisotropic-gaussian";
  }
  return "?";
}

std::string_view to_string(VelocitySampling sampling) {
  switch (sampling) {
    case VelocitySampling::point:
      return "point";
    case VelocitySampling::kernel:
      return "kernel";
    case VelocitySampling::chord_disk:
      return "chord-disk";
  }
  return "?";
}

std::span<const CellIndex> KernelStencil::cells_of(std::size_t n) const {
  return std::span<const CellIndex>(cells).subspan(offsets[n], offsets[n + 1] - offsets[n]);
}

std::span<const double> KernelStencil::weights_of(std::size_t n) const {
  return std::span<const double>(weights).subspan(offsets[n], offsets[n + 1] - offsets[n]);
}

namespace {

// Fills distinct_cells and slots through a dense slot table over the supports' bounding box
// (the rotor disks and a kernel's reach: a few ten thousand cells), linear in the entries.
void index_distinct_cells(KernelStencil& s) {
  s.distinct_cells.clear();
  s.slots.assign(s.cells.size(), 0);
  if (s.cells.empty()) return;
  CellIndex lo = s.cells.front(), hi = s.cells.front();
  for (const CellIndex& c : s.cells)
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  const std::size_t nx = static_cast<std::size_t>(hi[0] - lo[0] + 1);
  const std::size_t ny = static_cast<std::size_t>(hi[1] - lo[1] + 1);
  const std::size_t nz = static_cast<std::size_t>(hi[2] - lo[2] + 1);
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t>& table = s.slot_table;
  table.assign(nx * ny * nz, none);
  auto at = [&](const CellIndex& c) {
    return (static_cast<std::size_t>(c[2] - lo[2]) * ny + static_cast<std::size_t>(c[1] - lo[1])) *
               nx +
           static_cast<std::size_t>(c[0] - lo[0]);
  };
  for (const CellIndex& c : s.cells)
    table[at(c)] = 0;
  // Numbered in x-fastest order, the lattice's storage order: the solver's populations are then
  // gathered in increasing address order.
  std::uint32_t next = 0;
  for (std::size_t z = 0; z < nz; ++z)
    for (std::size_t y = 0; y < ny; ++y)
      for (std::size_t x = 0; x < nx; ++x) {
        std::uint32_t& slot = table[(z * ny + y) * nx + x];
        if (slot == none) continue;
        slot = next++;
        s.distinct_cells.push_back({lo[0] + static_cast<int>(x), lo[1] + static_cast<int>(y),
                                    lo[2] + static_cast<int>(z)});
      }
  for (std::size_t m = 0; m < s.cells.size(); ++m)
    s.slots[m] = table[at(s.cells[m])];
}

}  // namespace

KernelStencil build_kernel_stencil(std::span<const ActuatorPoint> points,
                                   const ProjectionKernel& kernel, const GridSize& size) {
  KernelStencil s;
  rebuild_kernel_stencil(points, kernel, size, s);
  return s;
}

void rebuild_kernel_stencil(std::span<const ActuatorPoint> points, const ProjectionKernel& kernel,
                            const GridSize& size, KernelStencil& s, int threads) {
  validate_kernel(kernel);
  for (std::size_t n = 0; n < points.size(); ++n) {
    require_frame(points[n], n);
    require_positive(points[n].span_width, where(n) + " span_width", "span width");
    require_positive(points[n].chord, where(n) + " chord", "chord");
  }
  // Each element's support on its own (in parallel: nothing in the loop throws), then joined.
  const std::size_t count = points.size();
  s.element_cells.resize(count);
  s.element_weights.resize(count);
  std::vector<double> sums(count, 0.0);
  const auto elements = static_cast<std::int64_t>(count);
#pragma omp parallel for num_threads(std::max(1, threads)) schedule(dynamic, 4) if (threads > 1)
  for (std::int64_t q = 0; q < elements; ++q) {
    const auto n = static_cast<std::size_t>(q);
    const ActuatorPoint& p = points[n];
    std::vector<CellIndex>& cells = s.element_cells[n];
    std::vector<double>& weights = s.element_weights[n];
    cells.clear();
    weights.clear();
    const Vec3 h = support_half_extent(p, kernel);
    int lo[3], hi[3];
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::max(0, static_cast<int>(std::ceil(p.position[a] - h[a])));
      hi[a] = std::min(size[static_cast<int>(a)] - 1,
                       static_cast<int>(std::floor(p.position[a] + h[a])));
    }
    double sum = 0.0;
    const std::optional<Quadric> quadric = gaussian_quadric(p, kernel);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        int i0 = lo[0], i1 = hi[0];
        // The Gaussians' support is an ellipsoid: only its chord through this row is visited
        // (a third of the bounding box's cells for the default anisotropic kernel).
        if (quadric && !quadric->row_interval(p.position, j, k, i0, i1)) continue;
        for (int i = i0; i <= i1; ++i) {
          const Vec3 d = minus({double(i), double(j), double(k)}, p.position);
          const double w = kernel_shape(p, kernel, d);
          if (w <= 0.0) continue;
          cells.push_back({i, j, k});
          weights.push_back(w);
          sum += w;
        }
      }
    sums[n] = sum;
  }
  s.cells.clear();
  s.weights.clear();
  s.offsets.clear();
  s.offsets.reserve(count + 1);
  s.offsets.push_back(0);
  for (std::size_t n = 0; n < count; ++n) {
    const ActuatorPoint& p = points[n];
    if (!(sums[n] > 0.0))
      throw LbmInputError(
          "", where(n) + " position",
          "(" + number_for_message(p.position[0]) + ", " + number_for_message(p.position[1]) +
              ", " + number_for_message(p.position[2]) + ")",
          "an element whose kernel reaches a cell of the " + std::to_string(size.nx) + " x " +
              std::to_string(size.ny) + " x " + std::to_string(size.nz) + " box" +
              (kernel.type == ProjectionKernelType::curve_embedded
                   ? " (the curve-embedded kernel gives an element only the cells whose span "
                     "coordinate falls in its interval: this one is " +
                         number_for_message(p.span_width) +
                         " cells wide; narrower elements need a Gaussian kernel)"
                   : std::string()));
    s.cells.insert(s.cells.end(), s.element_cells[n].begin(), s.element_cells[n].end());
    // The discrete normalisation: the fluid receives exactly the element's force.
    for (double w : s.element_weights[n])
      s.weights.push_back(w / sums[n]);
    s.offsets.push_back(s.cells.size());
  }
  index_distinct_cells(s);
}

std::vector<CellForce> project_forces(std::span<const ActuatorPoint> points,
                                      const KernelStencil& stencil) {
  if (stencil.points() != points.size())
    throw LbmInputError("", "actuator stencil", std::to_string(stencil.points()) + " elements",
                        "the stencil of the same " + std::to_string(points.size()) + " elements");
  std::vector<CellForce> forces(stencil.distinct_cells.size());
  for (std::size_t d = 0; d < forces.size(); ++d)
    forces[d].cell = stencil.distinct_cells[d];
  for (std::size_t n = 0; n < points.size(); ++n) {
    const Vec3& f = points[n].force;
    for (std::size_t m = stencil.offsets[n]; m < stencil.offsets[n + 1]; ++m) {
      const double w = stencil.weights[m];
      Vec3& to = forces[stencil.slots[m]].force;
      for (std::size_t a = 0; a < 3; ++a)
        to[a] += w * f[a];
    }
  }
  return forces;
}

namespace {

// The velocity of every distinct cell of the stencil, once.
std::vector<Vec3> distinct_velocities(const Solver& solver, const KernelStencil& stencil) {
  std::vector<Vec3> v(stencil.distinct_cells.size());
  const auto n = static_cast<std::int64_t>(v.size());
  // The solver's own thread count (0: the OpenMP default), as its bulk loop uses.
  const int threads = solver.config().threads > 0 ? solver.config().threads : omp_get_max_threads();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1)
  for (std::int64_t d = 0; d < n; ++d) {
    const CellIndex& c = stencil.distinct_cells[static_cast<std::size_t>(d)];
    v[static_cast<std::size_t>(d)] =
        solver.sample({double(c[0]), double(c[1]), double(c[2])}).velocity;
  }
  return v;
}

Vec3 kernel_sample(const KernelStencil& stencil, const std::vector<Vec3>& velocities,
                   std::size_t n) {
  Vec3 u{};
  for (std::size_t m = stencil.offsets[n]; m < stencil.offsets[n + 1]; ++m) {
    const Vec3& v = velocities[stencil.slots[m]];
    for (std::size_t a = 0; a < 3; ++a)
      u[a] += stencil.weights[m] * v[a];
  }
  return u;
}

// Mean over the disk of radius one chord normal to the span axis: equal-area rings (the ring
// midpoints in r², each ring the same weight) and uniform azimuths, the first rotated by half a
// step on every other ring. Symmetric under θ → θ + π, so exact for a linear field.
Vec3 chord_disk_sample(const Solver& solver, const ActuatorPoint& p, const SamplingOptions& o) {
  Vec3 u{};
  const int rings = o.chord_disk_rings, azimuths = o.chord_disk_azimuths;
  const double weight = 1.0 / (rings * azimuths);
  for (int r = 0; r < rings; ++r) {
    const double radius = p.chord * std::sqrt((r + 0.5) / rings);
    for (int t = 0; t < azimuths; ++t) {
      const double theta = 2.0 * std::numbers::pi * (t + 0.5 * (r % 2)) / azimuths;
      const double cc = radius * std::cos(theta), ct = radius * std::sin(theta);
      Vec3 x{};
      for (std::size_t a = 0; a < 3; ++a)
        x[a] = p.position[a] + cc * p.chord_axis[a] + ct * p.thickness_axis[a];
      const Vec3 v = solver.sample(x).velocity;
      for (std::size_t a = 0; a < 3; ++a)
        u[a] += weight * v[a];
    }
  }
  return u;
}

}  // namespace

std::vector<Vec3> sample_velocities(const Solver& solver, std::span<const ActuatorPoint> points,
                                    const KernelStencil& stencil, const SamplingOptions& options) {
  if (options.method == VelocitySampling::kernel && stencil.points() != points.size())
    throw LbmInputError("", "actuator stencil", std::to_string(stencil.points()) + " elements",
                        "the stencil of the same " + std::to_string(points.size()) + " elements");
  if (options.method == VelocitySampling::chord_disk &&
      (options.chord_disk_rings < 1 || options.chord_disk_azimuths < 2 ||
       options.chord_disk_azimuths % 2 != 0))
    throw LbmInputError("", "chord-disk sampling",
                        std::to_string(options.chord_disk_rings) + " rings x " +
                            std::to_string(options.chord_disk_azimuths) + " azimuths",
                        ">= 1 ring and an even number >= 2 of azimuths (the symmetry that makes "
                        "the mean exact for a linear field)");
  const std::vector<Vec3> cell_velocities = options.method == VelocitySampling::kernel
                                                ? distinct_velocities(solver, stencil)
                                                : std::vector<Vec3>();
  std::vector<Vec3> u(points.size());
  const auto count = static_cast<std::int64_t>(points.size());
  for (std::int64_t q = 0; q < count; ++q) {
    const auto n = static_cast<std::size_t>(q);
    switch (options.method) {
      case VelocitySampling::point:
        u[n] = solver.sample(points[n].position).velocity;
        break;
      case VelocitySampling::kernel:
        u[n] = kernel_sample(stencil, cell_velocities, n);
        break;
      case VelocitySampling::chord_disk:
        u[n] = chord_disk_sample(solver, points[n], options);
        break;
    }
  }
  return u;
}

}  // namespace rotorcouple::lbm
