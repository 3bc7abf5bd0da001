// AA-pattern D3Q19 lattice in one storage precision: storage, the time-step passes, moments.
// The scheme and the pass sequence are described in solver.hpp and docs/lbm.md.
#include "solvers/lbm/aa_solver.hpp"

#include <omp.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <new>
#include <utility>

#include "solvers/lbm/collision.hpp"
#include "solvers/lbm/lbm_error.hpp"

namespace rotorcouple::lbm {
namespace {

// Population arrays, one per direction, each `stride` values long, in one aligned block.
template <typename Real>
class PopulationStore {
 public:
  PopulationStore() = default;
  PopulationStore(std::int64_t cells, int threads) {
    // One cache line of values; an odd number of lines per array keeps the 19 streams of the
    // bulk loop on different cache sets (no 4 KiB aliasing between arrays).
    const std::int64_t line = 64 / static_cast<std::int64_t>(sizeof(Real));
    std::int64_t lines = (cells + line - 1) / line;
    if (lines % 2 == 0) ++lines;
    stride_ = lines * line;
    constexpr std::size_t kAlign = std::size_t{2} << 20;  // 2 MiB: transparent huge pages
    std::size_t bytes = static_cast<std::size_t>(stride_) * d3q19::kQ * sizeof(Real);
    bytes = (bytes + kAlign - 1) / kAlign * kAlign;
    data_ = static_cast<Real*>(std::aligned_alloc(kAlign, bytes));
    if (data_ == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    madvise(data_, bytes, MADV_HUGEPAGE);
#endif
    const auto total = static_cast<std::int64_t>(bytes / sizeof(Real));
    // First touch by the threads that will work on the data.
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::int64_t n = 0; n < total; ++n)
      data_[n] = Real(0);
  }
  PopulationStore(const PopulationStore&) = delete;
  PopulationStore& operator=(const PopulationStore&) = delete;
  PopulationStore(PopulationStore&& o) noexcept : data_(o.data_), stride_(o.stride_) {
    o.data_ = nullptr;
  }
  PopulationStore& operator=(PopulationStore&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(stride_, o.stride_);
    return *this;
  }
  ~PopulationStore() {
    std::free(data_);
  }
  Real* data() {
    return data_;
  }
  const Real* data() const {
    return data_;
  }
  std::int64_t stride() const {
    return stride_;
  }

 private:
  Real* data_ = nullptr;
  std::int64_t stride_ = 0;
};

// Consecutive storage indices [begin, end) that the bulk kernel updates in one vector loop.
// Cells of a sponge layer form runs of their own (layer >= 0) whose collision includes the
// sponge relaxation, with the per-cell strength sigma at run_sigma_[sigma_offset + i - begin].
struct Run {
  std::int64_t begin;
  std::int64_t end;
  int layer = -1;
  std::int64_t sigma_offset = 0;
};

// Rows y0..y1-1 of plane z, swept as runs [first_run, last_run).
struct Chunk {
  int z;
  int y0;
  int y1;
  int first_run;
  int last_run;
};

// Reference state of a sponge layer (SpongeLayer) in the storage type.
template <typename Real>
struct SpongeReference {
  Real density = Real(1);
  Real vx = Real(0), vy = Real(0), vz = Real(0);
  bool own_velocity = false;  // density-only layer: the cell's own velocity is the reference
};

// Rows per chunk: long enough for long vector loops, short enough that the periodic-x halo
// copies after the chunk still find its cells in cache.
constexpr int kChunkRows = 8;
constexpr std::uint8_t kHaloCell = 255;  // cell_type_ of halo cells (solver.cpp)

// The 19 loads and stores of one cell written out (a fold, not a loop), so that the vectoriser
// sees 19 contiguous streams in x instead of an inner loop it would turn into gathers. `slot`
// holds the 19 row pointers of the slots a cell owns in this step (see SolverImpl::bulk); the
// even kernel reads slot k and writes slot opposite(k), the odd kernel the other way round, so
// 19 pointers serve both the loads and the stores.
template <typename Real, std::size_t... K>
ROTORCOUPLE_LBM_INLINE void prefetch_cell(Real* const (&slot)[d3q19::kQ], std::int64_t x,
                                          std::index_sequence<K...>) {
  (__builtin_prefetch(slot[K] + x, 1, 3), ...);  // for writing: the lines are updated in place
}
template <bool kOdd, typename Real, std::size_t... K>
ROTORCOUPLE_LBM_INLINE void load_cell(Real (&in)[d3q19::kQ], Real* const (&slot)[d3q19::kQ],
                                      std::int64_t x, std::index_sequence<K...>) {
  ((in[K] = slot[kOdd ? d3q19::opposite(K) : K][x]), ...);
}
template <bool kOdd, typename Real, std::size_t... K>
ROTORCOUPLE_LBM_INLINE void store_cell(const Real (&out)[d3q19::kQ], Real* const (&slot)[d3q19::kQ],
                                       std::int64_t x, std::index_sequence<K...>) {
  ((slot[kOdd ? K : d3q19::opposite(K)][x] = out[K]), ...);
}

// Gather / scatter of one cell at 19 offsets, written out like load_cell (no inner loop, so
// that a loop over cells vectorises with gathers and scatters).
template <typename Real, std::size_t... K>
ROTORCOUPLE_LBM_INLINE void gather_cell(Real (&in)[d3q19::kQ], const Real* f,
                                        const std::int64_t (&off)[d3q19::kQ], std::int64_t i,
                                        std::index_sequence<K...>) {
  ((in[K] = f[off[K] + i]), ...);
}
template <typename Real, std::size_t... K>
ROTORCOUPLE_LBM_INLINE void scatter_cell(const Real (&out)[d3q19::kQ], Real* f,
                                         const std::int64_t (&off)[d3q19::kQ], std::int64_t i,
                                         std::index_sequence<K...>) {
  ((f[off[K] + i] = out[K]), ...);
}

template <typename Real>
class SolverImpl final : public Solver {
 public:
  explicit SolverImpl(const SolverConfig& config)
      : Solver(config),
        threads_(config.threads > 0 ? config.threads : omp_get_max_threads()),
        store_(grid_.storage_cells(), threads_),
        params_(
            CollisionParameters<Real>::make(config.relaxation_time, config.smagorinsky_constant)) {
    tabulate_offsets();
    geometry_changed();
    initialize_uniform(1.0, Vec3{0, 0, 0});
  }

