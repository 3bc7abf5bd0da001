// Blade elements (spacing, geometry, airfoil blend, tip-loss factors) and the constant-time
// airfoil lookup of the hot loop.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "airloads/airfoil_io.hpp"
#include "test_rotor_cases.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

std::shared_ptr<const airloads::AirfoilTable> naca0012() {
  return std::make_shared<const airloads::AirfoilTable>(airloads::load_airfoil_table(
      std::string(ROTORCOUPLE_TEST_DATA_DIR) + "/reference/naca0012_mbdyn.c81"));
}

// The lookup must return what AirfoilTable::coefficients returns: same bilinear interpolant,
// same wrapping and clamping. The bracket search differs, and the weights multiply by a stored
// inverse spacing instead of dividing: equal to a few ulp (1e-15 of the coefficient scale, 2).
// The C81 table has different alpha and Mach grids for cl, cd and cm (39/65/47 angles).
TEST(AirfoilLookup, EqualsTheAirfoilTableEverywhere) {
  const auto table = naca0012();
  const AirfoilLookup lookup(*table);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> alpha(-4.0 * pi, 4.0 * pi);  // beyond one turn: wraps
  std::uniform_real_distribution<double> mach(-0.2, 1.3);             // beyond the table: clamps
  for (int i = 0; i < 20000; ++i) {
    const double a = alpha(rng), m = mach(rng);
    const airloads::AirfoilCoefficients expected = table->coefficients(a, m);
    const airloads::AirfoilCoefficients got = lookup.coefficients(a, m);
    ASSERT_NEAR(got.cl, expected.cl, 2e-15) << a << " " << m;
    ASSERT_NEAR(got.cd, expected.cd, 2e-15) << a << " " << m;
    ASSERT_NEAR(got.cm, expected.cm, 2e-15) << a << " " << m;
  }
  // Every tabulated node, where a bracket search is most likely to be off by one.
  for (const double a_deg : table->cl.alpha_deg) {
    for (const double m : table->cl.mach) {
      const double a = a_deg * pi / 180.0;
      EXPECT_NEAR(lookup.coefficients(a, m).cl, table->coefficients(a, m).cl, 2e-15);
    }
  }
  EXPECT_TRUE(std::isnan(lookup.coefficients(std::nan(""), 0.3).cl));
}

// Every node of the C81 table lies on a 0.5 deg lattice in alpha and a 0.05 lattice in Mach: the
// look-up runs on that uniform grid (the O(1) bracket), the test above shows it is the table.
TEST(AirfoilLookup, TheC81TableRunsOnItsUniformRefinement) {
  const AirfoilLookup lookup(*naca0012());
  EXPECT_TRUE(lookup.uniform_alpha());
  EXPECT_TRUE(lookup.uniform_mach());
  EXPECT_EQ(lookup.grid_size(), 721u * 21u);  // -180:0.5:180 x 0:0.05:1
}

// The look-up of many points at once (the blade's elements) is the point look-up value for
// value: the same arithmetic in another loop, so equal to the last bit. Batches inside the
// table's alpha range and Mach clamped at both ends take the one-loop path; a batch with one
// alpha that wraps, or a NaN, goes point by point.
TEST(AirfoilLookup, ABatchEqualsThePointLookUpBitForBit) {
  const AirfoilLookup lookup(*naca0012());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> alpha(-pi, pi);
  std::uniform_real_distribution<double> mach(-0.2, 1.3);
  constexpr std::size_t n = 40;
  std::vector<double> a(n), m(n), cl(n), cd(n), cm(n);
  for (int batch = 0; batch < 500; ++batch) {
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = alpha(rng);
      m[i] = mach(rng);
    }
    if (batch % 5 == 1) a[7] = 3.0 * pi;  // wraps: point by point
    if (batch % 5 == 2) m[3] = std::nan("");
    lookup.coefficients(n, a.data(), m.data(), cl.data(), cd.data(), cm.data());
    for (std::size_t i = 0; i < n; ++i) {
      const airloads::AirfoilCoefficients expected = lookup.coefficients(a[i], m[i]);
      if (std::isnan(expected.cl)) {
        EXPECT_TRUE(std::isnan(cl[i]) && std::isnan(cd[i]) && std::isnan(cm[i]));
        continue;
      }
      ASSERT_EQ(cl[i], expected.cl) << a[i] << " " << m[i];
      ASSERT_EQ(cd[i], expected.cd) << a[i] << " " << m[i];
      ASSERT_EQ(cm[i], expected.cm) << a[i] << " " << m[i];
    }
  }
}

