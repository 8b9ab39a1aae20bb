// BandedCholesky against Eigen's dense Cholesky of the same matrix.
#include "needlesteer/engine/banded_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace ne = needlesteer::engine;

namespace {

// A random symmetric positive definite matrix of half-bandwidth p (diagonally dominant), dense.
Eigen::MatrixXd randomBand(int n, int p, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - p); j < i; ++j) a(i, j) = a(j, i) = u(rng);
  for (int i = 0; i < n; ++i) a(i, i) = 2.0 * p + 1.0 + u(rng);
  return a;
}

ne::BandedCholesky fromDense(const Eigen::MatrixXd& a, int p) {
  ne::BandedCholesky b;
  b.reset(int(a.rows()), p);
  for (int i = 0; i < a.rows(); ++i)
    for (int j = std::max(0, i - p); j <= i; ++j) b.add(i, j, a(i, j));
  return b;
}

}  // namespace

TEST(BandedCholesky, SolvesAsTheDenseCholeskyOneAndManyColumns) {
  const int n = 60, p = 11;
  const Eigen::MatrixXd a = randomBand(n, p, 3);
  ne::BandedCholesky b = fromDense(a, p);
  ASSERT_TRUE(b.factorize().ok());
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  Eigen::MatrixXd rhs(n, 7);
  for (Eigen::Index i = 0; i < rhs.size(); ++i) rhs.data()[i] = g(rng);
  const Eigen::MatrixXd expected = a.llt().solve(rhs);
  ne::BandedCholesky::RowMajor many = rhs;
  b.solveInPlace(many);
  EXPECT_LT((Eigen::MatrixXd(many) - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  Eigen::VectorXd one = rhs.col(3);
  b.solveInPlace(one);
  EXPECT_LT((one - expected.col(3)).cwiseAbs().maxCoeff(), 1e-12 * expected.col(3).cwiseAbs().maxCoeff());
  // A band wider than the matrix is the whole matrix.
  ne::BandedCholesky wider;
  wider.reset(5, 30);
  EXPECT_EQ(wider.bandwidth(), 4);
}

TEST(BandedCholesky, ANonPositivePivotNamesItsRow) {
  Eigen::MatrixXd a = randomBand(20, 3, 5);
  a(12, 12) = -1.0;
  ne::BandedCholesky b = fromDense(a, 3);
  const ne::Status st = b.factorize();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("at row 12"), std::string::npos) << st.error();
}
