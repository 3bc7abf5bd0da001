// Caradonna-Tung hover rotor (NASA TM-81232, 1981; caradonna_tung_case.hpp): C_T of every inflow
// model with Prandtl's tip loss against the measured C_T at 5, 8 and 12 deg collective and the
// measured tip Mach numbers. The table printed here is the one in docs/comprehensive.md §8; the
// asserted comparison (Peters-He with tip loss, the 10 % criterion) is in
// test_rotor_caradonna_tung.cpp.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../caradonna_tung_case.hpp"

namespace rotorcouple::comprehensive::testing {
namespace {

struct ModelRow {
  std::string label;
  ComprehensiveSettings settings;
  std::string tip_loss;
};

std::vector<ModelRow> models() {
  std::vector<ModelRow> rows;
  const auto with = [](const std::string& name) {
    ComprehensiveSettings s;
    s.inflow_model = name;
    return s;
  };
  rows.push_back({"uniform, no tip loss", with("uniform"), "none"});
  rows.push_back({"uniform momentum + F", with("uniform"), "prandtl"});
  rows.push_back({"linear (Drees) + F", with("linear-drees"), "prandtl"});
  rows.push_back({"Pitt-Peters dynamic + F", with("pitt-peters"), "prandtl"});
  rows.push_back({"Peters-He 4 x 4 + F", with("peters-he"), "prandtl"});
  rows.push_back({"Peters-He 8 x 6 + F", caradonna_tung_peters_he(), "prandtl"});
  return rows;
}

// In hover the uniform, Drees and Pitt-Peters models all reduce to uniform momentum inflow
// (no wake skew: Drees' gradients and the Pitt-Peters cyclic states vanish), so they agree to the
// periodic tolerance (0.1 % allows for the dynamic model's time stepping). Every model
// over-predicts the measured C_T (the experiment lies below momentum theory, see
// test_rotor_caradonna_tung.cpp), and the finite-state model with the blade-passage harmonics
// comes closest at every point.
TEST(RotorCaradonnaTungSlow, EveryInflowModelAgainstTheMeasuredThrust) {
  const std::vector<ModelRow> rows = models();
  std::printf("%-24s", "collective/M_tip");
  for (const CaradonnaTungPoint& p : caradonna_tung_measured)
    std::printf(" %4.0f/%.2f%s", p.collective_deg, p.tip_mach, p.misprint_suspected ? "*" : " ");
  std::printf("\n%-24s", "measured");
  for (const CaradonnaTungPoint& p : caradonna_tung_measured)
    std::printf("  %.5f  ", p.CT);
  std::printf("\n%-24s", "annulus BEMT + F");
  for (const CaradonnaTungPoint& p : caradonna_tung_measured) {
    const double ct = caradonna_tung_bemt_CT(p);
    std::printf(" %.5f/%+3.0f", ct, 100.0 * (ct / p.CT - 1.0));
  }
  std::printf("\n");
  std::vector<std::vector<double>> ct(rows.size());
  for (std::size_t m = 0; m < rows.size(); ++m) {
    std::printf("%-24s", rows[m].label.c_str());
    for (const CaradonnaTungPoint& p : caradonna_tung_measured) {
      ct[m].push_back(caradonna_tung_CT(p, rows[m].settings, rows[m].tip_loss));
      std::printf(" %.5f/%+3.0f", ct[m].back(), 100.0 * (ct[m].back() / p.CT - 1.0));
    }
    std::printf("\n");
  }
  std::printf("(C_T / %% error; * printed 0.0200 in the report, read as 0.00200)\n");

  for (std::size_t i = 0; i < std::size(caradonna_tung_measured); ++i) {
    const CaradonnaTungPoint& p = caradonna_tung_measured[i];
    EXPECT_NEAR(ct[2][i] / ct[1][i], 1.0, 1e-3) << "Drees vs uniform, point " << i;
    EXPECT_NEAR(ct[3][i] / ct[1][i], 1.0, 1e-3) << "Pitt-Peters vs uniform, point " << i;
    for (std::size_t m = 0; m < rows.size(); ++m) {
      EXPECT_GT(ct[m][i], p.CT) << rows[m].label << ", point " << i;
      if (m + 1 < rows.size()) {
        EXPECT_LT(ct.back()[i], ct[m][i]) << rows[m].label << ", point " << i;
      }
    }
  }
}

}  // namespace
}  // namespace rotorcouple::comprehensive::testing
