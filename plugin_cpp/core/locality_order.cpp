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

std::vector<int> locality_order(const Eigen::Ref<const MatrixXdR>& P) {
  const long long n = P.rows();
  const int dims = static_cast<int>(std::min<Eigen::Index>(3, P.cols()));
  Eigen::RowVectorXd lo = P.leftCols(dims).colwise().minCoeff(), hi = P.leftCols(dims).colwise().maxCoeff();
  double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) extent = 1;
  const double q = static_cast<double>((1 << 21) - 1) / extent;
  std::vector<std::pair<uint64_t, int>> key(n);
#pragma omp parallel for schedule(static) num_threads(scoped_threads())
  for (long long i = 0; i < n; ++i) {
    uint64_t code = 0;
    for (int k = 0; k < dims; ++k) code |= spread3(static_cast<uint64_t>((P(i, k) - lo[k]) * q)) << k;
    key[i] = {code, static_cast<int>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(n);
  for (long long i = 0; i < n; ++i) order[i] = key[i].second;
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
