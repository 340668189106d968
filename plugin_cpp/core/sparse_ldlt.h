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
// scatters: 8.1 s a factorisation of igea's 134k vertices (19.6M nonzeros in L). A progress poll
// every few columns; the result is that of a direct solve (no iteration tolerance).
//
// Threads: the subtrees of the elimination tree below a fixed split are factorised as parallel
// tasks, then the supernodes above it one by one with their large dense products and solves cut
// into row chunks shared by the threads. The result does not depend on the thread count: every
// supernode applies its updates in a fixed order (ascending source supernode), each dense kernel
// runs on one thread, and the chunks are a function of the sizes alone.
//
// The pattern is analysed once (ordering, elimination tree, supernodes and their rows);
// factorize() then takes any matrix with that pattern, reading the values through a fixed slot
// map, so refilling the values of one Eigen::SparseMatrix and refactorising allocates nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <utility>
#include <vector>

#include "common.h"

namespace mf {

class SparseLDLT {
 public:
  /// Ordering and symbolic analysis of A's pattern: A square, compressed, column-major, both
  /// triangles stored (only the pattern is read). Calls progress->tick() between its parts
  /// (which throws Cancelled on a stop request).
  void analyze(const Eigen::SparseMatrix<double>& A, Progress* progress = nullptr);

  /// Numeric factorisation A = L L^T of A, which has the analysed pattern, on `threads`
  /// threads (the same bits for every count). Polls `progress` every few columns and throws
  /// Cancelled after a stop request. Returns false if a pivot is not positive (A not positive
  /// definite, or NaN in it).
  bool factorize(const Eigen::SparseMatrix<double>& A, Progress* progress = nullptr, int threads = 1);

  /// X with A X = B, for the last factorised A (B #rows by any number of columns), on `threads`
  /// threads (the same bits for every count).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B, int threads = 1) const;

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
  // Updates into supernode s: Ud_[Up_[s] .. Up_[s + 1]) the source supernodes d (ascending) and
  // Ur_ the range [first, end) of d's rows below it that fall in s's columns.
  std::vector<int> Up_, Ud_, split_;  // split_[s]: the first update of s's second group
  std::vector<std::pair<int, int>> Ur_;
  // The schedule: subtrees (supernodes lo .. root, postorder) as tasks, then the rest (top_).
  std::vector<std::pair<int, int>> tasks_;
  std::vector<int> top_;
  // Work arrays of factorize(), one per thread: row -> local row of the current supernode, and
  // the product of an update.
  std::vector<std::vector<int>> local_;
  std::vector<std::vector<double>> work_, extra_;

  struct Run;
  void schedule(const std::vector<int>& parent);
  bool factor_supernode(int s, Run& run, int tid, int threads);
  void apply_updates(int s, int u0, int u1, double* target, const std::vector<int>& local, std::vector<double>& work,
                     int threads, Run& run) const;
};

}  // namespace mf
