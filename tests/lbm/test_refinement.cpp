// Local grid refinement (solvers/lbm/refinement.hpp): conservation across the interface,
// Guo forcing on every level, a shear wave across the interface against its analytic decay
// (order under refinement, agreement with a uniform fine lattice) and a pressure pulse crossing
// the interface (reflection against a uniform fine lattice).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <vector>

#include "solvers/lbm/lbm_error.hpp"
#include "solvers/lbm/refinement.hpp"

namespace lbm = rotorcouple::lbm;

namespace {

// Periodic level-0 box of n0 cells with the given nested boxes.
lbm::RefinedConfig periodic_config(lbm::GridSize n0, double tau, std::vector<lbm::CellBox> boxes,
                                   double smagorinsky = 0.0) {
  lbm::RefinedConfig c;
  c.coarse.size = n0;
  c.coarse.relaxation_time = tau;
  c.coarse.smagorinsky_constant = smagorinsky;
  c.coarse.threads = 1;
  c.boxes = std::move(boxes);
  return c;
}

// The same acceleration in every fluid cell of every level: F_l = F_0 / 2^l per cell and step
// of level l (Delta t^2 / Delta x scaling, refinement.hpp).
void set_body_force(lbm::RefinedLattice& lattice, const lbm::Vec3& force0) {
  double scale = 1.0;
  for (int l = 0; l < lattice.levels(); ++l) {
    const lbm::Solver& s = lattice.level(l);
    const lbm::GridSize& n = s.config().size;
    std::vector<lbm::CellForce> forces;
    for (int z = 0; z < n.nz; ++z)
      for (int y = 0; y < n.ny; ++y)
        for (int x = 0; x < n.nx; ++x)
          if (s.is_fluid({x, y, z}))
            forces.push_back(
                {{x, y, z}, {scale * force0[0], scale * force0[1], scale * force0[2]}});
    lattice.set_forces(l, forces);
    scale *= 0.5;
  }
}

// Fluid volume of all levels in level-0 cells.
double fluid_volume(const lbm::RefinedLattice& lattice) {
  double v = 0.0, cell = 1.0;
  for (int l = 0; l < lattice.levels(); ++l) {
    const lbm::Solver& s = lattice.level(l);
    const lbm::GridSize& n = s.config().size;
    std::int64_t fluid = 0;
    for (int z = 0; z < n.nz; ++z)
      for (int y = 0; y < n.ny; ++y)
        for (int x = 0; x < n.nx; ++x)
          fluid += s.is_fluid({x, y, z}) ? 1 : 0;
    v += cell * static_cast<double>(fluid);
    cell /= 8.0;
  }
  return v;
}

lbm::FlowSample wavy_state(const lbm::Vec3& p) {
  return lbm::FlowSample{1.0 + 0.01 * std::sin(0.4 * p[0] + 0.3 * p[2]),
                         {0.04 * std::sin(0.35 * p[1]), 0.03 * std::cos(0.3 * p[2] + 0.2 * p[0]),
                          0.02 * std::sin(0.25 * p[0])}};
}

}  // namespace

TEST(LbmRefinement, RelaxationTimeKeepsThePhysicalViscosity) {
  // nu_lattice = (tau - 1/2)/3 doubles per level under acoustic scaling (dt/dx^2 x 2).
  EXPECT_DOUBLE_EQ(lbm::RefinedLattice::relaxation_time(0.8, 0), 0.8);
  EXPECT_DOUBLE_EQ(lbm::RefinedLattice::relaxation_time(0.8, 1), 1.1);
  EXPECT_DOUBLE_EQ(lbm::RefinedLattice::relaxation_time(0.51, 2), 0.54);
}

TEST(LbmRefinement, CoordinatesOfTheLevelsAreNestedCellCentres) {
  lbm::RefinedLattice lattice(periodic_config({16, 16, 16}, 0.8, {{{4, 5, 6}, {10, 11, 12}}}));
  // Fine cell 0 of the box starting at coarse cell 4 has its centre a quarter cell below it.
  const lbm::Vec3 p = lattice.coarse_coordinates(1, {0, 1, 2});
  EXPECT_DOUBLE_EQ(p[0], 3.75);
  EXPECT_DOUBLE_EQ(p[1], 4.75 + 0.5);
  EXPECT_DOUBLE_EQ(p[2], 5.75 + 1.0);
  const lbm::Vec3 q = lattice.level_coordinates(1, p);
  EXPECT_DOUBLE_EQ(q[0], 0.0);
  EXPECT_DOUBLE_EQ(q[1], 1.0);
  EXPECT_DOUBLE_EQ(q[2], 2.0);
  EXPECT_EQ(lattice.finest_level_at({7.0, 8.0, 9.0}), 1);
  EXPECT_EQ(lattice.finest_level_at({3.5, 8.0, 9.0}), 0);
  EXPECT_EQ(lattice.level(1).config().size.nx, 12);
  EXPECT_DOUBLE_EQ(lattice.level(1).config().relaxation_time, 1.1);
  EXPECT_FALSE(lattice.level(0).is_fluid({4, 5, 6}));  // covered: a solid of level 0
  EXPECT_TRUE(lattice.level(0).is_fluid({3, 5, 6}));
}

