#include "needlesteer/engine/gauss_seidel_solver.hpp"

#include "needlesteer/engine/boxed_active_set.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace needlesteer::engine {
namespace {

using Eigen::Index;
using std::to_string;

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

std::string entry(Index i, Index j) { return "W(" + to_string(i) + ", " + to_string(j) + ")"; }

std::string blockName(std::size_t k, const ConstraintBlock& b) {
  return "constraint block " + to_string(k) + " (rows " + to_string(b.firstRow) + ".." +
         to_string(b.firstRow + b.rows - 1) + ")";
}

const char* lawName(ConstraintLaw law) {
  switch (law) {
    case ConstraintLaw::Bilateral:
      return "bilateral";
    case ConstraintLaw::Unilateral:
      return "unilateral";
    case ConstraintLaw::UnilateralFriction:
      return "unilateral friction";
    case ConstraintLaw::Sliding:
      return "sliding";
    case ConstraintLaw::ShaftFriction:
      return "shaft friction";
  }
  return "unknown";
}

Error solverError(const std::string& what) { return makeError("constraint solver: " + what); }

Status validateSettings(const GaussSeidelSettings& s) {
  if (s.maxIterations < 1) return solverError("maxIterations must be at least 1");
  if (!(s.tolerance > 0.0) || !std::isfinite(s.tolerance))
    return solverError("tolerance must be positive and finite");
  if (!(s.regularisation >= 0.0) || !std::isfinite(s.regularisation))
    return solverError("regularisation must be non-negative and finite");
  if (!(s.blockRegularisation > 0.0) || !(s.symmetryTolerance >= 0.0))
    return solverError("blockRegularisation must be positive and symmetryTolerance non-negative");
  return Status::success();
}

Status validateMatrix(const Eigen::MatrixXd& W, double symmetryTolerance) {
  if (W.rows() != W.cols())
    return solverError("W is " + to_string(W.rows()) + "x" + to_string(W.cols()) +
                       ", the compliance must be square");
  for (Index j = 0; j < W.cols(); ++j)
    for (Index i = 0; i < W.rows(); ++i)
      if (!std::isfinite(W(i, j))) return solverError(entry(i, j) + " is not finite");
  const double maxAbs = W.size() > 0 ? W.cwiseAbs().maxCoeff() : 0.0;
  for (Index j = 0; j < W.cols(); ++j) {
    if (W(j, j) < 0.0) return solverError(entry(j, j) + " is negative, W must be positive semi-definite");
    for (Index i = 0; i < j; ++i)
      if (std::abs(W(i, j) - W(j, i)) > symmetryTolerance * maxAbs)
        return solverError("W is not symmetric: " + entry(i, j) + " differs from " + entry(j, i));
  }
  return Status::success();
}

Status validateBlocks(const std::vector<ConstraintBlock>& blocks, Index n) {
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const ConstraintBlock& b = blocks[k];
    const std::string name = blockName(k, b);
    if (b.firstRow < 0 || b.rows < 1 || b.firstRow + b.rows > n)
      return solverError(name + " lies outside the " + to_string(n) + " rows of W");
    const bool bilateral = b.law == ConstraintLaw::Bilateral, unilateral = b.law == ConstraintLaw::Unilateral;
    if (bilateral ? b.rows > 6 : b.rows != (unilateral ? 1 : 3))
      return solverError(name + ": a " + lawName(b.law) + " constraint cannot have " + to_string(b.rows) +
                         " rows (bilateral 1-6, unilateral 1, friction and sliding 3)");
    if (std::isnan(b.friction) || (std::isinf(b.friction) && b.law != ConstraintLaw::ShaftFriction))
      return solverError(name + ": friction coefficient is not finite");
    if (b.law == ConstraintLaw::ShaftFriction && !(b.friction >= 0.0))
      return solverError(name + ": the axial friction bound " + num(b.friction) + " N is negative");
    if (b.law == ConstraintLaw::UnilateralFriction && b.friction < 0.0)
      return solverError(name + ": friction coefficient mu_s = " + num(b.friction) + " is negative");
    if (b.law == ConstraintLaw::Sliding && (b.friction < 0.0 || b.friction > 1.0))
      return solverError(name + ": axial resistance mu_n = " + num(b.friction) + " is outside [0, 1]");
    if ((bilateral || unilateral) && b.friction != 0.0)
      return solverError(name + ": a " + lawName(b.law) + " constraint takes no friction coefficient");
    for (int r = b.firstRow; r < b.firstRow + b.rows; ++r) {
      int& o = owner[static_cast<std::size_t>(r)];
      if (o >= 0)
        return solverError("constraint blocks " + to_string(o) + " and " + to_string(k) + " overlap at row " +
                           to_string(r));
      o = static_cast<int>(k);
    }
  }
  if (const auto it = std::find(owner.begin(), owner.end(), -1); it != owner.end())
    return solverError("row " + to_string(it - owner.begin()) + " of W belongs to no constraint block");
  return Status::success();
}

