#include "sparse_ldlt.h"

#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/OrderingMethods>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>

namespace mf {

namespace {
constexpr int kColumnsPerTick = 16;  // a column costs at most a few ms (the dense tail of L)
constexpr int kTasks = 8;            // subtrees of at most 1/kTasks of the work each
constexpr int kChunkRows = 256;      // rows of a chunk of a large dense product or solve
constexpr int kPanel = 256;          // columns of a step of a supernode's own factorisation
constexpr double kChunkFlops = 4e6;  // below: one chunk (a parallel loop would cost more)
constexpr double kGroupFlops = 1e6;  // a supernode's updates in two groups from this work on

// Chunks of kChunkRows rows of an m x k by k x n product (or solve): one unless it is large.
int chunk_count(int m, int n, int k) {
  if (m <= kChunkRows || static_cast<double>(m) * n * k < kChunkFlops) return 1;
  return (m + kChunkRows - 1) / kChunkRows;
}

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

void SparseLDLT::analyze(const Eigen::SparseMatrix<double>& A, Progress* progress) {
  auto tick = [progress] {  // a tenth of a second a part on igea's 134k vertices
    if (progress) progress->tick();
  };
  require(A.rows() == A.cols() && A.isCompressed(), "SparseLDLT: the matrix must be square and compressed");
  n_ = static_cast<int>(A.rows());
  nnz_ = A.nonZeros();
  const int n = n_;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(A, perm);  // perm.indices()[k]: the original index placed k-th
  std::vector<int> amd(perm.indices().data(), perm.indices().data() + n);
  tick();

  // Postordering the elimination tree keeps the fill and makes each chain of columns with
  // nested patterns contiguous.
  std::vector<int> Cp, Ci, Cs, parent, count;
  permuted_upper(A, amd, Cp, Ci, Cs);
  etree_and_counts(n, Cp, Ci, parent, count);
  const std::vector<int> post = postorder(parent);
  order_.resize(n);
  for (int k = 0; k < n; ++k) order_[k] = amd[post[k]];
  tick();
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

  tick();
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
  tick();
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
  tick();

  // Updates: the rows of d below it fall into its ancestors' columns in ascending runs, one per
  // target; listed by target, sources ascending.
  Up_.assign(ns + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> at(Up_.begin(), Up_.end() - 1);
    for (int d = 0; d < ns; ++d)
      for (int b = Rp_[d]; b < Rp_[d + 1];) {
        const int t = super_of_[Ri_[b]];
        int e = b + 1;
        while (e < Rp_[d + 1] && super_of_[Ri_[e]] == t) ++e;
        if (pass == 0) {
          ++Up_[t + 1];
        } else {
          Ud_[at[t]] = d;
          Ur_[at[t]++] = {b - Rp_[d], e - Rp_[d]};
        }
        b = e;
      }
    if (pass == 0) {
      for (int t = 0; t < ns; ++t) Up_[t + 1] += Up_[t];
      Ud_.resize(Up_[ns]);
      Ur_.resize(Up_[ns]);
    }
  }
  // The two update groups of each large supernode: split at half its update work.
  split_.resize(ns);
  for (int t = 0; t < ns; ++t) {
    auto flops = [&](int u) {
      const int d = Ud_[u];
      return static_cast<double>(Rp_[d + 1] - Rp_[d] - Ur_[u].first) * (Ur_[u].second - Ur_[u].first) *
             (first_[d + 1] - first_[d]);
    };
    double total = 0;
    for (int u = Up_[t]; u < Up_[t + 1]; ++u) total += flops(u);
    split_[t] = Up_[t + 1];
    if (total < kGroupFlops) continue;
    double sum = 0;
    for (int u = Up_[t]; u < Up_[t + 1] && sum < total / 2; ++u) {
      sum += flops(u);
      split_[t] = u + 1;
    }
    if (split_[t] == Up_[t + 1]) split_[t] = Up_[t + 1] - 1;  // one update with the half: it alone goes second
  }
  schedule(parent);
}

// Splits the supernodal elimination tree: the subtree with the most work is cut at its root
// (which goes to top_) until every subtree left holds at most 1/kTasks of the work; those are
// the tasks, largest first. A function of the pattern alone.
void SparseLDLT::schedule(const std::vector<int>& parent) {
  const int ns = static_cast<int>(first_.size()) - 1;
  std::vector<int> sparent(ns, -1), lo(ns);
  std::vector<double> work(ns, 0.0);
  std::vector<std::vector<int>> children(ns);
  std::vector<int> roots;
  for (int s = 0; s < ns; ++s) {
    const double nc = first_[s + 1] - first_[s], nb = Rp_[s + 1] - Rp_[s];
    work[s] += nc * (nc * nc / 3 + nc * nb + nb * nb);  // its Cholesky, solve, and the updates it gives
    lo[s] = s;
  }
  for (int s = 0; s < ns; ++s) {
    const int j = parent[first_[s + 1] - 1];
    sparent[s] = j >= 0 ? super_of_[j] : -1;
    if (sparent[s] >= 0) {
      work[sparent[s]] += work[s];
      lo[sparent[s]] = std::min(lo[sparent[s]], lo[s]);
      children[sparent[s]].push_back(s);
    } else {
      roots.push_back(s);
    }
  }
  double total = 0;
  for (int r : roots) total += work[r];
  auto less = [&](int a, int b) { return work[a] != work[b] ? work[a] < work[b] : a > b; };
  std::vector<int> heap(roots);
  std::make_heap(heap.begin(), heap.end(), less);
  top_.clear();
  while (!heap.empty() && work[heap.front()] > total / kTasks && !children[heap.front()].empty()) {
    std::pop_heap(heap.begin(), heap.end(), less);
    const int s = heap.back();
    heap.pop_back();
    top_.push_back(s);
    for (int c : children[s]) {
      heap.push_back(c);
      std::push_heap(heap.begin(), heap.end(), less);
    }
  }
  std::sort(heap.begin(), heap.end(), [&](int a, int b) { return less(b, a); });
  tasks_.clear();
  for (int s : heap) tasks_.emplace_back(lo[s], s);
  std::sort(top_.begin(), top_.end());  // postorder: descendants first
}

// One factorisation's shared state.
struct SparseLDLT::Run {
  Run(const double* values, Progress* p) : ax(values), progress(p) {}
  const double* ax;
  Progress* progress;
  std::atomic<long long> claimed{0};  // columns started, for the progress polls
  long long polled = 0;               // columns polled for (the progress's owner thread only)
  std::atomic<bool> stop{false};      // cancelled, or a pivot not positive
  std::atomic<bool> failed{false};    // a pivot not positive