TEST(AirfoilLookup, UniformRefinementKeepsTheNodesOrGivesUp) {
  // 0, 0.5, 2, 3.5: step 0.5, the given nodes bit for bit.
  const std::vector<double> nodes = {0.0, 0.5, 2.0, 3.5};
  const std::vector<double> fine = uniform_refinement(nodes, 100);
  ASSERT_EQ(fine.size(), 8u);
  for (std::size_t k = 0; k < fine.size(); ++k)
    EXPECT_NEAR(fine[k], 0.5 * static_cast<double>(k), 1e-15);
  EXPECT_EQ(fine[4], 2.0);
  EXPECT_EQ(fine[7], 3.5);
  // Decimal nodes that are not exact binary multiples of the step (0.75 = 15 x 0.05).
  const std::vector<double> mach = {0.0, 0.2, 0.3, 0.75, 0.8, 1.0};
  const std::vector<double> mach_fine = uniform_refinement(mach, 100);
  ASSERT_EQ(mach_fine.size(), 21u);
  EXPECT_EQ(mach_fine[15], 0.75);
  // No common step (1/sqrt 2 against 1), or more nodes than allowed: unchanged.
  const std::vector<double> irrational = {0.0, 1.0, 1.0 + std::sqrt(0.5), 3.0};
  EXPECT_EQ(uniform_refinement(irrational, 4096), irrational);
  EXPECT_EQ(uniform_refinement(nodes, 7), nodes);
}

// A table whose alpha nodes have no common step keeps the merged grid with the bin index; the
// look-up is still the table's interpolant (same bound as above).
TEST(AirfoilLookup, WithoutACommonStepEqualsTheTableToo) {
  airloads::AirfoilTable t;
  t.name = "irregular";
  const std::vector<double> alpha = {
      -180.0, -90.0, -12.0, -std::sqrt(2.0), 0.0, std::numbers::e, 10.0, 15.5, 90.0, 170.0};
  for (airloads::CoefficientTable* c : {&t.cl, &t.cd, &t.cm}) {
    c->alpha_deg = alpha;
    c->mach = {0.0, 0.35, 0.7};
    for (std::size_t i = 0; i < alpha.size(); ++i) {
      for (std::size_t j = 0; j < c->mach.size(); ++j)
        c->values.push_back(std::sin(0.1 * alpha[i] + static_cast<double>(j)) +
                            (c == &t.cd ? 1.0 : 0.0));
    }
  }
  const AirfoilLookup lookup(t);
  EXPECT_FALSE(lookup.uniform_alpha());
  EXPECT_TRUE(lookup.uniform_mach());  // 0, 0.35, 0.7: step 0.35
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a_rad(-4.0 * pi, 4.0 * pi);  // wraps, and crosses the
  std::uniform_real_distribution<double> m(-0.2, 1.0);                // 170 .. 180 seam
  for (int i = 0; i < 20000; ++i) {
    const double a = a_rad(rng), mach = m(rng);
    const airloads::AirfoilCoefficients expected = t.coefficients(a, mach);
    const airloads::AirfoilCoefficients got = lookup.coefficients(a, mach);
    ASSERT_NEAR(got.cl, expected.cl, 2e-15) << a << " " << mach;
    ASSERT_NEAR(got.cd, expected.cd, 2e-15) << a << " " << mach;
    ASSERT_NEAR(got.cm, expected.cm, 2e-15) << a << " " << mach;
  }
}

