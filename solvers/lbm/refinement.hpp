#pragma once
// Local grid refinement of the D3Q19 lattice: nested boxes, 2:1 per level, mass-conserving.
//
// Scheme: the volumetric, cell-centred refinement of Rohde, Kandhai, Derksen & van den Akker
// (Int. J. Numer. Meth. Fluids 51, 439-468, 2006), in the ghost-layer form of Schornbaum & Ruede
// (SIAM J. Sci. Comput. 38, C96-C126, 2016); docs/lbm.md "Grid refinement".
//  - Level l + 1 covers a box of level-l cells; each covered cell is 8 cells of level l + 1
//    (cell size Delta x / 2). A cell's populations are cell averages (the volumetric view).
//  - Acoustic scaling: Delta t_(l+1) = Delta t_l / 2, so lattice velocities and populations
//    mean the same on every level and level l + 1 takes two steps per step of level l. The
//    lattice viscosity doubles, so tau_(l+1) = 2 tau_l - 1/2 (Rohde et al. 2006); the
//    Smagorinsky constant is the same on every level (nu_t = (C_s Delta x_l)^2 |S| with the
//    level's own filter width). A Guo force per cell and step (momentum, lattice units) scales
//    as Delta t^2 / Delta x: F_(l+1) = F_l / 2 for the same acceleration.
//  - Every level is an ordinary uniform Solver (the AA-pattern kernel, unchanged). In level l the
//    covered cells are a solid box (not updated); level l + 1 is a box of its own whose faces
//    are the interface.
//  - Coarse to fine, "explosion" (Rohde et al. 2006): the post-collision populations
//    of every level-l cell in the one-cell layer around the covered box (the coarse shell) are
//    copied, unchanged, to its 8 fine cells (the two-cell fine ghost shell around level l + 1).
//  - The ghost shell is not collided: during the two fine steps its populations only stream
//    (and receive what the fine cells send out), and the fine cells on the box faces take
//    their missing incoming populations from it. So every coarse population crossing the
//    interface travels its path as 8 fine particles over two fine steps, and a particle that
//    cuts a corner of the fine box is absorbed where it enters.
//  - Fine to coarse, "coalescence" (Rohde et al. 2006): after the two fine steps the
//    incoming population k of a coarse shell cell whose path touched the fine box is the mean of
//    the ghost-shell populations k of its 8 fine cells.
// Mass (and momentum) conservation is exact: every coarse post-collision population that the
// covered box would receive is taken by the fine level as 8 equal fine populations, and every
// fine population that leaves the fine box arrives in exactly one coarse cell with weight 1/8
// (the volume ratio); no population is rescaled (the non-equilibrium rescaling of Dupuis &
// Chopard, Phys. Rev. E 67, 066707, 2003, is left out because it would break this). The price:
// a population keeps the non-equilibrium part of the level it left, whose post-collision stress
// differs between the levels by rho cs^2 S dt_l / 2, so the scheme is first order in the
// interface layer (shear wave: global order 1.2-1.3, docs/lbm.md "Grid refinement").
// Tests: tests/lbm/test_refinement.cpp (mass and momentum to rounding, restart, shear-wave
// order, pulse reflection), tests/lbm/slow/test_refinement_physics.cpp (three resolutions,
// against a uniform fine lattice, hover disk against the uniform fine box).

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "solvers/lbm/solver.hpp"

