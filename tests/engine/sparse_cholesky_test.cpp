// CHOLMOD wrapper against Eigen's own dense solver (an independent implementation).
#include "needlesteer/engine/sparse_cholesky.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ne = needlesteer::engine;

namespace {
// A 3D grid Laplacian plus identity: sparse, symmetric positive definite, non-trivial fill.
Eigen::SparseMatrix<double> gridMatrix(int n) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j, int k) { return (i * n + j) * n + k; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const int a = id(i, j, k);
        t.emplace_back(a, a, 7.0);
        if (i + 1 < n) t.emplace_back(a, id(i + 1, j, k), -1.0), t.emplace_back(id(i + 1, j, k), a, -1.0);
        if (j + 1 < n) t.emplace_back(a, id(i, j + 1, k), -1.0), t.emplace_back(id(i, j + 1, k), a, -1.0);
        if (k + 1 < n) t.emplace_back(a, id(i, j, k + 1), -1.0), t.emplace_back(id(i, j, k + 1), a, -1.0);
      }
  Eigen::SparseMatrix<double> A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}
}  // namespace

TEST(SparseCholesky, SolvesAndHalfSolvesMatchDenseReference) {
  const auto A = gridMatrix(6);
  ne::SparseCholesky chol;
  ASSERT_TRUE(chol.analyze(A).ok());
  ASSERT_TRUE(chol.factorize(A).ok());
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(A.rows(), 5);
  for (int i = 0; i < B.size(); ++i) B.data()[i] = g(rng);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(A);
  const Eigen::MatrixXd ref = dense.llt().solve(B);
  Eigen::MatrixXd x;
  chol.solve(B, x);
  EXPECT_LT((x - ref).norm() / ref.norm(), 1e-12);
  // Bᵀ A⁻¹ B computed as YᵀY from the half solve.
  Eigen::MatrixXd y;
  chol.solveHalf(B, y);
  const Eigen::MatrixXd W = y.transpose() * y;
  const Eigen::MatrixXd Wref = B.transpose() * ref;
  EXPECT_LT((W - Wref).norm() / Wref.norm(), 1e-12);
  Eigen::MatrixXd back;
  chol.solveHalfBack(y, back);
  EXPECT_LT((back - ref).norm() / ref.norm(), 1e-12);
}

TEST(SparseCholesky, RefactorisesWithTheSamePatternAndReportsIndefinite) {
  auto A = gridMatrix(4);
  ne::SparseCholesky chol;
  ASSERT_TRUE(chol.analyze(A).ok());
  ASSERT_TRUE(chol.factorize(A).ok());
  A *= 2.0;
  ASSERT_TRUE(chol.factorize(A).ok());
  Eigen::MatrixXd b = Eigen::VectorXd::Ones(A.rows()), x;
  chol.solve(b, x);
  EXPECT_LT((A * x - b).norm(), 1e-10);
  A.coeffRef(10, 10) = -50.0;
  const ne::Status st = chol.factorize(A);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("not positive definite"), std::string::npos) << st.error();
}