TEST(LbmRefinement, BadBoxesAreRejectedWithTheirLocation) {
  auto expect_rejected = [](std::vector<lbm::CellBox> boxes, const std::string& key) {
    try {
      lbm::RefinedLattice lattice(periodic_config({16, 16, 16}, 0.8, std::move(boxes)));
      ADD_FAILURE() << "accepted " << key;
    } catch (const lbm::LbmInputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_rejected({{{1, 4, 4}, {8, 8, 8}}}, "RefinedConfig.boxes[0]");  // too close to a face
  expect_rejected({{{4, 4, 4}, {8, 4, 8}}}, "RefinedConfig.boxes[0]");  // empty
  expect_rejected({{{4, 4, 4}, {12, 12, 12}}, {{0, 4, 4}, {8, 8, 8}}},  // nested box at the
                  "RefinedConfig.boxes[1]");                            // fine level's face
}

TEST(LbmRefinement, MassIsConservedToRoundingAcrossTheInterface) {
  // Periodic box, an off-centre fine box (faces, edges and corners of the interface all
  // crossed by the flow), a wavy start, a body force on every level and the Smagorinsky model:
  // every population that crosses the interface is moved, never created (refinement.hpp), so
  // only rounding can change the mass. 2000 level-0 steps (4000 fine). total_mass() is the
  // fluid volume plus the sum of f - w, so a change below half an ulp of the total (1.7e-16
  // relative here) prints as 0; the bound allows 1e-12 (the requirement).
  lbm::RefinedLattice lattice(
      periodic_config({16, 14, 12}, 0.52, {{{3, 4, 2}, {11, 9, 8}}}, /*smagorinsky=*/0.15));
  lattice.initialize(wavy_state);
  set_body_force(lattice, {2e-5, -1e-5, 5e-6});
  const double m0 = lattice.total_mass();
  const double fine0 = lattice.level(1).total_mass() / 8.0;
  lattice.step(2000);
  const double drift = std::abs(lattice.total_mass() - m0) / m0;
  // Mass does move between the levels (the flow crosses the interface), so the test is not
  // passed by levels that do not talk to each other.
  const double moved = std::abs(lattice.level(1).total_mass() / 8.0 - fine0) / m0;
  std::cout << "refined box, 2000 steps: relative mass change " << drift
            << ", moved between the levels " << moved << "\n";
  EXPECT_LT(drift, 1e-12);
  EXPECT_GT(moved, 1e-7);
}

TEST(LbmRefinement, TwoNestedLevelsConserveMassAndTakeExactlyTheBodyForce) {
  // Three levels (0, 1, 2). Guo forcing adds F_l per cell and step of level l; with
  // F_l = F_0 / 2^l, a level-l cell (volume 8^-l) gains 2^l F_l 8^-l = F_0 8^-l per level-0
  // step, so the total momentum grows by V F_0 per level-0 step, V the fluid volume in level-0
  // cells, exactly (the interface moves momentum as it moves mass).
  lbm::RefinedLattice lattice(periodic_config(
      {18, 18, 18}, 0.55, {{{4, 5, 4}, {13, 13, 12}}, {{3, 3, 4}, {12, 11, 12}}}, 0.1));
  ASSERT_EQ(lattice.levels(), 3);
  lattice.initialize(wavy_state);
  const lbm::Vec3 F{3e-6, 1e-6, -2e-6};
  set_body_force(lattice, F);
  const double m0 = lattice.total_mass();
  lattice.step(20);
  const lbm::Vec3 p1 = lattice.total_momentum();
  lattice.step(300);
  const lbm::Vec3 p2 = lattice.total_momentum();
  const double drift = std::abs(lattice.total_mass() - m0) / m0;
  std::cout << "three levels, 320 steps: relative mass change " << drift << "\n";
  EXPECT_LT(drift, 1e-12);
  const double V = fluid_volume(lattice);
  for (std::size_t a = 0; a < 3; ++a) {
    const double expected = 300.0 * V * F[a];
    // Rounding of sums of ~1e5 momenta of order 1e-2: 1e-12 absolute is generous.
    EXPECT_NEAR(p2[a] - p1[a], expected, 1e-12 + 1e-10 * std::abs(expected)) << "axis " << a;
  }
}

TEST(LbmRefinement, RestartRoundTripIsExactAndAUniformFileDoesNotLoad) {
  const auto dir = std::filesystem::temp_directory_path() / "rotorcouple_refinement_restart";
  std::filesystem::create_directories(dir);
  const auto path = dir / "lattice.rclbm";
  const lbm::RefinedConfig config = periodic_config({12, 12, 12}, 0.6, {{{3, 3, 3}, {9, 8, 9}}});
  lbm::RefinedLattice a(config);
  a.initialize(wavy_state);
  a.step(7);
  a.save_restart(path);
  ASSERT_TRUE(std::filesystem::exists(lbm::RefinedLattice::level_path(path, 1)));
  lbm::RefinedLattice b(config);
  b.load_restart(path);
  EXPECT_EQ(b.time_step(), 7);
  EXPECT_EQ(b.level(1).time_step(), 14);
  a.step(5);
  b.step(5);
  for (int l = 0; l < 2; ++l)
    EXPECT_EQ(a.level(l).export_populations(), b.level(l).export_populations()) << "level " << l;
  // A uniform lattice of the same level-0 size: its geometry (no covered box) differs.
  lbm::SolverConfig uniform = config.coarse;
  auto u = lbm::Solver::create(uniform);
  u->save_restart(dir / "uniform.rclbm");
  lbm::RefinedLattice c(config);
  EXPECT_THROW(c.load_restart(dir / "uniform.rclbm"), lbm::LbmInputError);
  std::filesystem::remove_all(dir);
}

namespace {

// Decaying shear wave u_x = U sin(k y) exp(-nu k^2 t), k = 2 pi / L, an exact solution of the
// incompressible Navier-Stokes equations (u . grad u = 0), in a periodic box of L^3 level-0
// cells. With a fine box the wave's shear crosses the interface on the y faces and runs along
// it on the x and z faces.
struct ShearWave {
  int L = 16;
  double tau = 0.8;
  double U = 0.02;
  double k() const { return 2.0 * std::numbers::pi / L; }
  double nu() const { return (tau - 0.5) / 3.0; }  // level-0 lattice units
  double exact(double y0, double t0) const {
    return U * std::sin(k() * y0) * std::exp(-nu() * k() * k() * t0);
  }
  // Half the decay time ln 2 / (nu k^2), rounded to whole level-0 steps.
  int steps() const { return static_cast<int>(std::lround(std::log(2.0) / (nu() * k() * k()))); }
};

// Relative L2 error (volume-weighted over every fluid cell of every level) after sw.steps().
double refined_shear_wave_error(const ShearWave& sw, bool refined) {
  std::vector<lbm::CellBox> boxes;
  if (refined)
    boxes.push_back({{sw.L / 4, sw.L / 4, sw.L / 4}, {3 * sw.L / 4, 3 * sw.L / 4, 5 * sw.L / 8}});
  lbm::RefinedLattice lattice(periodic_config({sw.L, sw.L, sw.L}, sw.tau, boxes));
  lattice.initialize([&](const lbm::Vec3& p) {
    return lbm::FlowSample{1.0, {sw.exact(p[1], 0.0), 0.0, 0.0}};
  });
  const int steps = sw.steps();
  lattice.step(steps);
  double err2 = 0.0, ref2 = 0.0, volume = 1.0;
  for (int l = 0; l < lattice.levels(); ++l) {
    const lbm::Solver& s = lattice.level(l);
    const lbm::GridSize& n = s.config().size;
    for (int z = 0; z < n.nz; ++z)
      for (int y = 0; y < n.ny; ++y)
        for (int x = 0; x < n.nx; ++x) {
          if (!s.is_fluid({x, y, z})) continue;
          const double exact = sw.exact(lattice.coarse_coordinates(l, {x, y, z})[1], steps);
          const double u = s.cell_state({x, y, z}).velocity[0];
          err2 += volume * (u - exact) * (u - exact);
          ref2 += volume * exact * exact;
        }
    volume /= 8.0;
  }
  return std::sqrt(err2 / ref2);
}

}  // namespace

TEST(LbmRefinement, ShearWaveAcrossTheInterfaceConvergesUnderRefinement) {
  // Diffusive scaling: tau fixed (0.8 on level 0, 1.1 on level 1), U ~ 1/L, same physical time.
  // The uniform lattice is second order (error ratio 4 per halving). The explosion copies
  // coarse post-collision populations unchanged into the fine ghost cells (what keeps the mass
  // exact, refinement.hpp), so their non-equilibrium part is that of the coarse level: the
  // post-collision stress a = -2 rho cs^2 (tau - 1) S dt differs between the levels by
  // rho cs^2 S dt_0 / 2 whatever tau (tau_1 - 1 = 2 (tau_0 - 3/4)). That is an O(dx) error of
  // the populations in the interface layer, so the scheme is first order there and the global
  // L2 error converges at an order between 1 and 2. Measured (docs/lbm.md "Grid refinement"):
  // refined 1.80e-2 / 7.08e-3 (ratio 2.54), uniform 9.61e-3 / 2.41e-3 (ratio 3.99).
  // Asserted: at least first order (ratio >= 2.2, i.e. order >= 1.14) and an error within 3.5 x
  // that of the uniform coarse lattice at both resolutions (measured 1.9 x and 2.9 x).
  ShearWave c16{16, 0.8, 0.02};
  ShearWave c32{32, 0.8, 0.01};
  const double r16 = refined_shear_wave_error(c16, true);
  const double r32 = refined_shear_wave_error(c32, true);
  const double u16 = refined_shear_wave_error(c16, false);
  const double u32 = refined_shear_wave_error(c32, false);
  std::cout << "shear wave relative L2 error: refined L=16 " << r16 << ", L=32 " << r32
            << " (ratio " << r16 / r32 << "); uniform L=16 " << u16 << ", L=32 " << u32
            << " (ratio " << u16 / u32 << ")\n";
  EXPECT_GE(u16 / u32, 3.5);
  EXPECT_GE(r16 / r32, 2.2);
  EXPECT_LT(r16, 3.5 * u16);
  EXPECT_LT(r32, 3.5 * u32);
}

namespace {

// A right-going plane acoustic pulse, rho' = A g(x), u_x = c_s rho' (simple wave), in a
// periodic box 64 x 16 x 16 (level 0); with refinement, the fine box x 28..44, y 4..12,
// z 4..12 lies in its way. tau = 0.51 (0.52 on level 1): little damping.
constexpr double kPulseAmplitude = 1e-3;
constexpr double kPulseWidth = 2.5;  // Gaussian sigma, level-0 cells
constexpr double kPulseStart = 8.0;  // centre at t = 0

lbm::FlowSample pulse_state(const lbm::Vec3& p) {
  const double d = (p[0] - kPulseStart) / kPulseWidth;
  const double rho1 = kPulseAmplitude * std::exp(-0.5 * d * d);
  return lbm::FlowSample{1.0 + rho1, {std::sqrt(lbm::d3q19::kCs2) * rho1, 0.0, 0.0}};
}

}  // namespace

TEST(LbmRefinement, PressurePulseCrossesTheInterfaceWithLittleReflection) {
  // Reference: the uniform level-0 lattice, which the refined one equals until the pulse
  // reaches the fine box (same kernel, same cells). When the pulse centre is in the middle of
  // the box (t = 48, x = 35.7), whatever differs to the left of the box (x < 24, 4.7 sigma
  // behind the pulse) was sent back by the interface. Measured (printed): docs/lbm.md "Grid
  // refinement"; asserted below 2 % of the pulse amplitude (the outflow sponges are held to 5 %).
  const lbm::GridSize n0{64, 16, 16};
  const lbm::CellBox box{{28, 4, 4}, {44, 12, 12}};
  lbm::RefinedLattice refined(periodic_config(n0, 0.51, {box}));
  refined.initialize(pulse_state);
  lbm::SolverConfig uc = periodic_config(n0, 0.51, {}).coarse;
  auto uniform = lbm::Solver::create(uc);
  uniform->initialize([](const lbm::CellIndex& c) {
    return pulse_state({double(c[0]), double(c[1]), double(c[2])});
  });
  refined.step(48);
  uniform->step(48);
  double reflected = 0.0;
  for (int z = 0; z < n0.nz; ++z)
    for (int y = 0; y < n0.ny; ++y)
      for (int x = 0; x < 24; ++x) {
        const double a = refined.level(0).cell_state({x, y, z}).density;
        const double b = uniform->cell_state({x, y, z}).density;
        reflected = std::max(reflected, std::abs(a - b) / kPulseAmplitude);
      }
  // The pulse inside the fine box against the uniform lattice's at the same place (cell
  // averages of the 8 fine cells; printed only: the coarse pulse has its own dispersion).
  double inside = 0.0;
  for (int z = box.lo[2]; z < box.hi[2]; ++z)
    for (int y = box.lo[1]; y < box.hi[1]; ++y)
      for (int x = box.lo[0]; x < box.hi[0]; ++x) {
        const lbm::Vec3 p{double(x), double(y), double(z)};
        const double rho = refined.sample(p).density;
        inside = std::max(inside, std::abs(rho - uniform->cell_state({x, y, z}).density));
      }
  std::cout << "pulse: reflected (x < 24, t = 48) " << reflected
            << " of the amplitude; inside the box, refined - uniform coarse "
            << inside / kPulseAmplitude << "\n";
  EXPECT_LT(reflected, 0.02);
}
