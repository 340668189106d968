#include "sparse_ldlt.h"

#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>

namespace mf {

namespace {
constexpr int kColumnsPerTick = 16;  // a column costs at most a few ms (the dense tail of L)

using Block = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// Eigen's dense products split their blocking by the OpenMP thread count: keep them on one
// thread so that the factor has the same bits whatever the caller's count.
class SerialEigen {
 public:
  SerialEigen() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialEigen() { omp_set_num_threads(previous_); }
  SerialEigen(const SerialEigen&) = delete;
  SerialEigen& operator=(const SerialEigen&) = delete;

 private:
  int previous_;
};

// The permuted upper triangle (row <= column) of A's pattern under `order`, by columns, with the
// slot of each entry in A.
void permuted_upper(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order, std::vector<int>& Cp,
                    std::vector<int>& Ci, std::vector<int>& Cs) {
  const int n = static_cast<int>(A.rows());
  std::vector<int> pos(n);
  for (int k = 0; k < n; ++k) pos[order[k]] = k;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  Cp.assign(n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int s = outer[j]; s < outer[j + 1]; ++s)
      if (pos[inner[s]] <= pos[j]) ++Cp[pos[j] + 1];
  for (int k = 0; k < n; ++k) Cp[k + 1] += Cp[k];
  Ci.resize(Cp[n]);
  Cs.resize(Cp[n]);
  std::vector<int> next(Cp.begin(), Cp.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int s = outer[j]; s < outer[j + 1]; ++s)
      if (pos[inner[s]] <= pos[j]) {
        const int at = next[pos[j]]++;
        Ci[at] = pos[inner[s]];
        Cs[at] = s;
      }
}

// Elimination tree and the number of entries below the diagonal of each column of L (Davis's
// ldl_symbolic) from the upper triangle C.
void etree_and_counts(int n, const std::vector<int>& Cp, const std::vector<int>& Ci, std::vector<int>& parent,
                      std::vector<int>& count) {
  parent.assign(n, -1);
  count.assign(n, 0);
  std::vector<int> flag(n, -1);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (int p = Cp[k]; p < Cp[k + 1]; ++p)
      for (int i = Ci[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++count[i];
        flag[i] = k;
      }
  }
}

// Postorder of the forest `parent` (children visited in ascending order): post[k] = the node
// visited k-th.
std::vector<int> postorder(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> head(n, -1), next(n, -1), post, stack;
  for (int j = n - 1; j >= 0; --j)  // children lists in ascending order
    if (parent[j] >= 0) {
      next[j] = head[parent[j]];
      head[parent[j]] = j;
    }
  post.reserve(n);
  for (int root = 0; root < n; ++root) {
    if (parent[root] >= 0) continue;
    stack.push_back(root);
    while (!stack.empty()) {
      const int j = stack.back();
      if (head[j] >= 0) {  // descend into the next unvisited child
        const int c = head[j];
        head[j] = next[c];
        stack.push_back(c);
      } else {
        post.push_back(j);
        stack.pop_back();
      }
    }
  }
  return post;
}
// The first column of each supernode, then n. Fundamental supernodes first: column j joins
// j - 1's when it is j - 1's parent and has its pattern (one entry fewer: j itself). Then
// relaxed (CHOLMOD's rule and thresholds): a supernode joins the one after it when that one is
// its parent and the merged block stays small or mostly nonzero; its entries missing from L are
// stored as zeros, and the dense kernels on fewer, larger blocks more than pay for them (most
// fundamental supernodes of a surface mesh's matrix are one to three columns wide).
std::vector<int> relaxed_supernodes(const std::vector<int>& parent, const std::vector<int>& count) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> fund(1, 0);
  for (int j = 1; j < n; ++j)
    if (!(parent[j - 1] == j && count[j - 1] == count[j] + 1)) fund.push_back(j);
  fund.push_back(n);
  const int nf = static_cast<int>(fund.size()) - 1;
  std::vector<int> super_of(n);
  for (int s = 0; s < nf; ++s)
    for (int j = fund[s]; j < fund[s + 1]; ++j) super_of[j] = s;
  // From the last supernode down: a group of adjacent supernodes ending at column `last` takes
  // in the one before it (columns [fund[c], fund[c + 1])) when c's parent is in the group.
  std::vector<int> first;
  if (nf == 0) return {0};
  int top = nf - 1, last = n - 1;
  double nonzeros = 0;  // of L (diagonal included) in the group's columns
  for (int j = fund[top]; j <= last; ++j) nonzeros += count[j] + 1;
  for (int c = nf - 2; c >= 0; --c) {
    const int pc = parent[fund[c + 1] - 1];
    const int sp = pc >= 0 ? super_of[pc] : -1;
    double add = 0;
    for (int j = fund[c]; j < fund[c + 1]; ++j) add += count[j] + 1;
    const double cols = last - fund[c] + 1, below = count[last];
    const double entries = cols * (cols + 1) / 2 + cols * below;
    const double zeros = (entries - nonzeros - add) / entries;
    const bool merge = sp > c && sp <= top &&
                       (cols <= 4 || (cols <= 16 && zeros < 0.8) || (cols <= 48 && zeros < 0.1) || zeros < 0.05);
    if (merge) {
      nonzeros += add;
    } else {
      first.push_back(fund[c + 1]);
      top = c;
      last = fund[c + 1] - 1;
      nonzeros = add;
    }
  }
  first.push_back(0);
  std::reverse(first.begin(), first.end());
  first.push_back(n);
  return first;
}
}  // namespace

