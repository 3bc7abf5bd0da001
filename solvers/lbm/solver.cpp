#include "solvers/lbm/solver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "solvers/lbm/aa_solver.hpp"
#include "solvers/lbm/lbm_error.hpp"
#include "solvers/lbm/restart_file.hpp"

namespace rotorcouple::lbm {

std::string to_string(Precision precision) {
  return precision == Precision::Double ? "double" : "float";
}
int bytes_per_value(Precision precision) {
  return precision == Precision::Double ? 8 : 4;
}

namespace {

constexpr std::uint8_t kHalo = 255;
constexpr int kMaxObjects = 254;

void validate(const SolverConfig& c) {
  auto bad = [](const std::string& key, const std::string& value, const std::string& expected) {
    throw LbmInputError("", "SolverConfig." + key, value, expected);
  };
  for (int a = 0; a < 3; ++a) {
    if (c.size[a] < 1) {
      bad(std::string("size.n") + "xyz"[a], std::to_string(c.size[a]), "at least 1 cell");
    }
  }
  if (c.size.cells() > (std::int64_t{1} << 31)) {
    bad("size", std::to_string(c.size.cells()) + " cells", "at most 2^31 cells");
  }
  if (!(c.relaxation_time > 0.5) || !std::isfinite(c.relaxation_time)) {
    bad("relaxation_time", round_trip_text(c.relaxation_time),
        "tau > 0.5 (lattice viscosity (tau-1/2)/3)");
  }
  if (!(c.smagorinsky_constant >= 0.0) || c.smagorinsky_constant > 1.0) {
    bad("smagorinsky_constant", round_trip_text(c.smagorinsky_constant),
        "0 <= C_s <= 1 (usual 0.1-0.17)");
  }
  if (c.threads < 0) bad("threads", std::to_string(c.threads), "0 (OpenMP default) or more");
  if (c.divergence_check_interval < 0) {
    bad("divergence_check_interval", std::to_string(c.divergence_check_interval), ">= 0");
  }
  if (!(c.min_density > 0.0 && c.max_density > c.min_density)) {
    bad("min_density/max_density",
        round_trip_text(c.min_density) + "/" + round_trip_text(c.max_density),
        "0 < min_density < max_density");
  }
  for (int a = 0; a < 3; ++a) {
    const bool lo = c.faces[static_cast<std::size_t>(2 * a)].type == BoundaryType::Periodic;
    const bool hi = c.faces[static_cast<std::size_t>(2 * a + 1)].type == BoundaryType::Periodic;
    if (lo != hi) {
      bad("faces[" + to_string(static_cast<Face>(2 * a + (lo ? 1 : 0))) + "]",
          to_string(c.faces[static_cast<std::size_t>(2 * a + (lo ? 1 : 0))].type),
          "periodic, because the opposite face is periodic (periodic faces come in pairs)");
    }
  }
  for (std::size_t s = 0; s < c.sponges.size(); ++s) {
    const SpongeLayer& l = c.sponges[s];
    const std::string key = "sponges[" + std::to_string(s) + "]";
    const int axis = static_cast<int>(l.face) / 2;
    if (l.thickness_cells < 1 || l.thickness_cells > c.size[axis]) {
      bad(key + ".thickness_cells", std::to_string(l.thickness_cells),
          "1 to " + std::to_string(c.size[axis]) + " cells");
    }
    if (!(l.strength > 0.0 && l.strength <= 1.0)) {
      bad(key + ".strength", round_trip_text(l.strength),
          "0 < strength <= 1 (relaxation per step)");
    }
    if (!(l.density > 0.0)) bad(key + ".density", round_trip_text(l.density), "a density > 0");
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Base class: geometry, forces, sampling, restart.

Solver::Solver(const SolverConfig& config) : config_(config), grid_(config.size) {
  cell_type_.assign(static_cast<std::size_t>(grid_.storage_cells()), kHalo);
  const GridSize& n = config_.size;
  for (int z = 0; z < n.nz; ++z) {
    for (int y = 0; y < n.ny; ++y) {
      for (int x = 0; x < n.nx; ++x)
        cell_type_[static_cast<std::size_t>(grid_.index(x, y, z))] = 0;
    }
  }
  object_force_.assign(1, Vec3{0, 0, 0});
}

int Solver::add_solid(const Shape& shape, SolidWall wall) {
  if (objects_ >= kMaxObjects) {
    throw LbmInputError("", "solids", std::to_string(objects_ + 1) + " objects",
                        "at most " + std::to_string(kMaxObjects) + " solid objects");
  }
  const int id = ++objects_;
  const GridSize& n = config_.size;
  for (int z = 0; z < n.nz; ++z) {
    for (int y = 0; y < n.ny; ++y) {
      for (int x = 0; x < n.nx; ++x) {
        auto& t = cell_type_[static_cast<std::size_t>(grid_.index(x, y, z))];
        if (t == 0 && contains(shape, Vec3{double(x), double(y), double(z)})) {
          t = static_cast<std::uint8_t>(id);
        }
      }
    }
  }
  solids_.push_back(Solid{shape, wall});
  object_force_.assign(static_cast<std::size_t>(objects_ + 1), Vec3{0, 0, 0});
  // Forces on cells that became solid are dropped: a solid takes no body force.
  std::vector<CellForce> kept;
  for (const CellForce& f : forces_) {
    if (is_fluid(f.cell)) kept.push_back(f);
  }
  geometry_changed();
  set_forces(kept);
  return id;
}

std::int64_t Solver::object_cells(int id) const {
  if (id < 1 || id > objects_) return 0;
  return std::count(cell_type_.begin(), cell_type_.end(), static_cast<std::uint8_t>(id));
}

bool Solver::is_fluid(const CellIndex& cell) const {
  return grid_.interior(cell) && cell_type_[static_cast<std::size_t>(grid_.index(cell))] == 0;
}

void Solver::initialize_uniform(double density, const Vec3& velocity) {
  initialize([&](const CellIndex&) { return FlowSample{density, velocity}; });
}

void Solver::set_forces(std::span<const CellForce> forces) {
  std::vector<std::pair<std::int64_t, CellForce>>& sorted = force_scratch_;
  sorted.clear();
  sorted.reserve(forces.size());
  for (std::size_t n = 0; n < forces.size(); ++n) {
    const CellForce& f = forces[n];
    if (!is_fluid(f.cell)) {
      throw LbmInputError("", "forces[" + std::to_string(n) + "].cell",
                          "(" + std::to_string(f.cell[0]) + ", " + std::to_string(f.cell[1]) +
                              ", " + std::to_string(f.cell[2]) + ")",
                          "a fluid cell inside the box");
    }
    for (double v : f.force) {
      if (!std::isfinite(v)) {
        throw LbmInputError("", "forces[" + std::to_string(n) + "].force", round_trip_text(v),
                            "a finite force");
      }
    }
    sorted.emplace_back(grid_.index(f.cell), f);
  }
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  forces_.clear();
  force_index_.clear();
  for (const auto& [index, f] : sorted) {
    if (!force_index_.empty() && force_index_.back() == index) {
      for (int a = 0; a < 3; ++a)
        forces_.back().force[static_cast<std::size_t>(a)] += f.force[static_cast<std::size_t>(a)];
    } else {
      force_index_.push_back(index);
      forces_.push_back(f);
    }
  }
  forces_changed();
}

void Solver::clear_forces() {
  set_forces({});
}

const CellForce* Solver::find_force(std::int64_t storage_index) const {
  const auto it = std::lower_bound(force_index_.begin(), force_index_.end(), storage_index);
  if (it == force_index_.end() || *it != storage_index) return nullptr;
  return &forces_[static_cast<std::size_t>(it - force_index_.begin())];
}

void Solver::step(int n, bool check_last) {
  for (int s = 0; s < n; ++s) {
    advance_one();
    ++step_;
    const int interval = config_.divergence_check_interval;
    if (interval > 0 && (step_ % interval == 0 || (check_last && s == n - 1))) check_divergence();
  }
}

FlowSample Solver::sample(const Vec3& point) const {
  const GridSize& n = config_.size;
  std::array<int, 3> lo{};
  std::array<double, 3> t{};
  for (int a = 0; a < 3; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    const bool periodic = config_.faces[2 * ua].type == BoundaryType::Periodic;
    double p = point[ua];
    if (!std::isfinite(p) || (!periodic && (p < 0.0 || p > n[a] - 1))) {
      std::ostringstream s;
      s << "sample point (" << point[0] << ", " << point[1] << ", " << point[2]
        << ") lies outside the cell-centre range [0, " << n[a] - 1 << "] on axis "
        << "xyz"[a];
      throw std::out_of_range(s.str());
    }
    if (periodic) p -= std::floor(p / n[a]) * n[a];
    lo[ua] = std::min(static_cast<int>(std::floor(p)), periodic ? n[a] - 1 : std::max(n[a] - 2, 0));
    t[ua] = p - lo[ua];
  }
  FlowSample result{0.0, {0.0, 0.0, 0.0}};
  for (int corner = 0; corner < 8; ++corner) {
    CellIndex c{};
    double weight = 1.0;
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const int up = (corner >> a) & 1;
      c[ua] = lo[ua] + up;
      if (c[ua] >= n[a]) c[ua] -= n[a];  // periodic wrap (non-periodic: t = 0 there)
      weight *= up ? t[ua] : 1.0 - t[ua];
    }
    if (weight == 0.0) continue;
    FlowSample s{1.0, {0.0, 0.0, 0.0}};
    if (is_fluid(c)) s = cell_state(c);
    result.density += weight * s.density;
    for (std::size_t a = 0; a < 3; ++a)
      result.velocity[a] += weight * s.velocity[a];
  }
  return result;
}

FlowSnapshot Solver::snapshot() const {
  const GridSize& n = config_.size;
  FlowSnapshot s;
  s.size = n;
  s.step = step_;
  const auto cells = static_cast<std::size_t>(n.cells());
  s.density.assign(cells, 1.0);
  s.velocity.assign(cells, Vec3{0, 0, 0});
  s.cell_type.assign(cells, 0);
  for (int z = 0; z < n.nz; ++z) {
    for (int y = 0; y < n.ny; ++y) {
      for (int x = 0; x < n.nx; ++x) {
        const auto c =
            static_cast<std::size_t>(x + n.nx * (y + static_cast<std::int64_t>(n.ny) * z));
        s.cell_type[c] = cell_type_[static_cast<std::size_t>(grid_.index(x, y, z))];
        if (s.cell_type[c] != 0) continue;
        const FlowSample f = cell_state({x, y, z});
        s.density[c] = f.density;
        s.velocity[c] = f.velocity;
      }
    }
  }
  return s;
}

Vec3 Solver::object_force(int id) const {
  if (id < 1 || id > objects_) {
    throw std::out_of_range("solid object id " + std::to_string(id) + " does not exist (1.." +
                            std::to_string(objects_) + ")");
  }
  return object_force_[static_cast<std::size_t>(id)];
}

namespace {
std::uint64_t geometry_checksum(const Grid& grid, const std::vector<std::uint8_t>& cell_type) {
  std::uint64_t h = fnv1a64(nullptr, 0);
  const GridSize& n = grid.size();
  for (int z = 0; z < n.nz; ++z) {
    for (int y = 0; y < n.ny; ++y) {
      h = fnv1a64(&cell_type[static_cast<std::size_t>(grid.index(0, y, z))],
                  static_cast<std::size_t>(n.nx), h);
    }
  }
  return h;
}
}  // namespace

void Solver::save_restart(const std::filesystem::path& path) const {
  RestartHeader h{config_.size, bytes_per_value(config_.precision), step_,
                  geometry_checksum(grid_, cell_type_)};
  write_restart_file(path, h, export_populations());
}

void Solver::load_restart(const std::filesystem::path& path) {
  RestartHeader h{config_.size, bytes_per_value(config_.precision), 0,
                  geometry_checksum(grid_, cell_type_)};
  std::int64_t step = 0;
  const std::vector<double> populations = read_restart_file(path, h, step);
  step_ = step;  // the storage layout of the AA pattern follows the step parity
  import_populations(populations);
}

std::unique_ptr<Solver> Solver::create(const SolverConfig& config) {
  validate(config);
  return make_aa_solver(config);
}

}  // namespace rotorcouple::lbm
