// Nested 2:1 refinement of the D3Q19 lattice (scheme and sources in refinement.hpp).
#include "solvers/lbm/refinement.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::lbm {
namespace {

constexpr int kQ = d3q19::kQ;

CellIndex add(const CellIndex& a, const std::array<int, 3>& b, int times = 1) {
  return {a[0] + times * b[0], a[1] + times * b[1], a[2] + times * b[2]};
}

bool in_range(const CellIndex& c, const CellIndex& lo, const CellIndex& hi) {
  for (std::size_t a = 0; a < 3; ++a) {
    if (c[a] < lo[a] || c[a] >= hi[a]) return false;
  }
  return true;
}

std::string text(const CellIndex& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         ")";
}

// Extent of a box in cells of its own level.
CellIndex extent(const CellBox& box) {
  return {box.hi[0] - box.lo[0], box.hi[1] - box.lo[1], box.hi[2] - box.lo[2]};
}

// The covered cells of a level as a solid box for Solver::add_solid (cell centres inside).
Box covered_shape(const CellBox& box) {
  return Box{{box.lo[0] - 0.25, box.lo[1] - 0.25, box.lo[2] - 0.25},
             {box.hi[0] - 0.75, box.hi[1] - 0.75, box.hi[2] - 0.75}};
}

// A box at least two cells inside a level of `size`: the coarse shell (one cell around the box)
// then never touches a box face, and a nested interface never touches the one outside it.
void validate_box(const CellBox& box, const GridSize& size, std::size_t l) {
  const std::string key = "RefinedConfig.boxes[" + std::to_string(l) + "]";
  constexpr int kMargin = 2;
  for (int a = 0; a < 3; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    if (box.lo[ua] < kMargin || box.hi[ua] > size[a] - kMargin || box.hi[ua] <= box.lo[ua]) {
      throw LbmInputError("", key, "lo " + text(box.lo) + ", hi " + text(box.hi),
                          "a box of at least one cell with 2 <= lo and hi <= n - 2 on every axis "
                          "of level " +
                              std::to_string(l) + " (n = (" + std::to_string(size.nx) + ", " +
                              std::to_string(size.ny) + ", " + std::to_string(size.nz) + "))");
    }
  }
}

SolverConfig fine_config(const SolverConfig& coarse, const CellBox& box) {
  SolverConfig c;
  const CellIndex e = extent(box);
  c.size = {2 * e[0], 2 * e[1], 2 * e[2]};
  c.precision = coarse.precision;
  c.relaxation_time = RefinedLattice::relaxation_time(coarse.relaxation_time, 1);
  c.smagorinsky_constant = coarse.smagorinsky_constant;
  // The faces are the interface: LevelInterface rewrites every incoming population of a face
  // cell that comes from outside after each step. Outflow links fill them first (cheap, and
  // never read).
  for (auto& f : c.faces)
    f.type = BoundaryType::Outflow;
  c.threads = coarse.threads;
  c.divergence_check_interval = coarse.divergence_check_interval;
  c.min_density = coarse.min_density;
  c.max_density = coarse.max_density;
  return c;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// One coarse-fine interface. Coordinates: coarse cells of the coarse level; fine cells relative
// to the fine box (0 <= f < n_fine). The ghost shell is the fine cells with -2 <= f < n + 2 that
// are not in the box, i.e. the 8 fine cells of every coarse shell cell (the coarse cells around
// the covered box, edges and corners included). Values are direction-major: population k of
// ghost cell g at k * n_ghost + g.
class LevelInterface {
 public:
  LevelInterface(const Grid& coarse, const Grid& fine, const CellBox& box, int threads);

  // After a coarse step: ghost cell <- the post-collision populations of its coarse cell, all 8
  // fine cells of a coarse cell alike (homogeneous explosion, Rohde et al. 2006).
  // Only the ghost values that something reads later are written (Copy lists, below).
  void explode(const Solver& coarse) {
    coarse.read_post_collision(coarse_post_refs_, coarse_post_);
    copy(explode_, coarse_post_, ghost_);
    substep_ = 0;
  }

  // After each fine step: the fine face cells take their incoming populations from outside from
  // the ghost shell, then the ghost shell streams one fine step (pull), taking what the fine
  // face cells sent out. The ghost cells are not collided.
  void exchange_after_fine_step(Solver& fine) {
    fine.read_post_collision(fine_out_refs_, fine_out_);
    copy(fine_in_copies_, ghost_, fine_in_);
    fine.write_incoming(fine_in_refs_, fine_in_);
    const auto& pull = pull_[static_cast<std::size_t>(substep_)];
    copy(pull.from_ghost, ghost_, ghost_next_);
    copy(pull.from_fine, fine_out_, ghost_next_);
    ghost_.swap(ghost_next_);
    substep_ = std::min(substep_ + 1, 1);
  }

  // After the two fine steps: a coarse shell population whose path touched the fine box becomes
  // the mean of the populations of its 8 ghost cells (coalescence; 1/8 = the volume ratio).
  void coalesce(Solver& coarse) {
    const auto count = static_cast<std::int64_t>(coarse_in_.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (count > kParallelItems / 8)
    for (std::int64_t m = 0; m < count; ++m) {
      const std::int64_t* s = &coarse_in_sources_[8 * static_cast<std::size_t>(m)];
      double sum = 0.0;
      for (int c = 0; c < 8; ++c)
        sum += ghost_[static_cast<std::size_t>(s[c])];
      coarse_in_[static_cast<std::size_t>(m)] = 0.125 * sum;
    }
    coarse.write_incoming(coarse_in_refs_, coarse_in_);
  }

 private:
  static constexpr std::int64_t kNoSource = -1;  // a path from beyond the shell: never used

  // value[to] = source[from]
  struct Copy {
    std::size_t to;
    std::size_t from;
  };
  // The pull of one fine step, restricted to the ghost values read afterwards: after the first
  // fine step those the second step's face cells and pull read, after the second those the
  // coalescence reads (the shell is two cells deep, so most ghost values are never needed).
  struct Pull {
    std::vector<Copy> from_ghost;  // from another ghost value
    std::vector<Copy> from_fine;   // from fine_out_ (a fine face cell's post-collision value)
  };
  void restrict_to_needed(const std::vector<std::int64_t>& pull);
  // to[c.to] = from[c.from] for every copy; thread-shared when long (distinct targets).
  static constexpr std::int64_t kParallelItems = 65536;
  void copy(const std::vector<Copy>& copies, const std::vector<double>& from,
            std::vector<double>& to) const {
    const auto count = static_cast<std::int64_t>(copies.size());
    const Copy* const c = copies.data();
    const double* const src = from.data();
    double* const dst = to.data();
#pragma omp parallel for num_threads(threads_) schedule(static) if (count > kParallelItems)
    for (std::int64_t m = 0; m < count; ++m)
      dst[c[m].to] = src[c[m].from];
  }

  int threads_ = 1;

  std::size_t ghost_cells_ = 0;
  int substep_ = 0;
  std::vector<double> ghost_, ghost_next_;
  std::vector<Solver::PopulationRef> coarse_post_refs_;  // those the explosion needs
  std::vector<double> coarse_post_;
  std::vector<std::int32_t> ghost_parent_;  // coarse shell cell of each ghost cell
  std::vector<Copy> explode_;               // ghost value <- coarse_post_
  std::array<Pull, 2> pull_;
  std::vector<Solver::PopulationRef> fine_out_refs_;
  std::vector<double> fine_out_;
  std::vector<Solver::PopulationRef> fine_in_refs_;
  std::vector<std::int64_t> fine_in_source_;  // ghost value each fine incoming comes from
  std::vector<Copy> fine_in_copies_;          // fine_in_[m] <- ghost_[fine_in_source_[m]]
  std::vector<double> fine_in_;
  std::vector<Solver::PopulationRef> coarse_in_refs_;
  std::vector<std::int64_t> coarse_in_sources_;  // 8 ghost values per coalesced population
  std::vector<double> coarse_in_;
};

LevelInterface::LevelInterface(const Grid& coarse, const Grid& fine, const CellBox& box,
                               int threads)
    : threads_(threads) {
  const GridSize& nf = fine.size();
  const CellIndex flo{0, 0, 0}, fhi{nf.nx, nf.ny, nf.nz};
  // Dense index of the extended fine box -2 <= f < n + 2: ghost number or -1 (fine box).
  const std::array<int, 3> m{nf.nx + 4, nf.ny + 4, nf.nz + 4};
  auto ext = [&](const CellIndex& f) {
    return static_cast<std::size_t>((f[0] + 2) + m[0] * ((f[1] + 2) + m[1] * (f[2] + 2)));
  };
  auto in_ext = [&](const CellIndex& f) {
    return in_range(f, {-2, -2, -2}, {nf.nx + 2, nf.ny + 2, nf.nz + 2});
  };
  std::vector<std::int32_t> ghost_of(static_cast<std::size_t>(m[0]) * m[1] * m[2], -1);
  std::vector<CellIndex> ghost_cell;
  // Coarse shell cells, numbered in the order met; parent of every ghost cell.
  const CellIndex e = extent(box);
  const std::array<int, 3> mc{e[0] + 2, e[1] + 2, e[2] + 2};
  std::vector<std::int32_t> shell_of(static_cast<std::size_t>(mc[0]) * mc[1] * mc[2], -1);
  auto shell_slot = [&](const CellIndex& c) {  // c relative to box.lo, -1 <= c <= e
    return static_cast<std::size_t>((c[0] + 1) + mc[0] * ((c[1] + 1) + mc[1] * (c[2] + 1)));
  };
  std::vector<CellIndex> shell_cell;  // relative to box.lo
  for (int z = -2; z < nf.nz + 2; ++z) {
    for (int y = -2; y < nf.ny + 2; ++y) {
      for (int x = -2; x < nf.nx + 2; ++x) {
        const CellIndex f{x, y, z};
        if (in_range(f, flo, fhi)) continue;
        ghost_of[ext(f)] = static_cast<std::int32_t>(ghost_cell.size());
        ghost_cell.push_back(f);
        const CellIndex c{(x + 2) / 2 - 1, (y + 2) / 2 - 1, (z + 2) / 2 - 1};
        std::int32_t& s = shell_of[shell_slot(c)];
        if (s < 0) {
          s = static_cast<std::int32_t>(shell_cell.size());
          shell_cell.push_back(c);
        }
        ghost_parent_.push_back(s);
      }
    }
  }
  ghost_cells_ = ghost_cell.size();
  const std::size_t n = ghost_cells_;
  ghost_.assign(n * kQ, 0.0);
  ghost_next_.assign(n * kQ, 0.0);
  auto coarse_index = [&](const CellIndex& rel) { return coarse.index(add(box.lo, rel)); };
  for (const CellIndex& c : shell_cell) {
    for (int k = 0; k < kQ; ++k)
      coarse_post_refs_.push_back({coarse_index(c), k});
  }
  coarse_post_.assign(coarse_post_refs_.size(), 0.0);

  // Streaming of the ghost shell and the fine face cells' populations from outside. Source of
  // ghost value v = k * n + g: >= 0 a ghost value, -2 - m fine_out_[m], kNoSource none.
  std::vector<std::int64_t> pull(n * kQ, kNoSource);
  for (std::size_t g = 0; g < n; ++g) {
    for (int k = 0; k < kQ; ++k) {
      const auto& c = d3q19::kVelocity[static_cast<std::size_t>(k)];
      const std::size_t v = static_cast<std::size_t>(k) * n + g;
      const CellIndex from = add(ghost_cell[g], c, -1);
      if (in_range(from, flo, fhi)) {
        pull[v] = -2 - static_cast<std::int64_t>(fine_out_refs_.size());
        fine_out_refs_.push_back({fine.index(from), k});
      } else if (in_ext(from)) {
        pull[v] = static_cast<std::int64_t>(k) * static_cast<std::int64_t>(n) + ghost_of[ext(from)];
      }
      const CellIndex to = add(ghost_cell[g], c);
      if (in_range(to, flo, fhi)) {
        fine_in_refs_.push_back({fine.index(to), k});
        fine_in_source_.push_back(static_cast<std::int64_t>(v));
      }
    }
  }
  fine_out_.assign(fine_out_refs_.size(), 0.0);
  fine_in_.assign(fine_in_refs_.size(), 0.0);
  for (std::size_t q = 0; q < fine_in_source_.size(); ++q)
    fine_in_copies_.push_back({q, static_cast<std::size_t>(fine_in_source_[q])});

  // Coalescence: population k of coarse shell cell A where one of its 8 fine particles was in
  // the fine box one or two fine steps earlier (g - c_k or g - 2 c_k inside). Elsewhere every
  // particle of the path stayed in the shell and the coarse streaming already delivered it.
  for (const CellIndex& c : shell_cell) {
    for (int k = 1; k < kQ; ++k) {
      const auto& v = d3q19::kVelocity[static_cast<std::size_t>(k)];
      std::array<std::int64_t, 8> sources{};
      bool touched = false;
      for (int o = 0; o < 8; ++o) {
        const CellIndex g{2 * c[0] + (o & 1), 2 * c[1] + ((o >> 1) & 1), 2 * c[2] + ((o >> 2) & 1)};
        touched = touched || in_range(add(g, v, -1), flo, fhi) || in_range(add(g, v, -2), flo, fhi);
        sources[static_cast<std::size_t>(o)] =
            static_cast<std::int64_t>(k) * static_cast<std::int64_t>(n) + ghost_of[ext(g)];
      }
      if (!touched) continue;
      coarse_in_refs_.push_back({coarse_index(c), k});
      coarse_in_sources_.insert(coarse_in_sources_.end(), sources.begin(), sources.end());
    }
  }
  coarse_in_.assign(coarse_in_refs_.size(), 0.0);
  restrict_to_needed(pull);
}

// Which ghost values are read, backwards from the end of a coarse step: after the second pull
// the coalescence sources; after the first the second step's face-cell sources and what the
// second pull reads; after the explosion the first step's face-cell sources and what the first
// pull reads.
void LevelInterface::restrict_to_needed(const std::vector<std::int64_t>& pull) {
  const std::size_t values = pull.size();
  std::vector<char> needed(values, 0);
  for (std::int64_t v : coarse_in_sources_)
    needed[static_cast<std::size_t>(v)] = 1;
  for (int step = 1; step >= 0; --step) {
    Pull& p = pull_[static_cast<std::size_t>(step)];
    std::vector<char> before(values, 0);
    for (std::int64_t v : fine_in_source_)
      before[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < values; ++v) {
      if (!needed[v]) continue;
      const std::int64_t src = pull[v];
      if (src >= 0) {
        p.from_ghost.push_back({v, static_cast<std::size_t>(src)});
        before[static_cast<std::size_t>(src)] = 1;
      } else if (src != kNoSource) {
        p.from_fine.push_back({v, static_cast<std::size_t>(-src - 2)});
      } else {
        // Paths that start beyond the shell reach neither the fine box nor a coalesced value
        // within two fine steps (refinement.hpp); a needed value without a source is a bug.
        throw std::logic_error("LevelInterface: a ghost value that is read has no source");
      }
    }
    needed.swap(before);
  }
  // The explosion reads only the coarse post-collision populations that feed a needed value.
  const std::size_t n = ghost_cells_;
  std::vector<std::int64_t> slot(coarse_post_refs_.size(), -1);  // 19 per shell cell -> read
  std::vector<Solver::PopulationRef> reads;
  for (std::size_t v = 0; v < values; ++v) {
    if (!needed[v]) continue;
    const std::size_t k = v / n, g = v % n;
    const std::size_t all = static_cast<std::size_t>(ghost_parent_[g]) * kQ + k;
    if (slot[all] < 0) {
      slot[all] = static_cast<std::int64_t>(reads.size());
      reads.push_back(coarse_post_refs_[all]);
    }
    explode_.push_back({v, static_cast<std::size_t>(slot[all])});
  }
  coarse_post_refs_ = std::move(reads);
  coarse_post_.assign(coarse_post_refs_.size(), 0.0);
}

// ---------------------------------------------------------------------------------------------

double RefinedLattice::relaxation_time(double coarse_tau, int level) {
  double tau = coarse_tau;
  for (int l = 0; l < level; ++l)
    tau = 2.0 * tau - 0.5;
  return tau;
}

RefinedLattice::RefinedLattice(const RefinedConfig& config) : config_(config) {
  levels_.push_back(Solver::create(config.coarse));
  for (std::size_t l = 0; l < config.boxes.size(); ++l) {
    Solver& coarse = *levels_.back();
    const CellBox& box = config.boxes[l];
    validate_box(box, coarse.config().size, l);
    auto fine = Solver::create(fine_config(coarse.config(), box));
    coarse.add_solid(covered_shape(box));
    const int threads = config.coarse.threads > 0 ? config.coarse.threads : omp_get_max_threads();
    interfaces_.push_back(
        std::make_unique<LevelInterface>(coarse.grid(), fine->grid(), box, threads));
    levels_.push_back(std::move(fine));
  }
}

RefinedLattice::~RefinedLattice() = default;

Vec3 RefinedLattice::coarse_coordinates(int level, const CellIndex& cell) const {
  Vec3 x{double(cell[0]), double(cell[1]), double(cell[2])};
  // A fine cell i of the box starting at coarse cell lo has its centre at lo - 1/4 + i / 2.
  for (int l = level; l >= 1; --l) {
    const CellBox& box = config_.boxes[static_cast<std::size_t>(l - 1)];
    for (std::size_t a = 0; a < 3; ++a)
      x[a] = box.lo[a] - 0.25 + 0.5 * x[a];
  }
  return x;
}

Vec3 RefinedLattice::level_coordinates(int level, const Vec3& point0) const {
  Vec3 x = point0;
  for (int l = 1; l <= level; ++l) {
    const CellBox& box = config_.boxes[static_cast<std::size_t>(l - 1)];
    for (std::size_t a = 0; a < 3; ++a)
      x[a] = 2.0 * (x[a] - box.lo[a]) + 0.5;
  }
  return x;
}

int RefinedLattice::finest_level_at(const Vec3& point0) const {
  for (int l = levels() - 1; l >= 1; --l) {
    const Vec3 q = level_coordinates(l, point0);
    const GridSize& n = levels_[static_cast<std::size_t>(l)]->config().size;
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && q[static_cast<std::size_t>(a)] >= 0.0 &&
               q[static_cast<std::size_t>(a)] <= n[a] - 1;
    if (inside) return l;
  }
  return 0;
}

void RefinedLattice::initialize(const std::function<FlowSample(const Vec3& point0)>& state) {
  for (int l = 0; l < levels(); ++l) {
    levels_[static_cast<std::size_t>(l)]->initialize(
        [&](const CellIndex& c) { return state(coarse_coordinates(l, c)); });
  }
}

void RefinedLattice::step(int n) {
  for (int s = 0; s < n; ++s)
    advance(0);
}

// One step of level l: its own step, then (if a finer level exists) explosion, two steps of
// the finer level with the ghost-shell exchange after each, and coalescence. Divergence checks
// follow each level's divergence_check_interval (of its own step count).
void RefinedLattice::advance(int level) {
  const auto l = static_cast<std::size_t>(level);
  levels_[l]->step(1, false);
  if (level + 1 >= levels()) return;
  LevelInterface& face = *interfaces_[l];
  face.explode(*levels_[l]);
  for (int sub = 0; sub < 2; ++sub) {
    advance(level + 1);
    face.exchange_after_fine_step(*levels_[l + 1]);
  }
  face.coalesce(*levels_[l]);
}

int RefinedLattice::add_solid(const Shape& shape, SolidWall wall) {
  if (levels() > 1) {
    throw LbmInputError("", "solids", describe(shape, "cells"),
                        "no solid body in a refined lattice (bodies with grid refinement are "
                        "not supported yet)");
  }
  return levels_.front()->add_solid(shape, wall);
}

void RefinedLattice::set_forces(int level, std::span<const CellForce> forces) {
  levels_.at(static_cast<std::size_t>(level))->set_forces(forces);
}

double RefinedLattice::total_mass() const {
  double mass = 0.0, volume = 1.0;
  for (const auto& s : levels_) {
    mass += volume * s->total_mass();
    volume /= 8.0;
  }
  return mass;
}

Vec3 RefinedLattice::total_momentum() const {
  Vec3 j{0, 0, 0};
  double volume = 1.0;
  for (const auto& s : levels_) {
    const Vec3 jl = s->total_momentum();
    for (std::size_t a = 0; a < 3; ++a)
      j[a] += volume * jl[a];
    volume /= 8.0;
  }
  return j;
}

namespace {
// State of cell `c` of level l as a cell average: where level l + 1 covers it, the mean of its
// 8 fine cells (recursively), otherwise the cell's own state.
FlowSample average_state(const std::vector<std::unique_ptr<Solver>>& levels,
                         const std::vector<CellBox>& boxes, std::size_t l, const CellIndex& c) {
  if (l + 1 < levels.size() && in_range(c, boxes[l].lo, boxes[l].hi)) {
    FlowSample sum{0.0, {0.0, 0.0, 0.0}};
    for (int o = 0; o < 8; ++o) {
      const CellIndex f{2 * (c[0] - boxes[l].lo[0]) + (o & 1),
                        2 * (c[1] - boxes[l].lo[1]) + ((o >> 1) & 1),
                        2 * (c[2] - boxes[l].lo[2]) + ((o >> 2) & 1)};
      const FlowSample s = average_state(levels, boxes, l + 1, f);
      sum.density += 0.125 * s.density;
      for (std::size_t a = 0; a < 3; ++a)
        sum.velocity[a] += 0.125 * s.velocity[a];
    }
    return sum;
  }
  if (!levels[l]->is_fluid(c)) return FlowSample{1.0, {0.0, 0.0, 0.0}};
  return levels[l]->cell_state(c);
}
}  // namespace

FlowSample RefinedLattice::sample(const Vec3& point0) const {
  const int level = finest_level_at(point0);
  const auto l = static_cast<std::size_t>(level);
  const Vec3 q = level_coordinates(level, point0);
  const Solver& s = *levels_[l];
  if (l + 1 >= levels_.size()) return s.sample(q);
  // Is a corner of the interpolation cell covered by the finer level? Then interpolate the
  // cell averages by hand (covered cells are solid in this level). Near a covered box no axis
  // wraps (the box keeps two cells from every face).
  const CellBox& box = config_.boxes[l];
  CellIndex lo{};
  bool near = true;
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor(q[a]));
    near = near && lo[a] + 1 >= box.lo[a] && lo[a] < box.hi[a];
  }
  if (!near) return s.sample(q);
  FlowSample result{0.0, {0.0, 0.0, 0.0}};
  for (int corner = 0; corner < 8; ++corner) {
    CellIndex c{};
    double weight = 1.0;
    for (std::size_t a = 0; a < 3; ++a) {
      const int up = (corner >> a) & 1;
      c[a] = lo[a] + up;
      const double t = q[a] - lo[a];
      weight *= up ? t : 1.0 - t;
    }
    if (weight == 0.0) continue;
    const FlowSample v = average_state(levels_, config_.boxes, l, c);
    result.density += weight * v.density;
    for (std::size_t a = 0; a < 3; ++a)
      result.velocity[a] += weight * v.velocity[a];
  }
  return result;
}

FlowSnapshot RefinedLattice::snapshot(int level) const {
  const auto l = static_cast<std::size_t>(level);
  FlowSnapshot s = levels_.at(l)->snapshot();
  if (l + 1 >= levels_.size()) return s;
  const CellBox& box = config_.boxes[l];
  const GridSize& n = s.size;
  for (int z = box.lo[2]; z < box.hi[2]; ++z) {
    for (int y = box.lo[1]; y < box.hi[1]; ++y) {
      for (int x = box.lo[0]; x < box.hi[0]; ++x) {
        const auto c =
            static_cast<std::size_t>(x + n.nx * (y + static_cast<std::int64_t>(n.ny) * z));
        const FlowSample v = average_state(levels_, config_.boxes, l, {x, y, z});
        s.cell_type[c] = 0;
        s.density[c] = v.density;
        s.velocity[c] = v.velocity;
      }
    }
  }
  return s;
}

double RefinedLattice::cell_updates_per_step() const {
  double updates = 0.0, steps = 1.0;
  for (const auto& s : levels_) {
    updates += steps * static_cast<double>(s->config().size.cells());
    steps *= 2.0;
  }
  return updates;
}

double RefinedLattice::fine_equivalent_updates_per_step() const {
  const double scale = std::pow(2.0, levels() - 1);  // cells per level-0 cell along an axis
  return static_cast<double>(levels_.front()->config().size.cells()) * scale * scale * scale *
         scale;
}

void RefinedLattice::check_divergence() const {
  for (const auto& s : levels_)
    s->check_divergence();
}

std::filesystem::path RefinedLattice::level_path(const std::filesystem::path& path, int level) {
  if (level == 0) return path;
  std::filesystem::path p = path;
  p += ".level" + std::to_string(level);
  return p;
}

void RefinedLattice::save_restart(const std::filesystem::path& path) const {
  for (int l = 0; l < levels(); ++l)
    levels_[static_cast<std::size_t>(l)]->save_restart(level_path(path, l));
}

void RefinedLattice::load_restart(const std::filesystem::path& path) {
  for (int l = 0; l < levels(); ++l)
    levels_[static_cast<std::size_t>(l)]->load_restart(level_path(path, l));
  // Level l takes 2^l steps per level-0 step; files from different runs do not mix.
  for (int l = 1; l < levels(); ++l) {
    const std::int64_t expected = levels_.front()->time_step() << l;
    const std::int64_t found = levels_[static_cast<std::size_t>(l)]->time_step();
    if (found != expected) {
      throw LbmInputError(level_path(path, l).string(), "time step", std::to_string(found),
                          std::to_string(expected) + " (2^" + std::to_string(l) +
                              " x the level-0 step of " + path.string() + ")");
    }
  }
}

}  // namespace rotorcouple::lbm