namespace rotorcouple::lbm {

// Cells lo <= (i, j, k) < hi of one level.
struct CellBox {
  CellIndex lo{};
  CellIndex hi{};
};

struct RefinedConfig {
  // Level 0 (the coarsest): size, faces, sponges, tau, C_s, precision, threads, divergence
  // settings. Finer levels take tau_l = 2 tau_(l-1) - 1/2, the same C_s, precision and limits.
  SolverConfig coarse;
  // boxes[l]: the cells of level l that level l + 1 covers; each lies at least two cells inside
  // the level's box (and, for l >= 1, inside the covered box of the level before).
  std::vector<CellBox> boxes;
};

// One interface between level l (coarse) and l + 1 (fine); refinement.cpp.
class LevelInterface;

class RefinedLattice {
 public:
  // Validates the configuration (LbmInputError naming RefinedConfig.<field>).
  explicit RefinedLattice(const RefinedConfig& config);
  ~RefinedLattice();
  RefinedLattice(const RefinedLattice&) = delete;
  RefinedLattice& operator=(const RefinedLattice&) = delete;

  int levels() const { return static_cast<int>(levels_.size()); }
  const Solver& level(int l) const { return *levels_.at(static_cast<std::size_t>(l)); }
  const RefinedConfig& config() const { return config_; }
  // tau of level l: tau_0 = coarse tau, tau_(l+1) = 2 tau_l - 1/2.
  static double relaxation_time(double coarse_tau, int level);
  // Level-0 lattice coordinates of the centre of cell `cell` of level `level`.
  Vec3 coarse_coordinates(int level, const CellIndex& cell) const;
  // Lattice coordinates of a level-0 point in level `level` (inverse of coarse_coordinates).
  Vec3 level_coordinates(int level, const Vec3& point0) const;
  // The finest level whose cell centres surround the level-0 point (0 if none).
  int finest_level_at(const Vec3& point0) const;

  // Equilibrium at state(point) in every fluid cell of every level (point in level-0 lattice
  // coordinates, the cell's centre); resets the step counters.
  void initialize(const std::function<FlowSample(const Vec3& point0)>& state);
  // Advances n steps of level 0 (2^l steps of level l each).
  void step(int n = 1);
  std::int64_t time_step() const { return levels_.front()->time_step(); }

  // A solid body (level-0 lattice coordinates) on a lattice without refinement; with finer
  // levels an LbmInputError (bodies inside refined regions are not supported yet).
  int add_solid(const Shape& shape, SolidWall wall = SolidWall::HalfwayBounceBack);

  // Forces of one level (momentum per cell of that level and per step of that level; a level-0
  // force F corresponds to F / 2^l on level l). Covered cells take no force.
  void set_forces(int level, std::span<const CellForce> forces);

  // Sums over all levels in level-0 units: a cell of level l counts 8^-l of a level-0 cell.
  double total_mass() const;
  Vec3 total_momentum() const;
  // Trilinear sample on the finest level whose cell centres surround the point (level-0
  // lattice coordinates; velocities are the same lattice units on every level).
  FlowSample sample(const Vec3& point0) const;
  void check_divergence() const;
  // Fields of level l; cells that a finer level covers hold the mean of their 8 finer cells
  // (recursively) and count as fluid, so that every level's file shows the whole flow.
  FlowSnapshot snapshot(int level) const;
  // Cell updates per level-0 step: sum over levels of cells x 2^l (the work of one step).
  double cell_updates_per_step() const;
  // Cells a uniform lattice at the finest spacing would need for the level-0 box, and its cell
  // updates per level-0 step (cells x 2^(levels - 1)).
  double fine_equivalent_updates_per_step() const;

  // One restart file per level: `path` for level 0, path + ".level<l>" for level l >= 1.
  // The level-0 file holds the covered box in its geometry checksum, so a uniform file does not
  // load into a refined lattice (LbmInputError naming the geometry) and vice versa.
  void save_restart(const std::filesystem::path& path) const;
  void load_restart(const std::filesystem::path& path);
  static std::filesystem::path level_path(const std::filesystem::path& path, int level);

 private:
  void advance(int level);

  RefinedConfig config_;
  std::vector<std::unique_ptr<Solver>> levels_;
  std::vector<std::unique_ptr<LevelInterface>> interfaces_;  // interfaces_[l]: l and l + 1
};

}  // namespace rotorcouple::lbm
