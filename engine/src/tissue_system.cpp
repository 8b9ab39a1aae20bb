#include "needlesteer/engine/tissue_system.hpp"

#include <algorithm>
#include <string>

namespace needlesteer::engine {

Result<TissueSystem> TissueSystem::create(CorotationalTetraForceField field, std::vector<int> fixedNodes) {
  std::vector<char> fixed(static_cast<size_t>(field.nodeCount()), 0);
  for (int n : fixedNodes) {
    if (n < 0 || n >= field.nodeCount())
      return makeError("fixed node " + std::to_string(n) + " is out of range [0, " +
                       std::to_string(field.nodeCount()) + ")");
    fixed[static_cast<size_t>(n)] = 1;
  }
  return TissueSystem(std::move(field), std::move(fixed));
}

TissueSystem::TissueSystem(CorotationalTetraForceField field, std::vector<char> fixed)
    : field_(std::move(field)), fixed_(std::move(fixed)) {
  const int n = field_.nodeCount();
  x_.resize(3, n);
  for (int i = 0; i < n; ++i) x_.col(i) = field_.restMesh().nodes[static_cast<size_t>(i)];
  regularisation_ = Eigen::VectorXd::Zero(dofCount());
  a_ = field_.stiffnessPattern();
  a_.makeCompressed();
  diagonalIndex_.assign(static_cast<size_t>(dofCount()), -1);
  for (int col = 0; col < a_.outerSize(); ++col) {
    for (int k = a_.outerIndexPtr()[col]; k < a_.outerIndexPtr()[col + 1]; ++k) {
      const int row = a_.innerIndexPtr()[k];
      if (row == col) diagonalIndex_[static_cast<size_t>(col)] = k;
      else if (fixed_[static_cast<size_t>(row / 3)] || fixed_[static_cast<size_t>(col / 3)]) fixedEntries_.push_back(k);
    }
  }
  nodeElements_.resize(static_cast<size_t>(n));
  const auto& tets = field_.restMesh().tets;
  for (size_t e = 0; e < tets.size(); ++e)
    for (int node : tets[e]) nodeElements_[static_cast<size_t>(node)].emplace_back(int(e), field_.restVolume(int(e)));
  nodal_.assign(static_cast<size_t>(n), Mat3::Identity());
}

void TissueSystem::setRegularisation(const std::vector<int>& nodes, double kv) {
  regularisation_.setZero();
  for (int n : nodes) regularisation_.segment<3>(3 * n).setConstant(kv);
  restFactorised_ = false;
}

void TissueSystem::setMode(TissueSolverMode mode) {
  mode_ = mode;
  restFactorised_ = false;
}

Status TissueSystem::assembleSystem(Eigen::SparseMatrix<double>& a, TissueTangent tangent) const {
  if (Status st = field_.assembleInto(a, 1.0, tangent); !st) return st;
  double* values = a.valuePtr();
  for (int d = 0; d < dofCount(); ++d) values[diagonalIndex_[static_cast<size_t>(d)]] += regularisation_[d];
  // Dirichlet nodes: identity rows and columns, zero right-hand side (their increment is zero).
  for (int k : fixedEntries_) values[k] = 0.0;
  for (int node = 0; node < nodeCount(); ++node)
    if (fixed_[static_cast<size_t>(node)])
      for (int c = 0; c < 3; ++c) values[diagonalIndex_[static_cast<size_t>(3 * node + c)]] = 1.0;
  return {};
}

Status TissueSystem::assembleAndFactorise(SparseCholesky& chol) {
  if (Status st = assembleSystem(a_, tangent_); !st) return st;
  if (chol.size() != a_.rows())
    if (Status st = chol.analyze(a_); !st) return st;
  Status st = chol.factorize(a_);
  if (!st && tangent_ == TissueTangent::full && chol.notPositiveDefinite()) {
    // this step on R K0 Rᵀ
    ++tangentFallbacks_;
    if (Status as = assembleSystem(a_); !as) return as;
    st = chol.factorize(a_);
  }
  if (!st) return makeError("tissue: " + st.error());
  return {};
}

void TissueSystem::updateNodalRotations() {
  // R̄ of a node: the volume-weighted mean of its elements' rotations, as a unit quaternion.
  std::vector<Quat> q(static_cast<size_t>(field_.elementCount()));
  for (int e = 0; e < field_.elementCount(); ++e) q[static_cast<size_t>(e)] = Quat(field_.rotation(e));
  for (int n = 0; n < nodeCount(); ++n) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    const auto& list = nodeElements_[static_cast<size_t>(n)];
    const Eigen::Vector4d ref = q[static_cast<size_t>(list.front().first)].coeffs();
    for (const auto& [e, volume] : list) {
      const Eigen::Vector4d c = q[static_cast<size_t>(e)].coeffs();
      sum += (c.dot(ref) < 0 ? -volume : volume) * c;  // q and −q are the same rotation
    }
    nodal_[static_cast<size_t>(n)] = Quat(sum.normalized()).toRotationMatrix();
  }
}

