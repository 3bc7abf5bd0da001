#pragma once
// D3Q19 lattice-Boltzmann flow solver (lattice units throughout: Delta x = Delta t = rho_0 = 1).
//
// Scheme (docs/lbm.md): regularized BGK collision with a Smagorinsky subgrid model and Guo
// forcing (collision.hpp); in-place "AA pattern" streaming (Bailey, Myre, Walsh, Lilja & Saar,
// ICPP 2009), so one set of 19 populations per cell is stored and every step reads and writes
// each of them once (38 accesses per cell); structure-of-arrays storage in double or float.
//
// A time step is a fixed sequence of passes; only the bulk pass touches every cell:
//   1. forced cells: their full forced collision is computed from their incoming populations
//      into a side buffer (a force term in the bulk loop would make it compute-bound);
//   2. bulk collide-and-stream over fluid runs of each x-row (branch-free, vectorised); cells of
//      a sponge layer form runs of their own whose collision also relaxes the post-collision
//      state toward the layer's reference (ten more moment operations, no second pass);
//   3. forced cells: the buffered post-collision populations replace the bulk result, which is
//      exactly the forced collision of those cells (with the sponge if they lie in one);
//   4. boundary links: the populations streaming could not deliver are filled in.
// Because the collision conserves mass and momentum and every pass after the bulk is local to
// the boundary or forced cells, the sponge-free bulk loop is the same as for a periodic box.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solvers/lbm/boundary.hpp"
#include "solvers/lbm/grid.hpp"
#include "solvers/lbm/shapes.hpp"

namespace rotorcouple::lbm {

enum class Precision { Double, Float };
std::string to_string(Precision precision);
int bytes_per_value(Precision precision);

// Damps density and velocity toward a reference state over `thickness_cells` next to `face`:
// after collision f_k -= sigma (f_k^eq(rho, u) - f_k^eq(rho_ref, u_ref)) with
// sigma = strength (1 - d/thickness)^2, d the distance of the cell centre from the face.
// The smooth ramp keeps the layer itself from reflecting (Xu & Sagaut, J. Comput. Phys. 245,
// 14-42, 2013, Sec. 3).
// The defaults (16 cells, strength 0.2) reflect less than 5 % of a pressure pulse at every
// angle of incidence, with and without a mean flow through the face (tests/lbm/slow/
// test_outflow_reflection.cpp: 3.3 % at a face, 4.3 % toward a corner); 8 cells at 0.5 reflect
// 6 % at normal and 14 % at oblique incidence.
struct SpongeLayer {
  Face face = Face::XMax;
  int thickness_cells = 16;
  double strength = 0.2;         // relaxation per step at the face, 0 < strength <= 1
  double density = 1.0;          // reference density (lattice units)
  Vec3 velocity{0.0, 0.0, 0.0};  // reference velocity (lattice units)
  // false: density only, f_k -= sigma (f_k^eq(rho, u) - f_k^eq(rho_ref, u)) with the cell's own
  // velocity u: absorbs pressure waves but lets a wake leave through the layer (a velocity
  // sponge would stop the jet of a hovering rotor like a floor and reflect its stagnation).
  bool relax_velocity = true;
};

struct SolverConfig {
  GridSize size;
  Precision precision = Precision::Double;
  double relaxation_time = 0.6;              // tau; lattice viscosity nu = (tau - 1/2)/3
  double smagorinsky_constant = 0.0;         // C_s; 0 = no subgrid model, 0.1-0.17 usual for LES
  std::array<FaceBoundary, kFaces> faces{};  // default: periodic box
  std::vector<SpongeLayer> sponges;
  int threads = 0;  // OpenMP threads; 0 = OpenMP default
  // Divergence check every this many steps inside step(); 0 = only when asked.
  int divergence_check_interval = 100;
  double min_density = 0.2;  // densities outside [min, max] count as divergence
  double max_density = 5.0;
};

// Momentum added per step to one cell (lattice units: force density x cell volume x Delta t).
struct CellForce {
  CellIndex cell{};
  Vec3 force{0.0, 0.0, 0.0};
};

struct FlowSample {
  double density = 1.0;
  Vec3 velocity{0.0, 0.0, 0.0};  // (sum_k f_k c_k + F/2) / rho, the Guo-consistent velocity
};

// Macroscopic fields of the interior, cell (i, j, k) at i + nx (j + ny k).
struct FlowSnapshot {
  GridSize size;
  std::int64_t step = 0;
  std::vector<double> density;
  std::vector<Vec3> velocity;
  std::vector<std::uint8_t> cell_type;  // 0 fluid, > 0 solid object id
};

class Solver {
 public:
  // Validates the configuration (LbmInputError naming the bad field) and allocates the lattice
  // at rest (rho = 1, u = 0).
  static std::unique_ptr<Solver> create(const SolverConfig& config);
  virtual ~Solver() = default;

  const SolverConfig& config() const { return config_; }
  const Grid& grid() const { return grid_; }
  std::int64_t time_step() const { return step_; }