// The block's violation without its own forces: e = δ_free_b + W_b,: λ − W_bb λ_b. The row product
// (read as columns: W is symmetric and column-major) is the cost of Gauss-Seidel.
template <int R>
Eigen::Matrix<double, R, 1> freeViolation(const Eigen::MatrixXd& W, const Eigen::VectorXd& deltaFree,
                                          const Eigen::VectorXd& lambda, Index f) {
  Eigen::Matrix<double, R, 1> e = deltaFree.segment<R>(f);
  e.noalias() += W.middleCols<R>(f).transpose() * lambda;
  e.noalias() -= W.block<R, R>(f, f) * lambda.segment<R>(f);
  return e;
}

// Stores the block's new forces; returns ‖W_bb Δλ_b‖∞, the change of its own violation.
template <int R>
double store(const Eigen::MatrixXd& W, Eigen::VectorXd& lambda, Index f,
             const Eigen::Matrix<double, R, 1>& next) {
  const Eigen::Matrix<double, R, 1> step = next - lambda.segment<R>(f);
  lambda.segment<R>(f) = next;
  return (W.block<R, R>(f, f) * step).cwiseAbs().maxCoeff();
}

template <int R>
double bilateral(const Eigen::MatrixXd& W, const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda, Index f,
                 const Eigen::Matrix<double, 6, 6>& inverse) {
  const Eigen::Matrix<double, R, 1> e = freeViolation<R>(W, deltaFree, lambda, f);
  return store<R>(W, lambda, f, Eigen::Matrix<double, R, 1>(-(inverse.topLeftCorner<R, R>() * e)));
}

// Tangential forces of a contact that slides: on the circle ‖λ_t‖ = bound with the sliding
// violation δ_t = e + W_tt λ_t opposite to λ_t (maximum dissipation), i.e. (W_tt + αI) λ_t = −e
// with α ≥ 0 (W_tt = Q diag(w) Qᵀ). Newton on 1/‖λ_t(α)‖ − 1/bound, the trust-region secular
// equation, converges monotonically from α = 0. For an isotropic W_tt this is the radial projection.
Eigen::Vector2d slideOnCone(const Eigen::Vector2d& e, const Eigen::Matrix2d& Q, const Eigen::Vector2d& w,
                            double bound) {
  const Eigen::Vector2d q = Q.transpose() * e;
  double alpha = 0.0;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  for (int i = 0; i < 50; ++i) {
    x = (-q.array() / (w.array() + alpha)).matrix();
    const double norm = x.norm();
    if (std::abs(norm - bound) <= 1e-14 * bound) break;
    const double slope = (x.array().square() / (w.array() + alpha)).sum();  // −d‖x‖²/dα / 2
    alpha = std::max(0.0, alpha + (norm - bound) / bound * norm * norm / slope);
  }
  return Q * x * (bound / x.norm());
}

// What the sweep needs of a block: the inverse of its diagonal block Wbb (factorised by ldlt), and
// for the three-row laws its trailing 2×2 block's inverse and eigen-decomposition.
template <class Data, class Block>
void fillBlockData(const Block& Wbb, const Eigen::LDLT<Eigen::MatrixXd>& ldlt, Data& d) {
  const Index rows = Wbb.rows();
  d.inverse.topLeftCorner(rows, rows) = ldlt.solve(Eigen::MatrixXd::Identity(rows, rows));
  d.leadingInverse = 1.0 / Wbb(0, 0);
  if (rows == 3) {
    const Eigen::Matrix2d Wtt = Wbb.bottomRightCorner(2, 2);
    d.trailingInverse = Wtt.inverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(Wtt);
    d.tangentBasis = eigen.eigenvectors();
    d.tangentCompliance = eigen.eigenvalues();
  }
}

