#pragma once
// Actuator lines on the lattice (issue 17, part 1): the force of each blade element spread over
// the cells around it by a kernel, and the flow velocity at the element sampled back. This file
// is the geometry of that exchange: which cells, with which weights. It knows nothing of rotors
// or time stepping; the coupling that moves the lines every step builds on it.
//
// Kernels (ε in cells; docs/actuator-lines.md):
//   isotropic_gaussian    η = exp(-(|x - x0|/ε)²) / (ε³ π^{3/2})            (000 eq 10; Sørensen &
//                         Shen 2002): a sphere around each element, spheres of neighbours overlap.
//   curve_embedded        η = exp(-(p_N/ε)²) / (ε² π Δb)                     (000 eq 11; Schmitz
//                         et al., "actuator curve embedding"): a slab of the line, Δb long;
//                         a cell belongs to the element whose span interval its projection onto
//                         the element's span axis falls in (half-open, so that abutting elements
//                         of a straight line share no cell), at perpendicular distance p_N.
//   anisotropic_gaussian  η = exp(-(x_c/ε_c)² - (x_t/ε_t)² - (x_r/ε_r)²) / (ε_c ε_t ε_r π^{3/2})
//                         in the element's chord/thickness/span frame (001 eq 1; Churchfield et
//                         al. 2017); default ε_c = ε_t = 2Δx, ε_r = Δx as 001 uses.
// Each kernel is cut off where it falls below 1e-6 of its peak (|·|/ε > 3.717) and its discrete
// weights are normalised to sum to exactly one over the cells inside the box, so that the fluid
// receives exactly the line's force however coarse the lattice and wherever the element sits
// relative to the cell centres (the continuous normalisations above fix only the shape).
//
// Velocity sampling at an element:
//   point       trilinear interpolation at the element's position;
//   kernel      Σ w u over the element's projection stencil (001 "Inflow Sampling", Forsythe et
//               al.): the same weights as the force, no tunable parameter;
//   chord_disk  the mean over a disk of radius one chord, centred on the element and normal to
//               its span axis (000 §2.4: averages out the kernel's own induced vortex).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "solvers/lbm/grid.hpp"
#include "solvers/lbm/solver.hpp"

namespace rotorcouple::lbm {

// One blade element of an actuator line, in lattice units (lengths in cells, the force as
// momentum per cell volume and step, as CellForce).
struct ActuatorPoint {
  Vec3 position{};          // the element's force point (quarter chord), lattice coordinates
  Vec3 chord_axis{};        // unit, leading to trailing edge
  Vec3 thickness_axis{};    // unit, normal to chord and span (suction side positive)
  Vec3 span_axis{};         // unit, root to tip
  double span_width = 1.0;  // Δb: the element's extent along the span (cells), > 0
  double chord = 1.0;       // chord (cells), > 0: radius of the chord-disk sampling
  Vec3 force{};             // force of the element on the fluid
};

enum class ProjectionKernelType { isotropic_gaussian, curve_embedded, anisotropic_gaussian };

struct ProjectionKernel {
  ProjectionKernelType type = ProjectionKernelType::anisotropic_gaussian;
  double width = 2.0;            // ε of the isotropic and curve-embedded kernels (cells)
  double chord_width = 2.0;      // ε_c (cells)
  double thickness_width = 2.0;  // ε_t (cells)
  double span_width = 1.0;       // ε_r (cells)
  // Support radius in kernel widths: exp(-3.717²) = 1e-6.
  static constexpr double cutoff = 3.717;
};

// "isotropic-gaussian", "curve-embedded", "anisotropic-gaussian" (case files and messages).
std::string_view to_string(ProjectionKernelType type);

enum class VelocitySampling { point, kernel, chord_disk };
std::string_view to_string(VelocitySampling sampling);

// The projection of every element: the support cells of element n and their weights
// (cells[offsets[n]] ... cells[offsets[n + 1] - 1]), which sum to one for each element.
struct KernelStencil {
  std::vector<CellIndex> cells;
  std::vector<double> weights;
  std::vector<std::size_t> offsets;  // size points + 1
  // The distinct cells of all the supports, and for every entry m its place among them
  // (distinct_cells[slots[m]] == cells[m]). Neighbouring elements share most of their support
  // (an element a third of a cell wide, a support seven cells along the span), so sampling and
  // projection work per distinct cell: the solver sees each cell once.
  std::vector<CellIndex> distinct_cells;
  std::vector<std::uint32_t> slots;
  // Scratch of a rebuild, kept between rebuilds: the indexing's slot table and each element's
  // support before the join.
  std::vector<std::uint32_t> slot_table;
  std::vector<std::vector<CellIndex>> element_cells;
  std::vector<std::vector<double>> element_weights;

  std::size_t points() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const CellIndex> cells_of(std::size_t n) const;
  std::span<const double> weights_of(std::size_t n) const;
};

// Throws LbmInputError for a non-positive kernel width, span width or chord, axes that are not
// an orthonormal frame (to 1e-6), or an element whose support has no cell inside the box.
KernelStencil build_kernel_stencil(std::span<const ActuatorPoint> points,
                                   const ProjectionKernel& kernel, const GridSize& size);
// The same into `stencil`, reusing its storage (a moving line rebuilds it every step), the
// elements' supports computed on `threads` OpenMP threads.
void rebuild_kernel_stencil(std::span<const ActuatorPoint> points, const ProjectionKernel& kernel,
                            const GridSize& size, KernelStencil& stencil, int threads = 1);

// The elements' forces summed on the stencil's distinct cells (one entry per cell, in
// distinct_cells order), ready for Solver::set_forces. Σ over the result = Σ of the elements'
// forces, to rounding.
std::vector<CellForce> project_forces(std::span<const ActuatorPoint> points,
                                      const KernelStencil& stencil);

// The flow velocity at each element (the Guo-consistent velocity of Solver::sample).
// chord_disk_rings × chord_disk_azimuths points on equal-area rings: exact for a velocity field
// linear across the disk; kernel sampling is exact for it to the stencil's centroid offset
// (measured: <= 3.2e-4 cells with ε_r = 1, whose lattice aliasing dominates; 2e-6 with ε = 2).
struct SamplingOptions {
  VelocitySampling method = VelocitySampling::kernel;
  int chord_disk_rings = 4;
  int chord_disk_azimuths = 16;
};
std::vector<Vec3> sample_velocities(const Solver& solver, std::span<const ActuatorPoint> points,
                                    const KernelStencil& stencil,
                                    const SamplingOptions& options = {});

}  // namespace rotorcouple::lbm
