#include "needlesteer/engine/sparse_cholesky.hpp"

#include <cholmod.h>

#include <string>

namespace needlesteer::engine {

struct SparseCholesky::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  // Workspaces kept between solves so that a control step does not allocate (cholmod_solve2). One set
  // per kind of solve: they differ in width (1 column for the free motion, one per constraint row for
  // the compliance), and a shared set would be reallocated, megabytes at a time, on every call.
  struct Workspace {
    cholmod_dense* x = nullptr;
    cholmod_dense* y = nullptr;
    cholmod_dense* e = nullptr;
  };
  enum Kind { kSolve, kPermute, kLower, kUpper, kUnpermute, kKinds };
  mutable Workspace work[kKinds];
  mutable Eigen::MatrixXd permuted;
  int n = 0;
  bool numeric = false;
  bool notPositiveDefinite = false;

  Impl() {
    cholmod_start(&common);
    common.supernodal = CHOLMOD_AUTO;
    common.final_ll = 1;  // LLᵀ also for simplicial factors: the half solves need it
    common.print = 0;
  }
  ~Impl() {
    for (Workspace& w : work)
      for (cholmod_dense** d : {&w.x, &w.y, &w.e}) cholmod_free_dense(d, &common);
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }

  // A view of an Eigen matrix as a CHOLMOD matrix, without copying.
  static cholmod_sparse view(const Eigen::SparseMatrix<double>& A) {
    cholmod_sparse s{};
    s.nrow = static_cast<size_t>(A.rows());
    s.ncol = static_cast<size_t>(A.cols());
    s.nzmax = static_cast<size_t>(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = -1;  // symmetric, lower triangle used
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
  static cholmod_dense view(const Eigen::MatrixXd& B) {
    cholmod_dense d{};
    d.nrow = static_cast<size_t>(B.rows());
    d.ncol = static_cast<size_t>(B.cols());
    d.nzmax = d.nrow * d.ncol;
    d.d = d.nrow;
    d.x = const_cast<double*>(B.data());
    d.xtype = CHOLMOD_REAL;
    d.dtype = CHOLMOD_DOUBLE;
    return d;
  }

  void run(int sys, Kind kind, const Eigen::MatrixXd& b, Eigen::MatrixXd& out) const {
    cholmod_dense bv = view(b);
    auto& c = const_cast<cholmod_common&>(common);
    Workspace& w = work[kind];
    cholmod_solve2(sys, factor, &bv, nullptr, &w.x, nullptr, &w.y, &w.e, &c);
    out.resize(b.rows(), b.cols());
    std::copy_n(static_cast<const double*>(w.x->x), out.size(), out.data());
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

Status SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != A.cols() || !A.isCompressed()) return makeError("sparse Cholesky: matrix must be square and compressed");
  if (impl_->factor) cholmod_free_factor(&impl_->factor, &impl_->common);
  cholmod_sparse a = Impl::view(A);
  impl_->factor = cholmod_analyze(&a, &impl_->common);
  if (!impl_->factor || impl_->common.status < CHOLMOD_OK)
    return makeError("sparse Cholesky: symbolic analysis failed (CHOLMOD status " +
                     std::to_string(impl_->common.status) + ")");
  impl_->n = static_cast<int>(A.rows());
  impl_->numeric = false;
  return {};
}

Status SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  impl_->notPositiveDefinite = false;
  if (!impl_->factor || A.rows() != impl_->n) return makeError("sparse Cholesky: factorize() before analyze()");
  cholmod_sparse a = Impl::view(A);
  cholmod_factorize(&a, impl_->factor, &impl_->common);
  impl_->numeric = impl_->common.status == CHOLMOD_OK;
  impl_->notPositiveDefinite = impl_->common.status == CHOLMOD_NOT_POSDEF;
  if (impl_->notPositiveDefinite)
    return makeError("sparse Cholesky: the matrix is not positive definite (at column " +
                     std::to_string(impl_->factor->minor) + "): check the fixed nodes and the regularisation");
  if (!impl_->numeric)
    return makeError("sparse Cholesky: numeric factorisation failed (CHOLMOD status " +
                     std::to_string(impl_->common.status) + ")");
  return {};
}

bool SparseCholesky::factorized() const { return impl_->numeric; }
bool SparseCholesky::notPositiveDefinite() const { return impl_->notPositiveDefinite; }
int SparseCholesky::size() const { return impl_->n; }

void SparseCholesky::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
  impl_->run(CHOLMOD_A, Impl::kSolve, b, x);
}

void SparseCholesky::solveHalf(const Eigen::MatrixXd& b, Eigen::MatrixXd& y) const {
  impl_->run(CHOLMOD_P, Impl::kPermute, b, impl_->permuted);
  impl_->run(CHOLMOD_L, Impl::kLower, impl_->permuted, y);
}

void SparseCholesky::solveHalfBack(const Eigen::MatrixXd& y, Eigen::MatrixXd& x) const {
  impl_->run(CHOLMOD_Lt, Impl::kUpper, y, impl_->permuted);
  impl_->run(CHOLMOD_Pt, Impl::kUnpermute, impl_->permuted, x);
}

long SparseCholesky::factorNonZeros() const {
  if (!impl_->factor) return 0;
  if (impl_->factor->is_super) return static_cast<long>(impl_->factor->xsize);
  return static_cast<long>(impl_->factor->nzmax);
}

}  // namespace needlesteer::engine
