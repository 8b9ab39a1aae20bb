#pragma once
// The linearised constraints of one step (paper eq. 10, 12): the rows of H split into the needle's
// part H_n and the tissue's part H_v, the free violations δ_free = H x_free − target, and the law
// of each block of rows. Every constraint of Section III-C writes its own rows here.
#include <Eigen/SparseCore>
#include <vector>

#include "needlesteer/engine/constraint_block.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

class ConstraintRows {
 public:
  // Opens a block of `rows` consecutive rows obeying `law`; returns the index of its first row.
  int beginBlock(ConstraintLaw law, int rows, double friction = 0.0);
  // Coefficients of H_n (needle DoF) and H_v (tissue DoF) on a row.
  void needle(int row, int dof, double value) { hn_.emplace_back(row, dof, value); }
  void tissue(int row, int dof, double value) { hv_.emplace_back(row, dof, value); }
  // Row coefficients d·(Σ w_i x_i) for a 3-vector direction d and weighted tissue nodes.
  void tissuePoint(int row, const Vec3& direction, const int* nodes, const double* weights, int count, double sign);
  void needleTranslation(int row, int node, const Vec3& direction, double scale);
  void setDeltaFree(int row, double value) { deltaFree_[row] = value; }

  int rows() const { return static_cast<int>(deltaFree_.size()); }
  const std::vector<ConstraintBlock>& blocks() const { return blocks_; }
  const std::vector<double>& deltaFree() const { return deltaFree_; }
  Eigen::VectorXd deltaFreeVector() const;
  // H_n (rows × needleDofs) and H_v (rows × tissueDofs).
  Eigen::SparseMatrix<double, Eigen::RowMajor> needleJacobian(int needleDofs) const;
  Eigen::SparseMatrix<double, Eigen::RowMajor> tissueJacobian(int tissueDofs) const;
  void clear();

 private:
  std::vector<Eigen::Triplet<double>> hn_;
  std::vector<Eigen::Triplet<double>> hv_;
  std::vector<double> deltaFree_;
  std::vector<ConstraintBlock> blocks_;
};

}  // namespace needlesteer::engine
