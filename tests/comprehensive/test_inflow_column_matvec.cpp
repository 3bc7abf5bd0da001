// column_matvec (inflow_finite_state.hpp), the matrix-vector kernel of the finite-state inflow
// models: the product to rounding for every split of the rows into blocks of 16, 8, 4 and 1, and
// the same bits wherever the arrays sit in memory (a march must repeat bit for bit, whatever the
// alignment its work arrays happen to get).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "solvers/comprehensive/inflow_finite_state.hpp"

namespace rotorcouple::comprehensive {
namespace {

// Deterministic entries of both signs and several magnitudes (no cancellation-free pattern).
double matvec_test_entry(Eigen::Index i, Eigen::Index j, double phase) {
  return std::sin(1.3 * static_cast<double>(i) + 0.7 * static_cast<double>(j) + phase) *
         std::exp(0.05 * static_cast<double>((i * 7 + j * 3) % 11));
}

TEST(ColumnMatvec, IsTheProductToRounding) {
  // Every row count 1..41 exercises each combination of 16-, 8-, 4- and 1-row blocks, and the
  // column counts each remainder mod 4 (and none). Bound: a sum of n products accumulated in any
  // order is within n u Σ|a_ij x_j| of the exact one, to first order (Higham 2002, §3.1; u the
  // unit round-off); the reference is summed in long double.
  const double u = 0.5 * std::numeric_limits<double>::epsilon();
  for (Eigen::Index rows = 1; rows <= 41; ++rows) {
    for (const Eigen::Index cols : {0, 1, 2, 3, 4, 5, 7, 20, 40}) {
      Eigen::MatrixXd a(rows, cols);
      Eigen::VectorXd x(cols);
      for (Eigen::Index j = 0; j < cols; ++j) {
        x(j) = matvec_test_entry(j, 0, 2.0);
        for (Eigen::Index i = 0; i < rows; ++i)
          a(i, j) = matvec_test_entry(i, j, 0.0);
      }
      Eigen::VectorXd y = Eigen::VectorXd::Constant(rows, std::nan(""));
      column_matvec(a.data(), rows, cols, x.data(), y.data());
      for (Eigen::Index i = 0; i < rows; ++i) {
        long double exact = 0.0L;
        double magnitude = 0.0;
        for (Eigen::Index j = 0; j < cols; ++j) {
          exact += static_cast<long double>(a(i, j)) * static_cast<long double>(x(j));
          magnitude += std::fabs(a(i, j) * x(j));
        }
        const double bound = 1.01 * static_cast<double>(cols) * u * magnitude;
        EXPECT_LE(std::fabs(y(i) - static_cast<double>(exact)), bound)
            << rows << " x " << cols << ", row " << i;
      }
    }
  }
}

TEST(ColumnMatvec, GivesTheSameBitsWhereverTheArraysSit) {
  // The 4 x 4 Peters–He shapes (40 stations x 20 shapes), the cosine block's inverse (20 x 20)
  // and an odd size, each with A, x and y shifted by 0..7 doubles against a 64-byte boundary.
  for (const auto& [rows, cols] :
       {std::pair<Eigen::Index, Eigen::Index>{40, 20}, {20, 40}, {20, 20}, {16, 16}, {37, 13}}) {
    std::vector<double> reference;
    for (Eigen::Index shift = 0; shift < 8; ++shift) {
      std::vector<double, Eigen::aligned_allocator<double>> a(
          static_cast<std::size_t>(rows * cols + 8));
      std::vector<double, Eigen::aligned_allocator<double>> x(static_cast<std::size_t>(cols + 8));
      std::vector<double, Eigen::aligned_allocator<double>> y(static_cast<std::size_t>(rows + 8));
      double* const a_at = a.data() + shift;
      double* const x_at = x.data() + (shift * 3) % 8;
      double* const y_at = y.data() + (shift * 5) % 8;
      for (Eigen::Index j = 0; j < cols; ++j) {
        x_at[j] = matvec_test_entry(j, 1, 2.0);
        for (Eigen::Index i = 0; i < rows; ++i)
          a_at[i + j * rows] = matvec_test_entry(i, j, 0.5);
      }
      column_matvec(a_at, rows, cols, x_at, y_at);
      const std::vector<double> result(y_at, y_at + rows);
      if (shift == 0) {
        reference = result;
      } else {
        EXPECT_EQ(result, reference) << rows << " x " << cols << ", shift " << shift;
      }
    }
  }
}

}  // namespace
}  // namespace rotorcouple::comprehensive