Status TissueSystem::freeMotion(const Eigen::VectorXd& externalForce, Eigen::VectorXd& xFree) {
  // The mode of this step: the configured one, or exact once after a failed fast step (see Scene::step).
  activeMode_ = exactOnce_ ? TissueSolverMode::exact : mode_;
  exactOnce_ = false;
  if (activeMode_ != TissueSolverMode::exact && !restFactorised_)
    if (Status st = factoriseRest(); !st) return st;
  field_.updateRotations(x_);
  if (activeMode_ == TissueSolverMode::exact) {
    if (Status st = assembleAndFactorise(chol_); !st) return st;
  } else {
    updateNodalRotations();
  }
  Eigen::VectorXd& b = freeForce_;
  if (externalForce.size() == dofCount()) b = externalForce;
  else b.setZero(dofCount());
  field_.addForceAtLastRotations(b);  // at x_, from the rotation update above
  for (int node = 0; node < nodeCount(); ++node)
    if (fixed_[static_cast<size_t>(node)]) b.segment<3>(3 * node).setZero();
  Eigen::MatrixXd x;
  if (activeMode_ == TissueSolverMode::exact) {
    chol_.solve(b, x);
    xFree = x.col(0);
  } else if (activeMode_ == TissueSolverMode::pcg) {
    if (Status st = assembleCurrent(); !st) return st;
    if (Status st = solvePcg(b, x); !st) return st;
    xFree = x.col(0);
  } else {
    restChol_.solve(rotateToRest(b), x);
    xFree = x.col(0);
    rotateFromRest(xFree);
  }
  return {};
}

Eigen::VectorXd TissueSystem::rotateToRest(const Eigen::VectorXd& v) const {
  Eigen::VectorXd r(v.size());
  for (int n = 0; n < nodeCount(); ++n) r.segment<3>(3 * n) = nodal_[static_cast<size_t>(n)].transpose() * v.segment<3>(3 * n);
  return r;
}

void TissueSystem::rotateFromRest(Eigen::VectorXd& v) const {
  for (int n = 0; n < nodeCount(); ++n) v.segment<3>(3 * n) = nodal_[static_cast<size_t>(n)] * v.segment<3>(3 * n).eval();
}

std::size_t TissueSystem::restCacheBytes() const {
  return restColumns_.size() * std::size_t(dofCount()) * 3 * sizeof(double);
}