// x ← (L Lᵀ)⁻¹ x.
template <class M>
void solveLinear(const Eigen::MatrixXd& L, M& x) {
  L.triangularView<Eigen::Lower>().solveInPlace(x);
  L.transpose().triangularView<Eigen::Upper>().solveInPlace(x);
}

}  // namespace

Status GaussSeidelSolver::prepare(const Eigen::MatrixXd& W, std::vector<ConstraintBlock> blocks) {
  prepared_ = false;
  if (Status s = validateSettings(settings_); !s) return s;
  if (Status s = validateMatrix(W, settings_.symmetryTolerance); !s) return s;
  const Index n = W.rows();
  if (Status s = validateBlocks(blocks, n); !s) return s;

  W_ = 0.5 * (W + W.transpose());
  W_.diagonal().array() += settings_.regularisation;
  const double scale = n > 0 ? W_.diagonal().maxCoeff() : 1.0;
  if (!(scale > 0.0))
    return solverError("W has no positive diagonal entry (every constraint is rigid on both sides)");
  const double epsilon = settings_.blockRegularisation * scale;

  blocks_ = std::move(blocks);
  data_.assign(blocks_.size(), BlockData{});
  regularisedBlocks_.clear();
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const ConstraintBlock& b = blocks_[k];
    auto Wbb = W_.block(b.firstRow, b.firstRow, b.rows, b.rows);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Wbb);
    const double minPivot = ldlt.vectorD().minCoeff();
    if (minPivot < -1e-6 * scale) return solverError(blockName(k, b) + " of W is not positive semi-definite");
    if (minPivot < epsilon) {
      // Over-constrained or rigid rows: solve W_bb + εI, i.e. a constraint of compliance ε.
      Wbb.diagonal().array() += epsilon;
      ldlt.compute(Wbb);
      regularisedBlocks_.push_back(static_cast<int>(k));
    }
    fillBlockData(Wbb, ldlt, data_[k]);
  }
  prepareDirect();
  prepareReduced(epsilon);
  delta_.setZero(n);
  prepared_ = true;
  return Status::success();
}

void GaussSeidelSolver::prepareDirect() {
  direct_ = false;
  reduced_.direct = false;
  reduced_.boxedDirect = false;
  if (!settings_.directLinear || W_.rows() == 0) return;
  const auto friction = [](const ConstraintBlock& b) {
    return b.law == ConstraintLaw::Bilateral || b.law == ConstraintLaw::ShaftFriction;
  };
  if (std::all_of(blocks_.begin(), blocks_.end(), friction) &&
      std::any_of(blocks_.begin(), blocks_.end(), [](const ConstraintBlock& b) { return b.law == ConstraintLaw::ShaftFriction; })) {
    prepareBoxed();
    return;
  }
  const auto linear = [](const ConstraintBlock& b) {
    return b.law == ConstraintLaw::Bilateral || b.law == ConstraintLaw::Sliding;
  };
  if (!std::all_of(blocks_.begin(), blocks_.end(), linear)) return;
  // Fixed point of the sweep, M λ = −P δ_free: bilateral and lateral rows (W λ)_i = −δ_free_i; the axial
  // row of a sliding block λ_a = −μ_n g_aᵀ e_b, i.e. μ_n g_aᵀ (δ_free_b + W_b,: λ) + (1 − μ_n) λ_a = 0,
  // with g_a the axial row of W_bb⁻¹ (so that g_aᵀ W_bb λ_b = λ_a). P is I but on the axial rows.
  Eigen::MatrixXd M = W_;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const ConstraintBlock& b = blocks_[k];
    if (b.law != ConstraintLaw::Sliding) continue;
    M.row(b.firstRow).noalias() =
        b.friction * data_[k].inverse.block<1, 3>(0, 0) * W_.middleRows<3>(b.firstRow);
    M(b.firstRow, b.firstRow) += 1.0 - b.friction;
  }
  rhs_.resize(W_.rows());
  // A singular (over-constrained) set keeps the iterative path, which handles consistent violations.
  if (settings_.eliminateBilateral && eliminateBilateral()) {
    Reduced& r = reduced_;  // M's bilateral rows are W's: only its sliding rows N differ
    r.otherToLinear = M(r.otherRows, r.linearRows);
    Eigen::MatrixXd schur = M(r.otherRows, r.otherRows);
    schur.noalias() -= r.otherToLinear * r.coupling;
    r.schur.compute(schur);
    r.direct = direct_ = r.schur.rcond() > 1e-13;
    r.linearFree.resize(Index(r.linearRows.size()));
    r.delta.resize(Index(r.otherRows.size()));
    r.lambda.resize(Index(r.otherRows.size()));
    return;
  }
  lu_.compute(M);
  direct_ = lu_.rcond() > 1e-13;
}

