#pragma once
// Exact solver of the shaft's friction law on a symmetric positive definite compliance S (the sliding
// rows after the bilateral ones are eliminated, gauss_seidel_solver.hpp):
//   δ = d + S λ;   δ_i = 0 on the free rows;   on each boxed row i, with bound b_i ≥ 0 (may be ∞):
//   stick  |λ_i| ≤ b_i and δ_i = 0,   or   slide  λ_i = −b_i sign(δ_i) (the force opposes the slip).
// This is the optimality system of the convex problem min ½ λᵀSλ + dᵀλ subject to |λ_i| ≤ b_i, so its
// solution is unique. Active-set (primal–dual) iterations: guess which boxed rows slide and in which
// direction, solve the free rows exactly (one Cholesky factorisation of S restricted to them), move every
// row whose guess is violated (a sticking force over its bound slides; a slide whose slip turned against
// its force sticks), until no guess changes. It starts from the warm start's set, which is usually the
// answer (the next re-solve of the inverse loop, the next Newton iteration).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace needlesteer::engine::detail {

struct BoxedRow {
  Eigen::Index row = 0;
  double bound = 0.0;  // b_i ≥ 0, +∞ for a row that always sticks
};

class BoxedActiveSet {
 public:
  void prepare(const Eigen::MatrixXd& S, std::vector<BoxedRow> rows);
  // A guess is changed only when it is wrong by more than this: a sticking force over its bound by more
  // than `force` [N], a slip against its sliding force of more than `slip` [m]. 0, 0 (the default): the
  // exact law. Newton steps set their tolerances, so that a point at the edge of the cone (no slip, the
  // force at its bound) keeps its state from one iteration to the next instead of alternating.
  void setHysteresis(double force, double slip) {
    hysteresisForce_ = force;
    hysteresisSlip_ = slip;
  }
  bool hasHysteresis() const { return hysteresisForce_ > 0 || hysteresisSlip_ > 0; }
  // λ is in/out: a warm start of the right size chooses the first guess (else all stick). False when
  // the iterations did not settle or S restricted to the free rows is not clearly positive definite;
  // λ is then unspecified.
  bool solve(const Eigen::VectorXd& d, Eigen::VectorXd& lambda);
  int lastIterations() const { return iterations_; }

 private:
  bool solveFree(const Eigen::VectorXd& d, Eigen::VectorXd& lambda);
  Eigen::MatrixXd S_;
  std::vector<BoxedRow> rows_;
  std::vector<int> slide_;              // per boxed row: 0 stick, +1 / −1 sliding with λ = ±b
  std::vector<Eigen::Index> free_, fixed_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd sub_;
  Eigen::VectorXd rhs_, fixedForce_;
  int iterations_ = 0;
  double hysteresisForce_ = 0.0, hysteresisSlip_ = 0.0;
};

}  // namespace needlesteer::engine::detail