void SparseLDLT::analyze(const Eigen::SparseMatrix<double>& A) {
  require(A.rows() == A.cols() && A.isCompressed(), "SparseLDLT: the matrix must be square and compressed");
  n_ = static_cast<int>(A.rows());
  nnz_ = A.nonZeros();
  const int n = n_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(A, perm);  // perm.indices()[k]: the original index placed k-th
  std::vector<int> amd(perm.indices().data(), perm.indices().data() + n);

  // Postordering the elimination tree keeps the fill and makes each chain of columns with
  // nested patterns contiguous.
  std::vector<int> Cp, Ci, Cs, parent, count;
  permuted_upper(A, amd, Cp, Ci, Cs);
  etree_and_counts(n, Cp, Ci, parent, count);
  const std::vector<int> post = postorder(parent);
  order_.resize(n);
  for (int k = 0; k < n; ++k) order_[k] = amd[post[k]];
  permuted_upper(A, order_, Cp, Ci, Cs);
  etree_and_counts(n, Cp, Ci, parent, count);

  // The lower triangle by columns: upper column k's entry (i, k) is lower column i's row k.
  Ap_.assign(n + 1, 0);
  for (int p = 0; p < Cp[n]; ++p) ++Ap_[Ci[p] + 1];
  for (int j = 0; j < n; ++j) Ap_[j + 1] += Ap_[j];
  Ai_.resize(Cp[n]);
  As_.resize(Cp[n]);
  {
    std::vector<int> next(Ap_.begin(), Ap_.end() - 1);
    for (int k = 0; k < n; ++k)  // ascending k: rows ascending in each column
      for (int p = Cp[k]; p < Cp[k + 1]; ++p) {
        const int at = next[Ci[p]]++;
        Ai_[at] = k;
        As_[at] = Cs[p];
      }
  }

  first_ = relaxed_supernodes(parent, count);
  const int ns = static_cast<int>(first_.size()) - 1;
  super_of_.resize(n);
  for (int s = 0; s < ns; ++s)
    for (int j = first_[s]; j < first_[s + 1]; ++j) super_of_[j] = s;

  // The rows below each supernode: row k of L has the entries of the elimination-tree paths from
  // the entries of A's column k (above the diagonal) up to k; a path through a supernode's column
  // puts k among its rows when k lies beyond its last column. Counted, then filled.
  Rp_.assign(ns + 1, 0);
  std::vector<int> flag(n, -1), sflag(ns, -1);
  auto rows_of_column = [&](auto&& put) {
    std::fill(flag.begin(), flag.end(), -1);
    std::fill(sflag.begin(), sflag.end(), -1);
    for (int k = 0; k < n; ++k) {
      flag[k] = k;
      for (int p = Cp[k]; p < Cp[k + 1]; ++p)
        for (int i = Ci[p]; flag[i] != k; i = parent[i]) {
          flag[i] = k;
          const int t = super_of_[i];
          if (k >= first_[t + 1] && sflag[t] != k) {
            sflag[t] = k;
            put(t, k);
          }
        }
    }
  };
  rows_of_column([&](int t, int) { ++Rp_[t + 1]; });
  for (int s = 0; s < ns; ++s) Rp_[s + 1] += Rp_[s];
  Ri_.resize(Rp_[ns]);
  {
    std::vector<int> next(Rp_.begin(), Rp_.end() - 1);
    rows_of_column([&](int t, int k) { Ri_[next[t]++] = k; });
  }
  off_.assign(ns + 1, 0);
  factor_nonzeros_ = 0;
  for (int s = 0; s < ns; ++s) {
    const Eigen::Index nc = first_[s + 1] - first_[s], nb = Rp_[s + 1] - Rp_[s];
    require(nb == count[first_[s + 1] - 1], "SparseLDLT: inconsistent supernode rows (internal error)");
    off_[s + 1] = off_[s] + (nc + nb) * nc;
  }
  for (int j = 0; j < n; ++j) factor_nonzeros_ += count[j];
  Lx_.assign(off_[ns], 0.0);
  local_.assign(n, 0);
  head_.assign(ns, -1);
  next_.assign(ns, -1);
  pos_.assign(ns, 0);
}

