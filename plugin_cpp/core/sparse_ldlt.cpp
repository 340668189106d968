#include "sparse_ldlt.h"

#include <Eigen/OrderingMethods>
#include <cmath>

namespace mf {

namespace {
constexpr int kColumnsPerTick = 16;  // a column costs at most a few ms (the dense tail of L)
}

void SparseLDLT::analyze(const Eigen::SparseMatrix<double>& A) {
  require(A.rows() == A.cols() && A.isCompressed(), "SparseLDLT: the matrix must be square and compressed");
  n_ = static_cast<int>(A.rows());
  nnz_ = A.nonZeros();
  const int n = n_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(A, perm);  // perm.indices()[k]: the original index placed k-th
  order_.assign(perm.indices().data(), perm.indices().data() + n);
  std::vector<int> pos(n);
  for (int k = 0; k < n; ++k) pos[order_[k]] = k;

  // The permuted upper triangle (row <= column), by columns, with the slot of each value in A.
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  Cp_.assign(n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int s = outer[j]; s < outer[j + 1]; ++s)
      if (pos[inner[s]] <= pos[j]) ++Cp_[pos[j] + 1];
  for (int k = 0; k < n; ++k) Cp_[k + 1] += Cp_[k];
  Ci_.resize(Cp_[n]);
  Cs_.resize(Cp_[n]);
  std::vector<int> next(Cp_.begin(), Cp_.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int s = outer[j]; s < outer[j + 1]; ++s)
      if (pos[inner[s]] <= pos[j]) {
        const int at = next[pos[j]]++;
        Ci_[at] = pos[inner[s]];
        Cs_[at] = s;
      }

  // Elimination tree and the number of entries of each column of L (Davis's ldl_symbolic).
  parent_.assign(n, -1);
  flag_.assign(n, -1);
  lnz_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    flag_[k] = k;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p)
      for (int i = Ci_[p]; i < k && flag_[i] != k; i = parent_[i]) {
        if (parent_[i] == -1) parent_[i] = k;
        ++lnz_[i];
        flag_[i] = k;
      }
  }
  Lp_.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) Lp_[k + 1] = Lp_[k] + lnz_[k];
  Li_.resize(Lp_[n]);
  Lx_.resize(Lp_[n]);
  D_.resize(n);
  y_.assign(n, 0.0);
  pattern_.resize(n);
}

bool SparseLDLT::factorize(const Eigen::SparseMatrix<double>& A, Progress* progress) {
  const int n = n_;
  require(A.rows() == n && A.cols() == n && A.isCompressed() && A.nonZeros() == nnz_,
          "SparseLDLT: factorize() needs a matrix with the analysed pattern");
  const double* ax = A.valuePtr();
  // Row k of L by a sparse triangular solve with the rows of L above it (Davis's ldl_numeric):
  // the pattern of row k is the union of the elimination-tree paths from the entries of column k.
  for (int k = 0; k < n; ++k) {
    if (progress && k % kColumnsPerTick == 0) progress->tick();
    int top = n;
    flag_[k] = k;
    lnz_[k] = 0;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
      int i = Ci_[p];
      y_[i] += ax[Cs_[p]];
      int len = 0;
      for (; flag_[i] != k; i = parent_[i]) {
        pattern_[len++] = i;
        flag_[i] = k;
      }
      while (len > 0) pattern_[--top] = pattern_[--len];
    }
    double d = y_[k];
    y_[k] = 0.0;
    for (; top < n; ++top) {
      const int i = pattern_[top];
      const double yi = y_[i];
      y_[i] = 0.0;
      const int end = Lp_[i] + lnz_[i];
      for (int p = Lp_[i]; p < end; ++p) y_[Li_[p]] -= Lx_[p] * yi;
      const double l = yi / D_[i];
      d -= l * yi;
      Li_[end] = k;
      Lx_[end] = l;
      ++lnz_[i];
    }
    D_[k] = d;
    if (!(d > 0)) {  // also NaN; leave the work arrays clean for the next call
      std::fill(y_.begin(), y_.end(), 0.0);
      return false;
    }
  }
  return true;
}

Eigen::MatrixXd SparseLDLT::solve(const Eigen::MatrixXd& B) const {
  require(B.rows() == n_, "SparseLDLT: the right-hand side has another number of rows than the matrix");
  Eigen::MatrixXd X(B.rows(), B.cols());
  Eigen::VectorXd x(n_);
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    for (int k = 0; k < n_; ++k) x[k] = B(order_[k], c);
    for (int j = 0; j < n_; ++j)  // L y = b
      for (int p = Lp_[j]; p < Lp_[j + 1]; ++p) x[Li_[p]] -= Lx_[p] * x[j];
    for (int j = 0; j < n_; ++j) x[j] /= D_[j];
    for (int j = n_ - 1; j >= 0; --j)  // L^T x = y
      for (int p = Lp_[j]; p < Lp_[j + 1]; ++p) x[j] -= Lx_[p] * x[Li_[p]];
    for (int k = 0; k < n_; ++k) X(order_[k], c) = x[k];
  }
  return X;
}

}  // namespace mf