  void initialize(const std::function<FlowSample(const CellIndex&)>& state) override {
    Real* f = store_.data();
    std::fill(f, f + store_.stride() * d3q19::kQ, Real(0));
    step_ = 0;
    const GridSize& n = config_.size;
    for (int z = 0; z < n.nz; ++z) {
      for (int y = 0; y < n.ny; ++y) {
        for (int x = 0; x < n.nx; ++x) {
          const CellIndex c{x, y, z};
          const std::int64_t i = grid_.index(c);
          if (cell_type_[static_cast<std::size_t>(i)] != 0) continue;
          const FlowSample s = state(c);
          Real eq[d3q19::kQ];
          equilibrium(static_cast<Real>(s.density), static_cast<Real>(s.velocity[0]),
                      static_cast<Real>(s.velocity[1]), static_cast<Real>(s.velocity[2]), eq);
          for (int k = 0; k < d3q19::kQ; ++k)
            f[incoming(0, i, k)] = eq[k];
        }
      }
    }
  }

  void check_divergence() const override {
    // Row by row over the interior (halo cells in the runs hold garbage); branch-free, so the
    // check costs about half a time step and runs every divergence_check_interval steps.
    const Real* const f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    const Real* in[d3q19::kQ];
    for (int k = 0; k < d3q19::kQ; ++k)
      in[k] = f + incoming_offset_[parity][k];
    const auto lo = static_cast<Real>(config_.min_density - 1.0);
    const auto hi = static_cast<Real>(config_.max_density - 1.0);
    const GridSize& n = config_.size;
    const std::uint8_t* const type = cell_type_.data();
    std::int64_t first_bad = std::numeric_limits<std::int64_t>::max();
    const bool team = parallel(fluid_cells_.size());
#pragma omp parallel num_threads(threads_) if (team) reduction(min : first_bad)
    {
      std::vector<Real> drho(static_cast<std::size_t>(n.nx));
      Real* const d = drho.data();
#pragma omp for schedule(static)
      for (int z = 0; z < n.nz; ++z) {
        for (int y = 0; y < n.ny; ++y) {
          const std::int64_t row = grid_.index(0, y, z);
          // Direction by direction: 19 unit-stride sweeps over the row.
          for (int x = 0; x < n.nx; ++x)
            d[x] = in[0][row + x];
          for (int k = 1; k < d3q19::kQ; ++k) {
            const Real* const a = in[k] + row;
#pragma omp simd
            for (int x = 0; x < n.nx; ++x)
              d[x] += a[x];
          }
          for (int x = 0; x < n.nx; ++x) {
            const bool ok = type[row + x] != 0 || (d[x] >= lo && d[x] <= hi);
            if (!ok) first_bad = std::min(first_bad, row + x);
          }
        }
      }
    }
    if (first_bad == std::numeric_limits<std::int64_t>::max()) return;
    double rho = 1.0;
    for (int k = 0; k < d3q19::kQ; ++k)
      rho += static_cast<double>(f[incoming(parity, first_bad, k)]);
    throw DivergenceError(step_, grid_.coordinates(first_bad), rho, config_.min_density,
                          config_.max_density);
  }

