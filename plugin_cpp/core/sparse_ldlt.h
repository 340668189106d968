// Sparse Cholesky factorisation of a symmetric positive definite matrix that can be cancelled.
//
// Eigen's SimplicialLDLT cannot be interrupted: one numeric factorisation of l0 denoising's
// position system takes 0.1 to 0.3 s on a 37k-vertex mesh, far above the 0.2 s in which a
// filter must notice a Cancel. This is a supernodal left-looking Cholesky (Ng and Peyton,
// "Block sparse Cholesky algorithms on advanced uniprocessor computers", SIAM J. Sci. Comput.
// 14(5), 1993; the form of CHOLMOD's supernodal factorisation, T. A. Davis, "Direct Methods for
// Sparse Linear Systems", SIAM 2006): an AMD fill-reducing ordering, postordered along its
// elimination tree, so that columns of L with the same pattern are adjacent and stored as one
// dense block (a supernode), updated by dense products of the blocks below it. The scalar
// up-looking LDL^T it replaces (Davis's Algorithm 849) spent most of its time in indirect
// scatters: 8.1 s a factorisation of igea's 134k vertices (19.6M nonzeros in L). A progress tick
// every few columns; the result is that of a direct solve (no iteration tolerance) and is
// deterministic: serial, in a fixed order, the dense kernels on one thread, whatever the thread
// count.
//
// The pattern is analysed once (ordering, elimination tree, supernodes and their rows);
// factorize() then takes any matrix with that pattern, reading the values through a fixed slot
// map, so refilling the values of one Eigen::SparseMatrix and refactorising allocates nothing.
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

  /// Numeric factorisation A = L L^T of A, which has the analysed pattern. Calls
  /// progress->tick() every few columns (which throws Cancelled on a stop request). Returns
  /// false if a pivot is not positive (A not positive definite, or NaN in it).
  bool factorize(const Eigen::SparseMatrix<double>& A, Progress* progress = nullptr);

  /// X with A X = B, for the last factorised A (B #rows by any number of columns).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  /// Nonzeros of L below the diagonal (the fill the ordering achieved).
  Eigen::Index factor_nonzeros() const { return factor_nonzeros_; }

 private:
  int n_ = 0;
  Eigen::Index nnz_ = 0;      // of the analysed pattern
  std::vector<int> order_;    // order_[k]: the row/column of A eliminated k-th
  // Lower triangle of the permuted matrix, by columns: rows Ai_ and value slots As_ of A.
  std::vector<int> Ap_, Ai_, As_;
  // Supernode s: columns first_[s] .. first_[s + 1] - 1; its rows below them Ri_[Rp_[s] ..
  // Rp_[s + 1]) (ascending); its dense column-major block of (columns + rows below) x columns
  // at Lx_[off_[s]].
  std::vector<int> first_, Rp_, Ri_, super_of_;
  std::vector<Eigen::Index> off_;
  std::vector<double> Lx_;
  Eigen::Index factor_nonzeros_ = 0;
  // Work arrays of factorize().
  std::vector<int> local_, head_, next_, pos_;
  std::vector<double> work_;
};

}  // namespace mf