  // Marks every fluid cell whose centre lies inside `shape` as solid and returns the object id
  // (1, 2, ...) under which its force is reported. The wall is at rest, by half-way bounce-back
  // on the staircase of solid cells or by interpolated bounce-back on the shape's surface
  // (SolidWall). The new solid cells are at rest; the flow elsewhere is kept.
  int add_solid(const Shape& shape, SolidWall wall = SolidWall::HalfwayBounceBack);
  bool is_fluid(const CellIndex& cell) const;
  // Number of cells that solid object `id` holds (0 for an id that holds none or does not exist).
  std::int64_t object_cells(int id) const;

  // Equilibrium at the given state in every fluid cell; resets the step counter to 0.
  virtual void initialize(const std::function<FlowSample(const CellIndex&)>& state) = 0;
  void initialize_uniform(double density, const Vec3& velocity);

  // Replaces the force field. Cells listed more than once have their forces summed (overlapping
  // disks); a cell outside the box or inside a solid is an LbmInputError.
  void set_forces(std::span<const CellForce> forces);
  void clear_forces();
  std::span<const CellForce> forces() const { return forces_; }

  // Advances n steps; checks for divergence every divergence_check_interval steps (of the
  // step count) and, with check_last, after the last one (throws DivergenceError). A caller
  // that advances in short chunks (the actuator-disk driver, 10 steps between samples) passes
  // check_last = false and checks once at its end: a full check costs half a time step.
  void step(int n = 1, bool check_last = true);
  // Throws DivergenceError if any fluid cell is non-finite or outside the density range.
  virtual void check_divergence() const = 0;

  // Diagnostics over fluid cells (lattice units).
  virtual double total_mass() const = 0;
  virtual Vec3 total_momentum() const = 0;  // sum of rho u, including the half-force shift
  virtual FlowSample cell_state(const CellIndex& cell) const = 0;
  // Trilinear interpolation between the eight surrounding cell centres at lattice coordinates
  // `point`; solid corners count as fluid at rest with the reference density. Periodic axes
  // wrap; on other axes the point must lie within [0, n-1] (std::out_of_range otherwise).
  FlowSample sample(const Vec3& point) const;
  FlowSnapshot snapshot() const;
  // Bytes the solver holds: populations (with halo and padding) plus the cell, run, sponge,
  // force and boundary-link tables.
  virtual std::size_t memory_bytes() const = 0;
  // Momentum the fluid gave solid object `id` in the last step (momentum exchange; Ladd 1994):
  // the force of the pressure relative to the reference density rho = 1 and of the shear on the
  // object's wetted surface.
  Vec3 object_force(int id) const;

  // Restart: binary file with header (magic, version, sizes, precision, step, geometry and
  // payload checksums). load_restart checks everything and names the file in its LbmInputError.
  void save_restart(const std::filesystem::path& path) const;
  void load_restart(const std::filesystem::path& path);

  // Incoming populations (f_k - w_k) of every interior cell, direction-major
  // (value of direction k at cell c at k * cells + c); zero for solid cells. For restart files
  // and tests of the streaming.
  virtual std::vector<double> export_populations() const = 0;
  virtual void import_populations(std::span<const double> populations) = 0;

  // Single populations at the interface between refinement levels (refinement.hpp), addressed
  // by storage index (grid().index(cell), halo cells allowed) and direction:
  // read_post_collision gives the post-collision population k of each cell from the last step
  // (the value that streamed from the cell toward cell + c_k, also where that neighbour is
  // outside the box or solid); write_incoming replaces the incoming population k of each cell
  // for the next step. Both are in the storage layout of the current step parity (AA pattern),
  // so they must be called between steps; values are shifted populations f_k - w_k.
  struct PopulationRef {
    std::int64_t storage_index = 0;
    int direction = 0;
  };
  virtual void read_post_collision(std::span<const PopulationRef> refs,
                                   std::span<double> values) const = 0;
  virtual void write_incoming(std::span<const PopulationRef> refs,
                              std::span<const double> values) = 0;

 protected:
  explicit Solver(const SolverConfig& config);
  virtual void advance_one() = 0;       // one full time step (all passes)
  virtual void geometry_changed() = 0;  // rebuild runs, links and sponge lists
  virtual void forces_changed() = 0;

  SolverConfig config_;
  Grid grid_;
  std::int64_t step_ = 0;
  std::vector<std::uint8_t> cell_type_;  // by storage index; 255 in the halo
  int objects_ = 0;
  struct Solid {
    Shape shape;
    SolidWall wall;
  };
  std::vector<Solid> solids_;       // index = object id - 1
  std::vector<CellForce> forces_;   // sorted by storage index, unique cells
  std::vector<Vec3> object_force_;  // index = object id
  const CellForce* find_force(std::int64_t storage_index) const;
  std::vector<std::int64_t> force_index_;  // storage index of forces_[n]
  // set_forces' sort buffer, kept: an actuator line resets its forces every step.
  std::vector<std::pair<std::int64_t, CellForce>> force_scratch_;
};

}  // namespace rotorcouple::lbm