  double total_mass() const override {
    const Real* f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    double excess = 0.0;
    const bool team = parallel(fluid_cells_.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (team) reduction(+ : excess)
    for (std::int64_t c = 0; c < static_cast<std::int64_t>(fluid_cells_.size()); ++c) {
      const std::int64_t i = fluid_cells_[static_cast<std::size_t>(c)];
      for (int k = 0; k < d3q19::kQ; ++k)
        excess += static_cast<double>(f[incoming(parity, i, k)]);
    }
    return static_cast<double>(fluid_cells_.size()) + excess;
  }

  Vec3 total_momentum() const override {
    const Real* f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    double jx = 0.0, jy = 0.0, jz = 0.0;
    const bool team = parallel(fluid_cells_.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (team) reduction(+ : jx, jy, jz)
    for (std::int64_t c = 0; c < static_cast<std::int64_t>(fluid_cells_.size()); ++c) {
      const std::int64_t i = fluid_cells_[static_cast<std::size_t>(c)];
      for (int k = 1; k < d3q19::kQ; ++k) {
        const auto& v = d3q19::kVelocity[static_cast<std::size_t>(k)];
        const auto value = static_cast<double>(f[incoming(parity, i, k)]);
        jx += v[0] * value;
        jy += v[1] * value;
        jz += v[2] * value;
      }
    }
    Vec3 j{jx, jy, jz};
    for (const CellForce& force : forces_) {
      for (std::size_t a = 0; a < 3; ++a)
        j[a] += 0.5 * force.force[a];
    }
    return j;
  }

  FlowSample cell_state(const CellIndex& cell) const override {
    if (!grid_.interior(cell)) {
      throw std::out_of_range("cell (" + std::to_string(cell[0]) + ", " + std::to_string(cell[1]) +
                              ", " + std::to_string(cell[2]) + ") is outside the grid");
    }
    const std::int64_t i = grid_.index(cell);
    if (cell_type_[static_cast<std::size_t>(i)] != 0) return FlowSample{1.0, {0, 0, 0}};
    const Real* f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    double values[d3q19::kQ];
    for (int k = 0; k < d3q19::kQ; ++k)
      values[k] = static_cast<double>(f[incoming(parity, i, k)]);
    double drho = 0.0;
    Vec3 j{0, 0, 0};
    for (int k = 0; k < d3q19::kQ; ++k) {
      drho += values[k];
      for (std::size_t a = 0; a < 3; ++a) {
        j[a] += d3q19::kVelocity[static_cast<std::size_t>(k)][a] * values[k];
      }
    }
    if (const CellForce* force = find_force(i)) {
      for (std::size_t a = 0; a < 3; ++a)
        j[a] += 0.5 * force->force[a];
    }
    const double rho = 1.0 + drho;
    return FlowSample{rho, {j[0] / rho, j[1] / rho, j[2] / rho}};
  }

  std::size_t memory_bytes() const override {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    std::size_t b = static_cast<std::size_t>(store_.stride()) * d3q19::kQ * sizeof(Real);
    b += bytes(cell_type_) + bytes(forces_) + bytes(force_index_) + bytes(object_force_);
    b += bytes(chunk_start_) + bytes(chunks_) + bytes(runs_) + bytes(fluid_cells_);
    for (const LinkTable& t : links_) {
      b += bytes(t.dst) + bytes(t.src) + bytes(t.add) + bytes(t.object_link) + bytes(t.object) +
           bytes(t.direction) + bytes(t.second) + bytes(t.second_weight);
    }
    b += bytes(sponge_cell_) + bytes(sponge_sigma_) + bytes(sponge_layer_) + bytes(run_sigma_);
    b += bytes(sponge_reference_) + bytes(forced_sponge_layer_) + bytes(forced_sponge_sigma_);
    b += bytes(forced_force_) + bytes(forced_in_sponge_);
    return b + bytes(forced_buffer_);
  }

  std::vector<double> export_populations() const override {
    const GridSize& n = config_.size;
    const auto cells = static_cast<std::size_t>(n.cells());
    std::vector<double> out(cells * d3q19::kQ, 0.0);
    const Real* f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    for (std::size_t c = 0; c < cells; ++c) {
      const std::int64_t i = storage_of(c);
      if (cell_type_[static_cast<std::size_t>(i)] != 0) continue;
      for (int k = 0; k < d3q19::kQ; ++k) {
        out[static_cast<std::size_t>(k) * cells + c] =
            static_cast<double>(f[incoming(parity, i, k)]);
      }
    }
    return out;
  }

  void import_populations(std::span<const double> populations) override {
    const auto cells = static_cast<std::size_t>(config_.size.cells());
    if (populations.size() != cells * d3q19::kQ) {
      throw LbmInputError("", "populations", std::to_string(populations.size()) + " values",
                          std::to_string(cells * d3q19::kQ) + " (19 per interior cell)");
    }
    Real* f = store_.data();
    const int parity = static_cast<int>(step_ & 1);
    for (std::size_t c = 0; c < cells; ++c) {
      const std::int64_t i = storage_of(c);
      if (cell_type_[static_cast<std::size_t>(i)] != 0) continue;
      for (int k = 0; k < d3q19::kQ; ++k) {
        f[incoming(parity, i, k)] =
            static_cast<Real>(populations[static_cast<std::size_t>(k) * cells + c]);
      }
    }
  }

  void read_post_collision(std::span<const PopulationRef> refs,
                           std::span<double> values) const override {
    // The last step had the parity opposite to the one the next step will have.
    const int last = static_cast<int>((step_ + 1) & 1);
    const Real* const f = store_.data();
    const auto count = static_cast<std::int64_t>(refs.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (parallel(refs.size(), 65536))
    for (std::int64_t n = 0; n < count; ++n) {
      const PopulationRef& r = refs[static_cast<std::size_t>(n)];
      values[static_cast<std::size_t>(n)] =
          static_cast<double>(f[post(last, r.storage_index, r.direction)]);
    }
  }

  void write_incoming(std::span<const PopulationRef> refs,
                      std::span<const double> values) override {
    const int next = static_cast<int>(step_ & 1);
    Real* const f = store_.data();
    const auto count = static_cast<std::int64_t>(refs.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (parallel(refs.size(), 65536))
    for (std::int64_t n = 0; n < count; ++n) {
      const PopulationRef& r = refs[static_cast<std::size_t>(n)];
      f[incoming(next, r.storage_index, r.direction)] =
          static_cast<Real>(values[static_cast<std::size_t>(n)]);
    }
  }

 protected:
  void advance_one() override {
    const int parity = static_cast<int>(step_ & 1);
    const bool smagorinsky = params_.smagorinsky_factor > Real(0);
    if (smagorinsky) {
      forced_collisions<true>(parity);
      parity == 0 ? bulk<false, true>() : bulk<true, true>();
    } else {
      forced_collisions<false>(parity);
      parity == 0 ? bulk<false, false>() : bulk<true, false>();
    }
    store_forced(parity);
    fill_boundaries(parity);
  }

  void geometry_changed() override {
    const GridSize& n = config_.size;
    classify_sponge_cells();
    // Bulk runs: each chunk of rows is swept as one stretch of storage indices from its first
    // to its last interior cell, including the two x-halo cells between consecutive rows, and
    // split only at solid cells and where the sponge layer of the cells changes. Updating a
    // halo cell is harmless: the AA pattern lets a cell touch only its own 19 slots, and the
    // slots a halo cell owns in a step are either refilled by the boundary passes before anyone
    // reads them or never read; a halo cell joins the run it falls in (sigma 0 in a sponge run).
    // That keeps the vector loops long (no per-row start-up), at the price of 2 extra cells per
    // row.
    chunks_.clear();
    runs_.clear();
    run_sigma_.clear();
    chunk_start_.assign(static_cast<std::size_t>(n.nz) + 1, 0);
    fluid_cells_.clear();
    std::size_t next_sponge = 0;  // sponge_cell_ is sorted by storage index
    for (int z = 0; z < n.nz; ++z) {
      chunk_start_[static_cast<std::size_t>(z)] = static_cast<int>(chunks_.size());
      for (int y0 = 0; y0 < n.ny; y0 += kChunkRows) {
        const int y1 = std::min(n.ny, y0 + kChunkRows);
        Chunk chunk{z, y0, y1, static_cast<int>(runs_.size()), 0};
        const std::int64_t first = grid_.index(0, y0, z), last = grid_.index(n.nx - 1, y1 - 1, z);
        Run run{-1, -1, -1, 0};
        auto close = [&](std::int64_t end) {
          if (run.begin < 0) return;
          run.end = end;
          runs_.push_back(run);
          run.begin = -1;
        };
        for (std::int64_t i = first; i <= last; ++i) {
          const std::uint8_t type = cell_type_[static_cast<std::size_t>(i)];
          if (type != 0 && type != kHaloCell) {
            close(i);
            continue;
          }
          int layer = -1;
          Real sigma = Real(0);
          if (type == 0) {
            fluid_cells_.push_back(i);
            if (next_sponge < sponge_cell_.size() && sponge_cell_[next_sponge] == i) {
              layer = sponge_layer_[next_sponge];
              sigma = sponge_sigma_[next_sponge];
              ++next_sponge;
            }
          } else if (run.begin >= 0) {
            layer = run.layer;  // halo: stays in the current run
          }
          if (run.begin >= 0 && layer != run.layer) close(i);
          if (run.begin < 0) {
            run = Run{i, -1, layer, static_cast<std::int64_t>(run_sigma_.size())};
          }
          if (layer >= 0) run_sigma_.push_back(sigma);
        }
        close(last + 1);
        chunk.last_run = static_cast<int>(runs_.size());
        chunks_.push_back(chunk);
      }
    }
    chunk_start_.back() = static_cast<int>(chunks_.size());
    sponge_reference_.clear();
    for (const SpongeLayer& l : config_.sponges) {
      sponge_reference_.push_back(SpongeReference<Real>{
          static_cast<Real>(l.density), static_cast<Real>(l.velocity[0]),
          static_cast<Real>(l.velocity[1]), static_cast<Real>(l.velocity[2]), !l.relax_velocity});
    }

    for (auto* v : {&sponge_cell_, &fluid_cells_})
      v->shrink_to_fit();
    sponge_sigma_.shrink_to_fit();
    sponge_layer_.shrink_to_fit();
    run_sigma_.shrink_to_fit();
    runs_.shrink_to_fit();
    chunks_.shrink_to_fit();

    // Boundary links in both storage parities: the plain copies first, then the interpolated
    // links of SolidWall::InterpolatedBounceBack solids.
    std::vector<BoundaryLink> links =
        build_boundary_links(grid_, cell_type_, config_.faces, /*skip_plane_periodic=*/true);
    for (std::size_t s = 0; s < solids_.size(); ++s) {
      if (solids_[s].wall != SolidWall::InterpolatedBounceBack) continue;
      interpolate_wall_links(links, grid_, cell_type_, static_cast<int>(s) + 1, solids_[s].shape);
    }
    std::stable_partition(links.begin(), links.end(),
                          [](const BoundaryLink& l) { return l.second_weight == 0.0; });
    for (int p = 0; p < 2; ++p) {
      LinkTable& t = links_[p];
      t = LinkTable{};
      for (const BoundaryLink& l : links) {
        const std::int64_t x = grid_.index(l.cell), g = grid_.index(l.source_cell);
        // After the kernel of parity p the next step reads parity 1 - p.
        t.dst.push_back(incoming(1 - p, x, l.direction));
        t.src.push_back(post(p, g, l.source_direction));
        t.add.push_back(static_cast<Real>(l.add));
        if (l.second_weight != 0.0) {
          t.second.push_back(post(p, grid_.index(l.second_cell), l.second_direction));
          t.second_weight.push_back(static_cast<Real>(l.second_weight));
        }
        if (l.object > 0) {
          t.object_link.push_back(static_cast<std::int64_t>(t.dst.size() - 1));
          t.object.push_back(l.object);
          t.direction.push_back(l.direction);
        }
      }
      t.dst.shrink_to_fit();
      t.src.shrink_to_fit();
      t.add.shrink_to_fit();
    }
  }

  // Sponge cells (fluid cells within a layer, sorted by storage index) with the strength and
  // layer that act on them: the strongest layer wins where layers overlap (edges, corners).
  void classify_sponge_cells() {
    const GridSize& n = config_.size;
    sponge_cell_.clear();
    sponge_sigma_.clear();
    sponge_layer_.clear();
    if (config_.sponges.empty()) return;
    for (int z = 0; z < n.nz; ++z) {
      for (int y = 0; y < n.ny; ++y) {
        for (int x = 0; x < n.nx; ++x) {
          const std::int64_t i = grid_.index(x, y, z);
          if (cell_type_[static_cast<std::size_t>(i)] != 0) continue;
          const CellIndex c{x, y, z};
          double best = 0.0;
          int layer = -1;
          for (std::size_t s = 0; s < config_.sponges.size(); ++s) {
            const SpongeLayer& l = config_.sponges[s];
            const int face = static_cast<int>(l.face);
            const int axis = face / 2;
            const int d = (face % 2 == 0) ? c[static_cast<std::size_t>(axis)]
                                          : n[axis] - 1 - c[static_cast<std::size_t>(axis)];
            if (d >= l.thickness_cells) continue;
            const double ramp = 1.0 - (d + 0.5) / l.thickness_cells;
            const double sigma = l.strength * ramp * ramp;
            if (sigma > best) {
              best = sigma;
              layer = static_cast<int>(s);
            }
          }
          if (layer < 0) continue;
          sponge_cell_.push_back(i);
          sponge_sigma_.push_back(static_cast<Real>(best));
          sponge_layer_.push_back(layer);
        }
      }
    }
  }

  void forces_changed() override {
    const std::size_t count = forces_.size();
    forced_buffer_.assign(count * d3q19::kQ, Real(0));
    forced_force_.resize(3 * count);  // fx of all cells, then fy, then fz
    for (std::size_t m = 0; m < count; ++m) {
      for (std::size_t a = 0; a < 3; ++a)
        forced_force_[a * count + m] = static_cast<Real>(forces_[m].force[a]);
    }
    // A forced cell inside a sponge layer gets the sponge in its forced collision (the bulk
    // result that carried it is replaced).
    forced_in_sponge_.clear();
    forced_sponge_layer_.clear();
    forced_sponge_sigma_.clear();
    for (std::size_t m = 0; m < count; ++m) {
      const auto it = std::lower_bound(sponge_cell_.begin(), sponge_cell_.end(), force_index_[m]);
      if (it == sponge_cell_.end() || *it != force_index_[m]) continue;
      const auto s = static_cast<std::size_t>(it - sponge_cell_.begin());
      forced_in_sponge_.push_back(static_cast<std::int64_t>(m));
      forced_sponge_layer_.push_back(sponge_layer_[s]);
      forced_sponge_sigma_.push_back(sponge_sigma_[s]);
    }
  }

 private:
  // Links f[dst] = f[src] + add; the last second.size() of them are interpolated,
  // f[dst] = f[src] + second_weight (f[second] - f[src]) + add.
  struct LinkTable {
    std::vector<std::int64_t> dst, src;
    std::vector<Real> add;
    std::vector<std::int64_t> second;
    std::vector<Real> second_weight;
    std::vector<std::int64_t> object_link;
    std::vector<int> object, direction;
  };

  // Where the populations live (AA pattern; Bailey et al. 2009, Fig. 2). With parity = time
  // step mod 2, the incoming population k of cell i is at
  //   parity 0: slot (k, i)                       (natural layout)
  //   parity 1: slot (opposite(k), i - c_k)       (left there, swapped, by the even kernel)
  // The even kernel reads (k, i) and writes its result for direction k to (opposite(k), i);
  // the odd kernel reads (opposite(k), i - c_k) and writes to (k, i + c_k): each cell reads and
  // writes the same 19 slots, so the update is in place and thread-safe.
  std::int64_t incoming(int parity, std::int64_t i, int k) const {
    return incoming_offset_[parity][k] + i;
  }
  // Post-collision population k of cell i after the kernel of the given parity.
  std::int64_t post(int parity, std::int64_t i, int k) const {
    return post_offset_[parity][k] + i;
  }
  void tabulate_offsets() {
    const std::int64_t S = store_.stride();
    for (int k = 0; k < d3q19::kQ; ++k) {
      incoming_offset_[0][k] = k * S;
      incoming_offset_[1][k] = d3q19::opposite(k) * S - grid_.offset(k);
      post_offset_[0][k] = d3q19::opposite(k) * S;
      post_offset_[1][k] = k * S + grid_.offset(k);
    }
  }
  std::int64_t storage_of(std::size_t c) const {
    const GridSize& n = config_.size;
    const auto x = static_cast<int>(c % static_cast<std::size_t>(n.nx));
    const auto rest = c / static_cast<std::size_t>(n.nx);
    const auto y = static_cast<int>(rest % static_cast<std::size_t>(n.ny));
    const auto z = static_cast<int>(rest / static_cast<std::size_t>(n.ny));
    return grid_.index(x, y, z);
  }

  static constexpr std::int64_t kLine = 64 / static_cast<std::int64_t>(sizeof(Real));
  static constexpr std::int64_t kPrefetchLines = 8;  // 8 lines = 512 bytes ahead per stream

  template <bool kOdd, bool kSmagorinsky>
  ROTORCOUPLE_LBM_INLINE static void update(Real* const (&slot)[d3q19::kQ], std::int64_t c,
                                            const CollisionParameters<Real>& p) {
    Real in[d3q19::kQ], out[d3q19::kQ];
    load_cell<kOdd>(in, slot, c, std::make_index_sequence<d3q19::kQ>{});
    collide<Real, false, kSmagorinsky>(in, out, p, Real(0), Real(0), Real(0));
    store_cell<kOdd>(out, slot, c, std::make_index_sequence<d3q19::kQ>{});
  }
  // The same for a cell of a sponge layer: collision, then the layer's relaxation.
  template <bool kOdd, bool kSmagorinsky, bool kOwnVelocity>
  ROTORCOUPLE_LBM_INLINE static void update_sponge(Real* const (&slot)[d3q19::kQ], std::int64_t c,
                                                   const CollisionParameters<Real>& p, Real sigma,
                                                   Real rr, Real vx, Real vy, Real vz) {
    Real in[d3q19::kQ], out[d3q19::kQ];
    load_cell<kOdd>(in, slot, c, std::make_index_sequence<d3q19::kQ>{});
    HermiteState<Real> h =
        collide_moments<Real, false, kSmagorinsky>(in, p, Real(0), Real(0), Real(0));
    relax_toward<kOwnVelocity>(h, sigma, rr, vx, vy, vz);
    reconstruct(h, out);
    store_cell<kOdd>(out, slot, c, std::make_index_sequence<d3q19::kQ>{});
  }

  // Bulk collide-and-stream over every run; branch-free and vectorised.
  // The slots cell i owns in this step are (k, i) for the even kernel and (k, i + c_k) for the
  // odd kernel, k = 0..18: in both cases 19 streams contiguous in i.
  template <bool kOdd, bool kSmagorinsky>
  void bulk() {
    Real* const f = store_.data();
    Real* slot[d3q19::kQ];
    for (int k = 0; k < d3q19::kQ; ++k) {
      slot[k] = f + k * store_.stride() + (kOdd ? grid_.offset(k) : 0);
    }
    const GridSize& n = config_.size;
    const CollisionParameters<Real> p = params_;
    const int* const chunk_start = chunk_start_.data();
    const Chunk* const chunks = chunks_.data();
    const Run* const runs = runs_.data();
    const bool team = parallel(fluid_cells_.size());
    const bool x_periodic = config_.faces[0].type == BoundaryType::Periodic;
#pragma omp parallel for num_threads(threads_) schedule(static) if (team)
    for (int z = 0; z < n.nz; ++z) {
      for (int ch = chunk_start[z]; ch < chunk_start[z + 1]; ++ch) {
        for (int r = chunks[ch].first_run; r < chunks[ch].last_run; ++r) {
          const std::int64_t end = runs[r].end;
          std::int64_t c = runs[r].begin;
          if (runs[r].layer >= 0) {
            if (sponge_reference_[static_cast<std::size_t>(runs[r].layer)].own_velocity) {
              sponge_run<kOdd, kSmagorinsky, true>(slot, runs[r], p);
            } else {
              sponge_run<kOdd, kSmagorinsky, false>(slot, runs[r], p);
            }
            continue;
          }
          // One cache line of each of the 19 streams per block, fetched kPrefetchLines ahead:
          // the hardware prefetchers do not keep up with 19 concurrent streams (measured:
          // +50 % MLUPS from DRAM on this machine).
          for (; c + kLine <= end; c += kLine) {
            prefetch_cell(slot, c + kPrefetchLines * kLine, std::make_index_sequence<d3q19::kQ>{});
#pragma omp simd
            for (std::int64_t l = c; l < c + kLine; ++l)
              update<kOdd, kSmagorinsky>(slot, l, p);
          }
#pragma omp simd
          for (std::int64_t l = c; l < end; ++l)
            update<kOdd, kSmagorinsky>(slot, l, p);
        }
        if (!kOdd && x_periodic) {
          // Periodic x after the even kernel: fill the halo of these rows while they are in
          // cache (same copies as copy_periodic_planes).
          for (int y = chunks[ch].y0; y < chunks[ch].y1; ++y) {
            const std::int64_t row = grid_.index(0, y, z);
            for (int k = 1; k < d3q19::kQ; ++k) {
              const int cx = d3q19::kVelocity[static_cast<std::size_t>(k)][0];
              if (cx < 0) slot[k][row - 1] = slot[k][row + n.nx - 1];
              if (cx > 0) slot[k][row + n.nx] = slot[k][row];
            }
          }
        }
      }
    }
  }

  // A run of sponge cells of one layer: the bulk sweep with the sponge in the collision.
  template <bool kOdd, bool kSmagorinsky, bool kOwnVelocity>
  void sponge_run(Real* const (&slot)[d3q19::kQ], const Run& run,
                  const CollisionParameters<Real>& p) const {
    const SpongeReference<Real>& ref = sponge_reference_[static_cast<std::size_t>(run.layer)];
    const Real rr = ref.density, vx = ref.vx, vy = ref.vy, vz = ref.vz;
    const Real* const sigma = run_sigma_.data() + run.sigma_offset - run.begin;
    std::int64_t c = run.begin;
    for (; c + kLine <= run.end; c += kLine) {
      prefetch_cell(slot, c + kPrefetchLines * kLine, std::make_index_sequence<d3q19::kQ>{});
#pragma omp simd
      for (std::int64_t l = c; l < c + kLine; ++l)
        update_sponge<kOdd, kSmagorinsky, kOwnVelocity>(slot, l, p, sigma[l], rr, vx, vy, vz);
    }
#pragma omp simd
    for (std::int64_t l = c; l < run.end; ++l)
      update_sponge<kOdd, kSmagorinsky, kOwnVelocity>(slot, l, p, sigma[l], rr, vx, vy, vz);
  }

  // Pass 1: forced collisions of the forced cells from their incoming populations, vectorised
  // across cells (gathers); the buffer is direction-major, value k of forced cell m at
  // k * count + m. Forced cells inside a sponge layer (rare: a disk reaching into a layer) are
  // redone with the sponge afterwards.
  template <bool kSmagorinsky>
  void forced_collisions(int parity) {
    if (forces_.empty()) return;
    const Real* const f = store_.data();
    const auto count = static_cast<std::int64_t>(forces_.size());
    const std::int64_t* const index = force_index_.data();
    const Real* const fx = forced_force_.data();
    const Real* const fy = fx + count;
    const Real* const fz = fy + count;
    Real* const buffer = forced_buffer_.data();
    std::int64_t off[d3q19::kQ], stride[d3q19::kQ];
    for (int k = 0; k < d3q19::kQ; ++k) {
      off[k] = incoming_offset_[parity][k];
      stride[k] = k * count;
    }
    const CollisionParameters<Real> p = params_;
    const bool team = parallel(forces_.size(), 512);
#pragma omp parallel for simd num_threads(threads_) schedule(simd : static) if (team)
    for (std::int64_t m = 0; m < count; ++m) {
      Real in[d3q19::kQ], out[d3q19::kQ];
      gather_cell(in, f, off, index[m], std::make_index_sequence<d3q19::kQ>{});
      collide<Real, true, kSmagorinsky>(in, out, p, fx[m], fy[m], fz[m]);
      scatter_cell(out, buffer, stride, m, std::make_index_sequence<d3q19::kQ>{});
    }
    for (std::size_t s = 0; s < forced_in_sponge_.size(); ++s) {
      const std::int64_t m = forced_in_sponge_[s];
      const std::int64_t i = index[m];
      Real in[d3q19::kQ], out[d3q19::kQ];
      for (int k = 0; k < d3q19::kQ; ++k)
        in[k] = f[off[k] + i];
      HermiteState<Real> h = collide_moments<Real, true, kSmagorinsky>(in, p, fx[m], fy[m], fz[m]);
      const SpongeReference<Real>& ref =
          sponge_reference_[static_cast<std::size_t>(forced_sponge_layer_[s])];
      const Real sigma = forced_sponge_sigma_[s];
      if (ref.own_velocity) {
        relax_toward<true>(h, sigma, ref.density, ref.vx, ref.vy, ref.vz);
      } else {
        relax_toward<false>(h, sigma, ref.density, ref.vx, ref.vy, ref.vz);
      }
      reconstruct(h, out);
      for (int k = 0; k < d3q19::kQ; ++k)
        buffer[k * count + m] = out[k];
    }
  }

  // Pass 3: the forced result replaces the unforced bulk result in the forced cells.
  void store_forced(int parity) {
    if (forces_.empty()) return;
    Real* const f = store_.data();
    const auto count = static_cast<std::int64_t>(forces_.size());
    const std::int64_t* const index = force_index_.data();
    const Real* const buffer = forced_buffer_.data();
    std::int64_t off[d3q19::kQ], stride[d3q19::kQ];
    for (int k = 0; k < d3q19::kQ; ++k) {
      off[k] = post_offset_[parity][k];
      stride[k] = k * count;
    }
    const bool team = parallel(forces_.size(), 512);
#pragma omp parallel for simd num_threads(threads_) schedule(simd : static) if (team)
    for (std::int64_t m = 0; m < count; ++m) {
      Real v[d3q19::kQ];
      gather_cell(v, buffer, stride, m, std::make_index_sequence<d3q19::kQ>{});
      scatter_cell(v, f, off, index[m], std::make_index_sequence<d3q19::kQ>{});
    }
    if (parity == 0 && config_.faces[0].type == BoundaryType::Periodic) {
      for (std::int64_t m = 0; m < count; ++m)
        refresh_x_halo(index[m]);
    }
  }

  // bulk() filled the periodic x halo of each row right after the even kernel; a cell at either
  // x end whose populations a later pass (forcing, sponge) replaces must refresh its copy.
  void refresh_x_halo(std::int64_t i) {
    if (config_.faces[0].type != BoundaryType::Periodic) return;
    const int x = grid_.coordinates(i)[0], nx = config_.size.nx;
    if (x != 0 && x != nx - 1) return;
    Real* const f = store_.data();
    for (int k = 1; k < d3q19::kQ; ++k) {
      const int cx = d3q19::kVelocity[static_cast<std::size_t>(k)][0];
      Real* const a = f + k * store_.stride();
      if (cx < 0 && x == nx - 1) a[i - nx] = a[i];  // halo x = -1 <- x = nx - 1
      if (cx > 0 && x == 0) a[i + nx] = a[i];       // halo x = nx <- x = 0
    }
  }

  // Pass 4: fill the populations that streaming could not deliver. Sources are post-collision
  // slots of fluid cells and destinations are incoming slots of boundary links; the two sets
  // are disjoint, so the copies can run in any order.
  void fill_boundaries(int parity) {
    copy_periodic_planes(parity);
    Real* const f = store_.data();
    const LinkTable& t = links_[parity];
    const auto count = static_cast<std::int64_t>(t.dst.size());
    const std::int64_t* const dst = t.dst.data();
    const std::int64_t* const src = t.src.data();
    const Real* const add = t.add.data();
    const auto interpolated = static_cast<std::int64_t>(t.second.size());
    const std::int64_t plain = count - interpolated;
    const bool team = parallel(t.dst.size() / 4);
#pragma omp parallel for simd num_threads(threads_) schedule(static) if (team)
    for (std::int64_t l = 0; l < plain; ++l)
      f[dst[l]] = f[src[l]] + add[l];
    // Interpolated bounce-back; its sources are never link destinations (boundary.hpp).
    const std::int64_t* const second = t.second.data();
    const Real* const weight = t.second_weight.data();
#pragma omp simd
    for (std::int64_t m = 0; m < interpolated; ++m) {
      const std::int64_t l = plain + m;
      f[dst[l]] = f[src[l]] + weight[m] * (f[second[m]] - f[src[l]]) + add[l];
    }
    // Momentum exchange (Ladd 1994; Krueger et al. 2017, Eq. 11.8): each link onto a solid
    // gives it (f_out + f_in) c_out, f_out the population sent into the wall, f_in the one
    // returned. The stored populations are deviations from the weights (rest at rho = 1), so
    // this is the force of the gauge pressure and the shear: the reference pressure's part,
    // 2 w_i c_i per link, sums to zero over a closed surface, but not over the wetted part of a
    // solid that touches another one (a hub sphere on a fuselage box), where it would add
    // rho c_s^2 times the hidden area.
    for (auto& v : object_force_)
      v = Vec3{0, 0, 0};
    for (std::size_t m = 0; m < t.object_link.size(); ++m) {
      const auto l = static_cast<std::size_t>(t.object_link[m]);
      const int i = t.direction[m];
      const double sum = static_cast<double>(f[src[l]]) + static_cast<double>(f[dst[l]]);
      const auto& c = d3q19::kVelocity[static_cast<std::size_t>(i)];
      Vec3& F = object_force_[static_cast<std::size_t>(t.object[m])];
      for (std::size_t a = 0; a < 3; ++a)
        F[a] -= sum * c[a];  // c_out = -c_i
    }
  }

  // Periodic faces as whole-plane copies of the five populations that cross each face
  // (the single-face part of the periodic links; see build_boundary_links):
  //   after the even kernel (parity 0), halo plane <- opposite interior plane, in the arrays k
  //   whose c_k points out of the low face into the halo (c_k[a] = -1 for the low halo);
  //   after the odd kernel (parity 1), interior plane <- opposite halo plane, in the arrays k
  //   with c_k[a] = +1 for the low face (the kernel wrote them past the high face).
  void copy_periodic_planes(int parity) {
    const GridSize& n = config_.size;
    struct PlaneCopy {
      int array, axis, dst_coord, src_coord;
    };
    PlaneCopy copies[3 * 2 * 5];
    int count = 0;
    std::size_t values = 0;
    // After the even kernel the x faces are already done, row by row, inside bulk().
    for (int a = parity == 0 ? 1 : 0; a < 3; ++a) {
      if (config_.faces[static_cast<std::size_t>(2 * a)].type != BoundaryType::Periodic) continue;
      for (int side = 0; side < 2; ++side) {  // 0: low face receives, 1: high face receives
        const int into = side == 0 ? 1 : -1;  // c_i[a] of the populations entering this face
        int dst_coord, src_coord, sign;
        if (parity == 0) {
          dst_coord = side == 0 ? -1 : n[a];
          src_coord = side == 0 ? n[a] - 1 : 0;
          sign = -into;  // arrays hold opposite(i)
        } else {
          dst_coord = side == 0 ? 0 : n[a] - 1;
          src_coord = side == 0 ? n[a] : -1;
          sign = into;
        }
        for (int k = 1; k < d3q19::kQ; ++k) {
          if (d3q19::kVelocity[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)] != sign)
            continue;
          copies[count++] = {k, a, dst_coord, src_coord};
          values += static_cast<std::size_t>(n.cells() / n[a]);
        }
      }
    }
    if (count == 0) return;
    // All copies write different slots, so one thread team runs them all without barriers.
    const bool team = parallel(values);
#pragma omp parallel num_threads(threads_) if (team)
    for (int m = 0; m < count; ++m)
      copy_plane(copies[m].array, copies[m].axis, copies[m].dst_coord, copies[m].src_coord);
  }

  // Plane `dst_coord` <- plane `src_coord` of population array `array` along `axis` (interior
  // range of the other two axes); work-shared when called inside a parallel region.
  void copy_plane(int array, int axis, int dst_coord, int src_coord) {
    const GridSize& n = config_.size;
    Real* const f = store_.data() + array * store_.stride();
    const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;  // the two other axes, b < c
    CellIndex d0{0, 0, 0}, s0{0, 0, 0};
    d0[static_cast<std::size_t>(axis)] = dst_coord;
    s0[static_cast<std::size_t>(axis)] = src_coord;
    const std::int64_t shift = grid_.index(s0) - grid_.index(d0);
    const std::int64_t step = grid_.offset(b == 0 ? 1 : 3);  // +1 along axis b
    const int nc = n[c], nb = n[b];
#pragma omp for schedule(static) nowait
    for (int jc = 0; jc < nc; ++jc) {
      CellIndex start = d0;
      start[static_cast<std::size_t>(c)] = jc;
      const std::int64_t row = grid_.index(start);
      for (int jb = 0; jb < nb; ++jb) {
        const std::int64_t i = row + jb * step;
        f[i] = f[i + shift];
      }
    }
  }

  // Fork a thread team only for loops long enough to pay for it (about 10 us per region).
  bool parallel(std::size_t items, std::size_t minimum = 16384) const {
    return threads_ > 1 && items >= minimum;
  }

  int threads_;
  PopulationStore<Real> store_;
  std::int64_t incoming_offset_[2][d3q19::kQ] = {};  // incoming(parity, i, k) - i
  std::int64_t post_offset_[2][d3q19::kQ] = {};      // post(parity, i, k) - i
  CollisionParameters<Real> params_;
  std::vector<int> chunk_start_;  // chunks of plane z: [chunk_start_[z], chunk_start_[z + 1])
  std::vector<Chunk> chunks_;
  std::vector<Run> runs_;
  std::vector<std::int64_t> fluid_cells_;
  LinkTable links_[2];
  std::vector<std::int64_t> sponge_cell_;  // sorted storage indices of the sponge cells
  std::vector<Real> sponge_sigma_;
  std::vector<int> sponge_layer_;
  std::vector<Real> run_sigma_;  // sigma of the cells of the sponge runs (Run::sigma_offset)
  std::vector<SpongeReference<Real>> sponge_reference_;  // per layer
  std::vector<Real> forced_force_;                       // forces_ as Real, fx | fy | fz
  std::vector<std::int64_t> forced_in_sponge_;           // forced cells (m) inside a layer
  std::vector<int> forced_sponge_layer_;                 // ... their layer
  std::vector<Real> forced_sponge_sigma_;                // ... and strength
  std::vector<Real> forced_buffer_;
};

}  // namespace

std::unique_ptr<Solver> make_aa_solver(const SolverConfig& config) {
  if (config.precision == Precision::Double) return std::make_unique<SolverImpl<double>>(config);
  return std::make_unique<SolverImpl<float>>(config);
}

}  // namespace rotorcouple::lbm