void GaussSeidelSolver::prepareBoxed() {
  // The shaft-friction rows N with the bilateral rows L eliminated (S = W_NN − W_NL W_LL⁻¹ W_LN), or the
  // whole W when there are none or their elimination is off; the axial rows are boxed by their bounds.
  Reduced& r = reduced_;
  const bool eliminated = settings_.eliminateBilateral && eliminateBilateral();
  if (!eliminated) {
    const bool bilateral = std::any_of(blocks_.begin(), blocks_.end(),
                                       [](const ConstraintBlock& b) { return b.law == ConstraintLaw::Bilateral; });
    if (bilateral && settings_.eliminateBilateral) return;  // W_LL singular: the iterative path tolerates it
    r.linearRows.clear();
    r.otherRows.resize(std::size_t(W_.rows()));
    for (Index i = 0; i < W_.rows(); ++i) r.otherRows[std::size_t(i)] = i;
  }
  std::vector<Index> position(std::size_t(W_.rows()), -1);
  for (std::size_t i = 0; i < r.otherRows.size(); ++i) position[std::size_t(r.otherRows[i])] = Index(i);
  std::vector<detail::BoxedRow> boxed;
  for (const ConstraintBlock& b : blocks_)
    if (b.law == ConstraintLaw::ShaftFriction) boxed.push_back({position[std::size_t(b.firstRow)], b.friction});
  Eigen::MatrixXd schur = W_(r.otherRows, r.otherRows);
  if (eliminated) {
    r.otherToLinear = W_(r.otherRows, r.linearRows);
    schur.noalias() -= r.otherToLinear * r.coupling;
    schur = (0.5 * (schur + schur.transpose())).eval();
  }
  r.boxed.prepare(schur, std::move(boxed));
  r.linearFree.resize(Index(r.linearRows.size()));
  r.delta.resize(Index(r.otherRows.size()));
  r.lambda.resize(Index(r.otherRows.size()));
  r.boxedDirect = direct_ = true;
}

bool GaussSeidelSolver::solveBoxed(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda) {
  Reduced& r = reduced_;
  const Index n = deltaFree.size();
  const bool warm = lambda.size() == n && lambda.allFinite();
  if (r.linearRows.empty()) {
    r.lambda = warm ? lambda : Eigen::VectorXd();
    if (!r.boxed.solve(deltaFree, r.lambda)) return false;
    lambda = r.lambda;
    return true;
  }
  reduceFree(deltaFree);
  if (warm) r.lambda = lambda(r.otherRows);  // the first guess of which points slide
  else r.lambda.resize(0);
  if (!r.boxed.solve(r.delta, r.lambda)) return false;
  lambda.resize(n);
  backSubstitute(lambda);
  return true;
}

void GaussSeidelSolver::reduceFree(const Eigen::VectorXd& deltaFree) {
  Reduced& r = reduced_;
  r.linearFree = -deltaFree(r.linearRows);
  solveLinear(r.linearFactor, r.linearFree);  // y = −W_LL⁻¹ δ_L
  r.delta = deltaFree(r.otherRows);
  r.delta.noalias() += r.otherToLinear * r.linearFree;  // δ̃ = δ_N − W_NL W_LL⁻¹ δ_L
}