void TissueSystem::ensureRestColumns(const std::vector<int>& nodes) {
  ++useClock_;
  std::vector<int> missing;
  for (int n : nodes) {
    const auto it = restSlot_.find(n);
    if (it == restSlot_.end()) missing.push_back(n);
    else slotUse_[static_cast<size_t>(it->second)] = useClock_;
  }
  if (missing.empty()) return;
  if (restColumns_.size() > static_cast<size_t>(slots_)) {  // after a refactorisation: all slots go
    restColumns_.resize(static_cast<size_t>(slots_));
    slotNode_.resize(static_cast<size_t>(slots_));
    slotUse_.resize(static_cast<size_t>(slots_));
    freeSlots_.clear();
  }
  // Over the budget: free the least recently used slots of nodes outside `nodes`, as many as needed.
  const std::size_t perSlot = std::size_t(dofCount()) * 3 * sizeof(double);
  if (cacheBudget_ > 0 && (restSlot_.size() + missing.size()) * perSlot > cacheBudget_) {
    std::vector<int> sorted = nodes;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> candidates;
    for (int s = 0; s < slots_; ++s) {
      const int n = slotNode_[static_cast<size_t>(s)];
      if (n >= 0 && !std::binary_search(sorted.begin(), sorted.end(), n)) candidates.push_back(s);
    }
    std::sort(candidates.begin(), candidates.end(),
              [this](int a, int b) { return slotUse_[static_cast<size_t>(a)] < slotUse_[static_cast<size_t>(b)]; });
    for (int s : candidates) {
      if ((restSlot_.size() + missing.size()) * perSlot <= cacheBudget_) break;
      restSlot_.erase(slotNode_[static_cast<size_t>(s)]);
      slotNode_[static_cast<size_t>(s)] = -1;
      freeSlots_.push_back(s);
    }
  }
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(dofCount(), 3 * Eigen::Index(missing.size())), x;
  for (size_t k = 0; k < missing.size(); ++k)
    if (!fixed_[static_cast<size_t>(missing[k])])
      for (int c = 0; c < 3; ++c) e(3 * missing[k] + c, 3 * Eigen::Index(k) + c) = 1.0;
  restChol_.solve(e, x);
  for (size_t k = 0; k < missing.size(); ++k) {
    int slot;
    if (!freeSlots_.empty()) {
      slot = freeSlots_.back();
      freeSlots_.pop_back();
      restColumns_[static_cast<size_t>(slot)] = x.middleCols<3>(3 * Eigen::Index(k));
    } else {
      slot = slots_++;
      restColumns_.emplace_back(x.middleCols<3>(3 * Eigen::Index(k)));
      slotNode_.push_back(-1);
      slotUse_.push_back(0);
    }
    slotNode_[static_cast<size_t>(slot)] = missing[k];
    slotUse_[static_cast<size_t>(slot)] = useClock_;
    restSlot_[missing[k]] = slot;
  }
}

Status TissueSystem::compliance(const RowMatrix& hv, Eigen::MatrixXd& wv) {
  if (activeMode_ != TissueSolverMode::warped) {
    // A fixed node has no compliance: a constraint touching it must not see the identity on its rows.
    Eigen::MatrixXd h = Eigen::MatrixXd(hv.transpose());
    for (int node = 0; node < nodeCount(); ++node)
      if (fixed_[static_cast<size_t>(node)]) h.middleRows<3>(3 * node).setZero();
    if (activeMode_ == TissueSolverMode::pcg) {
      if (Status st = solvePcg(h, pcgResponse_); !st) return st;
      wv = h.transpose() * pcgResponse_;
      wv = (0.5 * (wv + wv.transpose())).eval();
      return {};
    }
    chol_.solveHalf(h, half_);
    wv.setZero(half_.cols(), half_.cols());
    wv.selfadjointView<Eigen::Lower>().rankUpdate(half_.transpose());  // YᵀY, half the flops
    wv = wv.selfadjointView<Eigen::Lower>();
    return {};
  }
  // Warped: W_v = (H_v R̄) A₀⁻¹ (H_v R̄)ᵀ restricted to the nodes H_v touches.
  activeNodes_.clear();
  for (int k = 0; k < hv.nonZeros(); ++k) activeNodes_.push_back(hv.innerIndexPtr()[k] / 3);
  std::sort(activeNodes_.begin(), activeNodes_.end());
  activeNodes_.erase(std::unique(activeNodes_.begin(), activeNodes_.end()), activeNodes_.end());
  ensureRestColumns(activeNodes_);
  const Eigen::Index m = Eigen::Index(activeNodes_.size());
  activeSlots_.resize(activeNodes_.size());
  for (size_t a = 0; a < activeNodes_.size(); ++a) activeSlots_[a] = restSlot_.at(activeNodes_[a]);
  triplets_.clear();
  for (int r = 0; r < hv.outerSize(); ++r)
    for (RowMatrix::InnerIterator it(hv, r); it; ++it) {
      const int node = int(it.col()) / 3, c = int(it.col()) % 3;
      const int a = int(std::lower_bound(activeNodes_.begin(), activeNodes_.end(), node) - activeNodes_.begin());
      // (h R̄)_a = h_a R̄_a: row c of R̄_a scaled by the coefficient.
      for (int k = 0; k < 3; ++k)
        triplets_.emplace_back(r, 3 * a + k, it.value() * nodal_[static_cast<size_t>(node)](c, k));
    }
  activeH_.resize(hv.rows(), 3 * m);
  activeH_.setFromTriplets(triplets_.begin(), triplets_.end());
  // A₀⁻¹ on the active DoFs: constant while the same nodes are touched (most steps: A₀ is the rest
  // matrix, only H̃ turns with the rotations), gathered again only when the set changes.
  if (activeNodes_ != restActiveNodes_) {
    restActive_.resize(3 * m, 3 * m);
    for (Eigen::Index a = 0; a < m; ++a) {
      const int slot = activeSlots_[size_t(a)];
      for (Eigen::Index b = 0; b < m; ++b)
        restActive_.block<3, 3>(3 * b, 3 * a) = restColumns_[size_t(slot)].middleRows<3>(3 * activeNodes_[size_t(b)]);
    }
    restActiveNodes_ = activeNodes_;
  }
  // H̃ has at most 12 entries a row: both products below are sparse × dense.
  restTimesH_.noalias() = restActive_ * activeH_.transpose();
  wv.noalias() = activeH_ * restTimesH_;
  return {};
}