  std::mutex mutex;
  std::exception_ptr error;  // the first exception inside a parallel region (bad_alloc)

  // True once a stop was requested; from any thread (only the progress's owner calls back).
  bool check() {
    if (progress && progress->poll()) stop = true;
    return stop.load(std::memory_order_relaxed);
  }
  // Runs f inside a parallel region: an exception must not leave it; the first one is kept and
  // stops the run.
  template <class F>
  void guard(F&& f) noexcept {
    try {
      f();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  }
};

namespace {
// f(r0, r1) over rows [0, m) in `chunks` chunks of kChunkRows (chunk_count), shared by `threads`;
// one chunk runs on the caller. A poll before each chunk.
template <class Run, class F>
void for_row_chunks(int m, int chunks, int threads, Run& run, F&& f) {
  if (chunks == 1) {
    f(0, m);
    return;
  }
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (threads > 1)
  for (int k = 0; k < chunks; ++k)
    run.guard([&] {
      if (!run.check()) f(k * kChunkRows, std::min(m, (k + 1) * kChunkRows));
    });
}
}  // namespace

bool SparseLDLT::factorize(const Eigen::SparseMatrix<double>& A, Progress* progress, int threads) {
  const int n = n_;
  require(A.rows() == n && A.cols() == n && A.isCompressed() && A.nonZeros() == nnz_,
          "SparseLDLT: factorize() needs a matrix with the analysed pattern");
  const SerialEigen serial;
  const int nt = std::max(1, threads);
  if (static_cast<int>(local_.size()) < std::max(nt, 2)) {  // two in the update groups
    local_.resize(std::max(nt, 2));
    work_.resize(std::max(nt, 2));
    extra_.resize(std::max(nt, 2));
  }
  for (auto& l : local_) l.resize(n);
  Run run(A.valuePtr(), progress);
  // The subtrees as tasks (the calling thread is thread 0, the only one that calls the
  // progress callback), then the supernodes above them.
#pragma omp parallel num_threads(nt) if (nt > 1 && tasks_.size() > 1)
  {
    const int tid = omp_get_thread_num();
#pragma omp for schedule(dynamic, 1)
    for (size_t k = 0; k < tasks_.size(); ++k)
      for (int s = tasks_[k].first; s <= tasks_[k].second && !run.stop.load(std::memory_order_relaxed); ++s)
        run.guard([&] { factor_supernode(s, run, tid, 1); });
  }
  for (int s : top_) {
    if (run.stop.load(std::memory_order_relaxed)) break;
    factor_supernode(s, run, 0, nt);
  }
  if (run.error) std::rethrow_exception(run.error);
  if (progress) progress->check();  // throws Cancelled after a stop request
  return !run.failed.load();
}

// Updates u0 .. u1 of supernode s (their products L_d L_d(s's columns)^T) subtracted from the
// block at `target` (s's layout; `local`: row -> local row of s). A large product is cut into
// chunks of kChunkRows rows, shared by `threads`; a poll after each (and after each update).
void SparseLDLT::apply_updates(int s, int u0, int u1, double* target, const std::vector<int>& local,
                               std::vector<double>& work, int threads, Run& run) const {
  const int f = first_[s], nr = first_[s + 1] - f + Rp_[s + 1] - Rp_[s];
  for (int u = u0; u < u1; ++u) {
    const int d = Ud_[u], p = Ur_[u].first, q = Ur_[u].second;
    const int ncd = first_[d + 1] - first_[d], nbd = Rp_[d + 1] - Rp_[d];
    const int* rd = Ri_.data() + Rp_[d];
    const int m1 = nbd - p, m2 = q - p;  // d's rows from s's first column on; those in s's columns
    const Block Ld(const_cast<double*>(Lx_.data()) + off_[d] + ncd + p, m1, ncd, Eigen::OuterStride<>(ncd + nbd));
    if (work.size() < static_cast<size_t>(m1) * m2) work.resize(static_cast<size_t>(m1) * m2);
    Eigen::Map<Eigen::MatrixXd> W(work.data(), m1, m2);
    auto rows = [&](int r0, int r1) {  // rows [r0, r1) of the product
      W.middleRows(r0, r1 - r0).noalias() = Ld.middleRows(r0, r1 - r0) * Ld.topRows(m2).transpose();
      for (int c = 0; c < m2; ++c) {
        double* col = target + static_cast<Eigen::Index>(rd[p + c] - f) * nr;
        for (int i = std::max(c, r0); i < r1; ++i) col[local[rd[p + i]]] -= W(i, c);
      }
    };
    for_row_chunks(m1, chunk_count(m1, m2, ncd), threads, run, rows);
    if (run.check()) return;  // the caller sees run.stop
  }
}

// Supernode s: the columns of A, the updates of the supernodes below it (left-looking), the
// Cholesky factor of its diagonal block and its rows below solved against it. `threads` > 1
// shares the chunks of its large products and solves; a chunk is kChunkRows rows whatever the
// thread count.
bool SparseLDLT::factor_supernode(int s, Run& run, int tid, int threads) {
  const int f = first_[s], nc = first_[s + 1] - f, nb = Rp_[s + 1] - Rp_[s], nr = nc + nb;
  const long long claimed = run.claimed.fetch_add(nc) + nc;
  if (run.progress) {
    if (tid == 0) {  // a poll per kColumnsPerTick columns started, before their work
      for (; run.polled + kColumnsPerTick <= claimed; run.polled += kColumnsPerTick)
        if (run.progress->poll()) run.stop = true;
    } else if (run.progress->cancelled()) {
      run.stop = true;
    }
    if (run.stop.load(std::memory_order_relaxed)) return false;
  }
  std::vector<int>& local = local_[tid];
  double* L = Lx_.data() + off_[s];
  std::fill(L, L + static_cast<Eigen::Index>(nr) * nc, 0.0);
  const int* rows = Ri_.data() + Rp_[s];
  auto map_rows = [&](std::vector<int>& map) {  // row -> local row of s
    for (int r = 0; r < nc; ++r) map[f + r] = r;
    for (int b = 0; b < nb; ++b) map[rows[b]] = nc + b;
  };
  map_rows(local);
  for (int j = 0; j < nc; ++j)
    for (int p = Ap_[f + j]; p < Ap_[f + j + 1]; ++p)
      L[static_cast<Eigen::Index>(j) * nr + local[Ai_[p]]] += run.ax[As_[p]];

  // Large supernodes take their updates in two fixed groups, the second into a zeroed copy of
  // the block added at the end, so that two threads can share them; the arithmetic is the same
  // on one thread.
  const int u0 = Up_[s], u1 = Up_[s + 1], mid = split_[s];
  if (mid == u1) {
    apply_updates(s, u0, u1, L, local, work_[tid], threads, run);
  } else {
    std::vector<double>& extra = extra_[tid];
    extra.assign(static_cast<size_t>(nr) * nc, 0.0);
    auto group = [&](int g, const std::vector<int>& map, std::vector<double>& work) {
      apply_updates(s, g == 0 ? u0 : mid, g == 0 ? mid : u1, g == 0 ? L : extra.data(), map, work, 1, run);
    };
    if (threads > 1) {
#pragma omp parallel num_threads(2)
      run.guard([&] {
        const int me = omp_get_thread_num();  // the caller is thread 0 here and outside
        if (omp_get_num_threads() == 1) {      // a team of one after all: both in turn
          group(0, local, work_[0]);
          group(1, local, work_[0]);
        } else if (me < 2) {
          if (me == 1) map_rows(local_[1]);
          group(me, local_[me], work_[me]);
        }
      });
    } else {
      group(0, local, work_[tid]);
      group(1, local, work_[tid]);
    }
    for (size_t i = 0; i < extra.size(); ++i) L[i] += extra[i];
  }
  if (run.stop.load(std::memory_order_relaxed)) return false;

  // The panel (the nr x nc block) by block columns of kPanel: the Cholesky factor of the
  // diagonal block, the rows below it solved against it, the columns right of it updated; rows
  // in chunks of kChunkRows shared by the threads, a poll after each step. Up to kPanel columns
  // this is one step (the factor of the diagonal block, then the solve of the rows below).
  for (int k0 = 0; k0 < nc; k0 += kPanel) {
    const int kb = std::min(kPanel, nc - k0), below = nr - k0 - kb, right = nc - k0 - kb;
    double* Lk = L + static_cast<Eigen::Index>(k0) * nr + k0;
    Block D(Lk, kb, kb, Eigen::OuterStride<>(nr));
    Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>> Dr(D);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd, 0, Eigen::OuterStride<>>> llt(Dr);  // in place
    if (llt.info() != Eigen::Success || !(D.diagonal().array() > 0).all()) {  // also NaN
      run.failed = true;
      run.stop = true;
      return false;
    }
    if (below == 0) break;
    Block P(Lk + kb, below, kb, Eigen::OuterStride<>(nr));  // the rows below the diagonal block
    auto solve_rows = [&](int r0, int r1) {  // P L_kk^-T, row by row
      Block Pr(Lk + kb + r0, r1 - r0, kb, Eigen::OuterStride<>(nr));
      D.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(Pr);
    };
    auto update_rows = [&](int r0, int r1) {  // the columns right of it, its rows [r0, r1)
      Block C(Lk + static_cast<Eigen::Index>(kb) * nr + kb + r0, r1 - r0, right, Eigen::OuterStride<>(nr));
      C.noalias() -= P.middleRows(r0, r1 - r0) * P.topRows(right).transpose();  // above the diagonal: unread
    };
    for_row_chunks(below, chunk_count(below, kb, kb), threads, run, solve_rows);
    if (right > 0) for_row_chunks(below, chunk_count(below, right, kb), threads, run, update_rows);
    if (run.check()) return false;
  }
  return true;
}

Eigen::MatrixXd SparseLDLT::solve(const Eigen::MatrixXd& B, int threads) const {
  require(B.rows() == n_, "SparseLDLT: the right-hand side has another number of rows than the matrix");
  const SerialEigen serial;
  const Eigen::Index c = B.cols();
  Eigen::MatrixXd Y(n_, c);
  for (int k = 0; k < n_; ++k) Y.row(k) = B.row(order_[k]);
  // Both sweeps pull, so that the subtrees can run as tasks: supernode s gathers the products of
  // the supernodes below it (in the fixed order of its update list) into its own rows of y, and
  // in L^T x = y reads the x of its rows below, its ancestors' (done before it).
  auto forward = [&](int s, Eigen::MatrixXd& Z) {  // L y = b
    const int f = first_[s], nc = first_[s + 1] - f, nr = nc + Rp_[s + 1] - Rp_[s];
    for (int u = Up_[s]; u < Up_[s + 1]; ++u) {
      const int d = Ud_[u], p = Ur_[u].first, q = Ur_[u].second;
      const int ncd = first_[d + 1] - first_[d], nrd = ncd + Rp_[d + 1] - Rp_[d];
      const Block Ld(const_cast<double*>(Lx_.data()) + off_[d] + ncd + p, q - p, ncd, Eigen::OuterStride<>(nrd));
      Z.noalias() = Ld * Y.middleRows(first_[d], ncd);
      const int* rd = Ri_.data() + Rp_[d];
      for (int i = 0; i < q - p; ++i) Y.row(rd[p + i]) -= Z.row(i);
    }
    const Block T(const_cast<double*>(Lx_.data()) + off_[s], nc, nc, Eigen::OuterStride<>(nr));
    T.triangularView<Eigen::Lower>().solveInPlace(Y.middleRows(f, nc));
  };
  auto backward = [&](int s, Eigen::MatrixXd& Z) {  // L^T x = y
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
  };
  const int nt = std::max(1, threads);
  Run run(nullptr, nullptr);  // for its guard
  Eigen::MatrixXd Z;
#pragma omp parallel num_threads(nt) if (nt > 1 && tasks_.size() > 1)
  run.guard([&] {
    Eigen::MatrixXd Zt;
#pragma omp for schedule(dynamic, 1)
    for (size_t k = 0; k < tasks_.size(); ++k)
      for (int s = tasks_[k].first; s <= tasks_[k].second; ++s) forward(s, Zt);
  });
  if (run.error) std::rethrow_exception(run.error);
  for (int s : top_) forward(s, Z);
  for (auto it = top_.rbegin(); it != top_.rend(); ++it) backward(*it, Z);
#pragma omp parallel num_threads(nt) if (nt > 1 && tasks_.size() > 1)
  run.guard([&] {
    Eigen::MatrixXd Zt;
#pragma omp for schedule(dynamic, 1)
    for (size_t k = 0; k < tasks_.size(); ++k)
      for (int s = tasks_[k].second; s >= tasks_[k].first; --s) backward(s, Zt);
  });
  if (run.error) std::rethrow_exception(run.error);
  Eigen::MatrixXd X(n_, c);
  for (int k = 0; k < n_; ++k) X.row(order_[k]) = Y.row(k);
  return X;
}

}  // namespace mf