bool SparseLDLT::factorize(const Eigen::SparseMatrix<double>& A, Progress* progress) {
  const int n = n_;
  require(A.rows() == n && A.cols() == n && A.isCompressed() && A.nonZeros() == nnz_,
          "SparseLDLT: factorize() needs a matrix with the analysed pattern");
  const SerialEigen serial;
  const double* ax = A.valuePtr();
  const int ns = static_cast<int>(first_.size()) - 1;
  std::fill(head_.begin(), head_.end(), -1);
  int since_tick = kColumnsPerTick - 1;  // the first supernode ticks
  // Left-looking: supernode s gathers the updates of every earlier supernode d with rows in s's
  // columns (d waits in s's list head_[s]; pos_[d] is d's first row not yet used), factorises
  // its diagonal block, and solves its rows below against it.
  for (int s = 0; s < ns; ++s) {
    const int f = first_[s], nc = first_[s + 1] - f, nb = Rp_[s + 1] - Rp_[s], nr = nc + nb;
    // A tick per kColumnsPerTick columns, before the work of the columns they count.
    for (since_tick += nc; since_tick >= kColumnsPerTick; since_tick -= kColumnsPerTick)
      if (progress) progress->tick();
    double* L = Lx_.data() + off_[s];
    std::fill(L, L + static_cast<Eigen::Index>(nr) * nc, 0.0);
    const int* rows = Ri_.data() + Rp_[s];
    for (int r = 0; r < nc; ++r) local_[f + r] = r;
    for (int b = 0; b < nb; ++b) local_[rows[b]] = nc + b;
    for (int j = 0; j < nc; ++j)
      for (int p = Ap_[f + j]; p < Ap_[f + j + 1]; ++p) L[static_cast<Eigen::Index>(j) * nr + local_[Ai_[p]]] += ax[As_[p]];

    for (int d = head_[s]; d >= 0;) {
      const int dnext = next_[d];
      const int ncd = first_[d + 1] - first_[d], nbd = Rp_[d + 1] - Rp_[d];
      const int* rd = Ri_.data() + Rp_[d];
      const int p = pos_[d];
      int q = p;
      while (q < nbd && rd[q] < f + nc) ++q;
      const int m1 = nbd - p, m2 = q - p;  // d's rows from s's first column on; those in s's columns
      const Block Ld(Lx_.data() + off_[d] + ncd + p, m1, ncd, Eigen::OuterStride<>(ncd + nbd));
      if (work_.size() < static_cast<size_t>(m1) * m2) work_.resize(static_cast<size_t>(m1) * m2);
      Eigen::Map<Eigen::MatrixXd> W(work_.data(), m1, m2);
      W.noalias() = Ld * Ld.topRows(m2).transpose();
      for (int c = 0; c < m2; ++c) {
        double* col = L + static_cast<Eigen::Index>(rd[p + c] - f) * nr;
        for (int i = c; i < m1; ++i) col[local_[rd[p + i]]] -= W(i, c);
      }
      pos_[d] = q;
      if (q < nbd) {
        const int t = super_of_[rd[q]];
        next_[d] = head_[t];
        head_[t] = d;
      }
      d = dnext;
    }

    Block T(L, nc, nc, Eigen::OuterStride<>(nr));
    Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>> Tr(T);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(Tr);  // in place
    if (llt.info() != Eigen::Success || !(T.diagonal().array() > 0).all()) return false;  // also NaN
    if (nb > 0) {
      Block B(L + nc, nb, nc, Eigen::OuterStride<>(nr));
      T.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(B);  // B L11^-T
      pos_[s] = 0;
      const int t = super_of_[rows[0]];
      next_[s] = head_[t];
      head_[t] = s;
    }
  }
  return true;
}