bool GaussSeidelSolver::eliminateBilateral() {
  Reduced& r = reduced_;
  r.linearRows.clear();
  r.otherRows.clear();
  for (const ConstraintBlock& b : blocks_) {
    auto& rows = b.law == ConstraintLaw::Bilateral ? r.linearRows : r.otherRows;
    for (int i = 0; i < b.rows; ++i) rows.push_back(b.firstRow + i);
  }
  if (r.linearRows.empty() || r.otherRows.empty()) return false;
  const Eigen::LLT<Eigen::MatrixXd> llt(W_(r.linearRows, r.linearRows));
  // An over-constrained (singular) bilateral set keeps the other paths, which tolerate it.
  if (llt.info() != Eigen::Success) return false;
  r.linearFactor = llt.matrixL();
  const Eigen::VectorXd d = r.linearFactor.diagonal();
  if (!(d.minCoeff() > 1e-6 * d.maxCoeff())) return false;
  r.coupling = W_(r.linearRows, r.otherRows);
  solveLinear(r.linearFactor, r.coupling);
  return true;
}

void GaussSeidelSolver::solveDirect(const Eigen::VectorXd& rhs, Eigen::VectorXd& lambda) {
  lambda.resize(rhs.size());
  if (!reduced_.direct) {
    lambda = lu_.solve(rhs);
    return;
  }
  Reduced& r = reduced_;
  r.linearFree = rhs(r.linearRows);
  solveLinear(r.linearFactor, r.linearFree);  // y = W_LL⁻¹ rhs_L
  r.delta = rhs(r.otherRows);
  r.delta.noalias() -= r.otherToLinear * r.linearFree;
  r.lambda = r.schur.solve(r.delta);  // λ_N
  backSubstitute(lambda);
}

void GaussSeidelSolver::backSubstitute(Eigen::VectorXd& lambda) {
  Reduced& r = reduced_;  // λ_L = y − W_LL⁻¹ W_LN λ_N, with y = W_LL⁻¹ (right-hand side of L) in linearFree
  lambda(r.otherRows) = r.lambda;
  r.linearFree.noalias() -= r.coupling * r.lambda;
  lambda(r.linearRows) = r.linearFree;
}

void GaussSeidelSolver::prepareReduced(double epsilon) {
  Reduced& r = reduced_;
  r.active = false;
  if (!settings_.eliminateBilateral || direct_ || W_.rows() == 0) return;
  r.blocks.clear();
  int contactRows = 0;
  for (const ConstraintBlock& b : blocks_) {
    if (b.law == ConstraintLaw::Sliding || b.law == ConstraintLaw::ShaftFriction) return;  // the inserted needle
    if (b.law == ConstraintLaw::Bilateral) continue;
    ConstraintBlock c = b;
    c.firstRow = contactRows;
    contactRows += b.rows;
    r.blocks.push_back(c);
  }
  if (!eliminateBilateral()) return;
  const Index nl = Index(r.linearRows.size()), nc = Index(r.otherRows.size());
  r.otherToLinear = W_(r.otherRows, r.linearRows);
  r.W = W_(r.otherRows, r.otherRows);
  r.W.noalias() -= r.otherToLinear * r.coupling;
  r.W = (0.5 * (r.W + r.W.transpose())).eval();
  r.data.assign(r.blocks.size(), BlockData{});
  for (std::size_t k = 0; k < r.blocks.size(); ++k) {
    const ConstraintBlock& b = r.blocks[k];
    auto Wbb = r.W.block(b.firstRow, b.firstRow, b.rows, b.rows);
    Eigen::LDLT<Eigen::MatrixXd> ldlt(Wbb);
    if (!(ldlt.vectorD().minCoeff() >= epsilon)) return;  // a rigid contact: leave it to the plain path
    fillBlockData(Wbb, ldlt, r.data[k]);
  }
  r.linearFree.resize(nl);
  r.delta.resize(nc);
  r.lambda.resize(nc);
  r.active = true;
}

bool GaussSeidelSolver::solveReduced(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda) {
  Reduced& r = reduced_;
  reduceFree(deltaFree);
  r.lambda = lambda(r.otherRows);  // the warm start
  bool finite = true;
  bool converged = false;
  for (int it = 0; it < settings_.maxIterations && finite && !converged; ++it)
    converged = sweep(r.W, r.blocks, r.data, r.delta, r.lambda, finite) <= 0.1 * settings_.tolerance;
  if (!converged || !finite) return false;
  backSubstitute(lambda);  // λ_L = −W_LL⁻¹ (δ_L + W_LN λ_N)
  return true;
}