TEST(BladeElements, UniformAndCosineBoundaries) {
  const std::vector<double> u = element_boundaries_r_R(0.2, 4, ElementSpacing::uniform);
  ASSERT_EQ(u.size(), 5u);
  EXPECT_DOUBLE_EQ(u[0], 0.2);
  EXPECT_DOUBLE_EQ(u[2], 0.6);
  EXPECT_DOUBLE_EQ(u[4], 1.0);
  const std::vector<double> c = element_boundaries_r_R(0.0, 4, ElementSpacing::cosine);
  EXPECT_NEAR(c[1], 0.5 * (1.0 - std::cos(pi / 4.0)), 1e-15);
  EXPECT_NEAR(c[2], 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(c[4], 1.0);
}

// Elements sit at the midpoints with their widths; chord and twist interpolate linearly between
// the defining sections and the airfoils blend with the same weight.
TEST(BladeElements, GeometryAndAirfoilBlend) {
  RotorModelInput in = UniformRotor{}.input();
  in.geometry.radius_m = 2.0;
  in.geometry.root_cutout_m = 0.4;
  in.geometry.sections = {{0.2, 0.2, 0.0, "a"}, {1.0, 0.1, -0.2, "b"}};
  in.airfoils.clear();
  in.airfoils["a"] = linear_airfoil(2.0 * pi, 0.01);
  in.airfoils["b"] = linear_airfoil(5.0, 0.02);
  const AirfoilLookups lookups = make_airfoil_lookups(in.airfoils);
  const BladeStations e = make_blade_elements(in, lookups, 8, ElementSpacing::uniform);
  ASSERT_EQ(e.size(), 8u);
  double span = 0.0;
  for (const BladeStation& s : e.stations)
    span += s.width_m;
  EXPECT_NEAR(span, 1.6, 1e-14);
  const BladeStation& s = e.stations[3];  // r/R = 0.2 + 0.1 * 3.5 = 0.55
  EXPECT_NEAR(s.r_R, 0.55, 1e-14);
  EXPECT_NEAR(s.radius_m, 1.1, 1e-14);
  const double w = (0.55 - 0.2) / 0.8;
  EXPECT_NEAR(s.chord_m, 0.2 - 0.1 * w, 1e-14);
  EXPECT_NEAR(s.twist_rad, -0.2 * w, 1e-14);
  const airloads::AirfoilCoefficients c = s.airfoil(0.05, 0.3);
  EXPECT_NEAR(c.cl, ((1.0 - w) * 2.0 * pi + w * 5.0) * 0.05, 1e-12);
  EXPECT_NEAR(c.cd, (1.0 - w) * 0.01 + w * 0.02, 1e-15);
  in.geometry.sections[1].airfoil = "missing";
  EXPECT_THROW(make_blade_elements(in, lookups, 8, ElementSpacing::uniform),
               ComprehensiveInputError);
}

// Tip-loss lift factors per element: tanh at the midpoint; the effective radius as the exact
// fraction of the element inboard of B R (so the lost span is 1 - B whatever the elements).
TEST(BladeElements, TipLossFactors) {
  RotorModelInput in = UniformRotor{}.input();
  const AirfoilLookups lookups = make_airfoil_lookups(in.airfoils);
  airloads::TipLossParameters p;
  p.effective_radius_B = 0.97;
  in.tip_loss = airloads::TipLoss::from_name("effective-radius", p);
  const BladeStations e = make_blade_elements(in, lookups, 10, ElementSpacing::uniform);
  double lifting_span = 0.0;
  for (const BladeStation& s : e.stations)
    lifting_span += s.tip_loss_factor * s.width_m;
  EXPECT_NEAR(lifting_span / in.geometry.radius_m, 0.97, 1e-14);
  in.tip_loss = airloads::TipLoss::from_name("tanh");
  const BladeStations t = make_blade_elements(in, lookups, 10, ElementSpacing::uniform);
  EXPECT_NEAR(t.stations.back().tip_loss_factor, std::tanh(0.05 / 0.05), 1e-14);
  EXPECT_FALSE(t.flow_dependent_tip_loss);
  in.tip_loss = airloads::TipLoss::from_name("prandtl");
  EXPECT_TRUE(
      make_blade_elements(in, lookups, 10, ElementSpacing::uniform).flow_dependent_tip_loss);
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