Eigen::MatrixXd SparseLDLT::solve(const Eigen::MatrixXd& B) const {
  require(B.rows() == n_, "SparseLDLT: the right-hand side has another number of rows than the matrix");
  const SerialEigen serial;
  const Eigen::Index c = B.cols();
  Eigen::MatrixXd Y(n_, c);
  for (int k = 0; k < n_; ++k) Y.row(k) = B.row(order_[k]);
  const int ns = static_cast<int>(first_.size()) - 1;
  Eigen::MatrixXd Z;
  for (int s = 0; s < ns; ++s) {  // L y = b
    const int f = first_[s], nc = first_[s + 1] - f, nb = Rp_[s + 1] - Rp_[s], nr = nc + nb;
    const double* L = Lx_.data() + off_[s];
    const Block T(const_cast<double*>(L), nc, nc, Eigen::OuterStride<>(nr));
    T.triangularView<Eigen::Lower>().solveInPlace(Y.middleRows(f, nc));
    if (nb == 0) continue;
    const Block Lb(const_cast<double*>(L) + nc, nb, nc, Eigen::OuterStride<>(nr));
    Z.noalias() = Lb * Y.middleRows(f, nc);
    const int* rows = Ri_.data() + Rp_[s];
    for (int b = 0; b < nb; ++b) Y.row(rows[b]) -= Z.row(b);
  }
  for (int s = ns - 1; s >= 0; --s) {  // L^T x = y
    const int f = first_[s], nc = first_[s + 1] - f, nb = Rp_[s + 1] - Rp_[s], nr = nc + nb;
    const double* L = Lx_.data() + off_[s];
    if (nb > 0) {
      const int* rows = Ri_.data() + Rp_[s];
      Z.resize(nb, c);
      for (int b = 0; b < nb; ++b) Z.row(b) = Y.row(rows[b]);
      const Block Lb(const_cast<double*>(L) + nc, nb, nc, Eigen::OuterStride<>(nr));
      Y.middleRows(f, nc).noalias() -= Lb.transpose() * Z;
    }
    const Block T(const_cast<double*>(L), nc, nc, Eigen::OuterStride<>(nr));
    T.triangularView<Eigen::Lower>().transpose().solveInPlace(Y.middleRows(f, nc));
  }
  Eigen::MatrixXd X(n_, c);
  for (int k = 0; k < n_; ++k) X.row(order_[k]) = Y.row(k);
  return X;
}

}  // namespace mf