double GaussSeidelSolver::sweep(const Eigen::MatrixXd& W, const std::vector<ConstraintBlock>& blocks,
                                const std::vector<BlockData>& data, const Eigen::VectorXd& deltaFree,
                                Eigen::VectorXd& lambda, bool& finite) {
  double change = 0.0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    const ConstraintBlock& b = blocks[k];
    const BlockData& d = data[k];
    const Index f = b.firstRow;
    double c = 0.0;
    switch (b.law) {
      case ConstraintLaw::Bilateral:
        switch (b.rows) {
          case 1:
            c = bilateral<1>(W, deltaFree, lambda, f, d.inverse);
            break;
          case 2:
            c = bilateral<2>(W, deltaFree, lambda, f, d.inverse);
            break;
          case 3:
            c = bilateral<3>(W, deltaFree, lambda, f, d.inverse);
            break;
          case 4:
            c = bilateral<4>(W, deltaFree, lambda, f, d.inverse);
            break;
          case 5:
            c = bilateral<5>(W, deltaFree, lambda, f, d.inverse);
            break;
          default:
            c = bilateral<6>(W, deltaFree, lambda, f, d.inverse);
            break;
        }
        break;
      case ConstraintLaw::Unilateral: {
        const double e = freeViolation<1>(W, deltaFree, lambda, f)(0);
        c = store<1>(W, lambda, f, Eigen::Matrix<double, 1, 1>(std::max(0.0, -e * d.leadingInverse)));
        break;
      }
      case ConstraintLaw::UnilateralFriction: {
        // Normal first (with the current tangential forces), then the 2×2 tangential solve corrected
        // by the new normal force; outside the cone ‖λ_t‖ ≤ μ_s λ_n, slide on its boundary.
        const Eigen::Vector3d e = freeViolation<3>(W, deltaFree, lambda, f);
        const auto Wbb = W.block<3, 3>(f, f);
        Eigen::Vector3d next = Eigen::Vector3d::Zero();
        next(0) =
            std::max(0.0, -(e(0) + Wbb.block<1, 2>(0, 1).dot(lambda.segment<2>(f + 1))) * d.leadingInverse);
        if (next(0) > 0.0 && b.friction > 0.0) {
          const Eigen::Vector2d et = e.tail<2>() + Wbb.block<2, 1>(1, 0) * next(0);
          next.tail<2>() = -(d.trailingInverse * et);  // sticking
          const double bound = b.friction * next(0);
          if (next.tail<2>().norm() > bound)
            next.tail<2>() = slideOnCone(et, d.tangentBasis, d.tangentCompliance, bound);
        }
        c = store<3>(W, lambda, f, next);
        break;
      }
      case ConstraintLaw::Sliding: {
        // The insertion law: the axial force is μ_n times the axial component of the force that would
        // stick the whole block (3×3 inverse); the lateral rows are then solved exactly. (The authors'
        // code adds μ_n times that correction to the current force, which converges to sticking.)
        const Eigen::Vector3d e = freeViolation<3>(W, deltaFree, lambda, f);
        const auto Wbb = W.block<3, 3>(f, f);
        Eigen::Vector3d next;
        next(0) = -b.friction * d.inverse.block<1, 3>(0, 0).dot(e);
        next.tail<2>() = -(d.trailingInverse * (e.tail<2>() + Wbb.block<2, 1>(1, 0) * next(0)));
        c = store<3>(W, lambda, f, next);
        break;
      }
      case ConstraintLaw::ShaftFriction: {
        // The axial force that would stick the whole block (3×3 inverse), limited to the bound ±b (sliding
        // at it); the lateral rows are then solved exactly with that axial force.
        const Eigen::Vector3d e = freeViolation<3>(W, deltaFree, lambda, f);
        const auto Wbb = W.block<3, 3>(f, f);
        Eigen::Vector3d next;
        next(0) = std::clamp(-d.inverse.block<1, 3>(0, 0).dot(e), -b.friction, b.friction);
        next.tail<2>() = -(d.trailingInverse * (e.tail<2>() + Wbb.block<2, 1>(1, 0) * next(0)));
        c = store<3>(W, lambda, f, next);
        break;
      }
    }
    if (!std::isfinite(c)) finite = false;
    change = std::max(change, c);
  }
  return change;
}

