#include "part_merge.h"

#include <algorithm>
#include <map>
#include <queue>
#include <tuple>

namespace mf {

double merge_parts_l0(const MatrixXdR& X, const Graph& g, const std::vector<double>& w, double alpha,
                      std::vector<int>& label, int& count, Progress* progress, int target_count) {
  const bool to_count = target_count > 0;
  const int C = count, d = static_cast<int>(X.cols());
  std::vector<double> n(C, 0.0);
  MatrixXdR S = MatrixXdR::Zero(C, d);
  for (long long u = 0; u < X.rows(); ++u) {
    n[label[u]] += 1;
    S.row(label[u]) += X.row(u);
  }
  // Reduced graph: summed weights between adjacent parts (std::map: deterministic order).
  std::vector<std::map<int, double>> adj(C);
  for (long long e = 0; e < g.num_edges(); ++e) {
    const int a = label[g.src[e]], b = label[g.dst[e]];
    if (a == b) continue;
    adj[a][b] += w[e];
    adj[b][a] += w[e];
  }
  if (progress) progress->tick();
  auto gain = [&](int a, int b, double wab) {
    const double na = n[a], nb = n[b];
    const double d2 = (S.row(a) / na - S.row(b) / nb).squaredNorm();
    return alpha * wab - 0.5 * na * nb / (na + nb) * d2;
  };
  // Max-heap on (gain, then smaller ids first); entries carry the parts' stamps when pushed.
  using Entry = std::tuple<double, int, int, int, int>;  // gain, -a, -b, stamp a, stamp b
  std::priority_queue<Entry> heap;
  std::vector<int> stamp(C, 0), into(C, -1);
  for (int a = 0; a < C; ++a)
    for (const auto& [b, wab] : adj[a])
      if (a < b) {
        const double gg = gain(a, b, wab);
        if (gg > 0 || to_count) heap.emplace(gg, -a, -b, 0, 0);
      }
  double total = 0;
  int left = C;
  for (long long step = 1; !heap.empty() && !(to_count && left <= target_count); ++step) {
    if (progress && (step & 1023) == 0) progress->tick();
    auto [gg, ma, mb, sa, sb] = heap.top();
    heap.pop();
    const int a = -ma, b = -mb;
    if (into[a] >= 0 || into[b] >= 0 || stamp[a] != sa || stamp[b] != sb) continue;  // stale
    // Merge b into a (a < b).
    total += gg;
    into[b] = a;
    --left;
    n[a] += n[b];
    S.row(a) += S.row(b);
    adj[a].erase(b);
    for (const auto& [c, wbc] : adj[b]) {
      if (c == a) continue;
      adj[a][c] += wbc;
      adj[c].erase(b);
      adj[c][a] += wbc;
    }
    adj[b].clear();
    ++stamp[a];
    for (const auto& [c, wac] : adj[a]) {
      const double gc = gain(a, c, wac);
      if (gc > 0 || to_count) {
        const int lo = std::min(a, c), hi = std::max(a, c);
        heap.emplace(gc, -lo, -hi, stamp[lo], stamp[hi]);
      }
    }
  }
  // Relabel: follow merges to the surviving part, number survivors in id order.
  std::vector<int> root(C), id(C, -1);
  int next = 0;
  for (int c = 0; c < C; ++c) {
    int r = c;
    while (into[r] >= 0) r = into[r];
    root[c] = r;
  }
  for (int c = 0; c < C; ++c)
    if (root[c] == c) id[c] = next++;
  for (int& l : label) l = id[root[l]];
  count = next;
  return total;
}

}  // namespace mf
