// Sparse LDL^T factorisation of a symmetric positive definite matrix that can be cancelled.
//
// Eigen's SimplicialLDLT cannot be interrupted: one numeric factorisation of l0 denoising's
// position system takes 0.1 to 0.3 s on a 37k-vertex mesh, far above the 0.2 s in which a
// filter must notice a Cancel. This is the same method (an AMD fill-reducing ordering, then
// the up-looking LDL^T of T. A. Davis, "Algorithm 849: A concise sparse Cholesky
// factorization package", ACM TOMS 31(4), 2005), with a progress tick every few columns, so
// the result is that of a direct solve (no iteration tolerance) and is deterministic: serial,
// in a fixed order, whatever the thread count.
//
// The pattern is analysed once (ordering, elimination tree, column counts); factorize() then
// takes any matrix with that pattern, reading the values through a fixed slot map, so refilling
// the values of one Eigen::SparseMatrix and refactorising allocates nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "common.h"

namespace mf {

class SparseLDLT {
 public:
  /// Ordering and symbolic analysis of A's pattern: A square, compressed, column-major, both
  /// triangles stored (only the pattern is read).
  void analyze(const Eigen::SparseMatrix<double>& A);

  /// Numeric factorisation of A, which has the analysed pattern. Calls progress->tick() every
  /// few columns (which throws Cancelled on a stop request). Returns false if a pivot is not
  /// positive (A not positive definite, or NaN in it).
  bool factorize(const Eigen::SparseMatrix<double>& A, Progress* progress = nullptr);

  /// X with A X = B, for the last factorised A (B #rows by any number of columns).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  /// Nonzeros of L below the diagonal (the fill the ordering achieved).
  Eigen::Index factor_nonzeros() const { return static_cast<Eigen::Index>(Li_.size()); }

 private:
  int n_ = 0;
  Eigen::Index nnz_ = 0;      // of the analysed pattern
  std::vector<int> order_;    // order_[k]: the row/column of A eliminated k-th (AMD)
  // Upper triangle of the permuted matrix, by columns: rows Ci_ and value slots Cs_ of A.
  std::vector<int> Cp_, Ci_, Cs_;
  std::vector<int> parent_;   // elimination tree
  std::vector<int> Lp_, Li_;  // L (unit lower, without the diagonal) by columns
  std::vector<double> Lx_, D_;
  // Work arrays of factorize().
  std::vector<double> y_;
  std::vector<int> pattern_, flag_, lnz_;
};

}  // namespace mf