Result<SolveReport> GaussSeidelSolver::solve(const Eigen::VectorXd& deltaFree, Eigen::VectorXd& lambda) {
  if (!prepared_) return solverError("solve() called before a successful prepare()");
  if (Status s = validateSettings(settings_); !s) return makeError(s.error());
  const Index n = W_.rows();
  if (deltaFree.size() != n)
    return solverError("delta_free has " + to_string(deltaFree.size()) + " rows, W has " + to_string(n));
  for (Index i = 0; i < n; ++i)
    if (!std::isfinite(deltaFree(i))) return solverError("delta_free(" + to_string(i) + ") is not finite");
  // The shaft's friction: exact by the active set, then one verifying sweep; should the active set not
  // settle, the sweeps go on from zero.
  if (direct_ && reduced_.boxedDirect) {
    if (!solveBoxed(deltaFree, lambda)) {
      lambda.setZero(n);
      direct_ = false;  // for this W: the sweeps
    } else if (reduced_.boxed.hasHysteresis()) {
      delta_ = deltaFree;
      delta_.noalias() += W_ * lambda;
      SolveReport exact;
      exact.iterations = 1;
      exact.converged = true;
      return exact;
    }
  } else if (direct_) {
    rhs_ = -deltaFree;  // −P δ_free
    for (std::size_t k = 0; k < blocks_.size(); ++k) {
      const ConstraintBlock& b = blocks_[k];
      if (b.law != ConstraintLaw::Sliding) continue;
      rhs_(b.firstRow) =
          -b.friction * data_[k].inverse.block<1, 3>(0, 0).dot(deltaFree.segment<3>(b.firstRow));
    }
    solveDirect(rhs_, lambda);  // then one sweep measures (and polishes) it
  } else {
    if (!settings_.warmStart || lambda.size() != n) {
      lambda.setZero(n);
    } else if (!lambda.allFinite()) {
      return solverError("the warm-start lambda is not finite (reset it after a failed solve)");
    }
    // Unconverged, it leaves λ as it was: the sweeps below start from there.
    if (reduced_.active) solveReduced(deltaFree, lambda);
  }

  SolveReport report;
  bool finite = true;
  while (report.iterations < settings_.maxIterations) {
    report.residual = sweep(W_, blocks_, data_, deltaFree, lambda, finite);
    ++report.iterations;
    if (!finite)
      return solverError("non-finite force after " + to_string(report.iterations) + " Gauss-Seidel sweeps");
    if (report.residual <= settings_.tolerance) {
      report.converged = true;
      break;
    }
  }
  if (!report.converged)
    return solverError("Gauss-Seidel did not converge in " + to_string(report.iterations) +
                       " iterations (residual " + num(report.residual) + " > tolerance " +
                       num(settings_.tolerance) + ")");
  delta_ = deltaFree;
  delta_.noalias() += W_ * lambda;  // δ = δ_free + W λ
  return report;
}

double complementarityError(const Eigen::MatrixXd& W, const std::vector<ConstraintBlock>& blocks,
                            const Eigen::VectorXd& delta, const Eigen::VectorXd& lambda) {
  double error = 0.0;
  for (const ConstraintBlock& b : blocks) {
    if (b.law != ConstraintLaw::Unilateral && b.law != ConstraintLaw::UnilateralFriction) continue;
    const Index i = b.firstRow;
    if (i < 0 || i >= delta.size() || i >= lambda.size() || i >= W.rows() || i >= W.cols())
      return std::numeric_limits<double>::infinity();
    error = std::max(error, std::abs(std::min(delta(i), W(i, i) * lambda(i))));
  }
  return error;
}

double frictionConeError(const std::vector<ConstraintBlock>& blocks, const Eigen::VectorXd& lambda) {
  double error = 0.0;
  for (const ConstraintBlock& b : blocks) {
    if (b.law != ConstraintLaw::UnilateralFriction) continue;
    if (b.firstRow < 0 || b.firstRow + 3 > lambda.size()) return std::numeric_limits<double>::infinity();
    const double normal = lambda(b.firstRow);
    const double tangential = lambda.segment<2>(b.firstRow + 1).norm();
    error = std::max({error, -normal, tangential - b.friction * std::max(normal, 0.0)});
  }
  return error;
}

}  // namespace needlesteer::engine