void TissueSystem::response(const Eigen::VectorXd& lambda, Eigen::VectorXd& dx) const {
  if (activeMode_ == TissueSolverMode::exact) {
    Eigen::MatrixXd y = half_ * lambda, x;
    chol_.solveHalfBack(y, x);
    dx = x.col(0);
    return;
  }
  if (activeMode_ == TissueSolverMode::pcg) {
    dx = pcgResponse_ * lambda;
    return;
  }
  // One solve with the rest factor, A₀⁻¹ (R̄ᵀ H_vᵀ λ): the same as Σ_a (cached columns of node a) g_a
  // (what W_v was built from) up to rounding, reading the factor once instead of 3N × 3m columns.
  responseG_.noalias() = activeH_.transpose() * lambda;  // R̄ᵀ H_vᵀ λ on the active DoFs
  responseRhs_.setZero(dofCount(), 1);
  for (size_t a = 0; a < activeNodes_.size(); ++a)
    if (!fixed_[static_cast<size_t>(activeNodes_[a])])  // as for the cached columns: none on a fixed node
      responseRhs_.block<3, 1>(3 * activeNodes_[a], 0) = responseG_.segment<3>(3 * Eigen::Index(a));
  restChol_.solve(responseRhs_, responseX_);
  dx = responseX_.col(0);
  rotateFromRest(dx);
}

void TissueSystem::response(const Eigen::VectorXd& lambda, const std::vector<int>& nodes, Eigen::VectorXd& dx) const {
  if (activeMode_ == TissueSolverMode::exact) {  // the back-substitution gives all nodes at once
    response(lambda, dx);
    return;
  }
  if (dx.size() != dofCount()) dx.setZero(dofCount());
  if (activeMode_ == TissueSolverMode::pcg) {
    for (int n : nodes) dx.segment<3>(3 * n).noalias() = pcgResponse_.middleRows<3>(3 * n) * lambda;
    return;
  }
  if (nodes != gatheredNodes_ || activeNodes_ != gatheredActive_) {
    const Eigen::Index rows = 3 * Eigen::Index(nodes.size()), cols = 3 * Eigen::Index(activeNodes_.size());
    gathered_.resize(rows, cols);
    for (size_t a = 0; a < activeNodes_.size(); ++a) {
      const auto& column = restColumns_[size_t(activeSlots_[a])];
      for (size_t k = 0; k < nodes.size(); ++k)
        gathered_.block<3, 3>(3 * Eigen::Index(k), 3 * Eigen::Index(a)) = column.middleRows<3>(3 * nodes[k]);
    }
    gatheredNodes_ = nodes;
    gatheredActive_ = activeNodes_;
  }
  responseG_.noalias() = activeH_.transpose() * lambda;
  responseNodes_.noalias() = gathered_ * responseG_;
  for (size_t k = 0; k < nodes.size(); ++k)
    dx.segment<3>(3 * nodes[k]) = nodal_[static_cast<size_t>(nodes[k])] * responseNodes_.segment<3>(3 * Eigen::Index(k));
}

void TissueSystem::applyIncrement(const Eigen::VectorXd& dx, double scale) {
  for (int node = 0; node < nodeCount(); ++node)
    if (!fixed_[static_cast<size_t>(node)]) x_.col(node) += scale * dx.segment<3>(3 * node);
}

}  // namespace needlesteer::engine
