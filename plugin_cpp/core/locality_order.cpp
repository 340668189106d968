#include "locality_order.h"
#include "threads.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace mf {
namespace {
// Spreads the low 21 bits of x so that two zero bits separate consecutive ones.
uint64_t spread3(uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}
}  // namespace

std::vector<uint64_t> morton_codes(const Eigen::Ref<const MatrixXdR>& P) {
  const long long n = P.rows();
  if (n == 0 || P.cols() == 0) return std::vector<uint64_t>(static_cast<size_t>(n), 0);  // no extent to take
  const int dims = static_cast<int>(std::min<Eigen::Index>(3, P.cols()));
  Eigen::RowVectorXd lo = P.leftCols(dims).colwise().minCoeff(), hi = P.leftCols(dims).colwise().maxCoeff();
  double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) extent = 1;
  const double q = static_cast<double>((1 << 21) - 1) / extent;
  std::vector<uint64_t> code(n);
#pragma omp parallel for schedule(static) num_threads(scoped_threads())
  for (long long i = 0; i < n; ++i) {
    uint64_t c = 0;
    for (int k = 0; k < dims; ++k) c |= spread3(static_cast<uint64_t>((P(i, k) - lo[k]) * q)) << k;
    code[i] = c;
  }
  return code;
}

std::vector<int> locality_order(const Eigen::Ref<const MatrixXdR>& P) {
  const long long n = P.rows();
  const std::vector<uint64_t> code = morton_codes(P);
  // The points by (code, index): a stable least-significant-digit radix sort of the indices, 11
  // bits a pass over the 63 bits used (std::sort of the pairs was the octree's largest serial
  // step, 8 % of the dragon cloud's samples). A pass whose digit is the same for all is skipped.
  std::vector<int> order(n), next(n);
  std::iota(order.begin(), order.end(), 0);
  constexpr int kBits = 11;
  for (int shift = 0; shift < 63; shift += kBits) {
    std::vector<long long> start((size_t{1} << kBits) + 1, 0);
    for (long long i = 0; i < n; ++i) ++start[((code[i] >> shift) & ((1u << kBits) - 1)) + 1];
    if (n == 0 || *std::max_element(start.begin() + 1, start.end()) == n) continue;
    for (size_t d = 1; d < start.size(); ++d) start[d] += start[d - 1];
    for (long long i = 0; i < n; ++i) {
      const int p = order[i];
      next[start[(code[p] >> shift) & ((1u << kBits) - 1)]++] = p;
    }
    order.swap(next);
  }
  return order;
}

Graph permute_graph(const Graph& g, const std::vector<int>& order, Progress* progress) {
  const int n = g.n;
  std::vector<int> rank(n);
  for (int i = 0; i < n; ++i) rank[order[i]] = i;
  Graph h;
  h.n = n;
  h.mean_edge_length = g.mean_edge_length;
  h.w = g.w;
  h.src.resize(g.src.size());
  h.dst.resize(g.dst.size());
  for (size_t e = 0; e < g.src.size(); ++e) {
    int a = rank[g.src[e]], b = rank[g.dst[e]];
    h.src[e] = std::min(a, b);
    h.dst[e] = std::max(a, b);
  }
  h.offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) h.offset[i + 1] = h.offset[i] + (g.offset[order[i] + 1] - g.offset[order[i]]);
  h.nbr.resize(g.nbr.size());
  h.edge.resize(g.edge.size());
#pragma omp parallel num_threads(scoped_threads())
  {
    std::vector<std::pair<int, int>> list;
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      if ((i & 8191) == 0 && progress) progress->poll();  // the result is discarded on a stop
      const int u = order[i];
      list.clear();
      for (long long s = g.offset[u]; s < g.offset[u + 1]; ++s) list.emplace_back(rank[g.nbr[s]], g.edge[s]);
      std::sort(list.begin(), list.end());
      long long t = h.offset[i];
      for (auto& [v, e] : list) {
        h.nbr[t] = v;
        h.edge[t++] = e;
      }
    }
  }
  return h;
}

OrderedCloud ordered_cloud(const MatrixXdR& P, const Graph& g, double scale, Progress* progress) {
  OrderedCloud oc;
  oc.order = locality_order(P);
  if (progress) progress->tick();
  oc.graph = permute_graph(g, oc.order, progress);
  if (progress) progress->check();
  oc.centre = P.colwise().mean();
  oc.X.resize(P.rows(), P.cols());
  for (Eigen::Index i = 0; i < P.rows(); ++i) oc.X.row(i) = (P.row(oc.order[i]) - oc.centre) / scale;
  return oc;
}

OrderedCloud cut_pursuit_start(const MatrixXdR& P, const Graph& g, Progress* progress) {
  require(P.rows() > 0 && P.cols() > 0, "the point set is empty");
  require(P.allFinite(), "the points contain NaN or infinite coordinates: remove or repair them first");
  require(g.n == P.rows(), "the graph and the point set have different sizes");
  // Work in Z-order (cache-friendly), on centred coordinates in units of the mean edge length.
  if (progress) progress->report(0, "cut pursuit, set-up", true);
  OrderedCloud oc = ordered_cloud(P, g, g.mean_edge_length, progress);
  if (progress) progress->tick();
  return oc;
}

}  // namespace mf
